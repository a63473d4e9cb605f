"""The cavitation model's fixed-parameter solves: the bookkeeping of one attempt
(:class:`CavitationContext`), the smoothing ladder, the active-set outer loop with the
front moves, and the exact solves on adapted meshes (the strategy's refinement hooks).
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ..discretisation.adaptation import pattern_spacing
from ..discretisation.cavitation_fronts import moved_fronts, reformation_weights
from ..discretisation.cavitation_meshes import adapted_nodes, interpolate
from ..discretisation.cavitation_rows import min_film, unpack
from ..errors import ConvergenceError, Status
from ..params import Params
from ..settings import SolverSettings
from .branch import half_width
from .semismooth import CavProblem, newton

__all__ = [
    "BudgetSpent",
    "CavitationContext",
    "exact_on",
    "floor_removal",
    "remesh_exact",
    "unsmooth",
    "weights_settled",
]

log = logging.getLogger(__name__)


class BudgetSpent(ConvergenceError):
    """The iteration budget is spent: not a failed step that a smaller step may cure."""


def _P_scale(z):
    return max(float(np.abs(unpack(z)[0]).max()), 1e-12)


def weights_settled(w, w_next, at_floor_run: int, needed: int) -> bool:
    """Whether the reformation rows' weights w, held fixed in the solve that gave a state z,
    are settled: the weights w_next of z equal w to 1e-12, or z has solved the rows with its
    own new weights to Newton's residual floor in ``at_floor_run`` >= ``needed`` outer
    iterations in a row (``settings.cavitation.rounding_settle``). The second test is
    needed where a node sits on the indicator's ramp (0 < s < 1, ds/dtheta = -1/THETA_RAMP
    = -100): a solve at the residual floor still moves theta by its rounding, 4e-14 ..
    6e-14 per solve at (5, 0.1, 0), p_cav = -1e-3, and its weight by 1.5e-12 .. 4.1e-12,
    so the 1e-12 test alone passed or failed with the last bits of the linear algebra (16
    outer iterations without settling under OpenBLAS's SkylakeX kernel, then no
    convergence); the ramp's rows g_i and FBm_i are both 0 there, so such weights do not
    move the residual off the floor."""
    return bool(np.abs(w_next - w).max() <= 1e-12 or at_floor_run >= needed)


class CavitationContext:
    """Bookkeeping of one attempt (the strategy's ``ctx``): iterations, path accuracy
    kappa, settings, and the state of the rows the solves use (smoothing eps, reformation
    rows' weight, the corner rule, the front moves' rounding)."""

    def __init__(self, p_cav: float, kappa: float, settings: SolverSettings):
        self.p_cav, self.kappa, self.iterations = p_cav, kappa, 0
        #: the settings (the strategy replaces them to widen the domain: x_hat)
        self.settings = settings
        self.cav = settings.cavitation
        #: the path as data: accepted continuation steps (PathStep) and folds passed
        self.steps, self.folds = [], []
        self.eps = self.cav.eps_path
        #: weight of the cavity rows (cavitation_discretisation): 1 at the target only;
        #: along the path the plain midpoint rows follow zones that are born and move
        self.cavity_weight = 0.0
        #: the Fischer-Burmeister corner rule (cavitation_newton.corner_branches): on for
        #: the target's refinement only
        self.corners = False
        #: front_ratios' p_rounding in the front moves: 0 along the path, front_p_rounding
        #: from the target's refinement on (as the final guard)
        self.p_rounding = 0.0

    @property
    def x_hat(self) -> float:
        return self.settings.x_hat

    def check_budget(self, nodes: int, params: Params, stage: str):
        """Raise BudgetSpent once the budget of Newton iterations is spent."""
        budget = self.cav.iteration_budget
        if self.iterations >= budget:
            raise BudgetSpent(
                f"the cavitating solve's budget of {budget} Newton iterations is "
                f"spent ({nodes} nodes)",
                iterations=self.iterations,
                params=params.to_dict(),
                stage=stage,
                status=Status.ITERATION_BUDGET,
            )

    def solve(self, m, z, params, stage, step_tol, max_iter=None):
        self.check_budget(m.x.size, params, stage)
        c = unpack(z)[4]
        x_s = 2.0 * math.sqrt(max(1.0, abs(c) + 0.5 * abs(params.beta))) + 2.0 * params.alpha
        max_iter = self.cav.path_newton_iter if max_iter is None else max_iter
        # the reformation rows at the exact level only (eps = 0)
        k_w = self.cavity_weight if self.eps == 0.0 else 0.0
        if k_w == 0.0:
            return m, self._plain(m, z, params, stage, step_tol, max_iter, x_s)
        # the reformation rows' weights w held fixed within a Newton solve (the indicator's
        # kinks at theta = 1 made semismooth Newton cycle at the rupture nodes), updated
        # from the solution until they no longer change: an active-set outer loop; from a
        # state carried to a new mesh the weights can be far off, so when that fails the
        # plain rows are solved first (as along the path) and the loop starts there
        # each cavitated node and midpoint starts from its zone's Couette flux theta = h*/h
        # (the plain rows leave an interior zone's flux free: a defect of up to 0.54 that the
        # reformation rows would have to remove in one Newton solve)
        zp = interpolate(m, z, params, m.x, regimes=True, p_cav=self.p_cav)[1]
        # (not where that closes a film: a guess's node taken as cavitated in a contact,
        # where g - c < 0; lam = 1e-3, alpha = 0.1, beta = 0.413 stalled there with the
        # "initial guess has h <= 0" of every step)
        if min_film(m, zp, params.lam) > 0.0:
            z = zp
        try:
            return self._outer(m, z, params, stage, step_tol, max_iter, x_s, k_w)
        except ConvergenceError:
            z = self._plain(m, z, params, stage, step_tol, max_iter, x_s)
            return self._outer(m, z, params, stage, step_tol, max_iter, x_s, k_w)

    def _newton(self, m, z, params, stage, step_tol, max_iter, x_s, weight):
        """One semismooth Newton solve with the reformation rows' weight (0: the plain
        midpoint rows; an array: the weights held fixed); its iterations are counted."""
        prob = CavProblem(params, self.p_cav, _P_scale(z), self.eps, x_s, weight)
        z, it = newton(
            m,
            z,
            prob,
            step_tol=step_tol,
            max_iter=max_iter,
            stage=stage,
            corners=self.corners,
            settings=self.settings,
        )
        self.iterations += it
        return z

    def _plain(self, m, z, params, stage, step_tol, max_iter, x_s):
        """One Newton solve with the plain midpoint rows (no reformation rows)."""
        return self._newton(m, z, params, stage, step_tol, max_iter, x_s, 0.0)

    def _with_weights(self, m, z, params, x_s, w, w_next) -> tuple[float, float]:
        """(max-norm residual of z with the weights w_next, Newton's residual floor there);
        the residual is not evaluated (inf) where w_next equals w to 1e-12."""
        P_s = _P_scale(z)
        floor = self.cav.residual_floor * max(1.0, P_s)
        if np.abs(w_next - w).max() <= 1e-12:
            return math.inf, floor
        prob = CavProblem(params, self.p_cav, P_s, self.eps, x_s, w_next)
        return float(np.abs(prob.residual(m, z, jacobian=False)[0]).max()), floor

    def _outer(self, m, z, params, stage, step_tol, max_iter, x_s, k_w):
        w = reformation_weights(z, k_w)
        moves = at_floor_run = 0
        cav = self.cav
        for _ in range(cav.outer_max + cav.front_moves_max):
            z = self._newton(m, z, params, stage, step_tol, max_iter, x_s, w)
            w_next = reformation_weights(z, k_w)
            rn, floor = self._with_weights(m, z, params, x_s, w, w_next)
            at_floor_run = at_floor_run + 1 if rn <= floor else 0
            if weights_settled(w, w_next, at_floor_run, cav.rounding_settle):
                moved = moved_fronts(m, z, params, self.p_cav, self.p_rounding, cav.front_ratio)
                if moved is None:
                    return m, z
                moves += 1
                if moves > cav.front_moves_max:
                    break
                z, at_floor_run = moved, 0
                w_next = reformation_weights(z, k_w)
            w = w_next
        raise ConvergenceError(
            f"the reformation rows' weights and fronts did not settle in {cav.outer_max} "
            f"outer iterations and {cav.front_moves_max} front moves",
            iterations=self.iterations,
            params=params.to_dict(),
            stage=stage,
            status=Status.ACTIVE_SET,
        )

    def path_nodes(self, m, z, params, kappa=None) -> np.ndarray:
        """The continuation path's mesh rule: nodes adapted to z for kappa (default the
        path's), on the half-width of z's c, spacing >= path_spacing_floor of the pattern's."""
        X = half_width(unpack(z)[4], params.beta, self.x_hat)
        floor = self.cav.path_spacing_floor * pattern_spacing(params, self.settings.n_pattern)
        return adapted_nodes(
            m,
            z,
            params,
            self.kappa if kappa is None else kappa,
            X,
            self.settings,
            d_min=floor if math.isfinite(floor) else 0.0,
        )

    def remesh(self, m, z, params, stage, step_tol, kappa=None):
        m2, z2 = interpolate(m, z, params, self.path_nodes(m, z, params, kappa))
        return self.solve(m2, z2, params, stage, step_tol=step_tol)


def unsmooth(path: CavitationContext, m, z, params: Params, stage: str, step_tol: float):
    """From the path's smoothing eps down to the exact complementarity (eps = 0) on the
    mesh m (not re-adapted: the smoothed fronts sharpen as eps falls, and an indicator
    adapted to each of them only piles nodes onto fronts that move on), eps / eps_factor
    per level below eps_floor to 0 (``settings.cavitation``)."""
    cav = path.cav
    while path.eps > 0.0:
        path.eps = 0.0 if path.eps < cav.eps_floor else path.eps / cav.eps_factor
        # a smoothed level is only the next level's start: a loose step tolerance
        tol_level = step_tol if path.eps == 0.0 else cav.ladder_step_tol
        m, z = path.solve(m, z, params, stage, tol_level, max_iter=cav.ladder_newton_iter)
    return m, z


def exact_on(path: CavitationContext, m, z, params: Params, stage: str, step_tol: float, alt=None):
    """Solve the exact problem on the mesh m from the state z (carried from another mesh);
    if semismooth Newton fails from there, from ``alt()`` (another carry of the same state,
    when given and different from z), then down the smoothing ladder from eps_restart."""
    cav = path.cav
    path.eps = 0.0
    try:
        return path.solve(m, z, params, stage, step_tol, max_iter=cav.exact_newton_iter)
    except BudgetSpent:
        raise
    except ConvergenceError as exc:
        z_alt = None if alt is None else alt()
        if (
            z_alt is not None
            and not np.array_equal(z_alt, z)
            and min_film(m, z_alt, params.lam) > 0.0
        ):
            log.info("%s: %s; from the carry with the fronts placed", stage, exc.message)
            try:
                return path.solve(m, z_alt, params, stage, step_tol, cav.exact_newton_iter)
            except BudgetSpent:
                raise
            except ConvergenceError:
                pass
        path.eps = cav.eps_restart
        m, z = path.solve(m, z, params, stage, cav.ladder_step_tol, max_iter=cav.ladder_newton_iter)
        return unsmooth(path, m, z, params, stage, step_tol=step_tol)


def remesh_exact(
    path: CavitationContext,
    m,
    z,
    params: Params,
    stage: str,
    kappa: float,
    step_tol: float,
    d_min: float = 0.0,
):
    """z carried to the nodes adapted for kappa (spacing >= d_min) and solved exactly there."""
    X = half_width(unpack(z)[4], params.beta, path.x_hat)
    x_new = adapted_nodes(m, z, params, kappa, X, path.settings, d_min=d_min)
    m2, z2 = interpolate(m, z, params, x_new, regimes=True, p_cav=path.p_cav)
    if not min_film(m2, z2, params.lam) > 0.0:
        # the carried state closes the film where the mesh resolves p but not p' (lam =
        # 0.05, alpha = 0.1, beta = 4); carry the film log-linearly instead
        log.info("%s: carried with the film log-linear", stage)
        m2, z2 = interpolate(m, z, params, x_new, regimes=True, p_cav=path.p_cav, film_linear=True)
    if not min_film(m2, z2, params.lam) > 0.0:
        # still closed (a Hermite midpoint film next to a zone's edge): without the regimes
        # (the exact solve's own projection is skipped where it would close a film)
        log.info("%s: carried without the regimes", stage)
        m2, z2 = interpolate(m, z, params, x_new, film_linear=True)

    # the second start: new nodes inside a reformation interval on the side of its front
    # estimate (the nearest old point's regime can put the front half an old interval off)
    def alt():
        return interpolate(m, z, params, x_new, regimes=True, p_cav=path.p_cav, fronts=True)[1]

    return exact_on(path, m2, z2, params, stage, step_tol, alt)


def floor_removal(path: CavitationContext, m, z, params: Params, step_tol: float):
    """The path's state re-solved on meshes whose spacing floor falls in floor_steps steps to
    0 (patterned scenes; a smooth cylinder's path has no floor). The floor, 1/8 of the
    pattern's 2 alpha/n_pattern, can be far coarser than the inlet meniscus, whose length is
    ~h*^3/lam (at (lam, alpha, beta) = (0.01, 0.5, 2): 1.0e-2 against 2.7e-4). The state
    carried from there straight to the refinement's mesh started at residuals 1.4e-2 ..
    5.1e-2 (largest at the cavity ends, above 1e-3 of that over the inlet meniscus), and
    neither the exact solve nor the ladder converged from it (numerics/NOTES.md).
    When a step fails, the path's own state is returned (the refinement then starts from it,
    as without this step)."""
    cav = path.cav
    floor = cav.path_spacing_floor * pattern_spacing(params, path.settings.n_pattern)
    if not math.isfinite(floor):
        return m, z
    stage = "cavitation path floor removal"
    m1, z1 = m, z
    try:
        for j in range(1, cav.floor_steps + 1):
            d_min = floor / cav.floor_factor**j if j < cav.floor_steps else 0.0
            m1, z1 = remesh_exact(path, m1, z1, params, stage, path.kappa, step_tol, d_min=d_min)
    except BudgetSpent:
        raise
    except ConvergenceError as exc:
        log.info("%s failed (%s): the refinement starts from the path's state", stage, exc.message)
        return m, z
    return m1, z1
