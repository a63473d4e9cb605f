"""Stability map: which method converges where, over a (lam, beta) grid at a few alpha.

For each grid point and method (newton, bvp, shooting of the full model) at one tolerance:
converged or not, iterations, wall time, true error (against the newton solve at 1e-3 tol,
when newton converged; the error of newton itself against bvp) and, where it fails, how:
the ConvergenceError's stage (stiffness / no bracket / outer iteration for shooting;
continuation, mesh refinement, node limits for newton; solve_bvp's own failure, and note
that solve_bvp starts from the newton solution at tol 1e-4, so it cannot converge where newton
fails). Shooting gets an evaluation budget per integration (``max_fev``) and a wall budget per
point so the map finishes; a budget hit is reported as such.

:func:`plot_map` draws one panel per (alpha, method): a marker per point, coloured by
outcome (ok / failure class). matplotlib is imported lazily; ``ax=None`` makes a figure.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...numerics import ConvergenceError, Params, solve
from ...numerics.crosscheck.shooting import solve_shooting
from ...numerics.errors import Status
from ...numerics.relative_error import max_relative_error

__all__ = ["GRID", "QUICK_GRID", "classify", "plot_map", "run", "summary"]

GRID = {
    "lam": (1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3),
    "beta": (0.0, 0.5, 2.0, 8.0),
    "alpha": (0.1, 0.5),
}
QUICK_GRID = {"lam": (0.1, 100.0), "beta": (0.0, 2.0), "alpha": (0.5,)}
METHODS = ("newton", "bvp", "shooting")


#: failure class per ConvergenceError status (the failure tables' column)
FAILURE_CLASS = {
    Status.STIFF: "stiffness",
    Status.NO_BRACKET: "no bracket",
    Status.OUTER_ITERATION: "outer iteration on c",
    Status.INNER_ITERATION: "shooting on h*",
    Status.RTOL_FLOOR: "rtol floor",
    Status.SINGULAR_JACOBIAN: "singular Jacobian",
    Status.NODE_LIMIT: "node limit",
    Status.ITERATION_BUDGET: "iteration budget",
    Status.ARCLENGTH_LOST: "continuation (fold)",
    Status.ARCLENGTH_RUNAWAY: "continuation (fold)",
    Status.ARCLENGTH_STEPS: "continuation (fold)",
    Status.ARCLENGTH_LANDING: "continuation (fold)",
    Status.CONTINUATION_STALL: "continuation",
    Status.CONTINUATION_RANGE: "continuation",
    Status.BVP: "solve_bvp",
    Status.TRUNCATION: "solve_bvp",
    Status.MESH_REFINEMENT: "mesh refinement",
    Status.NON_UNIQUE: "no unique steady state",
    Status.INADMISSIBLE_GUESS: "Newton",
    Status.NON_FINITE_STEP: "Newton",
    Status.LINE_SEARCH: "Newton",
    Status.NEWTON_ITERATIONS: "Newton",
}


def classify(exc: ConvergenceError) -> str:
    """A short failure class from a ConvergenceError's status (:data:`FAILURE_CLASS`)."""
    return FAILURE_CLASS.get(exc.status, "other")


def _one(params, method, tol, max_fev, wall_budget):
    t0 = time.perf_counter()
    try:
        if method == "shooting":
            s = solve_shooting(params, tol, max_fev=max_fev)
        else:
            s = solve(params, tol=tol, method=method)
    except ConvergenceError as exc:
        return None, time.perf_counter() - t0, exc
    dt = time.perf_counter() - t0
    return s, dt, None


def run(
    grid=None,
    tol: float = 1e-6,
    methods=METHODS,
    *,
    max_fev: int = 200_000,
    wall_budget: float = 120.0,
    progress=None,
) -> list[dict]:
    """Rows {lam, alpha, beta, method, converged, iterations, wall_s, error, failure_class,
    failure}. ``wall_budget``: shooting is not attempted at smaller lam (same alpha, beta)
    once a shooting solve took longer than this (row failure_class "skipped").
    ``progress(params, rows)`` is called after each grid point with every row so far."""
    grid = GRID if grid is None else grid
    rows = []
    for alpha in grid["alpha"]:
        for beta in grid["beta"]:
            skip_shoot = None
            for lam in sorted(grid["lam"], reverse=True):
                params = Params(lam, alpha, beta)
                sols = {}
                for method in methods:
                    row = {"lam": lam, "alpha": alpha, "beta": beta, "method": method, "tol": tol}
                    if method == "shooting" and skip_shoot:
                        rows.append(
                            {
                                **row,
                                "converged": False,
                                "iterations": 0,
                                "wall_s": math.nan,
                                "error": math.nan,
                                "failure_class": "skipped",
                                "failure": skip_shoot,
                            }
                        )
                        continue
                    s, dt, exc = _one(params, method, tol, max_fev, wall_budget)
                    sols[method] = s
                    if method == "shooting" and dt > wall_budget:
                        skip_shoot = f"not run: shooting took {dt:.0f} s at lam = {lam:g}"
                    rows.append(
                        {
                            **row,
                            "converged": s is not None,
                            "iterations": s.iterations if s else exc.iterations,
                            "wall_s": dt,
                            "error": math.nan,
                            "error_estimate": s.error_estimate if s else math.nan,
                            "failure_class": "" if s else classify(exc),
                            "failure": "" if s else f"{exc.stage}: {exc.message}",
                        }
                    )
                ref = sols.get("newton")
                for r in rows[-len(methods) :]:
                    m = r["method"]
                    other = sols.get("bvp") if m == "newton" else ref
                    if sols.get(m) is not None and other is not None:
                        r["error"] = max_relative_error(other, sols[m])
                        bound = 10.0 * (sols[m].error_estimate + other.error_estimate)
                        if r["error"] > max(bound, 10.0 * tol):
                            # both converged to within their estimates, to different answers:
                            # another steady state (check it by starting newton there)
                            r["failure_class"] = "other steady state"
                            r["failure"] = (
                                f"converged to a different solution: error "
                                f"{r['error']:.2e} against the reference, estimates "
                                f"{sols[m].error_estimate:.1e} and "
                                f"{other.error_estimate:.1e}"
                            )
                if progress:
                    progress(params, rows)
    return rows


def summary(rows: list[dict]) -> dict:
    """Per method: points converged / total and the failure classes with counts."""
    out = {}
    for m in sorted({r["method"] for r in rows}):
        rs = [r for r in rows if r["method"] == m]
        fails = {}
        for r in rs:
            if not r["converged"]:
                fails[r["failure_class"]] = fails.get(r["failure_class"], 0) + 1
        errs = [r["error"] for r in rs if r["converged"] and np.isfinite(r["error"])]
        out[m] = {
            "converged": sum(r["converged"] for r in rs),
            "total": len(rs),
            "failures": fails,
            "max_error": max(errs) if errs else math.nan,
        }
    return out


_COLORS = {
    "ok": "tab:green",
    "stiffness": "tab:red",
    "no bracket": "tab:orange",
    "outer iteration on c": "tab:purple",
    "shooting on h*": "tab:pink",
    "skipped": "lightgrey",
    "continuation (fold)": "tab:brown",
    "continuation": "tab:olive",
    "singular Jacobian": "black",
    "solve_bvp": "tab:blue",
    "node limit": "tab:cyan",
    "iteration budget": "darkred",
    "rtol floor": "gold",
    "mesh refinement": "navy",
    "other": "grey",
    "other steady state": "magenta",
}


def plot_map(rows: list[dict], alpha: float, method: str, ax=None):
    """One (alpha, method) panel: a cell per (lam, beta) grid point, coloured by outcome,
    with the iteration count written in it. Returns ax."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(4.6, 3.4))
    rs = [r for r in rows if r["alpha"] == alpha and r["method"] == method]
    lams = sorted({r["lam"] for r in rs})
    betas = sorted({r["beta"] for r in rs})
    seen = set()
    for r in rs:
        cls = r["failure_class"] or ("ok" if r["converged"] else "other")
        if r["converged"] and not r["failure_class"]:
            cls = "ok"
        i, j = lams.index(r["lam"]), betas.index(r["beta"])
        ax.scatter(
            i,
            j,
            s=420,
            color=_COLORS.get(cls, "grey"),
            marker="s",
            label=None if cls in seen else cls,
            edgecolors="k",
            linewidths=0.4,
        )
        seen.add(cls)
        ax.annotate(
            str(r["iterations"]),
            (i, j),
            fontsize=6,
            ha="center",
            va="center",
            color="white" if cls not in ("skipped", "rtol floor") else "black",
        )
    ax.set_xticks(range(len(lams)), [f"{v:g}" for v in lams], fontsize=7)
    ax.set_yticks(range(len(betas)), [f"{v:g}" for v in betas], fontsize=7)
    ax.set_xlim(-0.6, len(lams) - 0.4)
    ax.set_ylim(-0.6, len(betas) - 0.4)
    ax.set_xlabel("lam")
    ax.set_ylabel("beta")
    ax.set_title(f"{method}, alpha = {alpha:g} (numbers: iterations)", fontsize=9)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0), markerscale=0.4)
    return ax
