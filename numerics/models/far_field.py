"""Far-field (|x| -> infinity) expansions that close the truncated domain.

For |x| >> 1 the film is h = x^2 - c + p + (beta/2) cos(k x + phase), k = pi/alpha, and
p -> 0. Expanding p' = lam (h - h*)/h^3 in u = 1/x gives one asymptotic series valid at
both ends (p(+-inf) = 0 fixes the same antiderivative on either side):

    p ~ a3 u^3 + a5 u^5 + a7 u^7 + a8 u^8 + a9 u^9
        - lam beta [ u^6 sin(k x + phase)/k - 6 u^7 cos(k x + phase)/k^2 ],

    a3 = -lam/3,   a5 = -lam (2c - h*)/5,
    a7 = -3 lam (8c^2 - 8 c h* + beta^2)/56,   a8 = -lam^2/12,
    a9 = -lam (16c^3 - 24 h* c^2 + 6 beta^2 c - 3 h* beta^2)/36.

The non-oscillatory coefficients average the pattern over a period (the beta^2 terms);
neglected terms are O(lam u^8 (|c| + beta)/k, lam u^10 |c|^4). The series is checked
against a SymPy expansion in the tests.

Tails of the load and friction integrals follow by integrating the series term by term:
with G_n(x) = x^(1-n)/(1-n), int_{x_R}^inf x^-n dx + int_{-inf}^{x_L} x^-n dx
= G_n(x_L) - G_n(x_R); odd powers cancel on a symmetric domain. Passing ``None`` for one
end gives the tail on the other side only. The ``mean_`` tails are the non-oscillatory
(pattern-averaged) parts alone: the closure of the homogenised model, whose mean pressure
carries no pattern.
"""

from __future__ import annotations

import numpy as np

from ..params import Params

__all__ = [
    "EndTerms",
    "end_tails",
    "end_terms",
    "friction_tail",
    "load_tail",
    "mean_load_tail",
    "mean_pressure_tail",
    "pressure_coefficients",
    "pressure_drag_tail",
    "pressure_tail",
    "series_tail",
    "shear_tail",
]


def _tails(G, x_left, x_right) -> float:
    """G(x_left) - G(x_right) for an antiderivative G vanishing at infinity: the integral
    over (-inf, x_left) and (x_right, inf). ``None`` for an end means no tail on that side."""
    return (0.0 if x_left is None else G(x_left)) - (0.0 if x_right is None else G(x_right))


def _G(x, n):
    return x ** (1 - n) / (1 - n)


def pressure_coefficients(c: float, h_star: float, params: Params):
    """Non-oscillatory far-field coefficients a_n of p ~ sum a_n x^-n and their partial
    derivatives with respect to c and h*: three dicts {n: value}."""
    lam, b2, H = params.lam, params.beta**2, h_star
    a = {
        3: -lam / 3.0,
        5: -lam * (2 * c - H) / 5.0,
        7: -3 * lam * (8 * c * c - 8 * c * H + b2) / 56.0,
        8: -lam * lam / 12.0,
        9: -lam * (16 * c**3 - 24 * H * c * c + 6 * b2 * c - 3 * H * b2) / 36.0,
    }
    da_dc = {
        5: -2 * lam / 5.0,
        7: -3 * lam * (16 * c - 8 * H) / 56.0,
        9: -lam * (48 * c * c - 48 * H * c + 6 * b2) / 36.0,
    }
    da_dh = {5: lam / 5.0, 7: 3 * lam * 8 * c / 56.0, 9: lam * (24 * c * c + 3 * b2) / 36.0}
    return a, da_dc, da_dh


def mean_pressure_tail(x: float, c: float, h_star: float, params: Params):
    """The non-oscillatory part sum_n a_n x^-n of the far-field pressure and its partial
    derivatives (dp/dc, dp/dh*) (x a float or an array)."""
    a, da_dc, da_dh = pressure_coefficients(c, h_star, params)
    u = 1.0 / x
    un = {n: u**n for n in a}  # the powers once (a hot path: twice per residual)
    p = dp_dc = dp_dh = 0
    for n, an in a.items():
        p = p + an * un[n]
    for n, v in da_dc.items():
        dp_dc = dp_dc + v * un[n]
    for n, v in da_dh.items():
        dp_dh = dp_dh + v * un[n]
    return p, dp_dc, dp_dh


def pressure_tail(x: float, c: float, h_star: float, params: Params):
    """Far-field pressure p(x) and its partial derivatives (dp/dc, dp/dh*) (x a float or
    an array).

    Returns
    -------
    p, dp_dc, dp_dh : float
    """
    p, dp_dc, dp_dh = mean_pressure_tail(x, c, h_star, params)
    lam, beta = params.lam, params.beta
    if beta != 0.0:
        u = 1.0 / x
        k, arg = params.k, params.k * x + params.phase
        p += -lam * beta * (u**6 * np.sin(arg) / k - 6 * u**7 * np.cos(arg) / (k * k))
    return p, dp_dc, dp_dh


def mean_load_tail(x_left: float, x_right: float, c: float, h_star: float, params: Params):
    """The non-oscillatory part of :func:`load_tail`, with derivatives (d/dc, d/dh*)."""
    a, da_dc, da_dh = pressure_coefficients(c, h_star, params)
    W = series_tail(a, x_left, x_right)
    dW_dc = series_tail(da_dc, x_left, x_right)
    dW_dh = series_tail(da_dh, x_left, x_right)
    return W, dW_dc, dW_dh


def load_tail(x_left: float, x_right: float, c: float, h_star: float, params: Params):
    """int p dx over (-inf, x_left) and (x_right, inf), with derivatives (d/dc, d/dh*)."""
    W, dW_dc, dW_dh = mean_load_tail(x_left, x_right, c, h_star, params)
    lam, beta = params.lam, params.beta
    if beta != 0.0:
        k, ph = params.k, params.phase

        def Gosc(x):  # antiderivative of -lam beta x^-6 sin(kx+ph)/k, leading order
            return lam * beta * x**-6 * np.cos(k * x + ph) / (k * k)

        W += _tails(Gosc, x_left, x_right)
    return W, dW_dc, dW_dh


class EndTerms:
    """What :func:`pressure_tail` at x_left and x_right and :func:`load_tail` on
    (x_left, x_right) compute from the ends alone (u^n, G_n(x_left) - G_n(x_right), the
    oscillatory factors), by the same expressions, so that :func:`end_tails` repeats the
    rest of their arithmetic only. Depends on the ends and the pattern (k, phase), not on
    lam, c or h*."""

    __slots__ = ("beta", "g", "oscL", "oscR", "osc_load", "uL", "uR")

    def __init__(self, x_left: float, x_right: float, params: Params):
        uL, uR = 1.0 / x_left, 1.0 / x_right
        self.uL = tuple(uL**n for n in (3, 5, 7, 8, 9))
        self.uR = tuple(uR**n for n in (3, 5, 7, 8, 9))
        self.g = tuple(_G(x_left, n) - _G(x_right, n) for n in (3, 5, 7, 8, 9))
        self.beta = params.beta
        if params.beta != 0.0:
            k, ph = params.k, params.phase
            self.oscL = uL**6 * np.sin(k * x_left + ph) / k - 6 * uL**7 * np.cos(
                k * x_left + ph
            ) / (k * k)
            self.oscR = uR**6 * np.sin(k * x_right + ph) / k - 6 * uR**7 * np.cos(
                k * x_right + ph
            ) / (k * k)
            self.osc_load = (
                x_left**-6,
                np.cos(k * x_left + ph),
                x_right**-6,
                np.cos(k * x_right + ph),
                k * k,
            )


def end_terms(x_left: float, x_right: float, params: Params) -> EndTerms:
    """:class:`EndTerms` of the domain [x_left, x_right] for the pattern of params."""
    return EndTerms(x_left, x_right, params)


def _pressure_sums(a, da_dc, da_dh, un):
    # pressure_tail's sums, in its order (powers 3, 5, 7, 8, 9; the partials 5, 7, 9)
    p = dp_dc = dp_dh = 0
    for an, u in zip(a.values(), un, strict=True):
        p = p + an * u
    for v, u in zip(da_dc.values(), un[1:3] + un[4:], strict=True):
        dp_dc = dp_dc + v * u
    for v, u in zip(da_dh.values(), un[1:3] + un[4:], strict=True):
        dp_dh = dp_dh + v * u
    return p, dp_dc, dp_dh


def end_tails(ends: EndTerms, c: float, h_left: float, h_right: float, params: Params):
    """(pressure_tail(x_left, c, h_left), pressure_tail(x_right, c, h_right),
    load_tail(x_left, x_right, c, h_right)) with the same values, from the precomputed
    :class:`EndTerms` of the ends: three (value, d/dc, d/dh*) triples."""
    lam, beta = params.lam, params.beta
    coef_r = pressure_coefficients(c, h_right, params)
    coef_l = coef_r if h_left == h_right else pressure_coefficients(c, h_left, params)
    T0, T0c, T0h = _pressure_sums(*coef_l, ends.uL)
    Tn, Tnc, Tnh = _pressure_sums(*coef_r, ends.uR)
    a, da_dc, da_dh = coef_r
    g = ends.g
    W = dW_dc = dW_dh = 0
    for an, gn in zip(a.values(), g, strict=True):
        W = W + an * gn
    g579 = g[1:3] + g[4:]
    for v, gn in zip(da_dc.values(), g579, strict=True):
        dW_dc = dW_dc + v * gn
    for v, gn in zip(da_dh.values(), g579, strict=True):
        dW_dh = dW_dh + v * gn
    if beta != 0.0:
        T0 += -lam * beta * ends.oscL
        Tn += -lam * beta * ends.oscR
        xl6, cl, xr6, cr, kk = ends.osc_load
        W += lam * beta * xl6 * cl / kk - lam * beta * xr6 * cr / kk
    return (T0, T0c, T0h), (Tn, Tnc, Tnh), (W, dW_dc, dW_dh)


def series_tail(coeffs: dict, x_left: float, x_right: float) -> float:
    """sum_n b_n [G_n(x_left) - G_n(x_right)]: both tails of sum_n b_n x^-n."""
    total = 0
    for n, bn in coeffs.items():  # a loop, not lambdas and a generator (a hot path)
        g = (0.0 if x_left is None else _G(x_left, n)) - (
            0.0 if x_right is None else _G(x_right, n)
        )
        total = total + bn * g
    return total


def _osc4(x, params, amp):
    """Leading antiderivative of amp x^-4 cos(k x + phase)."""
    k, arg = params.k, params.k * x + params.phase
    return amp * (x**-4 * np.sin(arg) / k - 4 * x**-5 * np.cos(arg) / (k * k))


def friction_tail(x_left: float, x_right: float, c: float, h_star: float, params: Params) -> float:
    """Tails of the wall-form drag integrand lam/(6h) + h p'/2 = lam [2/(3h) - h*/(2h^2)].

    Pattern-averaged series (checked against SymPy in the tests):
        b2 = 2 lam/3, b4 = lam (2c/3 - h*/2), b6 = lam (2c^2/3 - c h* + beta^2/12),
        b7 = 2 lam^2/9, b8 = lam (2c^3/3 - 3 h* c^2/2 + beta^2 c/4 - 3 h* beta^2/16),
        b9 = lam^2 (32 c/45 - 7 h*/15),
    plus the oscillatory part -(lam beta/3) u^4 cos(k x + phase).
    """
    lam, beta, H = params.lam, params.beta, h_star
    b = {
        2: 2 * lam / 3.0,
        4: lam * (2 * c / 3.0 - H / 2.0),
        6: lam * (2 * c * c / 3.0 - c * H + beta * beta / 12.0),
        7: 2 * lam * lam / 9.0,
        8: lam
        * (2 * c**3 / 3.0 - 1.5 * H * c * c + beta * beta * c / 4.0 - 3 * H * beta * beta / 16.0),
        9: lam * lam * (32 * c / 45.0 - 7 * H / 15.0),
    }
    T = series_tail(b, x_left, x_right)
    if beta != 0.0:
        amp = -lam * beta / 3.0
        T += _tails(lambda x: _osc4(x, params, amp), x_left, x_right)
    return T


def shear_tail(x_left: float, x_right: float, c: float, h_star: float, params: Params) -> float:
    """Tails of the cylinder shear integrand lam/(6h) - h p'/2 = lam [-1/(3h) + h*/(2h^2)]."""
    lam, beta, H = params.lam, params.beta, h_star
    b = {
        2: -lam / 3.0,
        4: lam * (H / 2.0 - c / 3.0),
        6: lam * (H * c - beta * beta / 24.0 - c * c / 3.0),
        7: -lam * lam / 9.0,
        8: lam
        * (3 * H * beta * beta / 16.0 + 1.5 * H * c * c - beta * beta * c / 8.0 - c**3 / 3.0),
        9: lam * lam * (2 * H / 5.0 - 16 * c / 45.0),
    }
    T = series_tail(b, x_left, x_right)
    if beta != 0.0:
        amp = lam * beta / 6.0
        T += _tails(lambda x: _osc4(x, params, amp), x_left, x_right)
    return T


def pressure_drag_tail(
    x_left: float, x_right: float, c: float, h_star: float, params: Params
) -> float:
    """Tails of -h_top'(x) p = -(2x - (beta k/2) sin(k x + phase)) p with the p series."""
    lam, beta = params.lam, params.beta
    a = pressure_coefficients(c, h_star, params)[0]
    b = {n - 1: -2.0 * an for n, an in a.items()}
    # mean of (beta k/2) sin(kx+phase) times the oscillatory pressure -lam beta u^6 sin/k
    b[6] = b.get(6, 0.0) - lam * beta * beta / 4.0
    T = series_tail(b, x_left, x_right)
    if beta != 0.0:
        k, ph = params.k, params.phase

        def G(x):  # antiderivative of (beta k/2) sin(kx+ph) (a3 x^-3 + a5 x^-5), two terms each
            arg = k * x + ph
            return -(beta / 2.0) * sum(
                a[j] * (x**-j * np.cos(arg) + j * x ** (-j - 1) * np.sin(arg) / k) for j in (3, 5)
            )

        T += _tails(G, x_left, x_right)
        # -2x times the oscillatory pressure -lam beta u^6 sin/k: x^-5 sin -> O(u^5/k^2)
        amp = 2.0 * lam * beta / k
        T += _tails(lambda x: -amp * x**-5 * np.cos(k * x + ph) / k, x_left, x_right)
    return T
