"""Every failure path of Newton, continuation and refinement raises ConvergenceError with
its diagnostic (and the success path of arclength: landing on the target)."""

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from softlube import numerics as n
from softlube.numerics.solvers.arclength import arclength_continuation
from softlube.numerics.solvers.branch import LOG_LAM, Context, solve_on
from softlube.numerics.solvers.full_hooks import rigid_start as _rigid_start
from softlube.numerics.solvers.newton import newton
from softlube.numerics.solvers.strategy import kappa_for as _kappa


@dataclass(frozen=True)
class _Scalar:
    """r(z) = z^2 - 2 as a Newton system; ``flip`` returns the wrong-signed step."""

    flip: bool = False
    singular: bool = False
    params: n.Params = field(default_factory=lambda: n.Params(1.0, 1.0))

    def residual(self, z, jacobian=True):
        return np.array([z[0] ** 2 - 2.0]), (2.0 * z[0] if jacobian else None)

    def admissible(self, z):
        return True

    def solve(self, J, rhs):
        if self.singular:
            raise np.linalg.LinAlgError("singular test matrix")
        return (-rhs if self.flip else rhs) / J

    @staticmethod
    def step_size(dz, z):
        return abs(dz[0]) / max(1.0, abs(z[0]))


def test_newton_converges_on_a_scalar_system():
    # the control: the same system with the right step converges to sqrt(2)
    res = newton(_Scalar(), np.array([1.0]))
    assert abs(res.z[0] - math.sqrt(2.0)) < 1e-15


def test_line_search_failure():
    with pytest.raises(n.ConvergenceError) as info:
        newton(_Scalar(flip=True), np.array([1.0]), stage="test")
    e = info.value
    assert "line search failed" in e.message and e.stage == "test"
    assert e.status is n.Status.LINE_SEARCH
    assert e.iterations == 1 and e.residual == pytest.approx(1.0)


def test_singular_jacobian():
    with pytest.raises(n.ConvergenceError) as info:
        newton(_Scalar(singular=True), np.array([1.0]))
    assert "singular Jacobian" in info.value.message and info.value.residual == pytest.approx(1.0)
    assert info.value.status is n.Status.SINGULAR_JACOBIAN


def test_iteration_cap():
    with pytest.raises(n.ConvergenceError) as info:
        newton(_Scalar(), np.array([100.0]), max_iter=2)
    assert "no convergence in 2 Newton iterations" in info.value.message
    assert info.value.iterations == 2 and info.value.residual > 1.0
    assert info.value.status is n.Status.NEWTON_ITERATIONS


def test_start_with_h_below_zero():
    params = n.Params(5.0, 0.1)
    system, z = _rigid_start(params, n.DEFAULT_SETTINGS, n.MODELS["full"].model)
    bad = z.copy()
    bad[0:-1:2] -= 1e3  # p far below -(g - c): the film is negative everywhere
    with pytest.raises(n.ConvergenceError) as info:
        newton(system, bad, stage="rigid start")
    assert info.value.message == "initial guess has h <= 0"
    assert info.value.params["lam"] == 5.0 and info.value.stage == "rigid start"
    assert info.value.status is n.Status.INADMISSIBLE_GUESS


def test_budget_exhausted_on_every_start_speed():
    # this case has three start speeds (tests/test_solver.py); a budget of 3 iterations
    # fails each path, and the error says what else was tried
    P = n.Params(0.21319166160764508, 0.4103100484857832, -5.941764955729676, 0.3185829751011517)
    with pytest.raises(n.ConvergenceError) as info:
        n.solve(P, tol=1e-6, settings=n.SolverSettings(max_iterations=3))
    e = info.value
    assert "iteration budget exhausted" in e.message and "also tried starting at lam0" in str(e)
    assert e.iterations > 3 * 3  # the spent iterations of all three attempts are summed
    assert e.status is n.Status.ITERATION_BUDGET  # the first attempt's status is kept


def test_node_cap():
    with pytest.raises(n.ConvergenceError) as info:
        n.solve(n.Params(0.5, 0.1, 1.0), tol=1e-8, settings=n.SolverSettings(max_nodes=2000))
    assert "nodes" in info.value.message and "max_nodes" in info.value.message
    assert info.value.status is n.Status.NODE_LIMIT


def _smooth_at(lam):
    params = n.Params(lam, 0.1)
    ctx = Context(kappa=_kappa(1e-5, n.DEFAULT_SETTINGS))
    system, z = _rigid_start(params, ctx.settings, ctx.model)
    system, z = solve_on(system, z, ctx, "start")
    return system, z, ctx


def test_arclength_lands_on_the_target():
    system, z, ctx = _smooth_at(5.0)
    sys4, z4 = arclength_continuation(system, z, math.log(4.0), LOG_LAM, ctx)
    assert sys4.params.lam == pytest.approx(4.0, rel=1e-14)
    direct = n.solve(n.Params(4.0, 0.1), tol=1e-8)
    # the landed point is solved on the path mesh (kappa of tol 1e-5, step tol 1e-6):
    # measured 3e-7 relative in c against the tol-1e-8 solve
    assert abs(z4[-1] - direct.c) < 1e-5 * max(abs(direct.c), direct.h_star)
    assert ctx.steps and ctx.steps[-1].kind == "arclength" and ctx.steps[-1].value == 4.0


def test_arclength_runaway():
    # a branch that lies beyond its leg's start (away from the target) by more than
    # arc_runaway times the leg has turned back: the leg below starts ("origin") at lam = 4
    # and runs to lam = 0.5, so the point at lam = 5 is already log(5/4) = 0.22 beyond it,
    # more than 0.01 max(log 8, 1) = 0.021
    system, z, _ = _smooth_at(5.0)
    ctx = Context(
        kappa=_kappa(1e-5, n.DEFAULT_SETTINGS), settings=n.SolverSettings(arc_runaway=0.01)
    )
    with pytest.raises(n.ConvergenceError) as info:
        arclength_continuation(system, z, math.log(0.5), LOG_LAM, ctx, origin=math.log(4.0))
    assert "ran away from the target" in info.value.message
    assert "beyond the leg's start lam = 4" in info.value.message
    assert info.value.stage == "arclength continuation in lam"
    assert info.value.status is n.Status.ARCLENGTH_RUNAWAY
    # with the default bound the same leg from its own start lands on the target
    ctx = Context(kappa=_kappa(1e-5, n.DEFAULT_SETTINGS))
    landed, _ = arclength_continuation(system, z, math.log(0.5), LOG_LAM, ctx)
    assert landed.params.lam == pytest.approx(0.5, rel=1e-14)


@pytest.mark.hard_regime
def test_a_branch_that_turns_back_past_its_start_is_stopped_there():
    # The beta leg of this case from lam0 = 5 turns back past beta = 0 (its start) and,
    # before the bound was tied to the leg's start, ran to beta = +18 first; now it stops
    # within arc_runaway of the leg (5.94 here: beta < 0.25 * 5.94 + one step) and the
    # solve retries from the next start speed.
    P = n.Params(0.21319166160764508, 0.4103100484857832, -5.941764955729676, 0.3185829751011517)
    s = n.solve(P, tol=1e-6)
    ((lam0, why),) = s.path.retries
    assert lam0 == 5.0 and "beyond the leg's start beta = 0" in why
    reached = float(why.split("reached beta = ")[1].split(",")[0])
    assert 0.25 * abs(P.beta) < reached < 0.5 * abs(P.beta)


def test_arclength_no_step_converges_names_a_singular_branch():
    # correctors that can never meet their tolerance: every step is halved to the minimum
    # and the error reports the tangent's lam component; with the singular threshold at 1
    # that component counts as singular and the message says so
    system, z, _ = _smooth_at(5.0)
    st = n.SolverSettings(arc_corrector_tol=1e-300, singular_tangent=1.0, arc_min_step=0.01)
    ctx = Context(kappa=_kappa(1e-5, st), settings=st)
    with pytest.raises(n.ConvergenceError) as info:
        arclength_continuation(system, z, math.log(4.0), LOG_LAM, ctx)
    assert "no step converges" in info.value.message
    assert "numerically singular" in info.value.message
    assert isinstance(info.value, n.NonUniqueSolutionError)
    assert info.value.status is n.Status.NON_UNIQUE
    assert ctx.iterations > 0 and info.value.iterations == ctx.iterations


def test_settings_validation():
    with pytest.raises(ValueError, match="x_hat"):
        n.SolverSettings(x_hat=-1.0)
    with pytest.raises(ValueError, match="max_nodes"):
        n.SolverSettings(max_nodes=0)
    with pytest.raises(TypeError, match="settings"):
        n.solve(n.Params(1.0, 0.1), settings={"x_hat": 30})


def test_start_solution_is_validated():
    s = n.solve(n.Params(5.0, 0.1), tol=1e-6)
    with pytest.raises(ValueError, match="same alpha"):
        n.solve(n.Params(5.0, 0.2), tol=1e-6, start=s)
    with pytest.raises(TypeError, match="start"):
        n.solve(n.Params(5.0, 0.1), tol=1e-6, start={"c": 1.0})


def test_solve_from_a_neighbour_matches_an_independent_solve():
    # a solution at lam = 2 continued to lam = 1 with a pattern switched on: the answer is
    # the one of a fresh solve (both estimates <= tol/2, so they differ by <= tol), and the
    # path says where it started
    a = n.solve(n.Params(2.0, 0.3, 0.0), tol=1e-8)
    b = n.solve(n.Params(1.0, 0.3, 0.5), tol=1e-8, start=a)
    c = n.solve(n.Params(1.0, 0.3, 0.5), tol=1e-8)
    assert b.path.start == "solution" and b.path.start_lam == 2.0
    assert c.path.start == "rigid"
    from softlube.numerics.relative_error import max_relative_error

    assert max_relative_error(c, b) < 1e-8


def test_a_stage_without_a_residual_reports_none():
    # a guard or a budget fails before any residual is evaluated: the message leaves the
    # residual out (never "residual nan"); the field stays NaN for programs
    e = n.ConvergenceError("ran away", iterations=3, params={"lam": 1.0}, stage="arclength")
    assert "nan" not in str(e) and "residual" not in str(e)
    assert math.isnan(e.residual) and "iterations 3" in str(e)
    e = n.ConvergenceError("stalled", residual=2.5e-3, stage="newton")
    assert "residual 2.500e-03" in str(e)


def test_failure_tables_read_the_status_not_the_message():
    # the stability map's failure class comes from the status code: a message that names
    # another failure does not change it, and the status is in the diagnostics (the CLI's
    # failure JSON)
    from softlube.verification.bench.stability_map import classify

    e = n.ConvergenceError("mesh refinement: node limit", status=n.Status.STIFF, stage="x")
    assert classify(e) == "stiffness"
    assert classify(n.ConvergenceError("stiff")) == "other"
    assert e.diagnostics()["status"] == "stiff"
    with pytest.raises(TypeError, match="status"):
        n.ConvergenceError("x", status="stiff")


def test_one_model_registry_with_one_solver_signature():
    # numerics.solve.MODELS: every model (full, cavitation, reduced, auto) is one entry whose
    # solver takes (params, tol, *, method, start, settings, p_cav); an unknown name is
    # refused with the registry's names
    import inspect

    for name, spec in n.MODELS.items():
        assert spec.name == name
        sig = inspect.signature(spec.solver).parameters
        assert list(sig) == ["params", "tol", "method", "start", "settings", "p_cav"], name
    assert n.MODELS["full"].model is not None and n.MODELS["cavitation"].p_cav
    with pytest.raises(ValueError, match="full, cavitation, rigid, homogenised, dry, auto"):
        n.solve(n.Params(1.0, 0.1), model="nope")
    with pytest.raises(ValueError, match="method must be newton for model cavitation"):
        n.solve(n.Params(1.0, 0.1), model="cavitation", method="bvp")
