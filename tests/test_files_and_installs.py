"""Files softlube writes, and installs it cannot write to.

- Every writer that renames a temporary over its output creates the temporary under a new,
  random name (O_EXCL): the kind of hole, closed in every module (an AST scan), and the
  writers the issue named, each with a symlink planted at its old predictable name.
- A read-only install with a read-only HOME: numba finds no place for its cache ("cannot
  cache function '_leaf'" at import); softlube then compiles without one and runs.
"""

import ast
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np

from softlube import numerics as n

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_DIRS = ("numerics", "asymptotics", "verification", "cli")
RANDOM_NAME = ("mkstemp", "O_EXCL", "uuid", "open_atomic")


def _functions_that_rename():
    for folder in PACKAGE_DIRS:
        for path in sorted((ROOT / folder).rglob("*.py")):
            tree = ast.parse(path.read_text())
            for node in ast.walk(tree):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    src = ast.get_source_segment(path.read_text(), node) or ""
                    if "os.replace(" in src or ".replace(tmp" in src or "os.rename(" in src:
                        yield f"{path.relative_to(ROOT)}:{node.name}", src


def test_every_rename_over_an_output_starts_from_a_random_o_excl_temporary():
    found = dict(_functions_that_rename())
    assert len(found) >= 4  # open_atomic, the store's writer and mover, the constants cache
    bad = [name for name, src in found.items() if not any(k in src for k in RANDOM_NAME)]
    assert bad == [], f"temporary with a predictable name in {bad}"
    # and nothing builds the old predictable names any more
    for folder in PACKAGE_DIRS:
        for path in (ROOT / folder).rglob("*.py"):
            text = path.read_text()
            assert ".tmp{os.getpid()}" not in text and 'f"{path}.tmp"' not in text, path


def _plant(target: Path, old_name: str) -> Path:
    victim = target.parent / f"victim-{old_name}.txt"
    victim.write_text("precious")
    (target.parent / old_name).symlink_to(victim)
    return victim


def test_profile_writer_never_follows_a_planted_symlink(tmp_path):
    from softlube.cli.profile import write_profile

    sol = n.solve(n.Params(2.0, 0.1, 0.0), tol=1e-4)
    for name in ("p.csv", "p.npz"):
        out = tmp_path / name
        victim = _plant(out, f".{name}.tmp{os.getpid()}")
        sidecar = _plant(tmp_path / f"{name}.json", f".{name}.json.tmp{os.getpid()}")
        write_profile(out, sol, version="test")
        assert victim.read_text() == "precious" and sidecar.read_text() == "precious"
        assert out.stat().st_size > 100
        for f in tmp_path.iterdir():
            f.unlink()


def test_report_and_figure_data_writers_never_follow_a_planted_symlink(tmp_path):
    from softlube.verification import report
    from softlube.verification.bench import suite
    from softlube.verification.figures import paper

    victim = _plant(tmp_path / "records.json", f".records.json.tmp{os.getpid()}")
    report.write_report([], tmp_path, figures=False)
    assert victim.read_text() == "precious" and (tmp_path / "records.json").read_text() == "[]"
    for writer, name, old in (
        (lambda p: paper._write_json(p, {"a": 1}), "f.json", "f.json.tmp"),
        (lambda p: paper._write_csv(p, [{"a": 1}]), "f.csv", "f.csv.tmp"),
        (lambda p: suite._write_json(p, {"a": 1}), "b.json", "b.json.tmp"),
        (lambda p: suite._write_csv(p, [{"a": 1}], ["a"]), "b.csv", "b.csv.tmp"),
    ):
        victim.unlink()
        victim = _plant(tmp_path / name, old)
        writer(tmp_path / name)
        assert victim.read_text() == "precious", name
        assert (tmp_path / name).read_text().strip(), name


_NO_CACHE_LOCATOR = textwrap.dedent("""
    # numba's view of a read-only install with a read-only HOME: no locator can place a cache
    import numba.core.caching as caching
    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # renamed in numba 0.61
    impl._locator_classes = []
    import numpy as np
    from softlube.numerics.discretisation import kernels
    assert type(kernels._leaf._cache).__name__ == "NullCache"  # compiled, not cached
    print(kernels.pairwise_sum(np.arange(1000.0)))
""")


def test_no_numba_cache_locator_falls_back_to_no_cache():
    r = subprocess.run(
        [sys.executable, "-c", _NO_CACHE_LOCATOR],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert float(r.stdout) == float(np.arange(1000.0).sum())
