"""The error estimate covers the far-field truncation (numerics/solvers/truncation.py).

The truth here is the same discrete problem on a much wider domain: a tol-1e-10 solution
on |x| <= 90 w (w = sqrt(max(1, |c| + |beta|/2))) restricted to |x| <= x_hat w and
re-solved on those nodes, so that only the truncation differs from the reference.
"""

import dataclasses

import pytest
from domain_check import restricted

from softlube import numerics as n
from softlube.numerics.discretisation.hermite_simpson import System, pack
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.branch import half_width
from softlube.numerics.solvers.full_hooks import solve_newton
from softlube.numerics.solvers.truncation import truncation_estimate


@pytest.mark.parametrize("name", list(PANEL))
def test_doubled_domain_changes_less_than_the_estimate(name):
    """The issue's check: the default domain against a doubled one at tol 1e-10."""
    P = PANEL[name]
    a = n.solve(P, tol=1e-10)
    b = solve_newton(
        P,
        tol=1e-10,
        settings=dataclasses.replace(DEFAULT_SETTINGS, x_hat=2 * DEFAULT_SETTINGS.x_hat),
    )
    change = relative_errors(b, a)
    # both solutions carry their own (mesh + truncation) error: the change is bounded by
    # the sum of the two estimates, with no slack added
    assert change.max() <= a.error_estimate + b.error_estimate, (change, a.error_estimate)


@pytest.mark.parametrize("name", list(PANEL))
def test_default_domain_truncation_is_below_tol_1e10(panel_solutions, name):
    """x_hat = 30 is chosen so that the truncation error stays below a quarter of tol/2 at
    tol 1e-10 on the panel (measured estimates <= 1.8e-11, phase case; lam = 20, alpha = 1,
    beta = 1 is an exception at 5.5e-10 and widens), and the panel's tol-1e-8 solves run on
    the default domain (no widening: a cheaper solve)."""
    s = panel_solutions[name]
    P = s.params
    X = half_width(s.c, P.beta, DEFAULT_SETTINGS.x_hat)
    assert s.x[-1] == pytest.approx(X, rel=1e-6) and s.x[0] == pytest.approx(-X, rel=1e-6)
    system, z, _ = restricted(s, DEFAULT_SETTINGS.x_hat)
    assert truncation_estimate(system, z).estimate < 2.5e-11


@pytest.fixture(scope="module")
def wide_long_wave():
    # a long, strong wave at moderate speed: the slowest-decaying, oscillating truncation
    # error measured (mu: 7.1e-10 at x_hat = 20, 5.0e-10 at 30 against x_hat = 90)
    P = n.Params(20.0, 1.0, 1.0, 0.0)
    return solve_newton(P, tol=1e-10, settings=dataclasses.replace(DEFAULT_SETTINGS, x_hat=90.0))


@pytest.mark.parametrize("x_hat", [10.0, 20.0, 30.0, 45.0])
def test_truncation_estimate_tracks_the_measured_truncation_error(wide_long_wave, x_hat):
    ref = wide_long_wave
    _, _, q_ref = restricted(ref, 90.0)
    system, z, q = restricted(ref, x_hat)
    true = relative_errors(q_ref, q).max()
    est = truncation_estimate(system, z).estimate
    # the reference's own truncation at x_hat = 90 is ~1e-12 (its estimate), far below
    # these errors (>= 1.2e-11). Measured est/true = 1.23 (10), 7.2 (20), 1.09 (30), 1.67
    # (45) (main 2fe54dd, whose mesh ends elsewhere: 1.24, 1.05, 1.10, 1.67)
    assert true <= est, (true, est)
    # the error oscillates with where the domain ends in the pattern's period 2 alpha, with
    # zeros: over the reference's nodes within one period below x_hat w it ranges 2.0e-8 -
    # 8.0e-7 (10), 7.0e-11 - 8.1e-9 (20), 2.3e-12 - 6.2e-10 (30), 1.2e-11 - 4.2e-11 (45);
    # a pointwise estimate cannot be within a fixed factor of it near a zero (x_hat = 20
    # ends 0.04 from one: est/true 7.2), so its size is checked against that envelope:
    # measured est/envelope 0.51, 0.06, 0.89, 0.46 (main: 0.50, 0.09, 0.99, 0.47)
    w = half_width(ref.c, ref.params.beta, 1.0)
    X = x_hat * w
    ends = ref.x[(ref.x > X - 2.0 * ref.params.alpha) & (ref.x <= X)]  # 35, 15, 12, 12
    at_ends = []
    for xe in ends:
        system_e, z_e, q_e = restricted(ref, xe / w * (1.0 + 1e-12))
        at_ends.append((relative_errors(q_ref, q_e).max(), truncation_estimate(system_e, z_e)))
    envelope = max(t for t, _ in at_ends)
    assert true <= envelope and est <= 3.0 * envelope, (true, est, envelope)
    # at every end in the period the estimate is at most 1.2x low: measured max true/est
    # 1.017, 0.944, 1.004, 1.048 (x_hat = 10, 20, 30, 45); with one comparison domain
    # (widens=(1.5,)) 1.49, 1.24, 1.18, 1.06, which is why there are two
    worst = max(t / e.estimate for t, e in at_ends)
    assert worst <= 1.2, worst


def test_solver_widens_the_domain_where_the_default_truncation_is_too_large(wide_long_wave):
    P = wide_long_wave.params
    s = n.solve(P, tol=1e-10)
    assert s.x[-1] > 1.4 * half_width(s.c, P.beta, DEFAULT_SETTINGS.x_hat)
    err = relative_errors(wide_long_wave, s).max()
    # against the x_hat = 90 solve (both have estimates <= tol/2): measured 4.6e-10 on
    # the default domain before the estimate covered truncation, 1.1e-11 now
    assert err <= s.error_estimate + wide_long_wave.error_estimate, err


def test_rejects_bad_widening(panel_solutions):
    s = panel_solutions["smooth_mid"]
    system = System.build(s.x, s.params)
    with pytest.raises(ValueError, match="widens"):
        truncation_estimate(system, pack(s.p, s.c, s.h_star), widens=(1.0,))
