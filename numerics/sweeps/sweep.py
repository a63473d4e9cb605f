"""Parameter sweeps: continuation along lines of the grid, any Executor, a resumable store.

``sweep(grid, executor=None, store=DIR, tol=1e-8)`` solves the full problem

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

at every point of ``grid`` (a :class:`Grid` of lam, alpha, beta, phase lists, a dict of them,
or an iterable of :class:`Params`).

Lines. The points are grouped into lines along ``along`` ("lam", ordered from fast to slow,
the direction the solver's own continuation runs; or "beta", ordered by increasing beta):
the points sharing the other three parameters. Within a line each point is solved starting
from its neighbour's solution (``solve(..., start=previous)``; if that path fails, solve
falls back to its own start). Lines run in parallel: each point is one task, and the next
point of a line is submitted when its neighbour finishes.

Executors. Any ``concurrent.futures.Executor``: a process pool by default (``workers``
processes, the CPU count by default; ``workers=1`` runs in this process); a Dask
``distributed.Client`` works unchanged (it is used through ``client.get_executor()``), which
is the way past one machine. Tasks are pure functions of picklable arguments and return
their result to the client; only the client writes, so the workers need no shared disk.

Store. With ``store=DIR`` every result is written as soon as it arrives, atomically, keyed by
params + (model, method, tol, version, solver settings) (:mod:`softlube.numerics.sweeps.store`). A rerun skips the points whose
record exists for the same key and recomputes nothing else; a different tol, method or
version is a different key, so a result computed with other settings is never reused.
Each record holds ``Solution.to_dict()`` plus the profile scalars h_min, h_center = h(0) and
p_max (the arrays are not stored). Failed points are recorded with their error (type,
message, ConvergenceError diagnostics)
and are not retried on rerun unless ``retry_failed=True``. The continuation path is not part
of the key: a warm-started solve agrees with a cold one to tol (tests/test_sweep.py).

Progress: a tqdm bar on stderr when tqdm is installed and stderr is a terminal
(``progress=True`` forces it, ``False`` silences it).
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import itertools
import json
import math
import os
import sys
import time
import traceback
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import ConvergenceError
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solve import METHODS, MODELS, TOL_RANGE, solve
from .store import SweepStore, point_key

__all__ = ["Grid", "InlineExecutor", "SweepResult", "load_dataframe", "load_records", "sweep"]

_AXES = ("lam", "alpha", "beta", "phase")


@dataclass(frozen=True)
class Grid:
    """The product lam x alpha x beta x phase of value lists (each a tuple of floats)."""

    lam: tuple
    alpha: tuple
    beta: tuple = (0.0,)
    phase: tuple = (0.0,)

    def __post_init__(self):
        for name in _AXES:
            v = getattr(self, name)
            vals = (v,) if isinstance(v, (int, float)) else tuple(v)
            if not vals:
                raise ValueError(f"{name} must list at least one value")
            object.__setattr__(self, name, tuple(float(x) for x in vals))

    def points(self) -> tuple[Params, ...]:
        return tuple(
            Params(*c) for c in itertools.product(self.lam, self.alpha, self.beta, self.phase)
        )


class InlineExecutor(cf.Executor):
    """Runs each task at submit time in this process (``workers=1``; debugging)."""

    def submit(self, fn, /, *args, **kwargs):
        fut = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:
            fut.set_exception(exc)
        return fut


@dataclass(frozen=True)
class SweepResult:
    """Records of every grid point (in grid order), and what this run did.

    records: sealed store records (dicts), one per distinct point; computed: points solved (or
    attempted) in this run; reused: taken from the store; failed: records with status
    "failed" (this run's or reused); wall_s: this run's wall time;
    solutions: {Params: Solution} of the points solved in this run (``keep_solutions=True``)."""

    records: tuple
    computed: int
    reused: int
    failed: int
    wall_s: float
    solutions: dict = field(default_factory=dict, repr=False, compare=False)

    def rows(self) -> list[dict]:
        """One flat dict per point: params, settings, status, result scalars, error."""
        return [_flatten(r) for r in self.records]

    def to_dataframe(self):
        """The rows as a pandas DataFrame (requires pandas)."""
        return _dataframe(self.rows())

    def plot(self, ax=None, *, x: str | None = None, y: str = "mu"):
        """``y`` (a result scalar: mu, c, h_star, h_min, ...) against ``x`` (default: the
        first of lam, alpha, beta, phase that varies) with one line per value of
        the other parameters (:func:`softlube.numerics.plotting.plot_sweep`: log axes for
        lam and for a positive y spanning more than a decade, failed points marked).
        Returns the matplotlib Axes; ``ax=None`` makes a new figure."""
        from ..plotting import plot_sweep

        rows = self.rows()
        if x is None:
            x = next((k for k in _AXES if len({r[k] for r in rows}) > 1), "lam")
        return plot_sweep(rows, ax, x=x, y=y)


def _flatten(rec: dict) -> dict:
    row = {
        **rec["params"],
        **rec["settings"],
        "status": rec["status"],
        "start": rec.get("start"),
        "key": rec["key"],
    }
    if rec.get("result"):
        row.update({k: v for k, v in rec["result"].items() if k not in row})
    if rec.get("error"):
        row["error"] = f"{rec['error']['type']}: {rec['error']['message']}"
    return row


def _dataframe(rows):
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("to_dataframe needs pandas: pip install pandas") from None
    return pd.DataFrame(rows)


def load_records(store) -> list[dict]:
    """The flat rows (see :meth:`SweepResult.rows`) of every verified record in ``store``."""
    return [_flatten(r) for r in SweepStore(store).records()]


def load_dataframe(store):
    """:func:`load_records` as a pandas DataFrame (requires pandas)."""
    return _dataframe(load_records(store))


def _as_points(grid) -> tuple[Params, ...]:
    if isinstance(grid, Grid):
        return grid.points()
    if isinstance(grid, Mapping):
        unknown = set(grid) - set(_AXES)
        if unknown:
            raise ValueError(f"grid keys must be among {', '.join(_AXES)}, got {sorted(unknown)}")
        return Grid(**grid).points()
    if isinstance(grid, Iterable):
        pts = tuple(grid)
        bad = [p for p in pts if not isinstance(p, Params)]
        if bad:
            raise TypeError(f"grid must hold Params, got {type(bad[0]).__name__}")
        return pts
    raise TypeError(
        f"grid must be a Grid, a dict of value lists or Params, got {type(grid).__name__}"
    )


def _lines(points, along: str) -> list[list[int]]:
    """Indices of ``points`` grouped by the other three parameters, each group ordered along
    ``along`` (lam: decreasing; beta: increasing); duplicates dropped."""
    others = [a for a in _AXES if a != along]
    groups: dict[tuple, dict[float, int]] = {}
    for i, p in enumerate(points):
        groups.setdefault(tuple(getattr(p, a) for a in others), {}).setdefault(getattr(p, along), i)
    reverse = along == "lam"
    return [[g[v] for v in sorted(g, reverse=reverse)] for g in groups.values()]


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
    min h, h_center = h(0) (interpolated), p_max = max p, at the solution's nodes."""
    x, h, p = np.asarray(sol.x), np.asarray(sol.h), np.asarray(sol.p)
    return {
        "h_min": float(h.min()),
        "h_center": float(np.interp(0.0, x, h)),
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


def settings_digest(settings: SolverSettings) -> str:
    """SHA-256 (16 hex digits) of the solver settings' field values: part of the key."""
    body = json.dumps(dataclasses.asdict(settings), sort_keys=True, default=repr)
    return hashlib.sha256(body.encode()).hexdigest()[:16]


def _progress_bar(total, progress):
    if progress is False:
        return None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None
    if progress is None and not sys.stderr.isatty():
        return None
    return tqdm(total=total, unit="pt", desc="sweep", file=sys.stderr)


def _checked_tol(tol) -> float:
    """tol as a float in TOL_RANGE (as solve checks it), before any point is attempted: bad
    input is a ValueError, not a grid of failed records."""
    lo, hi = TOL_RANGE
    try:
        t = float(tol)
    except (TypeError, ValueError):
        t = math.nan
    if not lo <= t <= hi:
        raise ValueError(f"tol must be a number in [{lo:g}, {hi:g}], got {tol!r}")
    return t


def _executor(executor, workers, n_tasks):
    """(executor, owned): the given one (a Dask Client through get_executor()), or a new one."""
    if executor is not None:
        if not isinstance(executor, cf.Executor) and hasattr(executor, "get_executor"):
            return executor.get_executor(), False
        if not hasattr(executor, "submit"):
            raise TypeError(
                f"executor must be a concurrent.futures.Executor, got {type(executor).__name__}"
            )
        return executor, False
    n = workers or os.cpu_count() or 1
    if n == 1 or n_tasks <= 1:
        return InlineExecutor(), True
    return cf.ProcessPoolExecutor(max_workers=min(n, n_tasks)), True


def sweep(
    grid,
    executor=None,
    store=None,
    tol: float = 1e-8,
    method: str = "newton",
    *,
    model: str = "full",
    settings: SolverSettings = DEFAULT_SETTINGS,
    along: str = "lam",
    continuation: bool = True,
    workers: int | None = None,
    progress=None,
    retry_failed: bool = False,
    keep_solutions: bool = False,
) -> SweepResult:
    """Solve every point of ``grid``; see the module docstring.

    Parameters
    ----------
    grid : Grid | dict | iterable of Params
    executor : concurrent.futures.Executor | distributed.Client | None
        None: a process pool of ``workers`` processes (in-process when ``workers == 1``).
    store : path | None
        Directory of the result store (created); None keeps results in memory only.
    tol, method, model, settings
        As for :func:`softlube.solve`; part of every point's key (settings by a digest).
    along : {"lam", "beta"}
        The continuation direction of each line.
    continuation : bool
        Start each point from its neighbour's solution (default); False solves every point
        independently (the same answers to tol; for comparison).
    retry_failed : bool
        Recompute points recorded as failed (default: keep their record).
    keep_solutions : bool
        Return the full Solutions of the points solved in this run in ``.solutions``.
    """
    t0 = time.perf_counter()
    if along not in ("lam", "beta"):
        raise ValueError(f"along must be 'lam' or 'beta', got {along!r}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    models = [name for name, spec in MODELS.items() if not spec.reduced]
    if model not in models:
        raise ValueError(f"model must be one of {', '.join(models)}, got {model!r}")
    if not isinstance(settings, SolverSettings):
        raise TypeError(f"settings must be a SolverSettings, got {type(settings).__name__}")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    tol = _checked_tol(tol)
    from ... import __version__

    key_settings = {
        "model": model,
        "method": method,
        "tol": tol,
        "version": __version__,
        "solver_settings": settings_digest(settings),
    }
    points = _as_points(grid)
    keys = [point_key(p.to_dict(), key_settings) for p in points]
    st = SweepStore(store) if store is not None else None
    records: dict[str, dict] = {}
    if st is not None:
        for k in set(keys):
            rec = st.read(k)
            if rec is not None and (rec["status"] == "ok" or not retry_failed):
                records[k] = rec
    reused = len(records)
    todo_lines = [[i for i in line if keys[i] not in records] for line in _lines(points, along)]
    todo_lines = [ln for ln in todo_lines if ln]
    n_todo = sum(len(ln) for ln in todo_lines)
    bar = _progress_bar(n_todo, progress)
    solutions, computed = {}, 0
    pool, owned = _executor(executor, workers, len(todo_lines)) if n_todo else (None, False)
    finished = False
    try:
        pending = {}  # future -> (line number, position in line)

        def submit(li, pos, start):
            i = todo_lines[li][pos]
            fut = pool.submit(solve_point, points[i], tol, method, model, settings, start)
            pending[fut] = (li, pos)

        # An inline executor runs a task inside submit(): start one line at a time there, so
        # each result is written before the next point is solved (an interrupted serial run
        # keeps its finished points). A pool gets every line at once.
        window = 1 if isinstance(pool, InlineExecutor) else len(todo_lines)
        next_line = min(window, len(todo_lines))
        for li in range(next_line):
            submit(li, 0, None)
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for fut in done:
                li, pos = pending.pop(fut)
                i = todo_lines[li][pos]
                status, result, error, start_label, sol = fut.result()
                rec = {
                    "key": keys[i],
                    "params": points[i].to_dict(),
                    "settings": key_settings,
                    "status": status,
                    "result": result,
                    "error": error,
                    "start": start_label,
                }
                if st is not None:
                    st.write(rec)
                    rec = st.read(keys[i]) or rec
                records[keys[i]] = rec
                computed += 1
                if keep_solutions and sol is not None:
                    solutions[points[i]] = sol
                if bar is not None:
                    bar.update(1)
                if pos + 1 < len(todo_lines[li]):
                    submit(li, pos + 1, coarsened_start(sol) if continuation else None)
                elif next_line < len(todo_lines):
                    submit(next_line, 0, None)
                    next_line += 1
        finished = True
    finally:
        if bar is not None:
            bar.close()
        if owned and pool is not None:  # interrupted: do not wait for the running points
            pool.shutdown(wait=finished, cancel_futures=True)
    ordered = tuple(records[k] for k in dict.fromkeys(keys))
    failed = sum(r["status"] != "ok" for r in ordered)
    return SweepResult(
        records=ordered,
        computed=computed,
        reused=reused,
        failed=failed,
        wall_s=time.perf_counter() - t0,
        solutions=solutions,
    )
