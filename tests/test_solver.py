"""The full solver on the reference panel: invariants, exact limits, a second method."""

import dataclasses
import math

import numpy as np
import pytest
from domain_check import restricted
from flux_check import flux_defect
from scipy.interpolate import CubicSpline

from softlube import numerics as n
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.full_hooks import solve_newton
from softlube.numerics.solvers.truncation import truncation_estimate
from softlube.verification.slopes import fit_slope, local_slopes


@pytest.mark.parametrize("name", list(PANEL))
def test_panel_invariants(panel_solutions, name):
    s = panel_solutions[name]
    P = s.params
    assert s.method == "newton" and s.model == "full"
    # (the estimate's honesty is tested against an independent reference in
    # test_independent_reference.py; "estimate <= tol/2" cannot fail: the solver raises)
    # the returned film is h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c (recomputed
    # here, not with the solver's geometry), and it is positive
    g = s.x**2 + 0.5 * P.beta * np.cos(math.pi * s.x / P.alpha + P.phase)
    assert np.abs(s.h - (s.p + g - s.c)).max() <= 1e-13 * max(1.0, np.abs(g).max())
    assert s.h.min() > 0
    # load balance by an independent quadrature: a not-a-knot cubic spline through the
    # nodal p on the symmetric domain (the far-field tails are odd, ~ -lam/(3x^3), and
    # cancel to O(lam^2 X^-7)); measured |int - 4/3| <= 7.8e-11 (phase case) at tol 1e-8
    assert s.x[0] == pytest.approx(-s.x[-1], rel=1e-12)
    load = CubicSpline(s.x, s.p).integrate(s.x[0], s.x[-1])
    assert abs(load - 4.0 / 3.0) < 2.5e-10, load - 4.0 / 3.0
    # momentum balance over the film: cylinder-form parts equal the wall-form drag; the
    # parts are integrated on the same mesh without their own error control, measured
    # |mismatch| <= 9.8e-8 relative on this panel at tol 1e-8
    assert abs(s.drag_shear + s.drag_pressure - s.drag) < 2e-7 * abs(s.drag)
    assert s.mu > 0
    x, L = s.cumulative_lift()
    assert np.all(np.diff(x) > 0) and L.shape == x.shape
    x, D = s.cumulative_drag()
    assert D.shape == x.shape
    d = s.to_dict()
    for key in (
        "lam",
        "alpha",
        "beta",
        "phase",
        "model",
        "method",
        "c",
        "h_star",
        "mu",
        "load",
        "error_estimate",
        "nodes",
        "iterations",
        "wall_s",
    ):
        assert key in d
    assert d["wall_s"] > 0 and d["nodes"] == s.x.size


@pytest.mark.parametrize("name", list(PANEL))
def test_constant_flux_between_nodes(panel_solutions, name):
    # pointwise defect of the interpolant (O(d^4 p^(5))), measured <= 3.6e-4 at tol 1e-8
    assert flux_defect(panel_solutions[name]) < 1e-3


def test_flux_defect_shrinks_with_tol():
    # smooth case: the whole mesh adapts (measured: 157x smaller from tol 1e-5 to 1e-9).
    # With a pattern the far-field spacing is pinned by the pattern floor, so the pointwise
    # defect there stays put while the scalars still converge (profile case: 9.80e-6 at
    # both tol 1e-5 and 1e-9).
    params = PANEL["smooth_mid"]
    coarse = flux_defect(n.solve(params, tol=1e-5))
    fine = flux_defect(n.solve(params, tol=1e-9))
    # error ~ kappa^4 ~ tol: 4 decades of tol should buy well over 1.5 decades of defect
    assert fine < coarse / 30, f"defect {coarse:.2e} at tol 1e-5 vs {fine:.2e} at tol 1e-9"


# slow tier: two solve_bvp solves at tol 1e-8 (~12 s CPU); the fast tier reads the estimate
# against the independent reference instead (tests/test_independent_reference.py, same band)
@pytest.mark.slow
def test_error_estimate_bounds_true_error():
    """The reported estimate against the error from a much tighter solve_bvp solution
    (tol 1e-8; it shares the closure and domain with Newton, which at tol 1e-5, 1e-6 is
    far below the errors checked): error <= 3 estimate + the bvp's estimate, and the
    estimate is not 100x pessimistic (measured error/estimate 0.9-1.1 against the
    independent reference, tests/test_independent_reference.py)."""
    for key in ("smooth_mid", "profile"):
        params = PANEL[key]
        ref = n.solve(params, tol=1e-8, method="bvp")
        for tol in (1e-5, 1e-6):
            s = n.solve(params, tol=tol)
            err = relative_errors(ref, s).max()
            assert err <= 3 * s.error_estimate + ref.error_estimate, (key, tol, err)
            assert err >= s.error_estimate / 100 - ref.error_estimate, (key, tol, err)


# smooth_slow (lam = 0.01) is the slow tier's: solve_bvp takes ~29 s there (quiet machine),
# a quarter of the fast suite's budget; the fast tier keeps four scenes (n_pattern, the one
# mutant this check is the first to catch, fails at profile)
@pytest.mark.parametrize(
    "key",
    [
        pytest.param("smooth_slow", marks=pytest.mark.slow),
        "smooth_mid",
        "profile",
        "rough_fast",
        "phase",
    ],
)
def test_newton_agrees_with_bvp(panel_solutions, key):
    """solve_bvp shares with Newton the far-field closure (numerics.far_field), the
    geometry, and its start: the Newton solution at tol 1e-4, its mesh and its domain
    (x_hat = 30). It checks the discretisation and mesh control, not the truncation or
    the branch (tests/references/collocation.py shares only the equations)."""
    a = panel_solutions[key]
    b = n.solve(a.params, tol=1e-8, method="bvp")
    assert b.method == "bvp"
    for q in ("c", "h_star", "mu"):
        va, vb = getattr(a, q), getattr(b, q)
        err = abs(va - vb) / max(abs(va), a.h_star)
        bound = 2 * (a.error_estimate + b.error_estimate) + 1e-11
        assert err < bound, f"{q}: newton {va!r} vs bvp {vb!r}: {err:.2e} > {bound:.2e}"
    # cumulative forces at the last node: the truncation points agree to ~1e-9 relative (X is
    # set from c on each method's own mesh), the integrand there is ~lam/X^2, so the gap is
    # negligible; the cylinder-form parts are not error-controlled, hence 2e-7 (as above)
    assert a.x[-1] == pytest.approx(b.x[-1], rel=1e-6)
    assert abs(a.cumulative_drag()[1][-2] - b.cumulative_drag()[1][-2]) < 2e-7 * a.drag
    assert abs(a.cumulative_lift()[1][-2] - b.cumulative_lift()[1][-2]) < 1e-8


def test_small_lam_approaches_dry_contact():
    """As lam -> 0 the smooth solution tends to the dry contact c = 1, p = 1 - x^2.

    The films have thickness h* ~ lam^(1/2), so 1 - c ~ lam^(1/2): the local log-log
    slopes must fall toward 1/2 as lam decreases, and h* must scale the same way."""
    lams = [1e-3, 4e-3, 1.6e-2]
    sols = [n.solve(n.Params(lam, 0.1, 0.0), tol=1e-9) for lam in lams]
    gap = np.array([1.0 - s.c for s in sols])
    hs = np.array([s.h_star for s in sols])
    slopes = local_slopes(lams, gap)
    assert slopes[0] < slopes[1], f"slopes {slopes} do not fall toward 1/2"
    assert abs(slopes[0] - 0.5) < 0.04, f"local exponent {slopes[0]:.3f} vs 1/2"
    hslope = local_slopes(lams, hs)
    assert abs(hslope[0] - 0.5) < 0.04
    # the pressure approaches the dry profile (max deviation halves with each factor 4)
    dev = [np.abs(s.p - np.maximum(1 - s.x**2, 0)).max() for s in sols]
    assert dev[0] < dev[1] < dev[2] and dev[0] < 0.025
    # prefactors: h*/lam^(1/2) -> sqrt(6)/9 and mu/lam^(1/2) -> k' = 0.92604
    # (asymptotics.small_lambda). With corrections ~ A lam^q (q unknown, measured 0.38 and
    # 0.37) the three points give the limit r0 - (r1 - r0)/(4^q - 1); measured 0.27268
    # (0.19% from sqrt(6)/9) and 0.91628 (1.05% from k', the next correction is not a
    # pure power); bounds ~2.5x those.
    from softlube.asymptotics.small_lambda import hstar_prefactor, mu_prefactor

    for vals, exact, bound in (
        (hs, float(hstar_prefactor()), 0.005),
        ([s.mu for s in sols], float(mu_prefactor()), 0.025),
    ):
        r = np.asarray(vals) / np.sqrt(lams)
        ratio = (r[2] - r[1]) / (r[1] - r[0])  # 4^q
        limit = r[0] - (r[1] - r[0]) / (ratio - 1.0)
        assert abs(limit / exact - 1.0) < bound, (limit, exact)


def test_large_lam_approaches_rigid_law():
    """lam -> inf: |c| -> (pi lam^2/128)^(2/7), mu -> lam 2pi/(8|c|^(1/2)) (small-deformation
    limit, D0 = 2 pi, L0 = 3 pi/8). The relative corrections are O(Lambda^2) with
    Lambda = lam |c|^(-5/2)/6 ~ lam^(-3/7): measured exponent must be -6/7."""
    lams = np.array([1e3, 1e4, 1e5])
    ec, em = [], []
    for lam in lams:
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10)
        law = (math.pi * lam * lam / 128.0) ** (2.0 / 7.0)
        ec.append(abs(abs(s.c) / law - 1.0))
        em.append(abs(s.mu / (lam * 2 * math.pi / (8 * math.sqrt(law))) - 1.0))
    for name, e in (("c", ec), ("mu", em)):
        slope = fit_slope(lams, e).slope
        assert abs(slope + 6.0 / 7.0) < 0.02, f"{name}: exponent {slope:.4f} vs -6/7"
    # prefactors, not only the exponent: the corrections are k Lambda0^2 (1 + O(Lambda0^2)),
    # Lambda0 = lam C0^(-5/2)/6, with k derived exactly in asymptotics.large_lambda
    # (k_c = -0.84933, k_mu = 0.080134). Measured at lam = 1e5 (Lambda0 = 0.0169):
    # |e_c/Lambda0^2 - k_c| = 6.5e-5, |e_mu/Lambda0^2 - k_mu| = 6.4e-6, shrinking 7.2x from
    # lam = 1e4 like Lambda0^2; the Newton error (1e-10) enters as 1e-10/Lambda0^2 = 3e-7.
    from softlube.asymptotics.large_lambda import laws

    L = laws()
    lam0 = float(L["Lambda0_prefactor"]) * lams[-1] ** (-3.0 / 7.0)
    kc, kmu = float(L["c_large_lam_Lambda2_relative"]), float(L["mu_large_lam_Lambda2_relative"])
    assert abs(-ec[-1] / lam0**2 - kc) < 2e-4, (-ec[-1] / lam0**2, kc)  # |c| < law here
    assert abs(em[-1] / lam0**2 - kmu) < 2e-5, (em[-1] / lam0**2, kmu)


def test_phase_shift_symmetry_on_a_different_path():
    """(beta, phase) and (-beta, phase + pi) are the same surface. Solved the same way the
    two agree to rounding (2e-16) whatever the answer, so the second solve here takes a
    different path and mesh: start speed 50 instead of 5 and 16 instead of 12 nodes per
    period; both errors are then independent and bounded by their estimates."""
    a = n.solve(n.Params(2.0, 0.3, 1.5, 0.4), tol=1e-8)
    other = dataclasses.replace(DEFAULT_SETTINGS, lam_rigid=50.0, n_pattern=16)
    b = n.solve(n.Params(2.0, 0.3, -1.5, 0.4 + math.pi), tol=1e-8, settings=other)
    assert b.nodes != a.nodes and b.path.start_lam == 50.0
    change = relative_errors(a, b).max()
    assert 0 < change <= a.error_estimate + b.error_estimate, change


def test_convergence_error_carries_diagnostics():
    with pytest.raises(n.ConvergenceError) as info:
        solve_newton(
            n.Params(0.5, 0.1, 1.0), tol=1e-10, settings=n.SolverSettings(max_refinements=1)
        )
    e = info.value
    assert e.stage == "mesh refinement"
    assert e.params == {"lam": 0.5, "alpha": 0.1, "beta": 1.0, "phase": 0.0}
    assert e.iterations > 0 and e.residual > 0
    assert "residual" in str(e) and "iterations" in str(e)
    assert set(e.diagnostics()) == {"residual", "iterations", "params", "stage", "status"}
    assert e.status is n.Status.MESH_REFINEMENT and e.diagnostics()["status"] == "mesh refinement"


@pytest.mark.parametrize("case", [(1.0, 0.1, 0.0), (20.0, 1.0, 1.0)])
def test_tol_1e10_met_against_bvp(case):
    """At tol = 1e-10 Newton agrees with solve_bvp at tol 1e-10 (its own estimate ~1e-11).

    Shared: solve_bvp uses the same far-field closure and, through its tol-1e-4 Newton guess,
    the default domain x_hat = 30; it checks the discretisation and mesh control, not the
    truncation. Newton widens the domain where the default one's truncation is too large
    (case 1: estimated 5.5e-10 in mu at x_hat = 30, measured 5.0e-10 against x_hat = 90),
    so the bound is tol plus the truncation estimate of the default domain."""
    a = n.solve(n.Params(*case), tol=1e-10)
    b = n.solve(n.Params(*case), tol=1e-10, method="bvp")
    system, z, _ = restricted(a, DEFAULT_SETTINGS.x_hat)
    trunc = truncation_estimate(system, z).estimate
    for q in ("c", "h_star", "mu"):
        err = abs(getattr(a, q) - getattr(b, q)) / max(abs(getattr(a, q)), a.h_star)
        assert err < 1e-10 + trunc, f"{q}: {err:.2e} (truncation estimate {trunc:.1e})"


def test_small_lam_patterned_approaches_dry_contact():
    """A weak, long pattern (alpha = 1, beta = 0.5: one contact patch): c -> the exact dry
    c and p -> the dry pressure as lam -> 0, at the film rate lam^(1/2)."""
    dry = n.dry_contact(1.0, 0.5)
    lams = [1e-3, 4e-3, 1.6e-2]
    sols = [n.solve(n.Params(lam, 1.0, 0.5), tol=1e-9) for lam in lams]
    gap = [abs(s.c - dry.c) for s in sols]
    slopes = local_slopes(lams, gap)
    assert np.all(np.abs(slopes - 0.5) < 0.06), f"local exponents {slopes}"
    dev = [np.abs(s.p - dry.pressure(s.x)).max() for s in sols]
    assert dev[0] < dev[1] < dev[2] and dev[0] < 0.02, dev


def test_cumulative_forces_end_on_the_totals(panel_solutions):
    from softlube.numerics.models.far_field import load_tail, pressure_drag_tail, shear_tail

    s = panel_solutions["profile"]
    xe, De = s.cumulative_drag()
    _, Le = s.cumulative_lift()
    # the last entry is x = +inf with the totals (both far-field tails), the others the nodes
    assert xe[-1] == np.inf and np.array_equal(xe[:-1], s.x)
    assert De.shape == Le.shape == xe.shape
    x, D, L = xe[:-1], De[:-1], Le[:-1]
    right = shear_tail(None, x[-1], s.c, s.h_star, s.params) + pressure_drag_tail(
        None, x[-1], s.c, s.h_star, s.params
    )
    assert abs(D[-1] + right - s.drag) < 2e-7 * s.drag  # cylinder vs wall form, as above
    assert abs(L[-1] + load_tail(None, x[-1], s.c, s.h_star, s.params)[0] - 4 / 3) < 1e-10
    # ... so the arrays end on the totals: the drag (to the same cylinder/wall miss) and 4/3
    assert abs(De[-1] - s.drag) < 2e-7 * s.drag
    assert abs(De[-1] - (D[-1] + right)) < 1e-13 * s.drag and Le[-1] == s.load
    # the lift accumulates monotonically over the inlet side, where p > 0
    inlet = x < -1.2
    assert np.all(np.diff(L[inlet]) >= -1e-14)


@pytest.mark.hard_regime
def test_solution_does_not_depend_on_the_start_speed():
    # From lam0 = 5 the beta continuation of this case (a point of the random sample
    # `box_sweep.py --random 100 --seed 7`) runs away from the target, and the solve
    # retries from the next start speed of start_speeds(); forcing lam0 = 100 takes a
    # different path. Both estimates are <= tol/2, so honest estimates differ by <= tol.
    import softlube.numerics.solvers.full_hooks as fs

    P = n.Params(0.21319166160764508, 0.4103100484857832, -5.941764955729676, 0.3185829751011517)
    assert fs.start_speeds(P)[0] == 5.0 and len(fs.start_speeds(P)) == 3
    a = n.solve(P, tol=1e-8)
    # the path records the failed first attempt and where the successful one started
    assert a.path.start == "rigid" and [r[0] for r in a.path.retries] == [5.0]
    assert a.path.start_lam == fs.start_speeds(P)[1]
    b = n.solve(P, tol=1e-8, settings=n.SolverSettings(lam_rigid=100.0))
    assert b.path.start_lam == 100.0 and b.path.retries == ()
    for q in ("c", "h_star", "mu"):
        assert getattr(a, q) == pytest.approx(getattr(b, q), rel=1e-8, abs=0)


@pytest.mark.hard_regime
def test_a_fold_cascade_the_fine_path_cannot_pass_is_passed_on_coarser_path_meshes():
    # lam = 1e-3, alpha = 0.5, beta = 2 (a point of the stability map): on the path meshes
    # for tol 1e-5 the arclength corrector stops at lam ~ 0.0030 ("no step converges") from
    # both start speeds; the last attempt (settings.kappa_tol_path_retry) passes the folds.
    # Its answer is checked against solve_bvp's collocation of the same BVP (its start is
    # the Newton solve at tol 1e-4, whose path meshes are the coarse ones anyway). Measured:
    # they agree to 8e-12 (c) and 1e-10 (h*); tests/references/relaxation.py (no
    # continuation, a fixed uniform mesh) gives c = 0.85221250119 at d0 = 1e-4.
    P = n.Params(1e-3, 0.5, 2.0)
    s = n.solve(P, tol=1e-8)
    assert s.path.path_tol == DEFAULT_SETTINGS.kappa_tol_path_retry
    assert len(s.path.retries) == 2  # both start speeds failed on the finer path meshes
    b = n.solve(P, tol=1e-8, method="bvp")
    assert relative_errors(b, s).max() <= s.error_estimate + b.error_estimate
