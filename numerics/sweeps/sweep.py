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
is the way past one machine. Tasks (:mod:`softlube.numerics.sweeps.point`) are pure functions
of picklable arguments and return their result to the client; only the client writes, so
the workers need no shared disk. The pool's workers ignore Ctrl-C and exit when the sweep's
process dies; an interrupted sweep stops them (:mod:`softlube.numerics.sweeps.pool`).

Store. With ``store=DIR`` every result is written as soon as it arrives, atomically, keyed by
params + (model, method, tol, version, solver settings) (:mod:`softlube.numerics.sweeps.store`).
A rerun skips the points whose record exists for the same key and recomputes nothing else; a
different tol, method or version is a different key, so a result computed with other
settings is never reused. Each record holds ``Solution.to_dict()`` plus the profile scalars
h_min, h_center = h(0) and p_max (the arrays are not stored). Failed points are recorded
with their error (type, message, ConvergenceError diagnostics) and are not retried on rerun
unless ``retry_failed=True``. The continuation path is not part of the key: a warm-started
solve agrees with a cold one to tol (tests/test_sweep.py).

Interruption: a KeyboardInterrupt (or the exception the command line raises for SIGTERM)
stops the workers of the pool the sweep owns before it goes on
(:func:`softlube.numerics.sweeps.pool.stop_pool`); every finished point is already stored.

Progress: a tqdm bar on stderr when tqdm is installed and stderr is a terminal
(``progress=True`` forces it, ``False`` silences it).
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import math
import numbers
import sys
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from ..params import Params, check_finite
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solve import METHODS, MODELS, TOL_RANGE
from .point import coarsened_start, solve_point
from .pool import InlineExecutor, make_executor, stop_pool
from .store import SweepStore, key_settings, point_key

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
            if isinstance(v, (str, bytes)):  # not iterated character by character
                raise ValueError(f"{name} must be a number or a list of numbers, got {v!r}")
            vals = (v,) if isinstance(v, numbers.Real) else tuple(v)
            if not vals:
                raise ValueError(f"{name} must list at least one value")
            object.__setattr__(self, name, tuple(check_finite(f"{name} values", x) for x in vals))

    def points(self) -> tuple[Params, ...]:
        return tuple(
            Params(*c) for c in itertools.product(self.lam, self.alpha, self.beta, self.phase)
        )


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
    if isinstance(grid, Iterable) and not isinstance(grid, (str, bytes)):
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


def _check_options(along, method, model, settings, workers) -> None:
    """ValueError/TypeError for a bad option, before any point is attempted."""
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


def _stored(st, keys, retry_failed) -> dict[str, dict]:
    """The records already in the store for these keys (failed ones unless retried)."""
    records = {}
    if st is not None:
        for k in set(keys):
            rec = st.read(k)
            if rec is not None and (rec["status"] == "ok" or not retry_failed):
                records[k] = rec
    return records


@dataclass
class _Run:
    """One sweep run's state: the points to solve, line by line, and what came back."""

    points: tuple
    keys: list
    settings: dict
    solve_args: tuple  # (tol, method, model, SolverSettings)
    lines: list  # indices of the points still to solve, by line
    store: SweepStore | None
    records: dict
    continuation: bool
    keep_solutions: bool
    bar: object = None
    solutions: dict = field(default_factory=dict)
    computed: int = 0

    def submit(self, pool, pending, li, pos, start) -> None:
        i = self.lines[li][pos]
        fut = pool.submit(solve_point, self.points[i], *self.solve_args, start)
        pending[fut] = (li, pos)

    def finish(self, i, outcome) -> None:
        """Record (and store) point i's outcome (solve_point's return value)."""
        status, result, error, start_label, sol = outcome
        rec = {
            "key": self.keys[i],
            "params": self.points[i].to_dict(),
            "settings": self.settings,
            "status": status,
            "result": result,
            "error": error,
            "start": start_label,
        }
        if self.store is not None:
            self.store.write(rec)
            rec = self.store.read(self.keys[i]) or rec
        self.records[self.keys[i]] = rec
        self.computed += 1
        if self.keep_solutions and sol is not None:
            self.solutions[self.points[i]] = sol
        if self.bar is not None:
            self.bar.update(1)

    def run(self, pool) -> None:
        """Solve every line: each point of a line from its neighbour's solution, the lines in
        parallel (one at a time on an inline executor, so that each result is written before
        the next point is solved: an interrupted serial run keeps its finished points)."""
        pending = {}  # future -> (line number, position in line)
        window = 1 if isinstance(pool, InlineExecutor) else len(self.lines)
        next_line = min(window, len(self.lines))
        for li in range(next_line):
            self.submit(pool, pending, li, 0, None)
        while pending:
            done, _ = cf.wait(list(pending), return_when=cf.FIRST_COMPLETED)
            for fut in done:
                li, pos = pending.pop(fut)
                outcome = fut.result()
                self.finish(self.lines[li][pos], outcome)
                if pos + 1 < len(self.lines[li]):
                    start = coarsened_start(outcome[4]) if self.continuation else None
                    self.submit(pool, pending, li, pos + 1, start)
                elif next_line < len(self.lines):
                    self.submit(pool, pending, next_line, 0, None)
                    next_line += 1


def _execute(run: _Run, executor, workers, progress) -> None:
    """Run ``run`` on the executor (the given one, or one owned here: stopped at once if the
    run is interrupted, so the points being computed are not waited for)."""
    if not run.lines:
        return
    run.bar = _progress_bar(sum(len(ln) for ln in run.lines), progress)
    pool, owned = make_executor(executor, workers, len(run.lines))
    try:
        run.run(pool)
    except BaseException:
        if owned:
            stop_pool(pool)
        raise
    finally:
        if run.bar is not None:
            run.bar.close()
    if owned:
        pool.shutdown(wait=True)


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

    An interrupted sweep stops the workers of the pool it owns (module docstring).
    """
    t0 = time.perf_counter()
    _check_options(along, method, model, settings, workers)
    tol = _checked_tol(tol)
    points = _as_points(grid)
    ks = key_settings(model, method, tol, settings)
    keys = [point_key(p.to_dict(), ks) for p in points]
    st = SweepStore(store) if store is not None else None
    records = _stored(st, keys, retry_failed)
    reused = len(records)
    lines = [[i for i in line if keys[i] not in records] for line in _lines(points, along)]
    solve_args = (tol, method, model, settings)
    run = _Run(points, keys, ks, solve_args, [ln for ln in lines if ln], st, records,
               continuation, keep_solutions)  # fmt: skip
    _execute(run, executor, workers, progress)
    ordered = tuple(records[k] for k in dict.fromkeys(keys))
    return SweepResult(
        records=ordered,
        computed=run.computed,
        reused=reused,
        failed=sum(r["status"] != "ok" for r in ordered),
        wall_s=time.perf_counter() - t0,
        solutions=run.solutions,
    )
