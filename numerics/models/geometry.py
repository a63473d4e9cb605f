"""The cylinder's surface: g(x) and g'(x), the geometry every model's film is built on.

In the toolkit's variables (lengths in ell, heights in ell^2/(2R))::

    g(x)  = x^2 + (beta/2) cos(pi x/alpha + phase)            (the patterned cylinder, no c),
    g'(x) = 2x - (pi beta/(2 alpha)) sin(pi x/alpha + phase),

and the smooth cylinder x^2, 2x alone (the mean surface of the homogenised model, where
the pattern enters through period averages instead). Geometry only: g does not depend on
lam, so a mesh is reused across lam.
"""

from __future__ import annotations

import numpy as np

from ..params import Params

__all__ = ["cylinder", "cylinder_slope", "surface", "surface_slope"]


def _points(x):
    """x as a float array; a float as it is (the same values, without an array's cost: the
    shooting integrator evaluates one point at a time)."""
    return x if isinstance(x, float) else np.asarray(x, dtype=float)


def cylinder(x: np.ndarray, params: Params) -> np.ndarray:
    """x^2: the smooth cylinder (g without the pattern)."""
    x = _points(x)
    return x * x


def cylinder_slope(x: np.ndarray, params: Params) -> np.ndarray:
    """2x: the slope of the smooth cylinder."""
    return 2.0 * _points(x)


def surface(x: np.ndarray, params: Params) -> np.ndarray:
    """g(x) = x^2 + (beta/2) cos(pi x/alpha + phase): the cylinder profile without c."""
    x = _points(x)
    if params.beta == 0.0:
        return x * x
    return x * x + 0.5 * params.beta * np.cos(params.k * x + params.phase)


def surface_slope(x: np.ndarray, params: Params) -> np.ndarray:
    """g'(x) = 2x - (pi beta/(2 alpha)) sin(pi x/alpha + phase)."""
    x = _points(x)
    if params.beta == 0.0:
        return 2.0 * x
    return 2.0 * x - 0.5 * params.beta * params.k * np.sin(params.k * x + params.phase)
