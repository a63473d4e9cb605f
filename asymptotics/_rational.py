"""Exact integrals of rational functions whose only poles are X = +-i.

Every integrand met in the small-deformation and two-scale expansions is of the form
N(X) / (1 + X^2)^m with N a polynomial (coefficients may contain other symbols such as eps).
Three operations are needed, all exact:

* ``integral_R(R)``      : int_{-inf}^{inf} R dX via the Wallis integrals
                           J_n = int (1 + X^2)^(-n) dX = sqrt(pi) Gamma(n - 1/2) / Gamma(n);
* ``cumulative(R)``      : int_{-inf}^{X} R ds, which is rational whenever R = O(X^-2) and
                           int R dX = 0 (the arctan part of the antiderivative then vanishes);
* ``fourier_cos(R, k)``  : int cos(k X) R(X) dX for k > 0, by the residue at X = i (and -i).
"""

from __future__ import annotations

import functools

import sympy as sp

X = sp.Symbol("X", real=True)


@functools.cache
def wallis(n: int) -> sp.Expr:
    """J_n = int_{-inf}^{inf} (1 + X^2)^(-n) dX = sqrt(pi) Gamma(n - 1/2) / Gamma(n), n >= 1."""
    if n < 1:
        raise ValueError(f"wallis: need n >= 1 for convergence, got {n}")
    return sp.sqrt(sp.pi) * sp.gamma(sp.Rational(2 * n - 1, 2)) / sp.gamma(n)


def numer_denom(R: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """R as a cancelled fraction (numerator, denominator), both expanded polynomials.

    A rational function of its symbols with rational coefficients goes through SymPy's
    sparse rational-function field (a gcd of polynomials; ``cancel(together(R))`` on the
    expression tree gives the same fraction 10-50x slower on the hierarchy's integrands).
    Anything else (pi, a square root, exp(-k) among the coefficients) takes the general route.
    """
    try:
        field = sp.field(sorted(R.free_symbols, key=str), sp.QQ)[0]
        f = field.from_expr(R)
    except ValueError:
        return sp.fraction(sp.cancel(sp.together(R)))
    return f.numer.as_expr(), f.denom.as_expr()


def _split(R: sp.Expr, x: sp.Symbol = X) -> tuple[sp.Poly, int]:
    """Write R = N(x) / (1 + x^2)^m; return (Poly N, m)."""
    num, den = numer_denom(R)
    dpoly = sp.Poly(den, x)
    deg = dpoly.degree()
    if deg % 2:
        raise ValueError("denominator is not a power of (1 + X^2)")
    m = deg // 2
    lc = dpoly.LC()
    if sp.expand(den - lc * (x**2 + 1) ** m) != 0:
        raise ValueError("denominator is not a power of (1 + X^2)")
    return sp.Poly(sp.expand(num / lc), x), m


def integral_R(R: sp.Expr, x: sp.Symbol = X) -> sp.Expr:
    """int_{-inf}^{inf} R(x) dx for R = N(x)/(1 + x^2)^m (odd part of N contributes zero)."""
    N, m = _split(R, x)
    u = sp.Symbol("u")
    even = sp.Integer(0)
    for (j,), cf in N.terms():
        if j % 2 == 0:
            even += cf * (u - 1) ** (j // 2)
    Q = sp.Poly(sp.expand(even), u)
    total = sp.Integer(0)
    for (i,), cf in Q.terms():
        if m - i < 1:
            raise ValueError("integral diverges (integrand does not decay like X^-2)")
        total += cf * wallis(m - i)
    return sp.expand(total)


def cumulative(R: sp.Expr, x: sp.Symbol = X) -> sp.Expr:
    """int_{-inf}^{x} R(s) ds, asserting it is rational (no arctan/log part) and decays."""
    from sympy.integrals.rationaltools import ratint_ratpart

    N, m = _split(R, x)
    num = N.as_expr()
    den = (x**2 + 1) ** m
    g, h = ratint_ratpart(num, sp.expand(den), x)
    if sp.simplify(h) != 0:
        raise ValueError(f"antiderivative is not rational; residual integrand {h}")
    g = sp.cancel(g)
    gn, gd = sp.fraction(g)
    if sp.Poly(gn, x).degree() >= sp.Poly(gd, x).degree():
        raise ValueError("antiderivative does not vanish at -inf")
    return g


def fourier_exp(R: sp.Expr, k: sp.Symbol, x: sp.Symbol = X) -> sp.Expr:
    """int exp(i k x) R(x) dx for k > 0, R = N/(1 + x^2)^m with deg N < 2m.

    Closing in the upper half plane: 2 pi i times the residue at x = i of exp(ikx) g(x) /
    (x - i)^m, g = N/(x + i)^m, which by Leibniz is
    exp(-k)/(m-1)! sum_j C(m-1, j) (ik)^j g^(m-1-j)(i): exp(-k) times a polynomial in k
    with Gaussian-rational coefficients (no simplification needed).
    """
    N, m = _split(R, x)
    g = [N.as_expr() / (x + sp.I) ** m]
    for _ in range(m - 1):
        g.append(sp.diff(g[-1], x))
    res = sum(
        sp.binomial(m - 1, j) * (sp.I * k) ** j * sp.expand(g[m - 1 - j].subs(x, sp.I))
        for j in range(m)
    )
    return sp.expand(2 * sp.pi * sp.I * sp.exp(-k) * res / sp.factorial(m - 1))


def fourier_cos(R: sp.Expr, k: sp.Symbol, x: sp.Symbol = X) -> sp.Expr:
    """int cos(k x) R(x) dx for k > 0 and real R (= Re of the exp(ikx) transform)."""
    N, m = _split(R, x)
    even = sp.Poly(sp.expand((N.as_expr() + N.as_expr().subs(x, -x)) / 2), x)
    if even.is_zero:
        return sp.Integer(0)
    val = fourier_exp(even.as_expr() / (x**2 + 1) ** m, k, x)
    # the even part makes the transform real: int exp(ikx) R_even = int cos(kx) R_even
    if val.has(sp.I):
        raise ValueError(f"fourier_cos: transform of the even part is not real: {val}")
    return val
