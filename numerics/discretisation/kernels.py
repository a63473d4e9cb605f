"""Compiled (numba) loops of one Newton step: the Hermite-Simpson rows of the full-Sommerfeld
model, their Jacobian, and the tridiagonal solve of the bordered system's core.

Each loop does, element by element and in the same order, the floating-point operations of
the numpy expressions it replaces (:func:`softlube.numerics.discretisation.hermite_simpson.evaluate` and
:func:`softlube.numerics.discretisation.hermite_simpson.jacobian_of` with :data:`softlube.numerics.models.full_sommerfeld.FULL_SOMMERFELD`, LAPACK
dgtsv), so the values are the same; sums are numpy's pairwise summation (:func:`pairwise_sum`).
One pass over the mesh instead of ~50 array passes: at N ~ 6000 nodes a residual takes
~0.07 ms (was ~0.7 ms) and its Jacobian ~0.2 ms (was ~0.5 ms); the tridiagonal elimination
is latency-bound (a division on every row's dependency chain) and gains little over dgtsv,
the border's assembly more (``python benchmarks/profile_solver.py``,
``benchmarks/scaling.py``). ``error_model="numpy"``: a zero film gives inf or
nan (refused by the caller through h_min), not a ZeroDivisionError, as numpy does.

The equations (paper eqs. 6a-c; h = p + g - c, F = lam (h - h*)/h^3, on each interval of
width d with the c, h* copies of its left node):

    p_m = (p_i + p_{i+1})/2 + d (F_i - F_{i+1})/8,
    r_HS = p_{i+1} - p_i - d (F_i + 4 F_m + F_{i+1})/6,
    Q_i = d (p_i + p_{i+1})/2 + d^2 (F_i - F_{i+1})/12.
"""

from __future__ import annotations

import numba
import numpy as np

from .compile_notice import install as _install_compile_notice

__all__ = ["hs_jacobian", "hs_rows", "pairwise_sum", "tridiagonal_solve"]

_JIT = {"error_model": "numpy", "nogil": True}
_install_compile_notice(__name__)  # one line on stderr before the first (uncached) compile


def _jit(fn):
    """``numba.njit`` with numba's on-disk cache where numba finds a writable place for it
    (next to this file, else its user-wide cache directory), and without one where it finds
    none (a read-only install with a read-only HOME: numba then raises "cannot cache
    function"): the loops are compiled at every start instead (~8 s). A shared temporary
    directory is not used as a fallback: numba loads its cache files with pickle, so a cache
    that another user can write is not safe to read."""
    try:
        return numba.njit(cache=True, **_JIT)(fn)
    except RuntimeError:  # numba.core.caching: no cache locator available for this file
        return numba.njit(cache=False, **_JIT)(fn)


@_jit
def _leaf(a, lo, n):
    # numpy's pairwise-sum leaf (n <= 128): 8 accumulators, then the rest in order
    if n < 8:
        res = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    stop = n - n % 8
    while i < stop:
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@_jit
def _pw(a, lo, n):
    # numpy's pairwise summation (umath loops_utils): halve (to a multiple of 8) down to
    # blocks of <= 128, sum left + right; the recursion on an explicit stack (numba's cache
    # does not handle recursive functions)
    if n <= 128:
        return _leaf(a, lo, n)
    los = np.empty(64, np.int64)
    ns = np.empty(64, np.int64)
    stage = np.empty(64, np.int64)
    vals = np.empty(64)
    top = 0
    nv = 0
    los[0], ns[0], stage[0] = lo, n, 0
    while top >= 0:
        m = ns[top]
        if m <= 128:
            vals[nv] = _leaf(a, los[top], m)
            nv += 1
            top -= 1
            continue
        n2 = m // 2
        n2 -= n2 % 8
        if stage[top] == 0:
            stage[top] = 1
            top += 1
            los[top], ns[top], stage[top] = los[top - 1], n2, 0
        elif stage[top] == 1:
            stage[top] = 2
            top += 1
            los[top], ns[top], stage[top] = los[top - 1] + n2, m - n2, 0
        else:
            nv -= 1
            vals[nv - 1] = vals[nv - 1] + vals[nv]
            top -= 1
    return vals[0]


@_jit
def pairwise_sum(a):
    """a.sum() as numpy computes it for a contiguous float64 array (pairwise summation)."""
    return _pw(a, 0, a.size)


@_jit
def hs_rows(d, g, gm, z, lam, r, q):
    """Fill r[1 : 2n+1] (the Hermite-Simpson and h*-copy rows) and q (Q_i, shape (n,)) for
    the state z; return (h_min over nodes and midpoints (nan if any film is nan), sum Q)."""
    n = d.size
    cc = z[-1]
    hms = np.empty(n)
    for i in range(n):
        p0 = z[2 * i]
        p1 = z[2 * i + 2]
        H = z[2 * i + 1]
        di = d[i]
        hL = p0 + g[i] - cc
        hR = p1 + g[i + 1] - cc
        ih = 1.0 / hL
        FL = lam * (hL - H) * (ih * ih * ih)
        ih = 1.0 / hR
        FR = lam * (hR - H) * (ih * ih * ih)
        pm = 0.5 * (p0 + p1) + di * (FL - FR) / 8.0
        hm = pm + gm[i] - cc
        hms[i] = hm
        ih = 1.0 / hm
        Fm = lam * (hm - H) * (ih * ih * ih)
        r[2 * i + 1] = p1 - p0 - di * (FL + 4.0 * Fm + FR) / 6.0
        r[2 * i + 2] = z[2 * i + 3] - H
        q[i] = di * 0.5 * (p0 + p1) + di * di * (FL - FR) / 12.0
    # the smallest film in separate loops (a min in the loop above halves its speed)
    hmin = np.inf
    bad = False
    for i in range(n):
        h = hms[i]
        bad |= h != h
        hmin = min(hmin, h)
    for i in range(n + 1):
        h = z[2 * i] + g[i] - cc
        bad |= h != h
        hmin = min(hmin, h)
    if bad:
        hmin = np.nan
    return hmin, pairwise_sum(q)


@_jit
def hs_jacobian(d, g, gm, z, lam, dl, dd, du, b, l, qc):
    """Fill the interior entries of the bordered Jacobian at z (the boundary rows' entries
    and the tails' partials are set by the caller: dd[0], dd[N-1], dl[N-2], du[0], b[0],
    b[N-1], l[N-1]); qc receives dQ_i/dc, whose pairwise sum is returned."""
    n = d.size
    cc = z[-1]
    dd[0] = 1.0
    for i in range(n):
        p0 = z[2 * i]
        p1 = z[2 * i + 2]
        H = z[2 * i + 1]
        di = d[i]
        hL = p0 + g[i] - cc
        hR = p1 + g[i + 1] - cc
        ih = 1.0 / hL
        ih3 = ih * ih * ih
        FL = lam * (hL - H) * ih3
        FhL = lam * (3.0 * H - 2.0 * hL) * ih3 * ih
        FHL = -lam * ih3
        ih = 1.0 / hR
        ih3 = ih * ih * ih
        FR = lam * (hR - H) * ih3
        FhR = lam * (3.0 * H - 2.0 * hR) * ih3 * ih
        FHR = -lam * ih3
        pm = 0.5 * (p0 + p1) + di * (FL - FR) / 8.0
        hm = pm + gm[i] - cc
        ih = 1.0 / hm
        ih3 = ih * ih * ih
        Fhm = lam * (3.0 * H - 2.0 * hm) * ih3 * ih
        FHm = -lam * ih3
        pm_pi = 0.5 + di * FhL / 8.0
        pm_pj = 0.5 - di * FhR / 8.0
        pm_c = di * (-FhL + FhR) / 8.0
        pm_H = di * (FHL - FHR) / 8.0
        Fm_pi = Fhm * pm_pi
        Fm_pj = Fhm * pm_pj
        Fm_c = Fhm * (pm_c - 1.0)
        Fm_H = Fhm * pm_H + FHm
        d2 = di * di / 12.0
        k = 2 * i
        dl[k] = -1.0 - di * (FhL + 4.0 * Fm_pi) / 6.0
        dd[k + 1] = -di * (FHL + 4.0 * Fm_H + FHR) / 6.0
        du[k + 1] = 1.0 - di * (4.0 * Fm_pj + FhR) / 6.0
        b[k + 1] = -di * (-FhL + 4.0 * Fm_c - FhR) / 6.0
        dl[k + 1] = -1.0
        du[k + 2] = 1.0
        dd[k + 2] = 0.0
        b[k + 2] = 0.0
        qc[i] = d2 * (-FhL + FhR)
        # l[0:-2:2] += Q_pi, then l[2::2] += Q_pj; l[1:-2:2] += Q_H (l starts at zero)
        if i == 0:
            l[0] = 0.0 + (0.5 * di + d2 * FhL)
        else:
            l[k] = l[k] + (0.5 * di + d2 * FhL)
        l[k + 2] = 0.0 + (0.5 * di - d2 * FhR)
        l[k + 1] = 0.0 + d2 * (FHL - FHR)
    return pairwise_sum(qc)


@_jit
def tridiagonal_solve(dl, dd, du, B):
    """Solve A Y = B in place for a tridiagonal A (sub-, main and super-diagonals dl, dd,
    du, not modified) and the right-hand sides B[j] (shape (m, N): one row per right-hand
    side), by Gaussian elimination with partial pivoting: LAPACK dgtsv's algorithm, operation
    for operation (so the same numbers). Returns 0, or k > 0 when the k-th pivot is zero
    (A singular), as dgtsv's info."""
    N = dd.size
    nr = B.shape[0]
    D = dd.copy()
    L = dl.copy()
    U = du.copy()
    for i in range(N - 1):
        if abs(D[i]) >= abs(L[i]):  # no row interchange
            if D[i] != 0.0:
                fact = L[i] / D[i]
                D[i + 1] = D[i + 1] - fact * U[i]
                for j in range(nr):
                    B[j, i + 1] = B[j, i + 1] - fact * B[j, i]
            else:
                return i + 1
            if i < N - 2:
                L[i] = 0.0
        else:  # interchange rows i and i + 1
            fact = D[i] / L[i]
            D[i] = L[i]
            temp = D[i + 1]
            D[i + 1] = U[i] - fact * temp
            if i < N - 2:
                L[i] = U[i + 1]
                U[i + 1] = -fact * L[i]
            U[i] = temp
            for j in range(nr):
                temp = B[j, i]
                B[j, i] = B[j, i + 1]
                B[j, i + 1] = temp - fact * B[j, i + 1]
    if D[N - 1] == 0.0:
        return N
    for j in range(nr):
        b = B[j]
        b[N - 1] = b[N - 1] / D[N - 1]
        if N > 1:
            b[N - 2] = (b[N - 2] - U[N - 2] * b[N - 1]) / D[N - 2]
        for i in range(N - 3, -1, -1):
            b[i] = (b[i] - U[i] * b[i + 1] - L[i] * b[i + 2]) / D[i]
    return 0


@_jit
def far_nodes(x_end, d_last, x_far, cap, grading, spacing):
    """The loop of :func:`softlube.numerics.solvers.truncation.extension_nodes`: x_{k+1} = min(x_k + d_k, x_far),
    d_k = min(d_last (x_k/x_end)^grading, spacing max(x_k, 1), cap), from x_end to x_far.
    Returns (the nodes, the last d)."""
    out = np.empty(64)
    k = 0
    x = x_end
    d = 0.0
    while x < x_far:
        d = min(d_last * (x / x_end) ** grading, spacing * max(x, 1.0), cap)
        x = min(x + d, x_far)
        if k == out.size:
            grown = np.empty(2 * out.size)
            grown[:k] = out[:k]
            out = grown
        out[k] = x
        k += 1
    return out[:k].copy(), d


@_jit
def border_update(core, xc, X):
    """X[i, j] = U_j[i] - V[i] xc[j] for the eliminated core (core[j] = U_j, core[m] = V)
    and X[N, j] = xc[j]: the bordered solve's last step (the product, then the
    difference, as numpy's outer and subtract)."""
    m = xc.size
    N = core.shape[1]
    for i in range(N):
        v = core[m, i]
        for j in range(m):
            X[i, j] = core[j, i] - v * xc[j]
    for j in range(m):
        X[N, j] = xc[j]
