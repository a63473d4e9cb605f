"""Small deformation of a smooth cylinder: the Lambda series of pressure, drag and lift.

Fixed-gap variables (paper appendix B). With C = |c| (the cylinder floats, c < 0) and the
fixed-load variables of the paper (overbars dropped),

    h = C H,   x = sqrt(C) X,   p = (lam / (6 C^{3/2})) P,   Lambda = lam / (6 C^{5/2}),

the fixed-load equation p' = lam (h - h*)/h^3, h = p + x^2 - c becomes

    dP/dX = 6 (H - H*) / H^3,   H = 1 + X^2 + Lambda P,   P(+-inf) = 0

(i.e. d/dX (H^3 P' - 6 H) = 0). Sign convention: lam > 0 means the coating slides towards +x
under the fixed cylinder; the pressure is then positive on the inlet side X < 0:
P_0 = -2X/(1+X^2)^2, H*_0 = 4/3. (docs/design.md section 1: P_0 = +2X/(1+X^2)^2 is the other direction.)

Forces: drag coefficient D = int [1/H + H P'/2] dX = int [4/H - 3 H*/H^2] dX (shear form of the
force on the cylinder in the sliding direction), lift coefficient L = (1/Lambda) int P dX. Both
are even in Lambda (P_n has parity (-1)^(n+1)):

    D = 2 pi - (441 pi / 640) Lambda^2 + O(Lambda^4),
    L = 3 pi / 8 - (2283 pi / 2048) Lambda^2 + O(Lambda^4).
"""

from __future__ import annotations

import functools

import sympy as sp

from ._hierarchy import Hierarchy, solve_hierarchy
from ._rational import X

_b = sp.Symbol("b", positive=True)


def _smooth_kernel(n: int, m: int) -> sp.Expr:
    return sp.diff(_b**-n, _b, m).subs(_b, 1 + X**2)


@functools.cache
def smooth_hierarchy(order: int = 3) -> Hierarchy:
    """Exact P_0..P_order, H*_0..H*_order, drag coefficients through Lambda^(order-1)."""
    return solve_hierarchy(_smooth_kernel, order, max(order - 1, 0))


def pressure(n: int) -> sp.Expr:
    """Exact P_n(X) (n <= 3), the Lambda^n term of the fixed-gap pressure."""
    return smooth_hierarchy(max(n, 3)).P[n]


def flux_height(n: int) -> sp.Expr:
    """Exact H*_n, the Lambda^n term of the flux height (H*_0 = 4/3)."""
    return smooth_hierarchy(max(n, 3)).S[n]


def drag_coefficients() -> tuple:
    """(D0, D_Lambda1, Dlam2): Lambda-series of the drag coefficient, exact."""
    return smooth_hierarchy(3).D


def lift_coefficients() -> tuple:
    """(L0, L_Lambda1, Llam2): Lambda-series of the lift coefficient L = int P dX / Lambda."""
    Lint = smooth_hierarchy(3).Lint
    return tuple(Lint[1:])


@functools.cache
def drag_series_numeric():
    """Lambdified D(Lambda) = D0 + Dlam2 Lambda^2 (truncated series)."""
    Lam = sp.Symbol("Lambda")
    D = drag_coefficients()
    return sp.lambdify(Lam, D[0] + D[1] * Lam + D[2] * Lam**2, "numpy")


@functools.cache
def lift_series_numeric():
    """Lambdified L(Lambda) = L0 + Llam2 Lambda^2 (truncated series)."""
    Lam = sp.Symbol("Lambda")
    L = lift_coefficients()
    return sp.lambdify(Lam, L[0] + L[1] * Lam + L[2] * Lam**2, "numpy")


@functools.cache
def pressure_numeric(n: int):
    """Lambdified P_n(X)."""
    return sp.lambdify(X, pressure(n), "numpy")
