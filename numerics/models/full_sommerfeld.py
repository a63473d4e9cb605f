"""The full-Sommerfeld model: Reynolds + Winkler + load balance, negative pressures kept.

Paper eqs. (6a-c), overbars dropped (lengths in ell, heights and c in ell^2/(2R),
pressure in 3L/(4 ell)):

    film law      h = p + g(x) - c,
                  g(x) = x^2 + (beta/2) cos(pi x/alpha + phase)      (cylinder, no c),
    flux law      d/dx (h^3 p' - lam h) = 0  <=>  p' = F = lam (h - h*)/h^3,
                  dF/dh = lam (3h* - 2h)/h^4,   dF/dh* = -lam/h^3,
    closure       p(+-inf) = 0 (far-field series of :mod:`softlube.numerics.models.far_field`),
    load          int p dx = 4/3,
    drag          D = int [lam/(6h) + h p'/2] dx = lam int [2/(3h) - h*/(2h^2)] dx
                  (wall form; the cylinder form splits into the shear
                  lam/(6h) - h p'/2 = lam [-1/(3h) + h*/(2h^2)] and the pressure projection
                  -g'(x) p; see :mod:`softlube.numerics.discretisation.forces` for the sign convention).
"""

from __future__ import annotations

import numpy as np

from ..params import Params
from . import far_field
from .model import Model

__all__ = [
    "FULL_SOMMERFELD",
    "LOAD",
    "film",
    "flux",
    "shear_drag",
    "surface",
    "surface_slope",
    "wall_drag",
]

LOAD = 4.0 / 3.0


def surface(x: np.ndarray, params: Params) -> np.ndarray:
    """g(x) = x^2 + (beta/2) cos(pi x/alpha + phase): the cylinder profile without c."""
    x = np.asarray(x, dtype=float)
    if params.beta == 0.0:
        return x * x
    return x * x + 0.5 * params.beta * np.cos(params.k * x + params.phase)


def surface_slope(x: np.ndarray, params: Params) -> np.ndarray:
    """g'(x) = 2x - (pi beta/(2 alpha)) sin(pi x/alpha + phase)."""
    x = np.asarray(x, dtype=float)
    if params.beta == 0.0:
        return 2.0 * x
    return 2.0 * x - 0.5 * params.beta * params.k * np.sin(params.k * x + params.phase)


def film(p, g, c):
    """h = p + g - c (Winkler: the coating deflects by p)."""
    return p + g - c


def flux(h, H, lam):
    """F = lam (h - H)/h^3 and its partials dF/dh = lam (3H - 2h)/h^4, dF/dH = -lam/h^3."""
    ih = 1.0 / h
    ih3 = ih * ih * ih
    F = lam * (h - H) * ih3
    Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih
    FH = -lam * ih3
    return F, Fh, FH


def wall_drag(h, H, lam):
    """Wall-form drag integrand lam/(6h) + h p'/2 = lam [2/(3h) - H/(2h^2)]."""
    return lam * (2.0 / (3.0 * h) - H / (2.0 * h * h))


def shear_drag(h, H, lam):
    """Shear on the cylinder lam/(6h) - h p'/2 = lam [-1/(3h) + H/(2h^2)]."""
    return lam * (-1.0 / (3.0 * h) + H / (2.0 * h * h))


FULL_SOMMERFELD = Model(
    name="full",
    load=LOAD,
    surface=surface,
    surface_slope=surface_slope,
    film=film,
    flux=flux,
    wall_drag=wall_drag,
    shear_drag=shear_drag,
    pressure_tail=far_field.pressure_tail,
    load_tail=far_field.load_tail,
    friction_tail=far_field.friction_tail,
    shear_tail=far_field.shear_tail,
    pressure_drag_tail=far_field.pressure_drag_tail,
)
