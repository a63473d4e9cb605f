"""Packaging: import direction, and softlube as users get it (wheel, editable install, sdist).

The repository root is the package ``softlube``; the folders numerics/, asymptotics/ and
verification/ install as softlube.numerics, .asymptotics, .verification (pyproject
``package-dir``). These tests prove that mapping from outside the checkout:

- import direction, by an AST scan of every module (numerics imports neither verification
  nor asymptotics; asymptotics imports no numerics; nothing imports the bare top-level names
  ``numerics``, ``asymptotics``, ``verification``, which belong to other distributions);
- a wheel built from the checkout, installed with ``pip --target``, imported in a subprocess
  whose cwd is outside the checkout;
- the editable install of the running test environment, from outside the checkout;
- the sdist carries what its own tests need (MANIFEST.in).

Building needs setuptools>=77 and ``build`` in the running environment (the ``test`` extra).
The wheel/sdist builds run from a copy of the checkout's sources, so they never write build/ or
*.egg-info into the working tree and no stale build/lib file can leak into the wheel.
Measured cost (``pytest tests/test_packaging.py --durations=6``, 2 shared cores): 9-19 s wall,
about 6 s CPU, spent in subprocesses (the one-off wheel and sdist builds, and interpreters
that import numpy/scipy); under the ~20 s bar, so nothing here is marked slow.
"""

import ast
import json
import os
import re
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SUBPACKAGES = ("numerics", "asymptotics", "verification", "cli")
# Directories that hold generated files, never sources (venvs, build output, caches).
GENERATED = {
    ".git",
    ".venv",
    ".ci-venv",
    "build",
    "dist",
    "__pycache__",
    ".pytest_cache",
    ".hypothesis",
    ".ruff_cache",
    "results",
}


def source_files(folder: Path, pattern: str = "*.py") -> list[Path]:
    """Files under ``folder`` matching ``pattern``, skipping generated directories."""
    return sorted(
        p
        for p in folder.rglob(pattern)
        if not GENERATED.intersection(p.relative_to(ROOT).parts)
        and not any(part.endswith(".egg-info") for part in p.parts)
    )


def version_in_source() -> str:
    """``__version__`` as written in the root __init__.py (the one version source)."""
    for node in ast.parse((ROOT / "__init__.py").read_text()).body:
        if isinstance(node, ast.Assign) and [t.id for t in node.targets] == ["__version__"]:
            return node.value.value
    raise AssertionError("no __version__ = '...' in the root __init__.py")


# ---------------------------------------------------------------------------------------------
# Import direction (static: every import statement, including those inside functions)


def imported_modules(source: str, module: str, is_package: bool) -> set[str]:
    """Absolute names of the modules that ``source`` (the code of ``module``) imports.

    Relative imports are resolved against the package; ``from X import name`` yields X and
    X.name (name may be a submodule); ``importlib.import_module("...")`` with a literal (or an
    f-string of the form ``f".{name}"`` relative to ``__name__``) counts too. A dynamic import
    the scan cannot resolve is returned as ``"<dynamic>"`` so that it fails loudly.
    """
    package = module if is_package else module.rpartition(".")[0]

    def resolve(name: str, level: int) -> str:
        if level == 0:
            return name
        parts = package.split(".")
        if level - 1 >= len(parts):
            raise ValueError(f"relative import beyond the top level in {module}")
        base = ".".join(parts[: len(parts) - (level - 1)])
        return f"{base}.{name}" if name else base

    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = resolve(node.module or "", node.level)
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names if alias.name != "*")
        elif (
            isinstance(node, ast.Call)
            and node.args
            and getattr(node.func, "attr", getattr(node.func, "id", None))
            in ("import_module", "__import__")
        ):
            arg = node.args[0]
            if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                name = arg.value
                level = len(name) - len(name.lstrip("."))
                found.add(resolve(name[level:], level))
            elif (
                isinstance(arg, ast.JoinedStr)
                and isinstance(arg.values[0], ast.Constant)
                and arg.values[0].value == "."
                and len(node.args) > 1
                and getattr(node.args[1], "id", None) == "__name__"
            ):
                found.add(f"{module}.<submodule>")  # f".{x}" relative to itself: stays inside
            else:
                found.add("<dynamic>")
    return found


def violations(source: str, module: str, is_package: bool = False) -> list[str]:
    """The import-direction rules broken by ``source`` (the code of ``module``)."""
    forbidden = ["numerics", "asymptotics", "verification", "<dynamic>"]  # bare names
    if module.startswith("softlube.numerics"):
        forbidden += ["softlube.verification", "softlube.asymptotics", "softlube.cli"]
    if module.startswith("softlube.asymptotics"):
        forbidden += ["softlube.numerics", "softlube.cli"]
    if module.startswith("softlube.verification"):
        forbidden += ["softlube.cli"]  # the command line sits above every layer
    return sorted(
        f"{module} imports {name}"
        for name in imported_modules(source, module, is_package)
        for bad in forbidden
        if name == bad or name.startswith(bad + ".")
    )


def package_modules() -> dict[str, tuple[Path, bool]]:
    """Every module of the package: dotted name -> (file, is_package)."""
    mods = {"softlube": (ROOT / "__init__.py", True)}
    for path in sorted(ROOT.glob("*.py")):  # the root's own modules (__main__, physical)
        if path.name != "__init__.py":
            mods[f"softlube.{path.stem}"] = (path, False)
    for sub in SUBPACKAGES:
        for path in source_files(ROOT / sub):
            rel = path.relative_to(ROOT).with_suffix("").parts
            is_pkg = rel[-1] == "__init__"
            mods[".".join(("softlube", *(rel[:-1] if is_pkg else rel)))] = (path, is_pkg)
    return mods


@pytest.mark.parametrize(
    "source, module, expected",
    [
        # planted bad imports: each must be flagged
        (
            "from ...asymptotics import constants",
            "softlube.numerics.discretisation.mesh",
            "softlube.asymptotics",
        ),
        (
            "from ... import verification",
            "softlube.numerics.discretisation.mesh",
            "softlube.verification",
        ),
        ("import softlube.cli.app", "softlube.numerics.discretisation.mesh", "softlube.cli.app"),
        ("from ..cli import output", "softlube.verification.report", "softlube.cli.output"),
        ("from ...cli.solve import run", "softlube.asymptotics.x.y", "softlube.cli.solve"),
        ("from softlube import asymptotics", "softlube.numerics", "softlube.asymptotics"),
        (
            "def f():\n    from ..numerics import solve",
            "softlube.asymptotics.constants",
            "softlube.numerics",
        ),
        (
            "import importlib\nimportlib.import_module('softlube.numerics.discretisation.mesh')",
            "softlube.asymptotics",
            "softlube.numerics.discretisation.mesh",
        ),
        ("import numerics", "softlube.cli.app", "numerics"),
        ("from asymptotics.constants import constants_table", "softlube", "asymptotics.constants"),
        (
            "import importlib\nimportlib.import_module(name)",
            "softlube.numerics.discretisation.mesh",
            "<dynamic>",
        ),
    ],
)
def test_scanner_flags_planted_bad_imports(source, module, expected):
    is_pkg = module in ("softlube", "softlube.numerics", "softlube.asymptotics")
    assert any(v.endswith(f"imports {expected}") for v in violations(source, module, is_pkg))


@pytest.mark.parametrize(
    "source, module",
    [
        (
            "from .params import Params\nfrom . import mesh as meshing",
            "softlube.numerics.solvers.newton",
        ),
        (
            "from ..numerics import solve\nfrom ..asymptotics import constants",
            "softlube.cli.app",
        ),
        ("import importlib\nimportlib.import_module(f'.{name}', __name__)", "softlube.asymptotics"),
        ("import numpy as np\nimport sympy as sp", "softlube.asymptotics.averages"),
    ],
)
def test_scanner_passes_allowed_imports(source, module):
    assert violations(source, module, module.count(".") < 2) == []


def test_import_direction():
    mods = package_modules()
    # the scan covers every module of every subpackage (it cannot silently scan nothing)
    for sub in SUBPACKAGES:
        assert f"softlube.{sub}" in mods, f"{sub}/__init__.py not found"
    assert sum(m.startswith("softlube.numerics.") for m in mods) >= 10
    assert sum(m.startswith("softlube.asymptotics.") for m in mods) >= 5
    bad = [v for m, (path, is_pkg) in mods.items() for v in violations(path.read_text(), m, is_pkg)]
    assert bad == []


# Scripts allowed to break the rule below, with exactly what they may do and why.
EXEMPT = {
    # loads the *pre-0.2* tree (top-level numerics) for the before/after comparison
    "benchmarks/compare_trees.py": {"imports numerics", "edits sys.path"},
    # import the zone-shooting reference, which is test code (tests/references/, not installed)
    "benchmarks/cavitation_box_check.py": {"edits sys.path"},
    "benchmarks/cavitation_zone_landscape.py": {"edits sys.path"},
}


@pytest.mark.parametrize("folder", ["tests", "benchmarks", "notebooks"])
def test_scripts_import_softlube_not_bare_names_nor_edit_sys_path(folder):
    files = source_files(ROOT / folder)
    assert files, f"no .py files under {folder}/"
    found = {}
    for path in files:
        text = path.read_text()
        kinds = {v.partition(" ")[2] for v in violations(text, f"{folder}.{path.stem}")}
        kinds |= {
            "edits sys.path"
            for node in ast.walk(ast.parse(text))
            if isinstance(node, ast.Attribute)
            and node.attr == "path"
            and getattr(node.value, "id", None) == "sys"
        }
        rel = str(path.relative_to(ROOT))
        if kinds or rel in EXEMPT:
            found[rel] = kinds
    # exemptions are exact: nothing more, and dropped when no longer needed
    assert found == {k: v for k, v in EXEMPT.items() if k.startswith(folder + "/")}


def test_repository_root_is_collected_as_a_directory(request):
    # tests/conftest.py keeps pytest from importing the root __init__.py as a test package
    above = [
        c
        for c in request.node.listchain()
        if getattr(c, "path", None) == ROOT and not isinstance(c, pytest.Session)
    ]
    assert above and all(type(c) is pytest.Dir for c in above), above


# ---------------------------------------------------------------------------------------------
# Built artefacts: wheel and sdist, from a copy of the checkout's sources

# setuptools and build report deprecations as "SetuptoolsDeprecationWarning: ..." (pip -v) or
# "WARNING ..." (python -m build); distutils' lower-case "warning: byte-compiling is disabled"
# comes from PYTHONDONTWRITEBYTECODE in the environment, not from our configuration.
WARNING = re.compile(r"\w+Warning\b|^WARNING\b", re.MULTILINE)


def run(cmd, cwd, env=None, timeout=300):
    r = subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )
    assert r.returncode == 0, f"{cmd} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}"
    return r


@pytest.fixture(scope="module")
def source_copy(tmp_path_factory):
    dest = tmp_path_factory.mktemp("pkg") / "src"
    shutil.copytree(
        ROOT,
        dest,
        ignore=lambda d, names: [
            n for n in names if n in GENERATED or n.endswith((".egg-info", ".pyc"))
        ],
    )
    return dest


@pytest.fixture(scope="module")
def wheel(source_copy):
    out = source_copy.parent / "dist"
    r = run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "-v",
            ".",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            str(out),
        ],
        cwd=source_copy,
    )
    (whl,) = out.glob("softlube-*.whl")
    return whl, r.stdout + r.stderr


@pytest.fixture(scope="module")
def wheel_site(wheel):
    site = wheel[0].parent.parent / "site"
    run(
        [sys.executable, "-m", "pip", "install", "--no-deps", "--target", str(site), str(wheel[0])],
        cwd=site.parent,
    )
    return site


@pytest.fixture(scope="module")
def sdist(source_copy):
    out = source_copy.parent / "sdist"
    r = run(
        [sys.executable, "-m", "build", "--sdist", "--no-isolation", "--outdir", str(out), "."],
        cwd=source_copy,
    )
    (tgz,) = out.glob("softlube-*.tar.gz")
    return tgz, r.stdout + r.stderr


def test_wheel_build_has_no_setuptools_warnings(wheel):
    assert WARNING.findall(wheel[1]) == [], wheel[1]


def test_wheel_holds_only_softlube(wheel):
    whl, _ = wheel
    version = version_in_source()
    assert whl.name == f"softlube-{version}-py3-none-any.whl"
    info = f"softlube-{version}.dist-info/"
    names = zipfile.ZipFile(whl).namelist()
    assert [n for n in names if not n.startswith(("softlube/", info))] == []
    # every module of the checkout is in the wheel under its softlube.* name, and nothing else
    expected = {"softlube/" + str(p.relative_to(ROOT)) for p, _ in package_modules().values()}
    assert {n for n in names if n.endswith(".py")} == expected
    # and besides the modules only py.typed and the verification's reference table (no sdist
    # extras such as NOTES.md as package data)
    assert {n for n in names if n.startswith("softlube/")} - expected == {
        "softlube/py.typed",
        "softlube/verification/reference_table.json",
    }
    assert f"{info}licenses/LICENSE" in names
    z = zipfile.ZipFile(whl)
    assert z.read(f"{info}top_level.txt").decode().split() == ["softlube"]
    meta = z.read(f"{info}METADATA").decode()
    for line in (
        "License-Expression: MIT",
        "Requires-Python: >=3.11",
        f"Version: {version}",
        "Provides-Extra: test",
        "Provides-Extra: notebooks",
        "Provides-Extra: dev",
    ):
        assert line in meta.splitlines(), line
    assert "softlube = softlube.cli:main" in z.read(f"{info}entry_points.txt").decode()


# Run in a subprocess, cwd outside the checkout: where softlube comes from, that it solves,
# and that no bare top-level numerics/asymptotics/verification is importable.
SMOKE = """
import importlib.metadata, importlib.util, json, sys
import softlube, softlube.asymptotics, softlube.cli.app
s = softlube.solve(softlube.Params(1.0, 0.1, 0.0), tol=1e-6)
print(json.dumps({
    "files": [m.__file__ for m in (softlube, softlube.numerics, softlube.asymptotics,
                                   softlube.verification)],
    "version": softlube.__version__, "c": s.c, "mu": s.mu, "load": s.load,
    "error_estimate": s.error_estimate,
    "bare": {name: importlib.util.find_spec(name) is not None
             for name in ("numerics", "asymptotics", "verification")},
    "direct_url": importlib.metadata.distribution("softlube").read_text("direct_url.json"),
    "dist_root": str(importlib.metadata.distribution("softlube").locate_file("")),
    "meta_path": [(lambda t: t.__module__ + "." + t.__qualname__)(
        f if isinstance(f, type) else type(f)) for f in sys.meta_path],
}))
"""


def clean_env(pythonpath: str | None) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if pythonpath is not None:
        env["PYTHONPATH"] = pythonpath
        # A copy installed elsewhere has no numba cache: its first solve would compile the
        # kernels afresh (~8.5 s; the wheel smoke took 16.9 s with it, 4.8 s without). What is
        # tested here is where the files come from; the loops run as plain Python (the same
        # source, same answer) and their compiled path is what every other solve tests.
        env["NUMBA_DISABLE_JIT"] = "1"
    return env


def smoke(cwd: Path, pythonpath: str | None, where: Path | None = None) -> dict:
    """Run SMOKE; check it; ``where`` is where softlube must come from (None: from the
    distribution's own record, an editable install pointing at this checkout)."""
    out = json.loads(run([sys.executable, "-c", SMOKE], cwd=cwd, env=clean_env(pythonpath)).stdout)
    if where is None:
        direct = json.loads(out["direct_url"] or "{}")
        if direct.get("dir_info", {}).get("editable"):
            # it must point at this checkout, or every test here tests other code
            where = Path(direct["url"].removeprefix("file://"))
            assert where.resolve() == ROOT, direct["url"]
        else:  # a regular install (e.g. tests run from an unpacked sdist): check that one
            where = Path(out["dist_root"]) / "softlube"
    for f in out["files"]:
        assert Path(f).resolve().is_relative_to(where.resolve()), (f, where)
    assert out["bare"] == {"numerics": False, "asymptotics": False, "verification": False}
    # a smooth cylinder solved to tol 1e-6 (load balance 4/3 is imposed exactly by the scheme)
    assert out["error_estimate"] < 1e-6 and abs(out["load"] - 4 / 3) < 1e-10
    assert out["mu"] > 0 and out["version"] == version_in_source()
    return out


def reported_version(cmd: list[str], cwd: Path, pythonpath: str | None) -> list[str]:
    return run([*cmd, "--version"], cwd=cwd, env=clean_env(pythonpath)).stdout.split()


def test_wheel_install_works_from_outside_the_checkout(wheel_site, tmp_path):
    out = smoke(tmp_path, str(wheel_site), where=wheel_site)
    # The test environment's own editable install puts setuptools' finder on sys.meta_path
    # (from its .pth); it sits after PathFinder, so the PYTHONPATH copy is found first and the
    # finder never shadows it. Checked, not assumed: the files above are in the --target dir,
    # and here the order.
    editable = [i for i, f in enumerate(out["meta_path"]) if "__editable__" in f]
    path_finder = out["meta_path"].index("_frozen_importlib_external.PathFinder")
    assert all(i > path_finder for i in editable), out["meta_path"]


@pytest.mark.parametrize("how", ["python -m softlube", "console script"])
def test_wheel_install_reports_its_version(wheel_site, tmp_path, how):
    cmd = (
        [sys.executable, "-m", "softlube"]
        if how == "python -m softlube"
        else [str(wheel_site / "bin" / "softlube")]
    )
    assert version_in_source() in reported_version(cmd, tmp_path, str(wheel_site))


def test_test_environment_install_works_from_outside_the_checkout(tmp_path):
    smoke(tmp_path, None)


def test_test_environment_install_reports_its_version(tmp_path):
    cmd = [sys.executable, "-m", "softlube"]
    assert version_in_source() in reported_version(cmd, tmp_path, None)


def test_sdist_build_has_no_setuptools_warnings(sdist):
    assert WARNING.findall(sdist[1]) == [], sdist[1]


def test_sdist_carries_what_its_tests_need(sdist):
    tgz, _ = sdist
    top = f"softlube-{version_in_source()}/"
    names = {n.removeprefix(top) for n in tarfile.open(tgz).getnames()}
    needed = {
        str(p.relative_to(ROOT))
        for p in (
            *[p for p, _ in package_modules().values()],
            *source_files(ROOT / "tests"),
            *source_files(ROOT / "notebooks"),
            *source_files(ROOT / "benchmarks"),
            ROOT / "numerics" / "NOTES.md",
        )
    }
    needed |= {"pyproject.toml", "MANIFEST.in", "LICENSE", "README.md", "py.typed", ".ci/run"}
    missing = sorted(needed - names)
    assert missing == [], f"the sdist lacks {missing}: add them to MANIFEST.in"
    junk = sorted(n for n in names if GENERATED.intersection(n.split("/")) or n.endswith(".pyc"))
    assert junk == [], f"the sdist carries generated files {junk}"
