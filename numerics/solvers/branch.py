"""Points on the solution branch: the continuation parameter, the bookkeeping of one
solve, and the primitives both continuation steppers share.

:class:`ContinuationParameter` is the parameter continued in (:data:`LOG_LAM`, s = log lam,
or :data:`BETA`, s = beta) as an object (name, get, set); :class:`Context` is the mutable
bookkeeping of one solve (iterations, mesh accuracy, the steps and folds passed), whose
budgets all come from its :class:`~softlube.numerics.settings.SolverSettings`. The primitives: a
fixed-parameter Newton solve on a system, remeshing to the solution, and the tangent
dz/ds = -J^-1 dr/ds.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..discretisation import adaptation
from ..discretisation.hermite_simpson import System
from ..errors import ConvergenceError, Status
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from ..path import PathStep
from ..settings import DEFAULT_SETTINGS, SolverSettings
from .newton import newton

__all__ = [
    "BETA",
    "LOG_LAM",
    "Context",
    "ContinuationParameter",
    "adapted_guess",
    "dr_ds",
    "half_width",
    "remesh",
    "solve_on",
    "tangent",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ContinuationParameter:
    """A continuation parameter: s = get(params), params = set(params, s), and the
    conversions between s and the parameter's own value (lam or beta)."""

    name: str
    get: Callable[[Params], float]
    set: Callable[[Params, float], Params]
    to_s: Callable[[float], float]
    value: Callable[[float], float]
    max_step: Callable[[SolverSettings], float]

    def at(self, params: Params, s: float) -> Params:
        """params with this parameter at s; a step out of the valid range (a runaway, not
        user input) raises ConvergenceError."""
        try:
            return self.set(params, s)
        except (ValueError, OverflowError):
            raise ConvergenceError(
                f"continuation step left the valid range ({self.name} = "
                f"{self.value(s) if abs(s) < 700 else s:g})",
                params=params.to_dict(),
                stage=f"continuation in {self.name}",
                status=Status.CONTINUATION_RANGE,
            ) from None


LOG_LAM = ContinuationParameter(
    name="lam",
    get=lambda p: math.log(p.lam),
    set=lambda p, s: Params(math.exp(s), p.alpha, p.beta, p.phase),  # = replace(p, lam=e^s)
    to_s=math.log,
    value=math.exp,
    max_step=lambda st: st.loglam_max_step,
)
BETA = ContinuationParameter(
    name="beta",
    get=lambda p: p.beta,
    set=lambda p, s: Params(p.lam, p.alpha, s, p.phase),  # = replace(p, beta=s)
    to_s=float,
    value=float,
    max_step=lambda st: math.inf,
)


@dataclass
class Context:
    """Mutable bookkeeping of one solve (not a result): iterations, accuracy, domain, the
    continuation steps and folds passed."""

    kappa: float
    settings: SolverSettings = DEFAULT_SETTINGS
    model: Model = FULL_SOMMERFELD
    iterations: int = 0
    folds: list = field(default_factory=list)
    steps: list = field(default_factory=list)
    last_residual: float = float("nan")  # residual of the latest failed attempt

    @property
    def x_hat(self) -> float:
        return self.settings.x_hat

    def check_budget(self, params: Params, stage: str):
        limit = self.settings.max_iterations
        if self.iterations > limit:
            raise ConvergenceError(
                f"iteration budget exhausted ({self.iterations} > {limit} Newton iterations)",
                residual=self.last_residual,
                iterations=self.iterations,
                params=params.to_dict(),
                stage=stage,
                status=Status.ITERATION_BUDGET,
            )

    def record(self, param: ContinuationParameter, s: float, kind: str, iterations: int):
        self.steps.append(PathStep(param.name, param.value(s), kind, iterations))
        log.info(
            "%s continuation: %s = %.6g (%d Newton iterations)",
            kind,
            param.name,
            param.value(s),
            iterations,
        )


def half_width(c: float, beta: float, x_hat: float) -> float:
    """Truncation X = x_hat sqrt(max(1, |c| + |beta|/2)): the contact scale times x_hat."""
    return x_hat * math.sqrt(max(1.0, abs(c) + 0.5 * abs(beta)))


def solve_on(system: System, z_guess, ctx: Context, stage, max_iter=None, step_tol=None):
    """Newton on ``system`` from z_guess; returns (system, z). Iterations go to ctx."""
    st = ctx.settings
    res = newton(
        system,
        z_guess,
        max_iter=st.path_newton_iter if max_iter is None else max_iter,
        stage=stage,
        step_tol=st.path_step_tol if step_tol is None else step_tol,
        settings=st,
    )
    ctx.iterations += res.iterations
    return system, res.z


def adapted_guess(system: System, z, ctx: Context, kappa=None):
    """The system on nodes adapted to the solution z on [-X, X], and z interpolated onto
    them (an admissible guess where one can be made: :func:`softlube.numerics.discretisation.adaptation.interpolate_solution`)."""
    X = half_width(z[-1], system.params.beta, ctx.x_hat)
    x_new = adaptation.adapted_nodes(
        system, z, ctx.kappa if kappa is None else kappa, X, ctx.settings
    )
    new = system.on(x_new)
    return new, adaptation.interpolate_solution(system, z, x_new, target=new)


def remesh(system: System, z, ctx: Context, stage, kappa=None, step_tol=None):
    """Adapt the mesh to the solution z, interpolate and re-solve at fixed params."""
    new, z_guess = adapted_guess(system, z, ctx, kappa)
    return solve_on(new, z_guess, ctx, stage, step_tol=step_tol)


def dr_ds(system: System, z, param: ContinuationParameter, r0):
    """dr/ds by a forward difference in s (step 1e-7 max(1, |s|))."""
    s = param.get(system.params)
    ds = 1e-7 * max(1.0, abs(s))
    r1 = system.at(param.at(system.params, s + ds)).residual(z, jacobian=False)[0]
    return (r1 - r0) / ds


def tangent(system: System, z, param: ContinuationParameter):
    """dz/ds from J dz/ds = -dr/ds."""
    r0, J = system.residual(z)
    try:
        return system.solve(J, -dr_ds(system, z, param, r0))
    except np.linalg.LinAlgError as exc:
        raise ConvergenceError(
            f"singular Jacobian for the tangent ({exc})",
            params=system.params.to_dict(),
            stage=f"continuation in {param.name}",
            status=Status.SINGULAR_JACOBIAN,
        ) from None
