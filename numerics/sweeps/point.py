"""One sweep task: solve a point from its neighbour's solution, never raising for a failed
solve (the failure is recorded and the sweep goes on).

A task is a pure function of picklable arguments that returns its result to the client
(only the client writes the store), so it runs unchanged in a process pool or on a Dask
cluster.
"""

from __future__ import annotations

import dataclasses
import traceback

import numpy as np

from ..errors import ConvergenceError
from ..params import Params
from ..settings import SolverSettings
from ..solve import solve

__all__ = ["coarsened_start", "profile_scalars", "solve_point"]


def _error_record(exc: BaseException) -> dict:
    err = {"type": type(exc).__name__, "message": getattr(exc, "message", None) or str(exc)}
    if isinstance(exc, ConvergenceError):
        err["diagnostics"] = exc.diagnostics()
    else:
        err["traceback"] = "".join(traceback.format_exception(exc))[-4000:]
    return err


def solve_point(
    params: Params, tol: float, method: str, model: str, settings: SolverSettings, start=None
):
    """One sweep task: solve ``params`` from ``start`` (the neighbour's Solution, or None;
    :func:`solve` falls back to its own start if that path fails), never raising for a failed
    solve. Returns (status, result dict | None, error dict | None, start label,
    Solution | None)."""
    label = "cold" if start is None else "neighbour"
    try:
        sol = solve(params, tol=tol, method=method, model=model, start=start, settings=settings)
    except Exception as exc:  # recorded, not dropped: the sweep goes on
        return "failed", None, _error_record(exc), label, None
    return "ok", {**sol.to_dict(), **profile_scalars(sol)}, None, label, sol


def profile_scalars(sol) -> dict:
    """Scalars of the profile kept with each record (the arrays are not stored): h_min =
    min h, h_center = h(0) (:meth:`Solution.film_at`), p_max = max p, at the solution's nodes."""
    h, p = np.asarray(sol.h), np.asarray(sol.p)
    return {
        "h_min": float(h.min()),
        "h_center": sol.film_at(0.0),
        "p_max": float(p.max()),
    }


def coarsened_start(sol):
    """The neighbour's solution on every other node (ends kept), as the start of the next
    point. ``solve`` first re-solves the start on its own nodes; the neighbour's mesh is
    refined to the user's tol, finer than the path needs, so re-solving there costs more than
    the iterations it saves (benchmarks/sweep_continuation.py, tol 1e-7, a 10-point lam line at
    alpha = 0.1, least of 3: CPU s full-mesh start / coarsened / independent = 0.70 / 0.30 /
    0.58 at beta = 1 and 1.71 / 0.85 / 4.26 at beta = 4). The answer is unchanged: the target is
    refined to tol either way."""
    if sol is None or sol.x is None or np.size(sol.x) < 7:
        return sol
    k = np.arange(0, sol.x.size, 2)
    if k[-1] != sol.x.size - 1:
        k = np.append(k, sol.x.size - 1)
    return dataclasses.replace(
        sol,
        x=sol.x[k],
        p=sol.p[k],
        h=sol.h[k],
        cumulative_drag_values=None,
        cumulative_lift_values=None,
    )
