"""The mesh: nodes of the truncated domain, interval widths, midpoints, and the surface there."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params

__all__ = ["Mesh", "make_mesh"]


@dataclass(frozen=True, eq=False, slots=True)
class Mesh:
    """Nodes x (shape (n+1,)), the model's surface g at the nodes and gm at the midpoints
    (shape (n,)); the interval widths d and midpoints xm (shape (n,)) follow from x."""

    x: np.ndarray
    g: np.ndarray
    gm: np.ndarray
    d: np.ndarray = field(init=False, repr=False)
    xm: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "d", np.diff(self.x))
        object.__setattr__(self, "xm", 0.5 * (self.x[:-1] + self.x[1:]))


def make_mesh(x, params: Params, model: Model = FULL_SOMMERFELD) -> Mesh:
    """The mesh on nodes x (increasing), with the model's surface g evaluated there."""
    x = np.asarray(x, dtype=float)
    return Mesh(x, model.surface(x, params), model.surface(0.5 * (x[:-1] + x[1:]), params))
