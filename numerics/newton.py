"""Damped Newton iteration on the banded Hermite-Simpson system.

Each step solves J dz = -r by the bordered banded solve (O(n)), then cuts the step so that
the film stays positive (h > 0 at nodes and Hermite midpoints) and the residual
decreases (backtracking). Convergence is declared on the scaled Newton step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ConvergenceError
from .hermite_simpson import Mesh, min_film, residual_and_jacobian, solve_linear, unpack
from .params import Params

__all__ = ["NewtonResult", "newton"]


@dataclass(frozen=True)
class NewtonResult:
    z: np.ndarray
    iterations: int
    residual: float
    step: float


def _scaled_step(dz: np.ndarray, z: np.ndarray) -> float:
    dp, _, dH, _ = unpack(dz)
    p, _, H, _ = unpack(z)
    sp = max(np.abs(p).max(), 1e-300)
    return max(np.abs(dp).max() / sp, abs(dz[-1]) / max(1.0, abs(z[-1])),
               np.abs(dH).max() / max(abs(H[0]), 1e-300))


def newton(mesh: Mesh, z0: np.ndarray, params: Params, *, step_tol: float = 1e-11,
           max_iter: int = 40, stage: str = "newton") -> NewtonResult:
    """Solve r(z) = 0 from z0. Raises ConvergenceError with diagnostics on failure."""
    z = z0.copy()
    lam = params.lam
    if not min_film(mesh, z, lam) > 0.0:
        raise ConvergenceError("initial guess has h <= 0", params=params.to_dict(), stage=stage)
    r, J = residual_and_jacobian(mesh, z, params)
    rnorm = np.abs(r).max()
    step = np.inf
    for it in range(1, max_iter + 1):
        try:
            dz = solve_linear(J, -r)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConvergenceError(f"singular Jacobian ({exc})", residual=rnorm, iterations=it,
                                   params=params.to_dict(), stage=stage) from None
        if not np.all(np.isfinite(dz)):
            raise ConvergenceError("non-finite Newton step", residual=rnorm, iterations=it,
                                   params=params.to_dict(), stage=stage)
        t = 1.0
        full = _scaled_step(dz, z)
        if full < 1e3 * step_tol:  # at rounding level the residual need not decrease
            z = z + dz
            r, J = residual_and_jacobian(mesh, z, params)
            rnorm = np.abs(r).max()
            if full < step_tol or it == max_iter:
                return NewtonResult(z=z, iterations=it, residual=rnorm, step=full)
            continue
        while True:
            z_try = z + t * dz
            with np.errstate(all="ignore"):
                ok = min_film(mesh, z_try, lam) > 0.0
                if ok:
                    r_try = residual_and_jacobian(mesh, z_try, params, jacobian=False)[0]
                    rn_try = np.abs(r_try).max()
                    ok = np.isfinite(rn_try) and (rn_try <= (1.0 - 0.1 * t) * rnorm or rn_try < 1e-14)
            if ok:
                break
            t *= 0.5
            if t < 1e-6:
                raise ConvergenceError("line search failed (step cut below 1e-6)", residual=rnorm,
                                       iterations=it, params=params.to_dict(), stage=stage)
        step = t * _scaled_step(dz, z)
        z = z_try
        r, J = residual_and_jacobian(mesh, z, params)
        rnorm = np.abs(r).max()
        if t == 1.0 and step < step_tol:
            return NewtonResult(z=z, iterations=it, residual=rnorm, step=step)
    raise ConvergenceError(f"no convergence in {max_iter} Newton iterations (last step {step:.2e})",
                           residual=rnorm, iterations=max_iter, params=params.to_dict(), stage=stage)
