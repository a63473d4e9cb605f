"""Vectorised bracketed root finding: safeguarded Newton-bisection on many brackets at once.

Used by the dry contact (:mod:`softlube.numerics.reduced.dry_contact`) for the extrema of the gap function and the
patch ends. Each root is found to |dx| < 1e-15 |x| + 1e-16 x_scale.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError, Status

__all__ = ["rtsafe", "sign_change_roots"]

_XTOL_REL = 1e-15  # root tolerance in x, relative ...
_XTOL_ABS = 1e-16  # ... plus this times the domain half-length
_MAX_ROOT_ITER = 200  # rtsafe: ~60 bisections already reach 1 ulp from any bracket


def rtsafe(fun, a, b, x_scale):
    """Roots of ``fun`` in the brackets ``[a_i, b_i]``, all at once.

    Newton's method safeguarded by bisection (Numerical Recipes' ``rtsafe``): a Newton step
    that would leave the bracket, or that does not at least halve the step before last, is
    replaced by bisection, so the iteration converges on every bracket and quadratically at
    simple roots.

    Parameters
    ----------
    fun : callable
        ``fun(x) -> (F, dF)``, arrays of the function and its derivative, shape ``x.shape``.
    a, b : ndarray, shape (m,)
        Bracket ends with ``F(a) * F(b) < 0`` strictly (either order of signs).
    x_scale : float
        Length scale for the absolute part of the tolerance.

    Returns
    -------
    root : ndarray, shape (m,)
        Each root to ``|dx| < 1e-15 |x| + 1e-16 x_scale`` (the last correction).
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.size == 0:
        return a.copy()
    fa, _ = fun(a)
    xl = np.where(fa < 0.0, a, b)  # F(xl) < 0
    xh = np.where(fa < 0.0, b, a)  # F(xh) > 0
    rts = 0.5 * (a + b)
    dxold = np.abs(b - a)
    dx = dxold.copy()
    F, dF = fun(rts)
    active = F != 0.0
    for _ in range(_MAX_ROOT_ITER):
        if not active.any():
            return rts
        leaves = ((rts - xh) * dF - F) * ((rts - xl) * dF - F) > 0.0
        too_slow = np.abs(2.0 * F) > np.abs(dxold * dF)
        bisect = leaves | too_slow | (dF == 0.0)
        newton = np.zeros_like(rts)
        np.divide(F, dF, out=newton, where=active & ~bisect)
        step = np.where(bisect, 0.5 * (xh - xl), newton)
        new = np.where(bisect, xl + step, rts - step)
        dxold = np.where(active, dx, dxold)
        dx = np.where(active, step, dx)
        rts = np.where(active, new, rts)
        Fn, dFn = fun(rts)
        F = np.where(active, Fn, F)
        dF = np.where(active, dFn, dF)
        xl = np.where(active & (F < 0.0), rts, xl)
        xh = np.where(active & (F > 0.0), rts, xh)
        xacc = _XTOL_REL * np.abs(rts) + _XTOL_ABS * x_scale
        active &= (np.abs(step) >= xacc) & (F != 0.0)
    raise ConvergenceError(
        f"bracketed root finding did not converge in {_MAX_ROOT_ITER} iterations on "
        f"{int(active.sum())} of {active.size} brackets",
        iterations=_MAX_ROOT_ITER,
        residual=float(np.abs(F[active]).max()),
        stage="dry contact root finding",
        status=Status.INNER_ITERATION,
    )


def sign_change_roots(nodes, values, fun, x_scale):
    """Roots of a function that is monotone between consecutive ``nodes``.

    Contact is ``value > 0``; every interval whose ends differ in that classification holds
    exactly one root. A root sitting exactly on a node (value == 0) is returned as the node.

    Returns
    -------
    roots : ndarray, shape (m,)
        Sorted roots.
    rising : ndarray of bool, shape (m,)
        True where the function goes from <= 0 to > 0 (left end of a patch).
    """
    pos = values > 0.0
    change = np.flatnonzero(pos[:-1] != pos[1:])
    a, b = nodes[change], nodes[change + 1]
    fa, fb = values[change], values[change + 1]
    rising = ~pos[change]
    roots = np.empty(change.size)
    at_a, at_b = fa == 0.0, fb == 0.0
    roots[at_a] = a[at_a]
    roots[at_b] = b[at_b]
    inner = ~(at_a | at_b)
    roots[inner] = rtsafe(fun, a[inner], b[inner], x_scale)
    return roots, rising
