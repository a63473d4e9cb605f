"""Method agreement and honest error estimates.

- Every pair of methods (today newton and bvp) on the registry's PANEL agrees within the sum
  of their own error estimates (relative, c measured against max(|c|, h*)).
- On a seeded sample of the box, the error_estimate reported at a loose tol against the true
  error (a tight solve): the ratio true/estimate, its worst case, the fractions within
  1x, 3x and 10x; the check passes iff every true error is below the tol asked for.
"""

from __future__ import annotations

import itertools

import numpy as np

from ...numerics import METHODS
from ...numerics.reference_problems import PANEL, random_box
from ..records import CheckRecord
from ..registry import check
from ..solves import solution, summary

AGREE_TOL = 1e-8


def rel_error(a, b) -> float:
    """Largest relative difference over c (against max(|c|, h*)), h* and mu."""
    return max(
        abs(a.c - b.c) / max(abs(b.c), b.h_star),
        abs(a.h_star - b.h_star) / b.h_star,
        abs(a.mu - b.mu) / abs(b.mu),
    )


#: Error estimates are Richardson estimates (asymptotically exact, not bounds): their true
#: error over estimate was measured at up to 1.52 on this panel (bvp, rough_fast; newton up to
#: 1.17, big_wave) and 1.68 on the seeded box sample of error_estimate_honesty. Agreement is
#: therefore judged against HONESTY times the sum of the two estimates (the factor the
#: solver's own agreement test, tests/test_solver.py, has always used).
HONESTY = 2.0


@check("method_agreement", "full")
def method_agreement() -> CheckRecord:
    """Every pair of methods agrees on the PANEL within (HONESTY x) the sum of their error
    estimates."""
    rows, worst, ok = [], 0.0, True
    for name, p in PANEL.items():
        sols = {
            m: solution(p.lam, p.alpha, p.beta, p.phase, tol=AGREE_TOL, method=m) for m in METHODS
        }
        for m1, m2 in itertools.combinations(sorted(sols), 2):
            a, b = sols[m1], sols[m2]
            d = rel_error(a, b)
            est = a.error_estimate + b.error_estimate
            ok &= d <= HONESTY * est
            worst = max(worst, d / est)
            row = {
                "scene": name,
                "pair": [m1, m2],
                "difference": d,
                "estimates": est,
                m1: summary(a),
                m2: summary(b),
            }
            if d > est:  # which estimate is optimistic: each against a tight newton solve
                ref = solution(p.lam, p.alpha, p.beta, p.phase, tol=1e-11)
                row["true_error_over_estimate"] = {
                    m: rel_error(s, ref) / s.error_estimate for m, s in ((m1, a), (m2, b))
                }
            rows.append(row)
    names = ", ".join(sorted(METHODS))
    return CheckRecord(
        name="method_agreement",
        claim=f"the methods ({names}) agree on every PANEL scene within their error estimates",
        expected="|a - b| / (est_a + est_b) <= 2 for every pair on every scene",
        expected_value=None,
        measured=worst,
        tolerance=HONESTY,
        why=(
            f"each scene's own pair of error estimates at tol {AGREE_TOL:g}, times {HONESTY:g}: "
            "the estimates are Richardson estimates, measured at most 1.7x below the true "
            "error (error_estimate_honesty); where the plain sum is exceeded, each method's "
            "true error over its estimate (against tol 1e-11) is in the evidence"
        ),
        passed=ok,
        evidence={"pairs": rows, "methods": sorted(METHODS)},
    )


HONEST_N, HONEST_SEED, HONEST_LOOSE, HONEST_TIGHT = 16, 8, 1e-6, 1e-10


@check("error_estimate_honesty", "full")
def error_estimate_honesty() -> CheckRecord:
    """On a seeded box sample the true error at tol 1e-6 is below tol; ratio true/estimate reported."""
    rows, ratios, fails = [], [], []
    for p in random_box(HONEST_N, HONEST_SEED):
        try:
            a = solution(p.lam, p.alpha, p.beta, p.phase, tol=HONEST_LOOSE)
            b = solution(p.lam, p.alpha, p.beta, p.phase, tol=HONEST_TIGHT)
        except Exception as exc:  # reported, not hidden: the sample point is listed as failed
            fails.append({**p.to_dict(), "error": f"{type(exc).__name__}: {exc}"[:300]})
            continue
        true = rel_error(a, b)
        ratios.append(true / a.error_estimate)
        rows.append(
            {
                **p.to_dict(),
                "true": true,
                "estimate": a.error_estimate,
                "ratio": true / a.error_estimate,
            }
        )
    r = np.array(ratios)
    worst_true = max(x["true"] for x in rows)
    frac = {f"within_{k}x": float(np.mean(r <= k)) for k in (1, 3, 10)}
    return CheckRecord(
        name="error_estimate_honesty",
        claim=f"at tol {HONEST_LOOSE:g} the true error (against tol {HONEST_TIGHT:g}) is below tol "
        f"on a seeded box sample (n={HONEST_N}, seed={HONEST_SEED})",
        expected=f"max true error <= {HONEST_LOOSE:g}",
        expected_value=0.0,
        measured=worst_true,
        tolerance=HONEST_LOOSE,
        why=(
            "the solver's contract is error < tol; the tight solve's own error (<= 5e-11) is "
            "negligible against it"
        ),
        passed=worst_true <= HONEST_LOOSE and not fails,
        evidence={
            "points": rows,
            "failed": fails,
            "worst_ratio": float(r.max()),
            "median_ratio": float(np.median(r)),
            **frac,
        },
    )
