"""The small-Lambda hierarchy of the fixed-gap Reynolds problem, with a pluggable local kernel.

Fixed-gap problem (appendix B of the paper, our sign convention: the coating slides towards +X):

    dP/dX = 6 (H - H*) / H^3,   H = 1 + X^2 + [pattern] + Lambda P,   P(+-inf) = 0,

drag coefficient  D = int [ 1/H + H P'/2 ] dX = int [ 4/H - 3 H*/H^2 ] dX,
lift coefficient  L = (1/Lambda) int P dX.

For the smooth cylinder the kernel is <H^-n> = H^-n. In the two-scale limit (ahat -> 0) the
homogenised problem has the same form with H^-n replaced by its period average
<(b + eps cos)^-n> evaluated at the mean gap b = 1 + X^2 + Lambda Pbar (module ``averages``);
the pattern-scale pressure fluctuation is O(ahat) and drops out of this (shear-form) drag and of
the lift. Expanding P = sum Lambda^n P_n and H* = sum Lambda^n S_n gives at each order

    P_n' = F_n(X; P_0..P_{n-1}, S_0..S_{n-1}) - 6 S_n <a^-3>,   a = 1 + X^2,

with S_n fixed by int P_n' dX = 0, and P_n = int_{-inf}^X P_n' ds (rational, see ``_rational``).
Everything is kept exact; eps (if present) is truncated at a stated order.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ._rational import cumulative, integral_R, numer_denom

Lam = sp.Symbol("Lambda", real=True)


def _truncate(expr: sp.Expr, eps: sp.Symbol | None, order: int | None) -> sp.Expr:
    """expr as one cancelled fraction, its numerator's eps-terms above eps^order dropped."""
    num, den = numer_denom(expr)
    if eps is None:
        return num / den
    poly = sp.Poly(num, eps)
    kept = sum(cf * eps**j for (j,), cf in poly.terms() if j <= order)
    num, den = numer_denom(kept / den)
    return num / den


def _trunc_poly(expr: sp.Expr, eps, order) -> sp.Expr:
    if eps is None:
        return sp.expand(expr)
    poly = sp.Poly(sp.expand(expr), eps)
    return sum(cf * eps**j for (j,), cf in poly.terms() if j <= order)


@dataclass(frozen=True)
class Hierarchy:
    """Exact solution of the small-Lambda hierarchy.

    Attributes
    ----------
    P : tuple of sympy expressions, P[n] = P_n(X)
    S : tuple of sympy expressions, S[n] = H*_n (constants; polynomials in eps if patterned)
    D : tuple, D[n] = coefficient of Lambda^n in the drag coefficient
    Lint : tuple, Lint[n] = int P_n dX (so the lift coefficient is sum Lambda^(n-1) Lint[n])
    """

    P: tuple
    S: tuple
    D: tuple
    Lint: tuple


def solve_hierarchy(kernel, n_lam: int, n_drag: int, eps=None, eps_order=None) -> Hierarchy:
    """Solve the hierarchy through P_{n_lam}, drag through Lambda^{n_drag}.

    kernel(n, m) must return d^m/db^m <(b + pattern)^-n> evaluated at b = a = 1 + X^2
    (a rational function of X, possibly polynomial in eps).
    """
    P: list = []
    S: list = []

    def lam_power_series(n_max):
        """Coefficients of (sum_j Lam^(j+1) P_j)^m, as dict m -> list over Lambda powers."""
        base = [sp.Integer(0)] + [P[j] for j in range(len(P))]  # index = power of Lambda
        powers = {0: [sp.Integer(1)] + [sp.Integer(0)] * n_max}
        for m in range(1, n_max + 1):
            prev = powers[m - 1]
            new = [sp.Integer(0)] * (n_max + 1)
            for i, ci in enumerate(prev):
                if ci == 0:
                    continue
                for j, cj in enumerate(base):
                    if j == 0 or i + j > n_max or cj == 0:
                        continue
                    new[i + j] += ci * cj
            powers[m] = [_truncate(c, eps, eps_order) if c != 0 else c for c in new]
        return powers

    for n in range(n_lam + 1):
        powers = lam_power_series(n)
        Sn = sp.Symbol(f"S_{n}")
        Sfull = [*S, Sn]
        # [Lambda^n] of sum_m (1/m!) d^m/db^m [<H^-2> - H* <H^-3>](a) (Lambda P)^m
        rhs = 6 * (kernel(2, 0) * (1 if n == 0 else 0) - Sfull[n] * kernel(3, 0))  # m = 0
        for m in range(1, n + 1):
            for i in range(n):  # i = power of Lambda taken from the H* series
                ci = powers[m][n - i]
                if ci == 0:
                    continue
                k2 = kernel(2, m) if i == 0 else 0
                rhs += 6 * (k2 - Sfull[i] * kernel(3, m)) * ci / sp.factorial(m)
        rhs = _truncate(rhs, eps, eps_order)
        # S_n from int P_n' = 0 (linear in S_n)
        integral = integral_R(rhs)
        A = sp.expand(integral).coeff(Sn, 1)
        B = sp.expand(integral).coeff(Sn, 0)
        if eps is None:
            Sval = sp.simplify(-B / A)
        else:
            Sval = _trunc_poly(sp.series(-B / A, eps, 0, eps_order + 1).removeO(), eps, eps_order)
        rhs_n = _truncate(rhs.subs(Sn, Sval), eps, eps_order)
        S.append(sp.nsimplify(Sval) if eps is None else Sval)
        P.append(_truncate(cumulative(rhs_n), eps, eps_order))

    # drag: int [4 <H^-1> - 3 H* <H^-2>] expanded in Lambda
    powers = lam_power_series(n_drag)
    D = []
    for n in range(n_drag + 1):
        integrand = sp.Integer(0)
        for m in range(n + 1):
            for i in range(n + 1):
                ci = (sp.Integer(1) if n - i == 0 else 0) if m == 0 else powers[m][n - i]
                if ci == 0:
                    continue
                k1 = 4 * kernel(1, m) if i == 0 else 0
                integrand += (k1 - 3 * S[i] * kernel(2, m)) * ci / sp.factorial(m)
        integrand = _truncate(integrand, eps, eps_order)
        D.append(_trunc_poly(integral_R(integrand), eps, eps_order))
    Lint = [_trunc_poly(integral_R(p), eps, eps_order) for p in P]
    return Hierarchy(tuple(P), tuple(S), tuple(D), tuple(Lint))
