"""Natural-parameter continuation of the discrete solution branch (in log lam or beta).

Step s, predict with the tangent dz/ds = -J^-1 dr/ds, correct by Newton at fixed s,
remesh; the step doubles after quick correctors and shrinks after failures. On a stall
(turning point, sharp transition) it hands over to pseudo-arclength continuation
(:mod:`softlube.numerics.solvers.arclength`), which passes the turning point and hands back. The stepper receives a
system and a :class:`~softlube.numerics.solvers.branch.ContinuationParameter`; it knows no equations.
"""

from __future__ import annotations

import logging
import math

from ..discretisation.hermite_simpson import System
from ..errors import ConvergenceError, Status
from .arclength import arclength_continuation
from .branch import Context, ContinuationParameter, remesh, tangent
from .newton import newton

__all__ = ["natural_continuation"]

log = logging.getLogger(__name__)


def natural_continuation(
    system: System, z, target: float, param: ContinuationParameter, ctx: Context
):
    """Follow the branch from (system, z) to param = target (lam or beta) by natural steps;
    on a stall switch to pseudo-arclength continuation from the last converged point.
    Returns (system, z) at the target."""
    st = ctx.settings
    params = system.params
    s = s0 = param.get(params)
    s_end = param.to_s(target)
    ds = s_end - s
    ds = math.copysign(min(abs(ds), param.max_step(st)), ds)
    failures = 0
    stage = f"continuation in {param.name}"
    log.info("%s: from %s = %.6g to %.6g", stage, param.name, param.value(s), target)
    while s != s_end:
        ctx.check_budget(params, stage)
        ds = math.copysign(min(abs(ds), abs(s_end - s)), s_end - s)
        s_new = s_end if abs(s_end - (s + ds)) < 1e-13 * max(1.0, abs(s_end)) else s + ds
        pnew = param.at(params, s_new)
        try:
            z_pred = z + (s_new - s) * tangent(system, z, param)
            snew = system.at(pnew)
            if not snew.admissible(z_pred):
                z_pred = z
            res = newton(
                snew,
                z_pred,
                max_iter=st.natural_newton_iter,
                stage=stage,
                step_tol=st.path_step_tol,
                settings=st,
            )
            ctx.iterations += res.iterations
            system, z = remesh(snew, res.z, ctx, stage)
        except ConvergenceError as exc:
            if exc.status is Status.NODE_LIMIT:  # a smaller step needs as many nodes: give up
                raise
            ctx.last_residual = exc.residual
            ctx.iterations += exc.iterations  # failed attempts count against the budget
            failures += 1
            ds *= st.natural_cut
            if failures >= st.natural_stall_failures and abs(ds) < 0.05 * max(1.0, abs(s_end - s)):
                # stalled (turning point or a sharp transition): walk past it by arclength
                log.info(
                    "%s: natural steps stall at %s = %.6g; switching to arclength",
                    stage,
                    param.name,
                    param.value(s),
                )
                system, z = arclength_continuation(
                    system, z, s_end, param, ctx, origin=s0, escape=st.arc_escape
                )
                params = system.params
                s = param.get(params)
                failures = 0
                ds = 0.05 * math.copysign(1.0, s_end - s)
            continue
        s, params = s_new, pnew
        ctx.record(param, s, "natural", res.iterations)
        if res.iterations <= st.natural_grow_iters:
            ds *= 2.0
    return system, z
