"""The homogenised (two-scale, alpha -> 0) model: the full model averaged over one period.

When the pattern is short against the contact, average the Reynolds equation over one
period 2 alpha at fixed mean gap b(x) = pbar + x^2 - c (the pressure fluctuation is
O(alpha), its effect on the mean O(alpha^2)). With a = beta/2 and s = sqrt(b^2 - a^2)::

    film law      b = pbar + x^2 - c               (the smooth cylinder: geometry.cylinder),
    flux law      pbar' = F = lam ( <h^-2> - h* <h^-3> ),
                  dF/db = lam (3 h* <h^-4> - 2 <h^-3>),   dF/dh* = -lam <h^-3>,
    averages      <h^-1> = 1/s,  <h^-2> = b/s^3,  <h^-3> = (2 b^2 + a^2)/(2 s^5),
                  <h^-4> = (2 b^3 + 3 a^2 b)/(2 s^7)
                  (<(b + a cos)^-n> = P_{n-1}(b/s)/s^n; asymptotics.averages derives them),
    closure       pbar(+-inf) = 0 by the pattern-averaged far-field series
                  (far_field.mean_pressure_tail, mean_load_tail),
    load          int pbar dx = 4/3,
    drag          D = lam int [2/3 <h^-1> - h*/2 <h^-2>] dx   (wall form),
                  shear on the cylinder lam int [-1/3 <h^-1> + h*/2 <h^-2>] dx.

The averages exist only while the mean gap stays above the pattern amplitude (b > |a|: no
crest touches): that is the model's film floor. With a = 0 it is the smooth full model.
The equations have no pattern left, so they are solved by the same Hermite-Simpson
:class:`~softlube.numerics.discretisation.hermite_simpson.System` and Newton as the full
model, on a few hundred nodes (:mod:`softlube.numerics.reduced.homogenised`).

Model error. The two-scale expansion p = pbar + k^-1 p1(x, theta) + ... (k = pi/alpha) has
p1 = int (F - <F>) dtheta, odd in theta against the even F_h, so its mean effect vanishes
and the first neglected term is O(k^-2): the squares of the fluctuation pressure and of the
slow-variation scale of the gap, each against the thinnest film of the period, the crest
clearance m = b - |a| (where the averages' h^-n weights sit when the crests nearly touch,
b -> |a|)::

    E = SAFETY max_x [ (2 |F_1|/(k m))^2 + (|b'|/(k m))^2 ],
    F_1 = <F cos theta> = lam ( -a/s^3 + (3/2) h* a b / s^5 ).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..params import Params
from . import far_field
from .full_sommerfeld import FULL_SOMMERFELD, film
from .geometry import cylinder, cylinder_slope

__all__ = ["HOMOGENISED", "SAFETY", "averages", "flux", "model_error", "shear_drag", "wall_drag"]

#: measured error / E (E without SAFETY) against the full model at tol 1e-10: 0.02-1.01 over
#: 28 scenes, (lam, alpha, beta) = (100, .1, 1), (1000, .6, 4), (1000, .1, 4), (5, .1, 1),
#: (5, .05, 1), (20, .05, 2), (1e4, .02, 10), (2, .1, .5), (1, .3, .3), lam {3, 5, 20} x
#: alpha {.02, .05} x beta {4, 10}, (8, .03, 10), (100, .05, 10), (1000, .05, 10),
#: (3, .05, 6), (2, .02, 2), (50, .02, 10), (10, .05, 8); largest at beta = 10, lam = 100 and
#: 1000 (1.01, 0.97). With the clearance s = sqrt(b^2 - a^2) in place of m the ratio reached
#: 6.6 at beta = 10 (after its factor 3 the estimate was up to 2.2x below the error). The
#: estimate is 2 E (benchmarks/auto_homogenised.py measures it on 24 more scenes: 0.04-0.42).
SAFETY = 2.0


def averages(b, params: Params):
    """(s, <h^-1>, <h^-2>, <h^-3>, <h^-4>) over one period at mean gap b, a = beta/2."""
    a = 0.5 * params.beta
    D = b * b - a * a
    s = np.sqrt(D)
    A1 = 1.0 / s
    A2 = b / (s * D)
    A3 = (2 * b * b + a * a) / (2 * s * D * D)
    A4 = (2 * b**3 + 3 * a * a * b) / (2 * s * D**3)
    return s, A1, A2, A3, A4


def flux(b, H, params: Params):
    """F = lam (<h^-2> - H <h^-3>) and its partials dF/db, dF/dH."""
    lam = params.lam
    _, _, A2, A3, A4 = averages(b, params)
    return lam * (A2 - H * A3), lam * (3 * H * A4 - 2 * A3), -lam * A3


def wall_drag(b, H, params: Params):
    """Averaged wall-form drag integrand lam (2/3 <h^-1> - H/2 <h^-2>)."""
    _, A1, A2, _, _ = averages(b, params)
    return params.lam * (2.0 / 3.0 * A1 - 0.5 * H * A2)


def shear_drag(b, H, params: Params):
    """Averaged shear on the cylinder lam (-1/3 <h^-1> + H/2 <h^-2>)."""
    _, A1, A2, _, _ = averages(b, params)
    return params.lam * (-1.0 / 3.0 * A1 + 0.5 * H * A2)


def film_floor(params: Params) -> float:
    """|beta|/2: the averages need b > |a| (no crest touches)."""
    return 0.5 * abs(params.beta)


def model_error(x, p, c: float, H: float, params: Params) -> float:
    """The model's error estimate E (module docstring) for the mean pressure p on nodes x."""
    if params.beta == 0.0:
        return 0.0
    a = 0.5 * abs(params.beta)
    b = film(p, cylinder(x, params), c)
    s = np.sqrt(b * b - a * a)
    bp = flux(b, H, params)[0] + cylinder_slope(x, params)
    F1 = params.lam * (-a / s**3 + 1.5 * H * a * b / s**5)
    km = params.k * (b - a)  # k times the crest clearance m
    return SAFETY * float(np.max((2.0 * np.abs(F1) / km) ** 2 + (np.abs(bp) / km) ** 2))


#: the full model's record with the averaged laws, the smooth cylinder and the mean closure
#: (the film law, the load and the drag tails are the full model's)
HOMOGENISED = replace(
    FULL_SOMMERFELD,
    name="homogenised",
    surface=cylinder,
    surface_slope=cylinder_slope,
    flux=flux,
    wall_drag=wall_drag,
    shear_drag=shear_drag,
    pressure_tail=far_field.mean_pressure_tail,
    load_tail=far_field.mean_load_tail,
    film_floor=film_floor,
)
