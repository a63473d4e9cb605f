"""Friction against beta: the non-monotonic mu(beta), the large-beta small-lam law and the
paper's large-lam semi-analytic law.

- mu(beta) at lam = 0.05, 0.2, 0.5, 2 (alpha = 0.1): the critical beta is the root of the
  exact d mu/d beta and beta_0 the root of mu(beta) - mu(0), both by Newton with error
  estimates (:mod:`softlube.numerics.friction_extrema`).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...asymptotics import finite_ahat, semi_analytic_law
from ...numerics.friction_extrema import beta_smooth_again, critical_beta
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_slope, local_slopes
from ..solves import solution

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
