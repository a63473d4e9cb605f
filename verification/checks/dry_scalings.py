"""The dry contact's scalings measured: beta >> 1, alpha -> 0 (``asymptotics.dry_scaling``),
with ``numerics.dry_contact``.

C = c + beta/2 = K beta^{1/4} + K1 beta^{-1/2}, the patch count n = C^{1/2}/alpha, the patch
width l_f = alpha (C/beta)^{1/2} and n l_f = C/beta^{1/2}: each prefactor and exponent against
its derived value, the next order included in the fit.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...numerics import dry_contact
from ..derived import constant
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_series, fit_slope

DRY_ALPHA = 0.002
DRY_BETAS = (300.0, 1000.0, 3000.0, 10000.0)


@functools.cache
def _dry_laws() -> dict:
    keys = (
        "dry_C_prefactor",
        "dry_C_correction",
        "dry_n_prefactor",
        "dry_width_prefactor",
        "dry_total_width_prefactor",
    )
    return {k: constant(k) for k in keys}


@functools.cache
def _dry(alpha: float, beta: float):
    return dry_contact(alpha, beta)


def _dry_next_order(alpha, beta) -> dict:
    L = _dry_laws()
    C = L["dry_C_prefactor"] * beta**0.25 + L["dry_C_correction"] * beta**-0.5
    return {
        "C": C,
        "n": math.sqrt(C) / alpha,
        "width": alpha * math.sqrt(C / beta),
        "total": C / math.sqrt(beta),
    }


def _dry_measure(alpha, beta) -> dict:
    d = _dry(alpha, beta)
    return {
        "C": d.c + beta / 2,
        "n": d.n_patches,
        "width": d.mean_patch_width,
        "total": d.total_contact_width,
    }


@check("dry_scalings", "quick")
def dry_scalings() -> CheckRecord:
    """Dry contact, beta >> 1: c + beta/2, n, l_f, n l_f follow the continuum laws (exponents, prefactors, next order)."""
    L = _dry_laws()
    K, K1 = L["dry_C_prefactor"], L["dry_C_correction"]
    # leading law y = K_q alpha^m beta^s; next order relative a_q beta^(-3/4) (derived for C:
    # a_C = K1/K; for n from n = C^(1/2)/alpha: K1/(2K); l_f and n l_f have an own patch-shape
    # correction of the same order that the continuum sums do not give: fitted, not derived)
    spec = {
        "C": (K, 0, 0.25, K1 / K),
        "n": (L["dry_n_prefactor"], -1, 0.125, K1 / (2 * K)),
        "width": (L["dry_width_prefactor"], 1, -0.375, None),
        "total": (L["dry_total_width_prefactor"], 0, -0.25, None),
    }
    meas = [_dry_measure(DRY_ALPHA, b) for b in DRY_BETAS]
    coarse = [_dry_measure(2 * DRY_ALPHA, b) for b in DRY_BETAS]
    bet = np.array(DRY_BETAS)
    out, ok = {}, True
    for q, (Kq, m, s, a_derived) in spec.items():
        y = np.array([r[q] for r in meas])
        z = y / (DRY_ALPHA**m * bet**s)
        zc = np.array([r[q] for r in coarse]) / ((2 * DRY_ALPHA) ** m * bet**s)
        # the remainder after the next order is O(beta^(-3/2)) relative: fitted too
        fit = fit_series(
            bet, z, (0, -0.75, -1.5), x_label="beta", y_label=f"{q} / (alpha^m beta^s)"
        )
        fitc = fit_series(bet, zc, (0, -0.75, -1.5))
        # discreteness: the change of the fitted prefactor when alpha doubles (it vanishes as
        # alpha -> 0), and +-1 in the count n
        disc = abs(fit.coef[0] - fitc.coef[0])
        if q == "n":
            disc = max(disc, float(np.max(z / y)))  # one patch, in units of z
        tol_K = 3 * (fit.stderr[0] + disc) + 1e-12
        a_meas = fit.coef[1] / fit.coef[0]
        tol_a = 3 * (fit.stderr[1] + abs(fit.coef[1] - fitc.coef[1])) / abs(fit.coef[0])
        slope = fit_slope(bet, y, x_label="beta", y_label=q)
        # the fitted next order's share of the slope on the window, x2, + 3 standard errors
        share = float(np.max(np.abs(-0.75 * a_meas * bet**-0.75 / (1 + a_meas * bet**-0.75))))
        tol_s = 2 * share + 3 * slope.stderr
        good = (
            abs(fit.coef[0] - Kq) <= tol_K
            and abs(slope.slope - s) <= tol_s
            and (a_derived is None or abs(a_meas - a_derived) <= tol_a)
        )
        ok &= good
        out[q] = {
            "prefactor_expected": Kq,
            "prefactor_measured": fit.coef[0],
            "prefactor_tolerance": tol_K,
            "next_order_relative_derived": a_derived,
            "next_order_relative_measured": a_meas,
            "next_order_tolerance": tol_a,
            "exponent": s,
            "slope_fit": slope.to_dict(),
            "slope_tolerance": tol_s,
            "series_fit": fit.to_dict(),
            "passed": good,
            "measured": list(y),
        }
    tot = out["total"]
    return CheckRecord(
        name="dry_scalings",
        claim="dry contact, beta >> 1, alpha -> 0: c + beta/2 = sqrt(8/3) beta^(1/4) - beta^(-1/2)/9, "
        "n = (8/3)^(1/4) beta^(1/8)/alpha, l_f = (8/3)^(1/4) alpha beta^(-3/8), "
        "n l_f = sqrt(8/3) beta^(-1/4)",
        expected="n l_f exponent -1/4 (the paper's appendix prints +1/4; all four in the evidence)",
        expected_value=-0.25,
        measured=tot["slope_fit"]["slope"],
        tolerance=tot["slope_tolerance"],
        why=(
            "per quantity: prefactor from y beta^(-s) = K + K' beta^(-3/4) + K'' beta^(-3/2) within 3x (standard error + "
            "change when alpha doubles, or +-1 patch for n); next order against the derived one "
            "(C, n); slope within twice the fitted next order's share + 3 standard errors"
        ),
        passed=ok,
        evidence={"alpha": DRY_ALPHA, "betas": list(DRY_BETAS), "per_quantity": out},
    )


@check("dry_n_alpha", "quick")
def dry_n_alpha() -> CheckRecord:
    """Dry contact: the number of patches n ~ alpha^(-1) at fixed beta."""
    beta = 1000.0
    alphas = (0.016, 0.008, 0.004, 0.002)
    n = [_dry(a, beta).n_patches for a in alphas]
    fit = fit_slope(alphas, n, x_label="alpha", y_label="number of patches n")
    tol = 2 * (1.0 / min(n)) / math.log(alphas[0] / alphas[-1]) + 3 * fit.stderr
    return CheckRecord(
        name="dry_n_alpha",
        claim="dry contact: n = C^(1/2)/alpha, i.e. n ~ alpha^(-1) at fixed beta",
        expected="-1",
        expected_value=-1.0,
        measured=fit.slope,
        tolerance=tol,
        why="+-1 patch on the smallest count over the log-range, x2, + 3 standard errors",
        passed=abs(fit.slope + 1) <= tol,
        evidence={
            "beta": beta,
            "alphas": list(alphas),
            "n": n,
            "fit": fit.to_dict(),
            "predicted_n": [_dry_next_order(a, beta)["n"] for a in alphas],
        },
    )
