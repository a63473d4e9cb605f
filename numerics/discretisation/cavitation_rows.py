"""Hermite-Simpson discretisation of the cavitation model (:mod:`softlube.numerics.models.cavitation`).

On nodes x_0 < ... < x_n the unknowns are

    z = [p_0, theta_0, h*_0, m_0,  p_1, theta_1, h*_1, m_1,  ...,  p_n, theta_n, h*_n,  c],

theta_i the liquid fraction at node i and m_i the liquid fraction at the Hermite midpoint of
interval i (h* copied node by node as in the full model). Per interval, with
F = lam (h theta - h*)/h^3 (:func:`softlube.numerics.models.cavitation.flux`) and the interval's left h*,

    p_m = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8,
    HS_i :  p_{i+1} - p_i - d_i (F_i + 4 F_m + F_{i+1})/6 = 0,     F_m = F(h_m, m_i),
    FBm_i:  phi((p_m - p_cav)/P_s, 1 - m_i) = 0,
    copy :  h*_{i+1} - h*_i = 0,
    FBn  :  phi((p_{i+1} - p_cav)/P_s, 1 - theta_{i+1}) = 0,

plus p_0 = T(x_0), FBn_0, the right-end row (p_n = T(x_n) where the film is full there,
theta_n h_n = h*_n where it is ruptured: see below) and the load
sum_i Q_i + W_tails = 4/3 (Q_i the exact integral of the Hermite cubic). In a full film
theta = m = 1 and these are the full-Sommerfeld Hermite-Simpson rows (4th order); in a
cavitated zone p = p_cav at nodes and midpoints, whence F_i = F_{i+1} = -2 F_m.

Cavity rows. p = p_cav at nodes and midpoints only forces F_i = F_{i+1} (= -2 F_m): F = f,
a constant, through a zone, with theta h - h* = h^3 f/lam, a flux defect those rows leave
free (the Lobatto IIIA scheme's marginal mode on the index-2 cavity equation 0 = F(theta));
at (lam, alpha, beta) = (5, 0.1, 1) an interior zone carried max |theta h/h* - 1| = 0.54. A
zone that reaches the right end is pinned by the right-end row theta_n h_n = h*_n. So on an
interval whose left node is cavitated the midpoint row is instead

    g_i = theta_i - h*_i/h_i = 0          (F_i = 0: the Couette flux, upwind)

and m_i is set by HS_i alone: in a zone F = 0 at every node, so theta h = h* node by node;
on the reformation interval (left node cavitated, right full) m_i carries the sub-interval
reformation point, and the rupture interval (left node full) keeps FBm_i, so a rupture gets
the two conditions p = p_cav, p' = 0 as at the exit. These rows do not make p continuous
at a reformation (with m_i free, a cavity that runs past the true front and a pressure jump
at its first full node satisfy them too): the solver moves such fronts upstream between
Newton solves (``cavitation_solver.moved_fronts``). The switch is the blend

    MID_i = w_i g_i + (1 - w_i) FBm_i,   w_i = s_i = clip((1 - theta_i)/THETA_RAMP, 0, 1)

(:func:`softlube.numerics.models.cavitation.cavity_indicator`): w = 0 on full nodes, so full-film rows are
the plain ones; w = 1 where theta_i <= 1 - THETA_RAMP; between (the first nodes after a
rupture, theta ~ 1) a blend, harmless since g_i = FBm_i = 0 there at F = 0. The blend is
used at the target only (``cavity_weight`` 1 there, 0 along the path and with any smoothing
on; the target's first exact solve raises it 0 -> 1 in steps if 1 at once fails): along the
continuation path zones are born, merge and move, and a row that switches with theta stalled
the semismooth steps there (lam = 0.05, beta = 0: a 2-cycle at the rupture node); the path
keeps the plain rows and the target's exact solve removes the zone defect.

Jacobian: sparse core (c excluded) + border, solved with one sparse LU (SuperLU) for two
right-hand sides and a scalar Schur complement: O(n) per Newton step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import splu

from ..models.cavitation import cavity_indicator, fischer_burmeister, flux, right_state, right_tails
from ..models.far_field import load_tail, pressure_tail
from ..models.full_sommerfeld import LOAD
from ..params import Params
from .interval import hermite_load, hermite_midpoint
from .mesh import Mesh

__all__ = [
    "CavJacobian",
    "interval_state",
    "min_film",
    "pack",
    "residual_and_jacobian",
    "solve_linear",
    "unpack",
]


def unpack(z: np.ndarray):
    """(p, theta, h*, m, c): nodal p, theta, h*; midpoint liquid fractions m; scalar c."""
    core = z[:-1]
    p, th, H = core[0::4], core[1::4], core[2::4]
    m = core[3::4]
    return p, th, H, m, z[-1]


def pack(p, theta, H, m, c) -> np.ndarray:
    n = p.size - 1
    z = np.empty(4 * n + 4)
    z[0:-1:4] = p
    z[1:-1:4] = theta
    z[2:-1:4] = H
    z[3:-1:4] = m
    z[-1] = c
    return z


@dataclass(frozen=True)
class CavJacobian:
    """Sparse core A (d core rows/d core unknowns), border column b = d core/dc, load row l
    and corner d."""

    A: sps.csc_matrix
    b: np.ndarray
    l: np.ndarray
    d: float

    def to_dense(self) -> np.ndarray:
        n = self.b.size
        J = np.zeros((n + 1, n + 1))
        J[:n, :n] = self.A.toarray()
        J[:n, n] = self.b
        J[n, :n] = self.l
        J[n, n] = self.d
        return J


def solve_linear(J: CavJacobian, rhs: np.ndarray) -> np.ndarray:
    """Solve J x = rhs by block elimination on c; LinAlgError if singular."""
    one = rhs.ndim == 1
    R = rhs[:, None] if one else rhs
    try:
        lu = splu(J.A)
    except RuntimeError as exc:
        raise np.linalg.LinAlgError(f"singular core ({exc})") from None
    Y = lu.solve(np.column_stack([R[:-1], J.b]))
    V = Y[:, -1]
    S = J.d - J.l @ V
    if not np.isfinite(S) or S == 0.0:
        raise np.linalg.LinAlgError("singular Schur complement in the bordered solve")
    xc = (R[-1] - J.l @ Y[:, :-1]) / S
    X = np.vstack([Y[:, :-1] - np.outer(V, xc), xc[None, :]])
    return X[:, 0] if one else X


def interval_state(mesh: Mesh, z: np.ndarray, lam: float) -> dict:
    """Films, fluxes F and their partials at left/right nodes and midpoints (interval's h*)."""
    p, th, H, m, c = unpack(z)
    Hl = H[:-1]
    hL = p[:-1] + mesh.g[:-1] - c
    hR = p[1:] + mesh.g[1:] - c
    FL, FLh, FLt, FLH = flux(hL, th[:-1], Hl, lam)
    FR, FRh, FRt, FRH = flux(hR, th[1:], Hl, lam)
    pm = hermite_midpoint(mesh.d, p, FL, FR)
    hm = pm + mesh.gm - c
    Fm, Fmh, Fmt, FmH = flux(hm, m, Hl, lam)
    return {
        "hL": hL,
        "hR": hR,
        "hm": hm,
        "pm": pm,
        "FL": FL,
        "FR": FR,
        "Fm": Fm,
        "FLh": FLh,
        "FLt": FLt,
        "FLH": FLH,
        "FRh": FRh,
        "FRt": FRt,
        "FRH": FRH,
        "Fmh": Fmh,
        "Fmt": Fmt,
        "FmH": FmH,
    }


def midpoint_pressure_partials(d: np.ndarray, v: dict):
    """Partials of the Hermite midpoint pressure p_m = (p_i + p_j)/2 + d (F_i - F_j)/8 per
    interval (d its widths, v its :func:`interval_state`): a dict by column offset from p_i
    (0 p_i, 1 theta_i, 2 h*_i, 4 p_j, 5 theta_j) and the partial by c."""
    cols = {
        0: 0.5 + d * v["FLh"] / 8.0,
        1: d * v["FLt"] / 8.0,
        2: d * (v["FLH"] - v["FRH"]) / 8.0,
        4: 0.5 - d * v["FRh"] / 8.0,
        5: -d * v["FRt"] / 8.0,
    }
    return cols, d * (v["FRh"] - v["FLh"]) / 8.0


def min_film(mesh: Mesh, z: np.ndarray, lam: float) -> float:
    p, _, _, _, c = unpack(z)
    h = p + mesh.g - c
    if not h.min() > 0.0:
        return float(h.min())
    return float(min(h.min(), interval_state(mesh, z, lam)["hm"].min()))


def residual_and_jacobian(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    p_cav: float,
    P_s: float,
    jacobian: bool = True,
    smoothing=None,
    cavity_weight: float = 1.0,
):
    """Residual (ordered: BC_L, FBn_0, per interval [HS, FBm, copy, FBn], BC_R, load) and
    the bordered :class:`CavJacobian` (None when ``jacobian`` is False).

    ``smoothing``: None (the exact complementarity) or a pair (eps at the nodes, eps at the
    midpoints) of the smoothed Fischer-Burmeister function (a continuation device).
    ``cavity_weight``: k in w_i = k s_i (1 - s_{i+1}) of the reformation rows (1: the
    scheme; 0: the plain midpoint rows of the continuation path), or an array: the weights
    w_i themselves, held fixed (the solver's outer loop, see cavitation_solver)."""
    lam = params.lam
    p, th, H, m, c = unpack(z)
    n = p.size - 1
    d = mesh.d
    Hl = H[:-1]
    v = interval_state(mesh, z, lam)
    FL, FR, Fm, pm = v["FL"], v["FR"], v["Fm"], v["pm"]
    x0, xn = mesh.x[0], mesh.x[-1]
    T0, T0c, T0h = pressure_tail(x0, c, H[0], params)
    Tn, Tnc, Tnh, right_full = right_state(xn, c, H[-1], params, p_cav)
    hn = p[-1] + mesh.g[-1] - c
    Wl, Wlc, Wlh = load_tail(x0, None, c, H[0], params)
    rt = right_tails(xn, c, H[-1], params, p_cav)
    Q = hermite_load(d, p, FL, FR)
    e_n, e_m = (0.0, 0.0) if smoothing is None else smoothing
    fbn, fbn_a, fbn_b = fischer_burmeister((p - p_cav) / P_s, 1.0 - th, e_n)
    fbm, fbm_a, fbm_b = fischer_burmeister((pm - p_cav) / P_s, 1.0 - m, e_m)
    # reformation rows: w_i = s_i (1 - s_{i+1}) is 1 on an interval whose left node is
    # cavitated and right node full, 0 elsewhere (s = cavity indicator); the smoothed rows
    # of the continuation path keep w = 0 (see the module docstring)
    s, s_t = cavity_indicator(th)
    fixed = not np.isscalar(cavity_weight)
    k_w = 0.0 if fixed else cavity_weight  # a fixed w has no partials
    w = np.asarray(cavity_weight) if fixed else k_w * s[:-1] * (1.0 - s[1:])
    # flux defect (theta h - h*)/max(h, h*) at the left node: theta - h*/h in a cavity
    # (h >= h* there), bounded by 1 in a full film where h << h*
    big = v["hL"] >= Hl
    den = np.where(big, v["hL"], Hl)
    gL = (th[:-1] * v["hL"] - Hl) / den
    mid = w * gL + (1.0 - w) * fbm

    N = 4 * n + 3
    r = np.empty(N + 1)
    r[0] = p[0] - T0
    r[1] = fbn[0]
    r[2 : N - 1 : 4] = p[1:] - p[:-1] - d * (FL + 4.0 * Fm + FR) / 6.0
    r[3 : N - 1 : 4] = mid
    r[4 : N - 1 : 4] = H[1:] - H[:-1]
    r[5 : N - 1 : 4] = fbn[1:]
    # right end: full film -> p_n = T(x_n); ruptured -> the cavity's far field theta h = h*
    # (p_n = p_cav is already the FB row's; this pins the zone's flux, F_n = 0)
    r[N - 1] = p[-1] - Tn if right_full else th[-1] - H[-1] / hn
    r[N] = Q.sum() + Wl + rt["load"] - LOAD
    if not jacobian:
        return r, None

    fb = (fbn_a, fbn_b, fbm_a, fbm_b, fbm)
    blend = (w, k_w, s, s_t, gL, big, den)
    ends = (T0c, T0h, Tnc, Tnh, right_full, hn, Wlc, Wlh, rt)
    return r, _jacobian(mesh, v, P_s, th, H, fb, blend, ends)


class _Entries:
    """COO entries of the sparse core in the order they are added (the CSC conversion sums
    duplicates in that order)."""

    def __init__(self):
        self.rows, self.cols, self.vals = [], [], []

    def add(self, row, col, val):
        rr, cc, vv = np.broadcast_arrays(np.atleast_1d(row), np.atleast_1d(col), np.atleast_1d(val))
        self.rows.append(rr.ravel())
        self.cols.append(cc.ravel())
        self.vals.append(vv.ravel())

    def matrix(self, N: int) -> sps.csc_matrix:
        data = (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols)))
        return sps.csc_matrix(data, shape=(N, N))


def _jacobian(mesh: Mesh, v: dict, P_s: float, th, H, fb, blend, ends) -> CavJacobian:
    """The bordered Jacobian of :func:`residual_and_jacobian` from what it evaluated: ``v``
    its :func:`interval_state`, ``fb`` the Fischer-Burmeister partials (nodes a, b;
    midpoints a, b) and the midpoint value, ``blend`` the reformation rows' (w, k_w, s,
    ds/dtheta, g_L, h_L >= h*, max(h_L, h*)), ``ends`` the far-field partials
    (T0_c, T0_h*, Tn_c, Tn_h*, right end full, h_n, W_c, W_h*, the right tails)."""
    d = mesh.d
    n = d.size
    N = 4 * n + 3
    fbn_a, fbn_b, fbm_a, fbm_b, fbm = fb
    w = blend[0]
    T0c, T0h, Tnc, Tnh, right_full, hn, Wlc, Wlh, rt = ends
    i4 = 4 * np.arange(n)  # column of p_i; theta_i +1, H_i +2, m_i +3, p_{i+1} +4, theta_{i+1} +5
    hs = 2 + i4
    pm_cols, pm_c = midpoint_pressure_partials(d, v)
    e = _Entries()
    e.add(0, 0, 1.0)
    e.add(0, 2, -T0h)
    e.add(1, 0, fbn_a[0] / P_s)
    e.add(1, 1, -fbn_b[0])
    Fm_c = _hs_entries(e, d, v, i4, pm_cols, pm_c)
    om = 1.0 - w
    for k, val in pm_cols.items():  # midpoint rows: (1 - w) FBm + w gL + (gL - FBm) dw
        e.add(hs + 1, i4 + k, om * fbm_a / P_s * val)
    e.add(hs + 1, i4 + 3, -om * fbm_b)
    gL_h = _blend_entries(e, v, th, H[:-1], i4, blend, fbm)
    e.add(hs + 2, i4 + 6, np.ones(n))  # copy rows
    e.add(hs + 2, i4 + 2, -np.ones(n))
    e.add(hs + 3, i4 + 4, fbn_a[1:] / P_s)  # FBn rows
    e.add(hs + 3, i4 + 5, -fbn_b[1:])
    if right_full:
        e.add(N - 1, 4 * n, 1.0)
        e.add(N - 1, 4 * n + 2, -Tnh)
    else:
        e.add(N - 1, 4 * n, H[-1] / hn**2)
        e.add(N - 1, 4 * n + 1, 1.0)
        e.add(N - 1, 4 * n + 2, -1.0 / hn)
    b = np.zeros(N)
    b[0] = -T0c
    b[2 : N - 1 : 4] = -d / 6.0 * (-v["FLh"] + 4.0 * Fm_c - v["FRh"])
    b[3 : N - 1 : 4] = om * fbm_a / P_s * pm_c - w * gL_h
    b[N - 1] = -Tnc if right_full else -H[-1] / hn**2
    l, dc = _load_row(d, v, i4, N, Wlc, Wlh, rt)
    return CavJacobian(A=e.matrix(N), b=b, l=l, d=dc)


def _hs_entries(e: _Entries, d, v: dict, i4, pm_cols: dict, pm_c) -> np.ndarray:
    """The Hermite-Simpson rows' core entries, -d/6 (F_L + 4 F_m + F_R) + p_j - p_i; returns
    dF_m/dc (their border column needs it)."""
    n = d.size
    Fmh = v["Fmh"]
    Fm_cols = {k: Fmh * val for k, val in pm_cols.items()}
    Fm_cols[2] = Fm_cols[2] + v["FmH"]
    Fm_cols[3] = v["Fmt"]
    FL_cols = {0: v["FLh"], 1: v["FLt"], 2: v["FLH"]}
    FR_cols = {4: v["FRh"], 5: v["FRt"], 2: v["FRH"]}
    for k in range(6):
        val = -d / 6.0 * (FL_cols.get(k, 0.0) + 4.0 * Fm_cols.get(k, 0.0) + FR_cols.get(k, 0.0))
        if k == 0:
            val = val - 1.0
        if k == 4:
            val = val + 1.0
        e.add(2 + i4, i4 + k, val * np.ones(n))
    return Fmh * (pm_c - 1.0)


def _blend_entries(e: _Entries, v: dict, th, Hl, i4, blend, fbm) -> np.ndarray:
    """The midpoint rows' entries of w g_L and of the blend's weight, (g_L - FBm) dw;
    returns dg_L/dh_L (the border column needs it)."""
    w, k_w, s, s_t, gL, big, den = blend
    # partials of gL wrt h_L, theta_L, h*_L on each side of the kink h = h*
    gL_h = np.where(big, Hl / v["hL"] ** 2, th[:-1] / Hl)
    gL_t = v["hL"] / den
    gL_H = np.where(big, -1.0 / v["hL"], -th[:-1] * v["hL"] / Hl**2)
    hs = 2 + i4
    e.add(hs + 1, i4 + 0, w * gL_h)
    e.add(hs + 1, i4 + 1, w * gL_t)
    e.add(hs + 1, i4 + 2, w * gL_H)
    jump = (gL - fbm) * k_w  # times d(s_i (1 - s_{i+1}))
    e.add(hs + 1, i4 + 1, jump * (1.0 - s[1:]) * s_t[:-1])
    e.add(hs + 1, i4 + 5, -jump * s[:-1] * s_t[1:])
    return gL_h


def _load_row(d, v: dict, i4, N: int, Wlc: float, Wlh: float, rt: dict):
    """The load row: l = d(load)/d(p, h*) and d = d(load)/dc (the Hermite loads and the
    tails)."""
    l = np.zeros(N)
    d2 = d * d / 12.0
    np.add.at(l, i4, 0.5 * d + d2 * v["FLh"])
    np.add.at(l, i4 + 1, d2 * v["FLt"])
    np.add.at(l, i4 + 2, d2 * (v["FLH"] - v["FRH"]))
    np.add.at(l, i4 + 4, 0.5 * d - d2 * v["FRh"])
    np.add.at(l, i4 + 5, -d2 * v["FRt"])
    l[2] += Wlh
    l[N - 1] += rt["load_h"]
    dc = float((d2 * (v["FRh"] - v["FLh"])).sum() + Wlc + rt["load_c"])
    return l, dc
