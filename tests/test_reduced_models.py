"""Reduced models (rigid, homogenised, dry) and model="auto" against the full model.

Each reduced model's error_estimate is its own error (the size of its first neglected
term); here it must bound the measured error against the full Newton solve at tol 1e-10
(whose own error is far below the reduced models' errors). The exact constants coded in
numerics (which may not import asymptotics) are compared with the SymPy derivations.
"""

import functools
import math

import pytest
import sympy as sp
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from softlube import numerics as n
from softlube.numerics.reduced import dry as dry_model
from softlube.numerics.reduced import rigid
from softlube.numerics.relative_error import max_relative_error


def _full(params, tol=1e-10):
    return n.solve(params, tol=tol)


# -- constants ----------------------------------------------------------------------------
@functools.cache
def _exact_constants():
    """The rigid model's constants from the SymPy derivations (asymptotics), exact: the
    order-5 smooth hierarchy (~2 s) and the two-scale eps^2 lift coefficient (~3 s)."""
    from softlube.asymptotics import small_deformation as sd
    from softlube.asymptotics import two_scale as ts

    h = sd.smooth_hierarchy(5)
    return {
        "D0": h.D[0],
        "D2": h.D[2],
        "D4": h.D[4],
        "L0": h.Lint[1],
        "L2": h.Lint[3],
        "L4": h.Lint[5],
        "S0": h.S[0],
        "S2": h.S[2],
        "S4": h.S[4],
        "pattern_c_eps2": sp.Rational(2, 7) * ts.coefficient("L", 2) / h.Lint[1],
    }


def test_rigid_constants_match_asymptotics():
    k = rigid.rigid_constants()
    assert set(k) == set(_exact_constants())
    for name, exact in _exact_constants().items():
        assert k[name] == pytest.approx(float(exact), rel=1e-15, abs=0), name


def test_rigid_expansion_coefficients_derived():
    """C1, C2, M1, M2, H1, H2 from the exact (asymptotics) constants, not from the code's own:
    expand the fixed-load law (C/C0)^(7/2) = L(Lambda)/L0, Lambda^2 = t (C/C0)^-5,
    mu/mu0 = (D/D0)(C/C0)^(-1/2), h*/(S0 C0) = (H*/S0)(C/C0) in t."""
    t, a, b = sp.symbols("t a b")
    K = _exact_constants()
    r = 1 + a * t + b * t**2
    lam2 = t * r**-5
    L = K["L0"] + K["L2"] * lam2 + K["L4"] * lam2**2
    eq = sp.series(r ** sp.Rational(7, 2) - L / K["L0"], t, 0, 3).removeO()
    sol = sp.solve([eq.coeff(t, 1), eq.coeff(t, 2)], [a, b], dict=True)[0]
    mu = sp.series(
        ((K["D0"] + K["D2"] * lam2 + K["D4"] * lam2**2) / K["D0"] * r ** -sp.Rational(1, 2)).subs(
            sol
        ),
        t,
        0,
        3,
    ).removeO()
    H = sp.series(
        ((K["S0"] + K["S2"] * lam2 + K["S4"] * lam2**2) / K["S0"] * r).subs(sol), t, 0, 3
    ).removeO()
    for name, v in (
        ("C1", sol[a]),
        ("C2", sol[b]),
        ("M1", mu.coeff(t, 1)),
        ("M2", mu.coeff(t, 2)),
        ("H1", H.coeff(t, 1)),
        ("H2", H.coeff(t, 2)),
    ):
        assert getattr(rigid, name) == pytest.approx(float(v), rel=1e-12), name


def test_dry_constants_match_asymptotics():
    from softlube.asymptotics import small_lambda as sl

    assert dry_model.HSTAR_PREFACTOR == pytest.approx(float(sl.hstar_prefactor()), rel=1e-15)
    assert dry_model.MU_PREFACTOR == pytest.approx(float(sl.mu_prefactor()), rel=1e-14)


# -- each estimate bounds its measured error -------------------------------------------------
@pytest.mark.parametrize(
    "case",
    [
        (100.0, 0.1, 0.0),
        (1e3, 0.1, 0.0),
        (1e4, 0.1, 0.0),
        (1e3, 1.0, 0.5),
        (1e4, 0.6, 4.0),
        (300.0, 0.6, 4.0),
    ],
)
def test_rigid_estimate_bounds_error(case):
    params = n.Params(*case)
    r = n.solve(params, model="rigid")
    assert r.model == "rigid"
    err = max_relative_error(_full(params), r)
    # measured error/estimate 0.297-0.539 on these scenes (SAFETY = 2 on the first neglected
    # term); smooth and lam >= 1e3 the estimate is the next term itself (0.497, 0.500): the
    # estimate is pinned from both sides, so an inflated one fails as a low one does
    assert 0.25 * r.error_estimate <= err <= r.error_estimate
    if case[2] == 0.0 and case[0] >= 1e3:
        assert err == pytest.approx(0.5 * r.error_estimate, rel=0.05)


# (lam, alpha, beta): measured error/estimate (SAFETY = 2, clearance at the crest); the lower
# bound is a third of it, so an estimate inflated 3x fails as one below the error does. The
# beta = 10 scenes are the issue's: with the clearance sqrt(b^2 - a^2) and SAFETY = 3 the
# estimate was 1.9-2.2x below the error there (benchmarks/auto_homogenised.py).
HOMOGENISED_RATIOS = {
    (100.0, 0.1, 1.0): 0.077,
    (5.0, 0.05, 1.0): 0.140,
    (20.0, 0.05, 2.0): 0.205,
    (1e3, 0.6, 4.0): 0.113,
    (2.0, 0.1, 0.5): 0.097,
    (3.0, 0.05, 10.0): 0.046,
    (5.0, 0.02, 10.0): 0.074,
    (100.0, 0.05, 10.0): 0.507,
    (1e3, 0.05, 10.0): 0.485,
}


@pytest.mark.parametrize("case", list(HOMOGENISED_RATIOS))
def test_homogenised_estimate_bounds_error(case):
    params = n.Params(*case)
    h = n.solve(params, tol=1e-8, model="homogenised")
    assert h.model == "homogenised"
    err = max_relative_error(_full(params), h)
    assert HOMOGENISED_RATIOS[case] / 3 * h.error_estimate <= err <= h.error_estimate
    assert h.load == pytest.approx(4.0 / 3.0, abs=1e-9)


def test_rigid_estimate_on_its_own_has_the_orders_of_its_neglected_terms():
    """Smooth: SAFETY times the O(t^2) terms, t = Lambda0^2 = (1/36)(48/L0)^(10/7) lam^(-6/7),
    so its log-slope in lam is -12/7; a short pattern (ahat <= 1/4) adds (8/7) eps^2,
    eps = beta/(2|c|), which quadruples when beta doubles and dominates at large lam."""
    e = [rigid.rigid_error(n.Params(lam, 0.1, 0.0)) for lam in (1e6, 1e7)]
    assert math.log10(e[1] / e[0]) == pytest.approx(-12 / 7, abs=2e-3)
    p1, p2 = n.Params(1e6, 0.02, 0.5), n.Params(1e6, 0.02, 1.0)
    pattern = [rigid.rigid_error(p) - e[0] for p in (p1, p2)]
    assert pattern[1] / pattern[0] == pytest.approx(4.0, rel=1e-2)


def test_rigid_estimate_of_a_long_wave_is_first_order_in_eps():
    """A pattern that is no short wave (ahat = alpha/C^(1/2) > 1/4) offsets the contact
    locally, an O(eps) change of C: its estimate term is 2 |eps|, which doubles when beta
    doubles (the short-wave eps^2 term would quadruple). At (200, 1, 0.25, pi/2) the true
    error against a tol-1e-9 full solve (2.1e-3) is above what the eps^2 term would claim
    (2.0e-3) and far below the estimate."""
    smooth = rigid.rigid_error(n.Params(200.0, 1.0, 0.0))
    p1, p2 = n.Params(200.0, 1.0, 0.25), n.Params(200.0, 1.0, 0.5)
    c = abs(n.solve(p1, model="rigid").c)
    assert 1.0 / math.sqrt(c) > 0.25  # a long wave
    pattern = [rigid.rigid_error(p) - smooth for p in (p1, p2)]
    assert pattern[1] / pattern[0] == pytest.approx(2.0, rel=1e-2)
    p = n.Params(200.0, 1.0, 0.25, math.pi / 2)
    r = n.solve(p, model="rigid")
    eps = pattern[0] / (2.0 * rigid.SAFETY)  # the term is SAFETY 2|eps|
    short_wave_claim = smooth + rigid.SAFETY * rigid.PATTERN_C_EPS2 * eps * eps
    err = max_relative_error(n.solve(p, tol=1e-9), r)
    assert short_wave_claim < err <= r.error_estimate


def test_dry_estimate_on_its_own_decays_as_lam_to_the_third():
    """max(2 sqrt(2/27) lam^(1/2), lam^(1/3)): the two cross at lam = 38.4, so on the model's
    range lam <= 0.3 the estimate is lam^(1/3) (the h* and mu term) throughout."""
    lams = (1e-4, 1e-3, 0.1, 0.3)
    e = [dry_model.dry_error(n.Params(lam, 0.1, 0.0)) for lam in lams]
    assert e == pytest.approx([lam ** (1 / 3) for lam in lams], rel=1e-14)


def test_homogenised_estimate_is_second_order_in_alpha():
    """The estimate on its own: E = O(alpha^2) (k^-2 times alpha-free local terms), so halving
    alpha quarters it, whatever the solution's other errors."""
    e = [
        n.solve(n.Params(5.0, a, 1.0), tol=1e-9, model="homogenised").error_estimate
        for a in (0.1, 0.05)
    ]
    assert e[0] / e[1] == pytest.approx(4.0, rel=0.02)


def test_homogenised_without_a_pattern_is_the_smooth_full_model():
    """At beta = 0 the period averages are the plain powers of the gap: the homogenised
    model is the full one, and its answer differs by the discretisation alone (measured
    2.2e-9 at tol 1e-8, its Richardson estimate 2.2e-9)."""
    params = n.Params(5.0, 0.1, 0.0)
    h = n.solve(params, tol=1e-8, model="homogenised")
    err = max_relative_error(_full(params), h)
    # the estimate is then the Richardson discretisation part alone, and honest: pinned from
    # both sides (a factor off in |Q_n - Q_n/2|/15 shows)
    assert err <= 1e-8
    assert 0.3 * h.error_estimate <= err <= 3.0 * h.error_estimate


def test_homogenised_error_is_second_order_in_alpha():
    """The first neglected term is O(alpha^2): halving alpha quarters the measured error
    (measured ratio 3.8 at lam = 5, beta = 1, alpha 0.1 -> 0.05)."""
    errs = [
        max_relative_error(
            _full(n.Params(5.0, a, 1.0), 1e-9),
            n.solve(n.Params(5.0, a, 1.0), tol=1e-9, model="homogenised"),
        )
        for a in (0.1, 0.05)
    ]
    assert 3.0 < errs[0] / errs[1] < 5.0


def test_homogenised_says_when_it_is_useless():
    """lam = 0.05, alpha = 0.1, beta = 1: the full model's crests nearly touch (the mean gap
    comes within 3% of beta/2); the averaged model still has a solution, but its estimate
    exceeds 1 (measured 146 with the crest clearance; the true error in c is 0.31) so auto can
    never pick it."""
    params = n.Params(0.05, 0.1, 1.0)
    h = n.solve(params, tol=1e-6, model="homogenised")
    assert h.error_estimate > 1.0
    assert max_relative_error(_full(params, 1e-8), h) <= h.error_estimate


@pytest.mark.parametrize("lam", [1e-3, 1e-2, 0.1])
def test_dry_estimate_bounds_error(lam):
    params = n.Params(lam, 0.1, 0.0)
    d = n.solve(params, model="dry")
    err = max_relative_error(_full(params, 1e-9), d)
    # measured error/estimate 0.509-0.570 (the estimate's constants were measured on
    # lam in [1e-3, 0.3]; see numerics/reduced/dry.py): pinned from both sides
    assert 0.4 * d.error_estimate <= err <= d.error_estimate


def test_dry_refuses_what_it_cannot_give():
    with pytest.raises(ValueError, match="beta"):
        n.solve(n.Params(1e-3, 0.1, 1.0), model="dry")
    with pytest.raises(ValueError, match="lam"):
        n.solve(n.Params(1.0, 0.1, 0.0), model="dry")
    with pytest.raises(ValueError, match="lam"):
        n.solve(n.Params(1.0, 0.1, 0.0), model="rigid")


# -- auto ------------------------------------------------------------------------------------
@settings(max_examples=8, deadline=None)
@given(
    log_lam=st.floats(-1.5, 4.0),
    alpha=st.floats(0.02, 1.0),
    beta=st.floats(-10.0, 10.0),
    log_tol=st.sampled_from([-2, -3, -4, -6]),
)
# the scenes: auto took the homogenised model 1.84e-2 and 2.0e-3 off
@example(log_lam=math.log10(3.0), alpha=0.05, beta=10.0, log_tol=-2)
@example(log_lam=math.log10(5.0), alpha=0.02, beta=10.0, log_tol=-3)
def test_auto_never_exceeds_tol(log_lam, alpha, beta, log_tol):
    params = n.Params(10.0**log_lam, alpha, beta)
    tol = 10.0**log_tol
    try:
        ref = _full(params, tol=max(1e-3 * tol, 1e-10))
    except n.ConvergenceError:
        assume(False)
    a = n.solve(params, tol=tol, model="auto")
    assert a.notes[-1].startswith(f"{a.model}: ")  # the last note names the model returned
    assert max_relative_error(ref, a) <= tol


def test_auto_picks_the_cheap_model_where_it_suffices():
    r = n.solve(n.Params(1e4, 0.1, 0.0), tol=1e-5, model="auto")
    assert r.model == "rigid" and "rigid: estimate" in r.notes[-1]
    f = n.solve(n.Params(1e4, 0.1, 0.0), tol=1e-8, model="auto")
    assert f.model == "full" and any(s.startswith("rigid: estimate") for s in f.notes)
    # estimate 7.4e-4: chosen at tol 2e-3 (<= tol/2), not at tol 1e-3 (the margin)
    h = n.solve(n.Params(100.0, 0.1, 1.0), tol=2e-3, model="auto")
    assert h.model == "homogenised"
    assert max_relative_error(_full(h.params, 1e-9), h) <= 2e-3
    assert n.solve(n.Params(100.0, 0.1, 1.0), tol=1e-3, model="auto").model == "full"
