"""Property-based tests (Hypothesis) of the full solver.

Parameters come from tests/box_strategies.py: the fast box (lam in [0.05, 1e4] log-uniform,
alpha in [0.1, 1], 0.05 <= |beta| <= 2, any phase; a solve well under a second) in the
fast suite, the whole box (lam down to 1e-3, alpha down to 0.02, |beta| up to 10) behind
--runslow. Every check can fail: the film and the load are recomputed here with their own
formulas, the symmetry partner is solved on a different path and mesh, and the error
estimate is read and compared with a much tighter solve.
"""

import dataclasses
import math

import numpy as np
import pytest
from box_strategies import budget, fast_box, whole_box
from flux_check import flux_defect
from hypothesis import example, given, settings
from scipy.interpolate import CubicSpline

from softlube import numerics as n
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS

OTHER_PATH = dataclasses.replace(DEFAULT_SETTINGS, lam_rigid=50.0, n_pattern=16)


def _check_invariants(s, tol, split=1e-4):
    P = s.params
    g = s.x**2 + 0.5 * P.beta * np.cos(math.pi * s.x / P.alpha + P.phase)
    assert np.abs(s.h - (s.p + g - s.c)).max() <= 1e-13 * max(1.0, np.abs(g).max())
    assert s.h.min() > 0 and s.mu > 0 and s.h_star > 0
    # load by a spline through the nodal p (tails odd, cancelling on the symmetric domain):
    # measured <= 7.8e-11 on the panel at tol 1e-8; bounded by tol here
    load = CubicSpline(s.x, s.p).integrate(s.x[0], s.x[-1])
    assert abs(load - 4.0 / 3.0) < tol, load - 4.0 / 3.0
    assert flux_defect(s) < 1e-2
    # the cylinder-form parts (shear + pressure projection) are integrated on the solver's
    # mesh without their own error control; see test_whole_box_solves_or_says_why
    assert abs(s.drag_shear + s.drag_pressure - s.drag) < split * s.drag


@settings(max_examples=budget(12))
@given(fast_box())
def test_invariants(params):
    _check_invariants(n.solve(params, tol=1e-6), 1e-6)


# The estimate is an estimate, not a bound: against the independent reference the error is
# 0.48-1.09 times it on the panel (tests/test_independent_reference.py), and Hypothesis
# found 1.008 at lam = 0.05, alpha = 0.1, beta = -0.05 (tol 1e-5 against tol 1e-10). The
# band used here and there is error <= 3 estimate.
BAND = 3.0


@settings(max_examples=budget(4))
@given(fast_box())
def test_phase_shift_symmetry_on_a_different_path(params):
    """(beta, phase) and (-beta, phase + pi) are one surface; the partner starts at lam0 = 50
    with 16 nodes per period, so the two errors are independent and bounded by the
    estimates (the same path would agree to rounding whatever the answer)."""
    a = n.solve(params, tol=1e-6)
    partner = n.Params(params.lam, params.alpha, -params.beta, params.phase + math.pi)
    b = n.solve(partner, tol=1e-6, settings=OTHER_PATH)
    assert relative_errors(a, b).max() <= BAND * (a.error_estimate + b.error_estimate)


@settings(max_examples=budget(5))
@given(fast_box())
@example(n.Params(0.049999999999999996, 0.1, -0.05, 2.996056226339143e-06))  # found: 1.008x
# found: 3.005x, when the final meshes halved the pattern floor where it is weak (Richardson's
# coarse mesh then had 3 intervals per period); 0.78x since they keep the whole floor
@example(n.Params(4861.938215239707, 0.1, 0.05, 2.996056226339143e-06))
def test_error_estimate_bounds_the_error_of_a_loose_solve(params):
    """Against a solve at tol 1e-9 (its own estimate is in the bound, so this reads both
    estimates): the error at tol 1e-5 is within the band."""
    a = n.solve(params, tol=1e-5)
    b = n.solve(params, tol=1e-9)
    err = relative_errors(b, a).max()
    assert err <= BAND * (a.error_estimate + b.error_estimate), (err, a.error_estimate)


@pytest.mark.slow
@settings(max_examples=budget(2))  # 4 took 456 s: small lam with a strong, short pattern
@given(whole_box())  # costs minutes per solve (numerics/NOTES.md)
@example(n.Params(1e-3, 0.02, -8.712325143814088, 2.996056226339143e-06))  # found: split 1.35e-4
def test_whole_box_solves_or_says_why(params):
    """Across the whole box a solve either meets the invariants or raises a
    ConvergenceError with its diagnostics (a continuum of steady states exists there,
    numerics/NOTES.md): never a silently wrong answer.

    Found by this test (kept in the example database): at lam = 1e-3, alpha = 0.02,
    beta = -8.71 (pattern slope amplitude beta k/2 = 684) the uncontrolled cylinder-form
    split misses the wall-form drag by 1.35e-4 relative at tol 1e-6 (mu itself is the wall
    form); the whole-box bound on the split is 1e-3."""
    try:
        s = n.solve(params, tol=1e-6)
    except n.ConvergenceError as exc:
        d = exc.diagnostics()
        assert d["stage"] and d["iterations"] > 0 and d["params"]
        return
    _check_invariants(s, 1e-6, split=1e-3)
