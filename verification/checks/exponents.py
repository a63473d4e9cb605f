"""Asymptotic exponents and prefactors measured from the full numerics.

- large lam, smooth: |c| = K_c lam^{4/7} (1 + k_c Lambda0^2), mu 2R/ell = K_mu lam^{5/7}
  (1 + k_mu Lambda0^2) (``asymptotics.large_lambda``); the derived Lambda0^2 correction is
  divided out before the log-log fit, so the fitted slope and prefactor test the leading law.
- large lam, pattern: mu = mu0 (1 + k beta^2/|c0|^2), k = D2/(4 D0) - L2/(28 L0) (13/448 as
  ahat -> 0), measured at fixed ahat and extrapolated in eps and Lambda.
- small lam, smooth: h* = sqrt(2/27) lam^{1/2}, mu 2R/ell = 0.92604 lam^{1/2} and
  1 - c = K_g lam^{1/2}, K_g = (3/(2 sqrt 6)) (1/y1 - 1)^2 = 0.28121 (load balance on the
  contact with the same leading-order film), all three derived in ``asymptotics.small_lambda``.
  Each quantity is fitted as y/lam^{1/2} = K + K1 lam^{1/3} + K2 lam^{2/3}
  (the first correction is slow: its measured exponent is 0.35 -> 1/3).

The dry contact's scalings are :mod:`.dry_scalings`.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...asymptotics import finite_ahat, small_lambda
from ..derived import constant
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_series, fit_slope, local_slopes
from ..solves import solution

LARGE_LAMS = (1e4, 3e4, 1e5, 3e5, 1e6)


def _laws() -> dict:
    keys = (
        "c_large_lam_prefactor",
        "c_large_lam_exponent",
        "mu_large_lam_prefactor",
        "mu_large_lam_exponent",
        "c_large_lam_Lambda2_relative",
        "mu_large_lam_Lambda2_relative",
        "Lambda0_prefactor",
    )
    return {k: constant(k) for k in keys}


def _large_lam_record(which: str) -> CheckRecord:
    L = _laws()
    key = {"c": "c_large_lam", "mu": "mu_large_lam"}[which]
    K, q, kk = L[key + "_prefactor"], L[key + "_exponent"], L[key + "_Lambda2_relative"]
    sols = [solution(lam, 0.1, 0.0) for lam in LARGE_LAMS]
    y_raw = [(-s.c if which == "c" else s.mu) for s in sols]
    lam0 = [L["Lambda0_prefactor"] * lam ** (-3 / 7) for lam in LARGE_LAMS]
    y = [v / (1 + kk * l0**2) for v, l0 in zip(y_raw, lam0, strict=True)]
    fit = fit_slope(
        LARGE_LAMS,
        y,
        x_label="lam",
        y_label=f"{'|c|' if which == 'c' else 'mu'} / (1 + k Lambda0^2)",
    )
    raw = fit_slope(LARGE_LAMS, y_raw, x_label="lam", y_label="|c|" if which == "c" else "mu")
    less = fit_slope(LARGE_LAMS[1:], y[1:])
    err = max(s.error_estimate for s in sols)
    # the Lambda^4 remainder: the slope moves by |fit - less| when the smallest lam is dropped
    tol_s = 3 * fit.stderr + abs(fit.slope - less.slope) + 10 * err
    tol_k = 3 * fit.intercept_stderr + abs(fit.intercept - less.intercept) + 10 * err
    dev_k = abs(math.log(fit.prefactor / K))
    expr = {
        "c": "|c| = (pi/128)^(2/7) lam^(4/7)",
        "mu": "mu 2R/ell = (pi/4)(128/pi)^(1/7) lam^(5/7)",
    }
    return CheckRecord(
        name=f"large_lam_{which}_law",
        claim=f"smooth, lam -> inf: {expr[which]} (exponent and prefactor from the fit)",
        expected=f"exponent {'4/7' if which == 'c' else '5/7'}",
        expected_value=q,
        measured=fit.slope,
        tolerance=tol_s,
        why=(
            f"3 standard errors ({fit.stderr:.1e}) + slope change when the smallest lam is dropped "
            f"({abs(fit.slope - less.slope):.1e}) + 10x the error estimate ({err:.1e}); the "
            f"prefactor K = {K:.8g} is required within {tol_k:.1e} in log (the same terms for the intercept)"
        ),
        passed=abs(fit.slope - q) <= tol_s and dev_k <= tol_k,
        evidence={
            "fit_after_dividing_derived_Lambda2": fit.to_dict(),
            "raw_fit": raw.to_dict(),
            "prefactor_expected": K,
            "prefactor_measured": fit.prefactor,
            "log_prefactor_deviation": dev_k,
            "prefactor_tolerance": tol_k,
            "Lambda2_relative": kk,
        },
    )


@check("large_lam_c_law", "quick")
def large_lam_c_law() -> CheckRecord:
    """|c| ~ (pi/128)^(2/7) lam^(4/7) at large lam (exponent and prefactor)."""
    return _large_lam_record("c")


@check("large_lam_mu_law", "quick")
def large_lam_mu_law() -> CheckRecord:
    """mu ~ (pi/4)(128/pi)^(1/7) lam^(5/7) at large lam (exponent and prefactor)."""
    return _large_lam_record("mu")


BETA2_AHAT = 0.05
BETA2_LAMS = (1e4, 1e5, 1e6)
BETA2_EPS = (0.015, 0.03, 0.06, 0.12)


@check("large_lam_beta2_correction", "quick")
def large_lam_beta2_correction() -> CheckRecord:
    """mu = mu0 (1 + k beta^2/|c0|^2) at large lam with k = D2/(4D0) - L2/(28L0) (13/448 at ahat -> 0)."""
    per_lam = []
    for lam in BETA2_LAMS:
        s0 = solution(lam, 0.1, 0.0)
        C0 = -s0.c
        b = [2 * C0 * e for e in BETA2_EPS]
        ratio = [
            (solution(lam, BETA2_AHAT * C0**0.5, bb).mu / s0.mu - 1) / (bb / C0) ** 2 for bb in b
        ]
        x = [bb / C0 for bb in b]
        f = fit_series(x, ratio, (0, 2, 4))
        g = fit_series(x[:-1], ratio[:-1], (0, 2))  # without the largest beta and top power
        per_lam.append(
            {
                "lam": lam,
                "Lambda": lam / (6 * C0**2.5),
                "k": f.coef[0],
                "k_eps_err": abs(f.coef[0] - g.coef[0]),
                "ratio": ratio,
                "beta": b,
            }
        )
    Lam = [p["Lambda"] for p in per_lam]
    fk = fit_series(Lam, [p["k"] for p in per_lam], (0, 2), x_label="Lambda0", y_label="k")
    fk2 = fit_series(Lam[1:], [p["k"] for p in per_lam][1:], (0, 2))
    D2, (L2, acc) = finite_ahat.drag_eps2(BETA2_AHAT), finite_ahat.lift_eps2(BETA2_AHAT)
    D0, L0 = 2 * math.pi, 3 * math.pi / 8
    expected = D2 / (4 * D0) - L2 / (28 * L0)
    err = (
        abs(fk.coef[0] - fk2.coef[0])
        + abs(fk.coef[0] - per_lam[-1]["k"]) / 3
        + max(p["k_eps_err"] for p in per_lam)
    )
    tol = 3 * err + acc / (28 * L0)
    paper = 1.5 * math.pi / (4 * D0) - 1.5 * math.pi / (28 * L0)
    return CheckRecord(
        name="large_lam_beta2_correction",
        claim="large lam: (mu - mu0)/mu0 = k beta^2/|c0|^2 with the derived k (13/448 = 0.02902 at "
        "ahat -> 0); the paper's D2 = L2 = 3 pi/2 would give 3/16 - 1/7 = 0.0446",
        expected=f"D2/(4D0) - L2/(28L0) at ahat = {BETA2_AHAT} (13/448 at ahat -> 0)",
        expected_value=expected,
        measured=fk.coef[0],
        tolerance=tol,
        why=(
            f"3x the extrapolation error ({err:.1e}: change with the largest Lambda dropped + a "
            "third of the last Lambda step + change with the largest beta and the beta^4 term "
            "dropped) + the L2 table accuracy"
        ),
        passed=abs(fk.coef[0] - expected) <= tol,
        evidence={
            "per_lam": per_lam,
            "13/448": 13 / 448,
            "paper_value": paper,
            "lambda_fit": fk.to_dict(),
        },
    )


# --------------------------------------------------------------------------- small lam
SMALL_LAMS = tuple(1e-2 * 4.0**-i for i in range(8))  # 1e-2 ... 6.1e-7
SMALL_TOL = 1e-9


@functools.cache
def _small_lam_data() -> dict:
    sols = [solution(lam, 0.1, 0.0, tol=SMALL_TOL) for lam in SMALL_LAMS]
    return {
        "h_star": [s.h_star for s in sols],
        "mu": [s.mu for s in sols],
        "gap": [1 - s.c for s in sols],
        "err": max(s.error_estimate for s in sols),
    }


def _small_lam_record(which: str) -> CheckRecord:
    d = _small_lam_data()
    K = {
        "h_star": constant("small_lam_hstar_prefactor"),
        "mu": constant("small_lam_mu_prefactor"),
        "gap": float(small_lambda.gap_prefactor()),
    }[which]
    expr = {
        "h_star": "sqrt(2/27)",
        "mu": "0.92604 (exact, Cardano root)",
        "gap": "(3/(2 sqrt6))(1/y1 - 1)^2",
    }[which]
    lam = np.array(SMALL_LAMS)
    y = np.array(d[which]) / np.sqrt(lam)
    fit = fit_series(
        lam[2:],
        y[2:],
        (0, 1 / 3, 2 / 3),
        x_label="lam",  # the 6 smallest lam
        y_label=f"{which} / lam^(1/2)",
    )
    shifted = fit_series(lam[1:-1], y[1:-1], (0, 1 / 3, 2 / 3))
    corr_exp = local_slopes(lam, np.abs(y - K))
    tol = 3 * fit.stderr[0] + abs(fit.coef[0] - shifted.coef[0]) + 10 * d["err"]
    bare_off = abs(y[0] / K - 1)
    return CheckRecord(
        name=f"small_lam_{which}_prefactor",
        claim=f"smooth, lam -> 0: {'1 - c' if which == 'gap' else which} ~ {expr} lam^(1/2), with a "
        "fitted first correction K1 lam^(1/3)",
        expected=expr,
        expected_value=K,
        measured=fit.coef[0],
        tolerance=tol,
        why=(
            f"3 standard errors of K ({fit.stderr[0]:.1e}) + change when the window moves one point "
            f"({abs(fit.coef[0] - shifted.coef[0]):.1e}); the bare law is {100 * bare_off:.0f}% off at "
            f"lam = {lam[0]:g}, so it is not fitted alone"
        ),
        passed=abs(fit.coef[0] - K) <= tol,
        evidence={
            "fit_K_K1_K2": fit.to_dict(),
            "lams": list(lam),
            "y_over_sqrt_lam": list(y),
            "correction_local_exponents": list(corr_exp),
        },
    )


@check("small_lam_h_star_prefactor", "quick")
def small_lam_hstar() -> CheckRecord:
    """h* ~ sqrt(2/27) lam^(1/2) (smooth, lam -> 0), first correction fitted."""
    return _small_lam_record("h_star")


@check("small_lam_mu_prefactor", "quick")
def small_lam_mu() -> CheckRecord:
    """mu ~ 0.92604 lam^(1/2) (smooth, lam -> 0), first correction fitted."""
    return _small_lam_record("mu")


@check("small_lam_gap_prefactor", "quick")
def small_lam_gap() -> CheckRecord:
    """1 - c ~ 0.28121 lam^(1/2) (smooth, lam -> 0; asymptotics.small_lambda.gap_prefactor), correction fitted."""
    return _small_lam_record("gap")


@check("small_lam_exponent", "quick")
def small_lam_exponent() -> CheckRecord:
    """h*, 1 - c and mu ~ lam^(1/2): log-log slope on the three smallest lam."""
    d = _small_lam_data()
    lam = np.array(SMALL_LAMS)
    out, ok, worst = {}, True, 0.0
    for which in ("h_star", "mu", "gap"):
        y = np.array(d[which])
        fit = fit_slope(lam[-3:], y[-3:], x_label="lam", y_label=which)
        corr = fit_series(lam[2:], y[2:] / np.sqrt(lam[2:]), (0, 1 / 3, 2 / 3))
        # the fitted correction's own share of the slope on that window, x2, + 3 stderr
        g = corr(lam[-3:])
        pred_dev = float(np.max(np.abs(np.gradient(np.log(g), np.log(lam[-3:])))))
        tol = 2 * pred_dev + 3 * fit.stderr
        out[which] = {"fit": fit.to_dict(), "tolerance": tol, "correction_share": pred_dev}
        ok &= abs(fit.slope - 0.5) <= tol
        worst = max(worst, abs(fit.slope - 0.5) / tol)
    worst_key = max(out, key=lambda k: abs(out[k]["fit"]["slope"] - 0.5))
    return CheckRecord(
        name="small_lam_exponent",
        claim="smooth, lam -> 0: h*, 1 - c and mu scale like lam^(1/2)",
        expected="1/2",
        expected_value=0.5,
        measured=out[worst_key]["fit"]["slope"],
        tolerance=out[worst_key]["tolerance"],
        why=(
            "twice the slope the fitted first correction still contributes on the window "
            "(lam 9.8e-6 .. 6.1e-7) + 3 standard errors"
        ),
        passed=ok,
        evidence={"per_quantity": out, "worst": worst_key},
    )
