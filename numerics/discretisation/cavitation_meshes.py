"""Meshes and mesh transfer for the cavitation model's discrete states (the rows of
:mod:`softlube.numerics.discretisation.cavitation_rows`).

Meshes equidistribute the Hermite-Simpson indicator |F''''|^(1/5) (F = p', from nodes and
midpoints, as in :mod:`softlube.numerics.discretisation.adaptation`), and Simpson's for the
drag integrand lam (2 theta/(3h) - h*/(2h^2)) (in a cavity F = 0 but the Couette shear
theta/h is not); at rupture and reformation F has a kink or a jump, so the indicator
concentrates nodes there (the spacing settles at ~kappa^5/|jump|). A state is carried to new
nodes by its cubic Hermite interpolant, optionally keeping each node's regime.
"""

from __future__ import annotations

import numpy as np

from ..models.cavitation import wall_drag
from ..models.far_field import pressure_tail
from ..models.geometry import surface
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from . import adaptation as meshing
from .cavitation_rows import interval_state, pack, unpack
from .mesh import Mesh, make_mesh

__all__ = ["adapted_nodes", "interpolate", "merged"]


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
    wall = wall_drag(h, T, H, params.lam)  # drag integrand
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
    fronts: bool = False,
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
    interpolant at new nodes there halved the film and closed a Hermite midpoint film.

    ``fronts=True`` (with ``regimes``): the new nodes and midpoints inside an old
    reformation interval take the side of its front estimate, not the nearest old point's
    regime (:func:`_at_fronts`; the refinement's second start, ``cavitation_context``)."""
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
        p_new, th_new, m_new = _carried_regimes(
            m_out, p, H[0], c, (y, F, P, T), p_new, p_cav, fronts
        )
    if film_linear:
        _far_field_nodes(m_out, x[0], x[-1], params, c, H[0], p_cav, p_new, th_new, m_new)
    return m_out, pack(p_new, th_new, np.full(x_new.size, H[0]), m_new, c)


def _carried_regimes(m_out, p, H0, c, merged_old, p_new, p_cav, fronts=False):
    """Each new node and midpoint of m_out takes the regime of the nearest old node or
    midpoint (``merged_old``: their positions y, slopes F, pressures P, liquid fractions T):
    full (p_new as interpolated, theta = 1) or cavitated (p = p_cav, theta = min(h*/h, 1));
    with ``fronts``, inside an old reformation interval the side of its front estimate
    instead (:func:`_at_fronts`). Returns (p, theta, m) on m_out."""
    y, F_old, P, T = merged_old
    x_new, xm = m_out.x, m_out.xm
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
    if fronts:
        _at_fronts(y, F_old, P, T, p_cav, x_new, xm, on, om, p_new)
    p_new = np.where(on, p_cav, p_new)
    th_new = np.where(on, np.minimum(H0 / (p_new + m_out.g - c), 1.0), 1.0)
    hm = 0.5 * (p_new[:-1] + p_new[1:]) + m_out.gm - c
    m_new = np.where(om, np.minimum(H0 / hm, 1.0), 1.0)
    return p_new, th_new, m_new


def _at_fronts(y, F, P, T, p_cav, x_new, xm, on, om, p_new) -> None:
    """In place: the regimes (``on``, ``om``) and pressures of the new nodes and midpoints
    strictly inside an old reformation interval (old node x_i cavitated, x_{i+1} full; y, F,
    P, T the old nodes and midpoints interleaved) from its front estimate x_f = x_{i+1} -
    (p_{i+1} - p_cav)/F_{i+1} (p continuous, rising with the film's slope F_{i+1}, as
    :func:`~softlube.numerics.discretisation.cavitation_fronts.moved_fronts` estimates it):
    cavitated before x_f, full after it with p = p_cav + F_{i+1} (x - x_f). The nearest old
    point's regime put the front at a quarter or three quarters of the old interval: at
    (5.226, 1, 0), p_cav = -1e-3, the path's reformation interval of 0.2 ended at 12.011 with
    x_f = 11.992, and the refinement's nodes at 11.961 and 11.989 were carried full; its
    exact solve crept along their Fischer-Burmeister kinks (line-search cuts to 1/32 ..
    1/256, the reformation interval's m at -0.5 .. -0.8) and did not converge, nor did the
    plain rows or the ladder."""
    xo, To = y[0::2], T[0::2]
    cav = To < 1.0 - 1e-9
    for i in np.flatnonzero(cav[:-1] & ~cav[1:]):
        Fr = F[2 * i + 2]
        rise = P[2 * i + 2] - p_cav
        if not (Fr > 0.0 and rise >= 0.0):
            continue
        x_f = min(max(xo[i + 1] - rise / Fr, xo[i]), xo[i + 1])
        for xq, reg, pq in ((x_new, on, p_new), (xm, om, None)):
            inside = (xq > xo[i]) & (xq < xo[i + 1])
            reg[inside] = xq[inside] < x_f
            if pq is not None:
                full = inside & (xq >= x_f)
                pq[full] = p_cav + Fr * (xq[full] - x_f)


def _far_field_nodes(m_out, x0, xn, params, c, H0, p_cav, p_new, th_new, m_new) -> None:
    """In place: the nodes and midpoints of m_out beyond the old ends [x0, xn] take the far
    field (p = T(x) on the left, max(T, p_cav) on the right; theta = h*/h where cavitated)."""
    # with film_linear, new nodes beyond the old ends (the half-width grows with
    # |c| + |beta|/2) take the far field: the log-linear film extrapolates h as a constant
    # (lam = 7.9e-3, alpha = 0.46, beta = -2.58: the target's mesh reached x = +-41.8
    # against the path's +-40.0, p = -151 there, the load row's residual 274, no
    # convergence). Not without it: there p's cubic is extrapolated as before (the far
    # field there moved the answer at (5, 0.1, 1) by 3.8e-7 in c, numerics/NOTES.md)
    x_new = m_out.x
    out = (x_new < x0) | (x_new > xn)
    if out.any():
        xo = x_new[out]
        T = pressure_tail(xo, c, H0, params)[0]
        p_o = np.where(xo < x0, T, np.maximum(T, p_cav))
        h_o = p_o + m_out.g[out] - c
        p_new[out] = p_o
        th_new[out] = np.where(p_o > p_cav, 1.0, np.minimum(H0 / h_o, 1.0))
        mo = (m_out.xm < x0) | (m_out.xm > xn)
        if mo.any():
            xmo = m_out.xm[mo]
            Tm = pressure_tail(xmo, c, H0, params)[0]
            pm_o = np.where(xmo < x0, Tm, np.maximum(Tm, p_cav))
            m_new[mo] = np.where(pm_o > p_cav, 1.0, np.minimum(H0 / (pm_o + m_out.gm[mo] - c), 1.0))
