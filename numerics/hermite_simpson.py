"""Hermite-Simpson (4th-order Lobatto IIIA) discretisation of the fixed-load problem.

The first-order system on the truncated domain [x_0, x_n] is

    p'  = F(x, p; c, h*) = lam (h - h*)/h^3,   h = p + g(x) - c,   h*' = 0,

with boundary conditions p(x_0) = T(x_0; c, h*), p(x_n) = T(x_n; c, h*) and the load

    sum_i Q_i + W_tail(c, h*) = 4/3,

where T and W_tail are the far-field series of :mod:`numerics.far_field`. On each
interval [x_i, x_{i+1}] of width d_i the Hermite-Simpson equations are

    p_m  = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8,
    p_{i+1} - p_i = d_i (F_i + 4 F_m + F_{i+1})/6,
    Q_i  = d_i (p_i + p_{i+1})/2 + d_i^2 (F_i - F_{i+1})/12,

(Q_i is the exact integral of the cubic Hermite interpolant of p). The unknowns are
z = [p_0, h*_0, p_1, h*_1, ..., p_n, h*_n, c]: h* is carried node by node (h*_{i+1} = h*_i)
so that the fixed-c core is tridiagonal, and c borders it. The Jacobian is

    [ A  b ]     A: (2n+2) x (2n+2), one sub- and one super-diagonal,
    [ l  d ]     b = dr/dc (column), l = d(load)/d(p, h*) (row), d = d(load)/dc,

with core rows [BC left, (HS_0, h*_1 - h*_0), ..., (HS_{n-1}, h*_n - h*_{n-1}), BC right]::

    BC_L : x x . . . .
    HS_0 : x x x . . .        (p_0, h*_0, p_1)
    copy : . x . x . .        (h*_0, h*_1)
    HS_1 : . . x x x .
    ...
    BC_R : . . . . x x

A bordered solve (one tridiagonal LU with partial pivoting, LAPACK dgtsv, for two
right-hand sides, plus a scalar Schur complement) costs O(n) per Newton step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg.lapack import dgtsv

from .far_field import load_tail, pressure_tail
from .params import Params

__all__ = [
    "LOAD",
    "Jacobian",
    "Mesh",
    "flux_function",
    "interval_values",
    "make_mesh",
    "min_film",
    "pack",
    "residual_and_jacobian",
    "solve_linear",
    "unpack",
]

LOAD = 4.0 / 3.0


class Mesh:
    """Nodes x (shape (n+1,)), interval widths d, midpoints, and the surface g there."""

    __slots__ = ("d", "g", "gm", "x", "xm")

    def __init__(self, x: np.ndarray, g: np.ndarray, gm: np.ndarray):
        self.x = x
        self.d = np.diff(x)
        self.xm = 0.5 * (x[:-1] + x[1:])
        self.g = g
        self.gm = gm


def make_mesh(x: np.ndarray, params: Params) -> Mesh:
    from .geometry import surface

    x = np.asarray(x, dtype=float)
    return Mesh(x, surface(x, params), surface(0.5 * (x[:-1] + x[1:]), params))


def pack(p: np.ndarray, c: float, h_star, lam_cum=None) -> np.ndarray:
    """z = [p_0, h*_0, ..., p_n, h*_n, c] (``lam_cum`` is accepted and ignored)."""
    z = np.empty(2 * p.size + 1)
    z[0:-1:2] = p
    z[1:-1:2] = h_star
    z[-1] = c
    return z


def unpack(z: np.ndarray):
    """(p, c, h*, None): p and h* per node; c broadcast to the nodes (a read-only view)."""
    p = z[0:-1:2]
    H = z[1:-1:2]
    c = np.broadcast_to(z[-1], p.shape)
    return p, c, H, None


@dataclass(frozen=True)
class Jacobian:
    """Bordered Jacobian: tridiagonal core (sub-, main and super-diagonals ``dl``, ``dd``,
    ``du``), border column ``b`` (dr_core/dc), row ``l`` (d load/d core), corner ``d``."""

    dl: np.ndarray
    dd: np.ndarray
    du: np.ndarray
    b: np.ndarray
    l: np.ndarray
    d: float

    def to_dense(self) -> np.ndarray:
        n = self.b.size
        J = np.zeros((n + 1, n + 1))
        idx = np.arange(n)
        J[idx, idx] = self.dd
        J[idx[1:], idx[:-1]] = self.dl
        J[idx[:-1], idx[1:]] = self.du
        J[:n, n] = self.b
        J[n, :n] = self.l
        J[n, n] = self.d
        return J


def solve_linear(J: Jacobian, rhs: np.ndarray) -> np.ndarray:
    """Solve J x = rhs (rhs shape (N,) or (N, m)) by block elimination on the border c.

    A [U V] = [rhs_core, b] (LAPACK dgtsv: tridiagonal LU with partial pivoting);
    S = d - l.V;  x_c = (rhs_c - l.U)/S;  x_core = U - V x_c.
    Raises numpy.linalg.LinAlgError when the core or the Schur complement is singular.
    """
    one = rhs.ndim == 1
    R = rhs[:, None] if one else rhs
    m = R.shape[1]
    core = np.empty((J.b.size, m + 1))
    core[:, :m] = R[:-1]
    core[:, m] = J.b
    *_, Y, info = dgtsv(J.dl, J.dd, J.du, core, overwrite_b=1)
    if info != 0:
        raise np.linalg.LinAlgError(f"singular tridiagonal core (dgtsv info {info})")
    V = Y[:, m]
    S = J.d - J.l @ V
    if not np.isfinite(S) or S == 0.0:
        raise np.linalg.LinAlgError("singular Schur complement in the bordered solve")
    xc = (R[-1] - J.l @ Y[:, :m]) / S
    X = np.empty((J.b.size + 1, m))
    np.subtract(Y[:, :m], np.outer(V, xc), out=X[:-1])
    X[-1] = xc
    return X[:, 0] if one else X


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
    """Smallest film thickness over nodes and Hermite midpoints."""
    p, _, H, _ = unpack(z)
    cc = z[-1]
    hL = p[:-1] + mesh.g[:-1] - cc
    hR = p[1:] + mesh.g[1:] - cc
    hmin = min(hL.min(), hR.min())
    if not hmin > 0.0:
        return hmin
    FL = flux_function(hL, H[:-1], lam)[0]
    FR = flux_function(hR, H[:-1], lam)[0]
    pm = 0.5 * (p[:-1] + p[1:]) + mesh.d * (FL - FR) / 8.0
    return min(hmin, (pm + mesh.gm - cc).min())


def residual_and_jacobian(mesh: Mesh, z: np.ndarray, params: Params, jacobian: bool = True):
    """Residual r(z), shape (2n+3,) ordered like z (core rows, then the load), and the
    bordered :class:`Jacobian` (None when ``jacobian`` is False)."""
    lam = params.lam
    p, c, H, _ = unpack(z)
    cc = z[-1]
    nn = p.size
    n = nn - 1
    d = mesh.d
    v = interval_values(mesh, p, c, H, lam)
    FL, FR, Fm = v["FL"], v["FR"], v["Fm"]

    r = np.empty(2 * nn + 1)
    x0, xn = mesh.x[0], mesh.x[-1]
    T0, T0c, T0h = pressure_tail(x0, cc, H[0], params)
    Tn, Tnc, Tnh = pressure_tail(xn, cc, H[-1], params)
    W, Wc, Wh = load_tail(x0, xn, cc, H[-1], params)
    Q = d * 0.5 * (p[:-1] + p[1:]) + d * d * (FL - FR) / 12.0
    r[0] = p[0] - T0
    r[1:2 * n + 1:2] = p[1:] - p[:-1] - d * (FL + 4.0 * Fm + FR) / 6.0
    r[2:2 * n + 2:2] = H[1:] - H[:-1]
    r[2 * n + 1] = p[-1] - Tn
    r[-1] = Q.sum() + W - LOAD
    if not jacobian:
        return r, None

    FhL, FhR, Fhm = v["FhL"], v["FhR"], v["Fhm"]
    FHL, FHR, FHm = v["FHL"], v["FHR"], v["FHm"]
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
    Q_pi = 0.5 * d + d2 * FhL
    Q_pj = 0.5 * d - d2 * FhR
    Q_c = d2 * (-FhL + FhR)
    Q_H = d2 * (FHL - FHR)

    N = 2 * nn
    dd = np.zeros(N)
    dd[0] = 1.0
    dd[1:2 * n + 1:2] = E1_H
    dd[N - 1] = -Tnh
    dl = np.empty(N - 1)
    dl[0:2 * n:2] = E1_pi
    dl[1:2 * n:2] = -1.0
    dl[N - 2] = 1.0
    du = np.empty(N - 1)
    du[0] = -T0h
    du[1:2 * n:2] = E1_pj
    du[2:2 * n + 1:2] = 1.0
    b = np.zeros(N)
    b[0] = -T0c
    b[1:2 * n + 1:2] = E1_c
    b[N - 1] = -Tnc
    l = np.zeros(N)
    l[0:-2:2] += Q_pi
    l[2::2] += Q_pj
    l[1:-2:2] += Q_H
    l[N - 1] += Wh
    return r, Jacobian(dl=dl, dd=dd, du=du, b=b, l=l, d=float(Q_c.sum() + Wc))
