"""Every derivation notebook (jupytext percent-format .py) runs as a plain script."""

import runpy
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("*.py"))


def test_notebooks_exist():
    assert len(NOTEBOOKS) >= 6


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(path, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", str(tmp_path / "cache"))
    text = path.read_text()
    assert "# %% [markdown]" in text and "format_name: percent" in text
    runpy.run_path(str(path), run_name="__main__")
