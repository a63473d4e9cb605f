"""The cavitation model's hooks of the strategy (:mod:`softlube.numerics.solvers.strategy`).

Solves the Elrod-Adams problem of :mod:`softlube.numerics.models.cavitation` with the
discretisation of :mod:`softlube.numerics.discretisation.cavitation_rows` and semismooth
Newton (:mod:`softlube.numerics.solvers.semismooth`) by the one strategy every full model
runs through (start -> path -> retries -> refine -> estimate). What is the cavitation
model's own, as the strategy's hooks (:class:`CavitationHooks`):

- **start**: the rigid cylinder with the Reynolds exit condition at lam0 = max(lam,
  ``cavitation.lam_rigid``) (|c| = 3 lam/(16 H*), h* = |c| H*, p = lam/(6|c|^(3/2)) P0(X) up
  to the exit X_e, theta = H*/H beyond; ``asymptotics.swift_stieber``), where the coating's
  deflection is a small perturbation (Lambda = lam/(6|c|^(5/2)) = 0.018 at lam0 = 100);
  the start speeds' weak-pattern rule uses this rigid gap;
- **path** (:mod:`softlube.numerics.solvers.cavitation_legs`): below lam0 down in log lam on
  the smooth cylinder with the exact rows, then the pattern switched on in beta at the
  target lam with the reformation rows (the active-set outer loop and the front moves of
  :mod:`softlube.numerics.solvers.cavitation_context`); at lam >= lam0 the pattern is
  switched on with the smoothed Fischer-Burmeister rows (``cavitation.eps_path``);
- **to the target**: the smoothing ladder down to the exact complementarity, the
  reformation rows and the Fischer-Burmeister corner rule on, front moves at p_cav to
  rounding, and the path's spacing floor removed in steps (``cavitation.floor_steps``);
- **refinement**: exact solves on adapted meshes (the ladder where one fails); the
  Richardson divisor is ``cavitation.richardson_divisor`` (2^1 - 1: intervals that hold a
  rupture or reformation point lose order); the far-field truncation estimate re-solves the
  state on the mesh extended by the far-field series (:func:`truncation`);
- **guards** (:mod:`softlube.numerics.solvers.cavitation_guards`): a returned state's
  cavitated zones conserve mass (Status.MASS_DEFECT), p is continuous at every reformation
  front (Status.REFORMATION_JUMP), and the zone form of the continuous problem at its
  (c, h*) is solved by it with its zones (Status.NOT_A_STEADY_STATE); a state that fails
  one is refused, never returned.
"""

from __future__ import annotations

import functools
import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..discretisation import cavitation_forces
from ..discretisation.cavitation_fronts import (
    cavitated_zones,
    flank_ratio,
    front_ratios,
    mass_defects,
    moved_fronts,
)
from ..discretisation.cavitation_meshes import adapted_nodes, interpolate
from ..discretisation.cavitation_rows import pack, unpack
from ..discretisation.mesh import make_mesh
from ..models.cavitation import check_p_cav, right_tails
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solution import Solution
from . import strategy
from .cavitation_context import (
    CavitationContext,
    exact_on,
    floor_removal,
    remesh_exact,
    unsmooth,
)
from .cavitation_guards import discrete_guards, zone_guard
from .cavitation_legs import continue_leg, p_cav_leg
from .cavitation_truncation import truncation
from .full_hooks import start_mesh

__all__ = [
    "CavitationHooks",
    "CavitationSolution",
    "flank_ratio",
    "front_ratios",
    "mass_defects",
    "moved_fronts",
    "solve_cavitation",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class CavitationSolution(Solution):
    """A :class:`Solution` of the cavitation model, with the liquid fraction.

    Extra attributes: ``p_cav``; ``theta`` (liquid fraction at the nodes, 1 in full film);
    ``cavitated_zones``, tuple of (x_start, x_end) node ranges where theta < 1 (x_end =
    inf when the film stays ruptured to the right far field)."""

    p_cav: float = 0.0
    theta: np.ndarray | None = field(repr=False, compare=False, default=None)
    cavitated_zones: tuple = ()

    def to_dict(self) -> dict:
        """As Solution.to_dict, plus p_cav and the zones (an end at infinity is written as
        None, JSON null: strict JSON has no Infinity)."""
        d = super().to_dict()
        zones = [
            [None if not math.isfinite(v) else float(v) for v in z] for z in self.cavitated_zones
        ]
        d.update(p_cav=self.p_cav, cavitated_zones=zones)
        return d


@functools.lru_cache(maxsize=1)
def swift_stieber_exit() -> tuple[float, float]:
    """(gamma_e, H*) of the rigid cylinder's Reynolds exit: X_e = tan(gamma_e), the root of
    int_{-pi/2}^{gamma} (cos^2 - sec^2(gamma) cos^4) = 0 in (0.3, 0.6), and H* = sec^2(gamma_e)."""
    from scipy.optimize import brentq

    def exit_eq(g):  # 32 cos^2 times int_{-pi/2}^{g} (cos^2 - sec^2(g) cos^4)
        return (
            (4 * g + 2 * math.pi) * (2 * math.cos(2 * g) - 1)
            - 4 * math.sin(2 * g)
            + math.sin(4 * g)
        )

    ge = brentq(exit_eq, 0.3, 0.6, xtol=1e-15)
    return ge, 1.0 / math.cos(ge) ** 2


def rigid_depth_speed(depth: float) -> float:
    """The speed lam whose rigid Swift-Stieber film has |c| = depth: |c| = 3 lam/(16 H*)."""
    return depth * 8.0 * swift_stieber_exit()[1] / 1.5


def rigid_start(params: Params, settings: SolverSettings):
    """Rigid Swift-Stieber profile (p_cav = 0) at params.lam on the start mesh:
    (x, p, theta, h*, c)."""
    lam = params.lam
    ge, Hs = swift_stieber_exit()
    C = lam * 1.5 / Hs / 8.0
    x = start_mesh(settings.x_hat * math.sqrt(C), settings)
    g = np.arctan(x / math.sqrt(C))
    t = g + math.pi / 2
    P0 = 6 * (t / 2 + np.sin(2 * g) / 4 - Hs * (3 * t / 8 + np.sin(2 * g) / 4 + np.sin(4 * g) / 32))
    P0 = np.where(g < ge, P0, 0.0)
    H = 1 + (x / math.sqrt(C)) ** 2
    theta = np.where(g < ge, 1.0, np.minimum(Hs / H, 1.0))
    return x, lam / (6 * C**1.5) * np.maximum(P0, 0.0), theta, C * Hs, -C


def _follow_path(params: Params, lam0: float, path: CavitationContext):
    """The rigid start at lam0 and the legs to params (module docstring): (mesh, z, params).
    With p_cav < 0 the start and the lam leg run at p_cav = 0 and the smooth cylinder's
    state is then carried to p_cav (:func:`~softlube.numerics.solvers.cavitation_legs.p_cav_leg`) before the pattern is switched on."""
    cav = path.cav
    p_cav, path.p_cav = path.p_cav, 0.0
    late = params.lam < lam0  # below lam0: the pattern is switched on at the target lam
    if params.beta == 0.0 or late:  # one exit cavity: the exact rows follow the path (tested)
        path.eps = 0.0
    cur = Params(lam0, params.alpha, 0.0, params.phase)
    x, p, th, Hs, c = rigid_start(cur, path.settings)
    m = make_mesh(x, cur)
    z = pack(p, th, np.full(x.size, Hs), np.interp(m.xm, x, th), c)
    m, z = path.solve(m, z, cur, "cavitation rigid start", cav.path_step_tol)
    m, z = path.remesh(m, z, cur, "cavitation rigid start", cav.path_step_tol)
    if late:
        m, z, cur = continue_leg(path, m, z, cur, "loglam", params.lam)
    if p_cav != 0.0:
        # from here on the exact rows with the reformation rows (the exit cavity reforms:
        # an interior zone, whose flux the plain rows leave free)
        path.eps, path.cavity_weight = 0.0, 1.0
        m, z = p_cav_leg(path, m, z, cur, p_cav)
        m, z = path.remesh(m, z, cur, "cavitation continuation in p_cav", cav.path_step_tol)
    if params.beta != 0.0:
        path.eps = cav.eps_path
        if late or p_cav != 0.0:
            # the beta leg at the target lam with the exact rows and the reformation rows
            # (eps = 0, the outer loop): with the smoothed plain rows lam = 0.05, alpha =
            # 0.1 stalled at beta = 0.584 (an interior zone's free flux, the front walking)
            # and (5, 0.1, 4) failed at the smoothing ladder's exact level
            path.eps, path.cavity_weight = 0.0, 1.0
        # the mesh resolves the target's pattern (adapted with params), the state and the
        # film are still the smooth cylinder's (cur, beta = 0): building the mesh's surface
        # with params instead switched the whole pattern on in this one solve (beta = 4,
        # lam = 100: 30 iterations, no convergence; the beta leg below is the continuation)
        x_p = adapted_nodes(m, z, params, path.kappa, m.x[-1], path.settings)
        m, z = interpolate(m, z, cur, x_p)
        m, z = path.solve(m, z, cur, "cavitation pattern mesh", cav.path_step_tol)
        m, z, cur = continue_leg(path, m, z, cur, "beta", params.beta)
    if params.lam < cur.lam:
        m, z, cur = continue_leg(path, m, z, cur, "loglam", params.lam)
    return m, z, cur


@dataclass(frozen=True)
class CavitationHooks:
    """The strategy's hooks for the cavitation model (state: (mesh, z, params))."""

    settings: SolverSettings
    p_cav: float = 0.0
    check_mass: bool = True
    tol: float = 1e-8

    @property
    def richardson_divisor(self) -> float:
        return self.settings.cavitation.richardson_divisor

    def context(self, path_tol: float) -> CavitationContext:
        return CavitationContext(
            self.p_cav, strategy.kappa_for(path_tol, self.settings), self.settings
        )

    def start_speeds(self, params: Params) -> tuple[float, ...]:
        first = max(params.lam, self.settings.cavitation.lam_rigid)
        return strategy.start_speeds(params, first, rigid_depth_speed)

    def follow_path(self, params: Params, lam0: float, ctx: CavitationContext):
        return _follow_path(params, lam0, ctx)

    def continue_from(self, params: Params, start: Solution, ctx: CavitationContext):
        raise TypeError("the cavitation model takes no start solution")

    def to_target(self, state, params: Params, ctx: CavitationContext, tol: float):
        m, z, _ = state
        ctx.cavity_weight = 1.0
        m, z = unsmooth(
            ctx, m, z, params, "cavitation smoothing removal", ctx.cav.unsmooth_step_tol
        )
        # the refinement's exact solves start from carried states whose rupture midpoints
        # can sit on the Fischer-Burmeister corner (the large-lam stalls)
        ctx.corners = True
        ctx.p_rounding = ctx.cav.front_p_rounding
        step_tol = min(self.settings.newton_step_tol, 1e-3 * tol)
        return (*floor_removal(ctx, m, z, params, step_tol), params)

    def remesh(self, state, ctx: CavitationContext, kappa: float, step_tol: float):
        m, z, params = state
        stage = "cavitation mesh refinement"
        return (*remesh_exact(ctx, m, z, params, stage, kappa, step_tol), params)

    def coarse(self, state, ctx: CavitationContext, step_tol: float):
        m, z, params = state
        mc, zc = interpolate(m, z, params, m.x[::2], regimes=True, p_cav=self.p_cav)
        stage = "cavitation Richardson coarse mesh"
        return (*exact_on(ctx, mc, zc, params, stage, step_tol), params)

    def scalars(self, state, ctx: CavitationContext) -> np.ndarray:
        m, z, params = state
        return cavitation_forces.scalars(m, z, params, self.p_cav, ctx.p_rounding)

    def truncation(self, state, ctx: CavitationContext, step_tol: float):
        return truncation(ctx, *state, step_tol)

    def nodes(self, state) -> int:
        return int(state[0].x.size)

    def stage(self, name: str) -> str:
        return f"cavitation {name}"

    def solution(self, state, params: Params, ctx, estimate, path, t0: float):
        m, z, _ = state
        f, cum_d, cum_l = cavitation_forces.forces(m, z, params, self.p_cav, ctx.p_rounding)
        p, th, H, _, c = unpack(z)
        rt = right_tails(m.x[-1], c, H[-1], params, self.p_cav)
        zones = cavitated_zones(m.x, th, rt["full"])
        if self.check_mass:
            discrete_guards(ctx, m, z, params, zones)
            zone_guard(
                params,
                m.x,
                th,
                float(c),
                float(H[0]),
                self.p_cav,
                rt["full"],
                self.tol,
                ctx.cav,
                ctx.iterations,
            )
        return CavitationSolution(
            params=params,
            model="cavitation",
            method="newton",
            x=m.x.copy(),
            p=p.copy(),
            h=p + m.g - c,
            c=float(c),
            h_star=float(H[0]),
            mu=0.75 * f["drag"],
            drag=f["drag"],
            drag_shear=f["shear"],
            drag_pressure=f["pressure"],
            load=f["load"],
            error_estimate=estimate.error,
            nodes=int(m.x.size),
            iterations=ctx.iterations,
            wall_s=time.perf_counter() - t0,  # the guards included
            cumulative_drag_values=cum_d,
            cumulative_lift_values=cum_l,
            path=path,
            p_cav=self.p_cav,
            theta=th.copy(),
            cavitated_zones=zones,
        )


def solve_cavitation(
    params: Params,
    tol: float = 1e-8,
    p_cav: float = 0.0,
    *,
    settings: SolverSettings = DEFAULT_SETTINGS,
    check_mass: bool = True,
) -> CavitationSolution:
    """Solve the fixed-load cavitation model by the strategy with :class:`CavitationHooks`
    (module docstring); tol as in ``solve``.

    Raises ``ConvergenceError`` with Status.MASS_DEFECT, Status.REFORMATION_JUMP or
    Status.NOT_A_STEADY_STATE when the converged discrete state fails one of the guards of
    :mod:`~softlube.numerics.solvers.cavitation_guards` (a zone that does not conserve mass,
    a reformation front that is not where p is continuous, a state that is not a steady
    state of the continuous problem); such an answer is not returned. ``check_mass=False``
    returns it anyway, for diagnosing it."""
    hooks = CavitationHooks(settings, check_p_cav(p_cav), check_mass, tol)
    return strategy.run_strategy(hooks, params, tol)
