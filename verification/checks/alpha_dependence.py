"""Friction against alpha: the two-scale limit at large lam and the homogenised model at any lam.

- Two-scale (alpha -> 0) at large lam: the homogenised fixed-gap coefficients D_h(eps),
  L_h(eps) (``asymptotics.homogenised_coefficients``, not expanded in eps) with the smooth
  Lambda^2 terms give the fixed-load prediction
      lam^2 (L_h(eps) + Llam2 Lambda^2) / (48 C^{7/2}) = 1,   mu = lam (D_h(eps) + Dlam2 Lambda^2)/(8 C^{1/2}),
  eps = beta/(2C), Lambda = lam/(6 C^{5/2}); mu(alpha) must tend to it as ahat -> 0, at the
  rate ahat^2 of L2(ahat) (module ``finite_ahat``: L2 = 3 pi/2 + c2 ahat^2 + ...).
- At small lam, mu(alpha) at two scenes: its dependence on alpha contracts as alpha -> 0.
- At any lam, the full mu(alpha) against ``solve(..., model="homogenised")`` (the two-scale
  Reynolds equation with closed-form period averages, whose own estimate E(alpha) ~ alpha^2
  says where it holds): the rate inside its regime, and where the regime begins.
"""

from __future__ import annotations

import functools
import math

import numpy as np
from scipy.optimize import brentq

from ...asymptotics import homogenised_coefficients
from ...numerics import Params, solve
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
