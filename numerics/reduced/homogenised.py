"""The homogenised (two-scale, alpha -> 0) model solved: ``model="homogenised"``.

The equations are the model record
:data:`~softlube.numerics.models.homogenised.HOMOGENISED` (the period-averaged Reynolds
equation for the mean pressure pbar and the mean gap b = pbar + x^2 - c); they are solved by
the shared Hermite-Simpson :class:`~softlube.numerics.discretisation.hermite_simpson.System`
and :func:`~softlube.numerics.solvers.newton.newton`, on one mesh:

1. start from the smooth full solution at the same lam (beta = 0, where the homogenised
   model is the full one), on that solution's mesh: the averaged equation has no pattern
   left, so a mesh for the smooth film resolves it;
2. continue in beta from 0 to the target on that mesh (each point's solution is the next
   one's guess; the step grows by GROW after a success and is cut by CUT after a failure,
   down to MIN_STEP of the target); the intermediate points converge to STEP_TOL_PATH, the
   target to STEP_TOL;
3. solve the target again on the every-other-node mesh (Richardson).

``error_estimate`` = the model error E (:func:`~softlube.numerics.models.homogenised.model_error`)
+ the discretisation error |Q_n - Q_n/2|/15 over (c, h*, mu). The model is valid only while
the mean gap stays above the pattern amplitude (b > |beta|/2: no crest touches); otherwise
the continuation stalls and :class:`ConvergenceError` says so. The bound is checked against
the full model in tests/test_reduced_models.py.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..discretisation.forces import forces, friction
from ..discretisation.hermite_simpson import System, pack, unpack
from ..errors import ConvergenceError, Status
from ..models.homogenised import HOMOGENISED, model_error
from ..params import Params
from ..relative_error import max_relative_error
from ..solution import Solution
from ..solvers.full_hooks import solve_newton
from ..solvers.newton import newton

__all__ = ["solve_homogenised"]

# -- the homogenised solve's tuning values ---------------------------------------------------
SMOOTH_TOL = (1e-10, 1e-6)  # the smooth start's tol: tol clipped to this range
NEWTON_MAX_ITER = 30  # iterations of one Newton solve
STEP_TOL_PATH, STEP_TOL = 1e-6, 1e-12  # scaled Newton step at convergence: path, target
GROW, CUT, MIN_STEP = 1.5, 0.5, 1e-4  # continuation step: growth, cut, smallest (x target)


def _newton(system: System, z, step_tol: float):
    return newton(
        system, z, step_tol=step_tol, max_iter=NEWTON_MAX_ITER, stage="homogenised newton"
    )


def _continue_in_beta(mesh, z, params: Params):
    """(z, iterations) at params from z at beta = 0 on ``mesh`` (module docstring, step 2)."""
    target = abs(params.beta)
    sign = math.copysign(1.0, params.beta)
    iterations = 0
    b, db = 0.0, target
    while b < target:
        b_new = min(target, b + db)
        at = (
            params
            if b_new == target
            else Params(params.lam, params.alpha, sign * b_new, params.phase)
        )
        try:
            res = _newton(
                System(mesh, at, HOMOGENISED), z, STEP_TOL if at is params else STEP_TOL_PATH
            )
        except ConvergenceError:
            db *= CUT
            if db < MIN_STEP * target:
                raise ConvergenceError(
                    f"homogenised model: continuation in |beta| stalled at {b:.4g} of "
                    f"{target:.4g} (the mean gap reaches the pattern amplitude: crests touch, "
                    "the two-scale averages do not exist)",
                    iterations=iterations,
                    params=Params(params.lam, params.alpha, sign * b, params.phase).to_dict(),
                    stage="homogenised continuation",
                    status=Status.CONTINUATION_STALL,
                ) from None
            continue
        z, b, iterations = res.z, b_new, iterations + res.iterations
        db *= GROW
    if target == 0.0:
        res = _newton(System(mesh, params, HOMOGENISED), z, STEP_TOL)
        z, iterations = res.z, iterations + res.iterations
    return z, iterations


def _scalars(system: System, z) -> np.ndarray:
    """(c, h*, mu): what the Richardson estimate compares."""
    return np.array([z[-1], z[1], friction(system.mesh, z, system.params, system.model)])


def solve_homogenised(params: Params, tol: float = 1e-8) -> Solution:
    """Solve the homogenised model (module docstring). ``error_estimate`` = model error E +
    discretisation (Richardson, |Q_n - Q_n/2|/15)."""
    t0 = time.perf_counter()
    lo, hi = SMOOTH_TOL
    smooth = solve_newton(Params(params.lam, params.alpha, 0.0), tol=max(min(tol, hi), lo))
    system = System.build(smooth.x, params, HOMOGENISED)
    z, iterations = _continue_in_beta(system.mesh, pack(smooth.p, smooth.c, smooth.h_star), params)
    iterations += smooth.iterations
    p, c, H = unpack(z)
    coarse = System.build(smooth.x[::2], params, HOMOGENISED)
    res = _newton(coarse, pack(p[::2], c[0], H[::2]), STEP_TOL)
    iterations += res.iterations
    discretisation = max_relative_error(_scalars(system, z), _scalars(coarse, res.z)) / 15.0
    estimate = model_error(smooth.x, p, c[0], H[0], params) + discretisation
    f = forces(system.mesh, z, params, HOMOGENISED)
    # p is the mean pressure pbar and h the mean gap b; the shear part is the averaged shear
    # on the cylinder, the pressure part the rest of the drag (the momentum balance); no
    # cumulative arrays (the fluctuations are not resolved)
    return Solution(
        params=params,
        model=HOMOGENISED.name,
        method="newton",
        x=smooth.x.copy(),
        p=p.copy(),
        h=HOMOGENISED.film(p, system.mesh.g, c[0]),
        c=float(c[0]),
        h_star=float(H[0]),
        mu=f.mu,
        drag=f.drag,
        drag_shear=f.drag_shear,
        drag_pressure=f.drag - f.drag_shear,
        load=f.lift,
        error_estimate=float(estimate),
        nodes=int(smooth.x.size),
        iterations=int(iterations),
        wall_s=time.perf_counter() - t0,
    )
