"""The data behind the paper's friction figures (sweeps) and the shared record and helpers.

Every function returns a :class:`FigureData`: tables (name -> list of row dicts, written as
CSV), metadata (parameters, laws with their prefactors, written as JSON) and findings (one
line each: what agrees with the paper and what differs, with the numbers of this run).
The sweeps go through :func:`softlube.sweep` with a store, so a rerun reuses them.

Variables are the toolkit's: x in ell, h and c in ell^2/(2R), p in 3L/(4 ell), mu = mu 2R/ell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...numerics import Params, dry_contact
from ...numerics.sweeps.sweep import sweep
from ..checks.friction import friction_curve

__all__ = ["FigureData", "constant", "large_lambda_law"]

TOL = 1e-6  # plots: 1e-6 relative is far below line width
TOL_LARGE = 1e-10  # mu - mu0 at lam = 1000 is ~1e-4 of mu: needs tol << 1e-4


@dataclass(frozen=True)
class FigureData:
    name: str
    tables: dict
    meta: dict
    findings: list = field(default_factory=list)


def _ok(records):
    return [r for r in records if r["status"] == "ok"]


def _mu_rows(res):
    rows = []
    for r in res.records:
        row = dict(r["params"], status=r["status"])
        if r["status"] == "ok":
            row.update(
                mu=r["result"]["mu"],
                c=r["result"]["c"],
                h_star=r["result"]["h_star"],
                error_estimate=r["result"]["error_estimate"],
            )
        else:
            row.update(error=r["error"]["message"])
        rows.append(row)
    return rows


def _failures(rows, what):
    bad = [r for r in rows if r["status"] != "ok"]
    if not bad:
        return []
    pts = ", ".join(f"(lam={r['lam']:g}, beta={r['beta']:g})" for r in bad[:5])
    return [f"{what}: {len(bad)} point(s) did not converge and are left out: {pts}"]


def _slope(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


# --- friction against speed ------------------------------------------------------------------
MU_LAMS = tuple(float(v) for v in np.geomspace(0.05, 1000.0, 10))
MU_ALPHAS = (0.05, 0.1, 0.2, 0.4)
MU_BETAS = (0.0, 0.2, 0.5, 0.8, 2.0, 5.0)


def constant(name: str) -> float:
    """An exact asymptotic constant by name, from the disk-cached table (derived by SymPy on
    the first call only: see ``softlube constants``)."""
    from ...asymptotics import constants_table

    return float(constants_table()[name]["value"])


def _smooth_laws():
    return (
        constant("small_lam_mu_prefactor"),
        constant("mu_large_lam_prefactor"),
        constant("mu_large_lam_exponent"),
    )


def mu_lambda(ctx) -> FigureData:
    grid_a = [Params(lam, a, 0.2) for a in MU_ALPHAS for lam in MU_LAMS]
    grid_b = [Params(lam, 0.1, b) for b in MU_BETAS for lam in MU_LAMS]
    res = sweep(
        list(dict.fromkeys(grid_a + grid_b)),
        store=ctx.get("store"),
        tol=TOL,
        workers=ctx.get("workers"),
        progress=ctx.get("progress"),
    )
    rows = _mu_rows(res)
    k_small, k_big, e_big = _smooth_laws()
    smooth = {r["lam"]: r["mu"] for r in rows if r["status"] == "ok" and r["beta"] == 0.0}
    lo = min(smooth)
    hi = max(smooth)
    findings = _failures(rows, "mu(lam)")
    findings.append(
        f"smooth, small lam: mu/lam^(1/2) = {smooth[lo] / math.sqrt(lo):.4g} at "
        f"lam = {lo:g} against the derived limit k' = {k_small:.4g} "
        f"({100 * (smooth[lo] / math.sqrt(lo) / k_small - 1):+.1f}%; the paper "
        "states the lam^(1/2) scaling without a prefactor)"
    )
    findings.append(
        f"smooth, large lam: mu/({k_big:.4g} lam^(5/7)) = "
        f"{smooth[hi] / (k_big * hi**e_big):.4f} at lam = {hi:g}"
    )
    spreads = []
    for lam in MU_LAMS:
        v = [r["mu"] for r in rows if r["status"] == "ok" and r["beta"] == 0.2 and r["lam"] == lam]
        if len(v) > 1:
            spreads.append((lam, 100 * (max(v) / min(v) - 1)))
    if spreads:
        findings.append(
            f"alpha-dependence at beta = 0.2 (max/min of mu over alpha = {MU_ALPHAS} "
            "- 1): "
            + ", ".join(f"{p:.1f}% at lam = {lam:.3g}" for lam, p in spreads[:4])
            + f", below {max(p for _, p in spreads[4:]):.2f}% for lam >= "
            f"{spreads[4][0]:.3g}; the paper calls it weak for alpha << 1"
        )
    big_b = {r["lam"]: r["mu"] for r in rows if r["status"] == "ok" and r["beta"] == 5.0}
    below = [lam for lam in big_b if lam in smooth and big_b[lam] < smooth[lam]]
    findings.append(
        f"beta = 5 falls below the smooth curve at lam <= {max(below):.3g}"
        if below
        else "beta = 5 stays above the smooth curve on this grid (the paper: it drops "
        "below at small lam)"
    )
    meta = {
        "lams": list(MU_LAMS),
        "alphas_at_beta_0.2": list(MU_ALPHAS),
        "betas_at_alpha_0.1": list(MU_BETAS),
        "tol": TOL,
        "small_lam_law": {"form": "mu = k' lam^(1/2)", "k'": k_small},
        "large_lam_law": {"form": "mu = K lam^(5/7)", "K": k_big, "exponent": e_big},
    }
    return FigureData("mu_lambda", {"mu": rows}, meta, findings)


# --- friction against amplitude ------------------------------------------------------------
BETA_LAMS = (0.05, 0.2, 0.5, 2.0)
BETA_GRID = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0)
BETA_SMALL = (0.01, 0.02, 0.05, 0.1)


def _peak(bs, mus):
    """beta and mu at the maximum, refined by a parabola through the top three points."""
    i = int(np.argmax(mus))
    if 0 < i < len(bs) - 1:
        A = np.polyfit(bs[i - 1 : i + 2], mus[i - 1 : i + 2], 2)
        if A[0] < 0:
            b = -A[1] / (2 * A[0])
            return float(b), float(np.polyval(A, b))
    return float(bs[i]), float(mus[i])


def mu_beta(ctx) -> FigureData:
    small = BETA_SMALL + tuple(-b for b in BETA_SMALL)
    pts = [Params(lam, 0.1, b) for b in BETA_GRID + small for lam in BETA_LAMS]
    res = sweep(
        pts,
        store=ctx.get("store"),
        tol=TOL,
        workers=ctx.get("workers"),
        progress=ctx.get("progress"),
    )  # lines along lam: 2 -> 0.05 per beta
    rows = _mu_rows(res)
    findings = _failures(rows, "mu(beta)")
    crit, small_fit, parts = {}, {}, []
    for lam in BETA_LAMS:
        mu = {r["beta"]: r["mu"] for r in rows if r["lam"] == lam and r["status"] == "ok"}
        mu0 = mu[0.0]
        h0 = next(r["h_star"] for r in rows if r["lam"] == lam and r["beta"] == 0.0)
        bs = np.array([b for b in BETA_GRID if b in mu])
        ms = np.array([mu[b] for b in bs])
        fc = friction_curve(lam)  # the claims' numbers: Newton on the exact d mu/d beta
        crit[lam] = (fc["beta_critical"], fc["mu_max"]) if "beta_critical" in fc else _peak(bs, ms)
        sb = [b for b in BETA_SMALL if b in mu and -b in mu]
        even = [(mu[b] + mu[-b]) / 2 - mu0 for b in sb]
        odd = [(mu[b] - mu[-b]) / 2 for b in sb]
        for b, e, o in zip(sb, even, odd, strict=True):
            parts.append({"lam": lam, "beta": b, "even": e, "odd": o, "mu_minus_mu0": mu[b] - mu0})
        slope = _slope(sb, even)
        small_fit[lam] = {
            "prefactor_from_smallest_beta": even[0] / sb[0] ** 2,
            "loglog_slope_even": slope,
            "odd_over_even_at_smallest": odd[0] / even[0],
            "mu0": mu0,
        }
        below = bs[(ms < mu0) & (bs > 0)]
        findings.append(
            f"lam={lam:g}: critical beta = {crit[lam][0]:.3g} (mu = {crit[lam][1]:.4g}, "
            f"{100 * (crit[lam][1] / mu0 - 1):.0f}% above mu0 = {mu0:.4g}); "
            + (
                f"mu < mu0 from beta = {below.min():g}"
                if below.size
                else f"mu stays above mu0 up to beta = {bs.max():g}"
            )
            + f"; small beta (0.01..0.1 against h0* = {h0:.3g}; the law needs beta << h0*): "
            f"even part of mu - mu0 has log-log slope {slope:.3f} (beta^2: 2), "
            f"odd part / even part at beta = {sb[0]:g}: {odd[0] / even[0]:+.2f}"
        )
    cb = [crit[lam][0] for lam in BETA_LAMS]
    peaks = [crit[lam][1] / small_fit[lam]["mu0"] - 1 for lam in BETA_LAMS]
    findings.append(
        "critical beta against lam: "
        + ", ".join(f"{c:.3g}" for c in cb)
        + (" (rises with lam" if all(np.diff(cb) > 0) else " (not monotone in lam")
        + (
            "; relative peak height falls"
            if all(np.diff(peaks) < 0)
            else "; relative peak height does not fall monotonically"
        )
        + "; the paper: the critical beta rises slightly while the peak falls)"
    )
    findings.append(
        "the odd part (mu(beta) - mu(-beta))/2 is not zero at alpha = 0.1: it is "
        "linear in beta and, at lam = 0.05, as large as the beta^2 part for "
        "beta ~ 0.01 (so the raw mu - mu0 is not ~ beta^2 there); the symmetry "
        "(beta, phase) -> (-beta, phase + pi) only makes it vanish as alpha -> 0 "
        "(DESIGN.md claim 2); the paper's inset does not separate the two"
    )
    meta = {
        "lams": list(BETA_LAMS),
        "betas": list(BETA_GRID),
        "small_betas": list(BETA_SMALL),
        "alpha": 0.1,
        "tol": TOL,
        "critical_beta": {str(k): v for k, v in crit.items()},
        "small_beta": {str(k): v for k, v in small_fit.items()},
        "small_beta_law": "even part (mu(beta) + mu(-beta))/2 - mu0 = k beta^2, k from the "
        "smallest beta (the exponent is the check; the paper gives no "
        "prefactor)",
    }
    return FigureData("mu_beta", {"mu": rows, "small_beta": parts}, meta, findings)


# --- large lam --------------------------------------------------------------------------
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


def large_lambda(ctx) -> FigureData:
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
    findings = _failures(rows, "large lam")
    for lam in (LARGE_LAMS[0], 1000.0, LARGE_LAMS[-1]):
        r = next(x for x in rows if x["lam"] == lam and x["beta"] == 4.0 and x["status"] == "ok")
        findings.append(
            f"lam={lam:g}, beta=4: numerics mu = {r['mu']:.5g}, semi-analytic law "
            f"{r['mu_law']:.5g} ({100 * (r['mu_law'] / r['mu'] - 1):+.2f}%)"
        )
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
    bb = np.array([b for b, _ in dmu])
    dd = np.array([d for _, d in dmu])
    lo_s, hi_s = _slope(bb[bb <= 3], dd[bb <= 3]), _slope(bb[bb >= 5], dd[bb >= 5])
    findings.append(
        f"numerics at lam = 1000: log-log slope of mu - mu0 against beta {lo_s:.3f} "
        f"for beta <= 3 and {hi_s:.3f} for beta >= 5: "
        + (
            "bending below beta^2 towards beta = 10"
            if hi_s < 1.95
            else "close to beta^2 throughout"
        )
        + " (eps = beta/(2|c|) reaches "
        f"{10 / (2 * abs(large_lambda_law(1000.0, 10.0, D2, L2)[1])):.2f} there)"
    )
    for name in LAW_VARIANTS:
        errs = [abs(r[name] / r["mu_minus_mu0"] - 1) for r in diff_rows]
        at10 = next(r for r in diff_rows if r["beta"] == 10.0)
        findings.append(
            f"mu - mu0 at lam = 1000, {name}: {100 * errs[0]:.1f}% off at beta = 1, "
            f"{100 * (at10[name] / at10['mu_minus_mu0'] - 1):+.1f}% at beta = 10"
        )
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
    law0 = large_lambda_law(1000.0, 0.0, D2, L2)
    fin = [abs(v[1] - 1) for v in ratios.values() if not math.isnan(v[1])]
    findings.append(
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
        else "no finite-ahat comparison (no lam >= 100)"
    )
    findings.append(
        "(mu - mu0) numerics / law at beta = 4, by lam (ahat -> 0 law; finite-ahat "
        "law): "
        + ", ".join(f"{k:g}: {v[0]:.3f}; {v[1]:.3f}" for k, v in ratios.items())
        + f" (at lam = 1000: Lambda = lam/(6|c|^(5/2)) = "
        f"{1000 / (6 * abs(law0[1]) ** 2.5):.3f}, alpha-hat = alpha/|c|^(1/2) = "
        f"{0.6 / math.sqrt(abs(law0[1])):.3f}; mu - mu0 is a small difference of "
        "the drag and lift corrections, 13/448 of mu0 beta^2/c^2, so a few % in L2 "
        "moves it by tens of %)"
    )
    meta = {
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
    return FigureData("large_lambda", {"mu": rows, "mu_minus_mu0": diff_rows}, meta, findings)


# --- dry contact ---------------------------------------------------------------------------
DRY_BETAS = tuple(float(v) for v in np.geomspace(0.5, 1000.0, 34))


def dry_width(ctx) -> FigureData:
    pref = constant("dry_total_width_prefactor")
    rows = []
    for b in DRY_BETAS:
        d = dry_contact(0.1, b)
        rows.append(
            dict(
                beta=b,
                alpha=0.1,
                n_patches=d.n_patches,
                mean_patch_width=d.mean_patch_width,
                n_l_f=d.total_contact_width,
                law=pref * b**-0.25,
            )
        )
    big = [r for r in rows if r["beta"] >= 50]
    slope = _slope([r["beta"] for r in big], [r["n_l_f"] for r in big])
    ratio = rows[-1]["n_l_f"] / rows[-1]["law"]
    findings = [
        f"n l_f against beta at alpha = 0.1: log-log slope {slope:.3f} for beta >= 50 "
        f"(law: -1/4); n l_f / (sqrt(8/3) beta^(-1/4)) = {ratio:.4f} at beta = "
        f"{rows[-1]['beta']:g}",
        "differs from the paper's appendix, which prints n l_f ~ beta^(+1/4): its own "
        "n ~ beta^(1/8)/alpha and l_f ~ alpha beta^(-3/8) multiply to beta^(-1/4), the "
        "exponent its friction law uses (a sign slip)",
    ]
    meta = {"alpha": 0.1, "law": "n l_f = sqrt(8/3) beta^(-1/4)", "prefactor": pref}
    return FigureData("dry_width", {"dry": rows}, meta, findings)
