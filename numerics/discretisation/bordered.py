"""The bordered tridiagonal linear solve of one Newton step.

The Jacobian of the discrete fixed-load problem is a tridiagonal core bordered by one
column and one row (the unknown c and the load equation)::

    [ A  b ]     A: N x N, one sub- and one super-diagonal (dl, dd, du),
    [ l  d ]     b = dr_core/dc (column), l = d(load)/d core (row), d = d(load)/dc.

Block elimination on the border: A [U V] = [rhs_core, b] (one tridiagonal LU with partial
pivoting, dgtsv's algorithm compiled in :mod:`softlube.numerics.discretisation.kernels`, for all right-hand sides at once),
S = d - l.V, x_c = (rhs_c - l.U)/S, x_core = U - V x_c. Cost O(N) per solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernels import border_update, tridiagonal_solve

__all__ = ["Jacobian", "solve_linear"]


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

    A [U V] = [rhs_core, b] (tridiagonal LU with partial pivoting: LAPACK dgtsv's algorithm,
    compiled, :func:`softlube.numerics.discretisation.kernels.tridiagonal_solve`); S = d - l.V;  x_c = (rhs_c - l.U)/S;
    x_core = U - V x_c. Raises numpy.linalg.LinAlgError when the core or the Schur
    complement is singular.
    """
    one = rhs.ndim == 1
    R = rhs[:, None] if one else rhs
    m = R.shape[1]
    core = np.empty((m + 1, J.b.size))  # one row per right-hand side: Y = core.T is laid
    core[:m] = R[:-1].T  # out in memory as dgtsv's (Fortran-order) result was
    core[m] = J.b
    info = tridiagonal_solve(_c(J.dl), _c(J.dd), _c(J.du), core)
    if info != 0:
        raise np.linalg.LinAlgError(f"singular tridiagonal core (zero pivot {info})")
    Y = core.T
    V = Y[:, m]
    # the O(N) inner products by einsum, not BLAS: a multi-threaded BLAS dot contending with
    # other processes on a shared 2-core machine was seen at ~1000x the product itself at
    # N = 1e4; without contention BLAS is 1.4-2.3x faster, a few microseconds
    # (verification/bench/scaling.py measures both)
    S = J.d - np.einsum("i,i->", J.l, V)
    if not np.isfinite(S) or S == 0.0:
        raise np.linalg.LinAlgError("singular Schur complement in the bordered solve")
    xc = (R[-1] - np.einsum("i,ij->j", J.l, Y[:, :m])) / S
    X = np.empty((J.b.size + 1, m))
    border_update(core, xc, X)  # X = [U - V xc; xc]
    return X[:, 0] if one else X


def _c(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float)
