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

    def film_at(self, x0: float) -> float:
        """h(x0): the film height between the nodes, by the degree-5 polynomial through the
        six nodes nearest x0 (sixth order in the spacing). Linear interpolation is second
        order and the pattern's curvature (beta/2) k^2 makes it coarse: h(0) at the paper's
        profile case was 1.1e-3 off at tol 1e-6 (this: 6.7e-9)."""
        x, h = np.asarray(self.x, dtype=float), np.asarray(self.h, dtype=float)
        m = min(6, x.size)
        lo = min(max(int(np.searchsorted(x, x0)) - m // 2, 0), x.size - m)
        xs, hs = x[lo : lo + m], h[lo : lo + m]
        value = 0.0
        for k in range(m):
            others = np.delete(xs, k)
            value += hs[k] * float(np.prod((x0 - others) / (xs[k] - others)))
        return value

    def cumulative_drag(self) -> tuple[np.ndarray, np.ndarray | None]:
        """(x, D(x)): the drag accumulated on the cylinder from -inf to x,

            D(x) = int_{-inf}^x [lam/(6h) - h p'/2 - h_top' p] ds       (cylinder form),

        at the nodes and then at x = +inf, where D(+inf) = drag_shear + drag_pressure, the
        total with both far-field tails (the right tail beyond the last node is O(lam/X), 0.35%
        of the drag at the paper's profile case). The total equals ``drag`` (the wall form,
        under the error estimate) to the momentum-balance miss described in
        :mod:`softlube.numerics.discretisation.forces` (1e-7 relative at tol 1e-8 on the
        paper panel). Arrays of n + 1 values; D is None for a model without a profile."""
        x = np.append(self.x, np.inf)
        if self.cumulative_drag_values is None:
            return x, None
        total = self.drag_shear + self.drag_pressure
        return x, np.append(self.cumulative_drag_values, total)

    def cumulative_lift(self) -> tuple[np.ndarray, np.ndarray | None]:
        """(x, L(x)): L(x) = int_{-inf}^x p ds at the nodes and then at x = +inf, where
        L(+inf) = load (4/3, both far-field tails included). Arrays of n + 1 values; L is
        None for a model without a profile."""
        x = np.append(self.x, np.inf)
        if self.cumulative_lift_values is None:
            return x, None
        return x, np.append(self.cumulative_lift_values, self.load)

    def plot(self, ax=None, *, what=("film", "pressure", "forces"), scales=None, xlim=None):
        """Draw the film h(x), the pressure p(x) and the cumulative drag and lift, one panel
        each (``what`` picks and orders them), and return the Axes.

        Parameters
        ----------
        ax : matplotlib Axes, sequence of Axes, or None
            Where to draw: one Axes per entry of ``what``; None makes a new figure (through
            pyplot, so that it shows in a notebook; nothing is shown otherwise).
        what : sequence of {"film", "pressure", "forces"}
        scales : softlube.physical.Scales or None
            Draw in SI units (x and h in m, p in Pa, forces in N/m) at these scales
            (``Contact.scales()``); None draws the dimensionless variables.
        xlim : (float, float) or None
            The x range (in the units drawn); None: the contact region, where |p| exceeds
            1% of its peak, widened by a third on each side.

        Returns
        -------
        The Axes (one) or a numpy array of Axes (several), in the order of ``what``.
        """
        from .plotting import plot_solution

        return plot_solution(self, ax, what=what, scales=scales, xlim=xlim)

    def sensitivities(self, *, estimate: bool = True):
        """dQ/dtheta for Q in (c, h_star, mu, drag, lift), theta in (lam, alpha, beta,
        phase), exact for the discrete solution (implicit-function theorem on the converged
        Newton system), each with an error estimate from the same Richardson pair and
        far-field widening as the values: a frozen
        :class:`~softlube.numerics.solvers.sensitivities.Sensitivities`
        (``estimate=False`` skips the estimate's re-solves). Model "full", method
        "newton" (ValueError for any other)."""
        from .solvers.sensitivities import sensitivities

        return sensitivities(self, estimate=estimate)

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
