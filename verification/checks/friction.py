"""Friction against alpha and beta: the two-scale limit, the non-monotonic mu(beta), the
large-beta small-lam law and the paper's large-lam semi-analytic law.

- Two-scale (alpha -> 0) at large lam: the homogenised fixed-gap coefficients D_h(eps),
  L_h(eps) (``asymptotics.homogenised_coefficients``, not expanded in eps) with the smooth
  Lambda^2 terms give the fixed-load prediction
      lam^2 (L_h(eps) + Llam2 Lambda^2) / (48 C^{7/2}) = 1,   mu = lam (D_h(eps) + Dlam2 Lambda^2)/(8 C^{1/2}),
  eps = beta/(2C), Lambda = lam/(6 C^{5/2}); mu(alpha) must tend to it as ahat -> 0, at the
  rate ahat^2 of L2(ahat) (module ``finite_ahat``: L2 = 3 pi/2 + c2 ahat^2 + ...).
- At any lam, the full mu(alpha) against ``solve(..., model="homogenised")`` (the two-scale
  Reynolds equation with closed-form period averages, whose own estimate E(alpha) ~ alpha^2
  says where it holds): the rate inside its regime, and where the regime begins.
- mu(beta) at lam = 0.05, 0.2, 0.5, 2 (alpha = 0.1): the critical beta is the root of the
  exact d mu/d beta and beta_0 the root of mu(beta) - mu(0), both by Newton with error
  estimates (:mod:`softlube.numerics.friction_extrema`).
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.optimize import brentq

from ...asymptotics import finite_ahat, homogenised_coefficients, semi_analytic_law
from ...numerics import Params, solve
from ...numerics.friction_extrema import beta_smooth_again, critical_beta
from ..derived import constant
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_slope, local_slopes, rate_tolerance
from ..solves import solution

TWO_SCALE_SCENES = ((1e6, 0.15), (1e6, 0.3))  # (lam, eps)
TWO_SCALE_AHATS = (0.2, 0.1, 0.05, 0.025)


def two_scale_prediction(lam: float, beta: float) -> dict:
    """Fixed-load (C, mu) from the homogenised coefficients plus the smooth Lambda^2 terms."""
    D = [constant("D0"), 0.0, constant("Dlam2")]
    L = [constant("L0"), 0.0, constant("Llam2")]
    coef = functools.lru_cache(maxsize=None)(lambda e: homogenised_coefficients(e))

    def load(C):
        h = coef(round(beta / (2 * C), 14))
        Lam = lam / (6 * C**2.5)
        return lam**2 * (h["L"] + L[2] * Lam**2) / 48 - C**3.5

    C0 = (lam**2 * 3 * math.pi / 8 / 48) ** (2 / 7)
    C = brentq(load, 0.8 * C0, 1.6 * C0, xtol=1e-13 * C0, rtol=1e-14)
    h = coef(round(beta / (2 * C), 14))
    Lam = lam / (6 * C**2.5)
    return {
        "C": C,
        "mu": lam * (h["D"] + D[2] * Lam**2) / (8 * C**0.5),
        "eps": beta / (2 * C),
        "Lambda": Lam,
    }


def _two_scale_scene(lam: float, eps: float) -> dict:
    C0 = -solution(lam, 0.1, 0.0).c
    beta = 2 * C0 * eps
    pred = two_scale_prediction(lam, beta)
    rows = []
    for ah in TWO_SCALE_AHATS:
        s = solution(lam, ah * C0**0.5, beta)
        rows.append(
            {
                "ahat": ah,
                "alpha": ah * C0**0.5,
                "mu": s.mu,
                "c": s.c,
                "rel_dev": abs(s.mu / pred["mu"] - 1),
                "error_estimate": s.error_estimate,
            }
        )
    dev = [r["rel_dev"] for r in rows]
    # ahat = 0.2 still carries the e^{-pi/ahat} odd part (k = 15.7) and ahat^4: left out
    fit = fit_slope(TWO_SCALE_AHATS[1:], dev[1:], x_label="ahat", y_label="|mu/mu_two-scale - 1|")
    loc = local_slopes(TWO_SCALE_AHATS, dev)
    # floor: the O(eps^2 Lambda^2) terms the prediction omits, ~ eps^2 Lambda^2 relative
    floor = eps**2 * pred["Lambda"] ** 2
    tol = rate_tolerance(fit, loc[1:])
    return {
        "lam": lam,
        "eps": eps,
        "beta": beta,
        "prediction": pred,
        "points": rows,
        "fit": fit.to_dict(),
        "local_rates": list(loc),
        "floor": floor,
        "tolerance": tol,
        "passed": abs(fit.slope - 2.0) <= tol and dev[-1] < dev[0] and floor < dev[-1],
    }


@check("alpha_independence_two_scale", "full")
def alpha_independence_two_scale() -> CheckRecord:
    """Large lam: mu(alpha) tends to the two-scale prediction as ahat -> 0, like ahat^2."""
    scenes = [_two_scale_scene(lam, eps) for lam, eps in TWO_SCALE_SCENES]
    worst = max(scenes, key=lambda r: abs(r["fit"]["slope"] - 2) / r["tolerance"])
    return CheckRecord(
        name="alpha_independence_two_scale",
        claim=f"large lam, (lam, eps) = {TWO_SCALE_SCENES}: mu(alpha) -> the homogenised "
        "(two-scale) mu as ahat -> 0, with relative deviation ~ ahat^2",
        expected="2 (ahat^2 from L2(ahat) = 3 pi/2 + c2 ahat^2)",
        expected_value=2.0,
        measured=worst["fit"]["slope"],
        tolerance=worst["tolerance"],
        why=(
            "3 standard errors + half the spread of the local rates on the window + 0.05; "
            "ahat = 0.2 (odd part e^(-pi/ahat), ahat^4) is left out; the prediction's own floor "
            "eps^2 Lambda^2 must lie below the smallest deviation"
        ),
        passed=all(r["passed"] for r in scenes),
        evidence={"scenes": scenes},
    )


SMALL_LAM_SCENES = ((0.05, 1.0), (0.5, 1.0))
SMALL_LAM_ALPHAS = (0.4, 0.2, 0.1, 0.05, 0.025)
SMALL_LAM_TOL = 1e-8


@check("alpha_dependence_small_lam", "full")
def alpha_dependence_small_lam() -> CheckRecord:
    """Small and moderate lam (beta = 1): mu(alpha) for alpha = 0.4 .. 0.025 converges as alpha halves."""
    out, changes, ratios = {}, [], []
    for lam, beta in SMALL_LAM_SCENES:
        sols = [solution(lam, a, beta, tol=SMALL_LAM_TOL) for a in SMALL_LAM_ALPHAS]
        mus = [s.mu for s in sols]
        d = np.abs(np.diff(mus))
        change = abs(mus[-1] / mus[-2] - 1)
        changes.append(change)
        ratios.append(float(d[-1] / d[-2]))
        out[f"lam={lam:g},beta={beta:g}"] = {
            "alphas": list(SMALL_LAM_ALPHAS),
            "mu": mus,
            "cauchy": list(d),
            "contraction_last_halving": ratios[-1],
            "relative_change_last_halving": change,
            "error_estimates": [s.error_estimate for s in sols],
        }
    worst = max(ratios)
    return CheckRecord(
        name="alpha_dependence_small_lam",
        claim="mu(alpha) at lam = 0.05 and 0.5 (beta = 1), alpha = 0.4 .. 0.025 approaches a "
        "limit: the change of mu over the last halving of alpha is at most half the change "
        "over the halving before (the limit itself: alpha_limit_homogenised)",
        expected="contraction 1/4 per halving (an O(alpha^2) approach)",
        expected_value=0.25,
        measured=worst,
        tolerance=0.25,
        why=(
            "passes iff the last difference |mu(alpha/2) - mu(alpha)| is at most half the one "
            f"before at every scene (contractions {[round(r, 3) for r in ratios]}: a sequence "
            "not settling to its limit fails); the relative change over the last halving, "
            f"{[round(c, 4) for c in changes]}, is what claim1 reports; every solve within tol "
            f"{SMALL_LAM_TOL:g}"
        ),
        passed=worst <= 0.5,
        evidence={"scenes": out, "max_relative_change_last_halving": max(changes)},
    )


HOM_SCENES = ((2.0, 0.5), (0.5, 0.5), (0.5, 1.0), (0.05, 1.0), (0.05, 0.05), (0.01, 0.02))
HOM_ALPHAS = (0.2, 0.1, 0.05, 0.025, 0.0125)
HOM_REGIME = 0.25  # E(alpha) below this: inside the two-scale regime


def _homogenised(lam: float, alpha: float, beta: float):
    return solve(Params(lam, alpha, beta), tol=SMALL_LAM_TOL, model="homogenised")


def _homogenised_scene(lam: float, beta: float) -> dict:
    full = [solution(lam, a, beta, tol=SMALL_LAM_TOL) for a in HOM_ALPHAS]
    hom = [_homogenised(lam, a, beta) for a in HOM_ALPHAS]
    mu_h = hom[-1].mu  # alpha-independent (checked below); E(alpha) ~ alpha^2 is not
    dev = np.array([abs(s.mu / mu_h - 1) for s in full])
    est = np.array([h.error_estimate for h in hom])
    inside = [i for i, e in enumerate(est) if e <= HOM_REGIME]
    out = {
        "lam": lam,
        "beta": beta,
        "alphas": list(HOM_ALPHAS),
        "mu_full": [s.mu for s in full],
        "mu_homogenised": mu_h,
        "mu_homogenised_spread": float(np.ptp([h.mu for h in hom])),
        "relative_deviation": list(dev),
        "local_rates": list(local_slopes(HOM_ALPHAS, dev)),
        "homogenised_estimate": list(est),
        # E ~ alpha^2: the alpha where the two-scale estimate reaches 1
        "alpha_two_scale_onset": float(HOM_ALPHAS[1] / math.sqrt(est[1])),
        "full_error_estimates": [s.error_estimate for s in full],
        "estimate_bounds_deviation": bool(np.all(dev <= est)),
        "in_regime": [HOM_ALPHAS[i] for i in inside],
    }
    good = out["estimate_bounds_deviation"] and all(s.error_estimate <= SMALL_LAM_TOL for s in full)
    if len(inside) >= 3:
        a = [HOM_ALPHAS[i] for i in inside]
        fit = fit_slope(a, dev[inside], x_label="alpha", y_label="|mu/mu_homogenised - 1|")
        loc = local_slopes(a, dev[inside])
        tol = rate_tolerance(fit, loc)
        out.update(fit=fit.to_dict(), rate_tolerance=tol)
        good &= abs(fit.slope - 2.0) <= tol
    out["passed"] = bool(good)
    return out


@check("alpha_limit_homogenised", "full")
def alpha_limit_homogenised() -> CheckRecord:
    """mu(alpha) -> the homogenised (two-scale) mu as alpha -> 0, rate alpha^2 inside its regime; at small lam the regime starts at ever smaller alpha."""
    scenes = [_homogenised_scene(lam, beta) for lam, beta in HOM_SCENES]
    rated = [r for r in scenes if "fit" in r]
    worst = max(rated, key=lambda r: abs(r["fit"]["slope"] - 2) / r["rate_tolerance"])
    onset = {f"lam={r['lam']:g},beta={r['beta']:g}": r["alpha_two_scale_onset"] for r in scenes}
    last = {
        f"lam={r['lam']:g},beta={r['beta']:g}": float(r["relative_deviation"][-1]) for r in scenes
    }
    rated_lams = ", ".join(f"{r['lam']:g}" for r in rated)
    finest = {
        f"lam={r['lam']:g},beta={r['beta']:g}": round(float(r["local_rates"][-1]), 2)
        for r in scenes
    }
    return CheckRecord(
        name="alpha_limit_homogenised",
        claim="full numerics against solve(model='homogenised') at (lam, beta) = "
        f"{HOM_SCENES}, alpha = {HOM_ALPHAS}: |mu/mu_h - 1| -> 0 like alpha^2 where the "
        "two-scale estimate E(alpha) <= 0.25, and E bounds the deviation at every alpha",
        expected="2 (first neglected term O(alpha^2))",
        expected_value=2.0,
        measured=worst["fit"]["slope"],
        tolerance=worst["rate_tolerance"],
        why=(
            "3 standard errors + half the spread of the local rates + 0.05 on the points with "
            f"E <= {HOM_REGIME} (only lam = {rated_lams} have 3); "
            f"relative deviation at alpha = {HOM_ALPHAS[-1]}: "
            f"{ {k: round(v, 5) for k, v in last.items()} }, local rate between the two smallest "
            f"alpha {finest}; the two-scale regime starts at "
            f"alpha ~ { ({k: round(v, 4) for k, v in onset.items()}) } (E = 1), shrinking with lam: "
            "at small lam the alpha -> 0 limit is reached only for alpha << that onset, so lam -> 0 "
            "at fixed alpha leaves the homogenised model"
        ),
        passed=all(r["passed"] for r in scenes),
        evidence={"scenes": scenes, "regime_threshold": HOM_REGIME, "onset_alpha": onset},
    )


FRICTION_LAMS = (0.05, 0.2, 0.5, 2.0)
FRICTION_BETAS = (0.0, 0.125, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0)
FRICTION_TOL = 1e-8


def _mu(lam, beta):
    return solution(lam, 0.1, beta, tol=FRICTION_TOL).mu


@functools.cache
def friction_curve(lam: float) -> dict:
    """mu(beta) scan at alpha = 0.1, the critical beta (root of the exact d mu/d beta) and
    beta_0 (mu = mu(0)), each by Newton on the exact sensitivities with an error estimate
    (:mod:`softlube.numerics.friction_extrema`), bracketed by the scan. Cached: the
    figures (``verification.figures.data.mu_beta``) and the claims read the same numbers."""
    mus = [_mu(lam, b) for b in FRICTION_BETAS]
    i = int(np.argmax(mus))
    out = {"lam": lam, "betas": list(FRICTION_BETAS), "mu": mus, "mu0": mus[0]}
    if 0 < i < len(mus) - 1:
        # d mu/d beta vanishes at beta = 0 by parity (up to the tiny odd part): the bracket
        # starts at the scan point below the maximum, never at 0
        lo = max(FRICTION_BETAS[i - 1], FRICTION_BETAS[1])
        peak = critical_beta(lam, 0.1, (lo, FRICTION_BETAS[i + 1]), tol=FRICTION_TOL)
        out.update(
            beta_critical=peak.beta,
            beta_critical_error=peak.error,
            mu_max=peak.mu,
            critical=peak.to_dict(),
        )
        j = next((k for k in range(i + 1, len(mus)) if mus[k] < mus[0]), None)
        if j is not None:
            back = beta_smooth_again(
                lam, 0.1, (FRICTION_BETAS[j - 1], FRICTION_BETAS[j]), tol=FRICTION_TOL
            )
            out.update(
                beta_smooth_again=back.beta,
                beta_smooth_again_error=back.error,
                smooth_again=back.to_dict(),
            )
    return out


@check("nonmonotonic_friction", "full")
def nonmonotonic_friction() -> CheckRecord:
    """mu(beta) at alpha = 0.1 rises, peaks at a critical beta(lam), then falls below mu(0)."""
    curves = [friction_curve(lam) for lam in FRICTION_LAMS]
    peaked = [c for c in curves if "beta_critical" in c]
    below = [c for c in curves if "beta_smooth_again" in c]
    errors = [c.get(k) for c in curves for k in ("beta_critical_error", "beta_smooth_again_error")]
    worst = max((e for e in errors if e is not None), default=math.nan)
    return CheckRecord(
        name="nonmonotonic_friction",
        claim="alpha = 0.1: mu(beta) rises with beta, peaks at a critical beta(lam) and falls below "
        "the smooth value at beta_0(lam), for lam = 0.05, 0.2, 0.5, 2",
        expected="a peak inside the scan and a return below mu(0) at every lam",
        expected_value=None,
        measured=float(len(peaked) + len(below)),
        tolerance=None,
        why=(
            "critical beta: Newton (secant on the exact d mu/d beta from the implicit-function "
            "theorem) to d mu/d beta = 0; beta_0: Newton on mu - mu0 with the exact d mu/d beta; "
            f"solves at tol {FRICTION_TOL:g}; each root's error estimate is the estimated error "
            "of its function (the sensitivity's estimate, or mu's and mu0's) over the slope there, "
            f"plus the last Newton step: at most {worst:.1e} in beta"
        ),
        passed=len(peaked) == len(curves) and len(below) == len(curves),
        evidence={
            "curves": curves,
            "beta_critical": {c["lam"]: c.get("beta_critical") for c in curves},
            "beta_critical_error": {c["lam"]: c.get("beta_critical_error") for c in curves},
            "beta_smooth_again": {c["lam"]: c.get("beta_smooth_again") for c in curves},
            "beta_smooth_again_error": {c["lam"]: c.get("beta_smooth_again_error") for c in curves},
        },
    )


LARGE_BETA_LAM, LARGE_BETAS, LARGE_BETA_LAMS = 1e-3, (4.0, 6.0, 10.0), (1e-3, 3e-3, 1e-2)


@check("small_lam_large_beta_law", "full")
def small_lam_large_beta_law() -> CheckRecord:
    """lam << 1, beta >> 1 (alpha = 0.1): mu ~ lam^(1/2) beta^(-1/4) (the exponent in beta)."""
    mb = [solution(LARGE_BETA_LAM, 0.1, b, tol=1e-7).mu for b in LARGE_BETAS]
    fb = fit_slope(LARGE_BETAS, mb, x_label="beta", y_label=f"mu at lam = {LARGE_BETA_LAM:g}")
    ml = [solution(lam, 0.1, LARGE_BETAS[-1], tol=1e-7).mu for lam in LARGE_BETA_LAMS]
    fl = fit_slope(LARGE_BETA_LAMS, ml, x_label="lam", y_label=f"mu at beta = {LARGE_BETAS[-1]:g}")
    # the continuum law needs n >> 1 patches and beta^(-3/4) << 1; at beta = 4..10 the next order
    # is beta^(-3/4) ~ 0.18..0.35 relative (dry_scalings), its share of the slope ~ 0.75 x that
    # x the fitted next-order coefficient (0.13 for n l_f): about 0.03
    tol = 0.75 * 0.35 * 0.13 + 3 * fb.stderr
    return CheckRecord(
        name="small_lam_large_beta_law",
        claim="lam << 1, beta >> 1: mu ~ lam^(1/2) beta^(-1/4) (alpha = 0.1, lam = 1e-3, beta 4..10)",
        expected="-1/4 (beta exponent)",
        expected_value=-0.25,
        measured=fb.slope,
        tolerance=tol,
        why=(
            "the continuum law's next order beta^(-3/4) with the coefficient fitted in dry_scalings "
            "for n l_f (0.13), times its slope share 3/4, at beta = 4; + 3 standard errors"
        ),
        passed=abs(fb.slope + 0.25) <= tol,
        evidence={
            "beta_fit": fb.to_dict(),
            "lam_fit_at_beta10": fl.to_dict(),
            "note": "the lam exponent carries the same slow approach as the smooth case",
        },
    )


SEMI_LAM, SEMI_ALPHA, SEMI_BETAS = 1000.0, 0.6, (1.0, 2.0, 4.0, 6.0, 8.0, 10.0)


@functools.cache
def semi_analytic_comparison() -> dict:
    s0 = solution(SEMI_LAM, SEMI_ALPHA, 0.0, tol=1e-9)
    rows = []
    for b in SEMI_BETAS:
        s = solution(SEMI_LAM, SEMI_ALPHA, b, tol=1e-9)
        d, p = semi_analytic_law(SEMI_LAM, b), semi_analytic_law(SEMI_LAM, b, paper_form=True)
        d0 = semi_analytic_law(SEMI_LAM, 0.0)
        rows.append(
            {
                "beta": b,
                "dmu_full": s.mu - s0.mu,
                "dmu_derived_law": d["mu"] - d0["mu"],
                "dmu_paper_law": p["mu"] - d0["mu"],
                "mu_full": s.mu,
                "c_full": s.c,
                "mu_derived_law": d["mu"],
                "mu_paper_law": p["mu"],
            }
        )
    dm = [r["dmu_full"] for r in rows]
    return {
        "rows": rows,
        "mu0_full": s0.mu,
        "mu0_law": semi_analytic_law(SEMI_LAM, 0.0)["mu"],
        "local_slopes": list(local_slopes(SEMI_BETAS, dm)),
        "beta2_deviation_at_max": dm[-1] / (dm[0] * SEMI_BETAS[-1] ** 2) - 1,
    }


@check("large_lam_semi_analytic", "full")
def large_lam_semi_analytic() -> CheckRecord:
    """lam = 1000, alpha = 0.6: mu - mu0 of the full numerics against the semi-analytic law (finite-ahat, ahat -> 0 and paper forms)."""
    r = semi_analytic_comparison()
    small = r["rows"][0]
    C0 = -solution(SEMI_LAM, SEMI_ALPHA, 0.0, tol=1e-9).c
    ah = SEMI_ALPHA / C0**0.5
    D0, L0 = 2 * math.pi, 3 * math.pi / 8
    k_ah = finite_ahat.drag_eps2(ah) / (4 * D0) - finite_ahat.lift_eps2(ah)[0] / (28 * L0)
    b = small["beta"]
    pred = r["mu0_full"] * k_ah * (b / C0) ** 2
    rel_finite = abs(pred / small["dmu_full"] - 1)
    rel_derived = abs(small["dmu_derived_law"] / small["dmu_full"] - 1)
    rel_paper = abs(small["dmu_paper_law"] / small["dmu_full"] - 1)
    # measured at ahat = 0.05 (large_lam_beta2_correction): k moves 0.15% between Lambda = 0.046
    # and 0, so ~1.2% at Lambda = 0.13 (x (0.13/0.046)^2); the eps^2 term moves k by 0.3% at
    # eps = 0.03; x3
    tol = 3 * (0.012 + 0.003)
    return CheckRecord(
        name="large_lam_semi_analytic",
        claim="lam = 1000, alpha = 0.6, beta = 1: mu - mu0 of the full numerics is the semi-analytic "
        "law with eps^2 = beta^2/(4c^2) and the finite-ahat D2(ahat), L2(ahat)",
        expected=f"mu0 k(ahat) beta^2/c0^2, k = D2/(4D0) - L2/(28L0) at ahat = {ah:.3f}",
        expected_value=0.0,
        measured=rel_finite,
        tolerance=tol,
        why=(
            "relative; the Lambda^2 (1.2%, scaled from the measured Lambda-dependence of k) and "
            "eps^2 (0.3%) terms the law omits, x3"
        ),
        passed=rel_finite <= tol,
        evidence={
            **r,
            "ahat": ah,
            "k_finite_ahat": k_ah,
            "rel_error_finite_ahat_law": rel_finite,
            "rel_error_derived_law_ahat0": rel_derived,
            "rel_error_paper_law": rel_paper,
        },
    )
