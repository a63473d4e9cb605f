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

__all__ = ["FigureData", "constant", "dry_width", "mu_beta", "mu_lambda"]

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
        "(docs/design.md section 3, claim 2); the paper's inset does not separate the two"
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
