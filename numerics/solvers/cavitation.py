"""Fixed-load solver of the cavitation model: start, continuation, refinement, forces.

Solves the Elrod-Adams problem of :mod:`softlube.numerics.models.cavitation` with the discretisation of
:mod:`softlube.numerics.discretisation.cavitation_rows` and semismooth Newton
(:mod:`softlube.numerics.solvers.semismooth`):

1. start at lam0 = max(lam, 100) from the rigid cylinder with the Reynolds exit condition
   (|c| = lam L_SS/8, h* = |c| H*, p = lam/(6|c|^(3/2)) P0(X) up to the exit X_e, theta =
   H*/H beyond; see ``asymptotics.swift_stieber``), where the coating's deflection is a
   small perturbation (Lambda = lam/(6|c|^(5/2)) = 0.018 at lam0 = 100);
2. switch the pattern on by natural continuation in beta at lam0, then continue down in
   log lam (secant predictor, step halving; the mesh is re-adapted after every step);
3. refine: first lower the path meshes' spacing floor to 0 in steps (:func:`_floor_removal`),
   then equidistribute the indicator, re-solve, and estimate the error by Richardson
   against the every-other-node mesh; shrink the spacing until the estimate <= tol/2.
   The forces split each reformation interval's integrals at its front
   (:func:`_reformation_intervals`).
   The estimate divides by 2^1 - 1 = 1, not 15: intervals that hold a rupture or
   reformation point lose order (``settings.cavitation.richardson_divisor``).

A stall of the exact beta leg where the first full node after a reformation reaches
p = p_cav tries one step with that node cavitated (:func:`_front_switch_step`, the zone
taking the node); otherwise the stall raises ConvergenceError with its diagnosis (the branch's tangent at
the last converged state and :func:`flank_ratio`); ``settings.cavitation.arclength_beta``
would continue there
by pseudo-arclength in beta (:mod:`softlube.numerics.solvers.cavitation_arclength`; off: at lam = 1e-3 the
branch beyond is vertical in beta and it did not pass, numerics/NOTES.md).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..discretisation.adaptation import pattern_spacing
from ..discretisation.cavitation_rows import interval_state, min_film, pack, unpack
from ..discretisation.mesh import make_mesh
from ..errors import ConvergenceError, Status
from ..models.cavitation import cavity_indicator, check_p_cav, right_tails
from ..models.far_field import friction_tail, load_tail, pressure_drag_tail, shear_tail
from ..models.geometry import surface, surface_slope
from ..params import Params
from ..settings import DEFAULT_SETTINGS, CavitationSettings, SolverSettings
from ..solution import Solution
from .cavitation_arclength import ArcPoint, arclength_beta, resolve_at_c, tangent
from .semismooth import CavProblem, adapted_nodes, interpolate, newton
from .strategy import _kappa

__all__ = [
    "CavitationSolution",
    "flank_ratio",
    "front_ratios",
    "mass_defects",
    "moved_fronts",
    "solve_cavitation",
]

log = logging.getLogger(__name__)


class _BudgetSpent(ConvergenceError):
    """The iteration budget is spent: not a failed step that a smaller step may cure."""


def reformation_weights(z, k_w: float = 1.0) -> np.ndarray:
    """w_i = k_w s_i (1 - s_{i+1}) of the reformation rows at the state z."""
    s = cavity_indicator(unpack(z)[1])[0]
    return k_w * s[:-1] * (1.0 - s[1:])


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


def _rigid_start(lam: float, settings: SolverSettings):
    """Rigid Swift-Stieber profile at lam on a sinh-graded mesh: (x, p, theta, h*, c)."""
    from scipy.optimize import brentq

    def exit_eq(g):  # 32 cos^2 times int_{-pi/2}^{g} (cos^2 - sec^2(g) cos^4)
        return (
            (4 * g + 2 * math.pi) * (2 * math.cos(2 * g) - 1)
            - 4 * math.sin(2 * g)
            + math.sin(4 * g)
        )

    ge = brentq(exit_eq, 0.3, 0.6, xtol=1e-15)
    Hs = 1.0 / math.cos(ge) ** 2
    C = lam * 1.5 / Hs / 8.0
    X = settings.x_hat * math.sqrt(C)
    s = np.linspace(-1.0, 1.0, settings.rigid_nodes)
    g = settings.rigid_grading
    x = X * np.sinh(g * s) / math.sinh(g)
    g = np.arctan(x / math.sqrt(C))
    t = g + math.pi / 2
    P0 = 6 * (t / 2 + np.sin(2 * g) / 4 - Hs * (3 * t / 8 + np.sin(2 * g) / 4 + np.sin(4 * g) / 32))
    P0 = np.where(g < ge, P0, 0.0)
    H = 1 + (x / math.sqrt(C)) ** 2
    theta = np.where(g < ge, 1.0, np.minimum(Hs / H, 1.0))
    return x, lam / (6 * C**1.5) * np.maximum(P0, 0.0), theta, C * Hs, -C


def _half_width(c, beta, x_hat):
    return x_hat * math.sqrt(max(1.0, abs(c) + 0.5 * abs(beta)))


def _P_scale(z):
    return max(float(np.abs(unpack(z)[0]).max()), 1e-12)


def front_ratios(m, z, params: Params, p_cav: float, p_rounding: float = 0.0):
    """Per reformation interval i (node i cavitated, node i + 1 full): its index and
    R = (p_{i+1} - p_cav)/(d_i F_{i+1}), F = lam (h - h*)/h^3 the film's slope at node i + 1.

    p is continuous at a reformation x_f (p = p_cav there) and rises like F in the film, so
    a front inside interval i has R <~ 1. The discrete rows do not impose that continuity:
    the reformation interval's midpoint liquid fraction m_i is set by its Hermite-Simpson
    row alone, so a state whose cavity runs past the true front, with the missing film's
    rise as a jump at node i + 1, satisfies every row (numerics/NOTES.md: R = 24.7 at
    (lam, alpha, beta, phase) = (27.7, 0.56, 1.18, 1.91), the front 0.024 = 24 intervals
    downstream of the zone reference's, c 3.9e-6 off; R = 2-5 at (5, 0.1, 1), (5, 0.1, 4)).

    ``p_rounding``: a cavitated node counts as at p_cav where p - p_cav <= p_rounding
    max |p - p_cav| (0: p - p_cav <= 0 exactly, the path's moves;
    ``settings.cavitation.front_p_rounding`` for the target's moves, the final guard and
    the reformation-interval integrals)."""
    p, th, H, _, c = unpack(z)
    cav = th < 1.0 - 1e-9
    # a cavitated node's p equals p_cav to rounding, on either side of it: at (0.05, 0.1, 4)
    # p = p_cav + 1.5e-24 hid a front with R = 1015 from the guard (mu 8e-6 off); p_rounding
    # (relative to max |p - p_cav|) takes such nodes as at p_cav
    at_p_cav = p[:-1] - p_cav <= p_rounding * max(float(np.abs(p - p_cav).max()), 1e-300)
    ends = np.flatnonzero(cav[:-1] & ~cav[1:] & at_p_cav)
    h = p[ends + 1] + m.g[ends + 1] - c
    # (not cavitation.flux: its other rounding of the same F made (0.05, 0.1, 4) fail at the
    # refinement, numerics/NOTES.md)
    F = params.lam * (h - H[ends]) / h**3
    with np.errstate(divide="ignore", invalid="ignore"):
        R = np.where(F > 0.0, (p[ends + 1] - p_cav) / (m.d[ends] * F), np.inf)
    return ends, R, F


def moved_fronts(
    m,
    z,
    params: Params,
    p_cav: float,
    p_rounding: float = 0.0,
    ratio: float = CavitationSettings.front_ratio,
):
    """z with every reformation front whose ratio R (:func:`front_ratios`) exceeds
    ``ratio`` moved upstream to its estimate x_f = x_{i+1} - (p_{i+1} - p_cav)/F_{i+1}:
    the nodes in (x_f, x_{i+1}) and the midpoints of the intervals between them become full
    film, theta = 1, p = p_cav + F_{i+1} (x - x_f) (the next Newton solve corrects p).
    None when no front needs moving."""
    ends, R, F = front_ratios(m, z, params, p_cav, p_rounding)
    move = np.flatnonzero(np.isfinite(R) & (R > ratio))
    if move.size == 0:
        return None
    p, th, H, mm, c = (a.copy() if isinstance(a, np.ndarray) else a for a in unpack(z))
    for k in move:
        e = ends[k]
        x_f = m.x[e + 1] - (p[e + 1] - p_cav) / F[k]
        j = e
        while j >= 0 and m.x[j] > x_f and th[j] < 1.0:
            p[j] = p_cav + F[k] * (m.x[j] - x_f)
            th[j] = 1.0
            mm[j] = 1.0
            j -= 1
    return pack(p, th, H, mm, c)


class _Path:
    """Bookkeeping of one solve: iterations, accuracy, problem settings."""

    def __init__(self, p_cav: float, kappa: float, settings: SolverSettings):
        self.p_cav, self.kappa, self.iterations = p_cav, kappa, 0
        self.settings, self.x_hat = settings, settings.x_hat
        self.cav = settings.cavitation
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

    def check_budget(self, nodes: int, params: Params, stage: str):
        """Raise _BudgetSpent once the budget of Newton iterations is spent."""
        budget = self.cav.iteration_budget
        if self.iterations >= budget:
            raise _BudgetSpent(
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

    def _plain(self, m, z, params, stage, step_tol, max_iter, x_s):
        """One Newton solve with the plain midpoint rows (no reformation rows)."""
        prob = CavProblem(params, self.p_cav, _P_scale(z), self.eps, x_s, 0.0)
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

    def _outer(self, m, z, params, stage, step_tol, max_iter, x_s, k_w):
        w = reformation_weights(z, k_w)
        moves = 0
        cav = self.cav
        for _ in range(cav.outer_max + cav.front_moves_max):
            prob = CavProblem(params, self.p_cav, _P_scale(z), self.eps, x_s, w)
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
            w_next = reformation_weights(z, k_w)
            if np.abs(w_next - w).max() <= 1e-12:
                moved = moved_fronts(m, z, params, self.p_cav, self.p_rounding, cav.front_ratio)
                if moved is None:
                    return m, z
                moves += 1
                if moves > cav.front_moves_max:
                    break
                z = moved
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
        X = _half_width(unpack(z)[4], params.beta, self.x_hat)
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


def _growth(iterations: int, after_failure: bool) -> float:
    """Step factor after an accepted continuation step that took this many Newton
    iterations (its first solve, before the remesh; the limit is 25): keep the step when
    the attempt before it failed or it took 16-20 iterations, halve it after a step near
    the limit (> 20), double it otherwise. Measured (one run each, loads 3-6):

    - doubling after every success (the previous rule): lam = 0.5, alpha = 0.1, beta = 1
      failed 20 times (25 iterations each, ~60% of the leg's 140 s), each right after a
      success that had followed a failure or needed 15-25 iterations;
    - doubling only at <= 10 iterations: the smooth cylinder lam = 0.5 took 5x longer
      (every step there takes 13-15 iterations at any step size, the rupture node moving);
    - doubling at <= 20: lam = 5, beta = 1 failed 5 times against 2 (<= 10)."""
    if after_failure or 15 < iterations <= 20:
        return 1.0
    return 0.5 if iterations > 20 else 2.0


def _film_kept(m, mnew, z):
    """z with the film h = p + g - c of its full nodes kept on the surface of mnew (p takes
    the surface's change, as the coating does in a contact); cavitated nodes keep p. The
    beta leg's guess where z itself would close the film on the new surface: at lam = 1e-3
    (h* ~ 0.009) a step of 0.03 in beta moves g by 0.016."""
    p, th, H, mm, c = unpack(z)
    p = np.where(th >= 1.0 - 1e-6, p - (mnew.g - m.g), p)
    return pack(p, th, H, mm, c)


def _continue(path: _Path, m, z, cur: Params, which: str, target: float):
    """Natural continuation in 'beta' or 'loglam' with a secant predictor."""
    s_of = (lambda q: math.log(q.lam)) if which == "loglam" else (lambda q: q.beta)

    def at(s):
        return replace(cur, lam=math.exp(s)) if which == "loglam" else replace(cur, beta=s)

    s, s_end = s_of(cur), (math.log(target) if which == "loglam" else target)
    cav = path.cav
    first = cav.ds_first_loglam if which == "loglam" else cav.ds_first_beta
    ds = math.copysign(min(abs(s_end - s), first), s_end - s)
    prev, failed, switched = None, False, False
    stage = f"cavitation continuation in {'lam' if which == 'loglam' else 'beta'}"
    while s != s_end:
        s_new = s_end if abs(s_end - s) <= abs(ds) * (1 + 1e-12) else s + ds
        pnew = at(s_new)
        mnew = make_mesh(m.x, pnew)
        guess = z
        if prev is not None and prev[0].size == z.size:
            trial = z + (s_new - s) / (s - prev[1]) * (z - prev[0])
            if min_film(mnew, trial, pnew.lam) > 0.0:
                guess = trial
        if guess is z and which == "beta" and not min_film(mnew, z, pnew.lam) > 0.0:
            guess = _film_kept(m, mnew, z)
        try:
            it0 = path.iterations
            _, z1 = path.solve(
                mnew, guess, pnew, stage, cav.path_step_tol, max_iter=cav.natural_newton_iter
            )
            used = path.iterations - it0
            try:
                m1, z1 = path.remesh(mnew, z1, pnew, stage, cav.path_step_tol)
            except _BudgetSpent:
                raise
            except ConvergenceError as exc:
                # the step's own mesh kept: at small lam the film is so thin that the state
                # carried to new nodes can close it (lam = 1e-3, alpha = 0.1, beta = 0.4136:
                # a new node at the rupture got F = p' = -47 from its interpolated film,
                # its Hermite midpoint h = -3.5e-3, and every step failed there)
                log.info("%s: the remesh at %s %.6g failed (%s)", stage, which, s_new, exc.message)
                m1 = mnew
        except _BudgetSpent:
            raise
        except ConvergenceError as exc:
            log.info("%s: %s %.6g -> %.6g failed (%s)", stage, which, s, s_new, exc.message)
            failed = True
            ds *= 0.5
            if abs(ds) < cav.min_step and which == "beta" and path.eps == 0.0 and not switched:
                # a reformation front that must cross a node: carry that node as cavitated
                switched = True
                step = _front_switch_step(path, m, z, cur, s_end)
                if step is not None:
                    m, z, cur = step
                    prev, failed = None, True
                    s = s_of(cur)
                    ds = math.copysign(min(abs(s_end - s), cav.front_switch_step), s_end - s)
                    continue
            if abs(ds) < cav.min_step:
                if which == "beta" and cav.arclength_beta and path.eps == 0.0:
                    # a stall of the exact beta leg: pseudo-arclength past it (a near-vertical
                    # branch at lam = 1e-3, numerics/NOTES.md), then natural steps again
                    m, z, cur = _arclength_leg(path, m, z, cur, target)
                    prev, failed = None, False
                    s = s_of(cur)
                    ds = math.copysign(min(abs(s_end - s), 1e-3), s_end - s)
                    if s == s_end:
                        break
                    continue
                raise ConvergenceError(
                    f"{stage} stalled at {which} = {s:.6g} (step < {cav.min_step:g})"
                    + (_beta_stall_diagnosis(path, m, z, cur) if which == "beta" else ""),
                    residual=exc.residual,
                    iterations=path.iterations,
                    params=cur.to_dict(),
                    stage=stage,
                    status=Status.CONTINUATION_STALL,
                ) from None
            continue
        log.info(
            "%s: %s %.6g -> %.6g, %d iterations, %d nodes, %d in all",
            stage,
            which,
            s,
            s_new,
            used,
            m1.x.size,
            path.iterations,
        )
        # (a constant predictor instead, at lam = 5, alpha = 0.1, beta = 1: steps stuck at
        # ~1% in lam, > 700 s for the leg against ~65 s)
        prev = (interpolate(m, z, cur, m1.x)[1], s) if m1.x.size != m.x.size else (z, s)
        m, z, s, cur = m1, z1, s_new, pnew
        ds = math.copysign(min(_growth(used, failed) * abs(ds), cav.max_step), s_end - s)
        failed, switched = False, False
    return m, z, cur


def flank_ratio(m, z, params: Params, near: float | None = None) -> tuple[float, float]:
    """(ratio, x): the steepest descent -g'(x) of the surface under the sealed film (full
    nodes with h <= 2 h*) over the largest slope a full film can balance there,
    max_h F(h) = max_h lam (h - h*)/h^3 = 4 lam/(27 h*^2) (at h = 3h*/2). In a thin film
    p' = F(h) ~ -g' (h nearly constant along the coating's deformed surface), so where
    the ratio exceeds 1 no such film exists on that flank: the film there must open
    (numerics/NOTES.md: the beta leg's stall at lam = 1e-3, ratio 1.006). ``near``: only
    within a pattern half-period alpha of that x (where the branch's tangent peaks).
    (nan, nan) without a sealed film there."""
    p, th, H, _, c = unpack(z)
    h = p + m.g - c
    sealed = (th >= 1.0) & (h <= 2.0 * H[0])
    if near is not None:
        sealed &= np.abs(m.x - near) <= params.alpha
    if not sealed.any():
        return math.nan, math.nan
    slope = -surface_slope(m.x, params)[sealed]
    k = int(np.argmax(slope))
    return float(slope[k] / (4.0 * params.lam / (27.0 * H[0] ** 2))), float(m.x[sealed][k])


def _beta_stall_diagnosis(path: _Path, m, z, params: Params) -> str:
    """A stall's diagnostics: dc/dbeta and the largest |dp/dbeta| on the branch's tangent at
    the last converged state (the exact rows; a fold or a near-vertical branch makes them
    large), and :func:`flank_ratio`."""
    out, near = [], None
    if path.eps == 0.0:
        try:
            w = reformation_weights(z, path.cavity_weight)
            t = tangent(ArcPoint(m.x, z, params.beta), params, path.p_cav, w)
            dz = t[:-1] / t[-1]
            dp = unpack(dz)[0]
            k = int(np.argmax(np.abs(dp)))
            near = float(m.x[k])
            out.append(
                f"dc/dbeta = {dz[-1]:.3g}, max |dp/dbeta| = {abs(dp[k]):.3g} at x = {m.x[k]:.4g}"
            )
        except (np.linalg.LinAlgError, ValueError, FloatingPointError):
            out.append("tangent not computed (singular Jacobian)")
    ratio, xr = flank_ratio(m, z, params, near)
    where = "" if near is None else f" within alpha of x = {near:.4g}"
    out.append(
        f"steepest flank under the sealed film{where}: -g' / (4 lam/(27 h*^2)) = {ratio:.4g} "
        f"at x = {xr:.4g}"
    )
    return "; " + "; ".join(out)


def _arclength_leg(path: _Path, m, z, cur: Params, target: float):
    """Pseudo-arclength in beta from the converged (m, z) at cur toward beta = target on
    m's nodes, until the branch is past cur.beta and heading to the target; (mesh, z,
    params) there. Counts its Newton iterations in the path's budget."""
    stage = "cavitation arclength in beta"

    def count(it):
        path.iterations += it
        path.check_budget(m.x.size, cur, stage)

    def weights_of(zz):
        return reformation_weights(zz, path.cavity_weight)

    def remesh(pt):
        # the path's mesh rule at the branch point, then the point re-solved there at
        # fixed c (beta free; the branch can be vertical in beta)
        q = replace(cur, beta=pt.beta)
        mq = make_mesh(pt.x, q)
        x_new = path.path_nodes(mq, pt.z, q)
        m2, z2 = interpolate(mq, pt.z, q, x_new)
        if not min_film(m2, z2, q.lam) > 0.0:
            m2, z2 = interpolate(mq, pt.z, q, x_new, film_linear=True)
        try:
            return resolve_at_c(
                x_new, z2, pt.beta, q, path.p_cav, weights_of, stage, settings=path.settings
            )
        except ConvergenceError as exc:
            count(exc.iterations or 0)
            raise

    log.info("%s: from beta %.8g (%d nodes)", stage, cur.beta, m.x.size)
    pt, _ = arclength_beta(
        ArcPoint(m.x, z, cur.beta),
        cur,
        path.p_cav,
        weights_of,
        target,
        ds0=1e-4,
        escape=1e-3 / max(abs(target - cur.beta), 1e-12),
        max_steps=path.cav.arc_max_steps,
        count=count,
        remesh=remesh if path.cav.arc_remesh_every else None,
        remesh_every=max(path.cav.arc_remesh_every, 1),
        stage=stage,
        settings=path.settings,
    )
    new = replace(cur, beta=pt.beta)
    return make_mesh(pt.x, new), pt.z, new


def _front_switch_step(path: _Path, m, z, cur: Params, target: float):
    """At a stall of the beta leg: if the first full node after some reformation carries
    p - p_cav < front_switch_p max|p - p_cav|, a step of front_switch_step toward the
    target from the state with that node cavitated (p = p_cav, theta = h*/h, and the
    midpoint before it theta = h*/h_m): (mesh, z, params) or None. Measured (numerics/NOTES.md):
    at (0.0120, 0.689, 4.895, 6.079) the stall at beta = 3.36199 had that node's p at 5e-8
    relative (it falls to 0 as beta grows: the zone must take the node) and the reformation
    interval's m = -0.25; from the switched node steps of 1e-6 .. 1e-3 converge in 4-5
    iterations where the plain guess does not in 25."""
    p, th, H, mm, c = unpack(z)
    cav = th < 1.0 - 1e-9
    ends = np.flatnonzero(cav[:-1] & ~cav[1:])
    if ends.size == 0:
        return None
    scale = max(float(np.abs(p - path.p_cav).max()), 1e-300)
    j = int(ends[np.argmin(p[ends + 1])]) + 1
    cav = path.cav
    if not (p[j] - path.p_cav) / scale < cav.front_switch_p or j + 1 >= p.size:
        return None
    b_new = cur.beta + math.copysign(
        min(cav.front_switch_step, abs(target - cur.beta)), target - cur.beta
    )
    pnew = replace(cur, beta=b_new)
    mnew = make_mesh(m.x, pnew)
    p2, th2, mm2 = p.copy(), th.copy(), mm.copy()
    p2[j] = path.p_cav
    h = p2[j] + mnew.g[j] - c
    hm = 0.5 * (p2[j - 1] + p2[j]) + mnew.gm[j - 1] - c
    if not (h > 0.0 and hm > 0.0):
        return None
    th2[j] = min(H[0] / h, 1.0)
    mm2[j - 1] = min(H[0] / hm, 1.0)
    stage = "cavitation continuation in beta"
    try:
        _, z1 = path.solve(
            mnew,
            pack(p2, th2, H, mm2, c),
            pnew,
            stage,
            cav.path_step_tol,
            max_iter=cav.natural_newton_iter,
        )
    except _BudgetSpent:
        raise
    except ConvergenceError as exc:
        log.info("%s: front switch at x = %.6g failed (%s)", stage, m.x[j], exc.message)
        return None
    log.info("%s: front switch at x = %.6g, beta %.8g -> %.8g", stage, m.x[j], cur.beta, b_new)
    return mnew, z1, pnew


def _unsmooth(path: _Path, m, z, params: Params, stage: str, step_tol: float):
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


def _exact_on(path: _Path, m, z, params: Params, stage: str, step_tol: float):
    """Solve the exact problem on the mesh m from the state z (carried from another mesh);
    if semismooth Newton fails from there, go down the smoothing ladder from eps_restart."""
    cav = path.cav
    path.eps = 0.0
    try:
        return path.solve(m, z, params, stage, step_tol, max_iter=cav.exact_newton_iter)
    except ConvergenceError:
        path.eps = cav.eps_restart
        m, z = path.solve(m, z, params, stage, cav.ladder_step_tol, max_iter=cav.ladder_newton_iter)
        return _unsmooth(path, m, z, params, stage, step_tol=step_tol)


def _remesh_exact(
    path: _Path,
    m,
    z,
    params: Params,
    stage: str,
    kappa: float,
    step_tol: float,
    d_min: float = 0.0,
):
    """z carried to the nodes adapted for kappa (spacing >= d_min) and solved exactly there."""
    X = _half_width(unpack(z)[4], params.beta, path.x_hat)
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
    return _exact_on(path, m2, z2, params, stage, step_tol)


def _floor_removal(path: _Path, m, z, params: Params, step_tol: float):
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
            m1, z1 = _remesh_exact(path, m1, z1, params, stage, path.kappa, step_tol, d_min=d_min)
    except _BudgetSpent:
        raise
    except ConvergenceError as exc:
        log.info("%s failed (%s): the refinement starts from the path's state", stage, exc.message)
        return m, z
    return m1, z1


_GAUSS3 = np.polynomial.legendre.leggauss(3)


def _reformation_intervals(m, z, params: Params, p_cav: float, p_rounding: float):
    """Per reformation interval e (node e cavitated, node e + 1 full film): e and its wall
    drag, cylinder shear, pressure drag and lift integrals, split at the front x_f.

    theta jumps from h*/h to 1 at x_f, so Simpson's rule across the interval (with the
    midpoint's liquid fraction m_e, which its Hermite-Simpson row sets) is only first order
    there, and with an error that changes with where x_f falls between the nodes, which the
    Richardson estimate need not see: mu 3.9e-6 off the zone reference at (lam, alpha, beta,
    phase) = (0.0098, 0.459, -2.149, 0.503) against an estimate of 3.6e-7
    (numerics/NOTES.md). Here x_f = x_{e+1} - (p_{e+1} - p_cav)/F_{e+1} (as in
    :func:`moved_fronts`), clipped to the interval; on [x_e, x_f] the cavity (p = p_cav,
    theta h = h*) and on [x_f, x_{e+1}] the film (theta = 1, p linear from p_cav to
    p_{e+1}), each by 3-point Gauss-Legendre."""
    ends, _, F = front_ratios(m, z, params, p_cav, p_rounding)
    if ends.size == 0:
        return []
    p, _, H, _, c = unpack(z)
    lam = params.lam
    t, w = _GAUSS3
    out = []
    for e, Fe in zip(ends, F, strict=True):
        xa, xb = float(m.x[e]), float(m.x[e + 1])
        xf = xb - (p[e + 1] - p_cav) / Fe if Fe > 0.0 else xa
        xf = min(max(xf, xa), xb)
        hs = H[e]
        total = np.zeros(4)
        for lo, hi, film in ((xa, xf, False), (xf, xb, True)):
            if hi <= lo:
                continue
            x = 0.5 * (lo + hi) + 0.5 * (hi - lo) * t
            wq = 0.5 * (hi - lo) * w
            pq = p_cav + (p[e + 1] - p_cav) * (x - xf) / (xb - xf) if film else np.full(3, p_cav)
            h = pq + surface(x, params) - c
            th = np.ones(3) if film else hs / h
            total += [
                wq @ (lam * (2.0 * th / (3.0 * h) - hs / (2.0 * h * h))),
                wq @ (lam * (-th / (3.0 * h) + hs / (2.0 * h * h))),
                wq @ (-surface_slope(x, params) * pq),
                wq @ pq,
            ]
        out.append((int(e), tuple(float(v) for v in total)))
    return out


def _forces(m, z, params: Params, p_cav: float, p_rounding: float):
    """Wall-form drag (theta-consistent), cylinder shear/pressure parts, lift, and the
    cumulative (cylinder-form) drag and lift at the nodes (``p_rounding``: of the
    reformation intervals, :func:`front_ratios`)."""
    lam = params.lam
    p, th, H, mm, c = unpack(z)
    v = interval_state(m, z, lam)
    Hl = H[:-1]

    def wall(h, t):
        return lam * (2.0 * t / (3.0 * h) - Hl / (2.0 * h * h))

    def shear(h, t):
        return lam * (-t / (3.0 * h) + Hl / (2.0 * h * h))

    def simpson(L, M, R):
        return m.d * (L + 4.0 * M + R) / 6.0

    wall_i = simpson(wall(v["hL"], th[:-1]), wall(v["hm"], mm), wall(v["hR"], th[1:]))
    shear_i = simpson(shear(v["hL"], th[:-1]), shear(v["hm"], mm), shear(v["hR"], th[1:]))
    pres_i = simpson(
        -surface_slope(m.x[:-1], params) * p[:-1],
        -surface_slope(m.xm, params) * v["pm"],
        -surface_slope(m.x[1:], params) * p[1:],
    )
    lift_i = m.d * 0.5 * (p[:-1] + p[1:]) + m.d**2 * (v["FL"] - v["FR"]) / 12.0
    for e, parts in _reformation_intervals(m, z, params, p_cav, p_rounding):
        wall_i[e], shear_i[e], pres_i[e], lift_i[e] = parts
    x0, xn = m.x[0], m.x[-1]
    rt = right_tails(xn, c, H[-1], params, p_cav)
    left = {
        "drag": friction_tail(x0, None, c, H[0], params),
        "shear": shear_tail(x0, None, c, H[0], params),
        "pressure": pressure_drag_tail(x0, None, c, H[0], params),
        "load": load_tail(x0, None, c, H[0], params)[0],
    }
    out = {
        "drag": wall_i.sum() + left["drag"] + rt["drag"],
        "shear": shear_i.sum() + left["shear"] + rt["shear"],
        "pressure": pres_i.sum() + left["pressure"] + rt["pressure"],
        "load": lift_i.sum() + left["load"] + rt["load"],
    }
    cum = np.concatenate([[0.0], np.cumsum(shear_i + pres_i)]) + left["shear"] + left["pressure"]
    cum_l = np.concatenate([[0.0], np.cumsum(lift_i)]) + left["load"]
    return {k: float(val) for k, val in out.items()}, cum, cum_l


def _scalars(m, z, params, p_cav, p_rounding):
    f = _forces(m, z, params, p_cav, p_rounding)[0]
    _, _, H, _, c = unpack(z)
    return np.array([c, H[0], 0.75 * f["drag"]])


def mass_defects(x, h, theta, h_star, zones) -> tuple[float, ...]:
    """Per cavitated zone, max |theta h / h* - 1| over its cavitated nodes: in a cavity p' = 0
    and the flux lam h theta - h^3 p' = lam h* is Couette, so theta h = h* (mass conservation)."""
    cav = theta < 1.0 - 1e-9
    out = []
    for x0, x1 in zones:
        sel = cav & (x >= x0) & (x <= x1)
        out.append(float(np.abs(h[sel] * theta[sel] / h_star - 1.0).max()) if sel.any() else 0.0)
    return tuple(out)


def _zones(x, th, right_full: bool):
    cav = th < 1.0 - 1e-9
    zones = []
    i = 0
    while i < x.size:
        if cav[i]:
            j = i
            while j + 1 < x.size and cav[j + 1]:
                j += 1
            end = (
                math.inf
                if (j == x.size - 1 and not right_full)
                else float(x[min(j + 1, x.size - 1)])
            )
            zones.append((float(x[max(i - 1, 0)]), end))
            i = j + 1
        else:
            i += 1
    return tuple(zones)


def solve_cavitation(
    params: Params,
    tol: float = 1e-8,
    p_cav: float = 0.0,
    *,
    settings: SolverSettings = DEFAULT_SETTINGS,
    check_mass: bool = True,
) -> CavitationSolution:
    """Solve the fixed-load cavitation model (see module docstring); tol as in ``solve``.

    Raises ``ConvergenceError`` (stage "cavitation mass conservation") when a cavitated zone
    of the converged discrete solution does not conserve mass (:func:`mass_defects` above
    ``settings.cavitation.mass_defect_limit``; a guard: the reformation rows make interior zones conserve mass,
    numerics/NOTES.md), and such an answer is not returned.
    Raises ``ConvergenceError`` (stage "cavitation reformation") when a reformation front
    is not where p is continuous (:func:`front_ratios` above ``front_ratio``; every exact
    solve moves such fronts, :func:`moved_fronts`, so this guards a front that could not be
    moved, e.g. one whose film slope F <= 0 after it).
    ``check_mass=False`` returns it anyway, for diagnosing the defect."""
    t0 = time.perf_counter()
    p_cav = check_p_cav(p_cav)
    cav = settings.cavitation
    path = _Path(p_cav, _kappa(max(tol, settings.kappa_tol_path), settings), settings)
    max_nodes = settings.max_nodes
    lam0 = max(params.lam, cav.lam_rigid)
    # patterned scenes below lam0: down in lam on the smooth cylinder (exact rows, beta = 0),
    # then the pattern switched on in beta at the target lam. (Switched on at lam0 with the
    # lam leg run with the pattern, below lam ~ 4 at alpha = 0.1, beta = 1 the leg did not
    # finish in 600 s: its interior zone's reformation front walked about one node per 1-3
    # Newton iterations; the two routes reach different states at small lam, and at
    # (0.5, 0.1, 1) this one gives the zone-shooting reference's one-zone state.)
    late = params.lam < lam0
    if params.beta == 0.0 or late:  # one exit cavity: the exact rows follow the path (tested)
        path.eps = 0.0
    x, p, th, Hs, c = _rigid_start(lam0, settings)
    cur = Params(lam0, params.alpha, 0.0, params.phase)
    m = make_mesh(x, cur)
    xm = m.xm
    thm = np.interp(xm, x, th)
    z = pack(p, th, np.full(x.size, Hs), thm, c)
    m, z = path.solve(m, z, cur, "cavitation rigid start", cav.path_step_tol)
    m, z = path.remesh(m, z, cur, "cavitation rigid start", cav.path_step_tol)
    if late:
        m, z, cur = _continue(path, m, z, cur, "loglam", params.lam)
    if params.beta != 0.0:
        path.eps = cav.eps_path
        if late:
            # the beta leg at the target lam with the exact rows and the reformation rows
            # (eps = 0, the outer loop of _Path._outer): with the smoothed plain rows lam =
            # 0.05, alpha = 0.1 stalled at beta = 0.584 (an interior zone's free flux, the
            # front walking) and (5, 0.1, 4) failed at the smoothing ladder's exact level
            path.eps, path.cavity_weight = 0.0, 1.0
        # the mesh resolves the target's pattern (adapted with params), the state and the
        # film are still the smooth cylinder's (cur, beta = 0): building the mesh's surface
        # with params instead switched the whole pattern on in this one solve (beta = 4,
        # lam = 100: 30 iterations, no convergence; the beta leg below is the continuation)
        x_p = adapted_nodes(m, z, params, path.kappa, m.x[-1], settings)
        m, z = interpolate(m, z, cur, x_p)
        m, z = path.solve(m, z, cur, "cavitation pattern mesh", cav.path_step_tol)
        m, z, cur = _continue(path, m, z, cur, "beta", params.beta)
    if params.lam < cur.lam:
        m, z, cur = _continue(path, m, z, cur, "loglam", params.lam)
    path.cavity_weight = 1.0
    m, z = _unsmooth(path, m, z, params, "cavitation smoothing removal", cav.unsmooth_step_tol)
    kappa = _kappa(tol, settings)
    step_tol = min(settings.newton_step_tol, 1e-3 * tol)
    # the refinement's exact solves start from carried states whose rupture midpoints can sit
    # on the Fischer-Burmeister corner (numerics/NOTES.md, the large-lam stalls)
    path.corners = True
    path.p_rounding = cav.front_p_rounding
    m, z = _floor_removal(path, m, z, params, step_tol)
    err = math.inf
    goal = settings.estimate_safety * tol
    for _ in range(settings.max_refinements):
        m, z = _remesh_exact(path, m, z, params, "cavitation mesh refinement", kappa, step_tol)
        q_f = _scalars(m, z, params, p_cav, path.p_rounding)
        mc, zc = interpolate(m, z, params, m.x[::2], regimes=True, p_cav=path.p_cav)
        mc, zc = _exact_on(path, mc, zc, params, "cavitation Richardson coarse mesh", step_tol)
        q_c = _scalars(mc, zc, params, p_cav, path.p_rounding)
        scale = np.array([max(abs(q_f[0]), abs(q_f[1])), abs(q_f[1]), abs(q_f[2])])
        err = float((np.abs(q_f - q_c) / cav.richardson_divisor / scale).max())
        if err <= goal or m.x.size > max_nodes:
            break
        kappa *= min(0.9, max(0.3, (0.8 * goal / err) ** 0.25))
    if not err <= goal:
        raise ConvergenceError(
            f"mesh refinement did not reach tol={tol:g} (estimate {err:.2e}, {m.x.size} nodes)",
            residual=err,
            iterations=path.iterations,
            params=params.to_dict(),
            stage="cavitation mesh refinement",
            status=Status.MESH_REFINEMENT,
        )
    f, cum_d, cum_l = _forces(m, z, params, p_cav, path.p_rounding)
    p, th, H, _, c = unpack(z)
    rt = right_tails(m.x[-1], c, H[-1], params, p_cav)
    zones = _zones(m.x, th, rt["full"])
    defects = mass_defects(m.x, p + m.g - c, th, H[0], zones)
    if check_mass and defects and max(defects) > cav.mass_defect_limit:
        k = int(np.argmax(defects))
        raise ConvergenceError(
            f"the cavitated zone ({zones[k][0]:.4g}, {zones[k][1]:.4g}) does not conserve mass: "
            f"max |theta h/h* - 1| = {defects[k]:.2g} > {cav.mass_defect_limit:g} (the scheme's "
            "interior-zone defect on patterned scenes, numerics/NOTES.md)",
            residual=defects[k],
            iterations=path.iterations,
            params=params.to_dict(),
            stage="cavitation mass conservation",
            status=Status.MASS_DEFECT,
        )
    ends, R, _ = front_ratios(m, z, params, p_cav, cav.front_p_rounding)
    if check_mass and R.size and not R.max() <= cav.front_ratio:
        k = int(np.argmax(R))
        raise ConvergenceError(
            f"the pressure after the reformation at x = {m.x[ends[k] + 1]:.6g} is {R[k]:.3g} "
            f"times what the film builds over the interval before it (> {cav.front_ratio:g}: p is "
            "continuous at a reformation; a discrete state whose cavity runs past its front, "
            "numerics/NOTES.md)",
            residual=float(R[k]),
            iterations=path.iterations,
            params=params.to_dict(),
            stage="cavitation reformation",
            status=Status.REFORMATION_JUMP,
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
        error_estimate=err,
        nodes=int(m.x.size),
        iterations=path.iterations,
        wall_s=time.perf_counter() - t0,
        cumulative_drag_values=cum_d,
        cumulative_lift_values=cum_l,
        p_cav=p_cav,
        theta=th.copy(),
        cavitated_zones=zones,
    )
