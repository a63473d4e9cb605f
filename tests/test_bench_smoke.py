"""The benchmarks run (smoke mode: one scene, one tol, seconds) so that they cannot rot.

Checks structure and internal consistency, never timings: every row has the fields the
JSON contract names, a converged newton row has a finite error against the bvp reference
that is below its tol, and the files are written.
"""

import csv
import json
import math

import pytest

from softlube.cli import main
from softlube.numerics import Params
from softlube.verification.bench import work_precision
from softlube.verification.bench.suite import run_bench


def test_bench_smoke_cli_json(tmp_path, capsys):
    assert main(["bench", "--smoke", "--suite", "all", "--out", str(tmp_path), "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    rows = d["work_precision"]
    assert rows and all({"tol", "wall_s", "error", "converged"} <= set(r) for r in rows)
    newton = [r for r in rows if r["solver"] == "newton"]
    assert newton and all(r["converged"] and r["error"] <= r["tol"] for r in newton)
    for name in (
        "work_precision.json",
        "work_precision.csv",
        "scaling.json",
        "stability_map.json",
        "stability_map.csv",
    ):
        assert (tmp_path / name).is_file(), name
    assert d["stability_summary"]["newton"]["converged"] == 1
    assert d["scaling"]["per_step"]["rows"]


def test_equal_accuracy_ratio_interpolates_in_log_log():
    """Two power-law curves t = a e^-k: the ratio at equal error is exact."""
    rows = []
    for solver, a in (("newton", 1.0), ("other", 8.0)):
        for e in (1e-3, 1e-6, 1e-9):
            rows.append(
                {
                    "scene": "s",
                    "solver": solver,
                    "converged": True,
                    "error": e,
                    "wall_s": a * e**-0.25,
                }
            )
    (r,) = work_precision.equal_accuracy_ratios(rows)
    assert r["solver"] == "other"
    assert r["ratios"] and all(math.isclose(q, 8.0, rel_tol=1e-12) for q in r["ratios"])


def test_bench_rejects_unknown_suite(tmp_path):
    with pytest.raises(ValueError, match="suite"):
        run_bench(str(tmp_path), ("speed",))


def test_interrupted_work_precision_keeps_its_finished_scenes(tmp_path, monkeypatch):
    """The CSV is rewritten after each scene: a run stopped in its second scene leaves the
    first scene's rows on disk (the solves are stubbed: this checks the writing only)."""
    from softlube.verification.bench import suite as bench

    scenes = {"first": Params(100.0, 0.1, 0.0), "second": Params(5.0, 0.1, 0.0)}

    def fake_scene(name, params, tols, solvers, refs, time_budget):
        if name == "second":
            raise KeyboardInterrupt
        return [{"scene": name, "solver": "newton", "tol": 1e-3, "converged": True}]

    monkeypatch.setattr(work_precision, "QUICK_PANEL", scenes)
    stub = {"solution": None, "wall_s": 0.0, "failure": "stub", "tol": 1e-11}
    monkeypatch.setattr(work_precision, "references", lambda p: {"newton": stub, "bvp": stub})
    monkeypatch.setattr(work_precision, "run_scene", fake_scene)
    with pytest.raises(KeyboardInterrupt):
        bench.run_bench(str(tmp_path), ("work-precision",), quick=True)
    rows = list(csv.DictReader(open(tmp_path / "work_precision.csv")))
    assert [(r["scene"], r["solver"], r["converged"]) for r in rows] == [
        ("first", "newton", "True")
    ]
    assert not (tmp_path / "work_precision.json").exists()
