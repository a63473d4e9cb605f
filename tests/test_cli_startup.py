"""Start-up: ``softlube --version`` and every ``--help`` import neither numpy nor the solvers;
the CLI's choice lists are the library's; the top-level namespace holds only softlube's names.

What is tested is which modules load (deterministic), not a time: the times themselves are a
ratio measured by ``python benchmarks/startup.py``.
"""

import json
import subprocess
import sys

import pytest

import softlube
from softlube.cli import names

HEAVY = ("numpy", "scipy", "numba", "sympy", "matplotlib", "softlube.numerics")

PROBE = """
import json, sys
from softlube.cli import main
try:
    main(sys.argv[1:])
except SystemExit:
    pass
print(json.dumps(sorted(m for m in sys.modules if m.split(".")[0] in
      ("numpy", "scipy", "numba", "sympy", "matplotlib") or m.startswith("softlube.numerics"))),
      file=sys.stderr)
"""


@pytest.mark.parametrize(
    "argv",
    [
        ["--version"],
        ["--help"],
        *[
            [c, "--help"]
            for c in ("solve", "dry", "constants", "sweep", "figures", "verify", "fit")
        ],
        ["bench", "--help"],
    ],
)
def test_version_and_help_load_no_numerics(argv):
    r = subprocess.run(
        [sys.executable, "-c", PROBE, *argv], capture_output=True, text=True, check=True
    )
    assert r.stdout.strip(), "nothing printed"
    loaded = json.loads(r.stderr.strip().splitlines()[-1])
    assert loaded == [], f"{' '.join(argv)} imported {loaded[:5]}"


def _valid_names(call) -> tuple[str, ...]:
    """The names the library lists in its ValueError for an unknown one."""
    with pytest.raises(ValueError) as info:
        call()
    text = str(info.value)
    return tuple(s.strip() for s in text.split("one of ", 1)[1].split(", got")[0].split(","))


def test_cli_choices_are_the_library_lists():
    from softlube.verification.bench.suite import SUITES
    from softlube.verification.figures.paper import FIGURES

    p = softlube.Params(1.0, 0.1, 0.0)
    assert names.MODELS == _valid_names(lambda: softlube.solve(p, model="?"))
    assert names.METHODS == _valid_names(lambda: softlube.solve(p, method="?"))
    assert names.FIGURES == tuple(FIGURES)
    assert names.BENCH_SUITES == tuple(SUITES)


def test_public_namespace_holds_only_softlube_names():
    public = {n for n in dir(softlube) if not n.startswith("_")}
    assert public == {n for n in softlube.__all__ if not n.startswith("_")}
    assert not {"sys", "importlib", "annotations"} & set(vars(softlube))
    for name in softlube.__all__:
        assert getattr(softlube, name) is not None, name
    with pytest.raises(AttributeError, match="no attribute 'sys'"):
        softlube.sys  # noqa: B018
