"""The Hermite-Simpson interval formula, written once (the compiled loops of
:mod:`softlube.numerics.discretisation.kernels` are its one deliberate, bitwise-tested copy).

On each interval [x_i, x_{i+1}] of width d_i, with F = p' from the model's flux law at the
nodes and the midpoint::

    p_m  = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8                (Hermite midpoint),
    p_{i+1} - p_i = d_i (F_i + 4 F_m + F_{i+1})/6                   (the collocation row),
    Q_i  = d_i (p_i + p_{i+1})/2 + d_i^2 (F_i - F_{i+1})/12         (Hermite load),

Q_i being the exact integral of the cubic Hermite interpolant of p. Simpson's rule with the
Hermite midpoint values is also the force integrals' quadrature
(:mod:`softlube.numerics.discretisation.forces`).
"""

from __future__ import annotations

import numpy as np

from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from .mesh import Mesh

__all__ = ["hermite_load", "hermite_midpoint", "interval_values", "min_film", "simpson"]


def hermite_midpoint(d, p, FL, FR):
    """p_m = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8: the cubic Hermite interpolant of p
    at each interval's midpoint, shape (n,) (d the interval widths)."""
    return 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 8.0


def simpson(d, fL, fm, fR):
    """d_i (f_i + 4 f_m + f_{i+1})/6 on each interval, shape (n,): Simpson's rule with the
    midpoint values (the collocation row's quadrature and the force integrals')."""
    return d * (fL + 4.0 * fm + fR) / 6.0


def hermite_load(d, p, FL, FR):
    """Q_i = d_i (p_i + p_{i+1})/2 + d_i^2 (F_i - F_{i+1})/12: the exact integral of the
    cubic Hermite interpolant of p over each interval, shape (n,)."""
    return d * 0.5 * (p[:-1] + p[1:]) + d * d * (FL - FR) / 12.0


def interval_values(mesh: Mesh, p, c, H, params: Params, model: Model = FULL_SOMMERFELD):
    """Film thickness and F at left/right nodes and midpoints of each interval.

    Every interval uses the c, h* copies of its left node.

    Returns
    -------
    dict of ndarrays, shape (n,) each: hL, hR, hm, FL, FR, Fm, FhL, FhR, Fhm, FHL, FHR, FHm, pm
    """
    cl, Hl = c[:-1], H[:-1]
    hL = model.film(p[:-1], mesh.g[:-1], cl)
    hR = model.film(p[1:], mesh.g[1:], cl)
    FL, FhL, FHL = model.flux(hL, Hl, params)
    FR, FhR, FHR = model.flux(hR, Hl, params)
    pm = hermite_midpoint(mesh.d, p, FL, FR)
    hm = model.film(pm, mesh.gm, cl)
    Fm, Fhm, FHm = model.flux(hm, Hl, params)
    return {
        "hL": hL,
        "hR": hR,
        "hm": hm,
        "FL": FL,
        "FR": FR,
        "Fm": Fm,
        "FhL": FhL,
        "FhR": FhR,
        "Fhm": Fhm,
        "FHL": FHL,
        "FHR": FHR,
        "FHm": FHm,
        "pm": pm,
    }


def min_film(mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD) -> float:
    """Smallest film thickness over nodes and Hermite midpoints."""
    p, H = z[0:-1:2], z[1:-1:2]
    cc = z[-1]
    hL = model.film(p[:-1], mesh.g[:-1], cc)
    hR = model.film(p[1:], mesh.g[1:], cc)
    hmin = min(hL.min(), hR.min())
    if not hmin > model.film_floor(params):
        return hmin
    FL = model.flux(hL, H[:-1], params)[0]
    FR = model.flux(hR, H[:-1], params)[0]
    return min(hmin, model.film(hermite_midpoint(mesh.d, p, FL, FR), mesh.gm, cc).min())
