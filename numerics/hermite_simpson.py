"""Hermite-Simpson (4th-order Lobatto IIIA) discretisation of the fixed-load problem.

The first-order system on the truncated domain [x_0, x_n] is

    p'   = F(x, p; c, h*) = lam (h - h*)/h^3,   h = p + g(x) - c,
    c'   = 0,   h*' = 0,
    Lam' = p                       (cumulative load),

with separated boundary conditions

    p(x_0) = T(x_0; c, h*),   Lam(x_0) = 0,
    p(x_n) = T(x_n; c, h*),   Lam(x_n) + W_tail(c, h*) = 4/3,

where T and W_tail are the far-field series of :mod:`numerics.far_field`. On each
interval [x_i, x_{i+1}] of width d_i the Hermite-Simpson equations are

    p_m  = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8,
    p_{i+1} - p_i = d_i (F_i + 4 F_m + F_{i+1})/6,
    Lam_{i+1} - Lam_i = d_i (p_i + p_{i+1})/2 + d_i^2 (F_i - F_{i+1})/12,

(the last is the exact integral of the cubic Hermite interpolant of p). The unknowns are
ordered node by node, z = [p_0, c_0, h*_0, Lam_0, p_1, ...], so the Jacobian is banded
with 5 sub- and 2 super-diagonals::

    row  0 (BC p)  : x x x . | . . . .
    row  1 (BC Lam): . . . x | . . . .
    rows 2-5 (i=0) : x x x . | x . . .      E1  (p equation)
                     . x . . | . x . .      c_1 - c_0
                     . . x . | . . x .      h*_1 - h*_0
                     x x x x | x . . x      E4  (load)
    ...
so one Newton step costs O(n) (LAPACK gbsv through scipy.linalg.solve_banded).
"""

from __future__ import annotations

import numpy as np

from .far_field import load_tail, pressure_tail
from .params import Params

__all__ = ["BANDS", "LOAD", "Mesh", "make_mesh", "pack", "residual_and_jacobian", "unpack"]

LOAD = 4.0 / 3.0
BANDS = (5, 2)  # (lower, upper) bandwidths of the Jacobian


class Mesh:
    """Nodes x (shape (n+1,)), interval widths d, midpoints, and the surface g there."""

    __slots__ = ("d", "g", "gm", "x", "xm")

    def __init__(self, x: np.ndarray, g: np.ndarray, gm: np.ndarray):
        self.x = x
        self.d = np.diff(x)
        self.xm = 0.5 * (x[:-1] + x[1:])
        self.g = g
        self.gm = gm

    @property
    def n_nodes(self) -> int:
        return self.x.size


def make_mesh(x: np.ndarray, params: Params) -> Mesh:
    from .geometry import surface

    x = np.asarray(x, dtype=float)
    return Mesh(x, surface(x, params), surface(0.5 * (x[:-1] + x[1:]), params))


def pack(p: np.ndarray, c: float, h_star: float, lam_cum: np.ndarray) -> np.ndarray:
    z = np.empty((p.size, 4))
    z[:, 0] = p
    z[:, 1] = c
    z[:, 2] = h_star
    z[:, 3] = lam_cum
    return z.ravel()


def unpack(z: np.ndarray):
    z = z.reshape(-1, 4)
    return z[:, 0], z[:, 1], z[:, 2], z[:, 3]


def flux_function(h, H, lam):
    """F = lam (h - H)/h^3 and its partials dF/dh = lam (3H - 2h)/h^4, dF/dH = -lam/h^3."""
    ih = 1.0 / h
    ih3 = ih * ih * ih
    F = lam * (h - H) * ih3
    Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih
    FH = -lam * ih3
    return F, Fh, FH


def interval_values(mesh: Mesh, p, c, H, lam):
    """Film thickness and F at left/right nodes and midpoints of each interval.

    Every interval uses the c, h* copies of its left node.

    Returns
    -------
    dict of ndarrays, shape (n,) each: hL, hR, hm, FL, FR, Fm, FhL, FhR, Fhm, FHL, FHR, FHm, pm
    """
    d = mesh.d
    cl, Hl = c[:-1], H[:-1]
    hL = p[:-1] + mesh.g[:-1] - cl
    hR = p[1:] + mesh.g[1:] - cl
    FL, FhL, FHL = flux_function(hL, Hl, lam)
    FR, FhR, FHR = flux_function(hR, Hl, lam)
    pm = 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 8.0
    hm = pm + mesh.gm - cl
    Fm, Fhm, FHm = flux_function(hm, Hl, lam)
    return {"hL": hL, "hR": hR, "hm": hm, "FL": FL, "FR": FR, "Fm": Fm, "FhL": FhL, "FhR": FhR,
            "Fhm": Fhm, "FHL": FHL, "FHR": FHR, "FHm": FHm, "pm": pm}


def min_film(mesh: Mesh, z: np.ndarray, lam: float) -> float:
    """Smallest film thickness over nodes and Hermite midpoints (inf-safe)."""
    p, c, H, _ = unpack(z)
    cl = c[:-1]
    hL = p[:-1] + mesh.g[:-1] - cl
    hR = p[1:] + mesh.g[1:] - cl
    hmin = min(hL.min(), hR.min())
    if not hmin > 0.0:
        return hmin
    FL = flux_function(hL, H[:-1], lam)[0]
    FR = flux_function(hR, H[:-1], lam)[0]
    pm = 0.5 * (p[:-1] + p[1:]) + mesh.d * (FL - FR) / 8.0
    return min(hmin, (pm + mesh.gm - cl).min())


def residual(mesh: Mesh, z: np.ndarray, params: Params) -> np.ndarray:
    return residual_and_jacobian(mesh, z, params, jacobian=False)[0]


def residual_and_jacobian(mesh: Mesh, z: np.ndarray, params: Params, jacobian: bool = True):
    """Residual r(z), shape (4(n+1),), and the banded Jacobian, shape (8, 4(n+1)).

    The banded storage is scipy's: ab[u + i - j, j] = J[i, j] with (l, u) = BANDS.
    """
    lam = params.lam
    p, c, H, Lc = unpack(z)
    nn = p.size
    n = nn - 1
    d = mesh.d
    v = interval_values(mesh, p, c, H, lam)
    FL, FR, Fm = v["FL"], v["FR"], v["Fm"]

    r = np.empty(4 * nn)
    x0, xn = mesh.x[0], mesh.x[-1]
    T0, T0c, T0h = pressure_tail(x0, c[0], H[0], params)
    Tn, Tnc, Tnh = pressure_tail(xn, c[-1], H[-1], params)
    W, Wc, Wh = load_tail(x0, xn, c[-1], H[-1], params)
    r[0] = p[0] - T0
    r[1] = Lc[0]
    ri = r[2 : 2 + 4 * n].reshape(n, 4)
    ri[:, 0] = p[1:] - p[:-1] - d * (FL + 4.0 * Fm + FR) / 6.0
    ri[:, 1] = c[1:] - c[:-1]
    ri[:, 2] = H[1:] - H[:-1]
    ri[:, 3] = Lc[1:] - Lc[:-1] - (d * 0.5 * (p[:-1] + p[1:]) + d * d * (FL - FR) / 12.0)
    r[4 * n + 2] = p[-1] - Tn
    r[4 * n + 3] = Lc[-1] + W - LOAD
    if not jacobian:
        return r, None

    FhL, FhR, Fhm = v["FhL"], v["FhR"], v["Fhm"]
    FHL, FHR, FHm = v["FHL"], v["FHR"], v["FHm"]
    # midpoint pressure derivatives
    pm_pi = 0.5 + d * FhL / 8.0
    pm_pj = 0.5 - d * FhR / 8.0
    pm_c = d * (-FhL + FhR) / 8.0
    pm_H = d * (FHL - FHR) / 8.0
    Fm_pi = Fhm * pm_pi
    Fm_pj = Fhm * pm_pj
    Fm_c = Fhm * (pm_c - 1.0)
    Fm_H = Fhm * pm_H + FHm
    E1_pi = -1.0 - d * (FhL + 4.0 * Fm_pi) / 6.0
    E1_pj = 1.0 - d * (4.0 * Fm_pj + FhR) / 6.0
    E1_c = -d * (-FhL + 4.0 * Fm_c - FhR) / 6.0
    E1_H = -d * (FHL + 4.0 * Fm_H + FHR) / 6.0
    d2 = d * d / 12.0
    E4_pi = -(0.5 * d + d2 * FhL)
    E4_pj = -(0.5 * d - d2 * FhR)
    E4_c = -d2 * (-FhL + FhR)
    E4_H = -d2 * (FHL - FHR)

    lo, up = BANDS
    N = 4 * nn
    ab = np.zeros((lo + up + 1, N))

    def put(rows, cols, vals):
        ab[up + rows - cols, cols] = vals

    i = np.arange(n)
    base = 4 * i
    rE1 = 2 + base
    rc = rE1 + 1
    rH = rE1 + 2
    rE4 = rE1 + 3
    put(rE1, base, E1_pi)
    put(rE1, base + 1, E1_c)
    put(rE1, base + 2, E1_H)
    put(rE1, base + 4, E1_pj)
    put(rc, base + 1, -1.0)
    put(rc, base + 5, 1.0)
    put(rH, base + 2, -1.0)
    put(rH, base + 6, 1.0)
    put(rE4, base, E4_pi)
    put(rE4, base + 1, E4_c)
    put(rE4, base + 2, E4_H)
    put(rE4, base + 3, -1.0)
    put(rE4, base + 4, E4_pj)
    put(rE4, base + 7, 1.0)
    # boundary rows
    put(np.array([0, 0, 0, 1]), np.array([0, 1, 2, 3]), np.array([1.0, -T0c, -T0h, 1.0]))
    rn = 4 * n
    put(np.array([rn + 2] * 3 + [rn + 3] * 3),
        np.array([rn, rn + 1, rn + 2, rn + 3, rn + 1, rn + 2]),
        np.array([1.0, -Tnc, -Tnh, 1.0, Wc, Wh]))
    return r, ab
