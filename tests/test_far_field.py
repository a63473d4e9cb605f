"""The far-field closure against independent routes: a SymPy series and the ODE itself.

The truncated domain [-X, X] is closed by the series of numerics.far_field. Here the
series is re-derived with SymPy (pattern averaged over a period), and the full
oscillatory tails are checked by integrating p' = lam (h - h*)/h^3 with DOP853 from
|x| = 200 w (where the series is 200^8 times more accurate than at X) in to |x| = X.
"""

import functools
import math

import pytest
import sympy as sp
from scipy.integrate import ode

from softlube import numerics as n
from softlube.numerics.models.far_field import (
    friction_tail,
    load_tail,
    pressure_drag_tail,
    pressure_tail,
    shear_tail,
)


def test_pressure_series_matches_sympy():
    u, lam, c, H, b, t = sp.symbols("u lam c H beta t")
    a = sp.symbols("a3:10")
    p = sum(a[i] * u ** (i + 3) for i in range(7))
    h = 1 / u**2 - c + p + b / 2 * sp.cos(t)
    F = sp.series(lam * (h - H) / h**3, u, 0, 11).removeO()
    Fbar = sp.expand(sp.integrate(sp.expand(F), (t, 0, 2 * sp.pi)) / (2 * sp.pi))
    eq = sp.expand(-(u**2) * sp.diff(p, u) - Fbar)  # dp/dx = -u^2 dp/du
    sol = sp.solve([eq.coeff(u, k) for k in range(4, 11)], a, dict=True)[0]
    vals = {lam: 0.7, c: -0.4, H: 1.1, b: 0.0}
    params = n.Params(0.7, 0.3, 0.0)
    x = 7.0
    series = sum(float(sol[a[i]].subs(vals)) * x ** -(i + 3) for i in range(7))
    assert pressure_tail(x, -0.4, 1.1, params)[0] == pytest.approx(series, rel=1e-14, abs=0)
    # the beta^2 (period-averaged) terms
    vals[b] = 1.7
    params = n.Params(0.7, 0.3, 1.7)
    series = sum(float(sol[a[i]].subs(vals)) * x ** -(i + 3) for i in range(7))
    p_num = pressure_tail(x, -0.4, 1.1, params)[0]
    osc = (
        -0.7
        * 1.7
        * (
            x**-6 * math.sin(params.k * x) / params.k
            - 6 * x**-7 * math.cos(params.k * x) / params.k**2
        )
    )
    assert p_num - osc == pytest.approx(series, rel=1e-14, abs=0)


_U, _T, _LAM, _C, _H, _B = sp.symbols("u t lam c H beta")


def _mean(expr, order):
    ser = sp.series(expr, _U, 0, order + 1).removeO()
    return sp.expand(sp.integrate(sp.expand(ser), (_T, 0, 2 * sp.pi)) / (2 * sp.pi))


@functools.cache
def _mean_pressure():
    """The period-averaged pressure series through u^9 (as in the test above) and h."""
    a = sp.symbols("a3:10")
    p = sum(a[i] * _U ** (i + 3) for i in range(7))
    h = 1 / _U**2 - _C + p + _B / 2 * sp.cos(_T)
    eq = sp.expand(-(_U**2) * sp.diff(p, _U) - _mean(_LAM * (h - _H) / h**3, 10))
    sol = sp.solve([eq.coeff(_U, k) for k in range(4, 11)], a, dict=True)[0]
    return p.subs(sol), h.subs(sol)


def _through_u(expr, order):
    """expr's terms through u^order (expr polynomial in u)."""
    poly = sp.Poly(sp.expand(expr), _U)
    return sum(cf * _U**k for (k,), cf in poly.terms() if k <= order)


@functools.cache
def _mean_integrand(kind):
    """SymPy: the pattern-averaged drag integrand through u^9, with p the averaged series."""
    p = _mean_pressure()[0]
    if kind == "pressure drag":
        # mean of -(2x - (beta k/2) sin t) p: -2 x pbar, plus (beta k/2) sin t times the
        # leading oscillatory pressure, from p_osc' = F_h (beta/2) cos t with F_h its
        # leading term at h = x^2: p_osc = -lam beta u^6 sin t/k, whose mean product is
        # -lam beta^2 u^6/4
        hh = sp.Symbol("hh")
        Fh = sp.series(
            sp.diff(_LAM * (hh - _H) / hh**3, hh).subs(hh, 1 / _U**2 - _C), _U, 0, 7
        ).removeO()
        lead = Fh.coeff(_U, 6)  # -2 lam
        return sp.expand(-2 * p / _U + (_B / 2) * (lead * _B / 2) * _U**6 / 2)
    # 1/h^m = u^(2m) (1 + e)^-m, e = u^2 (p - c + (beta/2) cos t) = O(u^2): binomial
    # series through u^9 (each power of e truncated as it is formed: expanding e^4 whole
    # took ~10 s), then the period mean of cos^j t
    cs = sp.Symbol("cs")
    e = _through_u(_U**2 * (p - _C + _B / 2 * cs), 9)

    def inv(m):
        ser, e_j = 0, 1
        for j in range(5):
            ser += sp.binomial(-m, j) * e_j
            e_j = _through_u(e_j * e, 9 - 2 * m)
        return _through_u(_U ** (2 * m) * ser, 9)

    form = {
        "wall drag": _LAM * (sp.Rational(2, 3) * inv(1) - _H / 2 * inv(2)),
        "shear": _LAM * (-sp.Rational(1, 3) * inv(1) + _H / 2 * inv(2)),
    }[kind]
    means = {0: 1, 1: 0, 2: sp.Rational(1, 2), 3: 0, 4: sp.Rational(3, 8)}
    poly = sp.Poly(sp.expand(form), cs)
    return sp.expand(sum(cf * means[k] for (k,), cf in poly.terms()))


def _mean_tail_series(kind, X, lam, c, H, b):
    """int_X^inf of the averaged integrand, term by term (int_X^inf x^-n = X^(1-n)/(n-1))."""
    vals = {_LAM: lam, _C: c, _H: H, _B: b}
    f = _mean_integrand(kind)
    return sum(float(f.coeff(_U, k).subs(vals)) * X ** (1 - k) / (k - 1) for k in range(2, 10))


@pytest.mark.parametrize(
    "kind, tail",
    [("wall drag", friction_tail), ("shear", shear_tail), ("pressure drag", pressure_drag_tail)],
)
@pytest.mark.parametrize("lam, c, H, b", [(0.7, -0.4, 1.1, 1.7), (3.0, 0.6, 0.2, 0.5)])
def test_drag_tail_series_match_sympy(kind, tail, lam, c, H, b):
    """The non-oscillatory part of each drag tail, term by term, against SymPy. The
    oscillatory terms are linear in cos/sin(k x + phase), so the mean over the phases
    phase and phase + pi isolates the pattern-averaged series (the beta^2 terms)."""
    X = 7.0
    params = [n.Params(lam, 0.3, b, ph) for ph in (0.4, 0.4 + math.pi)]
    code = 0.5 * sum(tail(None, X, c, H, P) for P in params)
    ref = _mean_tail_series(kind, X, lam, c, H, b)
    # same truncated series both ways: agreement to rounding (values ~ lam/X)
    assert code == pytest.approx(ref, rel=1e-12, abs=0), (kind, code, ref)


def _integrate_tail(params, c, H, x_far, x_near):
    """p, int p, int wall, int shear, int pressure-drag from x_far in to x_near (ODE)."""
    lam = params.lam

    def g(x):
        return x * x + 0.5 * params.beta * math.cos(params.k * x + params.phase)

    def gp(x):
        return 2 * x - 0.5 * params.beta * params.k * math.sin(params.k * x + params.phase)

    def rhs(x, y):
        p = y[0]
        h = p + g(x) - c
        return [
            lam * (h - H) / h**3,
            p,
            lam * (2 / (3 * h) - H / (2 * h * h)),
            lam * (-1 / (3 * h) + H / (2 * h * h)),
            -gp(x) * p,
        ]

    p0 = pressure_tail(x_far, c, H, params)[0]
    # Hairer's Fortran DOP853 (scipy.integrate.ode): the method of solve_ivp's "DOP853",
    # ~4x less CPU here (Python calls only for the right-hand side; lam = 1e4 case: 3.6 s ->
    # 0.9 s per tail, the two answers agree to 1e-13 relative)
    solver = ode(rhs).set_integrator("dop853", rtol=1e-13, atol=1e-22, nsteps=10**7)
    solver.set_initial_value([p0, 0, 0, 0, 0], x_far)
    y = solver.integrate(x_near)
    assert solver.successful(), f"DOP853 failed from {x_far} to {x_near}"
    return y


@pytest.mark.parametrize(
    "lam, alpha, beta, phase, c, H",
    [
        (0.5, 0.1, 1.0, 0.0, 0.45, 0.16),
        (2.0, 0.3, -3.0, 1.3, 0.2, 0.6),
        (1e4, 0.1, 10.0, 0.0, -67.0, 89.0),
    ],
)
def test_tails_match_ode_integration(lam, alpha, beta, phase, c, H):
    params = n.Params(lam, alpha, beta, phase)
    w = math.sqrt(max(1.0, abs(c) + abs(beta) / 2))
    X = 30.0 * w  # the solver's truncation (x_hat = 30)
    # far = 60 w: the series' own error beyond it is (X/far)^8 ~ 4e-3 of its error at X, the
    # quantity under test (measured at the lam = 1e4 case: the friction-tail error moves from
    # 5.21e-11 to 5.17e-11 between far = 200 w and 60 w; the ODE run costs 8.8 s instead of 43 s)
    far = 60.0 * w
    right = _integrate_tail(params, c, H, far, X)  # integrals from far down to X: minus
    left = _integrate_tail(params, c, H, -far, -X)  # integrals from -far up to -X: plus
    # pressure at both truncation points, relative to the leading term lam/(3X^3)
    scale = lam / (3 * X**3)
    for x_end, y in ((X, right), (-X, left)):
        err = abs(pressure_tail(x_end, c, H, params)[0] - y[0]) / scale
        assert err < 1e-8, f"pressure tail at x={x_end}: relative error {err:.2e}"

    # integrals over both tails: ODE integrals run inward, so the right ones change sign;
    # beyond |x| = far the series is used (its truncation error there is (X/far)^8 ~ 4e-3
    # of its error at X, which is what is being tested)
    def beyond(tail):
        v = tail(-far, far, c, H, params)
        return v[0] if isinstance(v, tuple) else v

    checks = {
        "load": (
            load_tail(-X, X, c, H, params)[0],
            left[1] - right[1] + beyond(load_tail),
            lam / X**2,
        ),
        "wall drag": (
            friction_tail(-X, X, c, H, params),
            left[2] - right[2] + beyond(friction_tail),
            lam / X,
        ),
        "shear": (
            shear_tail(-X, X, c, H, params),
            left[3] - right[3] + beyond(shear_tail),
            lam / X,
        ),
        "pressure drag": (
            pressure_drag_tail(-X, X, c, H, params),
            left[4] - right[4] + beyond(pressure_drag_tail),
            lam / X,
        ),
    }
    for name, (series, by_ode, sc) in checks.items():
        err = abs(series - by_ode) / sc
        assert err < 1e-7, f"{name} tail: series {series:.15e} vs ODE {by_ode:.15e} ({err:.2e})"


def test_truncation_error_below_estimate():
    """Doubling the domain changes c, h*, mu by less than the reported error estimate."""
    from softlube.numerics.settings import SolverSettings
    from softlube.numerics.solvers.full_hooks import solve_newton

    params = n.Params(0.5, 0.1, 1.0)
    a = solve_newton(params, tol=1e-9, settings=SolverSettings(x_hat=30.0))
    b = solve_newton(params, tol=1e-9, settings=SolverSettings(x_hat=60.0))
    for q in ("c", "h_star", "mu"):
        qa, qb = getattr(a, q), getattr(b, q)
        rel = abs(qa - qb) / max(abs(qb), b.h_star)
        assert rel < a.error_estimate + b.error_estimate + 1e-10, (
            f"{q}: domain doubling changed it by {rel:.2e} (estimates {a.error_estimate:.1e})"
        )
