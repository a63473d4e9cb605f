"""Small lam, smooth cylinder: leading-order film height and friction (lam -> 0).

Fixed-load problem p' = lam (h - h*)/h^3, h = p + x^2 - c, int p = 4/3. As lam -> 0 the contact
tends to the dry one (p = 1 - x^2 on |x| < 1, c = 1). Inside the contact h = lam^{1/2} eta(x) with
p' = -2x + O(lam^{1/2}), so the Reynolds equation becomes algebraic (a cubic at each x):

    eta* = eta + 2 x eta^3,     h* = lam^{1/2} eta*.

For x < 0 (inlet side) the right side has a maximum (2/3)(6|x|)^{-1/2} over eta; a root exists
for all x in (-1, 0) only if eta* <= (2/3)/sqrt(6) = sqrt(2/27), and the branch that joins the
outlet (eta -> eta* as x -> 0) must meet the inlet-region solution, which arrives on the larger
root; the two branches meet only at the double root, which must therefore sit at the contact
edge x = -1. The inlet region (width lam^{1/2}: x + 1 = lam^{1/2} S, eta' = (eta - eta*)/eta^3 - 2)
is autonomous and approaches that double root eta_d = 1/sqrt(6) = (3/2) eta*. Hence

    h* ~ sqrt(2/27) lam^{1/2},
    mu 2R/ell ~ k' lam^{1/2},  k' = (3/4) int_{-1}^{1} [1/(6 eta) - x eta] dx   (lower root),

and with eta = y/sqrt(6), so that x = (2 - 3y)/y^3 for y in [y1, 1], y1 = (1+sqrt2)^{1/3} -
(sqrt2-1)^{1/3} (root of y^3 + 3y - 2 = 0, the x = 1 end):

    k' = (3/4) [G(y1) - G(1)],   G(y) = sqrt(6) (-40 y^2 + 45 y - 12) / (30 y^5).

The film also lowers the approach c below its dry value 1: load balance on the contact,
int p dx = int_{-sqrt c}^{sqrt c} (c - x^2 + h) dx + (edge regions, O(lam)) = 4/3, with
(4/3) c^{3/2} = 4/3 - 2 (1 - c) + O((1 - c)^2) and int h dx = lam^{1/2} int_{-1}^{1} eta dx, gives

    1 - c ~ K_g lam^{1/2},   K_g = (1/2) int_{-1}^{1} eta dx   (lower root)
        = (1/(2 sqrt6)) [3/y^2 - 6/y]_{y=1}^{y1} = (3/(2 sqrt6)) (1/y1 - 1)^2 = 0.28120...

(eta dx = (y/sqrt6) (6/y^3 - 6/y^4) dy on the same parametrisation).

Open: the corrections (their exponents are set by the inner structure at the double root, which
is not resolved here) and the outer contributions O(lam log lam) from |x| > 1. Observed (tests,
finite-difference solves to lam = 3e-5): h*/lam^{1/2} = 0.2750 and mu 2R/ell / lam^{1/2} = 0.9335
at lam = 3.05e-5, approaching the limits with corrections that decay roughly like lam^{1/3}.
The large-beta law mu ~ lam^{1/2} beta^{-1/4} is not derived here.
"""

from __future__ import annotations

import functools

import sympy as sp

eta, y = sp.symbols("eta y", positive=True)


@functools.cache
def hstar_prefactor() -> sp.Expr:
    """k in h* ~ k lam^{1/2}: the largest eta* for which the contact cubic has roots, sqrt(2/27)."""
    x = sp.Symbol("x", negative=True)
    # max over eta of eta + 2 x eta^3 at x = -1 (the minimum over the inlet half of the maxima)
    e_max = sp.solve(sp.diff(eta + 2 * x * eta**3, eta), eta)[0]
    return sp.simplify((eta + 2 * x * eta**3).subs(eta, e_max).subs(x, -1))


@functools.cache
def mu_prefactor() -> sp.Expr:
    """k' in mu 2R/ell ~ k' lam^{1/2} (exact, with the Cardano root y1)."""
    es = hstar_prefactor()
    xq = (es - eta) / (2 * eta**3)
    integrand = (sp.Rational(1, 6) / eta - xq * eta) * sp.diff(xq, eta)
    F = sp.integrate(sp.simplify(integrand), eta)
    y1 = sp.cbrt(1 + sp.sqrt(2)) - sp.cbrt(sp.sqrt(2) - 1)
    G = sp.simplify(F.subs(eta, y / sp.sqrt(6)))
    return sp.Rational(3, 4) * (G.subs(y, y1) - G.subs(y, 1))


@functools.cache
def gap_prefactor() -> sp.Expr:
    """K_g in 1 - c ~ K_g lam^{1/2} (exact, with the Cardano root y1): (1/2) int eta dx."""
    es = hstar_prefactor()
    xq = (es - eta) / (2 * eta**3)
    F = sp.integrate(sp.simplify(eta * sp.diff(xq, eta)), eta)
    y1 = sp.cbrt(1 + sp.sqrt(2)) - sp.cbrt(sp.sqrt(2) - 1)
    G = sp.simplify(F.subs(eta, y / sp.sqrt(6)))
    # x runs from -1 (y = 1, the inlet double root) to +1 (y = y1)
    return sp.Rational(1, 2) * (G.subs(y, y1) - G.subs(y, 1))


@functools.cache
def small_lam_laws_numeric():
    """Lambdified (h*(lam), mu 2R/ell (lam)) leading-order laws."""
    lam = sp.Symbol("lam", positive=True)
    return (
        sp.lambdify(lam, hstar_prefactor() * sp.sqrt(lam), "numpy"),
        sp.lambdify(lam, mu_prefactor() * sp.sqrt(lam), "numpy"),
    )
