"""method="shooting" (the paper's RK45 shooting baseline) against the Newton solver.

Reference: the Newton (Hermite-Simpson) solve at tol 1e-9, an independent discretisation.
The two must agree within the sum of their error estimates: shooting's estimate is the
difference between its solves at RK rtol and rtol/10, Newton's a Richardson estimate.
"""

import pytest

from softlube import numerics as n
from softlube.numerics.crosscheck.shooting import solve_shooting
from softlube.numerics.reference_problems import PAPER_PANEL
from softlube.numerics.relative_error import max_relative_error


@pytest.mark.parametrize("name", ["smooth_lam0.5", "smooth_lam100"])
def test_shooting_agrees_with_newton(name):
    params = PAPER_PANEL[name]
    ref = n.solve(params, tol=1e-9)
    sh = n.solve(params, tol=1e-6, method="shooting")
    assert sh.method == "shooting" and sh.model == "full"
    # measured: 4.4e-10 (lam 0.5) and 1.8e-10 (lam 100) against summed estimates 8.5e-10 and
    # 3.4e-10 (at this level the Newton reference's own error counts)
    assert max_relative_error(ref, sh) <= sh.error_estimate + ref.error_estimate
    assert abs(sh.load - 4.0 / 3.0) < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", ["pattern_lam0.05", "pattern_lam2", "large_lam1000"])
def test_shooting_agrees_with_newton_patterned(name):
    params = PAPER_PANEL[name]
    ref = n.solve(params, tol=1e-9)
    sh = solve_shooting(params, tol=1e-6)
    # measured error / summed estimates: 0.63 (lam 0.05), 0.06 (lam 2), 0.19 (lam 1000)
    assert max_relative_error(ref, sh) <= sh.error_estimate + ref.error_estimate


def test_shooting_reports_stiffness():
    """An evaluation budget too small for the film's explicit-step limit: ConvergenceError
    naming stiffness (the same path as a genuinely stiff scene, just reached sooner)."""
    with pytest.raises(n.ConvergenceError) as info:
        solve_shooting(PAPER_PANEL["smooth_lam0.05"], tol=1e-6, max_fev=200)
    assert info.value.stage == "shooting: stiffness"
    assert "stiff" in info.value.message


def test_shooting_rejects_other_models():
    with pytest.raises(ValueError, match="model"):
        solve_shooting(PAPER_PANEL["smooth_lam5"], tol=1e-6, model=object())
