"""Exact sensitivities (implicit-function theorem on the Newton system) against independent
routes: finite differences of every partial, of fixed-mesh re-solves and of tight adaptive
solves; the asymptotic laws' exponents (softlube.asymptotics); the parity of the pattern.

Finite differences here are central differences with a Richardson step (h, h/2); their own
error is |D(h/2) - D(h)|, which the comparisons add to the sensitivities' estimate.
"""

import dataclasses
import math

import numpy as np
import pytest
import sympy as sp
from box_strategies import budget, fast_box, whole_box
from hypothesis import given, settings

from softlube import numerics as n
from softlube.asymptotics import finite_ahat, large_lambda_laws
from softlube.asymptotics.small_lambda import small_lam_laws_numeric
from softlube.numerics.discretisation import force_partials, parameter_partials
from softlube.numerics.discretisation.forces import forces
from softlube.numerics.discretisation.hermite_simpson import System, pack
from softlube.numerics.models import far_field
from softlube.numerics.models import far_field_partials as ffp
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.newton import newton
from softlube.numerics.solvers.sensitivities import (
    QUANTITIES,
    THETAS,
    discrete_sensitivities,
    solution_system,
)

POINT = n.Params(0.5, 0.3, 1.0, 0.4)


def _shift(params, theta, h):
    return dataclasses.replace(params, **{theta: getattr(params, theta) + h})


def _richardson(f, params, theta, h):
    """(derivative, its error): central differences at h and h/2, Richardson-combined."""

    def central(s):
        return (
            np.asarray(f(_shift(params, theta, s))) - np.asarray(f(_shift(params, theta, -s)))
        ) / (2 * s)

    d1, d2 = central(h), central(h / 2)
    return (4 * d2 - d1) / 3, np.abs(d2 - d1)


@pytest.fixture(scope="module")
def point_solution():
    return n.solve(POINT, tol=1e-9)


# ----------------------------------------------------------------------------- the partials
@pytest.mark.parametrize("x", [-2.2, 2.5])
def test_pressure_tail_partials_see_every_term(x):
    """At |x| ~ 2 the highest retained terms (u^9, the u^7 oscillation) are ~1e-3 of the tail:
    a wrong coefficient anywhere shows far above the differences' 1e-10 error."""
    P, c, H = n.Params(0.7, 0.3, 1.3, 0.4), -0.4, 1.1
    exact = ffp.pressure_tail_partials(x, c, H, P)
    for j, theta in enumerate(THETAS):
        fd, err = _richardson(lambda q: far_field.pressure_tail(x, c, H, q)[0], P, theta, 1e-3)
        assert abs(exact[j] - fd) <= 1e-9 * np.abs(exact).max() + 3 * err, (theta, exact[j], fd)


def test_load_and_friction_tail_partials_see_every_term():
    P, c, H, xl, xr = n.Params(0.7, 0.3, 1.3, 0.4), -0.4, 1.1, -2.2, 2.5
    for name, tail, partials in [
        ("load", lambda q: far_field.load_tail(xl, xr, c, H, q)[0], ffp.load_tail_partials),
        (
            "friction",
            lambda q: far_field.friction_tail(xl, xr, c, H, q),
            ffp.friction_tail_partials,
        ),
    ]:
        exact = partials(xl, xr, c, H, P)
        for j, theta in enumerate(THETAS):
            fd, err = _richardson(tail, P, theta, 1e-3)
            assert abs(exact[j] - fd) <= 1e-9 * np.abs(exact).max() + 3 * err, (name, theta)
    dc, dH = ffp.friction_tail_state_partials(xl, xr, c, H, P)
    h = 1e-4
    fc = (
        far_field.friction_tail(xl, xr, c + h, H, P) - far_field.friction_tail(xl, xr, c - h, H, P)
    ) / (2 * h)
    fH = (
        far_field.friction_tail(xl, xr, c, H + h, P) - far_field.friction_tail(xl, xr, c, H - h, P)
    ) / (2 * h)
    assert dc == pytest.approx(fc, rel=1e-7) and dH == pytest.approx(fH, rel=1e-7)


def _system_state(solution):
    return System.build(solution.x, solution.params), pack(solution.p, solution.c, solution.h_star)


def test_row_partials_against_finite_differences(point_solution):
    """dr/dtheta of every row (boundary, Hermite-Simpson, load) on the solution's mesh."""
    system, z = _system_state(point_solution)
    exact = parameter_partials.residual_partials(system.mesh, z, POINT)
    for j, theta in enumerate(THETAS):
        # alpha moves the pattern's phase by x pi/alpha^2 per unit: a smaller step
        h = 1e-5 if theta == "alpha" else 1e-4

        def rows(q):
            return System.build(system.mesh.x, q).residual(z, jacobian=False)[0]

        fd, err = _richardson(rows, POINT, theta, h)
        scale = np.abs(exact[:, j]).max()
        worst = np.abs(exact[:, j] - fd) - 3 * err
        assert worst.max() <= 1e-8 * scale, (theta, worst.max(), scale)
        for row in (0, 1, -2, -1):  # the blocks: BC left, first HS row, BC right, load
            assert (
                abs(exact[row, j] - fd[row]) <= 1e-7 * max(abs(exact[row, j]), 1e-12) + 3 * err[row]
            )


def test_force_linearisation_against_finite_differences(point_solution):
    system, z = _system_state(point_solution)
    gz, gt = force_partials.drag_linearisation(system.mesh, z, POINT)
    lz, lt = force_partials.lift_linearisation(system.mesh, z, POINT)
    dz = np.random.default_rng(1).standard_normal(z.size)
    for h in (1e-6,):
        plus, minus = forces(system.mesh, z + h * dz, POINT), forces(system.mesh, z - h * dz, POINT)
        assert (plus.drag - minus.drag) / (2 * h) == pytest.approx(gz @ dz, rel=1e-7)
        assert (plus.lift - minus.lift) / (2 * h) == pytest.approx(lz @ dz, rel=1e-7)
    for j, theta in enumerate(THETAS):
        h = 1e-5 if theta == "alpha" else 1e-4

        def drag_lift(q):
            f = forces(System.build(system.mesh.x, q).mesh, z, q)
            return np.array([f.drag, f.lift])

        fd, err = _richardson(drag_lift, POINT, theta, h)
        assert abs(gt[j] - fd[0]) <= 1e-8 * abs(gt[j]) + 3 * err[0], theta
        assert abs(lt[j] - fd[1]) <= 1e-8 * max(abs(lt[j]), 1e-3) + 3 * err[1], theta


def _fixed_mesh_fd(system, z, theta, h):
    """d(c, h*, mu, drag, lift)/d theta by re-solving on the same nodes at theta +- h."""

    def q(params):
        s = System.build(system.mesh.x, params)
        zz = newton(s, z, step_tol=1e-13, settings=DEFAULT_SETTINGS).z
        f = forces(s.mesh, zz, params)
        return np.array([zz[-1], zz[1], f.mu, f.drag, f.lift])

    fd, err = _richardson(q, system.params, theta, h)
    # rounding of the re-solves (Newton to the last bits) over the step
    return fd, err + 100 * np.finfo(float).eps * np.abs(q(system.params)) / h


def test_discrete_sensitivities_are_the_derivative_of_the_discrete_solution(point_solution):
    """On a fixed mesh the IFT derivative is exact: fixed-mesh re-solves agree to their own
    difference error."""
    system, z, _ = solution_system(point_solution)
    S = discrete_sensitivities(system, z)
    for j, theta in enumerate(THETAS):
        fd, err = _fixed_mesh_fd(system, z, theta, 1e-5 if theta == "alpha" else 1e-4)
        for i, qname in enumerate(QUANTITIES[:4]):
            assert abs(S[i, j] - fd[i]) <= 1e-8 * abs(S[i, j]) + 3 * err[i], (qname, theta)
        assert abs(S[4, j]) < 1e-12 and abs(fd[4]) < 1e-8  # lift: fixed by the load row


# ---------------------------------------------------------------- against tight solves
def _tight_fd(params, theta, tol=1e-11):
    # alpha: the pattern phase at x moves by x pi/alpha^2 per unit alpha; mu(alpha) has a
    # large third derivative (h = 1e-3 at alpha = 0.3 misses by 0.9%): a step ~1e-4 alpha
    h = {"alpha": 1e-4 * params.alpha, "lam": 1e-3 * params.lam}.get(
        theta, 1e-3 * max(1.0, abs(getattr(params, theta)))
    )

    def q(p):
        s = n.solve(p, tol=tol)
        return np.array([s.c, s.h_star, s.mu])

    fd, err = _richardson(q, params, theta, h)
    # the solves' own error enters each difference as ~ tol |Q| / h
    return fd, err + 2 * tol * np.abs(q(params)) / h


@pytest.mark.parametrize("params", [POINT, n.Params(5.0, 0.1, 2.0, 1.1)], ids=["lam0.5", "lam5"])
def test_sensitivities_against_tight_adaptive_solves(params):
    """The sensitivity of the solver's answer against Richardson finite differences of
    adaptive solves at tol 1e-11: within the two error estimates, and to 1e-6 relative
    where those say so."""
    S = n.solve(params, tol=1e-9).sensitivities()
    for theta in THETAS:
        fd, fd_err = _tight_fd(params, theta)
        for i, q in enumerate(("c", "h_star", "mu")):
            v, e = S.value(q, theta), S.error(q, theta)
            assert abs(v - fd[i]) <= 3 * (e + fd_err[i]), (q, theta, v, fd[i], e, fd_err[i])
            if e + fd_err[i] <= 1e-7 * abs(v):
                assert abs(v - fd[i]) <= 1e-6 * abs(v), (q, theta)


def test_error_estimate_covers_the_fine_mesh_error():
    """The estimate at tol 1e-7 against the sensitivities of a tol-1e-11 solve."""
    coarse = n.solve(POINT, tol=1e-7).sensitivities()
    fine = n.solve(POINT, tol=1e-11).sensitivities()
    for i, q in enumerate(QUANTITIES[:4]):
        for j, theta in enumerate(THETAS):
            err = abs(coarse.values[i, j] - fine.values[i, j])
            assert err <= 3 * coarse.errors[i, j] + fine.errors[i, j], (q, theta, err)


# ------------------------------------------------------------------------- the asymptotics
def _large_lam_slope_laws():
    """d ln mu/d ln lam and d ln|c|/d ln lam to O(Lambda0^2) from the large-lam law
    mu = mu0 (1 + k_mu Lambda0^2), |c| = C0 (1 + k_c Lambda0^2), Lambda0 = lam/(6 C0^(5/2))."""
    L = large_lambda_laws()
    lam = sp.Symbol("lam", positive=True)
    C0 = L["c_large_lam_prefactor"] * lam ** L["c_large_lam_exponent"]
    Lam0 = lam / (6 * C0 ** sp.Rational(5, 2))
    mu0 = L["mu_large_lam_prefactor"] * lam ** L["mu_large_lam_exponent"]
    mu = mu0 * (1 + L["mu_large_lam_Lambda2_relative"] * Lam0**2)
    C = C0 * (1 + L["c_large_lam_Lambda2_relative"] * Lam0**2)
    slopes = [sp.simplify(lam * sp.diff(sp.log(f), lam)) for f in (mu, C)]
    return [sp.lambdify(lam, s) for s in slopes], sp.lambdify(lam, Lam0)


def test_large_lam_log_slopes_follow_the_law():
    """d ln mu/d ln lam -> 5/7 and d ln|c|/d ln lam -> 4/7 (exponents from
    asymptotics.large_lambda), with the Lambda^2 correction: what is left over decays like
    Lambda0^4 ~ lam^(-12/7) (the first neglected order)."""
    (s_mu, s_c), Lam0 = _large_lam_slope_laws()
    rest = []
    for lam in (1e3, 1e4, 1e5):
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10)
        S = s.sensitivities()
        got = (lam * S.value("mu", "lam") / s.mu, lam * S.value("c", "lam") / s.c)
        rest.append([got[0] - s_mu(lam), got[1] - s_c(lam)])
        assert lam * S.error("mu", "lam") / s.mu < 1e-10
    rest = np.abs(np.array(rest))
    rate = np.log10(rest[:-1] / rest[1:])  # per decade
    # Lambda0^4 falls 10^(12/7) per decade; the next order changes the local rate by
    # ~ Lambda0^2/ln 10 relative (0.0065 at lam = 1e3); x3
    tol = 3 * Lam0(1e3) ** 2 / math.log(10) * 12 / 7
    assert np.all(np.abs(rate - 12 / 7) <= tol), (rate, tol)


def test_small_lam_log_slopes_tend_to_one_half():
    """Smooth, lam -> 0: mu ~ k' lam^(1/2) (asymptotics.small_lambda), so d ln mu/d ln lam,
    d ln h*/d ln lam and d ln(1 - c)/d ln lam tend to 1/2: the deviations fall with lam and
    their Aitken extrapolation (from lam = 1e-3, 1e-4, 1e-5) is 1/2 to within the
    extrapolation's own size."""
    k_mu = small_lam_laws_numeric()[1]
    exponent = math.log(k_mu(2e-6) / k_mu(1e-6)) / math.log(2.0)  # the law's own exponent
    assert exponent == pytest.approx(0.5, rel=1e-12)
    devs = []
    for lam in (1e-3, 1e-4, 1e-5):
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-8)
        S = s.sensitivities()
        devs.append(
            [
                lam * S.value("mu", "lam") / s.mu,
                lam * S.value("h_star", "lam") / s.h_star,
                -lam * S.value("c", "lam") / (1 - s.c),
            ]
        )
    d = np.array(devs) - exponent
    assert np.all(d[0] > d[1]) and np.all(d[1] > d[2]) and np.all(d[2] > 0)
    d1, d2 = d[1] - d[0], d[2] - d[1]
    limit = d[2] - d2**2 / (d2 - d1)
    assert np.all(np.abs(limit) <= np.abs(limit - d[2])), (limit, d[2])


# ------------------------------------------------------------------------------- parity
def test_beta_derivative_at_beta_zero_is_the_odd_part():
    """dmu/dbeta at beta = 0 (mesh refined to the pattern) equals lim (mu(b) - mu(-b))/(2b)
    from tight solves at +-b (Richardson in b: the odd part is b a1 + b^3 a3 + ...)."""
    lam, alpha = 2.0, 0.3
    S = n.solve(n.Params(lam, alpha, 0.0), tol=1e-10).sensitivities()
    assert S.notes and "pattern floor" in S.notes[0]
    for q in ("mu", "c"):

        def odd(b, q=q):
            a, m = (
                n.solve(n.Params(lam, alpha, b), tol=1e-11),
                n.solve(n.Params(lam, alpha, -b), tol=1e-11),
            )
            return (getattr(a, q) - getattr(m, q)) / (2 * b)

        o1, o2 = odd(0.02), odd(0.01)
        limit, err = (4 * o2 - o1) / 3, abs(o2 - o1) / 15  # next term b^4: 1/16 of the step
        assert abs(S.value(q, "beta") - limit) <= 3 * (S.error(q, "beta") + err + 2e-11 / 0.01), q
    # at beta = 0 the pattern's alpha and phase do not enter
    assert S.value("mu", "alpha") == 0.0 and S.value("mu", "phase") == 0.0


def test_beta_derivative_at_beta_zero_is_the_closed_form_odd_part():
    """Large lam: dmu/dbeta / mu at beta = 0 is (1/(2C)) (D1/D0 - L1/(7 L0)) at ahat =
    alpha/C^(1/2) (asymptotics.finite_ahat), exponentially small in pi/ahat, up to the
    O(Lambda^2) terms (measured from two lam as in verification's parity_odd_part)."""
    D0, L0 = 2 * math.pi, 3 * math.pi / 8
    ratios = {}
    for lam in (1e5, 1e6):
        C = -n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10).c
        alpha = 0.3 * math.sqrt(C)
        s = n.solve(n.Params(lam, alpha, 0.0), tol=1e-10)
        C = -s.c
        ah = alpha / math.sqrt(C)
        pred = (finite_ahat.drag_eps1(ah) / D0 - finite_ahat.lift_eps1(ah) / (7 * L0)) / (2 * C)
        S = s.sensitivities()
        ratios[lam] = (S.value("mu", "beta") / s.mu / pred, s, lam / (6 * C**2.5))
    (r5, _, l5), (r6, _, l6) = ratios[1e5], ratios[1e6]
    # the Lambda^2 part shrinks by (l6/l5)^2 from lam = 1e5 to 1e6; x3
    assert abs(r6 - 1) <= 3 * abs(r5 - 1) * (l6 / l5) ** 2 + 1e-6, (r5, r6)
    assert abs(r6 - 1) < abs(r5 - 1)


def test_mirror_symmetry_of_the_sensitivities():
    """(beta, phase) -> (-beta, phase + pi) is one surface: d/dbeta flips sign, the other
    derivatives agree (each to the two estimates)."""
    a = n.solve(POINT, tol=1e-9).sensitivities()
    mirror = n.Params(POINT.lam, POINT.alpha, -POINT.beta, POINT.phase + math.pi)
    b = n.solve(mirror, tol=1e-9).sensitivities()
    sign = np.array([1.0, 1.0, -1.0, 1.0])
    diff = np.abs(a.values - b.values * sign)[:4]
    assert np.all(diff <= 3 * (a.errors + b.errors)[:4] + 1e-12), diff


# ------------------------------------------------------------------------- a box sample
@settings(max_examples=budget(4))
@given(fast_box())
def test_box_sample_discrete_derivatives_and_lift(params):
    """Anywhere in the fast box: the IFT derivative of mu and c equals fixed-mesh re-solves,
    and the lift's derivative vanishes (the load row holds it at 4/3)."""
    s = n.solve(params, tol=1e-6)
    S = s.sensitivities(estimate=False)
    system, z, _ = solution_system(s)
    for theta in ("lam", "beta", "phase"):
        fd, err = _fixed_mesh_fd(system, z, theta, 1e-5 * max(1.0, abs(getattr(params, theta))))
        j = THETAS.index(theta)
        for i in (0, 2):
            assert abs(S.values[i, j] - fd[i]) <= 1e-6 * abs(S.values[i, j]) + 3 * err[i] + 1e-10
    assert np.all(np.abs(S.values[4]) < 1e-10)


@pytest.mark.slow
@settings(max_examples=budget(3))
@given(whole_box())
def test_whole_box_sample_against_tight_solves(params):
    """Anywhere in the box (lam down to 1e-3, alpha to 0.02, |beta| to 10): d mu/d lam and
    d mu/d beta of the solver's answer against Richardson differences of tol-1e-10 solves,
    within three times the two estimates (where the solves converge: a ConvergenceError is
    the solver's documented answer there, not a wrong derivative)."""
    try:
        S = n.solve(params, tol=1e-8).sensitivities()
        for theta in ("lam", "beta"):
            fd, fd_err = _tight_fd(params, theta, tol=1e-10)
            v, e = S.value("mu", theta), S.error("mu", theta)
            assert abs(v - fd[2]) <= 3 * (e + fd_err[2]), (theta, v, fd[2], e, fd_err[2])
    except n.ConvergenceError:
        return


# ----------------------------------------------------------------------- interface
def test_sensitivities_record_and_refusals(point_solution):
    S = point_solution.sensitivities()
    d = S.to_dict()
    assert set(d["sensitivities"]) == set(QUANTITIES)
    assert set(d["sensitivities"]["mu"]) == set(THETAS)
    assert d["sensitivities"]["mu"]["lam"] == S.value("mu", "lam")
    assert S.value("drag", "beta") == pytest.approx(S.value("mu", "beta") / 0.75, rel=1e-14)
    with pytest.raises(ValueError, match="must be one of"):
        S.value("load", "lam")
    with pytest.raises(ValueError):
        S.values[0, 0] = 1.0
    rigid = n.solve(n.Params(50.0, 0.1, 0.0), tol=1e-4, model="rigid")
    with pytest.raises(ValueError, match="model 'full'"):
        rigid.sensitivities()


# ------------------------------------------------------------------ the critical beta
def test_critical_beta_by_newton_on_the_exact_derivative():
    """lam = 2, alpha = 0.1: the root of the exact d mu/d beta is a maximum of mu, and the
    root from solves at tol 1e-8 agrees with the one at tol 1e-10 within its estimate."""
    from softlube.numerics.friction_extrema import critical_beta

    r = critical_beta(2.0, 0.1, (1.5, 2.0), tol=1e-8)
    tight = critical_beta(2.0, 0.1, (1.5, 2.0), tol=1e-10)
    assert abs(r.beta - tight.beta) <= r.error + tight.error, (r.beta, tight.beta, r.error)
    assert r.error < 1e-6 and tight.error < r.error and r.slope < 0
    for db in (-0.02, 0.02):  # a maximum: mu - mu_max ~ slope db^2/2 = -6e-5 here
        assert n.solve(n.Params(2.0, 0.1, r.beta + db), tol=1e-10).mu < tight.mu
    with pytest.raises(ValueError, match="does not change sign"):
        critical_beta(2.0, 0.1, (2.0, 3.0), tol=1e-6)


def test_beta_smooth_again_by_newton():
    """beta_0 at lam = 2: mu(beta_0) = mu(0) within the two solves' estimates."""
    from softlube.numerics.friction_extrema import beta_smooth_again

    r = beta_smooth_again(2.0, 0.1, (4.0, 6.0), tol=1e-8)
    mu0 = n.solve(n.Params(2.0, 0.1, 0.0), tol=1e-11).mu
    at = n.solve(n.Params(2.0, 0.1, r.beta), tol=1e-11).mu
    assert abs(at - mu0) <= 3 * abs(r.slope) * r.error, (at - mu0, r.error)
    assert r.mu0 == pytest.approx(mu0, rel=1e-7) and r.slope < 0
