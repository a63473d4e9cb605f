"""Two-scale (ahat -> 0) limit of the patterned fixed-gap problem and its eps expansion.

Fixed-gap problem with H = 1 + X^2 + eps cos(pi X / ahat) + Lambda P. As ahat -> 0 write
P = Pbar(X) + Ptilde(X, X/ahat) with Ptilde = O(eps ahat). Because P' = 6(H - H*)/H^3 is local
in H, averaging over one period gives the homogenised problem

    dPbar/dX = 6 ( <H^-2> - H* <H^-3> ),   <.> over the pattern at mean gap b = 1+X^2+Lambda Pbar,

with <(b + eps cos)^-n> in closed form (module ``averages``), and the forces

    D(eps) = int [ 4 <H^-1> - 3 H* <H^-2> ] dX          (shear form: no pattern slope appears),
    L(eps) = int Pbar_1 dX,  Pbar_1' = <6(3H* - 2H)/H^4> Pbar_0 - 6 H*_1 <H^-3>.

Care with O(1) terms: in the paper's form of the drag, int [h p'/2 - lam/(6h) + h_top' p], the
pattern slope eps k sin(kX) = O(1/ahat) multiplies the fluctuation Ptilde = O(ahat) and their
product has an O(1) mean; the shear form used here is exactly equal (integration by parts with
h = h_top + p) and contains no such product. Quantitatively, at O(eps^2) the slope-pressure
part of the paper's form tends to (1/2) int r_3 dX = 3 pi/2 (r_3 = 24 a^-4 - 12 a^-3, the
cos-part of dP'/deps), so averaging the paper's form with P ~ Pbar would give
D2 = 11 pi/8 - 3 pi/2 = -pi/8 instead of 11 pi/8 (checked in tests at finite ahat).
In the lift, the analogous product
<A_tilde Ptilde> is O(ahat^2) (module ``finite_ahat``), so it vanishes in the limit.

Results (exact):  H* = 4/3 - (5/3) eps^2 + (35/96) eps^4 - ...,
    D = 2 pi + (11 pi/8) eps^2 + (185 pi/512) eps^4 + ...,
    L = 3 pi/8 + (3 pi/2) eps^2 + (25203 pi/8192) eps^4 + ...
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ._hierarchy import Hierarchy, solve_hierarchy
from ._rational import X
from .averages import average_inverse_power_numeric, average_inverse_power_series, b, eps


@functools.cache
def two_scale_hierarchy(eps_order: int = 4) -> Hierarchy:
    """Exact homogenised hierarchy (Lambda^0 pressure, Lambda^1 lift) through eps^eps_order."""

    def kernel(n, m):
        avg = average_inverse_power_series(n, eps_order)
        return sp.expand(sp.diff(avg, b, m).subs(b, 1 + X**2))

    return solve_hierarchy(kernel, 1, 0, eps=eps, eps_order=eps_order)


def drag_series(eps_order: int = 4) -> sp.Expr:
    """Exact D(eps) (Lambda -> 0, ahat -> 0) through eps^eps_order."""
    return two_scale_hierarchy(eps_order).D[0]


def lift_series(eps_order: int = 4) -> sp.Expr:
    """Exact L(eps) (O(Lambda) lift coefficient, ahat -> 0) through eps^eps_order."""
    return two_scale_hierarchy(eps_order).Lint[1]


def hstar_series(eps_order: int = 4) -> sp.Expr:
    """Exact H*(eps) (Lambda -> 0, ahat -> 0) through eps^eps_order."""
    return two_scale_hierarchy(eps_order).S[0]


def coefficient(which: str, power: int) -> sp.Expr:
    """Exact eps^power coefficient of 'D', 'L' or 'Hstar' in the two-scale limit."""
    ser = {"D": drag_series, "L": lift_series, "Hstar": hstar_series}[which](max(power, 4))
    return sp.expand(ser).coeff(eps, power)


@functools.cache
def drag_series_numeric(eps_order: int = 4):
    """Lambdified truncated D(eps)."""
    return sp.lambdify(eps, drag_series(eps_order), "numpy")


@functools.cache
def lift_series_numeric(eps_order: int = 4):
    """Lambdified truncated L(eps)."""
    return sp.lambdify(eps, lift_series(eps_order), "numpy")


def homogenised_coefficients(eps_value: float, n: int = 4001) -> dict:
    """Non-expanded homogenised H*, D and L at |eps| < 1 (numeric, X = tan(theta) map).

    Uses the exact period averages <(1+X^2 + eps cos)^-n> and Gauss-Legendre quadrature in
    theta on (-pi/2, pi/2); Pbar_0 by cumulative trapezoid-free integration (Chebyshev-free:
    composite Gauss panels). Returns {'Hstar', 'D', 'L'}.
    """
    if not -1.0 < eps_value < 1.0:
        raise ValueError(f"eps must lie in (-1, 1), got {eps_value}")
    from .finite_ahat import _panel_rule

    t, w, Q = _panel_rule(16)
    npan = max(n // 16, 8)
    hth = np.pi / npan
    left = -np.pi / 2 + hth * np.arange(npan)
    th = left[:, None] + 0.5 * hth * (t[None, :] + 1.0)
    Xg = np.tan(th)
    jac = 1.0 / np.cos(th) ** 2
    a = 1.0 + Xg**2
    av = {m: average_inverse_power_numeric(m)(a, eps_value) for m in (1, 2, 3, 4)}

    def integ(f):
        return float(np.sum(0.5 * hth * ((f * jac) @ w)))

    def cumint(f):
        vals = f * jac
        inner = 0.5 * hth * (vals @ Q.T)
        off = np.concatenate(([0.0], np.cumsum(0.5 * hth * (vals @ w))[:-1]))
        return inner + off[:, None]

    S = integ(av[2]) / integ(av[3])
    D = integ(4 * av[1] - 3 * S * av[2])
    P0 = cumint(6 * (av[2] - S * av[3]))
    A = 6 * (3 * S * av[4] - 2 * av[3])
    # H*_1 vanishes by parity (A even, P0 odd); L = -int X A P0 dX
    L = -integ(Xg * A * P0)
    return {"Hstar": S, "D": D, "L": L}
