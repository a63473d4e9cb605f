"""Large-lam limits from the full numerics: the smooth coefficients 2 pi, 3 pi/8 and the eps^2
coefficients D2, L2 (at small ahat and at finite ahat).

Every full solution at lam, with C = |c| (c < 0), defines its fixed-gap coefficients exactly
(module ``asymptotics.large_lambda``):

    D = 8 mu C^{1/2} / lam,   L = 48 C^{7/2} / lam^2,   Lambda = lam/(6 C^{5/2}),
    eps = beta/(2C),   ahat = alpha/C^{1/2}.

Smooth: D = D0 + Dlam2 Lambda^2 + O(Lambda^4), L likewise (Dlam2 = -441 pi/640,
Llam2 = -2283 pi/2048 derived); the fits subtract the derived Lambda^2 term and fit the rest,
so the extrapolation Lambda -> 0 is not blind. Patterned: D(eps) - D_smooth(Lambda) at the
same Lambda (a smooth solve at the lam' that gives that Lambda) is fitted as D2 eps^2 + D4 eps^4
at each lam, then D2(Lambda) = D2 + a Lambda^2 is extrapolated to Lambda -> 0.
"""

from __future__ import annotations

import functools
import math

from ...asymptotics import finite_ahat
from ..derived import constant
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_series
from ..solves import solution

SMOOTH_LAMS = (300.0, 1e3, 3e3, 1e4, 3e4, 1e5, 1e6)
PAPER_D2 = PAPER_L2 = 1.5 * math.pi


def coefficients(sol) -> dict:
    """Fixed-gap D, L, Lambda, eps, ahat of a full solution at large lam (c < 0)."""
    C = -sol.c
    lam = sol.params.lam
    return {
        "Lambda": lam / (6 * C**2.5),
        "D": 8 * sol.mu * C**0.5 / lam,
        "L": 48 * C**3.5 / lam**2,
        "eps": sol.params.beta / (2 * C),
        "ahat": sol.params.alpha / C**0.5,
        "C": C,
    }


def _lambda_series():
    D = [constant("D0"), 0.0, constant("Dlam2")]
    L = [constant("L0"), 0.0, constant("Llam2")]
    return D, L


@functools.cache
def _smooth_extrapolation(which: str) -> dict:
    D, L = _lambda_series()
    col, c2, exact = {"D": ("D", D[2], D[0]), "L": ("L", L[2], L[0])}[which]
    pts = [coefficients(solution(lam, 0.1, 0.0)) for lam in SMOOTH_LAMS]
    Lam = [p["Lambda"] for p in pts]
    y = [p[col] - c2 * p["Lambda"] ** 2 for p in pts]
    fit = fit_series(Lam, y, (0, 4, 6), x_label="Lambda", y_label=f"{col} - {col}lam2 Lambda^2")
    fit_less = fit_series(Lam[1:], y[1:], (0, 4, 6))  # without the largest Lambda
    blind = fit_series(Lam, [p[col] for p in pts], (0, 2, 4, 6), x_label="Lambda", y_label=col)
    err = max(solution(lam, 0.1, 0.0).error_estimate for lam in SMOOTH_LAMS)
    return {
        "fit": fit,
        "fit_less": fit_less,
        "blind": blind,
        "exact": exact,
        "c2": c2,
        "points": pts,
        "max_error_estimate": err,
    }


def _smooth_record(which: str, name: str, expr: str) -> CheckRecord:
    r = _smooth_extrapolation(which)
    fit, less = r["fit"], r["fit_less"]
    model = abs(fit.coef[0] - less.coef[0])
    tol = 3 * fit.stderr[0] + model + 10 * r["max_error_estimate"] * r["exact"]
    return CheckRecord(
        name=name,
        claim=f"the smooth fixed-gap {'drag' if which == 'D' else 'lift'} coefficient of the full "
        f"solutions tends to {expr} as Lambda -> 0",
        expected=expr,
        expected_value=r["exact"],
        measured=fit.coef[0],
        tolerance=tol,
        why=(
            f"3 standard errors of the intercept ({fit.stderr[0]:.1e}) + change when the largest "
            f"Lambda is dropped ({model:.1e}) + 10x the solves' error estimate "
            f"({r['max_error_estimate']:.1e} relative)"
        ),
        passed=abs(fit.coef[0] - r["exact"]) <= tol,
        evidence={
            "fit_minus_derived_Lambda2": fit.to_dict(),
            "derived_Lambda2": r["c2"],
            "blind_fit_0_2_4_6": r["blind"].to_dict(),
            "points": r["points"],
            "lams": list(SMOOTH_LAMS),
        },
    )


@check("smooth_D0", "quick")
def smooth_d0() -> CheckRecord:
    """D0 = 2 pi from smooth full solutions extrapolated to Lambda -> 0."""
    return _smooth_record("D", "smooth_D0", "2 pi")


@check("smooth_L0", "quick")
def smooth_l0() -> CheckRecord:
    """L0 = 3 pi/8 from smooth full solutions extrapolated to Lambda -> 0."""
    return _smooth_record("L", "smooth_L0", "3 pi/8")


# --------------------------------------------------------------------------- eps^2 coefficients
EPS_LAMS = (1e4, 1e5, 1e6)
EPS_VALUES = (0.015, 0.03, 0.06, 0.12)


@functools.cache
def _smooth_at_lambda(Lam: float):
    """The smooth full solution whose Lambda = lam/(6 C^{5/2}) equals ``Lam`` (secant in log lam)."""
    from scipy.optimize import brentq

    def g(u):
        return math.log(coefficients(solution(math.exp(u), 0.1, 0.0))["Lambda"] / Lam)

    # Lambda ~ 2.35 lam^(-3/7): bracket the root around that estimate
    u0 = math.log((Lam / 2.35) ** (-7.0 / 3.0))
    u = brentq(g, u0 - 0.5, u0 + 0.5, xtol=1e-13, rtol=1e-14)
    return solution(math.exp(u), 0.1, 0.0)


def _excess(sol) -> dict:
    q = coefficients(sol)
    s = coefficients(_smooth_at_lambda(q["Lambda"]))
    return {
        **q,
        "dD": q["D"] - s["D"],
        "dL": q["L"] - s["L"],
        "smooth_lam": _smooth_at_lambda(q["Lambda"]).params.lam,
        "error_estimate": sol.error_estimate,
        "nodes": sol.nodes,
    }


@functools.cache
def eps2_extraction(ahat: float, symmetric: bool) -> dict:
    """D2, L2 at ``ahat`` from the full numerics, extrapolated in eps and Lambda.

    symmetric=True solves +eps and -eps and fits D1 eps + D2 eps^2 + D3 eps^3 + D4 eps^4
    (the odd part is not small at finite ahat)."""
    per_lam = []
    for lam in EPS_LAMS:
        C0 = -solution(lam, 0.1, 0.0).c
        rows = []
        for e in EPS_VALUES:
            rows.append(_excess(solution(lam, ahat * C0**0.5, 2 * C0 * e)))
            if symmetric:
                rows.append(_excess(solution(lam, ahat * C0**0.5, -2 * C0 * e)))
        eps = [r["eps"] for r in rows]
        # with both signs the odd terms (D1 eps, D3 eps^3) are fitted, not averaged away: the
        # load balance makes |eps| differ between +beta and -beta at O(eps^2 L1)
        powers = (1, 2, 3, 4, 5, 6) if symmetric else (2, 4, 6)
        fD = fit_series(eps, [r["dD"] for r in rows], powers, x_label="eps", y_label="D - D_smooth")
        fL = fit_series(eps, [r["dL"] for r in rows], powers, x_label="eps", y_label="L - L_smooth")
        i2 = powers.index(2)
        # eps-truncation error: the change when the largest |eps| and the top power are dropped
        emax = max(abs(e) for e in eps)
        keep = [i for i, e in enumerate(eps) if abs(e) < 0.75 * emax]
        low = powers[:-2] if symmetric else powers[:-1]
        gD = fit_series([eps[i] for i in keep], [rows[i]["dD"] for i in keep], low)
        gL = fit_series([eps[i] for i in keep], [rows[i]["dL"] for i in keep], low)
        per_lam.append(
            {
                "lam": lam,
                "Lambda": rows[0]["Lambda"],
                "D2": fD.coef[i2],
                "L2": fL.coef[i2],
                "D2_eps_err": abs(fD.coef[i2] - gD.coef[i2]),
                "L2_eps_err": abs(fL.coef[i2] - gL.coef[i2]),
                "D_fit": fD.to_dict(),
                "L_fit": fL.to_dict(),
                "rows": rows,
            }
        )
    Lam = [r["Lambda"] for r in per_lam]
    out = {"per_lam": per_lam}
    for key in ("D2", "L2"):
        f = fit_series(Lam, [r[key] for r in per_lam], (0, 2), x_label="Lambda", y_label=key)
        # extrapolation error: the two-point extrapolation from the two smallest Lambda
        f2 = fit_series(Lam[1:], [r[key] for r in per_lam][1:], (0, 2))
        out[key] = f.coef[0]
        out[key + "_fit"] = f
        out[key + "_err"] = (
            abs(f.coef[0] - f2.coef[0])
            + abs(f.coef[0] - per_lam[-1][key]) / 3
            + max(r[key + "_eps_err"] for r in per_lam)
        )
    return out


def _fixed_alpha_drift(which: str, ahat: float) -> float:
    """The eps^2 term that fixed alpha adds to the fixed-ahat coefficient.

    At fixed load C = C0 (1 + (2/7)(L1/L0) eps + ...), so the solution's own ahat = alpha/C^{1/2}
    moves by -ahat (1/7)(L1/L0) eps and X1(ahat) eps contributes -(ahat/7)(L1/L0) X1'(ahat) eps^2
    (X = D or L). Exponentially small as ahat -> 0; X1' by central differences of the closed form.
    """
    x1 = finite_ahat.drag_eps1 if which == "D" else finite_ahat.lift_eps1
    h = 1e-4 * ahat
    d1 = (x1(ahat + h) - x1(ahat - h)) / (2 * h)
    return -(ahat / 7) * (finite_ahat.lift_eps1(ahat) / (3 * math.pi / 8)) * d1


def _eps2_record(name: str, which: str, ahat: float, symmetric: bool) -> CheckRecord:
    r = eps2_extraction(ahat, symmetric)
    if which == "D":
        table, acc = finite_ahat.drag_eps2(ahat), 0.0
        expr = f"D2(ahat={ahat:g}) + fixed-alpha drift (closed forms; 11 pi/8 at ahat->0)"
    else:
        table, acc = finite_ahat.lift_eps2(ahat)
        expr = f"L2(ahat={ahat:g}) + fixed-alpha drift (finite-ahat table; 3 pi/2 at ahat->0)"
    drift = _fixed_alpha_drift(which, ahat)
    expected = table + drift
    meas = r[which + "2"]
    tol = 3 * r[which + "2_err"] + acc
    paper = PAPER_D2 if which == "D" else PAPER_L2
    coef = "drag" if which == "D" else "lift"
    other = "L" if which == "D" else "D"  # the other coefficient's fits stay in its own record
    return CheckRecord(
        name=name,
        claim=(
            f"the eps^2 {coef} coefficient extracted from full solutions at ahat = {ahat:g} "
            f"(large lam, fixed alpha) is the derived {which}2(ahat); the paper fitted 3 pi/2"
        ),
        expected=expr,
        expected_value=expected,
        measured=meas,
        tolerance=tol,
        why=(
            f"3x the extrapolation error (change with the largest Lambda dropped + a third of the "
            f"last Lambda step + change with the largest eps and top power dropped: "
            f"{r[which + '2_err']:.1e}) + the table's accuracy {acc:.1e}"
        ),
        passed=abs(meas - expected) <= tol,
        evidence={
            "paper_value": paper,
            "distance_to_paper_value": abs(meas - paper),
            "table_value": table,
            "fixed_alpha_drift": drift,
            "lambda_fit": r[which + "2_fit"].to_dict(),
            "per_lam": [
                {
                    k: v
                    for k, v in p.items()
                    if k not in ("rows", f"{other}2", f"{other}2_eps_err", f"{other}_fit")
                }
                for p in r["per_lam"]
            ],
            "eps": list(EPS_VALUES),
            "both_signs_of_eps": symmetric,
        },
    )


@check("eps1_finite_ahat", "full")
def eps1_finite_ahat() -> CheckRecord:
    """D1, L1 at ahat = 0.3 fitted from the full numerics against the closed forms."""
    ahat = 0.3
    r = eps2_extraction(ahat, True)
    last = r["per_lam"][-1]
    d1, l1 = last["D_fit"]["coef"][0], last["L_fit"]["coef"][0]
    ed, el = finite_ahat.drag_eps1(ahat), finite_ahat.lift_eps1(ahat)
    dev = max(abs(d1 / ed - 1), abs(l1 / el - 1))
    prev = r["per_lam"][-2]
    trend = max(
        abs(d1 - prev["D_fit"]["coef"][0]) / abs(ed), abs(l1 - prev["L_fit"]["coef"][0]) / abs(el)
    )
    return CheckRecord(
        name="eps1_finite_ahat",
        claim="the O(eps) drag and lift coefficients of the full numerics at ahat = 0.3 are the "
        "closed forms D1(ahat), L1(ahat) (nonzero: odd powers of beta exist at finite alpha)",
        expected=f"D1 = {ed:.6g}, L1 = {el:.6g} (relative deviation 0)",
        expected_value=0.0,
        measured=dev,
        tolerance=trend,
        why=(
            f"change of the fitted D1, L1 between lam = {EPS_LAMS[-2]:g} and {EPS_LAMS[-1]:g} "
            f"(relative, {trend:.1e}): the O(Lambda^2) error still in the last one is smaller"
        ),
        passed=dev <= trend,
        evidence={
            "D1_measured": d1,
            "L1_measured": l1,
            "D1_closed": ed,
            "L1_closed": el,
            "per_lam": [
                {
                    "lam": p["lam"],
                    "Lambda": p["Lambda"],
                    "D1": p["D_fit"]["coef"][0],
                    "L1": p["L_fit"]["coef"][0],
                }
                for p in r["per_lam"]
            ],
        },
    )


@check("eps2_D2_small_ahat", "quick")
def eps2_d2_small_ahat() -> CheckRecord:
    """D2 at ahat = 0.05 from the full numerics against 11 pi/8 (and the paper's 3 pi/2)."""
    return _eps2_record("eps2_D2_small_ahat", "D", 0.05, symmetric=False)


@check("eps2_L2_small_ahat", "quick")
def eps2_l2_small_ahat() -> CheckRecord:
    """L2 at ahat = 0.05 from the full numerics against the finite-ahat L2 (-> 3 pi/2)."""
    return _eps2_record("eps2_L2_small_ahat", "L", 0.05, symmetric=False)


@check("eps2_D2_finite_ahat", "full")
def eps2_d2_finite_ahat() -> CheckRecord:
    """D2 at ahat = 0.3 (fit over +-eps) against the closed-form D2(ahat) + fixed-alpha drift."""
    return _eps2_record("eps2_D2_finite_ahat", "D", 0.3, symmetric=True)


@check("eps2_L2_finite_ahat", "full")
def eps2_l2_finite_ahat() -> CheckRecord:
    """L2 at ahat = 0.3 (fit over +-eps) against the finite-ahat L2(ahat) + fixed-alpha drift."""
    return _eps2_record("eps2_L2_finite_ahat", "L", 0.3, symmetric=True)
