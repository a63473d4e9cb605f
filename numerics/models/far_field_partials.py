"""Parameter partials of the far-field closure (:mod:`softlube.numerics.models.far_field`).

The truncated domain is closed by the series (u = 1/x, k = pi/alpha, arg = k x + phase)

    T(x)   = a3 u^3 + a5 u^5 + a7 u^7 + a8 u^8 + a9 u^9
             - lam beta [u^6 sin(arg)/k - 6 u^7 cos(arg)/k^2],
    W      = sum_n a_n [G_n(x_L) - G_n(x_R)] + [Gw(x_L) - Gw(x_R)],  Gw = lam beta x^-6 cos(arg)/k^2,
    D_tail = sum_n b_n [G_n(x_L) - G_n(x_R)] + [Go(x_L) - Go(x_R)],
             Go = -(lam beta/3) (x^-4 sin(arg)/k - 4 x^-5 cos(arg)/k^2),

with G_n(x) = x^(1-n)/(1-n) and the coefficients a_n(lam, c, h*, beta), b_n(lam, c, h*,
beta) of that module. This module differentiates exactly these truncated expressions
(what the discrete system and the force quadrature use, not the functions they
approximate) with respect to theta = (lam, alpha, beta, phase); alpha enters through k only,
dk/dalpha = -k/alpha. It also gives the friction tail's partials in (c, h*), which
far_field does not need.

Every function returns an ndarray of shape (4,): the partials in the order of
:data:`THETAS`.
"""

from __future__ import annotations

import numpy as np

from ..params import Params

__all__ = [
    "THETAS",
    "friction_tail_partials",
    "friction_tail_state_partials",
    "load_tail_partials",
    "pressure_tail_partials",
]

THETAS = ("lam", "alpha", "beta", "phase")


def _G(x, n):
    return x ** (1 - n) / (1 - n)


def _ends(x_left, x_right, n):
    """G_n(x_left) - G_n(x_right) (None: no tail on that side)."""
    return (0.0 if x_left is None else _G(x_left, n)) - (0.0 if x_right is None else _G(x_right, n))


def _pressure_coefficient_partials(c: float, H: float, params: Params):
    """d a_n/d lam and d a_n/d beta of far_field.pressure_coefficients: two dicts {n: value}."""
    lam, beta = params.lam, params.beta
    b2 = beta * beta
    da_dlam = {
        3: -1.0 / 3.0,
        5: -(2 * c - H) / 5.0,
        7: -3 * (8 * c * c - 8 * c * H + b2) / 56.0,
        8: -2.0 * lam / 12.0,
        9: -(16 * c**3 - 24 * H * c * c + 6 * b2 * c - 3 * H * b2) / 36.0,
    }
    da_dbeta = {7: -6.0 * lam * beta / 56.0, 9: -lam * (12 * beta * c - 6 * H * beta) / 36.0}
    return da_dlam, da_dbeta


def pressure_tail_partials(x: float, c: float, h_star: float, params: Params) -> np.ndarray:
    """d T(x; c, h*, theta)/d theta of :func:`~softlube.numerics.models.far_field.pressure_tail`."""
    da_dlam, da_dbeta = _pressure_coefficient_partials(c, h_star, params)
    u = 1.0 / x
    out = np.zeros(4)
    out[0] = sum(v * u**n for n, v in da_dlam.items())
    out[2] = sum(v * u**n for n, v in da_dbeta.items())
    lam, beta = params.lam, params.beta
    k, arg = params.k, params.k * x + params.phase
    s, co = np.sin(arg), np.cos(arg)
    osc = u**6 * s / k - 6 * u**7 * co / (k * k)
    # d osc/dk = u^5 cos/k + 5 u^6 sin/k^2 + 12 u^7 cos/k^3 (x u^6 = u^5, x u^7 = u^6)
    osc_k = u**5 * co / k + 5 * u**6 * s / (k * k) + 12 * u**7 * co / k**3
    osc_phase = u**6 * co / k + 6 * u**7 * s / (k * k)
    out[0] += -beta * osc
    out[1] = -lam * beta * osc_k * (-k / params.alpha)
    out[2] += -lam * osc
    out[3] = -lam * beta * osc_phase
    return out


def load_tail_partials(
    x_left: float | None, x_right: float | None, c: float, h_star: float, params: Params
) -> np.ndarray:
    """d W/d theta of :func:`~softlube.numerics.models.far_field.load_tail`."""
    da_dlam, da_dbeta = _pressure_coefficient_partials(c, h_star, params)
    out = np.zeros(4)
    out[0] = sum(v * _ends(x_left, x_right, n) for n, v in da_dlam.items())
    out[2] = sum(v * _ends(x_left, x_right, n) for n, v in da_dbeta.items())
    lam, beta, k, ph = params.lam, params.beta, params.k, params.phase

    def parts(x):  # Gw/(lam beta) and its k- and phase-derivatives, at one end
        arg = k * x + ph
        s, co = np.sin(arg), np.cos(arg)
        g = x**-6 * co / (k * k)
        g_k = -(x**-5) * s / (k * k) - 2 * x**-6 * co / k**3
        g_ph = -(x**-6) * s / (k * k)
        return np.array([g, g_k, g_ph])

    e = (0.0 if x_left is None else parts(x_left)) - (0.0 if x_right is None else parts(x_right))
    out[0] += beta * e[0]
    out[1] = lam * beta * e[1] * (-k / params.alpha)
    out[2] += lam * e[0]
    out[3] = lam * beta * e[2]
    return out


def _friction_coefficients(c: float, H: float, params: Params):
    """b_n of far_field.friction_tail and their partials in lam, beta, c, h*: five dicts."""
    lam, beta = params.lam, params.beta
    b2 = beta * beta
    b = {
        2: 2 * lam / 3.0,
        4: lam * (2 * c / 3.0 - H / 2.0),
        6: lam * (2 * c * c / 3.0 - c * H + b2 / 12.0),
        7: 2 * lam * lam / 9.0,
        8: lam * (2 * c**3 / 3.0 - 1.5 * H * c * c + b2 * c / 4.0 - 3 * H * b2 / 16.0),
        9: lam * lam * (32 * c / 45.0 - 7 * H / 15.0),
    }
    b_lam = {n: (2.0 if n in (7, 9) else 1.0) * v / lam for n, v in b.items()}
    b_beta = {6: lam * beta / 6.0, 8: lam * (beta * c / 2.0 - 3 * H * beta / 8.0)}
    b_c = {
        4: 2 * lam / 3.0,
        6: lam * (4 * c / 3.0 - H),
        8: lam * (2 * c * c - 3 * H * c + b2 / 4.0),
        9: lam * lam * 32 / 45.0,
    }
    b_H = {
        4: -lam / 2.0,
        6: -lam * c,
        8: lam * (-1.5 * c * c - 3 * b2 / 16.0),
        9: -lam * lam * 7 / 15.0,
    }
    return b, b_lam, b_beta, b_c, b_H


def friction_tail_partials(
    x_left: float | None, x_right: float | None, c: float, h_star: float, params: Params
) -> np.ndarray:
    """d D_tail/d theta of :func:`~softlube.numerics.models.far_field.friction_tail`."""
    _, b_lam, b_beta, _, _ = _friction_coefficients(c, h_star, params)
    out = np.zeros(4)
    out[0] = sum(v * _ends(x_left, x_right, n) for n, v in b_lam.items())
    out[2] = sum(v * _ends(x_left, x_right, n) for n, v in b_beta.items())
    lam, beta, k, ph = params.lam, params.beta, params.k, params.phase

    def parts(x):  # Go/amp, amp = -lam beta/3, and its k- and phase-derivatives
        arg = k * x + ph
        s, co = np.sin(arg), np.cos(arg)
        g = x**-4 * s / k - 4 * x**-5 * co / (k * k)
        g_k = x**-3 * co / k + 3 * x**-4 * s / (k * k) + 8 * x**-5 * co / k**3
        g_ph = x**-4 * co / k + 4 * x**-5 * s / (k * k)
        return np.array([g, g_k, g_ph])

    e = (0.0 if x_left is None else parts(x_left)) - (0.0 if x_right is None else parts(x_right))
    amp = -lam * beta / 3.0
    out[0] += (-beta / 3.0) * e[0]
    out[1] = amp * e[1] * (-k / params.alpha)
    out[2] += (-lam / 3.0) * e[0]
    out[3] = amp * e[2]
    return out


def friction_tail_state_partials(
    x_left: float | None, x_right: float | None, c: float, h_star: float, params: Params
) -> tuple[float, float]:
    """(d D_tail/d c, d D_tail/d h*) of :func:`~softlube.numerics.models.far_field.friction_tail`."""
    _, _, _, b_c, b_H = _friction_coefficients(c, h_star, params)
    dc = sum(v * _ends(x_left, x_right, n) for n, v in b_c.items())
    dH = sum(v * _ends(x_left, x_right, n) for n, v in b_H.items())
    return float(dc), float(dH)
