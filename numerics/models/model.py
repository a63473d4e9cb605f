"""What a model hands to the discretisation, the solvers and the force integrals.

A model is a frozen record of plain functions: the equations of one physical model, in
the toolkit's dimensionless variables. The Hermite-Simpson rows, Newton, continuation,
mesh adaptation and the forces take a model and call these; none of them re-codes an
equation. Adding a model is adding a sibling module that builds one of these records
(:mod:`softlube.numerics.models.full_sommerfeld` is the default,
:mod:`softlube.numerics.models.homogenised` the two-scale one) and naming it in the model
registry of :mod:`softlube.numerics.solve`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["LOAD", "Model", "no_floor"]

#: the fixed load int p dx in every model: the load of the smooth dry contact, 4/3 in units
#: of 3L/(4 ell) times ell (the scaling of the toolkit's variables)
LOAD = 4.0 / 3.0


def no_floor(params) -> float:
    """The film floor of a model whose only admissibility condition is h > 0."""
    return 0.0


@dataclass(frozen=True)
class Model:
    """The equations of one model.

    Attributes
    ----------
    name : str
        What ``Solution.model`` reports.
    load : float
        The fixed load int p dx.
    surface, surface_slope : (x, params) -> ndarray
        The cylinder profile g(x) without c, and g'(x) (:mod:`.geometry`): independent of
        lam (a mesh is reused across lam).
    film : (p, g, c) -> ndarray
        The film law h(p, g, c).
    flux : (h, h_star, params) -> (F, dF/dh, dF/dh_star)
        The flux law p' = F and its partial derivatives.
    wall_drag, shear_drag : (h, h_star, params) -> ndarray
        Drag integrands: the moving-wall form and the cylinder's shear part.
    pressure_tail : (x, c, h_star, params) -> (p, dp/dc, dp/dh_star)  (x a float or an array)
        The far-field pressure that closes the truncated domain.
    load_tail : (x_left, x_right, c, h_star, params) -> (W, dW/dc, dW/dh_star)
        int p dx beyond the truncated domain (None for an end: no tail there).
    friction_tail, shear_tail, pressure_drag_tail : (x_left, x_right, c, h_star, params) -> float
        The same for the wall-form drag, the shear and the pressure-projection integrands.
    film_floor : (params) -> float
        A state is admissible where the film exceeds this at every node and Hermite
        midpoint (0: h > 0; the homogenised model's period averages need h > |beta|/2).
    """

    name: str
    load: float
    surface: Callable
    surface_slope: Callable
    film: Callable
    flux: Callable
    wall_drag: Callable
    shear_drag: Callable
    pressure_tail: Callable
    load_tail: Callable
    friction_tail: Callable
    shear_tail: Callable
    pressure_drag_tail: Callable
    film_floor: Callable = no_floor
