"""Dry contact at large amplitude (lam -> 0, beta >> 1, alpha << 1): many parabolic patches.

Dry problem: p = max(0, c - x^2 - (beta/2) cos(pi x/alpha)), int p dx = 4/3. The pattern tips
(cos = -1, at x_j = alpha (2j+1) for phase 0) penetrate deepest; write C = c + beta/2 for the
tip penetration at x = 0. Near tip j, with xi = x - x_j and theta = pi xi/alpha,

    p = d_j - kappa xi^2 + xi^4-term,   d_j = C - x_j^2,   kappa = beta pi^2 / (4 alpha^2),

(the parabola's own curvature and the x_j-xi cross term add O(1/kappa) = O(alpha^2/beta)).
Each patch has full width 2 sqrt(d_j/kappa) and carries (4/3) d_j^{3/2} kappa^{-1/2}. Tips are
2 alpha apart, so for alpha -> 0 sums become (1/(2 alpha)) int dx over |x| < sqrt(C):

    load   = C^2 / (2 sqrt(beta)) [1 + C/(12 beta) + ...] = 4/3
    =>  c + beta/2 = sqrt(8/3) beta^{1/4} - (1/9) beta^{-1/2} + O(beta^{-5/4}),
    n     = sqrt(C)/alpha       = (8/3)^{1/4} alpha^-1 beta^{1/8},
    l_f   = mean full patch width = alpha sqrt(C/beta) = (8/3)^{1/4} alpha beta^{-3/8},
    n l_f = total contact width = C / sqrt(beta)     = sqrt(8/3) beta^{-1/4}.

So the paper's appendix scalings hold with c read as the tip penetration c + beta/2 (c itself
is -beta/2 + O(beta^{1/4})), and its "n l_f ~ beta^{1/4}" is a slip: the product of its own
n ~ beta^{1/8}/alpha and l_f ~ alpha beta^{-3/8} is beta^{-1/4} (the exponent its friction law
mu ~ lam^{1/2} beta^{-1/4} uses). Discreteness corrections (finite number of tips, phase) are
not captured by the continuum sums; they vanish as alpha -> 0 at fixed beta.
"""

from __future__ import annotations

import functools

import sympy as sp

alpha, beta, Cs, d, s, u, x = sp.symbols("alpha beta C d s u x", positive=True)


@functools.cache
def continuum_load() -> sp.Expr:
    """Load as a function of C = c + beta/2 through the first quartic correction (exact)."""
    kappa = beta * sp.pi**2 / (4 * alpha**2)
    # patch load with the quartic term: p = d - s + s^2/(3 beta), s = kappa xi^2
    # (cos expansion: -(beta/2) cos(theta + pi) = beta/2 - beta theta^2/4 + beta theta^4/48)
    patch = (2 / sp.sqrt(kappa)) * (
        sp.integrate((d - s) / (2 * sp.sqrt(s)), (s, 0, d))
        + sp.integrate(s**2 / (3 * beta) / (2 * sp.sqrt(s)), (s, 0, d))
    )
    # the sum over tips, (1/(2 alpha)) int over |x| < sqrt(C) with d = C - x^2 = C (1 - u^2),
    # by u = sin(theta): d = C w^2 with w = cos(theta) >= 0 on |theta| < pi/2, and
    # dx = sqrt(C) w dtheta. (Integrating (1 - u^2)^{3/2}, ^{5/2} in u sends SymPy through its
    # heuristic Risch algorithm, ~4 s; the trigonometric form takes ~0.3 s, same result.)
    w, theta = sp.symbols("w theta", positive=True)
    chord = sp.expand(patch.subs(d, Cs * w**2) * sp.sqrt(Cs) * w)  # polynomial in w
    load = sp.integrate(chord.subs(w, sp.cos(theta)), (theta, -sp.pi / 2, sp.pi / 2)) / (2 * alpha)
    return sp.simplify(load)


@functools.cache
def laws() -> dict:
    """Exact prefactors: dry_C_prefactor, dry_C_correction, dry_n_prefactor, ... ."""
    load = sp.expand(continuum_load())
    # load = lead C^2/sqrt(beta) + O(C^3 beta^{-3/2}): lead is the C^2 coefficient times sqrt(beta)
    lead = sp.simplify(sp.Poly(load, Cs).coeff_monomial(Cs**2) * sp.sqrt(beta))
    K = sp.sqrt(sp.Rational(4, 3) / lead)
    # first correction: C = K b^{1/4} + K1 b^{-1/2}; linearise load = 4/3
    K1 = sp.Symbol("K1")
    t = sp.Symbol("t", positive=True)  # t = beta^{-3/4}
    q = sp.Rational(1, 4)
    expr = load.subs(Cs, (K + K1 * t) * beta**q).subs(beta, t ** sp.Rational(-4, 3))
    ser = sp.series(sp.simplify(expr), t, 0, 2).removeO()
    K1v = sp.solve(sp.expand(ser).coeff(t, 1), K1)[0]
    n_pref = sp.sqrt(K)
    kappa = beta * sp.pi**2 / (4 * alpha**2)
    total_width = sp.simplify(
        sp.integrate(2 * sp.sqrt(Cs * (1 - u**2) / kappa) * sp.sqrt(Cs), (u, -1, 1)) / (2 * alpha)
    )
    n_expr = sp.sqrt(Cs) / alpha
    mean_width = sp.simplify(total_width / n_expr)
    Cl = K * beta**q
    width_pref = sp.simplify(mean_width.subs(Cs, Cl) / (alpha * beta ** sp.Rational(-3, 8)))
    tot_pref = sp.simplify(total_width.subs(Cs, Cl) / beta ** sp.Rational(-1, 4))
    return {
        "dry_C_prefactor": K,
        "dry_C_exponent": sp.Rational(1, 4),
        "dry_C_correction": sp.nsimplify(K1v),
        "dry_n_prefactor": sp.nsimplify(n_pref),
        "dry_width_prefactor": sp.nsimplify(width_pref),
        "dry_total_width_prefactor": sp.nsimplify(tot_pref),
    }


def dry_predictions(alpha_value: float, beta_value: float) -> dict:
    """Numeric continuum predictions: c, n_patches, mean_patch_width, total_contact_width."""
    L = {k: float(v) for k, v in laws().items()}
    C = L["dry_C_prefactor"] * beta_value**0.25 + L["dry_C_correction"] * beta_value**-0.5
    return {
        "c": C - beta_value / 2,
        "tip_penetration": C,
        "n_patches": L["dry_n_prefactor"] * beta_value**0.125 / alpha_value,
        "mean_patch_width": L["dry_width_prefactor"] * alpha_value * beta_value**-0.375,
        "total_contact_width": L["dry_total_width_prefactor"] * beta_value**-0.25,
    }
