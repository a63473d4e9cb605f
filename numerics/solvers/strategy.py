"""The one strategy every full model is solved by: start -> path -> retries -> refine ->
estimate -> Solution.

A model hands the strategy its :class:`StrategyHooks`; the strategy knows no equations
(full Sommerfeld: :mod:`softlube.numerics.solvers.full_hooks`; the cavitation model:
:mod:`softlube.numerics.solvers.cavitation`). Every number is a field of
:class:`~softlube.numerics.settings.SolverSettings`:

1. **start and path** (:meth:`StrategyHooks.follow_path`): from the model's rigid solution at
   lam0, the first of :func:`start_speeds`, along the model's continuation legs in beta and
   log lam to the target, on path meshes for ``kappa_tol_path``; or from a given Solution
   (:meth:`StrategyHooks.continue_from`), falling back to the rigid start;
2. **retries**: when a path fails, from the next start speed (where the pattern is a weaker
   perturbation of the rigid film), and last on the coarser path meshes of
   ``kappa_tol_path_retry`` (a fold cascade the finer meshes cannot pass), unless an attempt
   diagnosed a continuum of states (:class:`~softlube.numerics.errors.NonUniqueSolutionError`);
3. **to the target** (:meth:`StrategyHooks.to_target`): what the model does between the
   path and the refinement, at the target parameters exactly;
4. **refine and estimate**: remesh by equidistribution for kappa (:meth:`~StrategyHooks.remesh`)
   and re-solve; the mesh error by Richardson against the every-other-node mesh
   (:meth:`~StrategyHooks.coarse`), |Q_n - Q_n/2|/(2^q - 1) (the model's
   :attr:`~StrategyHooks.richardson_divisor`), plus the far-field truncation error, by re-solves on
   wider domains (:meth:`~StrategyHooks.truncation`); shrink the spacing and/or widen the domain
   until the sum is below ``estimate_safety`` tol;
5. **Solution** (:meth:`StrategyHooks.solution`): forces, the model's guards (a state that
   fails one is refused with its status), the path as data.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from ..errors import ConvergenceError, NonUniqueSolutionError, Status
from ..params import Params
from ..path import SolvePath
from ..relative_error import relative_scale
from ..settings import SolverSettings
from ..solution import Solution

__all__ = ["Estimate", "StrategyHooks", "kappa_for", "run_strategy", "start_speeds"]

log = logging.getLogger(__name__)


class StrategyHooks(Protocol):
    """What a model supplies to the strategy. ``state`` is the model's own (mesh, unknowns)
    pair, opaque to the strategy; ``ctx`` its bookkeeping of one attempt, with attributes
    ``iterations`` (Newton iterations spent), ``settings`` (replaced to widen the domain:
    ``x_hat``), ``steps`` and ``folds`` (the path as data).

    Attributes: ``settings`` (the caller's SolverSettings), ``richardson_divisor``
    (2^q - 1 of the mesh estimate, q the order seen by the refinement).

    Hooks:

    - ``context(path_tol)``: the bookkeeping of one attempt whose path meshes are built for
      ``path_tol``;
    - ``start_speeds(params)``: the rigid start speeds lam0, tried in turn;
    - ``follow_path(params, lam0, ctx)``: the rigid start at lam0 and the continuation legs
      to params; the state there;
    - ``continue_from(params, start, ctx)``: the path from a given Solution (called only
      when the caller gives one);
    - ``to_target(state, params, ctx, tol)``: the state at params exactly, ready for the
      refinement;
    - ``remesh(state, ctx, kappa, step_tol)``: the state re-solved on the mesh adapted to it
      for kappa;
    - ``coarse(state, ctx, step_tol)``: the state re-solved on the every-other-node mesh;
    - ``scalars(state, ctx)``: (c, h*, mu);
    - ``truncation(state, ctx, step_tol)``: a
      :class:`~softlube.numerics.solvers.truncation.TruncationEstimate`;
    - ``nodes(state)``: the mesh's node count;
    - ``stage(name)``: the model's name for a stage ("mesh refinement");
    - ``solution(state, params, ctx, estimate, path, t0)``: the Solution, after the
      model's guards; its wall_s is the time since t0 (the solve's start) when it is built,
      the guards included.
    """

    settings: SolverSettings
    richardson_divisor: float

    def context(self, path_tol: float): ...
    def start_speeds(self, params: Params) -> tuple[float, ...]: ...
    def follow_path(self, params: Params, lam0: float, ctx): ...
    def continue_from(self, params: Params, start: Solution, ctx): ...
    def to_target(self, state, params: Params, ctx, tol: float): ...
    def remesh(self, state, ctx, kappa: float, step_tol: float): ...
    def coarse(self, state, ctx, step_tol: float): ...
    def scalars(self, state, ctx) -> np.ndarray: ...
    def truncation(self, state, ctx, step_tol: float): ...
    def nodes(self, state) -> int: ...
    def stage(self, name: str) -> str: ...
    def solution(self, state, params: Params, ctx, estimate, path, t0: float): ...


@dataclass(frozen=True)
class Estimate:
    """The error estimate of the returned state: its sum ``error`` = ``mesh`` (Richardson)
    + ``truncation`` (far field), relative over (c, h*, mu), after ``rounds`` refinements."""

    error: float
    mesh: float
    truncation: float
    rounds: int


def kappa_for(tol: float, settings: SolverSettings) -> float:
    """The first mesh accuracy for tol: kappa = (2880 tol / kappa_nodes)^(1/5)."""
    return (2880.0 * tol / settings.kappa_nodes) ** 0.2


def start_speeds(params: Params, first: float, rigid_depth) -> tuple[float, ...]:
    """Start speeds tried in turn: ``first`` (lam0 = max(lam, the model's lam_rigid)), then,
    if the path from there fails, the speeds where the pattern is weaker against the rigid
    gap |c| = rigid_depth(lam): |beta|/2 = |c| and |beta|/2 = |c|/4 (those above 2 first).
    ``rigid_depth`` is given as its inverse, lam(|c|)."""
    weak = [rigid_depth(q * 0.5 * abs(params.beta)) for q in (1.0, 4.0)]
    return (first, *sorted({w for w in weak if w > 2.0 * first}))


def _attempts(hooks: StrategyHooks, params: Params, tol: float, start) -> list:
    """(start kind, lam0, path accuracy as a tol) of every attempt, in order."""
    st = hooks.settings
    path_tol = max(tol, st.kappa_tol_path)
    retry_tol = max(tol, st.kappa_tol_path_retry)
    speeds = hooks.start_speeds(params)
    attempts = [("solution", start.params.lam, path_tol)] if start is not None else []
    attempts += [("rigid", lam0, path_tol) for lam0 in speeds]
    if retry_tol > path_tol:  # the last resort: coarser path meshes (settings docstring)
        attempts.append(("rigid", speeds[0], retry_tol))
    return attempts


def _path(hooks: StrategyHooks, params: Params, tol: float, start):
    """Steps 1-2: each attempt in turn until one reaches params; (ctx, state, attempt,
    retries). Raises the first attempt's error (with what else was tried) if all fail."""
    attempts = _attempts(hooks, params, tol, start)
    path_tol = max(tol, hooks.settings.kappa_tol_path)
    retry_tol = max(tol, hooks.settings.kappa_tol_path_retry)
    spent, first_error, continuum, retries = 0, None, False, []
    for kind, lam0, a_tol in attempts:
        if a_tol == retry_tol != path_tol and continuum:
            continue  # a diagnosed continuum of states: no coarser path may step over it
        ctx = hooks.context(a_tol)
        try:
            if kind == "solution":
                state = hooks.continue_from(params, start, ctx)
            else:
                state = hooks.follow_path(params, lam0, ctx)
            ctx.iterations += spent
            return ctx, state, (kind, lam0, a_tol), tuple(retries)
        except ConvergenceError as exc:
            log.info("path from %s at lam0 = %.6g failed: %s", kind, lam0, exc.message)
            spent += ctx.iterations
            retries.append((lam0, exc.message))
            first_error = first_error or exc
            continuum = continuum or isinstance(exc, NonUniqueSolutionError)
    rigid = [f"{v:.3g}" for k, v, t in attempts[1:] if k == "rigid" and t == path_tol]
    also = f" (also tried starting at lam0 = {', '.join(rigid)})" if rigid else ""
    if retry_tol > path_tol and not continuum:
        also += f" (and the path on meshes for tol {retry_tol:g})"
    _raise_first(first_error, also, spent)


def _raise_first(first_error: ConvergenceError, also: str, spent: int):
    """The first attempt's error, with what else was tried and every attempt's iterations."""
    kw = dict(
        residual=first_error.residual,
        iterations=spent,
        params=first_error.params,
        stage=first_error.stage,
        status=first_error.status,
    )
    if isinstance(first_error, NonUniqueSolutionError):
        raise NonUniqueSolutionError(
            first_error.message + also, evidence=first_error.evidence, **kw
        )
    raise ConvergenceError(first_error.message + also, **kw)


def _refine(hooks: StrategyHooks, state, ctx, params: Params, tol: float) -> tuple:
    """Step 4: refinement rounds until the estimate is below estimate_safety tol; (state,
    Estimate). Raises ConvergenceError (Status.MESH_REFINEMENT) if it is not."""
    st = hooks.settings
    kappa = kappa_for(tol, st)
    step_tol = min(st.newton_step_tol, 1e-3 * tol)
    err = err_mesh = err_trunc = np.inf
    rounds = 0
    goal = st.estimate_safety * tol
    for rounds in range(1, st.max_refinements + 1):
        state = hooks.remesh(state, ctx, kappa, step_tol)
        q_f = hooks.scalars(state, ctx)
        q_c = hooks.scalars(hooks.coarse(state, ctx, step_tol), ctx)
        err_mesh = float((np.abs(q_f - q_c) / hooks.richardson_divisor / relative_scale(q_f)).max())
        trunc = hooks.truncation(state, ctx, step_tol)
        ctx.iterations += trunc.iterations
        err_trunc = trunc.estimate
        err = err_mesh + err_trunc  # the mesh and the far-field truncation errors add
        log.info(
            "refinement %d: %d nodes, x_hat %g, estimate %.2e = mesh %.2e + truncation "
            "%.2e (tol %.1e)",
            rounds,
            hooks.nodes(state),
            ctx.settings.x_hat,
            err,
            err_mesh,
            err_trunc,
            tol,
        )
        if err <= goal or hooks.nodes(state) > st.max_nodes:
            break
        if err_trunc > 0.5 * goal:  # the domain limits the accuracy: widen it (~X^-5 or faster)
            x_hat = ctx.settings.x_hat * min(4.0, max(1.5, (2.0 * err_trunc / goal) ** 0.2))
            ctx.settings = replace(ctx.settings, x_hat=x_hat)
        if err_mesh > 0.5 * goal:
            target = 0.8 * (goal - min(err_trunc, 0.5 * goal))
            kappa *= min(0.9, max(0.3, (target / err_mesh) ** 0.25))
    if not err <= goal:
        raise ConvergenceError(
            f"mesh refinement did not reach tol={tol:g} (estimate {err:.2e}: "
            f"mesh {err_mesh:.2e} + truncation {err_trunc:.2e}, "
            f"{hooks.nodes(state)} nodes, x_hat {ctx.settings.x_hat:g})",
            residual=err,
            iterations=ctx.iterations,
            params=params.to_dict(),
            stage=hooks.stage("mesh refinement"),
            status=Status.MESH_REFINEMENT,
        )
    return state, Estimate(err, err_mesh, err_trunc, rounds)


def run_strategy(
    hooks: StrategyHooks, params: Params, tol: float, *, start: Solution | None = None
) -> Solution:
    """Solve the model of ``hooks`` at params to tol by the strategy (module docstring)."""
    t0 = time.perf_counter()
    ctx, state, (kind, lam0, a_tol), retries = _path(hooks, params, tol, start)
    state = hooks.to_target(state, params, ctx, tol)
    state, estimate = _refine(hooks, state, ctx, params, tol)
    path = SolvePath(
        start=kind,
        start_lam=lam0,
        retries=retries,
        steps=tuple(ctx.steps),
        folds=tuple(ctx.folds),
        refinements=estimate.rounds,
        path_tol=a_tol,
    )
    return hooks.solution(state, params, ctx, estimate, path, t0)
