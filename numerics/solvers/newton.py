"""Damped Newton iteration on a discrete system.

Each step solves J dz = -r with the system's own linear solve (for the Hermite-Simpson
system the O(n) bordered tridiagonal solve), then cuts the step so that the state stays
admissible (h > 0 at nodes and Hermite midpoints) and the residual decreases
(backtracking: |r(z + t dz)| <= (1 - sigma t) |r(z)|). Convergence is declared on the
system's scaled step size.

The system is any object with ``residual(z, jacobian=True) -> (r, J)``,
``admissible(z) -> bool``, ``solve(J, rhs)``, ``step_size(dz, z) -> float`` and ``params``
(see :class:`~softlube.numerics.discretisation.hermite_simpson.System`): Newton knows no physics. A system may also offer
``trial(z) -> (r, state)`` ((None, None) where z is not admissible) and
``jacobian(state) -> J``: then the admissibility check, the trial residual of the line search
and the Jacobian at the accepted point share one evaluation (the same iterates as without).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from ..errors import ConvergenceError, Status
from ..settings import DEFAULT_SETTINGS, SolverSettings

__all__ = ["NewtonResult", "newton"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class NewtonResult:
    """The converged state z, the iterations taken, the final residual max-norm and the
    last scaled step."""

    z: np.ndarray
    iterations: int
    residual: float
    step: float


def newton(
    system,
    z0: np.ndarray,
    *,
    step_tol: float | None = None,
    max_iter: int | None = None,
    stage: str = "newton",
    settings: SolverSettings = DEFAULT_SETTINGS,
    residual_floor: float | None = None,
) -> NewtonResult:
    """Solve r(z) = 0 from z0. Raises ConvergenceError with diagnostics on failure.

    ``step_tol`` and ``max_iter`` default to ``settings.newton_step_tol`` and
    ``settings.newton_max_iter``. ``residual_floor``: a residual max-norm at or below which
    the iterate counts as converged whatever its step (a badly conditioned system's steps
    can stay above step_tol at rounding level); None: the step decides alone."""
    step_tol = settings.newton_step_tol if step_tol is None else step_tol
    max_iter = settings.newton_max_iter if max_iter is None else max_iter
    params = system.params
    z = z0.copy()
    if hasattr(system, "trial"):
        trial, jacobian = system.trial, system.jacobian
    else:
        trial, jacobian = _Trial(system), _jacobian
    r, state = trial(z)
    if r is None:
        raise ConvergenceError(
            "initial guess has h <= 0",
            params=params.to_dict(),
            stage=stage,
            status=Status.INADMISSIBLE_GUESS,
        )
    J = jacobian(state)
    rnorm = np.abs(r).max()
    step = np.inf
    for it in range(1, max_iter + 1):
        dz = _newton_step(system, J, r, rnorm, it, stage)
        t = 1.0
        full = _step(system, dz, z, rnorm, residual_floor)
        log.debug("%s: iteration %d, residual %.3e, step %.3e", stage, it, rnorm, full)
        if full < 1e3 * step_tol:  # at rounding level the residual need not decrease
            z = z + dz
            r, J = system.residual(z)
            rnorm = np.abs(r).max()
            if full < step_tol or it == max_iter:
                return NewtonResult(z=z, iterations=it, residual=rnorm, step=full)
            continue
        accepted = _line_search(trial, z, dz, rnorm, settings)
        if accepted is None:
            raise _failure(system, rnorm, it, stage, settings.line_search_min)
        t, z_try, r_try, state, rn_try = accepted
        step = t * _step(system, dz, z, rn_try, residual_floor)
        z = z_try
        r, J, rnorm = r_try, jacobian(state), rn_try
        if t == 1.0 and step < step_tol:
            return NewtonResult(z=z, iterations=it, residual=rnorm, step=step)
    raise ConvergenceError(
        f"no convergence in {max_iter} Newton iterations (last step {step:.2e})",
        residual=rnorm,
        iterations=max_iter,
        params=params.to_dict(),
        stage=stage,
        status=Status.NEWTON_ITERATIONS,
    )


def _newton_step(system, J, r, rnorm: float, it: int, stage: str) -> np.ndarray:
    """dz from J dz = -r by the system's linear solve; ConvergenceError if J is singular or
    the step is not finite."""
    params = system.params
    try:
        dz = system.solve(J, -r)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ConvergenceError(
            f"singular Jacobian ({exc})",
            residual=rnorm,
            iterations=it,
            params=params.to_dict(),
            stage=stage,
            status=Status.SINGULAR_JACOBIAN,
        ) from None
    if not np.all(np.isfinite(dz)):
        raise ConvergenceError(
            "non-finite Newton step",
            residual=rnorm,
            iterations=it,
            params=params.to_dict(),
            stage=stage,
            status=Status.NON_FINITE_STEP,
        )
    return dz


def _line_search(trial, z, dz, rnorm: float, settings: SolverSettings):
    """Backtracking from the full step: t halved until the trial point is admissible and
    |r(z + t dz)| <= (1 - sigma t)|r(z)| (or below the rounding floor). Returns (t, z_try,
    r_try, state, |r_try|), or None once t < line_search_min."""
    sigma, t_min = settings.line_search_decrease, settings.line_search_min
    t = 1.0
    while True:
        z_try = z + t * dz
        with np.errstate(all="ignore"):
            r_try, state = trial(z_try)
            ok = r_try is not None
            if ok:
                rn_try = np.abs(r_try).max()
                ok = np.isfinite(rn_try) and (
                    rn_try <= (1.0 - sigma * t) * rnorm or rn_try < settings.line_search_floor
                )
        if ok:
            return t, z_try, r_try, state, rn_try
        t *= 0.5
        if t < t_min:
            return None


def _failure(system, rnorm: float, it: int, stage: str, t_min: float) -> ConvergenceError:
    """The line search's failure, with the diagnostics at iteration ``it``."""
    return ConvergenceError(
        f"line search failed (step cut below {t_min:g})",
        residual=rnorm,
        iterations=it,
        params=system.params.to_dict(),
        stage=stage,
        status=Status.LINE_SEARCH,
    )


def _step(system, dz, z, rnorm: float, residual_floor: float | None) -> float:
    """The system's scaled step, 0 once the residual (at the iterate the step is judged
    from) is at the floor."""
    if residual_floor is not None and rnorm <= residual_floor:
        return 0.0
    return system.step_size(dz, z)


class _Trial:
    """trial(z) for a system without one, as Newton evaluated it before: admissible(z),
    then the residual alone; the Jacobian is evaluated at the accepted point."""

    def __init__(self, system):
        self.system = system

    def __call__(self, z):
        if not self.system.admissible(z):
            return None, None
        return self.system.residual(z, jacobian=False)[0], (self.system, z)


def _jacobian(state):
    system, z = state
    return system.residual(z)[1]
