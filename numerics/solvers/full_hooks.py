"""The full model's hooks of the strategy (:mod:`softlube.numerics.solvers.strategy`): adaptive
Hermite-Simpson + Newton with continuation.

Solves, for given (lam, alpha, beta, phase), the model's equations (full Sommerfeld by
default, :mod:`softlube.numerics.models.full_sommerfeld`)::

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

for p(x), c and h* together (:mod:`softlube.numerics.discretisation.hermite_simpson` for the
discrete system, :mod:`softlube.numerics.models.far_field` for the closure of the truncated
domain [-X, X], X = x_hat sqrt(max(1, |c| + |beta|/2))).

The hooks:

- start: the rigid small-deformation solution at lam0 = max(lam, lam_rigid),
  p = (lam |c|^(-3/2)/6) P0(x/|c|^(1/2)), P0 = -2X/(1+X^2)^2, h* = 4|c|/3,
  |c| = (pi lam^2/128)^(2/7), which is inside Newton's basin there;
- path: the pattern switched on by continuation in beta at lam0, where it is weakest, then
  continuation in log lam to the target with the pattern present (tangent predictor,
  adaptive steps, pseudo-arclength where natural steps stall:
  :mod:`softlube.numerics.solvers.continuation`, :mod:`softlube.numerics.solvers.arclength`),
  the mesh re-adapted after each step; from a given solution, beta first where |beta| grows;
- refinement: the final meshes keep the whole pattern floor (n_pattern, no weak-pattern
  halving): the Richardson coarse mesh x[::2] must itself resolve the pattern (at 3
  intervals per period its error is pre-asymptotic and |Q_n - Q_n/2|/15 under-reads ~3x);
  the mesh error is |Q_n - Q_n/2|/15 (4th order); the truncation estimate is
  :mod:`softlube.numerics.solvers.truncation`'s.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, replace

import numpy as np

from ..discretisation import adaptation
from ..discretisation.forces import forces_and_cumulative, friction
from ..discretisation.hermite_simpson import System, pack, unpack
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from ..reduced.rigid import rigid_gap, rigid_pressure
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solution import Solution
from . import strategy
from .branch import BETA, LOG_LAM, Context, half_width, remesh, solve_on
from .continuation import natural_continuation
from .truncation import truncation_estimate

__all__ = ["FullModelHooks", "rigid_start", "solve_newton", "start_speeds"]

log = logging.getLogger(__name__)


def rigid_depth_speed(depth: float) -> float:
    """The speed lam whose rigid film has |c| = depth: |c| = (pi lam^2/128)^(2/7)."""
    return math.sqrt(128.0 / math.pi) * depth**1.75


def start_speeds(params: Params, settings: SolverSettings = DEFAULT_SETTINGS) -> tuple[float, ...]:
    """The full model's start speeds (:func:`softlube.numerics.solvers.strategy.start_speeds`):
    lam0 = max(lam, lam_rigid), then where |beta|/2 = |c| and |c|/4 of the rigid gap."""
    return strategy.start_speeds(params, max(params.lam, settings.lam_rigid), rigid_depth_speed)


def start_mesh(X: float, settings: SolverSettings) -> np.ndarray:
    """The sinh-graded start mesh on [-X, X]: x = X sinh(g s)/sinh(g), s uniform in [-1, 1]
    (``rigid_nodes`` nodes, g = ``rigid_grading``), shared by every model's rigid start."""
    s = np.linspace(-1.0, 1.0, settings.rigid_nodes)
    return X * np.sinh(settings.rigid_grading * s) / math.sinh(settings.rigid_grading)


def rigid_start(params: Params, st: SolverSettings, model: Model) -> tuple[System, np.ndarray]:
    """The rigid small-deformation film at params.lam (module docstring): (system, z)."""
    lam = params.lam
    ac = rigid_gap(lam)
    x = start_mesh(half_width(-ac, 0.0, st.x_hat), st)
    return System.build(x, params, model), pack(rigid_pressure(x, lam, ac), -ac, 4.0 * ac / 3.0)


def _follow_path(params: Params, lam0: float, ctx: Context):
    """The rigid start at lam0, the pattern switched on in beta at lam0, then down in log
    lam to params.lam. Returns (system, z) at params."""
    cur = Params(lam0, params.alpha, 0.0, params.phase)
    log.info("rigid start at lam0 = %.6g", lam0)
    system, zg = rigid_start(cur, ctx.settings, ctx.model)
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


def _scalars(system: System, z):
    """(c, h*, mu): what the error estimate compares."""
    return np.array([z[-1], z[1], friction(system.mesh, z, system.params, system.model)])


@dataclass(frozen=True)
class FullModelHooks:
    """The strategy's hooks for a :class:`~softlube.numerics.models.model.Model` solved on
    the Hermite-Simpson System (state: (system, z))."""

    settings: SolverSettings
    model: Model = FULL_SOMMERFELD
    richardson_divisor: float = 15.0

    def context(self, path_tol: float) -> Context:
        st = self.settings
        return Context(
            kappa=strategy.kappa_for(path_tol, st),
            settings=replace(st, n_pattern=st.path_n_pattern),
            model=self.model,
        )

    def start_speeds(self, params: Params) -> tuple[float, ...]:
        return start_speeds(params, self.settings)

    def follow_path(self, params: Params, lam0: float, ctx: Context):
        return _follow_path(params, lam0, ctx)

    def continue_from(self, params: Params, start: Solution, ctx: Context):
        return _continue_from(params, start, ctx)

    def to_target(self, state, params: Params, ctx: Context, tol: float):
        # at params exactly (the path ends at exp(log lam), not lam), with the whole pattern
        # floor (module docstring)
        ctx.settings = replace(self.settings, weak_pattern=0.0)
        return System(state[0].mesh, params, self.model), state[1]

    def remesh(self, state, ctx: Context, kappa: float, step_tol: float):
        return remesh(*state, ctx, "mesh refinement", kappa=kappa, step_tol=step_tol)

    def coarse(self, state, ctx: Context, step_tol: float):
        system, z = state
        xc = system.mesh.x[::2]
        zc = adaptation.interpolate_solution(system, z, xc)
        return solve_on(system.on(xc), zc, ctx, "Richardson coarse mesh", step_tol=step_tol)

    def scalars(self, state, ctx: Context) -> np.ndarray:
        return _scalars(*state)

    def truncation(self, state, ctx: Context, step_tol: float):
        return truncation_estimate(*state, step_tol=step_tol, settings=self.settings)

    def nodes(self, state) -> int:
        return int(state[0].mesh.x.size)

    def stage(self, name: str) -> str:
        return name

    def solution(self, state, params: Params, ctx: Context, estimate, path, t0: float):
        system, z = state
        m = system.mesh
        f, cum_drag, cum_lift = forces_and_cumulative(m, z, params, self.model)
        p, c, H = unpack(z)
        return Solution(
            params=params,
            model=self.model.name,
            method="newton",
            x=m.x.copy(),
            p=p.copy(),
            h=self.model.film(p, m.g, c[0]),
            c=float(c[0]),
            h_star=float(H[0]),
            mu=f.mu,
            drag=f.drag,
            drag_shear=f.drag_shear,
            drag_pressure=f.drag_pressure,
            load=f.lift,
            error_estimate=estimate.error,
            nodes=int(m.x.size),
            iterations=ctx.iterations,
            wall_s=time.perf_counter() - t0,
            cumulative_drag_values=cum_drag,
            cumulative_lift_values=cum_lift,
            path=path,
        )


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
    """Solve the full problem by adaptive Hermite-Simpson + Newton: the strategy
    (:func:`softlube.numerics.solvers.strategy.run_strategy`) with :class:`FullModelHooks`."""
    if start is not None:
        _check_start(params, start)
    return strategy.run_strategy(FullModelHooks(settings, model), params, tol, start=start)
