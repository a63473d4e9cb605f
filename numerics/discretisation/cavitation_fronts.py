"""Reformation fronts, cavitated zones and mass conservation of a discrete cavitation state.

Functions of a state z of :mod:`softlube.numerics.discretisation.cavitation_rows` on its mesh:
the reformation rows' weights, the front ratios (is p continuous at each reformation?), the
front moves that restore that continuity, the flank ratio of a sealed film, the zones'
mass defects and the zones themselves.
"""

from __future__ import annotations

import math

import numpy as np

from ..models.cavitation import cavity_indicator
from ..models.geometry import surface_slope
from ..params import Params
from ..settings import CavitationSettings
from .cavitation_rows import pack, unpack

__all__ = [
    "cavitated_zones",
    "flank_ratio",
    "front_ratios",
    "mass_defects",
    "moved_fronts",
    "reformation_weights",
]


def reformation_weights(z, k_w: float = 1.0) -> np.ndarray:
    """w_i = k_w s_i (1 - s_{i+1}) of the reformation rows at the state z."""
    s = cavity_indicator(unpack(z)[1])[0]
    return k_w * s[:-1] * (1.0 - s[1:])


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


def mass_defects(x, h, theta, h_star, zones) -> tuple[float, ...]:
    """Per cavitated zone, max |theta h / h* - 1| over its cavitated nodes: in a cavity p' = 0
    and the flux lam h theta - h^3 p' = lam h* is Couette, so theta h = h* (mass conservation)."""
    cav = theta < 1.0 - 1e-9
    out = []
    for x0, x1 in zones:
        sel = cav & (x >= x0) & (x <= x1)
        out.append(float(np.abs(h[sel] * theta[sel] / h_star - 1.0).max()) if sel.any() else 0.0)
    return tuple(out)


def cavitated_zones(x, th, right_full: bool):
    """(x_start, x_end) of every run of cavitated nodes (theta < 1); x_end = inf when the
    film stays ruptured to the right far field."""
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
