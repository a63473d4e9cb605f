"""The exact rational-function integrals (asymptotics._rational) against mpmath quadrature.

Both routes of ``numer_denom`` are exercised: rational coefficients (SymPy's rational-function
field) and coefficients with pi or exp(-k) in them (the general cancel/together route).
"""

import math

import mpmath
import pytest
import sympy as sp
from scipy.integrate import quad

from softlube.asymptotics._rational import X, cumulative, fourier_cos, integral_R, numer_denom

a = 1 + X**2
k = sp.Symbol("k", positive=True)


def _quad(f, lo=-mpmath.inf, hi=mpmath.inf):
    with mpmath.workdps(30):
        return float(mpmath.quad(sp.lambdify(X, f, "mpmath"), [lo, -1, 0, 1, hi]))


@pytest.mark.parametrize(
    "R",
    [
        (3 * X**4 - 2 * X + 5) / a**4,
        sp.Rational(7, 3) * X**2 / a**3 + 1 / a,
        sp.pi * (X**2 + 2) / a**3,  # pi in a coefficient: the general route
    ],
)
def test_integral_against_quadrature(R):
    assert float(integral_R(R)) == pytest.approx(_quad(R), rel=1e-14)


def test_cumulative_differentiates_back_and_vanishes_at_minus_infinity():
    R = sp.diff(X * (2 - X**2) / a**3, X)  # integral zero, rational antiderivative
    G = cumulative(R)
    assert sp.cancel(sp.diff(G, X) - R) == 0
    assert float(G.subs(X, 0.7)) == pytest.approx(_quad(R, hi=0.7), rel=1e-13)


# QAWF warns once the cycle contributions reach round-off (the value is checked to 1e-10)
@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
@pytest.mark.parametrize("m, kk", [(2, 0.5), (4, 3.0), (5, 10.0)])
def test_fourier_cos_against_quadrature(m, kk):
    R = (X**2 + 3) / a**m
    exact = float(fourier_cos(R, k).subs(k, kk))
    f = sp.lambdify(X, R, "math")
    ref, _ = quad(f, 0, math.inf, weight="cos", wvar=kk, epsabs=1e-15, limlst=200)  # QAWF
    assert exact == pytest.approx(2 * ref, rel=1e-10, abs=1e-14)


def test_numer_denom_routes_agree():
    eps = sp.Symbol("epsilon")
    R = (eps * X + 1) / a**2 - eps / (X**4 + 2 * X**2 + 1)
    num, den = numer_denom(R)
    assert sp.cancel(num / den - R) == 0
    Rk = sp.exp(-k) * (X + 1) / a  # exp(-k): not a rational function of its symbols
    num, den = numer_denom(Rk)
    assert sp.simplify(num / den - Rk) == 0
