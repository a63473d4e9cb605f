"""The cavitation model: mass-conserving Elrod-Adams (JFO) conditions for the soft contact.

Unknowns p(x), the liquid fraction theta(x), the flux height h* and c. In the toolkit's
scaling (coating sliding toward +x, lam > 0)::

    d/dx ( lam h theta - h^3 p' ) = 0    <=>   p' = F = lam (h theta - h*)/h^3,
    h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p >= p_cav,  theta <= 1,  (p - p_cav)(1 - theta) = 0,
    p(-inf) = 0 (full film at the inlet),  int p dx = 4/3.

In a full film theta = 1 and this is the full-Sommerfeld equation; in a cavitated zone
p = p_cav, p' = 0 and the flux is carried by Couette flow of the liquid fraction,
theta = h*/h. The complementarity is written with the Fischer-Burmeister function

    phi(a, b) = a + b - sqrt(a^2 + b^2)   (phi = 0  <=>  a >= 0, b >= 0, a b = 0),
    phi((p - p_cav)/P_s, 1 - theta) = 0,

P_s a fixed pressure scale (it changes the residual's scaling, not its zeros).

Right far field. p_cav <= 0 is required: p(+-inf) = 0 is ambient and p >= p_cav
everywhere. Beyond the right end x_n the full-film solution is the far-field series
T(x; c, h*) (< 0 for x > 0); where T < p_cav the film is cavitated (p = p_cav,
theta = h*/h) up to the reformation point x_r, T(x_r) = p_cav, and full beyond it
(reformation into the same flux h*, so the same series). For p_cav = 0, x_r = +inf.
So p(x_n) = max(T(x_n), p_cav) and the right tails are those of that profile.

Shear in a cavitated zone. The liquid in a cavitated zone is taken to fill the gap in
streamers that occupy the fraction theta of the width (the Elrod-Adams / JFO picture), so the
Couette shear acts on the liquid fraction only: tau = theta eta v / h. This is the usual
convention of mass-conserving friction calculations (e.g. Elrod, J. Lubr. Technol. 103 (1981)
350; Sahlin, Almqvist, Larsson, Glavatskih, Tribol. Int. 40 (2007) 1294). The rescaled
drag is then, in every zone (p' = 0 where theta < 1),

    D = int [ lam theta/(6h) + h p'/2 ] dx = lam int [ 2 theta/(3h) - h*/(2h^2) ] dx
      = int [ lam theta/(6h) - h p'/2 - h_top' p ] dx        (cylinder form),

the two forms differing by -(p h - p^2/2)', which still vanishes between the far fields
(p is continuous at rupture and reformation).
"""

from __future__ import annotations

import math

import numpy as np

from ..params import Params, check_finite
from .far_field import friction_tail, load_tail, pressure_drag_tail, pressure_tail, shear_tail

__all__ = [
    "cavity_indicator",
    "check_p_cav",
    "fischer_burmeister",
    "flux",
    "right_state",
    "right_tails",
    "shear_drag",
    "wall_drag",
]


def check_p_cav(value) -> float:
    """Validate the cavitation pressure: finite and <= 0 (the ambient far-field pressure is 0
    and p >= p_cav everywhere)."""
    v = check_finite("p_cav", value)
    if v > 0.0:
        raise ValueError(
            f"p_cav must be a finite number <= 0 (the ambient pressure is 0), got {value!r}"
        )
    return v


def flux(h, theta, H, lam):
    """F = lam (h theta - H)/h^3 and its partials dF/dh, dF/dtheta, dF/dH."""
    ih = 1.0 / h
    ih2 = ih * ih
    ih3 = ih2 * ih
    F = lam * (h * theta - H) * ih3
    Fh = lam * (3.0 * H - 2.0 * h * theta) * ih3 * ih
    Ft = lam * ih2
    FH = -lam * ih3
    return F, Fh, Ft, FH


def wall_drag(h, theta, H, lam):
    """Wall-form drag integrand lam theta/(6h) + h p'/2 = lam [2 theta/(3h) - H/(2h^2)]
    (the Couette shear acts on the liquid fraction theta; p' = F in the film, 0 in a
    cavity). At theta = 1 the full model's integrand."""
    return lam * (2.0 * theta / (3.0 * h) - H / (2.0 * h * h))


def shear_drag(h, theta, H, lam):
    """Shear on the cylinder lam theta/(6h) - h p'/2 = lam [-theta/(3h) + H/(2h^2)]."""
    return lam * (-theta / (3.0 * h) + H / (2.0 * h * h))


def fischer_burmeister(a, b, eps=0.0):
    """phi(a, b) = a + b - sqrt(a^2 + b^2 + 2 eps^2) and an element of its generalised
    gradient (at a = b = 0, eps = 0 the one of the direction (1, 1)).

    eps = 0 is the Fischer-Burmeister function (phi = 0 <=> complementarity); eps > 0 (a
    number or an array like a) is its smoothing, phi = 0 <=> a, b > 0 and a b = eps^2: a
    continuation device only (the solver ends every solve at eps = 0)."""
    r = np.sqrt(a * a + b * b + 2.0 * np.square(eps))
    safe = np.where(r > 0.0, r, 1.0)
    da = np.where(r > 0.0, 1.0 - a / safe, 1.0 - math.sqrt(0.5))
    db = np.where(r > 0.0, 1.0 - b / safe, 1.0 - math.sqrt(0.5))
    return a + b - r, da, db


#: the cavity indicator's ramp: s rises linearly from 0 at theta = 1 to 1 at
#: theta = 1 - THETA_RAMP (a constant of the discrete rows, not a tuning knob)
THETA_RAMP = 1e-2


def cavity_indicator(theta):
    """s = clip((1 - theta)/THETA_RAMP, 0, 1) and ds/dtheta.

    0 in a full film (theta = 1), 1 in a cavity whose liquid fraction is below
    1 - THETA_RAMP; piecewise linear, so semismooth. The discrete rows use it to pick the
    cavity row on intervals with a cavitated left node."""
    u = (1.0 - theta) / THETA_RAMP
    s = np.clip(u, 0.0, 1.0)
    s_t = np.where((u > 0.0) & (u < 1.0), -1.0 / THETA_RAMP, 0.0)
    return s, s_t


def _reformation_point(x_n: float, c: float, H: float, params: Params, p_cav: float) -> float:
    """x_r > x_n with T(x_r) = p_cav (Newton on the series; T rises to 0 like -lam/(3x^3))."""
    x = max(x_n, (params.lam / (3.0 * -p_cav)) ** (1.0 / 3.0))
    for _ in range(60):
        T = pressure_tail(x, c, H, params)[0]
        dT = params.lam / x**4  # leading-order slope of the series
        step = (T - p_cav) / dT
        x = max(x - step, 0.5 * (x + x_n))
        if abs(step) < 1e-14 * x:
            break
    return x


def right_state(x_n: float, c: float, H: float, params: Params, p_cav: float):
    """Right-end boundary value p(x_n) = max(T, p_cav) with (d/dc, d/dh*), and whether the
    film is full there."""
    T, Tc, TH = pressure_tail(x_n, c, H, params)
    if T >= p_cav:
        return T, Tc, TH, True
    return p_cav, 0.0, 0.0, False


def _cavity_shear(
    x_a: float, x_b: float | None, c: float, H: float, params: Params, p_cav: float
) -> float:
    """lam H/6 int_{x_a}^{x_b} dx/h^2 in the cavity, h = x^2 + pattern - c + p_cav, with the
    pattern-averaged series 1/h^2 ~ x^-4 + 2a x^-6 + 3(a^2 + beta^2/8) x^-8, a = c - p_cav."""
    a, b2 = c - p_cav, params.beta**2

    def G(x):  # antiderivative vanishing at infinity
        return -(x**-3 / 3.0 + 2.0 * a * x**-5 / 5.0 + 3.0 * (a * a + b2 / 8.0) * x**-7 / 7.0)

    return params.lam * H / 6.0 * ((0.0 if x_b is None else G(x_b)) - G(x_a))


def right_tails(x_n: float, c: float, H: float, params: Params, p_cav: float) -> dict:
    """Integrals over (x_n, inf) of the profile beyond the right end: load (with d/dc,
    d/dh*), wall-form drag, cylinder shear and pressure-drag parts."""
    T = pressure_tail(x_n, c, H, params)[0]
    if T >= p_cav:
        W, Wc, WH = load_tail(None, x_n, c, H, params)
        return {
            "load": W,
            "load_c": Wc,
            "load_h": WH,
            "full": True,
            "drag": friction_tail(None, x_n, c, H, params),
            "shear": shear_tail(None, x_n, c, H, params),
            "pressure": pressure_drag_tail(None, x_n, c, H, params),
        }
    if p_cav == 0.0:
        x_r = None
        W = Wc = WH = 0.0
        full = {"drag": 0.0, "shear": 0.0, "pressure": 0.0}
        p_top = 0.0
    else:
        x_r = _reformation_point(x_n, c, H, params, p_cav)
        W, Wc, WH = load_tail(None, x_r, c, H, params)
        W += p_cav * (x_r - x_n)  # T(x_r) = p_cav: the moving end adds nothing to d/dc, d/dh*
        full = {
            "drag": friction_tail(None, x_r, c, H, params),
            "shear": shear_tail(None, x_r, c, H, params),
            "pressure": pressure_drag_tail(None, x_r, c, H, params),
        }
        from .geometry import surface

        p_top = -p_cav * float(
            surface(np.array([x_r]), params)[0] - surface(np.array([x_n]), params)[0]
        )
    cav = _cavity_shear(x_n, x_r, c, H, params, p_cav)
    return {
        "load": W,
        "load_c": Wc,
        "load_h": WH,
        "full": False,
        "drag": full["drag"] + cav,
        "shear": full["shear"] + cav,
        "pressure": full["pressure"] + p_top,
    }
