"""Forces of a discrete cavitation state: wall-form drag, the cylinder's shear and
pressure-drag parts, lift, and the cumulative drag and lift, with each reformation
interval's integrals split at its front.
"""

from __future__ import annotations

import numpy as np

from ..models.cavitation import right_tails, shear_drag, wall_drag
from ..models.far_field import friction_tail, load_tail, pressure_drag_tail, shear_tail
from ..models.geometry import surface, surface_slope
from ..params import Params
from .cavitation_fronts import front_ratios
from .cavitation_rows import interval_state, unpack
from .interval import hermite_load

__all__ = ["forces", "reformation_intervals", "scalars"]


_GAUSS3 = np.polynomial.legendre.leggauss(3)


def reformation_intervals(m, z, params: Params, p_cav: float, p_rounding: float):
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
                wq @ wall_drag(h, th, hs, lam),
                wq @ shear_drag(h, th, hs, lam),
                wq @ (-surface_slope(x, params) * pq),
                wq @ pq,
            ]
        out.append((int(e), tuple(float(v) for v in total)))
    return out


def forces(m, z, params: Params, p_cav: float, p_rounding: float):
    """Wall-form drag (theta-consistent), cylinder shear/pressure parts, lift, and the
    cumulative (cylinder-form) drag and lift at the nodes (``p_rounding``: of the
    reformation intervals, :func:`front_ratios`)."""
    lam = params.lam
    p, th, H, mm, c = unpack(z)
    v = interval_state(m, z, lam)
    Hl = H[:-1]

    def wall(h, t):
        return wall_drag(h, t, Hl, lam)

    def shear(h, t):
        return shear_drag(h, t, Hl, lam)

    def simpson(L, M, R):
        return m.d * (L + 4.0 * M + R) / 6.0

    wall_i = simpson(wall(v["hL"], th[:-1]), wall(v["hm"], mm), wall(v["hR"], th[1:]))
    shear_i = simpson(shear(v["hL"], th[:-1]), shear(v["hm"], mm), shear(v["hR"], th[1:]))
    pres_i = simpson(
        -surface_slope(m.x[:-1], params) * p[:-1],
        -surface_slope(m.xm, params) * v["pm"],
        -surface_slope(m.x[1:], params) * p[1:],
    )
    lift_i = hermite_load(m.d, p, v["FL"], v["FR"])
    for e, parts in reformation_intervals(m, z, params, p_cav, p_rounding):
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


def scalars(m, z, params, p_cav, p_rounding):
    """(c, h*, mu): what the error estimate compares."""
    f = forces(m, z, params, p_cav, p_rounding)[0]
    _, _, H, _, c = unpack(z)
    return np.array([c, H[0], 0.75 * f["drag"]])
