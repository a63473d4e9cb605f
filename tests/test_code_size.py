"""Functions of one job, modules of one concept: no function in the package over
MAX_FUNCTION_LINES lines, no module over MAX_MODULE_LINES lines; and every module of
``softlube.numerics`` named in its package's layer table (the package docstring) and in the
tree of numerics/NOTES.md, so that a reader of either sees the whole folder.

The package is what the wheel installs: the root ``__init__``/``__main__`` and the folders
asymptotics, numerics, verification and cli. A function's length is its span in the source
from its first decorator to its last line (docstring included); a nested function counts
in its own right and inside its parent. The allowlists name today's offenders with the
reason each is still long; an entry that no longer exceeds its limit fails the test too, so
the lists only shrink.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

import softlube

MAX_FUNCTION_LINES = 80
MAX_MODULE_LINES = 400
PACKAGE_DIRS = ("asymptotics", "numerics", "verification", "cli")
ROOT = Path(softlube.__file__).resolve().parent

#: (module path relative to the package root, function name) -> why it is still long
LONG_FUNCTIONS: dict = {}

#: module path relative to the package root -> why it is still long
LONG_MODULES: dict = {}


def _modules():
    yield from (ROOT / name for name in ("__init__.py", "__main__.py") if (ROOT / name).exists())
    for folder in PACKAGE_DIRS:
        yield from sorted((ROOT / folder).rglob("*.py"))


def _function_spans(tree: ast.AST):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
            yield node.name, node.lineno, node.end_lineno - first + 1


def measure():
    """(long functions {(path, name): (line, length)}, long modules {path: lines})."""
    functions, modules = {}, {}
    for path in _modules():
        rel = path.relative_to(ROOT).as_posix()
        source = path.read_text(encoding="utf-8")
        lines = len(source.splitlines())
        if lines > MAX_MODULE_LINES:
            modules[rel] = lines
        for name, line, length in _function_spans(ast.parse(source, filename=str(path))):
            if length > MAX_FUNCTION_LINES:
                key = (rel, name)
                functions[key] = max(
                    functions.get(key, (line, 0)), (line, length), key=lambda t: t[1]
                )
    return functions, modules


def test_the_scan_sees_the_package():
    names = {p.relative_to(ROOT).as_posix() for p in _modules()}
    assert "numerics/solve.py" in names and "cli/app.py" in names, sorted(names)[:10]
    assert not any(n.startswith(("tests/", "benchmarks/")) for n in names)


def test_the_scan_measures_spans():
    tree = ast.parse("@dec\ndef f(x):\n    '''doc'''\n\n    return x\n\n\ndef g():\n    pass\n")
    assert {name: length for name, _, length in _function_spans(tree)} == {"f": 5, "g": 2}


def _listing(rows) -> str:
    return "; ".join(rows)


def test_no_function_over_the_limit():
    functions, _ = measure()
    new = sorted((k, v) for k, v in functions.items() if k not in LONG_FUNCTIONS)
    rows = [f"{p}:{line} {n} ({length} lines)" for (p, n), (line, length) in new]
    assert not new, f"functions over {MAX_FUNCTION_LINES} lines (split them): {_listing(rows)}"
    stale = sorted(k for k in LONG_FUNCTIONS if k not in functions)
    assert not stale, (
        f"no longer over {MAX_FUNCTION_LINES} lines: remove from LONG_FUNCTIONS: {stale}"
    )


def test_no_module_over_the_limit():
    _, modules = measure()
    new = sorted((k, v) for k, v in modules.items() if k not in LONG_MODULES)
    rows = [f"{p} ({n} lines)" for p, n in new]
    assert not new, f"modules over {MAX_MODULE_LINES} lines (split them): {_listing(rows)}"
    stale = sorted(k for k in LONG_MODULES if k not in modules)
    assert not stale, f"no longer over {MAX_MODULE_LINES} lines: remove from LONG_MODULES: {stale}"


def _packages(root: Path):
    yield root
    yield from sorted(p.parent for p in root.rglob("__init__.py") if p.parent != root)


def _listed(doc: str, name: str) -> bool:
    """``name`` opens an unindented line of the table, alone or in a comma list (``a, b``;
    ``folder/``); the descriptions below it are indented."""
    item = r"[\w/]+"
    pattern = rf"^(?:{item},\s*)*{re.escape(name)}/?(?:,|\s|$)"
    return any(re.match(pattern, line) for line in doc.splitlines())


@pytest.mark.parametrize(
    "package",
    [p.relative_to(ROOT).as_posix() for p in _packages(ROOT / "numerics")],
)
def test_every_module_is_in_its_package_layer_table(package):
    folder = ROOT / package
    doc = ast.get_docstring(ast.parse((folder / "__init__.py").read_text(encoding="utf-8"))) or ""
    names = [m.stem for m in folder.glob("*.py") if m.stem != "__init__"]
    names += [d.name for d in folder.iterdir() if (d / "__init__.py").exists()]
    missing = sorted(n for n in names if not _listed(doc, n))
    assert not missing, f"softlube.{package.replace('/', '.')}'s docstring does not list {missing}"


def test_every_module_is_in_the_notes_tree():
    notes = Path(__file__).resolve().parents[1] / "numerics" / "NOTES.md"
    tree = notes.read_text(encoding="utf-8").split("```")[1]  # the Layers section's tree
    modules = [p for p in (ROOT / "numerics").rglob("*.py") if p.name != "__init__.py"]
    assert len(modules) > 40
    missing = sorted(
        p.relative_to(ROOT).as_posix()
        for p in modules
        if not re.search(rf"(^|[\s,]){re.escape(p.name)}([\s,]|$)", tree, re.MULTILINE)
    )
    assert not missing, f"numerics/NOTES.md's layer tree does not list {missing}"
