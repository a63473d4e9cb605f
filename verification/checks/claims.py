"""The paper's claims (docs/design.md section 3) and the errata found so far, one record each.

Each record states the paper's claim, a verdict (confirmed / refuted / refined / not reached)
and the numbers behind it, taken from the measuring checks (each is run once per process and
cached here). ``passed`` means the verdict is backed by passing measurements; a claim the
numerics cannot reach says so in ``why`` and is marked ``not reached``.
"""

from __future__ import annotations

import functools
import math

from ..records import CheckRecord
from ..registry import check, checks_of


@functools.cache
def _rec(name: str) -> CheckRecord:
    from ..registry import run_one

    return run_one(name, checks_of("full")[name])


def _cite(*names: str) -> dict:
    out = {}
    for n in names:
        r = _rec(n)
        out[n] = {
            "passed": r.passed,
            "expected": r.expected,
            "expected_value": r.expected_value,
            "measured": r.measured,
            "tolerance": r.tolerance,
        }
    return out


def _all(*names: str) -> bool:
    return all(_rec(n).passed for n in names)


@check("claim1_alpha_independence", "full")
def claim1() -> CheckRecord:
    """Paper claim 1: mu depends only weakly on alpha for alpha << 1."""
    names = (
        "alpha_independence_two_scale",
        "alpha_limit_homogenised",
        "alpha_dependence_small_lam",
    )
    ts, hl, sl = (_rec(n) for n in names)
    scenes = sl.evidence.get("scenes", {})
    changes = {k: round(float(v["relative_change_last_halving"]), 4) for k, v in scenes.items()}
    mus = {k: [round(m, 4) for m in v["mu"]] for k, v in scenes.items()}
    onset = {k: round(v, 4) for k, v in hl.evidence.get("onset_alpha", {}).items()}
    last = {
        f"lam={r['lam']:g},beta={r['beta']:g}": round(float(r["relative_deviation"][-1]), 4)
        for r in hl.evidence.get("scenes", [])
    }
    a_min = min(hl.evidence["scenes"][0]["alphas"]) if hl.evidence.get("scenes") else math.nan
    weak_everywhere = sl.passed and max(changes.values(), default=1.0) < 0.05
    return CheckRecord(
        name="claim1_alpha_independence",
        claim="mu depends only weakly on alpha for alpha << 1",
        expected="mu(alpha) -> an alpha-independent limit (the homogenised mu) as alpha -> 0",
        expected_value=None,
        measured=max(changes.values(), default=math.nan),
        tolerance=None,
        verdict="confirmed" if weak_everywhere and ts.passed and hl.passed else "refined",
        why=(
            f"mu(alpha) tends to the two-scale (homogenised) mu at every lam tested: at lam = 1e6 "
            f"like ahat^{ts.measured:.2f} (alpha_independence_two_scale), and against "
            f"solve(model='homogenised') like alpha^{hl.measured:.2f} inside its regime "
            f"(alpha_limit_homogenised; deviation at alpha = {a_min:g}: {last}). 'alpha << 1' is not "
            f"enough: the regime starts at alpha ~ {onset} (the homogenised estimate reaches 1), "
            "shrinking with lam, so at small lam mu still depends on alpha in the reachable range: "
            f"at beta = 1, alpha = 0.4 .. 0.025, mu = {mus}, relative change over the last halving "
            f"{changes}. Refined: weak alpha-dependence needs alpha below a lam-dependent onset"
        ),
        passed=ts.passed and hl.passed and sl.passed,
        evidence=_cite(*names),
    )


@check("claim2_even_in_beta", "full")
def claim2() -> CheckRecord:
    """Paper claim 2: small beta, mu - mu0 ~ beta^2 (no odd powers)."""
    names = (
        "parity_exact",
        "parity_even_slope",
        "parity_odd_part",
        "parity_odd_rate",
        "eps1_finite_ahat",
    )
    ev = _rec("parity_even_slope").evidence
    odd = ev.get("odd", [None])[0]
    return CheckRecord(
        name="claim2_even_in_beta",
        claim="small beta: mu - mu0 is proportional to beta^2, no odd powers",
        expected="odd part 0",
        expected_value=None,
        measured=_rec("parity_even_slope").measured,
        tolerance=None,
        verdict="refined",
        why=(
            "refined: the even part has slope 2 (parity_even_slope), but at finite alpha the odd "
            f"part is not zero (lam = 2, alpha = 0.3, beta = 0.025: odd part {odd:.3g}; D1, L1 of "
            "the full numerics match the closed forms, eps1_finite_ahat); it is exponentially small "
            "~ poly(k) e^{-k}, k = pi/ahat, matching the closed form (parity_odd_part, parity_odd_rate). "
            "Exact: (beta, phase) -> (-beta, phase + pi) (parity_exact)"
        ),
        passed=_all(*names),
        evidence=_cite(*names),
    )


@check("claim3_small_lam_and_nonmonotonic", "full")
def claim3() -> CheckRecord:
    """Paper claim 3: mu ~ lam^(1/2) (smooth, small lam); mu(beta) peaks then falls; mu ~ lam^(1/2) beta^(-1/4)."""
    names = (
        "small_lam_exponent",
        "small_lam_mu_prefactor",
        "nonmonotonic_friction",
        "small_lam_large_beta_law",
    )
    nm = _rec("nonmonotonic_friction").evidence
    return CheckRecord(
        name="claim3_small_lam_and_nonmonotonic",
        claim="smooth: mu ~ lam^(1/2) at small lam; mu rises with beta, peaks at beta_c(lam), falls "
        "below the smooth value; mu ~ lam^(1/2) beta^(-1/4) for lam << 1, beta >> 1",
        expected="exponents 1/2 and -1/4; a peak",
        expected_value=None,
        measured=_rec("small_lam_large_beta_law").measured,
        tolerance=None,
        verdict="confirmed" if _all(*names) else "refined",
        why=(
            f"mu ~ lam^(1/2) with prefactor {_rec('small_lam_mu_prefactor').measured:.4f} "
            f"(derived 0.92604); critical beta by lam: {nm.get('beta_critical')}; back to the "
            f"smooth value at {nm.get('beta_smooth_again')}; beta exponent at lam = 1e-3: "
            f"{_rec('small_lam_large_beta_law').measured:.3f} (its prefactor is not derived)"
        ),
        passed=_all(*names),
        evidence=_cite(*names),
    )


@check("claim4_large_lam_law", "full")
def claim4() -> CheckRecord:
    """Paper claim 4: the large-lam semi-analytic law matches numerics; mu - mu0 ~ beta^2 up to beta ~ 10."""
    names = (
        "large_lam_semi_analytic",
        "large_lam_beta2_correction",
        "large_lam_c_law",
        "large_lam_mu_law",
        "smooth_D0",
        "smooth_L0",
    )
    ev = _rec("large_lam_semi_analytic").evidence
    return CheckRecord(
        name="claim4_large_lam_law",
        claim="(lam^2/48)|c|^(-7/2)(L0 + beta^2 L2/c^2) = 1, mu = lam (D0 + D2 beta^2/c^2)/(8|c|^(1/2)) "
        "matches numerics; mu - mu0 ~ beta^2 up to beta ~ 10 at lam = 1000, alpha = 0.6",
        expected="the law as printed",
        expected_value=None,
        measured=ev.get("beta2_deviation_at_max"),
        tolerance=None,
        verdict="refined",
        why=(
            "refined: the 1/48, 1/8, D0 = 2 pi, L0 = 3 pi/8 hold (smooth_D0, smooth_L0, "
            "large_lam_*_law); with eps^2 = beta^2/(4c^2) and D2 = 11 pi/8 the beta^2 term matches "
            "(large_lam_beta2_correction: k = 13/448 at ahat -> 0), the printed form does not "
            f"(at lam = 1000, beta = 1 its mu - mu0 is off by {ev.get('rel_error_paper_law', math.nan):.0%}); "
            f"mu - mu0 / beta^2 at beta = 10 differs from its beta = 1 value by "
            f"{ev.get('beta2_deviation_at_max', math.nan):.1%} (local slopes "
            f"{[round(float(s), 3) for s in ev.get('local_slopes', [])]})"
        ),
        passed=_all(*names),
        evidence=_cite(*names),
    )


@check("claim5_dry_scalings", "full")
def claim5() -> CheckRecord:
    """Paper claim 5: the dry scalings c ~ beta^(1/4), l_f ~ alpha beta^(-3/8), n ~ beta^(1/8)/alpha; figures."""
    names = ("dry_scalings", "dry_n_alpha")
    return CheckRecord(
        name="claim5_dry_scalings",
        claim="dry, beta >> 1: c ~ beta^(1/4), l_f ~ alpha beta^(-3/8), n ~ alpha^(-1) beta^(1/8) "
        "(and the figure-level results)",
        expected="the exponents",
        expected_value=None,
        measured=_rec("dry_scalings").measured,
        tolerance=None,
        verdict="refined",
        why=(
            "refined: the exponents and prefactors hold with c read as the tip penetration "
            "c + beta/2 (c itself is -beta/2 + O(beta^(1/4))); n l_f ~ beta^(-1/4), not +1/4. The "
            "figure-level results (profiles, mu(lam), cumulative drag/lift) are not reached here: "
            "they are the figures issue's; mu(beta) is in nonmonotonic_friction"
        ),
        passed=_all(*names),
        evidence=_cite(*names),
    )


@check("erratum_D2", "full")
def erratum_d2() -> CheckRecord:
    """Erratum: the paper's fitted D2 = 3 pi/2; the full numerics give 11 pi/8."""
    r = _rec("eps2_D2_small_ahat")
    dist = r.evidence.get("distance_to_paper_value", math.nan)
    return CheckRecord(
        name="erratum_D2",
        claim="paper: D2 = 3 pi/2 (fitted)",
        expected="11 pi/8 (derived)",
        expected_value=r.expected_value,
        measured=r.measured,
        tolerance=r.tolerance,
        verdict="refuted",
        why=(
            f"refuted: the full numerics give D2 = {r.measured:.5f} at ahat = 0.05 (11 pi/8 = "
            f"{11 * math.pi / 8:.5f}); 3 pi/2 is {dist:.3f} away, {dist / r.tolerance:.0f}x the "
            "tolerance. L2 = 3 pi/2 holds (eps2_L2_small_ahat)"
        ),
        passed=r.passed and dist > 10 * r.tolerance and _rec("eps2_L2_small_ahat").passed,
        evidence=_cite("eps2_D2_small_ahat", "eps2_L2_small_ahat"),
    )


@check("erratum_quarter", "full")
def erratum_quarter() -> CheckRecord:
    """Erratum: the paper writes beta^2/c^2 where eps^2 = beta^2/(4 c^2) belongs."""
    r = _rec("large_lam_beta2_correction")
    D0, L0, X2 = 2 * math.pi, 3 * math.pi / 8, 1.5 * math.pi
    printed = X2 / D0 - X2 / (7 * L0)  # k with beta^2/c^2 and D2 = L2 = 3 pi/2
    return CheckRecord(
        name="erratum_quarter",
        claim="paper: the beta^2 term is (L2, D2) beta^2/c^2",
        expected="k = D2/(4D0) - L2/(28L0) (eps = beta/(2|c|))",
        expected_value=r.expected_value,
        measured=r.measured,
        tolerance=r.tolerance,
        verdict="refuted",
        why=(
            f"refuted: the measured relative coefficient of beta^2/|c0|^2 in mu is {r.measured:.6f}; "
            f"the printed form gives {printed:.4f} ({printed / r.measured:.1f}x); with the 1/4 and "
            f"the derived coefficients: {r.expected_value:.6f}"
        ),
        passed=r.passed and abs(printed - r.measured) > 100 * r.tolerance,
        evidence={**_cite("large_lam_beta2_correction"), "printed_form_k": printed},
    )


@check("erratum_nlf_exponent", "full")
def erratum_nlf() -> CheckRecord:
    """Erratum: the appendix prints n l_f ~ beta^(+1/4); it is beta^(-1/4)."""
    r = _rec("dry_scalings")
    return CheckRecord(
        name="erratum_nlf_exponent",
        claim="paper appendix: n l_f ~ beta^(1/4)",
        expected="-1/4",
        expected_value=-0.25,
        measured=r.measured,
        tolerance=r.tolerance,
        verdict="refuted",
        why=(
            f"refuted: the dry contact gives slope {r.measured:.4f} for n l_f against beta "
            "(beta = 300..10^4, alpha = 0.002); the product of the paper's own n and l_f laws"
        ),
        passed=r.passed and abs(r.measured - 0.25) > 100 * r.tolerance,
        evidence=_cite("dry_scalings"),
    )


def _first_order_pressures():
    """((P1, L0) with the factor 3 H0^2 P0 P0', (P1, L0) with the paper's 3 H0 P0 P0'): P1 a
    numpy function of X from the exact rational P1 of the O(Lambda) fixed-gap equation
    H0^3 P1' + f P0 P0' = 6 (P0 - S1), H0 = 1 + X^2, P0 = -2X/H0^2 (softlube's sliding
    direction), S1 fixed by int P1' = 0; L0 = int P1 dX exactly (3 pi/8 and 15 pi/32)."""
    import sympy as sp

    from ...asymptotics._rational import X, cumulative, integral_R

    a = 1 + X**2
    P0 = -2 * X / a**2
    dP0 = sp.diff(P0, X)
    S1 = sp.Symbol("S1")
    out = []
    for f in (3 * a**2, 3 * a):
        dP1 = sp.cancel((6 * (P0 - S1) - f * P0 * dP0) / a**3)
        s1 = sp.solve(integral_R(dP1), S1)[0]
        P1 = cumulative(sp.cancel(dP1.subs(S1, s1)))
        out.append((sp.lambdify(X, P1, "numpy"), integral_R(P1)))
    return tuple(out)


@check("erratum_H0_factor", "full")
def erratum_h0() -> CheckRecord:
    """Erratum: the paper's O(Lambda) equation has 3 H0 P0 P0' where 3 H0^2 P0 P0' belongs."""
    import numpy as np

    from ..solves import solution

    s = solution(1e8, 0.1, 0.0)  # Lambda = 8.8e-4: the O(Lambda) remainder well below the gap
    C = -s.c
    X = s.x / C**0.5
    P = 6 * C**1.5 * s.p / s.params.lam
    Lam = s.params.lam / (6 * C**2.5)
    m = np.abs(X) < 5
    Xm = X[m]
    measured_P1 = (P[m] - (-2 * Xm / (1 + Xm**2) ** 2)) / Lam  # P1 + O(Lambda)
    (corrected, L0), (paper, L0_paper) = _first_order_pressures()
    dev = float(np.max(np.abs(measured_P1 - corrected(Xm))))
    dev_paper = float(np.max(np.abs(measured_P1 - paper(Xm))))
    lift = _rec("smooth_L0")
    tol = 10 * Lam  # (P - P0)/Lambda = P1 + Lambda P2 + ..., |P2| < 10 on |X| < 5
    return CheckRecord(
        name="erratum_H0_factor",
        claim="paper: O(Lambda) equation with 3 H0 P0 P0'",
        expected="3 H0^2 P0 P0' (the expansion of H^3 P'): P1 of the corrected equation",
        expected_value=0.0,
        measured=dev,
        tolerance=tol,
        verdict="confirmed" if dev <= tol < dev_paper / 10 else "not reached",
        why=(
            f"confirmed: at lam = 1e8 (Lambda = {Lam:.2e}) the full numerics' first-order "
            f"pressure (P - P0)/Lambda is within {dev:.2e} of the corrected equation's P1 on "
            f"|X| < 5 and {dev_paper:.3f} from the paper factor's P1; tolerance 10 Lambda bounds "
            f"the O(Lambda) remainder. The factor shows in the lift too: L0 = int P1 = {L0} "
            f"= {float(L0):.5f} with the corrected factor, {L0_paper} = {float(L0_paper):.5f} "
            f"with the paper's; smooth_L0 measures {lift.measured:.5f}"
        ),
        passed=dev <= tol and dev_paper > 10 * tol,
        evidence={
            "Lambda": Lam,
            "max_dev_corrected": dev,
            "max_dev_paper": dev_paper,
            "L0_corrected": str(L0),
            "L0_paper_factor": str(L0_paper),
            **_cite("smooth_L0"),
        },
    )


@check("erratum_P0_sign", "full")
def erratum_p0() -> CheckRecord:
    """Erratum: P0 = 2X/(1+X^2)^2 (docs/design.md section 1) is the other sliding direction."""
    import numpy as np

    from ..solves import solution

    s = solution(1e6, 0.1, 0.0)
    C = -s.c
    X = s.x / C**0.5
    P = 6 * C**1.5 * s.p / s.params.lam
    m = np.abs(X) < 5
    minus = -2 * X[m] / (1 + X[m] ** 2) ** 2
    dev = float(np.max(np.abs(P[m] - minus)))
    dev_plus = float(np.max(np.abs(P[m] + minus)))
    Lam = s.params.lam / (6 * C**2.5)
    tol = 10 * Lam  # P = P0 + Lambda P1 + ..., |P1| < 10 on |X| < 5
    return CheckRecord(
        name="erratum_P0_sign",
        claim="docs/design.md section 1: P0 = 2X/(1+X^2)^2 (paper's sliding direction)",
        expected="softlube (coating toward +x): P0 = -2X/(1+X^2)^2",
        expected_value=0.0,
        measured=dev,
        tolerance=tol,
        verdict="refined",
        why=(
            f"refined: at lam = 1e6 (Lambda = {Lam:.4f}) the full rescaled pressure is within "
            f"{dev:.2e} of -2X/(1+X^2)^2 on |X| < 5 and {dev_plus:.2f} from +2X/(1+X^2)^2: the "
            "sign belongs to the sliding direction, softlube's is opposite to the paper's; tolerance "
            "10 Lambda bounds the O(Lambda) correction"
        ),
        passed=dev <= tol < dev_plus,
        evidence={"Lambda": Lam, "max_dev_minus": dev, "max_dev_plus": dev_plus},
    )
