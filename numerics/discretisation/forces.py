"""Forces on the cylinder: drag (friction), its shear and pressure parts, and lift.

Sign convention. The coating slides toward +x at speed v under the fixed cylinder. The
fluid drags the cylinder toward +x; with the cylinder's outward normal pointing down into
the film, the x-traction on it is  -p h_top' - eta du/dz|_top, and in rescaled variables the
rescaled drag is

    D = int [ lam/(6h) - h p'/2 - h_top' p ] dx            (cylinder form)
      = int [ lam/(6h) + h p'/2 ] dx                        (wall form)
      = lam int [ 2/(3h) - h*/(2h^2) ] dx,

the two forms being equal by the film's momentum balance (they differ by the total
derivative (p h + p^2/2)', which vanishes between the far fields). The paper's printed
integral (eq. 9b) is -D: it takes the traction with the normal pointing out of the film,
so it is negative for lam > 0. softlube reports the positive coefficient

    mu * 2R/ell = D / (4/3) = (3/4) D.

The wall form has no cancellation between a large pattern slope and the pressure, so it
is the one used for ``mu``; the cylinder-form parts are kept for their physical split
(shear on the cylinder, horizontal projection of the pressure on its patterned surface).

Only the wall form is under error control. ``drag_shear`` and ``drag_pressure`` are
uncontrolled diagnostics: they are integrated by the same Simpson rule on the solver's
mesh, which is adapted to the solution and the wall-form integrand, not to h_top' p, whose
pattern part (slope amplitude beta pi/(2 alpha)) is large and cancels against the shear
part; no estimate covers them. Their sum should equal ``drag`` (the total derivative
vanishes), and the measured miss |drag_shear + drag_pressure - drag| / drag is (Newton on
the reference panel plus lam = 1000, alpha = 0.6, beta = 4, ``python
benchmarks/drag_split.py``): 2.0e-7 to 1.8e-6 at tol 1e-6, 3.1e-9 to 9.8e-8 at tol 1e-8,
3.9e-11 to 1.4e-9 at tol 1e-10 (0.4 to 14 tol; 1.2 to 360 times the error estimate), and
1.35e-4 at lam = 1e-3, alpha = 0.02, beta = -8.71, tol 1e-6 (pattern slope amplitude
684; found by Hypothesis, tests/test_properties.py). The miss bounds their error only
from below (one of the two is off by at least half the miss less drag's own error), it is
not an estimate of it.

Lift is int p dx (= 4/3 at fixed load).

The drag integrals use Simpson's rule on each interval with the Hermite midpoint values
(4th order, like the discretisation); the lift is the exact integral of the Hermite cubic
interpolant of p; all add the far-field tails. The integrands and tails come from the
model (:mod:`softlube.numerics.models.full_sommerfeld` by default).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from .hermite_simpson import unpack
from .interval import hermite_load, interval_values, simpson
from .mesh import Mesh

__all__ = [
    "Forces",
    "cumulative_drag",
    "cumulative_lift",
    "forces",
    "forces_and_cumulative",
    "friction",
]


@dataclass(frozen=True)
class Forces:
    """Rescaled forces: drag (wall form), its cylinder-form parts, lift, and mu = 3 drag/4."""

    drag: float
    drag_shear: float
    drag_pressure: float
    lift: float
    mu: float


def _integrands(mesh: Mesh, z: np.ndarray, params: Params, model: Model):
    """Node, midpoint and right-node values of the wall, shear and pressure-drag integrands
    and of p, and the Hermite load per interval."""
    p, c, H = unpack(z)
    v = interval_values(mesh, p, c, H, params, model)
    Hl = H[:-1]

    def wall(h):
        return model.wall_drag(h, Hl, params)

    def shear(h):
        return model.shear_drag(h, Hl, params)

    slope = model.surface_slope
    sL, sR = slope(mesh.x[:-1], params), slope(mesh.x[1:], params)
    sM = slope(mesh.xm, params)
    return {
        "wall": (wall(v["hL"]), wall(v["hm"]), wall(v["hR"])),
        "shear": (shear(v["hL"]), shear(v["hm"]), shear(v["hR"])),
        "pressure": (-sL * p[:-1], -sM * v["pm"], -sR * p[1:]),
        "p": (p[:-1], v["pm"], p[1:]),
        "hermite_load": hermite_load(mesh.d, p, v["FL"], v["FR"]),
    }


def _simpson(mesh, triple):
    return simpson(mesh.d, *triple)


def forces(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD, _ig=None
) -> Forces:
    """Integrate the forces of a discrete solution (truncated domain + far-field tails)."""
    _, c, H = unpack(z)
    xl, xr = mesh.x[0], mesh.x[-1]
    cc, hh = c[0], H[0]
    ig = _integrands(mesh, z, params, model) if _ig is None else _ig
    drag = _simpson(mesh, ig["wall"]).sum() + model.friction_tail(xl, xr, cc, hh, params)
    shear = _simpson(mesh, ig["shear"]).sum() + model.shear_tail(xl, xr, cc, hh, params)
    pres = _simpson(mesh, ig["pressure"]).sum() + model.pressure_drag_tail(xl, xr, cc, hh, params)
    # lift: exact integral of the Hermite cubic interpolant of p (the discrete conserved
    # quantity the load constraint fixes), plus the far-field tails
    lift = ig["hermite_load"].sum() + model.load_tail(xl, xr, cc, hh, params)[0]
    return Forces(
        drag=float(drag),
        drag_shear=float(shear),
        drag_pressure=float(pres),
        lift=float(lift),
        mu=0.75 * float(drag),
    )


def friction(mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD) -> float:
    """mu = 3 D/4 alone (wall form and its tail, as :func:`forces`), without the
    cylinder-form parts and the lift: what the error estimates compare."""
    p, H = z[0:-1:2], z[1:-1:2]
    cc = z[-1]
    v = interval_values(mesh, p, np.full(p.size, cc), H, params, model)
    Hl = H[:-1]
    wall = [model.wall_drag(v[k], Hl, params) for k in ("hL", "hm", "hR")]
    drag = _simpson(mesh, wall).sum() + model.friction_tail(mesh.x[0], mesh.x[-1], cc, H[0], params)
    return 0.75 * float(drag)


def _cumulative(mesh, triple, left_tail):
    inc = _simpson(mesh, triple)
    return left_tail + np.concatenate([[0.0], np.cumsum(inc)])


def forces_and_cumulative(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD
) -> tuple[Forces, np.ndarray, np.ndarray]:
    """:func:`forces`, :func:`cumulative_drag` and :func:`cumulative_lift` from one
    evaluation of the integrands (what a returned Solution carries)."""
    ig = _integrands(mesh, z, params, model)
    return (
        forces(mesh, z, params, model, _ig=ig),
        cumulative_drag(mesh, z, params, model, _ig=ig),
        cumulative_lift(mesh, z, params, model, _ig=ig),
    )


def cumulative_drag(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD, _ig=None
) -> np.ndarray:
    """D(x) = int_{-inf}^x [lam/(6h) - h p'/2 - h_top' p] ds at the nodes (cylinder form;
    uncontrolled like ``drag_shear`` and ``drag_pressure``, see the module docstring).

    The local integrand is the traction on the cylinder, so this is the physical
    accumulation of drag along the contact; D(+inf) = drag.
    """
    _, c, H = unpack(z)
    xl = mesh.x[0]
    cc, hh = c[0], H[0]
    ig = _integrands(mesh, z, params, model) if _ig is None else _ig
    left = model.shear_tail(xl, None, cc, hh, params) + model.pressure_drag_tail(
        xl, None, cc, hh, params
    )
    return _cumulative(mesh, ig["shear"], 0.0) + _cumulative(mesh, ig["pressure"], left)


def cumulative_lift(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD, _ig=None
) -> np.ndarray:
    """L(x) = int_{-inf}^x p ds at the nodes; L(+inf) = 4/3 at fixed load."""
    _, c, H = unpack(z)
    xl = mesh.x[0]
    left = model.load_tail(xl, None, c[0], H[0], params)[0]
    inc = (_integrands(mesh, z, params, model) if _ig is None else _ig)["hermite_load"]
    return left + np.concatenate([[0.0], np.cumsum(inc)])
