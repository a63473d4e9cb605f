"""The mesh: nodes of the truncated domain, interval widths, midpoints, and the surface there."""

from __future__ import annotations

import numpy as np

from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params

__all__ = ["Mesh", "make_mesh"]


class Mesh:
    """Nodes x (shape (n+1,)), interval widths d and midpoints xm (shape (n,)), and the
    cylinder profile g at the nodes and gm at the midpoints."""

    __slots__ = ("d", "g", "gm", "x", "xm")

    def __init__(self, x: np.ndarray, g: np.ndarray, gm: np.ndarray):
        self.x = x
        self.d = np.diff(x)
        self.xm = 0.5 * (x[:-1] + x[1:])
        self.g = g
        self.gm = gm


def make_mesh(x, params: Params, model: Model = FULL_SOMMERFELD) -> Mesh:
    """The mesh on nodes x (increasing), with the model's surface g evaluated there."""
    x = np.asarray(x, dtype=float)
    return Mesh(x, model.surface(x, params), model.surface(0.5 * (x[:-1] + x[1:]), params))
