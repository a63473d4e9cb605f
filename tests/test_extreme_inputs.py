"""Inputs at the edges of what doubles hold: exact phase reduction, no non-finite result,
overflow as a ValueError naming the parameter, bounded memory, no root-finder internals.

Each value asserted here is independent of the code under test: the reduced phase against
mpmath at 3000 bits, the dry contact at a huge phase against the same contact at the phase
reduced by hand, the rigid model at lam = 1e300 against its closed-form powers of lam.
"""

import math

import mpmath
import numpy as np
import pytest

from softlube import numerics as n
from softlube.asymptotics import constants as K
from softlube.numerics.params import reduce_phase
from softlube.numerics.reduced import rigid


def _true_reduction(phase: float) -> mpmath.mpf:
    with mpmath.workprec(3000):
        r = mpmath.fmod(mpmath.mpf(phase), 2 * mpmath.pi)
        if r > mpmath.pi:
            r -= 2 * mpmath.pi
        elif r < -mpmath.pi:
            r += 2 * mpmath.pi
        return r


@pytest.mark.parametrize(
    "phase", [4.0, -4.0, 7.0, 100.0, 1e5, 1e16, -1e16, 1e20, 1e300, -1e300, 2.0**1023]
)
def test_phase_is_reduced_to_the_nearest_double(phase):
    got = reduce_phase(phase)
    true = _true_reduction(phase)
    assert -math.pi <= got <= math.pi
    with mpmath.workprec(3000):
        err = abs(mpmath.mpf(got) - true)
    # correctly rounded: within half an ulp of the true (phase mod 2 pi)
    assert err <= 0.5 * math.ulp(got) * (1 + 1e-12), (phase, got, float(err))


def test_math_remainder_is_not_the_right_reduction():
    """math.remainder(x, 2 * math.pi) is exact modulo the double 2 pi, which differs from
    2 pi by 2.4e-16: at phase 1e20 that is 2.6 rad off, the reason reduce_phase uses mpmath."""
    off = abs(math.remainder(1e20, 2 * math.pi) - float(_true_reduction(1e20)))
    assert off > 1.0
    assert reduce_phase(1e20) == pytest.approx(float(_true_reduction(1e20)), abs=1e-15)


def test_phases_in_range_are_kept_bit_for_bit():
    for phase in (0.0, 1.0, -2.5, math.pi, -math.pi, 5e-324):
        assert n.Params(1.0, 0.1, 1.0, phase).phase == phase


def test_a_huge_phase_names_its_pattern_not_a_smooth_cylinder():
    """The issue's scene: dry contact at phase 1e16 gave c = 1.0097 (load 1.347); the pattern
    it names is the one at phase 1e16 mod 2 pi (c = 0.2462)."""
    big = n.dry_contact(0.1, 4.0, 1e16)
    ref = n.dry_contact(0.1, 4.0, float(_true_reduction(1e16)))
    assert big.c == ref.c and big.load == pytest.approx(4.0 / 3.0, rel=4e-16)
    assert big.c == pytest.approx(0.2462, abs=1e-4)


def test_params_refuse_bools_and_numeric_strings():
    for field in ("lam", "alpha", "beta", "phase"):
        for bad in (True, False, "2", b"2", None, [1.0], 1j):
            kw = {"lam": 1.0, "alpha": 0.1, field: bad}
            with pytest.raises(ValueError, match=rf"^{field} must be"):
                n.Params(**kw)
    # numpy scalars and 0-d arrays are numbers
    p = n.Params(np.float32(2.0), np.int64(1), np.asarray(0.5))
    assert (p.lam, p.alpha, p.beta) == (2.0, 1.0, 0.5)


def test_rigid_model_at_lam_1e300_is_finite_and_its_closed_form():
    s = n.solve(n.Params(1e300, 0.1, 0.0), model="rigid")
    # C0 = (L0/48)^(2/7) lam^(4/7), mu0 = lam D0/(8 C0^(1/2)) (the t corrections are ~1e-257)
    C0 = (rigid.L0 / 48.0) ** (2 / 7) * 10.0 ** (300 * 4 / 7)
    assert -s.c == pytest.approx(C0, rel=1e-12)
    assert s.mu == pytest.approx(1e300 * rigid.D0 / (8 * math.sqrt(C0)), rel=1e-12)
    assert s.h_star == pytest.approx(4.0 / 3.0 * C0, rel=1e-12)
    for v in (s.c, s.h_star, s.mu, s.drag, s.load, s.error_estimate):
        assert math.isfinite(v)
    assert np.isfinite(s.x).all() and np.isfinite(s.p).all() and np.isfinite(s.h).all()


def test_a_non_finite_solution_is_never_returned():
    with pytest.raises(n.ConvergenceError, match="non-finite mu") as info:
        n.solve(n.Params(1.7e308, 0.1, 0.0), model="rigid")
    assert info.value.stage == "rigid result"


@pytest.mark.parametrize(
    "params, model, name",
    [
        (n.Params(0.5, 0.1, 1e300), "full", "beta"),
        (n.Params(1e300, 0.1, 0.0), "cavitation", "lam"),
    ],
)
def test_overflowing_inputs_are_a_value_error_naming_the_parameter(params, model, name):
    with pytest.raises(ValueError, match=rf"^{name}=1e\+300: the solve overflows"):
        n.solve(params, tol=1e-6, model=model)


@pytest.mark.parametrize("ahat", [1e300, 1e-300, 0.0, -1.0, 100.0, True, "0.3"])
def test_constants_refuse_ahat_outside_its_range(ahat):
    with pytest.raises(ValueError, match=r"^ahat must be a number in \[1e-06, 10\]"):
        K.constants_table(ahat)


def test_dry_contact_refuses_what_would_exhaust_memory():
    """alpha = 2e-7 peaked at 8.75 GB; the bound (2e6 extrema, ~1.5 GB) refuses it at once,
    naming the smallest alpha it accepts for this beta."""
    with pytest.raises(ValueError, match=r"^alpha must be >= 1\.4e-06 at beta=1\.0"):
        n.dry_contact(2e-7, 1.0)


@pytest.mark.parametrize("alpha, beta", [(1e20, 1.0), (1e300, 1.0), (1e300, 1e10)])
def test_dry_contact_of_long_waves_or_extreme_sizes(alpha, beta):
    """A wave much longer than the contact is a constant shift (beta/2) cos(phase): c = 1 +
    (beta/2) cos(phase). Where that cannot be resolved in doubles, a ValueError names alpha
    and beta (not brentq's 'f(a) and f(b) must have different signs')."""
    try:
        d = n.dry_contact(alpha, beta, 0.3)
    except ValueError as exc:
        assert str(exc).startswith(f"alpha={alpha!r}, beta={beta!r}: the load balance")
        assert "different signs" not in str(exc)
        return
    assert d.c == pytest.approx(1.0 + 0.5 * beta * math.cos(0.3), rel=1e-12)
    assert d.load == pytest.approx(4.0 / 3.0, rel=1e-12)


SI = dict(
    radius=0.01, load=2.0, viscosity=1e-3, speed=0.01, thickness=20e-6, shear_modulus=10e3,
    poisson=0.3, amplitude=0.5e-6, wavelength=40e-6,
)  # fmt: skip


@pytest.mark.parametrize(
    "change, says",
    [
        ({"radius": 1e-300}, "the speed lam = 32 eta v R^2/(L ell^2) underflows"),
        ({"radius": 1e300}, "the speed lam = 32 eta v R^2/(L ell^2) overflows"),
        ({"load": 1e308, "shear_modulus": 1e-308}, "the contact half-length ell"),
        ({"wavelength": 1e-320}, "the pattern half-wavelength alpha = a/ell underflows"),
        ({"amplitude": 1e308}, "the pattern amplitude beta = 2 R b/ell^2 overflows"),
    ],
)
def test_physical_inputs_that_overflow_name_the_si_quantities(change, says):
    from softlube.numerics.physical import Contact

    with pytest.raises(ValueError, match="these SI quantities are too extreme") as info:
        Contact(**{**SI, **change}).params(warn=False)
    msg = str(info.value)
    assert msg.startswith(says)
    for name, value in change.items():
        assert f"{name}={value!r}" in msg


def test_a_denormal_alpha_is_refused():
    with pytest.raises(ValueError, match=r"^alpha must be >= 1\.75e-308"):
        n.Params(1.0, 1e-310)
