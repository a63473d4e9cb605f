"""Every verification check runs in the default tier (but the two that re-solve the panel
and a random box sample many times: --runslow), passes, and has its expected value and
tolerance pinned here, so that a check whose expected value is changed or whose tolerance
is loosened fails the default suite.

Expected values are written from mathematics where they are closed forms (2 pi, 3 pi/8,
11 pi/8, the exponents of the laws, sqrt(2/27), ...) and otherwise from the asymptotics
package at the check's own point (the check compares numerics against asymptotics; the
asymptotics has its own tests). Tolerances that are design constants are pinned exactly;
those computed from a fit's standard errors are pinned to within a factor 2 of the value
one run measured (PINNED_TOL): that is a regression pin of the check's design, not a
physical claim, and it fails a tolerance loosened (or tightened) more than 2x. For every
record with an expected value and a tolerance, ``passed`` must be exactly
|measured - expected| <= tolerance (so a pass rule cannot drift from its record), except
where the rule says more (PASS_RULES).
"""

import json
import math

import pytest

from softlube.verification import VERDICTS, checks_of

#: re-solve the panel with every method / a 16-point box sample at two tols (~64 s CPU)
SLOW_CHECKS = ("method_agreement", "error_estimate_honesty")
DEFAULT_TIER = [n for n in checks_of("full") if n not in SLOW_CHECKS]


def _mu_prefactor():
    # small_lambda.mu_prefactor(): (3/4)[G(y1) - G(1)], G(y) = sqrt6 (-40y^2+45y-12)/(30y^5)
    y1 = (1 + math.sqrt(2)) ** (1 / 3) - (math.sqrt(2) - 1) ** (1 / 3)

    def G(y):
        return math.sqrt(6) * (-40 * y * y + 45 * y - 12) / (30 * y**5)

    return 0.75 * (G(y1) - G(1.0))


PI = math.pi
#: name -> expected value (None: a record without one)
EXPECTED = {
    "parity_exact": 0.0,  # (beta, phase) -> (-beta, phase + pi) is the same pattern
    "parity_odd_part": 1.0,  # measured / closed form
    "parity_odd_rate": -0.5345329775854025,  # slope of the closed form at the numerics' ahat
    "parity_even_slope": 2.0,
    "smooth_D0": 2 * PI,
    "smooth_L0": 3 * PI / 8,
    "eps1_finite_ahat": 0.0,
    "eps2_D2_small_ahat": 11 * PI / 8,
    "eps2_L2_small_ahat": 4.687680132581582,  # finite_ahat.lift_eps2 at the check's ahat
    "eps2_D2_finite_ahat": 4.328428452456873,  # finite_ahat.drag_eps2 at the check's ahat
    "eps2_L2_finite_ahat": 3.636552582887177,  # finite_ahat.lift_eps2 at the check's ahat
    "large_lam_c_law": 4 / 7,
    "large_lam_mu_law": 5 / 7,
    "large_lam_beta2_correction": 0.02976691147923241,  # D2/(4 D0) - L2/(28 L0) at its ahat
    "small_lam_h_star_prefactor": math.sqrt(2 / 27),
    "small_lam_mu_prefactor": _mu_prefactor(),
    "small_lam_gap_prefactor": 0.2812078337596118,  # small_lambda.gap_prefactor()
    "small_lam_exponent": 0.5,
    "dry_scalings": -0.25,
    "dry_n_alpha": -1.0,
    "mesh_order_newton": 4.0,
    "mesh_order_bvp": 4.0,
    "mesh_order_shooting": 5.0,  # RK45's local order where its step control leaves it
    "method_agreement": None,
    "error_estimate_honesty": 0.0,
    "alpha_independence_two_scale": 2.0,
    "alpha_dependence_small_lam": 0.25,  # an O(alpha^2) approach quarters each change
    "alpha_limit_homogenised": 2.0,
    "nonmonotonic_friction": None,
    "small_lam_large_beta_law": -0.25,
    "large_lam_semi_analytic": 0.0,
    "claim1_alpha_independence": None,
    "claim2_even_in_beta": None,
    "claim3_small_lam_and_nonmonotonic": None,
    "claim4_large_lam_law": None,
    "claim5_dry_scalings": None,
    "erratum_D2": 11 * PI / 8,
    "erratum_quarter": 0.02976691147923241,
    "erratum_nlf_exponent": -0.25,
    "erratum_H0_factor": 0.0,
    "erratum_P0_sign": 0.0,
}

#: tolerances that are design constants: exact
EXACT_TOL = {
    "method_agreement": 2.0,  # HONESTY x the sum of the two estimates
    "error_estimate_honesty": 1e-6,  # the loose tol itself
    "alpha_dependence_small_lam": 0.25,  # passes at contraction <= 1/2
    "large_lam_semi_analytic": 0.045,  # 3 x (the k drift 1.2% + the eps^2 term 0.3%)
    "parity_exact": 1.1e-9,  # TOL_A + TOL_B, the two solves' tolerances
}
#: tolerances computed from fits, as one run measured them (pinned within a factor 2)
PINNED_TOL = {
    "parity_odd_part": 0.008472910198749658,
    "parity_odd_rate": 0.0012012351252387236,
    "parity_even_slope": 0.005958662331700282,
    "smooth_D0": 3.1767408523880745e-06,
    "smooth_L0": 8.126337391120059e-06,
    "eps1_finite_ahat": 0.008748435369783883,
    "eps2_D2_small_ahat": 0.0008130291206089879,
    "eps2_L2_small_ahat": 0.0018884164023473817,
    "eps2_D2_finite_ahat": 0.0008954627838395623,
    "eps2_L2_finite_ahat": 0.0014082407498210436,
    "large_lam_c_law": 3.91446421762221e-07,
    "large_lam_mu_law": 3.8793791813203086e-08,
    "large_lam_beta2_correction": 2.401549115851932e-06,
    "small_lam_h_star_prefactor": 6.03161894788332e-05,
    "small_lam_mu_prefactor": 0.0026612634277642052,
    "small_lam_gap_prefactor": 0.00015698270348034782,
    "small_lam_exponent": 0.006389867724107403,
    "dry_scalings": 0.003126639387290359,
    "dry_n_alpha": 0.009595737735157433,
    "mesh_order_newton": 0.21104621868044537,
    "mesh_order_bvp": 0.202011975051192,
    "mesh_order_shooting": 0.3949372542687227,
    "alpha_independence_two_scale": 0.16263391553297635,
    "alpha_limit_homogenised": 0.17307747771594756,
    "small_lam_large_beta_law": 0.037315555011962626,
    "erratum_D2": 0.0008130291206089879,
    "erratum_quarter": 2.401549115851932e-06,
    "erratum_nlf_exponent": 0.003126639387290359,
    "erratum_H0_factor": 10 * 8.776491928161966e-04,  # 10 Lambda at lam = 1e8
    "erratum_P0_sign": 10 * 0.006316840259819252,  # 10 Lambda at lam = 1e6
}
#: records whose pass rule is more than |measured - expected| <= tolerance (or another one)
PASS_RULES = {
    "alpha_dependence_small_lam",  # measured <= expected + tolerance: a one-sided bound
    "error_estimate_honesty",  # max true error <= tol, and no solve failed
    "method_agreement",  # every pair within HONESTY x their estimates (measured: worst ratio)
    "erratum_D2",  # and the paper's printed value is > 100 tolerances away
    "erratum_quarter",
    "erratum_nlf_exponent",
    "erratum_H0_factor",  # and the paper factor's P1 is > 10 tolerances away
}


def test_every_check_is_pinned():
    assert set(EXPECTED) == set(checks_of("full"))
    with_tolerance = {k for k, v in EXPECTED.items() if v is not None} | {"method_agreement"}
    assert set(EXACT_TOL) | set(PINNED_TOL) == with_tolerance
    assert not set(EXACT_TOL) & set(PINNED_TOL)


def _check_record(name):
    rec = checks_of("full")[name]()
    assert rec.name == name
    assert rec.passed, (
        f"{name}: expected {rec.expected_value}, measured {rec.measured}, "
        f"tolerance {rec.tolerance} ({rec.why})"
    )
    want = EXPECTED[name]
    if want is None:
        assert rec.expected_value is None, name
    else:
        assert rec.expected_value == pytest.approx(want, rel=1e-12, abs=1e-15), name
    if name in EXACT_TOL:
        assert rec.tolerance == pytest.approx(EXACT_TOL[name], rel=1e-14), name
    elif name in PINNED_TOL:
        assert 0.5 * PINNED_TOL[name] <= rec.tolerance <= 2.0 * PINNED_TOL[name], (
            f"{name}: tolerance {rec.tolerance} left [0.5, 2] x its pin {PINNED_TOL[name]}"
        )
    if want is not None and name not in PASS_RULES:
        assert rec.passed == (abs(rec.measured - want) <= rec.tolerance), name
    if name.startswith(("claim", "erratum")):
        assert rec.verdict in VERDICTS
    json.dumps(rec.to_dict(), allow_nan=False)


@pytest.mark.parametrize("name", DEFAULT_TIER)
def test_check_passes_and_matches_its_pins(name):
    _check_record(name)


@pytest.mark.slow
@pytest.mark.parametrize("name", SLOW_CHECKS)
def test_slow_check_passes_and_matches_its_pins(name):
    _check_record(name)


def test_the_slow_checks_design_constants():
    """The two slow checks' tolerances are module constants: pinned without running them."""
    from softlube.verification.checks import agreement

    assert agreement.HONESTY == EXACT_TOL["method_agreement"]
    assert agreement.HONEST_LOOSE == EXACT_TOL["error_estimate_honesty"]
    assert agreement.HONEST_TIGHT <= 1e-4 * agreement.HONEST_LOOSE
