"""Newton against an independent reference (tests/references/collocation.py: Radau
collocation on the whole line with its own mapped ends, elements, Newton and path; it
shares only the equations), and the honesty of Newton's error estimate against it.

Measured (python tests/references/collocation.py LAM ALPHA BETA PHASE, Newton at tol
1e-6, 1e-8, 1e-10 on the panel): error/estimate = 0.92-1.15 at tol 1e-6 and 1e-8 on all
seven panel cases, 0.26-1.09 at tol 1e-10 (where the truncation part, an overestimate by
design, counts); the reference's own estimate (change under 1.5x finer elements and a
1.5x wider mapped junction) is 5e-15 (smooth) to 2e-10 (big_wave). An estimate is not a
bound, so the bands are: error <= 3 estimate + the reference's estimate, and
error >= estimate/100 (the estimate is not uselessly pessimistic), both widened by the
reference's estimate.
"""

import functools

import pytest
from references.collocation import reference

from softlube import numerics as n
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import relative_errors

FAST = ["smooth_mid", "rough_fast"]  # reference ~1 s and ~5 s on an idle machine
SLOW = [k for k in PANEL if k not in FAST]
BAND = 3.0


@functools.cache
def _ref(name):
    P = PANEL[name]
    r = reference(P.lam, P.alpha, P.beta, P.phase)
    assert r.error_estimate < 1e-9, f"reference not converged: {r.error_estimate:.1e}"
    return r


def _check_agreement(name, tol=1e-10):
    r = _ref(name)
    s = n.solve(PANEL[name], tol=tol)
    err = relative_errors((r.c, r.h_star, r.mu), s).max()
    assert err <= BAND * s.error_estimate + r.error_estimate, (err, s.error_estimate)


def _check_estimate_band(name, tols=(1e-6, 1e-8)):
    """estimate/100 <= |Q - Q_ref| <= 3 estimate (max over c, h*, mu of the relative
    errors against the estimate, which is that max too), widened by the reference's own
    estimate, which must be below Newton's."""
    r = _ref(name)
    for tol in tols:
        s = n.solve(PANEL[name], tol=tol)
        est, ref_err = s.error_estimate, r.error_estimate
        assert ref_err < est, (ref_err, est)
        err = relative_errors((r.c, r.h_star, r.mu), s).max()
        assert est / 100 - ref_err <= err <= BAND * est + ref_err, (tol, err, est)


@pytest.mark.parametrize("name", FAST)
def test_newton_agrees_with_independent_reference(name):
    _check_agreement(name)


@pytest.mark.parametrize("name", FAST)
def test_error_estimate_is_honest_against_independent_reference(name):
    _check_estimate_band(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_newton_agrees_with_independent_reference_across_the_panel(name):
    _check_agreement(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW)
def test_error_estimate_is_honest_across_the_panel(name):
    _check_estimate_band(name)
