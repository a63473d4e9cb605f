"""What a model hands to the discretisation, the solvers and the force integrals.

A model is a frozen record of plain functions: the equations of one physical model, in
the toolkit's dimensionless variables. The Hermite-Simpson rows, Newton, continuation,
mesh adaptation and the forces take a model and call these; none of them re-codes an
equation. Adding a model is adding a sibling module that builds one of these records
(:mod:`softlube.numerics.models.full_sommerfeld` is the default).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Model"]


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
        The cylinder profile g(x) without c, and g'(x): geometry, independent of lam (a
        mesh is reused across lam).
    film : (p, g, c) -> ndarray
        The film law h(p, g, c).
    flux : (h, h_star, lam) -> (F, dF/dh, dF/dh_star)
        The flux law p' = F and its partial derivatives.
    wall_drag, shear_drag : (h, h_star, lam) -> ndarray
        Drag integrands: the moving-wall form and the cylinder's shear part.
    pressure_tail : (x, c, h_star, params) -> (p, dp/dc, dp/dh_star)  (x a float or an array)
        The far-field pressure that closes the truncated domain.
    load_tail : (x_left, x_right, c, h_star, params) -> (W, dW/dc, dW/dh_star)
        int p dx beyond the truncated domain (None for an end: no tail there).
    friction_tail, shear_tail, pressure_drag_tail : (x_left, x_right, c, h_star, params) -> float
        The same for the wall-form drag, the shear and the pressure-projection integrands.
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
