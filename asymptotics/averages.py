"""Period averages of inverse powers of a cosine-perturbed gap (the two-scale coefficients).

For b > |eps| the average over one pattern period of (b + eps cos theta)^(-n) is elementary:

    <(b + eps cos)^-1> = (b^2 - eps^2)^(-1/2),
    <(b + eps cos)^-(n+1)> = (-1)^n / n! * d^n/db^n (b^2 - eps^2)^(-1/2),

so <H^-2> = b (b^2 - eps^2)^(-3/2) and <H^-3> = (2 b^2 + eps^2) / (2 (b^2 - eps^2)^(5/2)).
The small-eps series is
<(b + eps cos)^-n> = sum_j C(n + 2j - 1, 2j) C(2j, j) 4^-j eps^(2j) b^(-n-2j)
(only even powers of eps, since <cos^(2j+1)> = 0).
"""

from __future__ import annotations

import functools

import sympy as sp

b = sp.Symbol("b", positive=True)
eps = sp.Symbol("epsilon", real=True)


@functools.cache
def average_inverse_power(n: int) -> sp.Expr:
    """Exact <(b + eps cos theta)^(-n)> over theta in [0, 2 pi), valid for b > |eps|."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    base = (b**2 - eps**2) ** sp.Rational(-1, 2)
    return sp.simplify((-1) ** (n - 1) / sp.factorial(n - 1) * sp.diff(base, b, n - 1))


@functools.cache
def average_inverse_power_series(n: int, order: int) -> sp.Expr:
    """Series of <(b + eps cos)^(-n)> in eps through eps^order (order even)."""
    terms = []
    for j in range(order // 2 + 1):
        cf = sp.binomial(n + 2 * j - 1, 2 * j) * sp.binomial(2 * j, j) / sp.Integer(4) ** j
        terms.append(cf * eps ** (2 * j) * b ** (-n - 2 * j))
    return sp.Add(*terms)


@functools.cache
def average_inverse_power_numeric(n: int):
    """Lambdified exact average, f(b, eps) -> float (numpy-vectorised)."""
    return sp.lambdify((b, eps), average_inverse_power(n), "numpy")
