"""The result of a solve: a frozen record with the fields, scalars and diagnostics."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .errors import ConvergenceError
from .params import Params
from .path import SolvePath

__all__ = ["FINITE_FIELDS", "Solution"]

#: the scalars every Solution holds as finite numbers (drag_shear and drag_pressure may be
#: nan: the reduced models do not split the drag)
FINITE_FIELDS = ("c", "h_star", "mu", "drag", "load", "error_estimate")


@dataclass(frozen=True)
class Solution:
    """A converged solution of the fixed-load problem.

    Attributes
    ----------
    params : Params
    model : str
        The model's name: "full" (full Sommerfeld: Reynolds + Winkler + load balance).
    method : str
        "newton" (adaptive Hermite-Simpson + Newton) or "bvp" (scipy solve_bvp).
    x, p, h : ndarray, shape (n,)
        Nodes of the truncated domain [-X, X], pressure and film thickness there.
    c, h_star : float
        Penetration depth and the film height where p' = 0 (flux h^3 p' - lam h = -lam h*).
    mu : float
        Friction coefficient, rescaled: mu 2R/ell = (3/4) * drag (positive for lam > 0).
    drag, drag_shear, drag_pressure : float
        Rescaled drag int [lam/(6h) + h p'/2] dx, and its cylinder-form parts: shear
        int [lam/(6h) - h p'/2] dx and pressure projection -int h_top' p dx. drag is
        under the error estimate (mu = 3 drag/4); drag_shear and drag_pressure are
        uncontrolled diagnostics (:mod:`softlube.numerics.discretisation.forces`): their sum misses drag by 2e-7 to 1.8e-6
        relative at tol 1e-6 and up to 14 tol at tol 1e-10 on the panel, 1.35e-4 at
        lam = 1e-3, alpha = 0.02, beta = -8.71, tol 1e-6.
    load : float
        int p dx (4/3 at fixed load), including the far-field tails.
    error_estimate : float
        Estimated largest relative error over (c, h*, mu). Method "newton": the mesh error
        (Richardson between the mesh and its every-other-node coarsening, |Q_n - Q_n/2|/15)
        plus the far-field truncation error (:mod:`softlube.numerics.solvers.truncation`); method "bvp": the change
        under a 10x tighter solve_bvp tolerance plus the same truncation part with solve_bvp
        as the solver (:mod:`softlube.numerics.crosscheck.bvp`); other methods and models
        say in their own docs what theirs covers. An estimate, not a bound. c is measured
        relative to max(|c|, h*) (c passes through 0 as lam grows).
    nodes, iterations : int
        Nodes of the returned mesh; Newton iterations summed over the whole solve
        (continuation and refinement included).
    wall_s : float
        Wall time of the whole solve (continuation included).
    path : SolvePath or None
        The path the solve took (start, retries, continuation steps, folds, refinement
        rounds); None for methods without one.
    notes : tuple of str
        How the model was chosen (``model="auto"``: each candidate and why it was taken or
        passed over); empty otherwise.
    """

    params: Params
    model: str
    method: str
    x: np.ndarray = field(repr=False, compare=False)
    p: np.ndarray = field(repr=False, compare=False)
    h: np.ndarray = field(repr=False, compare=False)
    c: float
    h_star: float
    mu: float
    drag: float
    drag_shear: float
    drag_pressure: float
    load: float
    error_estimate: float
    nodes: int
    iterations: int
    wall_s: float
    cumulative_drag_values: np.ndarray | None = field(repr=False, compare=False, default=None)
    cumulative_lift_values: np.ndarray | None = field(repr=False, compare=False, default=None)
    path: SolvePath | None = field(repr=False, compare=False, default=None)
    notes: tuple = field(compare=False, default=())

    def __post_init__(self):
        """A Solution is never returned with a non-finite value: a model whose arithmetic
        overflowed (or produced nan) raises ConvergenceError naming what is not finite."""
        bad = [k for k in FINITE_FIELDS if not math.isfinite(float(getattr(self, k)))]
        bad += [
            k
            for k in ("x", "p", "h")
            if getattr(self, k) is not None and not np.isfinite(getattr(self, k)).all()
        ]
        if bad:
            values = (
                ", ".join(f"{k}={getattr(self, k)!r}" for k in bad if k in FINITE_FIELDS)
                or "arrays"
            )
            raise ConvergenceError(
                f"model {self.model!r} produced non-finite {', '.join(bad)} ({values}): the "
                "parameters are beyond what its arithmetic represents in double precision",
                params=self.params.to_dict(),
                stage=f"{self.model} result",
            )

    def cumulative_drag(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, D(x)) at the nodes, D(x) = int_{-inf}^x [lam/(6h) - h p'/2 - h_top' p] ds: the
        drag accumulated on the cylinder (cylinder-form traction, left far-field tail
        included). D(+inf) = drag; the right tail beyond the last node, O(lam/X), is not in
        the array."""
        return self.x, self.cumulative_drag_values

    def cumulative_lift(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, L(x)) at the nodes, L(x) = int_{-inf}^x p ds (left tail included);
        L(+inf) = load = 4/3, the right tail beyond the last node not being in the array."""
        return self.x, self.cumulative_lift_values

    def to_dict(self) -> dict:
        """JSON-serialisable scalars (parameters, model, method, results, diagnostics)."""
        from .. import __version__

        d = self.params.to_dict()
        d.update(
            model=self.model,
            method=self.method,
            c=self.c,
            h_star=self.h_star,
            mu=self.mu,
            drag=self.drag,
            drag_shear=self.drag_shear,
            drag_pressure=self.drag_pressure,
            load=self.load,
            error_estimate=self.error_estimate,
            nodes=self.nodes,
            iterations=self.iterations,
            wall_s=self.wall_s,
            version=__version__,
        )
        if self.path is not None:
            path = self.path.to_dict()
            del path["steps"]  # the counts stand for them in a one-line record
            d["path"] = path
        if self.notes:
            d["notes"] = list(self.notes)
        return {k: (float(v) if isinstance(v, (np.floating,)) else v) for k, v in d.items()}
