"""pytest configuration: floating-point errors raise, slow checks and sweeps are opt-in,
the reference panel is solved once per session, and the repository root is not a test
package.

Three tiers, each on every core (pytest-xdist, pyproject's addopts): ``pytest`` (the fast
suite; target ~2 minutes on two cores, measured 65 s), ``pytest --runslow`` (adds the
``slow`` checks: fine meshes, small lam, the independent reference on the whole panel, the
full verification group, a representative subset of the box grid; target ~10 minutes on two
cores, measured 4 min 2 s) and
``pytest --runslow --runsweep`` (adds the ``sweep`` cases: the whole 126-case box grid, a
parameter sweep rather than a test, ~20 minutes of CPU). ``--runsweep`` alone runs the
sweep cases but still skips the slow ones."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings
from hypothesis.database import DirectoryBasedExampleDatabase

from softlube import numerics as n
from softlube.numerics.reference_problems import PANEL

# Hypothesis profiles (pytest --hypothesis-profile=NAME):
#   "ci" (the default): fresh random examples on every run (a derandomised run replays the
#       same few draws forever and, in Hypothesis, has no example database), 12 per test
#       (tests scale theirs with box_strategies.budget), within the fast suite's budget;
#   "thorough" (nightly): 10x the examples.
# Both keep failing examples in the database under the repository's .hypothesis/ and
# replay them first on the next run; the directory is git-ignored, so a fresh CI checkout
# starts empty and sees only its own run's failures: print_blob puts the
# @reproduce_failure line in the log so a CI failure can be replayed locally. The database
# is keyed by the test's source: editing a test forgets its saved failures, so a failure
# worth keeping becomes an explicit @example (tests/test_properties.py has two).
_DB = DirectoryBasedExampleDatabase(
    str(Path(__file__).resolve().parent.parent / ".hypothesis" / "examples")
)
settings.register_profile("ci", max_examples=12, deadline=None, database=_DB, print_blob=True)
settings.register_profile(
    "thorough", max_examples=120, deadline=None, database=_DB, print_blob=True
)
settings.load_profile("ci")


class _RootIsADirectory:
    """Collect the repository root as a plain directory, not as a Python package.

    The root holds softlube's own ``__init__.py`` (pyproject maps it to the package), so
    pytest (>= 8) would make it a ``Package`` node and import that ``__init__.py`` under a
    name taken from the checkout's folder: it fails when the folder is not an identifier
    (``wt-pack``: "attempted relative import with no known parent package") and otherwise
    imports a second copy of softlube under that name. The tests use the installed softlube.
    Registered as a plugin (not a conftest hook) because conftest hooks do not apply above
    tests/.
    """

    root = Path(__file__).resolve().parent.parent

    @pytest.hookimpl(tryfirst=True)
    def pytest_collect_directory(self, path, parent):
        if path == self.root:
            return pytest.Dir.from_parent(parent, path=path)
        return None


def pytest_configure(config):
    config.pluginmanager.register(_RootIsADirectory(), "softlube-root-is-a-directory")


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="run slow checks")
    parser.addoption(
        "--runsweep",
        action="store_true",
        default=False,
        help="run the sweep cases (the whole box grid)",
    )


def pytest_collection_modifyitems(config, items):
    skips = {
        "slow": (config.getoption("--runslow"), "slow check: run with --runslow"),
        "sweep": (config.getoption("--runsweep"), "sweep case: run with --runsweep"),
    }
    for item in items:
        for mark, (enabled, reason) in skips.items():
            if mark in item.keywords and not enabled:
                item.add_marker(pytest.mark.skip(reason=reason))


@pytest.fixture(autouse=True)
def _raise_on_fp_errors():
    old = np.seterr(all="raise", under="ignore")
    yield
    np.seterr(**old)


@pytest.fixture(scope="session")
def panel_solutions():
    return {k: n.solve(p, tol=1e-8) for k, p in PANEL.items()}
