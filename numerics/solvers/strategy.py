"""The full fixed-load solver: adaptive Hermite-Simpson + Newton with continuation.

Solves, for given (lam, alpha, beta, phase), the model's equations (full Sommerfeld by
default, :mod:`softlube.numerics.models.full_sommerfeld`)::

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

for p(x), c and h* together (see :mod:`softlube.numerics.discretisation.hermite_simpson` for the discrete system and
:mod:`softlube.numerics.models.far_field` for the closure of the truncated domain [-X, X],
X = x_hat sqrt(max(1, |c| + |beta|/2))).

Strategy (no user guess needed; every number is a field of
:class:`~softlube.numerics.settings.SolverSettings`):

1. start at lam0 = max(lam, lam_rigid) from the rigid small-deformation solution
   p = (lam |c|^(-3/2)/6) P0(x/|c|^(1/2)), P0 = -2X/(1+X^2)^2, h* = 4|c|/3,
   |c| = (pi lam^2/128)^(2/7), which is inside Newton's basin there; if steps 1-3 fail,
   they are retried from the larger start speeds of :func:`start_speeds`, where the
   pattern is a weaker perturbation of the rigid film. With ``start`` (a solution at
   other lam, beta, same alpha and phase) the path begins there instead, and falls back
   to the rigid start if it fails;
2. switch the pattern on by continuation in beta at lam0, where it is weakest;
3. continue in log lam to the target with the pattern present;
   both continuations use a tangent predictor, adaptive steps and, where natural steps
   stall (turning points), pseudo-arclength (:mod:`softlube.numerics.solvers.continuation`, :mod:`softlube.numerics.solvers.arclength`);
   the mesh is re-adapted after each step;
4. refinement: remesh by equidistributing the error indicator (:mod:`softlube.numerics.discretisation.adaptation`),
   re-solve, and estimate the error as the sum of the mesh error, by Richardson against
   the every-other-node mesh (|Q_n - Q_n/2|/15, 4th order), and the far-field truncation
   error, by a re-solve on the mesh extended to a wider domain (:mod:`softlube.numerics.solvers.truncation`);
   shrink the spacing and/or widen the domain until the sum is below ``estimate_safety`` tol.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import replace

import numpy as np

from ..discretisation import adaptation
from ..discretisation.forces import forces_and_cumulative, friction
from ..discretisation.hermite_simpson import System, pack, unpack
from ..errors import ConvergenceError, NonUniqueSolutionError, Status
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from ..path import SolvePath
from ..relative_error import relative_scale
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solution import Solution
from .branch import BETA, LOG_LAM, Context, half_width, remesh, solve_on
from .continuation import natural_continuation
from .truncation import truncation_estimate

__all__ = ["solve_newton", "start_speeds"]

log = logging.getLogger(__name__)


def _rigid_start(params: Params, st: SolverSettings, model: Model) -> tuple[System, np.ndarray]:
    lam = params.lam
    ac = (math.pi * lam * lam / 128.0) ** (2.0 / 7.0)
    c = -ac
    w = math.sqrt(ac)
    X = half_width(c, 0.0, st.x_hat)
    s = np.linspace(-1.0, 1.0, st.rigid_nodes)
    x = X * np.sinh(st.rigid_grading * s) / math.sinh(st.rigid_grading)
    Xs = x / w
    p = (lam * ac**-1.5 / 6.0) * (-2.0 * Xs / (1.0 + Xs**2) ** 2)
    return System.build(x, params, model), pack(p, c, 4.0 * ac / 3.0)


def _kappa(tol: float, st: SolverSettings) -> float:
    return (2880.0 * tol / st.kappa_nodes) ** 0.2


def _scalars(system: System, z):
    """(c, h*, mu): what the error estimate compares."""
    return np.array([z[-1], z[1], friction(system.mesh, z, system.params, system.model)])


def _follow_path(params: Params, lam0: float, ctx: Context):
    """Steps 1-3: the rigid start at lam0, the pattern switched on in beta at lam0, then
    down in log lam to params.lam. Returns (system, z) at params."""
    cur = Params(lam0, params.alpha, 0.0, params.phase)
    log.info("rigid start at lam0 = %.6g", lam0)
    system, zg = _rigid_start(cur, ctx.settings, ctx.model)
    system, z = solve_on(system, zg, ctx, "rigid start")
    system, z = remesh(system, z, ctx, "rigid start")
    if params.beta != 0.0:
        # the pattern mesh: the indicator of the smooth solution (its mesh) at the target
        # parameters, so the floor and the weak-pattern test see beta
        x_new = adaptation.adapted_nodes(
            System(system.mesh, params, ctx.model), z, ctx.kappa, system.mesh.x[-1], ctx.settings
        )
        system, z = solve_on(
            system.on(x_new), adaptation.interpolate_solution(system, z, x_new), ctx, "pattern mesh"
        )
        system, z = natural_continuation(system, z, params.beta, BETA, ctx)
    if params.lam < lam0:
        system, z = natural_continuation(system, z, params.lam, LOG_LAM, ctx)
    return system, z


def _continue_from(params: Params, start: Solution, ctx: Context):
    """The path from a given solution: pack it on its own nodes, re-solve there, then
    continue in beta and in log lam to params (beta first where |beta| grows, so that the
    pattern is switched on at the higher speed)."""
    sp = start.params
    system = System.build(start.x, sp, ctx.model)
    system, z = solve_on(
        system, pack(np.asarray(start.p, float), start.c, start.h_star), ctx, "start solution"
    )
    legs = [(params.beta, BETA), (params.lam, LOG_LAM)]
    if params.lam > sp.lam:
        legs.reverse()
    for target, param in legs:
        if param.get(system.params) != param.to_s(target):
            system, z = natural_continuation(system, z, target, param, ctx)
    return system, z


def start_speeds(params: Params, settings: SolverSettings = DEFAULT_SETTINGS) -> tuple[float, ...]:
    """Start speeds tried in turn: lam0 = max(lam, lam_rigid), then, if the path from there
    fails, speeds where the pattern is weaker against the rigid gap |c| =
    (pi lam0^2/128)^(2/7): |beta|/2 = |c| and |beta|/2 = |c|/4 (when above the first)."""
    first = max(params.lam, settings.lam_rigid)
    weak = [math.sqrt(128.0 / math.pi) * (q * 0.5 * abs(params.beta)) ** 1.75 for q in (1.0, 4.0)]
    return (first, *sorted({w for w in weak if w > 2.0 * first}))


def _check_start(params: Params, start) -> None:
    if not isinstance(start, Solution):
        raise TypeError(f"start must be a Solution, got {type(start).__name__}")
    if start.x is None or start.p is None or np.size(start.x) < 3:
        raise ValueError("start must carry its mesh and pressure (x, p)")
    sp = start.params
    if sp.alpha != params.alpha or sp.phase != params.phase:
        raise ValueError(
            "start must have the same alpha and phase as params (continuation "
            f"runs in lam and beta only): start has alpha={sp.alpha}, "
            f"phase={sp.phase}; params alpha={params.alpha}, phase={params.phase}"
        )


def solve_newton(
    params: Params,
    tol: float = 1e-8,
    *,
    start: Solution | None = None,
    settings: SolverSettings = DEFAULT_SETTINGS,
    model: Model = FULL_SOMMERFELD,
) -> Solution:
    """Solve the full problem by adaptive Hermite-Simpson + Newton (see module docstring)."""
    t0 = time.perf_counter()
    st = settings
    spent = 0
    first_error = None
    continuum = False  # some attempt diagnosed a continuum of states (NonUniqueSolutionError)
    retries = []
    path_tol = max(tol, st.kappa_tol_path)
    retry_tol = max(tol, st.kappa_tol_path_retry)
    speeds = start_speeds(params, st)
    attempts: list[tuple[str, float, float]] = []  # (start, lam0, path accuracy as a tol)
    if start is not None:
        _check_start(params, start)
        attempts.append(("solution", start.params.lam, path_tol))
    attempts += [("rigid", lam0, path_tol) for lam0 in speeds]
    if retry_tol > path_tol:  # the last resort: coarser path meshes (settings docstring)
        attempts.append(("rigid", speeds[0], retry_tol))
    for kind, lam0, a_tol in attempts:
        if a_tol == retry_tol != path_tol and continuum:
            continue  # a diagnosed continuum of states: no coarser path may step over it
        ctx = Context(
            kappa=_kappa(a_tol, st),
            settings=replace(st, n_pattern=st.path_n_pattern),
            model=model,
        )
        try:
            if kind == "solution":
                system, z = _continue_from(params, start, ctx)
            else:
                system, z = _follow_path(params, lam0, ctx)
            break
        except ConvergenceError as exc:
            log.info("path from %s at lam0 = %.6g failed: %s", kind, lam0, exc.message)
            spent += ctx.iterations
            retries.append((lam0, exc.message))
            first_error = first_error or exc
            continuum = continuum or isinstance(exc, NonUniqueSolutionError)
    else:
        rigid = [f"{v:.3g}" for k, v, t in attempts[1:] if k == "rigid" and t == path_tol]
        also = f" (also tried starting at lam0 = {', '.join(rigid)})" if rigid else ""
        if retry_tol > path_tol and not continuum:
            also += f" (and the path on meshes for tol {retry_tol:g})"
        if isinstance(first_error, NonUniqueSolutionError):
            raise NonUniqueSolutionError(
                first_error.message + also,
                evidence=first_error.evidence,
                residual=first_error.residual,
                iterations=spent,
                params=first_error.params,
                stage=first_error.stage,
                status=first_error.status,
            )
        raise ConvergenceError(
            first_error.message + also,
            residual=first_error.residual,
            iterations=spent,
            params=first_error.params,
            stage=first_error.stage,
            status=first_error.status,
        )
    ctx.iterations += spent
    # 4. refinement to tol, at params exactly (the path ends at exp(log lam), not lam)
    system = System(system.mesh, params, model)
    # the final meshes keep the whole pattern floor (n_pattern, not the path's
    # path_n_pattern, and no weak-pattern halving): the Richardson coarse mesh x[::2] must
    # itself resolve the pattern (6 intervals per period; at 3 its error is pre-asymptotic
    # and |Q_n - Q_n/2|/15 under-reads ~3x)
    ctx.settings = replace(st, weak_pattern=0.0)
    kappa = _kappa(tol, st)
    step_tol = min(st.newton_step_tol, 1e-3 * tol)
    err = err_mesh = err_trunc = np.inf
    rounds = 0
    goal = st.estimate_safety * tol
    for rounds in range(1, st.max_refinements + 1):
        system, z = remesh(system, z, ctx, "mesh refinement", kappa=kappa, step_tol=step_tol)
        q_f = _scalars(system, z)
        xc = system.mesh.x[::2]
        zc = adaptation.interpolate_solution(system, z, xc)
        sc, zc = solve_on(system.on(xc), zc, ctx, "Richardson coarse mesh", step_tol=step_tol)
        q_c = _scalars(sc, zc)
        err_mesh = float((np.abs(q_f - q_c) / 15.0 / relative_scale(q_f)).max())  # |Q_n - Q_n/2|/15
        trunc = truncation_estimate(system, z, step_tol=step_tol, settings=st)
        ctx.iterations += trunc.iterations
        err_trunc = trunc.estimate
        err = err_mesh + err_trunc  # the mesh and the far-field truncation errors add
        log.info(
            "refinement %d: %d nodes, x_hat %g, estimate %.2e = mesh %.2e + truncation "
            "%.2e (tol %.1e)",
            rounds,
            system.mesh.x.size,
            ctx.x_hat,
            err,
            err_mesh,
            err_trunc,
            tol,
        )
        if err <= goal or system.mesh.x.size > st.max_nodes:
            break
        if (
            err_trunc > 0.5 * goal
        ):  # the domain limits the accuracy: widen it (error ~ X^-5 or faster)
            x_hat = ctx.x_hat * min(4.0, max(1.5, (2.0 * err_trunc / goal) ** 0.2))
            ctx.settings = replace(ctx.settings, x_hat=x_hat)
        if err_mesh > 0.5 * goal:
            target = 0.8 * (goal - min(err_trunc, 0.5 * goal))
            kappa *= min(0.9, max(0.3, (target / err_mesh) ** 0.25))
    if not err <= goal:
        raise ConvergenceError(
            f"mesh refinement did not reach tol={tol:g} (estimate {err:.2e}: "
            f"mesh {err_mesh:.2e} + truncation {err_trunc:.2e}, "
            f"{system.mesh.x.size} nodes, x_hat {ctx.x_hat:g})",
            residual=err,
            iterations=ctx.iterations,
            params=params.to_dict(),
            stage="mesh refinement",
            status=Status.MESH_REFINEMENT,
        )
    m = system.mesh
    f, cum_drag, cum_lift = forces_and_cumulative(m, z, params, model)
    p, c, H = unpack(z)
    h = model.film(p, m.g, c[0])
    kind, lam0, a_tol = attempts[len(retries)]
    path = SolvePath(
        start=kind,
        start_lam=lam0,
        retries=tuple(retries),
        steps=tuple(ctx.steps),
        folds=tuple(ctx.folds),
        refinements=rounds,
        path_tol=a_tol,
    )
    return Solution(
        params=params,
        model=model.name,
        method="newton",
        x=m.x.copy(),
        p=p.copy(),
        h=h,
        c=float(c[0]),
        h_star=float(H[0]),
        mu=f.mu,
        drag=f.drag,
        drag_shear=f.drag_shear,
        drag_pressure=f.drag_pressure,
        load=f.lift,
        error_estimate=err,
        nodes=int(m.x.size),
        iterations=ctx.iterations,
        wall_s=time.perf_counter() - t0,
        cumulative_drag_values=cum_drag,
        cumulative_lift_values=cum_lift,
        path=path,
    )
