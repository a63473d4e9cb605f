"""The full-Sommerfeld model: Reynolds + Winkler + load balance, negative pressures kept.

Paper eqs. (6a-c), overbars dropped (lengths in ell, heights and c in ell^2/(2R),
pressure in 3L/(4 ell)):

    film law      h = p + g(x) - c,
                  g(x) = x^2 + (beta/2) cos(pi x/alpha + phase)      (cylinder, no c;
                  :mod:`softlube.numerics.models.geometry`),
    flux law      d/dx (h^3 p' - lam h) = 0  <=>  p' = F = lam (h - h*)/h^3,
                  dF/dh = lam (3h* - 2h)/h^4,   dF/dh* = -lam/h^3,
    closure       p(+-inf) = 0 (far-field series of :mod:`softlube.numerics.models.far_field`),
    load          int p dx = 4/3,
    drag          D = int [lam/(6h) + h p'/2] dx = lam int [2/(3h) - h*/(2h^2)] dx
                  (wall form; the cylinder form splits into the shear
                  lam/(6h) - h p'/2 = lam [-1/(3h) + h*/(2h^2)] and the pressure projection
                  -g'(x) p; see :mod:`softlube.numerics.discretisation.forces` for the
                  sign convention).
"""

from __future__ import annotations

from ..params import Params
from . import far_field
from .geometry import surface, surface_slope
from .model import LOAD, Model

__all__ = ["FULL_SOMMERFELD", "LOAD", "film", "flux", "shear_drag", "wall_drag"]


def film(p, g, c):
    """h = p + g - c (Winkler: the coating deflects by p)."""
    return p + g - c


def flux(h, H, params: Params):
    """F = lam (h - H)/h^3 and its partials dF/dh = lam (3H - 2h)/h^4, dF/dH = -lam/h^3
    (h, H floats or arrays)."""
    lam = params.lam
    ih = 1.0 / h
    ih3 = ih * ih * ih
    F = lam * (h - H) * ih3
    Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih
    FH = -lam * ih3
    return F, Fh, FH


def wall_drag(h, H, params: Params):
    """Wall-form drag integrand lam/(6h) + h p'/2 = lam [2/(3h) - H/(2h^2)]."""
    return params.lam * (2.0 / (3.0 * h) - H / (2.0 * h * h))


def shear_drag(h, H, params: Params):
    """Shear on the cylinder lam/(6h) - h p'/2 = lam [-1/(3h) + H/(2h^2)]."""
    return params.lam * (-1.0 / (3.0 * h) + H / (2.0 * h * h))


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
