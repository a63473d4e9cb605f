"""Tests of numerics.dry_contact: the dry (lam -> 0) patterned contact.

    p(x) = max(0, f(x)),   f(x) = c - x^2 - (beta/2) cos(pi x/alpha + phase),   int p dx = 4/3.

Reference values come from mathematics (the smooth solution, the load balance evaluated by
brute force independently of the closed-form patch integrals, the definition of a patch end as a
root of f, the exact symmetries, and bounds proved in the docstrings), never from this code.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.optimize import brentq

from softlube.numerics.reduced.dry_contact import DryContact, _extrema, _load, _patches, dry_contact

LOAD = 4.0 / 3.0


def f_ref(x, c, alpha, beta, phase):
    """The gap function, written out independently of the module."""
    return c - x * x - 0.5 * beta * np.cos(np.pi * x / alpha + phase)


def df_ref(x, alpha, beta, phase):
    return -2.0 * x + (np.pi * beta / (2.0 * alpha)) * np.sin(np.pi * x / alpha + phase)


def half_width(c, beta):
    """p = 0 for |x| > sqrt(c + |beta|/2), since f <= c + |beta|/2 - x^2 there."""
    return math.sqrt(c + 0.5 * abs(beta))


def root_tol(x, alpha, beta, phase):
    """How far from 0 f may be at a float patch end: rounding of f (~1e-12 absolute for the
    magnitudes here) plus |f'| times the root's last-bit uncertainty (~2e-15 |x|)."""
    return 1e-12 + 2e-15 * (1.0 + abs(x)) * abs(df_ref(x, alpha, beta, phase))


def trapezoid_load(r, n=2_000_001):
    """Brute force int p dx: np.maximum on n points over [-X, X] + trapezoid.

    Returns the integral and a rigorous bound on the quadrature error. With spacing h,
    M2 >= |f''| = |-2 + (beta/2)(pi/alpha)^2 cos| and M1 >= |f'| on [-X, X]:
      * cells where p is smooth (0 or f):  |error| <= h^3 M2/12 each, <= (h^2/12) (2X) M2 total;
      * cells holding a kink (patch end), at most 2 n_patches of them: p is M1-Lipschitz, and
        the trapezoid error of an M1-Lipschitz function on a cell is <= M1 h^2/4;
      * rounding of the sum, << 1e-12 (pairwise summation of ~1e6 terms of size <= 1 + |beta|).
    """
    X = half_width(r.c, r.beta)
    x = np.linspace(-X, X, n)
    h = x[1] - x[0]
    integral = np.trapezoid(np.maximum(0.0, f_ref(x, r.c, r.alpha, r.beta, r.phase)), x)
    M2 = 2.0 + 0.5 * abs(r.beta) * (np.pi / r.alpha) ** 2
    M1 = 2.0 * X + 0.5 * abs(r.beta) * np.pi / r.alpha
    bound = h * h / 12.0 * 2.0 * X * M2 + 2 * r.n_patches * M1 * h * h / 4.0 + 1e-12
    return float(integral), float(bound)


def reference_patches(c, alpha, beta, phase, n=400_001):
    """Patches found independently: sign changes of f on a dense uniform grid, each refined by
    scipy's brentq. Can miss patches narrower than the grid spacing (used only on generic
    cases, where every patch is wider than hundreds of grid cells)."""
    X = half_width(c, beta) * 1.01
    x = np.linspace(-X, X, n)
    pos = f_ref(x, c, alpha, beta, phase) > 0.0
    idx = np.flatnonzero(pos[:-1] != pos[1:])

    def f(t):
        return float(f_ref(t, c, alpha, beta, phase))

    ends = [brentq(f, x[i], x[i + 1], xtol=1e-16, rtol=8.9e-16) for i in idx]
    assert len(ends) % 2 == 0
    return list(zip(ends[0::2], ends[1::2], strict=False)), x[1] - x[0]


def assert_patches_are_exact(r):
    """Patch ends are roots of f, f > 0 inside, f <= 0 between patches and outside."""
    a, b, ph = r.alpha, r.beta, r.phase
    ends = np.array(r.patches, dtype=float).ravel()
    assert np.all(np.diff(ends) >= 0.0), "patches must be sorted and disjoint"
    for left, right in r.patches:
        assert left < right
        for e in (left, right):
            fe = f_ref(e, r.c, a, b, ph)
            assert abs(fe) <= root_tol(e, a, b, ph), f"f({e!r}) = {fe:.3e} is not 0"
        inside = np.linspace(left, right, 41)[1:-1]
        assert np.all(f_ref(inside, r.c, a, b, ph) > 0.0), f"f <= 0 inside ({left}, {right})"
    X = half_width(r.c, r.beta) * 1.2
    gaps = [(-X, r.patches[0][0])] + [
        (r.patches[i][1], r.patches[i + 1][0]) for i in range(r.n_patches - 1)
    ]
    gaps.append((r.patches[-1][1], X))
    for lo, hi in gaps:
        xs = np.linspace(lo, hi, max(50, int(40 * (hi - lo) / r.alpha)))
        worst = float(np.max(f_ref(xs, r.c, a, b, ph)))
        # next to a patch end f may be > 0 by |f'| times the end's last-bit uncertainty
        tol = max(root_tol(lo, a, b, ph), root_tol(hi, a, b, ph))
        assert worst <= tol, f"f = {worst:.3e} > 0 in the gap ({lo}, {hi}): a missed patch"


# --------------------------------------------------------------------------------------------
# smooth case
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("alpha", [0.005, 0.37, 12.0])
def test_smooth_contact_is_hertzian(alpha):
    r = dry_contact(alpha, 0.0)
    assert abs(r.c - 1.0) <= 1e-12
    assert r.patches == ((-1.0, 1.0),)
    assert r.n_patches == 1
    assert r.mean_patch_width == pytest.approx(2.0, abs=1e-12)
    assert r.total_contact_width == pytest.approx(2.0, abs=1e-12)
    assert r.load == pytest.approx(LOAD, abs=1e-14)
    err = np.max(np.abs(r.p - np.maximum(0.0, 1.0 - r.x**2)))
    assert err <= 1e-15, f"p differs from 1 - x^2 by {err:.2e}"
    assert r.pressure(0.5) == pytest.approx(0.75, abs=1e-15)
    assert r.pressure(1.5) == 0.0


# --------------------------------------------------------------------------------------------
# load balance, by brute force independent of the closed-form patch integrals
# --------------------------------------------------------------------------------------------
GENERIC = [
    (0.1, 1.0, 0.0),
    (0.1, 4.0, 0.7),
    (0.05, 10.0, 2.0),
    (0.3, -2.0, 1.0),
    (0.02, 10.0, 5.0),
    (1.0, 0.5, 3.0),
]


@pytest.mark.parametrize("alpha, beta, phase", GENERIC)
def test_load_balance_trapezoid(alpha, beta, phase):
    r = dry_contact(alpha, beta, phase)
    integral, bound = trapezoid_load(r)
    assert abs(integral - LOAD) <= bound, (
        f"trapezoid int p = {integral!r}, off 4/3 by {integral - LOAD:.3e} > bound {bound:.2e}"
    )


@pytest.mark.parametrize("alpha, beta, phase", GENERIC)
def test_patches_match_independent_reference(alpha, beta, phase):
    """Dense sampling + scipy brentq finds the same patches, and 40-point Gauss-Legendre of
    the (entire) f over the reference patches gives 4/3 to 1e-12: each patch is at most about a
    pattern period 2 alpha wide (or beta is small), where the rule's error
    ~ (pi w/(2 alpha))^80/80! is far below rounding."""
    r = dry_contact(alpha, beta, phase)
    ref, dx = reference_patches(r.c, alpha, beta, phase)
    assert len(ref) == r.n_patches
    assert min(b - a for a, b in ref) > 20 * dx  # generic: nothing narrow could be missed
    err = np.max(np.abs(np.array(ref) - np.array(r.patches)))
    assert err <= 1e-13, f"patch ends differ from the reference by {err:.2e}"
    t, w = np.polynomial.legendre.leggauss(40)
    load = math.fsum(
        0.5 * (b - a) * float(w @ f_ref(0.5 * (a + b) + 0.5 * (b - a) * t, r.c, alpha, beta, phase))
        for a, b in ref
    )
    assert abs(load - LOAD) <= 1e-12, f"quad load off 4/3 by {load - LOAD:.2e}"


@pytest.mark.parametrize("alpha, beta, phase", [*GENERIC, (0.005, 100.0, 0.0)])
def test_patch_ends_are_roots(alpha, beta, phase):
    assert_patches_are_exact(dry_contact(alpha, beta, phase))


def test_load_derivative_is_contact_width():
    """W'(c) = measure of {f > 0} (differentiate int max(0, f) dx in c): a check of the
    closed-form patch integrals against the patch set. Central difference, step 1e-5: the
    truncation error is ~ 1e-10 |W'''| and rounding ~ 1e-16/1e-5, so 1e-6 relative is safe."""
    alpha, beta, phase = 0.1, 4.0, 0.3
    r = dry_contact(alpha, beta, phase)
    nodes = _extrema(alpha, beta, phase, 3.0 * math.sqrt(1.0 + abs(beta)))

    def W(c):
        return _load(c, *_patches(c, nodes, alpha, beta, phase), alpha, beta, phase)

    d = 1e-5
    slope = (W(r.c + d) - W(r.c - d)) / (2 * d)
    assert slope == pytest.approx(r.total_contact_width, rel=1e-6)


@pytest.mark.parametrize("delta", [1e-8, 1e-10, 1e-12])
def test_barely_touching_crest_is_found(delta):
    """Raise c until the highest crest out of contact pokes above zero by delta: exactly one
    new patch appears around it, of width 2 sqrt(delta/kappa), kappa = -f''/2 at the crest
    (+ O(delta) relative); lowering c by 2 delta removes it again."""
    alpha, beta, phase = 0.1, 4.0, 0.3
    r = dry_contact(alpha, beta, phase)
    nodes = _extrema(alpha, beta, phase, 3.0 * math.sqrt(1.0 + abs(beta)))
    inner = nodes[1:-1]
    fn = f_ref(inner, r.c, alpha, beta, phase)
    d2 = -2.0 + 0.5 * beta * (np.pi / alpha) ** 2 * np.cos(np.pi * inner / alpha + phase)
    crests = (d2 < 0.0) & (fn < 0.0)
    i = np.flatnonzero(crests)[np.argmax(fn[crests])]
    xm, kappa = inner[i], -0.5 * d2[i]
    c_up = r.c - fn[i] + delta
    left, right = _patches(c_up, nodes, alpha, beta, phase)
    hit = np.flatnonzero((left < xm) & (xm < right))
    assert hit.size == 1, "the crest poking above zero was missed"
    width = right[hit[0]] - left[hit[0]]
    # f at the crest is known to ~1e-15, so delta is known to 1e-15/delta relative
    assert width == pytest.approx(2 * math.sqrt(delta / kappa), rel=1e-4 + 1e-15 / delta)
    left2, right2 = _patches(c_up - 2 * delta, nodes, alpha, beta, phase)
    assert not np.any((left2 < xm) & (xm < right2)), "a spurious patch at a crest below zero"
    assert left.size == left2.size + 1


# --------------------------------------------------------------------------------------------
# symmetries and provable properties
# --------------------------------------------------------------------------------------------
def assert_same_contact(r1, r2, tol=1e-11):
    assert r1.c == pytest.approx(r2.c, rel=tol, abs=tol)
    assert r1.n_patches == r2.n_patches
    err = np.max(np.abs(np.array(r1.patches) - np.array(r2.patches)))
    assert err <= tol, f"patches differ by {err:.2e}"


def assert_mirrored(r1, r2, tol=1e-11):
    assert r1.c == pytest.approx(r2.c, rel=tol, abs=tol)
    mirrored = -np.array(r2.patches)[::-1, ::-1]
    assert r1.n_patches == r2.n_patches
    err = np.max(np.abs(np.array(r1.patches) - mirrored))
    assert err <= tol, f"mirrored patches differ by {err:.2e}"


@pytest.mark.parametrize("alpha, beta, phase", GENERIC)
def test_half_period_shift_symmetry(alpha, beta, phase):
    """cos(theta + pi) = -cos(theta): (beta, phase) and (-beta, phase + pi) are one contact."""
    assert_same_contact(dry_contact(alpha, beta, phase), dry_contact(alpha, -beta, phase + np.pi))


@pytest.mark.parametrize("alpha, beta, phase", GENERIC)
def test_phase_reversal_mirrors(alpha, beta, phase):
    """f(-x; -phase) = f(x; phase): phase -> -phase mirrors the contact."""
    assert_mirrored(dry_contact(alpha, beta, phase), dry_contact(alpha, beta, -phase))


def test_large_beta_small_alpha_is_fast_and_exact():
    """The hardest corner of the brief: alpha = 0.005, |beta| = 100 (hundreds of patches)."""
    t0 = time.perf_counter()
    r = dry_contact(0.005, 100.0)
    wall = time.perf_counter() - t0
    assert wall < 2.0, f"took {wall:.2f} s"  # ~0.02 s measured; generous for slow CI
    assert r.n_patches > 100
    assert r.load == pytest.approx(LOAD, abs=1e-10)
    integral, bound = trapezoid_load(r, n=4_000_001)
    assert abs(integral - LOAD) <= bound
    assert_same_contact(r, dry_contact(0.005, -100.0, np.pi), tol=1e-9)


# Proof of the bounds: c -|beta|/2 - x^2 <= f <= c + |beta|/2 - x^2, and int max(0, d - x^2) dx
# = (4/3) d^(3/2), so (4/3)(c - |beta|/2)^(3/2) <= 4/3 <= (4/3)(c + |beta|/2)^(3/2).
def assert_c_bounds(r):
    assert 1.0 - 0.5 * abs(r.beta) - 1e-12 <= r.c <= 1.0 + 0.5 * abs(r.beta) + 1e-12


# Proof: |beta| <= 4 alpha^2/pi^2 gives f'' = -2 + (beta/2)(pi/alpha)^2 cos <= 0, so f is
# concave and {f > 0} is one interval.
@pytest.mark.parametrize("alpha, frac, phase", [(0.1, 1.0, 0.0), (0.5, -0.7, 1.0), (1.0, 0.3, 4.0)])
def test_concave_regime_has_one_patch(alpha, frac, phase):
    r = dry_contact(alpha, frac * 4 * alpha**2 / np.pi**2, phase)
    assert r.n_patches == 1
    assert_c_bounds(r)


# Monotonicity of c in beta is not tested: dc/dbeta = (1/2) int_contact cos(pi x/alpha + phase)
# dx / width has no fixed sign in general (it depends on where the patches sit in the period).


# --------------------------------------------------------------------------------------------
# property-based
# --------------------------------------------------------------------------------------------
@st.composite
def dry_params(draw):
    """alpha in [0.02, 1], beta in [-10, 10], phase in [0, 2 pi)."""
    alpha = draw(st.floats(0.02, 1.0))
    beta = draw(st.floats(-10.0, 10.0))
    phase = draw(st.floats(0.0, 2 * math.pi, exclude_max=True))
    return alpha, beta, phase


@given(dry_params())
def test_property_load_balance(params):
    r = dry_contact(*params)
    assert r.load == pytest.approx(LOAD, abs=1e-11)
    integral, bound = trapezoid_load(r)
    assert abs(integral - LOAD) <= bound, (
        f"trapezoid int p off 4/3 by {integral - LOAD:.3e} > bound {bound:.2e}"
    )
    assert_c_bounds(r)


@given(dry_params())
def test_property_patches_sorted_disjoint_roots(params):
    r = dry_contact(*params)
    assert r.n_patches == len(r.patches) >= 1
    assert_patches_are_exact(r)
    widths = [b - a for a, b in r.patches]
    assert r.total_contact_width == pytest.approx(math.fsum(widths), rel=1e-14)
    assert r.mean_patch_width == pytest.approx(r.total_contact_width / r.n_patches, rel=1e-14)


@given(dry_params())
def test_property_symmetries(params):
    alpha, beta, phase = params
    r = dry_contact(alpha, beta, phase)
    assert_same_contact(r, dry_contact(alpha, -beta, phase + np.pi))
    assert_mirrored(r, dry_contact(alpha, beta, -phase))


@given(st.floats(0.02, 1.0), st.floats(-1.0, 1.0), st.floats(0.0, 2 * math.pi, exclude_max=True))
def test_property_concave_regime_one_patch(alpha, frac, phase):
    assert dry_contact(alpha, frac * 4 * alpha**2 / np.pi**2, phase).n_patches == 1


# --------------------------------------------------------------------------------------------
# result object
# --------------------------------------------------------------------------------------------
def test_result_grid_pressure_and_serialisation():
    r = dry_contact(0.1, 4.0, 0.7)
    assert isinstance(r, DryContact)
    # grid: covers 1.1 X, p exact, >= 20 points per patch and per period 2 alpha
    X = half_width(r.c, r.beta)
    assert r.x[0] == pytest.approx(-1.1 * X) and r.x[-1] == pytest.approx(1.1 * X)
    assert np.all(np.diff(r.x) > 0)
    # same formula, different association of pi x/alpha: agrees to rounding
    np.testing.assert_allclose(
        r.p, np.maximum(0.0, f_ref(r.x, r.c, 0.1, 4.0, 0.7)), rtol=0, atol=1e-13
    )
    np.testing.assert_array_equal(r.pressure(r.x), r.p)
    assert isinstance(r.pressure(0.0), float)
    assert np.max(np.diff(r.x)) <= 2 * r.alpha / 20
    for a, b in r.patches:
        assert np.count_nonzero((r.x >= a) & (r.x <= b)) >= 20
    # frozen, read-only arrays
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.c = 0.0
    with pytest.raises(ValueError):
        r.x[0] = 0.0
    # JSON: scalars and patches, no arrays
    d = r.to_dict()
    back = json.loads(json.dumps(d))
    assert back["c"] == r.c and back["n_patches"] == r.n_patches
    assert back["patches"] == [list(p) for p in r.patches]
    for key in (
        "alpha",
        "beta",
        "phase",
        "mean_patch_width",
        "total_contact_width",
        "model",
        "method",
    ):
        assert key in back
    assert not any(isinstance(v, np.ndarray) for v in d.values())


# --------------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------------
BAD = [
    ("alpha", 0.0),
    ("alpha", -1.0),
    ("alpha", float("nan")),
    ("alpha", float("inf")),
    ("alpha", "abc"),
    ("alpha", None),
    ("beta", float("nan")),
    ("beta", float("inf")),
    ("beta", -float("inf")),
    ("beta", None),
    ("phase", float("nan")),
    ("phase", float("inf")),
    ("phase", "x"),
    ("tol", 0.0),
    ("tol", -1e-3),
    ("tol", float("nan")),
]


@pytest.mark.parametrize("name, value", BAD)
@pytest.mark.parametrize("beta0", [0.0, 2.0])
def test_invalid_parameters_raise_naming_them(name, value, beta0):
    kwargs = {"alpha": 0.1, "beta": beta0, "phase": 0.0, "tol": 1e-12, name: value}
    with pytest.raises(ValueError) as info:
        dry_contact(**kwargs)
    msg = str(info.value)
    assert msg.startswith(f"{name} must be a finite"), msg
    assert "got" in msg and repr(value) in msg, msg
    if name in ("alpha", "tol"):
        assert "> 0" in msg


def test_alpha_message_example():
    with pytest.raises(ValueError, match=r"^alpha must be a finite number > 0, got -1\.0$"):
        dry_contact(-1.0, 1.0)


def test_absurdly_small_alpha_is_refused_not_attempted():
    with pytest.raises(ValueError, match="alpha"):
        dry_contact(1e-9, 100.0)
