"""Semismooth (generalised) Newton on the discrete cavitation system, and meshes for it.

The Fischer-Burmeister rows are piecewise smooth; Newton uses an element of their
generalised Jacobian (:func:`softlube.numerics.models.cavitation.fischer_burmeister`) and converges locally
superlinearly (Qi-Sun semismooth Newton). Steps are cut so that the film stays positive and
the max-norm residual decreases. Convergence is declared on the scaled step.

Meshes equidistribute the Hermite-Simpson indicator |F''''|^(1/5) (F = p', from nodes and
midpoints, as in :mod:`softlube.numerics.discretisation.mesh`), and Simpson's for the drag integrand
lam (2 theta/(3h) - h*/(2h^2)) (in a cavity F = 0 but the Couette shear theta/h is not);
at rupture and reformation F has a kink or a jump,
so the indicator concentrates nodes there (the spacing settles at ~kappa^5/|jump|).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sps

from ..discretisation import adaptation as meshing
from ..discretisation.cavitation_rows import (
    CavJacobian,
    interval_state,
    midpoint_pressure_partials,
    min_film,
    pack,
    residual_and_jacobian,
    solve_linear,
    unpack,
)
from ..discretisation.mesh import Mesh, make_mesh
from ..models.cavitation import cavity_indicator
from ..models.far_field import pressure_tail
from ..models.geometry import surface
from ..params import Params
from ..settings import DEFAULT_SETTINGS, CavitationSettings, SolverSettings
from .newton import newton as damped_newton

__all__ = [
    "CavProblem",
    "adapted_nodes",
    "corner_branches",
    "interpolate",
    "newton",
    "semismooth_settings",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class CavProblem:
    """One fixed-parameter discrete problem: parameters, cavitation pressure, FB scale, and
    the smoothing eps of the Fischer-Burmeister rows (0: exact), applied at the nodes and
    midpoints with |x| <= x_smooth only (outside, near the ambient far field where
    p -> 0 = p_cav, a smoothed row would cavitate the inlet film)."""

    params: Params
    p_cav: float
    P_s: float
    eps: float = 0.0
    x_smooth: float = 0.0
    cavity_weight: float | np.ndarray = 1.0

    def residual(self, mesh, z, jacobian=True):
        sm = None
        if self.eps > 0.0:
            sm = (
                self.eps * (np.abs(mesh.x) <= self.x_smooth),
                self.eps * (np.abs(mesh.xm) <= self.x_smooth),
            )
        return residual_and_jacobian(
            mesh,
            z,
            self.params,
            self.p_cav,
            self.P_s,
            jacobian,
            smoothing=sm,
            cavity_weight=self.cavity_weight,
        )


def _scaled_step(dz, z):
    dp, dth, dH, dm, dc = unpack(dz)
    p, _, H, _, c = unpack(z)
    return max(
        np.abs(dp).max() / max(np.abs(p).max(), 1e-300),
        np.abs(dth).max(),
        np.abs(dm).max() if dm.size else 0.0,
        abs(dc) / max(1.0, abs(c)),
        np.abs(dH).max() / max(abs(H[0]), 1e-300),
    )


@dataclass(frozen=True)
class CavSystem:
    """The discrete cavitation problem on one mesh, in the form the generic Newton of
    :mod:`softlube.numerics.solvers.newton` solves (residual, admissible, solve, step_size, params); the Jacobian it
    hands over is the generalised (semismooth) one of the Fischer-Burmeister rows."""

    mesh: Mesh
    prob: CavProblem
    #: the corner rule of :meth:`solve` on (the target's refinement; the continuation path
    #: keeps the plain semismooth steps)
    corners: bool = False
    #: |(a, b)| below which a midpoint's Fischer-Burmeister arguments are at the corner
    corner_radius: float = CavitationSettings.corner_radius

    @property
    def params(self) -> Params:
        return self.prob.params

    def residual(self, z, jacobian=True):
        r, J = self.prob.residual(self.mesh, z, jacobian)
        return r, (None if J is None else _Linearisation(J, z))

    def admissible(self, z) -> bool:
        return bool(min_film(self.mesh, z, self.prob.params.lam) > 0.0)

    def solve(self, lin, rhs):
        """The Newton step J dz = rhs; at the exact rows (eps = 0) re-solved with the
        corner rows of :func:`corner_branches` on their branch when there are any (with
        ``corners`` on only)."""
        dz = solve_linear(lin.J, rhs)
        if self.prob.eps > 0.0 or not self.corners:
            return dz
        fix = corner_branches(self.mesh, self.prob, lin.z, dz, self.corner_radius)
        if fix is None:
            return dz
        rows, A_rows, b_rows, rhs_rows = fix
        keep = np.ones(rhs.size - 1)
        keep[rows] = 0.0
        A = (sps.diags(keep) @ lin.J.A + A_rows).tocsc()
        b = lin.J.b * keep + b_rows
        rhs2 = rhs.copy()
        rhs2[rows] = rhs_rows
        log.debug("semismooth step: %d Fischer-Burmeister corner rows on a branch", rows.size)
        return solve_linear(CavJacobian(A=A, b=b, l=lin.J.l, d=lin.J.d), rhs2)

    @staticmethod
    def step_size(dz, z) -> float:
        """The scaled step (Newton's ``residual_floor`` stops it at rounding level)."""
        return _scaled_step(dz, z)


@dataclass(frozen=True)
class _Linearisation:
    """The Jacobian J at the state z (the corner rule of :meth:`CavSystem.solve` reads z)."""

    J: CavJacobian
    z: np.ndarray


def corner_branches(
    mesh: Mesh,
    prob: CavProblem,
    z: np.ndarray,
    dz: np.ndarray,
    radius: float = CavitationSettings.corner_radius,
):
    """The exact midpoint rows phi(a, b) = a + b - sqrt(a^2 + b^2) = 0, a = (p_m - p_cav)/P_s,
    b = 1 - m (w_i = 0: the plain Fischer-Burmeister row), whose linearisation the Newton
    step dz leaves: r = |(a, b)| < ``radius`` and |(da, db)| > r. phi is positively
    homogeneous of degree 1 with its kink at the corner a = b = 0, so its linearisation at z
    holds over a distance ~r only; a step that needs to
    go further (the solution on the other branch, far from the corner) was cut by the line
    search to ~r per iteration: the midpoint of an exit rupture interval at lam = 3572 ..
    8945 sat at (a, b) ~ (1e-9, 1e-9) while the solution had (0, 3.4e-5), and the iterates
    crept along the kink (t ~ 2e-4, residual 1e-9 for 60 iterations, numerics/NOTES.md).
    Each such row is put on the branch of the smaller of its predicted arguments, as in
    Newton on min(a, b) = 0 (primal-dual active set): a = 0 (cavitated, p_m = p_cav) if
    a + da < b + db, else b = 0 (full film, m = 1); the row then reads a + a'(z) dz = 0 or
    b + b'(z) dz = 0. Returns (rows, their sparse core
    rows, border entries, right-hand sides) or None when no row is at a corner."""
    lam = prob.params.lam
    _, th, _, m, _ = unpack(z)
    v = interval_state(mesh, z, lam)
    d = mesh.d
    a, b = (v["pm"] - prob.p_cav) / prob.P_s, 1.0 - m
    if np.isscalar(prob.cavity_weight):
        s = cavity_indicator(th)[0]
        w = prob.cavity_weight * s[:-1] * (1.0 - s[1:])
    else:
        w = np.asarray(prob.cavity_weight)
    dp, dth, dH, dm, dc = unpack(dz)
    cols, pm_c = midpoint_pressure_partials(d, v)
    step = (
        (cols[0] * dp[:-1] + cols[1] * dth[:-1] + cols[2] * dH[:-1] + cols[4] * dp[1:])
        + cols[5] * dth[1:]
        + pm_c * dc
    )
    da, db = step / prob.P_s, -dm
    rad = np.hypot(a, b)
    hit = np.flatnonzero((rad < radius) & (np.hypot(da, db) > rad) & (w == 0.0))
    if hit.size == 0:
        return None
    cav = (a + da)[hit] < (b + db)[hit]
    log.debug(
        "corner rows at x = %s: |(a, b)| = %s, step %s, on a = 0: %s",
        mesh.xm[hit],
        rad[hit],
        np.hypot(da, db)[hit],
        cav,
    )
    rows = 3 + 4 * hit
    n_core = z.size - 1
    ri, ci, vi = [], [], []
    for k, val in cols.items():  # a = 0: the partials of (p_m - p_cav)/P_s
        ri.append(rows[cav])
        ci.append(4 * hit[cav] + k)
        vi.append(val[hit[cav]] / prob.P_s)
    ri.append(rows[~cav])  # b = 0: the partial of 1 - m
    ci.append(4 * hit[~cav] + 3)
    vi.append(-np.ones(int((~cav).sum())))
    A_rows = sps.csc_matrix(
        (np.concatenate(vi), (np.concatenate(ri), np.concatenate(ci))), shape=(n_core, n_core)
    )
    b_rows = np.zeros(n_core)
    b_rows[rows[cav]] = pm_c[hit[cav]] / prob.P_s
    rhs_rows = np.where(cav, -a[hit], -b[hit])
    return rows, A_rows, b_rows, rhs_rows


def semismooth_settings(settings: SolverSettings) -> SolverSettings:
    """The caller's settings with the semismooth line search of ``settings.cavitation``: a
    weaker sufficient decrease and deeper cuts than the smooth model's (a generalised
    Jacobian is only locally a descent direction near the switching points)."""
    cav = settings.cavitation
    return replace(
        settings,
        line_search_decrease=cav.line_search_decrease,
        line_search_min=cav.line_search_min,
        line_search_floor=cav.line_search_floor,
    )


def newton(
    mesh: Mesh,
    z0: np.ndarray,
    prob: CavProblem,
    *,
    step_tol: float = 1e-11,
    max_iter: int = 40,
    stage: str = "newton",
    corners: bool = False,
    settings: SolverSettings = DEFAULT_SETTINGS,
):
    """Semismooth Newton: the generic damped Newton (:func:`softlube.numerics.solvers.newton.newton`) on
    :class:`CavSystem` (``corners``: its corner rule on), with the line search of
    :func:`semismooth_settings` and the residual floor ``settings.cavitation.residual_floor``
    max(1, P_s); returns (z, iterations). ConvergenceError on failure."""
    cav = settings.cavitation
    res = damped_newton(
        CavSystem(mesh, prob, corners, cav.corner_radius),
        z0,
        step_tol=step_tol,
        max_iter=max_iter,
        stage=stage,
        settings=semismooth_settings(settings),
        residual_floor=cav.residual_floor * max(1.0, prob.P_s),
    )
    return res.z, res.iterations


def merged(mesh: Mesh, z: np.ndarray, lam: float):
    """Nodes and midpoints interleaved (shape 2n+1) with F = p', p and theta there."""
    p, th, _, m, _ = unpack(z)
    v = interval_state(mesh, z, lam)
    n = mesh.d.size
    y = np.empty(2 * n + 1)
    F = np.empty(2 * n + 1)
    P = np.empty(2 * n + 1)
    T = np.empty(2 * n + 1)
    y[0::2], y[1::2] = mesh.x, mesh.xm
    F[0:-1:2], F[-1], F[1::2] = v["FL"], v["FR"][-1], v["Fm"]
    P[0::2], P[1::2] = p, v["pm"]
    T[0::2], T[1::2] = th, m
    return y, F, P, T


def adapted_nodes(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    kappa: float,
    X: float,
    settings: SolverSettings = DEFAULT_SETTINGS,
    d_min: float = 0.0,
) -> np.ndarray:
    """Nodes on [-X, X] equidistributing kappa/|F''''|^(1/5), with the pattern floor and
    the far-field grading of :mod:`softlube.numerics.discretisation.mesh`; no spacing below ``d_min`` (the
    continuation path's meshes, ``settings.cavitation.path_spacing_floor``)."""
    y, F, P, T = merged(mesh, z, params.lam)
    H, c = unpack(z)[2][0], z[-1]
    h = P + surface(y, params) - c
    wall = params.lam * (2.0 * T / (3.0 * h) - H / (2.0 * h * h))  # drag integrand
    d4 = np.maximum(meshing.fourth_derivative(y, F), meshing.fourth_derivative(y, wall))
    with np.errstate(divide="ignore"):
        d = np.minimum(
            kappa / np.maximum(d4, 1e-300) ** 0.2, settings.far_spacing * np.maximum(np.abs(y), 1.0)
        )
    d = np.minimum(np.maximum(d, d_min), meshing.pattern_spacing(params, settings.n_pattern))
    d_far = meshing.pattern_spacing(params, settings.n_pattern)
    yy = np.unique(np.concatenate([y[(y > -X) & (y < X)], np.linspace(-X, X, 401)]))
    inside = (yy >= y[0]) & (yy <= y[-1])
    dd = np.where(
        inside,
        np.interp(yy, y, d),
        np.minimum(settings.far_spacing * np.maximum(np.abs(yy), 1.0), d_far),
    )
    rho = meshing.limit_ratio(1.0 / dd, yy, settings.spacing_growth)
    return meshing.equidistribute_capped(yy, rho, params, settings)


def interpolate(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    x_new: np.ndarray,
    *,
    regimes: bool = False,
    p_cav: float = 0.0,
    film_linear: bool = False,
):
    """z carried to the nodes x_new: p by its cubic Hermite interpolant (falling back to a
    log-linear film where that would thin the film), theta and m linearly through the
    nodes and midpoints (clipped to <= 1), h* and c as they are. Returns (mesh, z).

    ``regimes=True`` (for a converged exact state): each new node and midpoint instead takes
    the regime of the nearest old node or midpoint, full (theta = 1, p as above) or
    cavitated (p = p_cav, theta = min(h*/h, 1): the Couette flux of the zone, F = 0), so the
    carried state satisfies the complementarity and a cavity's mass balance. theta jumps at a
    reformation point; interpolated linearly across it, a new node there got a theta on the
    cavity indicator's ramp with p > p_cav (lam = 5, alpha = 0.1, beta = 1: theta = 0.994,
    residual 0.2 on its reformation row, Newton steps of scaled size 4-20 that did not
    converge in 40 iterations nor down the smoothing ladder; with the regimes carried the
    same re-solve takes 8 iterations).

    ``film_linear=True``: p = h - g + c with the film h log-linear through the old nodes
    and midpoints (positive wherever the old state's film is), in place of p's cubic
    Hermite interpolant. At small lam F = p' = lam (h - h*)/h^3 is so steep in h that an
    interval resolves p but not p': lam = 0.05, alpha = 0.1, beta = 4, the path's state
    with F = -68 and -81 at the ends of an interval whose secant slope is -32; p's
    interpolant at new nodes there halved the film and closed a Hermite midpoint film."""
    lam = params.lam
    p, _, H, _, c = unpack(z)
    y, F, P, T = merged(mesh, z, lam)
    x = mesh.x
    i = np.clip(np.searchsorted(x, x_new, side="right") - 1, 0, x.size - 2)
    dx = x[i + 1] - x[i]
    t = (x_new - x[i]) / dx
    t2, t3 = t * t, t * t * t
    Fn = F[0::2]
    p_new = (
        (2 * t3 - 3 * t2 + 1) * p[i]
        + (t3 - 2 * t2 + t) * dx * Fn[i]
        + (-2 * t3 + 3 * t2) * p[i + 1]
        + (t3 - t2) * dx * Fn[i + 1]
    )
    g_new = surface(x_new, params)
    # a guess with a closed film (the solver's projection of a continuation guess) gives NaN
    # here and is refused by its callers' min_film > 0 (not a FloatingPointError)
    with np.errstate(invalid="ignore", divide="ignore"):
        h_log = np.exp(np.interp(x_new, y, np.log(P + surface(y, params) - c)))
    # film_linear on the thin film only (h < 10 h*): in the far field, where h >> h* and
    # p ~ lam/(3x^3), the log-linear film across intervals of 0.05 is off by ~1e-2 in h and
    # so in p (lam = 7.9e-3, alpha = 0.46, beta = -2.58: p = -1.1e-2 at x = -4 .. -8 and
    # no convergence from there, numerics/NOTES.md)
    bad = ~(p_new + g_new - c > 0.5 * h_log) | (film_linear & (h_log < 10.0 * H[0]))
    p_new[bad] = h_log[bad] - g_new[bad] + c
    xm = 0.5 * (x_new[:-1] + x_new[1:])
    th_new = np.minimum(np.interp(x_new, y, T), 1.0)
    m_new = np.minimum(np.interp(xm, y, T), 1.0)
    m_out = make_mesh(x_new, params)
    if regimes:
        # cavitated where 1 - theta dominates (p - p_cav)/P_s: at an exact state one of the
        # two is zero
        P_s = max(float(np.abs(p).max()), 1e-12)
        cav = (1.0 - T) > np.maximum((P - p_cav) / P_s, 0.0)
        # a node between two cavitated midpoints is cavitated: the plain rows' interior zone
        # (flux left free, cavitation_discretisation) carries nodes with theta = 1 and
        # p ~ 1e-5 P_s between midpoints at theta ~ 0.8 (lam = 5, alpha = 0.1, beta = 1)
        cav[2:-2:2] |= cav[1:-3:2] & cav[3:-1:2]

        def regime(xq):
            j = np.clip(np.searchsorted(y, xq, side="right") - 1, 0, y.size - 2)
            return cav[np.where(xq - y[j] <= y[j + 1] - xq, j, j + 1)]

        on, om = regime(x_new), regime(xm)
        p_new = np.where(on, p_cav, p_new)
        th_new = np.where(on, np.minimum(H[0] / (p_new + m_out.g - c), 1.0), 1.0)
        hm = 0.5 * (p_new[:-1] + p_new[1:]) + m_out.gm - c
        m_new = np.where(om, np.minimum(H[0] / hm, 1.0), 1.0)
    # with film_linear, new nodes beyond the old ends (the half-width grows with
    # |c| + |beta|/2) take the far field: the log-linear film extrapolates h as a constant
    # (lam = 7.9e-3, alpha = 0.46, beta = -2.58: the target's mesh reached x = +-41.8
    # against the path's +-40.0, p = -151 there, the load row's residual 274, no
    # convergence). Not without it: there p's cubic is extrapolated as before (the far
    # field there moved the answer at (5, 0.1, 1) by 3.8e-7 in c, numerics/NOTES.md)
    out = ((x_new < x[0]) | (x_new > x[-1])) & film_linear
    if out.any():
        xo = x_new[out]
        T = pressure_tail(xo, c, H[0], params)[0]
        p_o = np.where(xo < x[0], T, np.maximum(T, p_cav))
        h_o = p_o + m_out.g[out] - c
        p_new[out] = p_o
        th_new[out] = np.where(p_o > p_cav, 1.0, np.minimum(H[0] / h_o, 1.0))
        mo = (m_out.xm < x[0]) | (m_out.xm > x[-1])
        if mo.any():  # (film_linear here)
            xmo = m_out.xm[mo]
            Tm = pressure_tail(xmo, c, H[0], params)[0]
            pm_o = np.where(xmo < x[0], Tm, np.maximum(Tm, p_cav))
            m_new[mo] = np.where(
                pm_o > p_cav, 1.0, np.minimum(H[0] / (pm_o + m_out.gm[mo] - c), 1.0)
            )
    return m_out, pack(p_new, th_new, np.full(x_new.size, H[0]), m_new, c)
