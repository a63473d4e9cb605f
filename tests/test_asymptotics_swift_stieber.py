"""Rigid cylinder with the Reynolds (Swift-Stieber) exit condition: the large-lam limit of the
cavitation model.

Independent route: scipy quadrature / ODE integration of the fixed-gap problem in X directly
(no gamma = atan X substitution, no closed forms), with the exit found by brentq; the
O(Lambda) coefficients by central differences of the nonlinear elastic fixed-gap problem
H = 1 + X^2 + Lambda P solved by shooting.
"""

import math

import mpmath as mp
import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.optimize import brentq

from softlube.asymptotics import swift_stieber as ss

X_START = -400.0  # P = -2/X^3 + 6(2 + H*)/(5 X^5) + O(X^-7) there (expand (H - H*)/H^3)


def _shoot(H_star: float, Lam: float = 0.0, rtol: float = 1e-12):
    """Integrate P' = 6(H - H*)/H^3, H = 1 + X^2 + Lam P, with (int P, drag integrand) from
    X_START to X_e = sqrt(H* - 1) (the exit where P = 0 forces H = H*). Returns (P(X_e),
    int P dX, int (4/H - 3H*/H^2) dX)."""
    Xe = math.sqrt(H_star - 1.0)

    def rhs(X, y):
        H = 1.0 + X * X + Lam * y[0]
        return [6.0 * (H - H_star) / H**3, y[0], 4.0 / H - 3.0 * H_star / H**2]

    q = 2.0 + H_star
    P0 = -2.0 / X_START**3 + 1.2 * q / X_START**5
    # int_{-inf}^{X_START} P dX to the same order; the drag tail is added by quad
    y0 = [P0, 1.0 / X_START**2 - 0.3 * q / X_START**4, 0.0]
    sol = solve_ivp(rhs, (X_START, Xe), y0, method="DOP853", rtol=rtol, atol=1e-15)
    return sol.y[0, -1], sol.y[1, -1], sol.y[2, -1]


def _exit_by_shooting(Lam: float = 0.0) -> float:
    return brentq(lambda Hs: _shoot(Hs, Lam)[0], 1.1, 1.4, xtol=1e-15, rtol=1e-15)


def test_exit_equation_root_is_the_quadrature_exit():
    r = ss.rigid_limit()
    # the closed-form exit equation vanishes at the mpmath root to 1e-12 (it is solved to 30 digits)
    f = ss.exit_equation()
    (ge,) = f.free_symbols
    assert abs(float(f.subs(ge, r["gamma_e"]))) < 1e-12

    # quadrature in X of P(X_e) = 6 int (H - H*)/H^3 over (-inf, X_e) with H* = 1 + X_e^2
    def P_exit(Xe):
        Hs = 1.0 + Xe * Xe
        return quad(
            lambda X: 6 * (1 + X * X - Hs) / (1 + X * X) ** 3,
            -np.inf,
            Xe,
            epsabs=1e-13,
            epsrel=1e-13,
        )[0]

    Xe = brentq(P_exit, 0.3, 0.7, xtol=1e-15, rtol=1e-15)
    # quad's error ~1e-13 moves the root by about as much (dP/dX_e = O(1)); asking for 1e-15
    # only drew quad's roundoff warning (measured difference 2.8e-16 with either request)
    assert abs(Xe - float(r["X_e"])) < 1e-12
    assert abs(float(r["X_e"]) - 0.4751) < 1e-4  # the classical Swift-Stieber value 0.475
    assert abs(float(r["H_star"]) - (1 + Xe * Xe)) < 1e-12


def test_load_and_drag_coefficients_by_ode_integration():
    r = ss.rigid_limit()
    Hs = _exit_by_shooting()
    _, load, drag_full = _shoot(Hs)
    # ruptured zone: Couette shear on the liquid fraction, theta/H = H*/H^2
    Xe = math.sqrt(Hs - 1.0)
    drag_cav = Hs * quad(lambda X: 1.0 / (1 + X * X) ** 2, Xe, np.inf, epsabs=1e-15)[0]
    # the drag tail beyond X_START (4/X^2 leading) is not in y0 exactly; add it by quadrature
    drag_tail = quad(
        lambda X: 4 / (1 + X * X) - 3 * Hs / (1 + X * X) ** 2, -np.inf, X_START, epsabs=1e-15
    )[0]
    # measured: |Hs - H*| 4.9e-15, |load - L_SS| 1.4e-13, |drag - D_SS| 7e-15 (DOP853 rtol 1e-12)
    assert abs(Hs - float(r["H_star"])) < 1e-12
    assert abs(load - float(r["L_SS"])) < 1e-11
    assert abs(float(r["L_SS"]) - 1.5 / float(r["H_star"])) < 1e-14  # L_SS = 3/(2 H*), exact
    assert abs(drag_full + drag_tail + drag_cav - float(r["D_SS"])) < 1e-11


def test_first_elastic_correction_by_central_differences():
    r = ss.rigid_limit()
    dL = 1e-3
    vals = {}
    for s in (-1, 1):
        Hs = _exit_by_shooting(s * dL)
        _, load, drag = _shoot(Hs, s * dL)  # the drag tail before X_START cancels in D1
        Xe = math.sqrt(Hs - 1.0)
        drag += Hs * quad(lambda X: 1.0 / (1 + X * X) ** 2, Xe, np.inf, epsabs=1e-15)[0]
        vals[s] = (Hs, load, drag)
    S1 = (vals[1][0] - vals[-1][0]) / (2 * dL)
    L1 = (vals[1][1] - vals[-1][1]) / (2 * dL)
    D1 = (vals[1][2] - vals[-1][2]) / (2 * dL)
    # central differences err by O(dL^2) times the second derivative (~1): measured
    # errors 5.1e-7 (S1), 4.6e-7 (L1), 6.7e-7 (D1) at dL = 1e-3
    assert abs(S1 - float(r["S1"])) < 5e-6
    assert abs(L1 - float(r["L1"])) < 5e-6
    assert abs(D1 - float(r["D1"])) < 5e-6


def test_fixed_load_scaling_laws():
    s = ss.scaling_laws()
    r = ss.rigid_limit()
    # |c| = lam L_SS / 8 from (lam/(6C)) L_SS = 4/3, and mu = lam D/(8 C^(1/2))
    lam = 1e6
    C = lam * float(r["L_SS"]) / 8
    assert abs(lam / (6 * C) * float(r["L_SS"]) - 4 / 3) < 1e-14
    pred = ss.predicted(lam, first_order=False)
    assert abs(-pred["c"] / C - 1) < 1e-14
    assert abs(pred["mu"] - lam * float(r["D_SS"]) / (8 * math.sqrt(C))) < 1e-12 * pred["mu"]
    assert s["c_exponent"] == 1.0 and s["mu_exponent"] == 0.5
    # Lambda0 = lam / (6 C0^(5/2))
    assert abs(s["Lambda0_prefactor"] * lam**-1.5 - lam / (6 * C**2.5)) < 1e-14


def test_values_stable_in_precision():
    a, b = ss.rigid_limit(30), ss.rigid_limit(45)
    with mp.workdps(45):
        for k in a:
            assert abs(a[k] - b[k]) < 1e-25 * max(1, abs(b[k]))
