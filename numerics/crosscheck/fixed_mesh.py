"""Discrete solutions at a fixed discretisation (given mesh, or given RK tolerance), for
measuring the order of a method.

:func:`softlube.solve` adapts its mesh and its domain to the tolerance, so the order of a
discretisation cannot be read off it. Here the mesh is the caller's and is never changed:

* :func:`newton_on_mesh`: the Hermite-Simpson discrete problem (``hermite_simpson.System``)
  on the nodes ``x``, solved by damped Newton to a scaled step ``step_tol``; mu from
  ``forces.forces`` (Simpson on the same nodes). Nominal order 4 in the mesh spacing.
* ``bvp_solver.solve_bvp_on_mesh`` and ``shooting.shoot_at_rtol`` are the other methods'
  fixed-discretisation entry points; all three return a :class:`DiscreteSolution`.

The truncated problem is the one every method discretises: p' = lam (h - h*)/h^3 on
[x_0, x_n], p = T (far-field series) at both ends, int p dx + load tails = 4/3.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..discretisation.forces import forces
from ..discretisation.hermite_simpson import System, pack, unpack
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from ..solvers.newton import newton

__all__ = ["DiscreteSolution", "newton_on_mesh"]


@dataclass(frozen=True)
class DiscreteSolution:
    """One discrete solution at a fixed discretisation.

    ``work`` is what the discretisation is measured by: the number of mesh intervals
    (``newton``, ``bvp``) or the right-hand-side evaluations of the final RK45 integration
    (``shooting``); ``steps`` the RK45 steps of that integration (0 for the mesh methods).
    ``residual`` is the method's own convergence measure (Newton's last scaled step; the
    largest relative collocation residual for ``bvp``; the shooting residuals' max-norm).
    """

    method: str
    params: Params
    x: np.ndarray = field(repr=False, compare=False)
    p: np.ndarray = field(repr=False, compare=False)
    c: float
    h_star: float
    mu: float
    work: int
    steps: int
    iterations: int
    residual: float

    @property
    def scalars(self) -> np.ndarray:
        """(c, h*, mu)."""
        return np.array([self.c, self.h_star, self.mu])


def newton_on_mesh(
    params: Params,
    x,
    start,
    *,
    model: Model = FULL_SOMMERFELD,
    step_tol: float = 1e-13,
) -> DiscreteSolution:
    """The Hermite-Simpson solution on the fixed nodes ``x`` (increasing), by Newton.

    ``start`` is any solution with ``x``, ``p``, ``c``, ``h_star`` (a :class:`Solution` or a
    :class:`DiscreteSolution`); its pressure is interpolated linearly onto ``x``. Raises
    ``ConvergenceError`` (from Newton) if the discrete problem is not solved to ``step_tol``.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 3 or not np.all(np.diff(x) > 0):
        raise ValueError("x must be a 1-d increasing array of at least 3 nodes")
    system = System.build(x, params, model)
    z0 = pack(np.interp(x, start.x, start.p), start.c, start.h_star)
    res = newton(system, z0, step_tol=step_tol, stage="newton on a fixed mesh")
    p, c, H = unpack(res.z)
    return DiscreteSolution(
        method="newton",
        params=params,
        x=x,
        p=p.copy(),
        c=float(c[0]),
        h_star=float(H[0]),
        mu=forces(system.mesh, res.z, params, model).mu,
        work=int(x.size - 1),
        steps=0,
        iterations=int(res.iterations),
        residual=float(res.step),
    )
