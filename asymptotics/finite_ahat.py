"""Finite pattern wavelength: the O(eps) and O(eps^2) force coefficients as functions of ahat.

Fixed-gap problem with a cosine pattern at phase 0 (paper, appendix B):

    H = 1 + X^2 + eps cos(k X) + Lambda P,   k = pi / ahat,
    P' = 6 (H - H*) / H^3,   P(+-inf) = 0.

Drag coefficient (Lambda -> 0) D(eps) = int [4/H - 3 H*/H^2] dX with H* = int H^-2 / int H^-3:
it is local in H, so every eps-coefficient is a combination of the Fourier integrals
int cos(j k X) (1 + X^2)^-n dX = pi exp(-j k) * polynomial(j k)  (residue at X = i).
Lift coefficient (O(Lambda)): L(eps) = int P_1 dX = -int X A P_0 dX with
A = dF/dH = 6 (3 H* - 2 H) / H^4 (at phase 0, H is even, so the O(Lambda) flux correction
vanishes). L_1 is again closed form; L_2 contains the product of the pattern-scale pressure
fluctuation and the oscillating part of A, which is computed numerically here (panel
Gauss-Legendre quadrature with exact cumulative integration) and analysed asymptotically:

    D_1(ahat) = -(pi/3) (k^3 + 3k + 3) e^{-k}                 (odd part: exponentially small)
    L_1(ahat) = closed form  ~ pi k^6 e^{-k} / 480
    D_2(ahat) = 11 pi/8 - e^{-2k} poly(k)                     (exponential approach)
    L_2(ahat) = 3 pi/2 + c_2 ahat^2 + c_4 ahat^4 + ... + O(e^{-k} k^n),
    c_{2j} from int X r_1 r_3^{(2j-1)} dX (r_1, r_3 below), c_2 = -495/(16 pi).

The ahat^2 law comes from integrating the fluctuation by parts:
int^X cos(ks) r_3 ds = r_3 sin(kX)/k + r_3' cos(kX)/k^2 - ..., whose cos-part times the
cos-part r_1 cos(kX) of A has a non-zero period mean 1/2.
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

from ._rational import X, cumulative, fourier_cos, integral_R, wallis

k = sp.Symbol("k", positive=True)
ahat = sp.Symbol("ahat", positive=True)
_eps = sp.Symbol("epsilon")
_a = 1 + X**2


@functools.cache
def _series() -> dict:
    """Exact eps-series (through eps^2) of the integrals defining H* and the drag."""

    def Ig(n):
        return fourier_cos(_a**-n, k)

    def Igg(n):
        return (wallis(n) + fourier_cos(_a**-n, k).subs(k, 2 * k)) / 2

    # int H^-1, int H^-2, int H^-3 through eps^2; the Taylor coefficients in eps are taken
    # with their coefficients as placeholder symbols (series of the full expressions: ~4 s)
    i, n, d = sp.symbols("i0:3"), sp.symbols("n0:3"), sp.symbols("d0:3")
    values = dict(zip(i, (wallis(1), -Ig(2), Igg(3)), strict=True))
    values |= dict(zip(n, (wallis(2), -2 * Ig(3), 3 * Igg(4)), strict=True))
    values |= dict(zip(d, (wallis(3), -3 * Ig(4), 6 * Igg(5)), strict=True))
    I1, N, Dn = (s[0] + _eps * s[1] + _eps**2 * s[2] for s in (i, n, d))

    def taylor(f, j):
        return (sp.diff(f, _eps, j).subs(_eps, 0) / sp.factorial(j)).subs(values)

    drag, hstar = 4 * I1 - 3 * N**2 / Dn, N / Dn
    return {
        "D1": sp.factor(sp.simplify(taylor(drag, 1))),
        "D2": sp.simplify(taylor(drag, 2)),
        "S1": sp.factor(sp.simplify(taylor(hstar, 1))),
        "S2": sp.simplify(taylor(hstar, 2)),
    }


def _r1_r3():
    S0 = sp.Rational(4, 3)
    r1 = 6 * (6 * _a**-4 - 12 * S0 * _a**-5)  # cos-part of dA/deps
    r3 = 6 * (3 * S0 * _a**-4 - 2 * _a**-3)  # cos-part of dP0'/deps
    return r1, r3


@functools.cache
def drag_eps1_exact() -> sp.Expr:
    """D_1 as a function of k = pi/ahat (exact): -(pi/3)(k^3 + 3k + 3) exp(-k)."""
    return _series()["D1"]


@functools.cache
def drag_eps2_exact() -> sp.Expr:
    """D_2 as a function of k = pi/ahat (exact); tends to 11 pi/8 as k -> inf."""
    return _series()["D2"]


@functools.cache
def hstar_eps1_exact() -> sp.Expr:
    """H*_1 (the O(eps) flux-height coefficient) as a function of k (exact)."""
    return _series()["S1"]


@functools.cache
def lift_eps1_exact() -> sp.Expr:
    """L_1 (O(eps) lift coefficient) as a function of k = pi/ahat (exact).

    L_1 = -int X [A_0 P0_1 + A_1 P0_0] dX, with int X A_0 P0_1 = int P0_1'(s) W_0(s) ds,
    W_0(s) = int_s^inf X A_0 dX (rational), and P0_0 = -2X/(1+X^2)^2.
    """
    S0 = sp.Rational(4, 3)
    S1 = hstar_eps1_exact()
    A0 = 6 * (3 * S0 * _a**-4 - 2 * _a**-3)
    W0 = -cumulative(X * A0)
    _, r3 = _r1_r3()
    term1 = fourier_cos(r3 * W0, k) - 6 * S1 * integral_R(_a**-3 * W0)
    P00 = -2 * X / _a**2
    term2 = integral_R(X * P00 * 18 * S1 * _a**-4) + fourier_cos(
        X * P00 * 6 * (6 * _a**-4 - 12 * S0 * _a**-5), k
    )
    return sp.factor(sp.simplify(-(term1 + term2)))


@functools.cache
def lift_eps2_ahat_series_coefficient(order: int) -> sp.Expr:
    """Exact c_order in L_2(ahat) = 3 pi/2 + c_2 ahat^2 + c_4 ahat^4 + ... (order even >= 2).

    c_{2j} = (-1)^j / (2 pi^{2j}) * int X r_1 r_3^{(2j-1)} dX, where
    r_1 = 36 (1+X^2)^-4 - 96 (1+X^2)^-5 and r_3 = 24 (1+X^2)^-4 - 12 (1+X^2)^-3.
    """
    if order < 2 or order % 2:
        raise ValueError("order must be an even integer >= 2")
    j = order // 2
    r1, r3 = _r1_r3()
    val = integral_R(X * r1 * sp.diff(r3, X, 2 * j - 1))
    return sp.simplify((-1) ** j * val / (2 * sp.pi ** (2 * j)))


def _in_ahat(expr: sp.Expr) -> sp.Expr:
    return expr.subs(k, sp.pi / ahat)


@functools.cache
def _lambdified(name: str):
    expr = {
        "D1": drag_eps1_exact,
        "D2": drag_eps2_exact,
        "L1": lift_eps1_exact,
        "S1": hstar_eps1_exact,
    }[name]()
    return sp.lambdify(ahat, _in_ahat(expr), "mpmath")


def drag_eps1(ahat_value: float) -> float:
    """Numeric D_1(ahat) from the exact closed form (mpmath evaluation)."""
    return float(_lambdified("D1")(ahat_value))


def drag_eps2(ahat_value: float) -> float:
    """Numeric D_2(ahat) from the exact closed form."""
    return float(_lambdified("D2")(ahat_value))


def lift_eps1(ahat_value: float) -> float:
    """Numeric L_1(ahat) from the exact closed form."""
    return float(_lambdified("L1")(ahat_value))


def lift_eps2(ahat_value: float) -> tuple[float, float]:
    """L_2(ahat) and an error estimate.

    For ahat >= 0.04 by quadrature (``finite_ahat_numeric``; error = change under refinement);
    below, by the asymptotic series 3 pi/2 + c2 ahat^2 + ... + c8 ahat^8 (error ~ |c10| ahat^10;
    the omitted exponentially small terms are O(k^n e^{-pi/ahat}) < 1e-30 there), which avoids
    the O(1/ahat) quadrature grid.
    """
    if ahat_value < 0.04:
        val = 1.5 * np.pi + sum(
            float(lift_eps2_ahat_series_coefficient(o)) * ahat_value**o for o in (2, 4, 6, 8)
        )
        err = abs(float(lift_eps2_ahat_series_coefficient(10))) * ahat_value**10
        return val, max(err, 1e-15)
    a = finite_ahat_numeric(ahat_value)["L2"]
    b = finite_ahat_numeric(ahat_value, x_max=60.0, nodes=26)["L2"]
    return b, max(abs(a - b), 1e-15)


# --------------------------------------------------------------------------- numeric route
@functools.cache
def _numeric_integrands():
    """Lambdified eps-coefficients of P0' and of -X A P0 (symbols: X, g, S1, S2, p1, p2)."""
    e, g, S1, S2, p1, p2 = sp.symbols("e g S1 S2 p1 p2")
    S0 = sp.Rational(4, 3)
    H = _a + e * g
    S = S0 + e * S1 + e**2 * S2
    f = 6 * (H**-2 - S * H**-3)
    A = 6 * (3 * S * H**-4 - 2 * H**-3)
    P0 = -2 * X / _a**2 + e * p1 + e**2 * p2
    # local part of the paper's form (force on the cylinder): 1/H - H P'/2 = 1/H - 3 (H - H*)/H^2
    paper = 1 / H - 3 * (H - S) / H**2
    args = (X, g, S1, S2, p1, p2)
    # Taylor coefficients in e at e = 0 (plain derivatives: series + simplify took ~3 s)
    return tuple(
        sp.lambdify(args, sp.diff(ex, e, i).subs(e, 0) / sp.factorial(i), "numpy")
        for ex, i in ((f, 1), (f, 2), (-X * A * P0, 1), (-X * A * P0, 2), (paper, 2))
    )


@functools.cache
def _panel_rule(n: int):
    """Gauss-Legendre nodes/weights on [-1, 1] and the cumulative-integration matrix Q.

    (Q f)_j = int_{-1}^{t_j} p(t) dt for the degree-(n-1) interpolant p of f at the nodes.
    """
    t, w = np.polynomial.legendre.leggauss(n)
    V = np.polynomial.legendre.legvander(t, n - 1)
    Vinv = np.linalg.inv(V)
    cols = []
    for j in range(n):
        c = np.zeros(n)
        c[j] = 1.0
        ci = np.polynomial.legendre.legint(c, lbnd=-1)
        cols.append(np.polynomial.legendre.legval(t, ci))
    Q = np.array(cols).T @ Vinv
    return t, w, Q


def _fourier_quad(n: int, kk: float) -> float:
    """int cos(kk X) (1+X^2)^-n dX by scipy's QAWF (independent of the residue formulas)."""
    import warnings

    import mpmath
    from scipy.integrate import IntegrationWarning, quad

    if kk == 0.0:
        return float(mpmath.quad(lambda x: (1 + x * x) ** -n, [-mpmath.inf, 0, mpmath.inf]))
    with warnings.catch_warnings():
        # QAWF reports "bad integrand behaviour" once the cycles reach round-off level
        warnings.simplefilter("ignore", IntegrationWarning)
        val, _ = quad(
            lambda x: (1 + x * x) ** -n, 0, np.inf, weight="cos", wvar=kk, epsabs=1e-15, limlst=200
        )
    return 2 * val


def finite_ahat_numeric(ahat_value: float, x_max: float = 40.0, nodes: int = 20) -> dict:
    """D_1, D_2, L_1, L_2 at finite ahat by quadrature (no residue formulas used).

    H*-coefficients and drag from QAWF Fourier quadratures; the lift from panel Gauss-Legendre
    cumulative integration of P0_1', P0_2' on [-x_max, x_max] (panels of a quarter period of
    cos(2kX)) followed by the outer integral of -X [A P0]_eps^n. A constant offset of P0_n from
    truncation drops out by parity (X A_0 and the cos-part of X A_1 are odd). Returns floats,
    'S1', 'S2' (flux-height coefficients), and for checking the paper's form of the drag,
    'paper_form_D2' (eps^2 part of int [1/H - H P'/2 - H_top' P], truncation error ~ x_max^-3)
    and 'slope_pressure_D2' (its part -int g' P0_1 dX, which tends to 3 pi/2 as ahat -> 0).
    """
    kk = np.pi / ahat_value
    J = {n: _fourier_quad(n, 0.0) for n in range(1, 6)}
    F1 = {n: _fourier_quad(n, kk) for n in range(2, 6)}
    F2 = {n: _fourier_quad(n, 2 * kk) for n in range(2, 6)}
    Igg = {n: 0.5 * (J[n] + F2[n]) for n in range(3, 6)}
    I1 = (J[1], -F1[2], Igg[3])
    N = (J[2], -2 * F1[3], 3 * Igg[4])
    Dn = (J[3], -3 * F1[4], 6 * Igg[5])
    S0 = N[0] / Dn[0]
    S1 = (N[1] - S0 * Dn[1]) / Dn[0]
    S2 = (N[2] - S0 * Dn[2] - S1 * Dn[1]) / Dn[0]
    # D = 4 I1 - 3 N S  (since N^2/Dn = N * S)
    D1 = 4 * I1[1] - 3 * (N[0] * S1 + N[1] * S0)
    D2 = 4 * I1[2] - 3 * (N[0] * S2 + N[1] * S1 + N[2] * S0)

    f1, f2, l1, l2, pl2 = _numeric_integrands()
    t, w, Q = _panel_rule(nodes)
    h = min(0.25 * (2 * np.pi / (2 * kk)), 0.5)
    npan = int(np.ceil(2 * x_max / h))
    h = 2 * x_max / npan
    left = -x_max + h * np.arange(npan)
    Xg = left[:, None] + 0.5 * h * (t[None, :] + 1.0)
    g = np.cos(kk * Xg)
    zero = np.zeros_like(Xg)

    def cumint(vals):
        inner = 0.5 * h * (vals @ Q.T)
        tot = 0.5 * h * (vals @ w)
        off = np.concatenate(([0.0], np.cumsum(tot)[:-1]))
        return inner + off[:, None]

    p1 = cumint(f1(Xg, g, S1, S2, zero, zero) + zero)
    p2 = cumint(f2(Xg, g, S1, S2, p1, zero) + zero)
    L1 = float(np.sum(0.5 * h * ((l1(Xg, g, S1, S2, p1, p2) + zero) @ w)))
    L2 = float(np.sum(0.5 * h * ((l2(Xg, g, S1, S2, p1, p2) + zero) @ w)))

    def integ(vals):
        return float(np.sum(0.5 * h * ((vals + zero) @ w)))

    # the paper's form of the drag at eps^2: int [1/H - H P'/2 - h_top' P]; its pattern-slope
    # part -int eps g' (eps P0_1) has an O(1) limit (3 pi/2), the rest is local + mean slope.
    gprime = -kk * np.sin(kk * Xg)
    slope = -integ(gprime * p1)
    # NOTE: local + mean_slope have non-oscillating O(X^-4) integrands, so paper_form_D2 carries
    # a truncation error ~ x_max^-3 (1e-5 at x_max = 40); D2 itself (shear form) has none.
    local = integ(pl2(Xg, g, S1, S2, p1, p2))
    mean_slope = -integ(2 * Xg * p2)
    return {
        "D1": D1,
        "D2": D2,
        "L1": L1,
        "L2": L2,
        "S1": S1,
        "S2": S2,
        "paper_form_D2": local + slope + mean_slope,
        "slope_pressure_D2": slope,
    }
