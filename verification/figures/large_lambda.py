"""The data behind the paper's large-speed figure: mu against lam at alpha = 0.6 beside the
semi-analytic law lam^2 (L0 + L2 eps^2)/(48 |c|^(7/2)) = 1, mu = lam (D0 + D2 eps^2)/(8 |c|^(1/2)),
eps = beta/(2|c|), in each candidate form of its eps^2 coefficients (the paper's printed one,
its D2 = L2 = 3 pi/2 on eps^2, the derived 11 pi/8 and 3 pi/2, and the finite-ahat L2).

Variables are the toolkit's: c in ell^2/(2R), mu = mu 2R/ell.
"""

from __future__ import annotations

import math

import numpy as np

from ...numerics import Params
from ...numerics.sweeps.sweep import sweep
from .data import TOL_LARGE, FigureData, _failures, _mu_rows, _slope, constant

__all__ = ["DERIVED", "LAW_VARIANTS", "large_lambda", "large_lambda_law"]

LARGE_LAMS = (10.0, 31.6227766, 100.0, 316.227766, 1000.0, 3162.27766, 10000.0)
LARGE_BETAS = (0.0, 4.0, 10.0)
LARGE_BETA_LINE = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0)


def large_lambda_law(lam, beta, D2, L2, eps_squared=True, alpha=None):
    """Solve lam^2 (L0 + L2 e)/48 = C^{7/2}, e = beta^2/(4C^2) (eps^2) or beta^2/C^2 (the
    paper's printed combination); mu = lam (D0 + D2 e)/(8 C^{1/2}). Returns (mu, c = -C).

    With ``alpha`` given, L2 is the finite-pattern value L2 + c2 ahat^2 + c4 ahat^4 at
    ahat = alpha/C^{1/2} (asymptotics.finite_ahat; D2's finite-ahat correction is O(e^{-2 pi/
    ahat}), negligible here), solved self-consistently with C."""
    from scipy.optimize import brentq

    D0, L0 = constant("D0"), constant("L0")  # 2 pi, 3 pi/8
    c2 = c4 = 0.0
    if alpha is not None:
        c2, c4 = constant("L2_ahat2_coefficient"), constant("L2_ahat4_coefficient")
    q = 0.25 if eps_squared else 1.0

    def l2(C):
        a2 = 0.0 if alpha is None else alpha * alpha / C
        return L2 + c2 * a2 + c4 * a2 * a2

    def g(C):
        return lam**2 * (L0 + l2(C) * q * beta**2 / C**2) / 48.0 - C**3.5

    C0 = (lam**2 * L0 / 48.0) ** (2 / 7)
    C = brentq(g, 0.5 * C0, 4.0 * C0 + 2 * beta + 1.0, xtol=1e-14, rtol=1e-15)
    return lam * (D0 + D2 * q * beta**2 / C**2) / (8.0 * math.sqrt(C)), -C


# name -> (D2, L2, on eps^2 (else the printed beta^2/c^2), finite-ahat L2)
LAW_VARIANTS = {
    "paper as printed: beta^2/c^2, D2 = L2 = 3pi/2": (1.5 * math.pi, 1.5 * math.pi, False, False),
    "paper's D2 = L2 = 3pi/2 as eps^2 coefficients": (1.5 * math.pi, 1.5 * math.pi, True, False),
    "derived (alpha-hat -> 0): D2 = 11pi/8, L2 = 3pi/2": (
        11 * math.pi / 8,
        1.5 * math.pi,
        True,
        False,
    ),
    "derived, finite alpha-hat: L2 = 3pi/2 + c2 ahat^2 + c4 ahat^4": (
        11 * math.pi / 8,
        1.5 * math.pi,
        True,
        True,
    ),
}
DERIVED = "derived (alpha-hat -> 0): D2 = 11pi/8, L2 = 3pi/2"
LAW_LABELS = {
    "paper as printed: beta^2/c^2, D2 = L2 = 3pi/2": r"paper as printed: $\beta^2/c^2$, $\mathfrak{D}_2=\mathfrak{L}_2=3\pi/2$",
    "paper's D2 = L2 = 3pi/2 as eps^2 coefficients": r"paper's $\mathfrak{D}_2=\mathfrak{L}_2=3\pi/2$ on $\epsilon^2$",
    "derived (alpha-hat -> 0): D2 = 11pi/8, L2 = 3pi/2": r"derived ($\hat\alpha\to 0$): $\mathfrak{D}_2=11\pi/8$, $\mathfrak{L}_2=3\pi/2$ on $\epsilon^2$",
    "derived, finite alpha-hat: L2 = 3pi/2 + c2 ahat^2 + c4 ahat^4": r"derived, finite $\hat\alpha$: $\mathfrak{L}_2(\hat\alpha)=3\pi/2+c_2\hat\alpha^2+c_4\hat\alpha^4$",
}


def _large_rows(ctx):
    """The sweep's rows with the semi-analytic law (ahat -> 0, and finite ahat for lam >= 100)."""
    pts = [Params(lam, 0.6, b) for b in LARGE_BETAS for lam in LARGE_LAMS]
    pts += [Params(1000.0, 0.6, b) for b in LARGE_BETA_LINE]
    res = sweep(
        list(dict.fromkeys(pts)),
        store=ctx.get("store"),
        tol=TOL_LARGE,
        workers=ctx.get("workers"),
        progress=ctx.get("progress"),
    )
    rows = _mu_rows(res)
    D2, L2 = constant("D2"), constant("L2")  # the derived ahat -> 0 values, 11 pi/8, 3 pi/2
    for r in rows:
        r["mu_law"], r["c_law"] = large_lambda_law(r["lam"], r["beta"], D2, L2)
        # the ahat series is asymptotic: used where ahat = alpha/|c|^(1/2) <= 0.3 (lam >= 100)
        r["mu_law_finite_ahat"] = (
            large_lambda_law(r["lam"], r["beta"], D2, L2, alpha=0.6)[0] if r["lam"] >= 100 else None
        )
    return rows


def _dmu_rows(rows):
    """mu - mu0 against beta at lam = 1000: the numerics and every law variant."""
    line = sorted((r["beta"], r["mu"]) for r in rows if r["lam"] == 1000.0 and r["status"] == "ok")
    mu0 = dict(line)[0.0]
    dmu = [(b, m - mu0) for b, m in line if b > 0]
    diff_rows = []
    for b, d in dmu:
        row = {"beta": b, "mu_minus_mu0": d}
        for name, (d2, l2, eps, fin) in LAW_VARIANTS.items():
            a = 0.6 if fin else None
            row[name] = (
                large_lambda_law(1000.0, b, d2, l2, eps, a)[0]
                - large_lambda_law(1000.0, 0.0, d2, l2, eps, a)[0]
            )
        diff_rows.append(row)
    return dmu, diff_rows


def _dmu_findings(dmu, diff_rows):
    D2, L2 = constant("D2"), constant("L2")
    bb = np.array([b for b, _ in dmu])
    dd = np.array([d for _, d in dmu])
    lo_s, hi_s = _slope(bb[bb <= 3], dd[bb <= 3]), _slope(bb[bb >= 5], dd[bb >= 5])
    out = [
        f"numerics at lam = 1000: log-log slope of mu - mu0 against beta {lo_s:.3f} "
        f"for beta <= 3 and {hi_s:.3f} for beta >= 5: "
        + (
            "bending below beta^2 towards beta = 10"
            if hi_s < 1.95
            else "close to beta^2 throughout"
        )
        + " (eps = beta/(2|c|) reaches "
        f"{10 / (2 * abs(large_lambda_law(1000.0, 10.0, D2, L2)[1])):.2f} there)"
    ]
    for name in LAW_VARIANTS:
        errs = [abs(r[name] / r["mu_minus_mu0"] - 1) for r in diff_rows]
        at10 = next(r for r in diff_rows if r["beta"] == 10.0)
        out.append(
            f"mu - mu0 at lam = 1000, {name}: {100 * errs[0]:.1f}% off at beta = 1, "
            f"{100 * (at10[name] / at10['mu_minus_mu0'] - 1):+.1f}% at beta = 10"
        )
    return out


def _law_ratios(rows):
    """lam -> ((mu - mu0) numerics/law at beta = 4: the ahat -> 0 law, the finite-ahat law)."""
    ratios = {}
    for lam in LARGE_LAMS:
        m = {x["beta"]: x for x in rows if x["lam"] == lam and x["status"] == "ok"}
        if 0.0 in m and 4.0 in m:
            num = m[4.0]["mu"] - m[0.0]["mu"]
            fin = (
                num / (m[4.0]["mu_law_finite_ahat"] - m[0.0]["mu_law_finite_ahat"])
                if m[0.0]["mu_law_finite_ahat"] is not None
                else float("nan")
            )
            ratios[lam] = (num / (m[4.0]["mu_law"] - m[0.0]["mu_law"]), fin)
    return ratios


def _ratio_findings(ratios):
    law0 = large_lambda_law(1000.0, 0.0, constant("D2"), constant("L2"))
    fin = [abs(v[1] - 1) for v in ratios.values() if not math.isnan(v[1])]
    return [
        "the finite-ahat law "
        + (
            "converges monotonically as lam grows (ahat falls)"
            if all(np.diff(fin) < 0)
            else "does not converge monotonically"
        )
        + f": |numerics/law - 1| at beta = 4 falls from {fin[0]:.3f} to {fin[-1]:.3f} "
        "over lam = 100 .. 1e4; for the ahat -> 0 law it is "
        + ", ".join(f"{abs(v[0] - 1):.3f}" for k, v in ratios.items() if k >= 100)
        if fin
        else "no finite-ahat comparison (no lam >= 100)",
        "(mu - mu0) numerics / law at beta = 4, by lam (ahat -> 0 law; finite-ahat "
        "law): "
        + ", ".join(f"{k:g}: {v[0]:.3f}; {v[1]:.3f}" for k, v in ratios.items())
        + f" (at lam = 1000: Lambda = lam/(6|c|^(5/2)) = "
        f"{1000 / (6 * abs(law0[1]) ** 2.5):.3f}, alpha-hat = alpha/|c|^(1/2) = "
        f"{0.6 / math.sqrt(abs(law0[1])):.3f}; mu - mu0 is a small difference of "
        "the drag and lift corrections, 13/448 of mu0 beta^2/c^2, so a few % in L2 "
        "moves it by tens of %)",
    ]


def _large_meta():
    return {
        "alpha": 0.6,
        "lams": list(LARGE_LAMS),
        "betas": list(LARGE_BETAS),
        "beta_line_at_lam_1000": list(LARGE_BETA_LINE),
        "tol": TOL_LARGE,
        "law": "lam^2 (L0 + L2 eps^2)/(48 |c|^(7/2)) = 1, mu = lam (D0 + D2 eps^2)/(8|c|^(1/2)), "
        "eps = beta/(2|c|), D0 = 2pi, L0 = 3pi/8",
        "variants": {
            k: {
                "D2": v[0],
                "L2": v[1],
                "combination": "eps^2" if v[2] else "beta^2/c^2",
                "finite_ahat_L2": v[3],
                "label": LAW_LABELS[k],
            }
            for k, v in LAW_VARIANTS.items()
        },
        "L2_ahat_coefficients": [
            constant("L2_ahat2_coefficient"),
            constant("L2_ahat4_coefficient"),
        ],
    }


def large_lambda(ctx) -> FigureData:
    """mu(lam) at alpha = 0.6 against the semi-analytic law, and mu - mu0 at lam = 1000."""
    rows = _large_rows(ctx)
    findings = _failures(rows, "large lam")
    for lam in (LARGE_LAMS[0], 1000.0, LARGE_LAMS[-1]):
        r = next(x for x in rows if x["lam"] == lam and x["beta"] == 4.0 and x["status"] == "ok")
        findings.append(
            f"lam={lam:g}, beta=4: numerics mu = {r['mu']:.5g}, semi-analytic law "
            f"{r['mu_law']:.5g} ({100 * (r['mu_law'] / r['mu'] - 1):+.2f}%)"
        )
    dmu, diff_rows = _dmu_rows(rows)
    findings += _dmu_findings(dmu, diff_rows)
    findings += _ratio_findings(_law_ratios(rows))
    tables = {"mu": rows, "mu_minus_mu0": diff_rows}
    return FigureData("large_lambda", tables, _large_meta(), findings)
