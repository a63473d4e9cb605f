"""Parity checks: the exact (beta, phase) -> (-beta, phase + pi) symmetry and the
exponentially small odd part of mu(beta) at fixed phase.

Exact: the surface (beta/2) cos(pi x/alpha + phase) is unchanged by (beta, phase) ->
(-beta, phase + pi), so c, h*, mu must agree to the solvers' accuracy.

Asymptotic (large lam, fixed-gap variables eps = beta/(2|c|), ahat = alpha/|c|^{1/2},
Lambda = lam/(6|c|^{5/2})): at phase 0 the O(eps) coefficients D1(ahat), L1(ahat) are
~ poly(k) e^{-k}, k = pi/ahat (module ``asymptotics.finite_ahat``). Linearising the load
balance lam^2 L/(48|c|^{7/2}) = 1 and mu = lam D/(8|c|^{1/2}) in eps gives the odd part

    (mu(beta) - mu(-beta)) / (mu(beta) + mu(-beta)) = eps (D1/D0 - L1/(7 L0)) + O(eps^3, eps Lambda^2).
"""

from __future__ import annotations

import math

from ...asymptotics import finite_ahat
from ...numerics import Params, solve
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_slope, local_slopes
from ..solves import solution, summary

D0, L0 = 2 * math.pi, 3 * math.pi / 8

PARITY_SCENES = ((2.0, 0.3, 2.0, 1.3), (2.0, 0.3, 1.5, 0.4), (0.05, 0.1, 1.0, 0.7))
TOL_A, TOL_B = 1e-10, 1e-9


def _rel(a, b, scale):
    return abs(a - b) / scale


def mirror_pair(params: Params, tol_a: float = TOL_A, tol_b: float = TOL_B) -> dict:
    """Solve ``params`` and its mirror (-beta, phase + pi) along different paths.

    The mirror is solved at ``tol_b`` and continued from its own tol-1e-6 solution at 4 lam
    (not from the rigid film at lam0 like the first), so the two solves do not repeat the same
    arithmetic. Returns both solutions and the largest relative difference over c, h*, mu."""
    lam, alpha, beta, phase = params.lam, params.alpha, params.beta, params.phase
    a = solution(lam, alpha, beta, phase, tol=tol_a)
    start = solution(4 * lam, alpha, -beta, phase + math.pi, tol=1e-6)
    b = solve(Params(lam, alpha, -beta, phase + math.pi), tol=tol_b, start=start)
    scale = max(abs(a.c), a.h_star)
    dev = max(_rel(a.c, b.c, scale), _rel(a.h_star, b.h_star, a.h_star), _rel(a.mu, b.mu, a.mu))
    return {
        "a": a,
        "b": b,
        "max_rel_difference": dev,
        # different meshes or different iteration counts: not the same arithmetic (lam = 100,
        # alpha = 0.5, beta = 2^-7: 1145 vs 955 nodes, both 14 iterations)
        "distinct": a.nodes != b.nodes or a.iterations != b.iterations,
    }


@check("parity_exact", "quick")
def parity_exact() -> CheckRecord:
    """c, h*, mu at (beta, phase) equal those at (-beta, phase + pi) to the solvers' accuracy."""
    rows, worst, worst_tol, distinct = [], 0.0, 0.0, True
    for scene in PARITY_SCENES:
        m = mirror_pair(Params(*scene))
        distinct &= m["distinct"]
        worst = max(worst, m["max_rel_difference"])
        worst_tol = max(worst_tol, m["a"].error_estimate + m["b"].error_estimate)
        rows.append(
            {
                "a": summary(m["a"]),
                "b": summary(m["b"]),
                "max_rel_difference": m["max_rel_difference"],
            }
        )
    tol = TOL_A + TOL_B
    return CheckRecord(
        name="parity_exact",
        claim="(beta, phase) -> (-beta, phase + pi) is the same surface: c, h*, mu agree",
        expected="0 (exact symmetry)",
        expected_value=0.0,
        measured=worst,
        tolerance=tol,
        why=(
            f"each solve is within its tol ({TOL_A:g}, {TOL_B:g}); the mirror is solved at the other "
            "tol and continued from its own solution at 4 lam, so on a different path and mesh; "
            f"sum of the two solves' own error estimates, worst scene: {worst_tol:.2e}"
        ),
        passed=worst <= tol and distinct,
        evidence={"scenes": rows, "distinct_paths": distinct},
    )


# --------------------------------------------------------------------------- odd part
ODD_EPS = 0.015
ODD_AHATS = (0.2, 0.25, 0.3, 0.35)
ODD_LAMS = (1e5, 1e6)


def _odd_part(lam: float, ahat: float, eps: float = ODD_EPS) -> dict:
    C0 = -solution(lam, 0.1, 0.0).c
    beta, alpha = 2 * C0 * eps, ahat * math.sqrt(C0)
    sp, sm = solution(lam, alpha, beta), solution(lam, alpha, -beta)
    odd = (sp.mu - sm.mu) / (sp.mu + sm.mu)
    C = -(sp.c + sm.c) / 2
    ah, e = alpha / math.sqrt(C), beta / (2 * C)
    pred = e * (finite_ahat.drag_eps1(ah) / D0 - finite_ahat.lift_eps1(ah) / (7 * L0))
    return {
        "lam": lam,
        "alpha": alpha,
        "beta": beta,
        "ahat": ah,
        "k": math.pi / ah,
        "eps": e,
        "Lambda": lam / (6 * C**2.5),
        "odd": odd,
        "predicted": pred,
        "ratio": odd / pred,
        "error_estimates": [sp.error_estimate, sm.error_estimate],
    }


@check("parity_odd_part", "quick")
def parity_odd_part() -> CheckRecord:
    """At fixed phase the odd part of mu(beta) is the closed form eps (D1/D0 - L1/(7 L0)), ~ e^{-pi/ahat}."""
    pts = {lam: [_odd_part(lam, ah) for ah in ODD_AHATS] for lam in ODD_LAMS}
    fine, coarse = pts[ODD_LAMS[1]], pts[ODD_LAMS[0]]
    dev = max(abs(p["ratio"] - 1) for p in fine)
    # measured trend: the deviation at the coarser lam, scaled by (Lambda ratio)^2 (D, L are
    # even in Lambda at phase 0), plus the O(eps^2) remainder; 3x margin
    lam_part = max(
        abs(c["ratio"] - 1) * (f["Lambda"] / c["Lambda"]) ** 2
        for c, f in zip(coarse, fine, strict=True)
    )
    tol = 3 * (lam_part + ODD_EPS**2)
    return CheckRecord(
        name="parity_odd_part",
        claim="the odd part of mu(beta) at phase 0 is exponentially small in pi/ahat and "
        "equals the closed form eps (D1(ahat)/D0 - L1(ahat)/(7 L0))",
        expected="odd/closed form = 1",
        expected_value=1.0,
        measured=max((p["ratio"] for p in fine), key=lambda r: abs(r - 1)),
        tolerance=tol,
        why=(
            f"relative deviation at lam={ODD_LAMS[0]:g} scaled by (Lambda ratio)^2: "
            f"{lam_part:.2e}; eps^2 = {ODD_EPS**2:.1e}; x3"
        ),
        passed=dev <= tol,
        evidence={"points": pts},
    )


@check("parity_odd_rate", "quick")
def parity_odd_rate() -> CheckRecord:
    """log|odd part| falls linearly in k = pi/ahat with the closed form's slope (faster than any power)."""
    pts = [_odd_part(ODD_LAMS[1], ah) for ah in ODD_AHATS]
    k = [p["k"] for p in pts]
    meas = fit_slope(
        k,
        [abs(p["odd"]) for p in pts],
        log_x=False,
        x_label="k = pi/ahat",
        y_label="|odd part of mu|/mu",
    )
    pred = fit_slope(
        k,
        [abs(p["predicted"]) for p in pts],
        log_x=False,
        x_label="k = pi/ahat",
        y_label="|closed form|",
    )
    lr = [math.log(p["ratio"]) for p in pts]
    # both fits share the poly(k) curvature on the same window, so their slopes differ only
    # by the trend of log(measured/closed form) across it
    tol = (max(lr) - min(lr)) / (max(k) - min(k)) + 1e-3
    power = local_slopes([p["ahat"] for p in pts], [abs(p["odd"]) for p in pts])
    return CheckRecord(
        name="parity_odd_rate",
        claim="the odd part of mu(beta) decays like poly(k) e^{-k}, k = pi/ahat: its log-slope "
        "in k equals the closed form's",
        expected="slope of log|eps(D1/D0 - L1/(7L0))| in k on the same window",
        expected_value=pred.slope,
        measured=meas.slope,
        tolerance=tol,
        why=(
            "spread of log(measured/closed form) over the window divided by its k-range, plus "
            "1e-3 (the fits' standard errors, ~2e-2, measure the shared poly(k) curvature)"
        ),
        passed=abs(meas.slope - pred.slope) <= tol and all(s > 0 for s in power),
        evidence={
            "fit": meas.to_dict(),
            "closed_form_fit": pred.to_dict(),
            "local_power_exponents_in_ahat": list(power),
            "points": pts,
        },
    )


# --------------------------------------------------------------------------- even part
EVEN_SCENE = (2.0, 0.3)
EVEN_BETAS = (0.025, 0.05, 0.1, 0.2)


@check("parity_even_slope", "quick")
def parity_even_slope() -> CheckRecord:
    """The even part of mu(beta) - mu0 grows like beta^2 at small beta (log-log slope 2)."""
    lam, alpha = EVEN_SCENE
    mu0 = solution(lam, alpha, 0.0).mu
    even, odd = [], []
    for b in EVEN_BETAS:
        a, m = solution(lam, alpha, b).mu, solution(lam, alpha, -b).mu
        even.append((a + m) / 2 - mu0)
        odd.append((a - m) / 2)
    ls = local_slopes(EVEN_BETAS, even)
    fit = fit_slope(EVEN_BETAS[:2], even[:2], x_label="beta", y_label="even part of mu - mu0")
    # the slope's O(beta^2) correction shrinks 4x per halving of beta: the smallest pair is off
    # 2 by about a third of the difference between the two smallest local slopes
    tol = abs(ls[1] - ls[0])
    return CheckRecord(
        name="parity_even_slope",
        claim="the even part (mu(beta) + mu(-beta))/2 - mu0 is proportional to beta^2 at small beta",
        expected="2",
        expected_value=2.0,
        measured=fit.slope,
        tolerance=tol,
        why=(
            f"difference of the two smallest local slopes ({ls[0]:.4f}, {ls[1]:.4f}): the O(beta^2) "
            "slope correction, which bounds the remaining one by ~3x"
        ),
        passed=abs(fit.slope - 2.0) <= tol,
        evidence={
            "lam": lam,
            "alpha": alpha,
            "betas": list(EVEN_BETAS),
            "even": even,
            "odd": odd,
            "local_slopes": list(ls),
            "fit": fit.to_dict(),
            "note": "at alpha = 0.3, lam = 2 the odd part is linear in beta and not small",
        },
    )
