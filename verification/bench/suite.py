"""``softlube bench``: the work-precision, scaling and stability-map benchmarks, written to disk.

    run_bench(out_dir, suites=("work-precision",), quick=False, smoke=False) -> dict

writes, under ``out_dir``:

* ``work_precision.json`` (rows, equal-accuracy ratios, references), ``work_precision.csv``
  (one row per scene, solver and tol: tol, wall_s, error, error_estimate, converged, failure)
  and ``work_precision_<scene>.png`` (wall time against true error);
* ``scaling.json``;
* ``stability_map.json``, ``stability_map.csv`` and ``stability_map.png``.

The CSVs are written after every finished scene (grid point), the last time with every
row, so an interrupted run keeps what it finished; the JSON, the ratios and the charts are
written at the end (the ratios are only meaningful within one run).

``quick`` runs a two-scene work-precision at tol 1e-3 and 1e-5 (under a minute on an idle
2-core machine); ``smoke`` one scene, one tol, three solvers (seconds; the tests run it so that
the benchmark code cannot rot). PNGs need matplotlib (the ``plots`` extra); without it the
JSON and CSV are still written and the result says so.
"""

from __future__ import annotations

import csv
import json
import math
import os
import time

from ...numerics import Params
from ...numerics.files import open_atomic
from . import scaling, stability_map, work_precision

__all__ = ["SUITES", "planned_steps", "run_bench"]

SUITES = ("work-precision", "scaling", "stability")
_WP_KEYS = (
    "scene",
    "lam",
    "alpha",
    "beta",
    "phase",
    "solver",
    "method",
    "model",
    "tol",
    "wall_s",
    "error",
    "error_estimate",
    "converged",
    "chosen_model",
    "reference",
    "failure",
)
_SM_KEYS = (
    "lam",
    "alpha",
    "beta",
    "method",
    "tol",
    "converged",
    "iterations",
    "wall_s",
    "error",
    "error_estimate",
    "failure_class",
    "failure",
)


def _clean(v):
    """JSON-safe: NaN/inf -> None (strict JSON has no NaN)."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    return v


def _write_json(path, data):
    with open_atomic(path) as f:
        json.dump(_clean(data), f, indent=1)


def _write_csv(path, rows, keys):
    with open_atomic(path, newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    return plt


def _wp_plan(quick, smoke):
    """(panel, tols, solvers) of the work-precision suite."""
    if smoke:
        return {"smooth_fast": Params(100.0, 0.1, 0.0)}, (1e-3,), ("newton", "rigid", "auto")
    if quick:
        solvers = ("newton", "bvp", "shooting", "rigid", "homogenised", "auto")
        return work_precision.QUICK_PANEL, work_precision.QUICK_TOLS, solvers
    return work_precision.PANEL, work_precision.TOLS, tuple(work_precision.SOLVERS)


def _sm_grid(quick, smoke):
    if smoke:
        return {"lam": (100.0,), "beta": (0.0,), "alpha": (0.5,)}
    return stability_map.QUICK_GRID if quick else stability_map.GRID


def planned_steps(suites, *, quick: bool = False, smoke: bool = False) -> int:
    """How many times :func:`run_bench` calls ``log``: once per work-precision scene, per
    stability grid point and for the scaling suite (a progress bar's total)."""
    n = 0
    if "work-precision" in suites:
        n += len(_wp_plan(quick, smoke)[0])
    if "scaling" in suites:
        n += 1
    if "stability" in suites:
        g = _sm_grid(quick, smoke)
        n += len(g["lam"]) * len(g["beta"]) * len(g["alpha"])
    return n


def _save_chart(fig, out_dir, name, fmt, dpi):
    path = os.path.join(out_dir, f"{name}.{fmt}")
    fig.savefig(path, format=fmt, dpi=dpi)
    return path


def _work_precision(out_dir, quick, smoke, log, fmt="png", dpi=110):
    panel, tols, solvers = _wp_plan(quick, smoke)
    csv_path = os.path.join(out_dir, "work_precision.csv")

    def scene_done(scene, rows):  # the CSV holds every finished scene (an interrupt keeps them)
        _write_csv(csv_path, rows, _WP_KEYS)
        log(f"work-precision: {scene} done")

    res = work_precision.run(panel, tols, solvers, progress=scene_done)
    _write_json(os.path.join(out_dir, "work_precision.json"), res)  # the CSV: scene_done
    charts = []
    plt = _pyplot()
    if plt is not None:
        for scene in panel:
            fig, ax = plt.subplots(figsize=(6.4, 4.6))
            work_precision.plot_scene(res["rows"], scene, ax=ax)
            fig.tight_layout()
            charts.append(_save_chart(fig, out_dir, f"work_precision_{scene}", fmt, dpi))
            plt.close(fig)
    res["charts"] = charts
    return res


def _stability(out_dir, quick, smoke, log, fmt="png", dpi=110):
    grid = _sm_grid(quick, smoke)
    csv_path = os.path.join(out_dir, "stability_map.csv")

    def point_done(p, rows):  # the CSV holds every finished grid point
        _write_csv(csv_path, rows, _SM_KEYS)
        log(f"stability: lam={p.lam:g} alpha={p.alpha:g} beta={p.beta:g}")

    rows = stability_map.run(grid, progress=point_done)
    res = {"rows": rows, "summary": stability_map.summary(rows), "grid": grid}
    _write_json(os.path.join(out_dir, "stability_map.json"), res)  # the CSV: point_done
    plt = _pyplot()
    res["charts"] = []
    if plt is not None:
        alphas, methods = grid["alpha"], stability_map.METHODS
        fig, axes = plt.subplots(
            len(alphas),
            len(methods),
            figsize=(4.6 * len(methods), 3.4 * len(alphas)),
            squeeze=False,
        )
        for i, a in enumerate(alphas):
            for j, m in enumerate(methods):
                stability_map.plot_map(rows, a, m, ax=axes[i][j])
        fig.tight_layout()
        res["charts"] = [_save_chart(fig, out_dir, "stability_map", fmt, dpi)]
        plt.close(fig)
    return res


def run_bench(
    out_dir: str,
    suites=("work-precision",),
    *,
    quick: bool = False,
    smoke: bool = False,
    log=lambda msg: None,
    fmt: str = "png",
    dpi: float = 110,
) -> dict:
    """Run the chosen suites, write their files to ``out_dir`` (charts as ``fmt``: png, pdf
    or svg, at ``dpi``); returns {suite: result}. ``log(message)`` is called
    :func:`planned_steps` times, after each scene, grid point and suite step."""
    bad = [s for s in suites if s not in SUITES]
    if bad:
        raise ValueError(f"suite must be one of {', '.join(SUITES)}, got {bad[0]!r}")
    os.makedirs(out_dir, exist_ok=True)
    out = {}
    t0 = time.perf_counter()
    if "work-precision" in suites:
        out["work-precision"] = _work_precision(out_dir, quick, smoke, log, fmt, dpi)
    if "scaling" in suites:
        res = scaling.run(quick=quick or smoke)
        _write_json(os.path.join(out_dir, "scaling.json"), res)
        out["scaling"] = res
        log("scaling: done")
    if "stability" in suites:
        out["stability"] = _stability(out_dir, quick, smoke, log, fmt, dpi)
    out["wall_s"] = time.perf_counter() - t0
    out["matplotlib"] = _pyplot() is not None
    return out
