"""The rigid, patterned cylinder surface and the film thickness.

    h_top(x) = x^2 + (beta/2) cos(pi x/alpha + phase) - c     (cylinder surface)
    h(x)     = p(x) + h_top(x)                                 (Winkler: delta = p)
"""

from __future__ import annotations

import numpy as np

from .params import Params

__all__ = ["surface", "surface_slope"]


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
