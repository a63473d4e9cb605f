"""Large-lam fixed-load law: |c| and mu from load balance on the fixed-gap forces.

With C = |c| (c < 0), eps = beta/(2C), ahat = alpha/sqrt(C), Lambda = lam/(6 C^{5/2}) and the
fixed-gap drag/lift coefficients D(eps, Lambda), L(eps, Lambda) (modules ``small_deformation``,
``two_scale``), the fixed-load conditions are exactly

    load:      int p dx = (lam/(6C)) * Lambda * L = 4/3   <=>   lam^2 L / (48 C^{7/2}) = 1,
    friction:  mu 2R/ell = (3/4) int [lam/(6h) + h p'/2] dx = lam D / (8 C^{1/2}).

The paper's 1/48 and 1/8 hold. Its "beta^2/c^2" combination does not: with eps = beta/(2|c|),
eps^2 = beta^2/(4 c^2), so L0 + eps^2 L2 = L0 + (L2/4) beta^2/c^2 (a factor 1/4 is missing in
eqs. (algebraic_c), (friction_norm_asymp) if L2, D2 are the eps^2 coefficients).

Smooth (beta = 0, Lambda -> 0):  C = (L0/48)^{2/7} lam^{4/7} = (pi/128)^{2/7} lam^{4/7},
    mu 2R/ell = (D0/8)(48/L0)^{1/7} lam^{5/7} = (pi/4)(128/pi)^{1/7} lam^{5/7}.
First beta^2 correction (ahat -> 0 coefficients D2 = 11 pi/8, L2 = 3 pi/2):
    C = C0 [1 + (L2/(14 L0)) beta^2 / C0^2],
    mu = mu0 [1 + (D2/(4 D0) - L2/(28 L0)) beta^2 / C0^2] = mu0 [1 + (13/448) beta^2/C0^2].
First Lambda^2 correction: Lambda0 = lam/(6 C0^{5/2}) = (1/6)(128/pi)^{5/7} lam^{-3/7},
    C = C0 [1 + (2/7)(Llam2/L0) Lambda0^2],  mu = mu0 [1 + (Dlam2/D0 - (1/7) Llam2/L0) Lambda0^2].
"""

from __future__ import annotations

import functools

import sympy as sp

lam, beta, C = sp.symbols("lambda beta C", positive=True)


def _coefs():
    from .small_deformation import drag_coefficients, lift_coefficients
    from .two_scale import coefficient

    D0, _, Dlam2 = drag_coefficients()
    L0, _, Llam2 = lift_coefficients()
    return D0, L0, coefficient("D", 2), coefficient("L", 2), Dlam2, Llam2


@functools.cache
def laws() -> dict:
    """Exact prefactors/exponents: c_large_lam_*, mu_large_lam_*, beta^2 and Lambda^2 terms."""
    D0, L0, D2, L2, Dlam2, Llam2 = _coefs()
    C0 = (lam**2 * L0 / 48) ** sp.Rational(2, 7)
    mu0 = lam * D0 / (8 * sp.sqrt(C0))
    c_pref = sp.nsimplify((L0 / 48) ** sp.Rational(2, 7))
    mu_pref = mu0 / lam ** sp.Rational(5, 7)
    mu_pref = sp.simplify(sp.powsimp(sp.expand_power_base(mu_pref, force=True), force=True))
    kC_beta = sp.simplify(L2 / (14 * L0))
    kmu_beta = sp.simplify(D2 / (4 * D0) - L2 / (28 * L0))
    Lam0_pref = sp.simplify(sp.Rational(1, 6) / c_pref ** sp.Rational(5, 2))
    kC_lam = sp.simplify(sp.Rational(2, 7) * Llam2 / L0)
    kmu_lam = sp.simplify(Dlam2 / D0 - sp.Rational(1, 7) * Llam2 / L0)
    # mu - mu0 = mu_pref * kmu_beta * c_pref^-2 * beta^2 * lam^(5/7 - 8/7)
    mu_beta2_pref = sp.simplify(mu_pref * kmu_beta / c_pref**2)
    return {
        "c_large_lam_prefactor": c_pref,
        "c_large_lam_exponent": sp.Rational(4, 7),
        "mu_large_lam_prefactor": mu_pref,
        "mu_large_lam_exponent": sp.Rational(5, 7),
        "c_large_lam_beta2_relative": kC_beta,
        "mu_large_lam_beta2_relative": kmu_beta,
        "mu_large_lam_beta2_prefactor": mu_beta2_pref,
        "mu_large_lam_beta2_exponent": sp.Rational(-3, 7),
        "Lambda0_prefactor": Lam0_pref,
        "c_large_lam_Lambda2_relative": kC_lam,
        "mu_large_lam_Lambda2_relative": kmu_lam,
    }


def semi_analytic_law(lam_value: float, beta_value: float = 0.0, paper_form: bool = False) -> dict:
    """Solve lam^2 (L0 + L2 eps^2)/(48 C^{7/2}) = 1 for C, eps = beta/(2C); mu from D0 + D2 eps^2.

    paper_form=True uses the paper's combination beta^2/c^2 in place of eps^2 (and its fitted
    D2 = L2 = 3 pi/2) for comparison. Returns {'c': -C, 'mu': mu 2R/ell, 'eps', 'Lambda'}.
    """
    from scipy.optimize import brentq

    D0, L0, D2, L2, _, _ = (float(v) for v in _coefs())
    if paper_form:
        D2 = L2 = 1.5 * float(sp.pi)

    def e2(Cv):
        return (beta_value / Cv) ** 2 if paper_form else (beta_value / (2 * Cv)) ** 2

    def g(Cv):
        return lam_value**2 * (L0 + L2 * e2(Cv)) / 48.0 - Cv**3.5

    C0 = (lam_value**2 * L0 / 48.0) ** (2 / 7)
    Cv = brentq(g, 0.5 * C0, 4.0 * C0 + 2 * beta_value + 1.0, xtol=1e-14, rtol=1e-15)
    mu = lam_value * (D0 + D2 * e2(Cv)) / (8.0 * Cv**0.5)
    return {"c": -Cv, "mu": mu, "eps": beta_value / (2 * Cv), "Lambda": lam_value / (6 * Cv**2.5)}


@functools.cache
def smooth_law_numeric():
    """Lambdified (|c|(lam), mu 2R/ell (lam)) for the smooth leading-order law."""
    L = laws()
    return (
        sp.lambdify(lam, L["c_large_lam_prefactor"] * lam ** L["c_large_lam_exponent"], "numpy"),
        sp.lambdify(lam, L["mu_large_lam_prefactor"] * lam ** L["mu_large_lam_exponent"], "numpy"),
    )
