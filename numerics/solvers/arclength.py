"""Pseudo-arclength continuation (Keller), used where natural-parameter steps stall.

The unknowns are (z, s) with the extra equation

    <t_z, z - z_pred>_w + t_s (s - s_pred) = 0,

solved by block elimination with two solves of the system's Jacobian per Newton step
(J a = -r, J b = -dr/ds). It passes turning points (folds) in s. The weighted inner
product uses the RMS of p (scaled by max|p|), c (scaled by max(1, |c|)), h* (scaled by h*)
and s. Every ``settings.arc_remesh_every``-th accepted step the mesh is re-adapted and the
point re-solved there with the arclength constraint (a fixed-s solve is singular at a fold).
Where the predictor would thin the film below half, the corrector starts from the film
continued geometrically instead (:func:`_positive_start`), so that a closing gap does not
refuse the step.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ..discretisation.hermite_simpson import System, unpack
from ..errors import ConvergenceError, NonUniqueSolutionError, Status
from .branch import Context, ContinuationParameter, adapted_guess, dr_ds, remesh, solve_on, tangent
from .non_unique import non_unique_evidence

__all__ = ["arclength_continuation"]

log = logging.getLogger(__name__)

_SINGULAR = (
    "; the fixed-parameter Jacobian is numerically singular along the branch: a "
    "continuum of steady states, see numerics/NOTES.md"
)


def _weights(z, n_p: int):
    p, _, H = unpack(z)
    n = p.size
    w = np.zeros(z.size)
    w[0:-1:2] = 1.0 / (min(n, n_p) * max(np.abs(p).max(), 1e-300) ** 2)
    w[1] = 1.0 / max(abs(H[0]), 1e-300) ** 2
    w[-1] = 1.0 / max(1.0, abs(z[-1])) ** 2
    return w


def _unit_tangent(system, z, param, w, orient):
    b = tangent(system, z, param)
    norm = math.sqrt(float(np.dot(w * b, b)) + 1.0)
    tz, ts = b / norm, 1.0 / norm
    if orient(tz, ts) < 0:
        tz, ts = -tz, -ts
    return tz, ts


def arclength_continuation(
    system: System,
    z,
    s_end: float,
    param: ContinuationParameter,
    ctx: Context,
    escape: float | None = None,
    origin: float | None = None,
):
    """Pseudo-arclength continuation from a converged (system, z) toward s = s_end.

    Returns (system, z) at s_end, or (with ``escape``) as soon as s has moved past the
    starting point by ``escape`` toward s_end with the branch heading there (|t_s| > 0.5),
    so that cheaper natural continuation can resume. Gives up (ConvergenceError) once the
    branch has gone back beyond ``origin`` (the start of the continuation leg;
    default: here), away from s_end, by more than ``settings.arc_runaway`` times the leg's
    length (at least 1 in s), after ``settings.arc_max_steps`` steps, or when no step converges."""
    st = ctx.settings
    name = param.name
    stage = f"arclength continuation in {name}"
    params = system.params
    s = param.get(params)
    direction = math.copysign(1.0, s_end - s)
    w = _weights(z, st.arc_p_nodes)
    tz, ts = _unit_tangent(system, z, param, w, lambda a, b: direction * b)
    dsig = st.arc_initial_step
    s_start = s
    s_origin = s if origin is None else origin
    accepted = 0
    for _ in range(st.arc_max_steps):
        ctx.check_budget(params, stage)
        z_p, s_p = z + dsig * tz, s + dsig * ts
        try:
            z1, s1, n_corr = _corrector(
                system, z_p, s_p, tz, ts, w, param, ctx, stage, z0=_positive_start(system, z, z_p)
            )
        except ConvergenceError as exc:
            ctx.last_residual = exc.residual
            dsig *= 0.5
            if dsig < st.arc_min_step:
                raise _lost(system, z, ts, param, ctx, stage) from None
            continue
        if (s1 - s_end) * (s - s_end) <= 0.0:  # crossed the target: land on it
            landed = _land(system, z, s, z1, s1, s_end, param, ctx, stage)
            if landed is not None:
                return landed
            dsig *= 0.5  # could not land from this step: take a shorter one
            if dsig < st.arc_min_step:
                raise ConvergenceError(
                    f"arclength continuation in {name} could not land on the target",
                    residual=ctx.last_residual,
                    iterations=ctx.iterations,
                    params=params.to_dict(),
                    stage=stage,
                    status=Status.ARCLENGTH_LANDING,
                )
            continue
        if (s_origin - s1) * direction > st.arc_runaway * max(abs(s_origin - s_end), 1.0):
            raise _runaway(s1, s_origin, params, param, ctx, stage)
        p1 = param.at(params, s1)
        if ts * direction < 0 or (s1 - s) * direction < 0:
            ctx.folds.append((name, param.value(s)))
            log.info("%s: turning point near %s = %.6g", stage, name, param.value(s))
        accepted += 1
        x_prev = system.mesh.x
        sys1 = system.at(p1)
        if accepted % st.arc_remesh_every == 0:
            sys1, z1, s1 = _remeshed(sys1, z1, s1, tz, ts, param, ctx, stage)
            p1 = sys1.params
        w = _weights(z1, st.arc_p_nodes)
        orient = _orientation(tz, ts, x_prev, w, sys1.mesh.x)

        system, z, s, params = sys1, z1, s1, p1
        ctx.record(param, s, "arclength", n_corr)
        log.debug("%s: step %.3g accepted, %d corrector iterations", stage, dsig, n_corr)
        tz, ts = _unit_tangent(system, z, param, w, orient)
        dsig = _next_step(dsig, n_corr, st)
        if escape is not None and (s - s_start) * direction > escape and ts * direction > 0.5:
            return system, z
    raise _out_of_steps(s_end, params, param, ctx, stage)


def _lost(system, z, ts, param, ctx, stage) -> ConvergenceError:
    """No step converges: a continuum of states where the tangent's parameter component
    is numerically singular (NonUniqueSolutionError with the evidence), else the branch is
    lost (Status.ARCLENGTH_LOST)."""
    st, name, params = ctx.settings, param.name, system.params
    why = _SINGULAR if abs(ts) < st.singular_tangent else ""
    if why:
        return NonUniqueSolutionError(
            f"arclength continuation in {name} failed: no step converges (tangent "
            f"{name}-component {abs(ts):.1e}{why}); no isolated steady state",
            evidence=non_unique_evidence(system, z),
            residual=ctx.last_residual,
            iterations=ctx.iterations,
            params=params.to_dict(),
            stage=stage,
        )
    return ConvergenceError(
        f"arclength continuation in {name} failed: no step "
        f"converges (tangent {name}-component {abs(ts):.1e}{why})",
        residual=ctx.last_residual,
        iterations=ctx.iterations,
        params=params.to_dict(),
        stage=stage,
        status=Status.ARCLENGTH_LOST,
    )


def _land(system, z, s, z1, s1, s_end, param, ctx, stage):
    """The step from (z, s) to (z1, s1) crossed s_end: solve at s_end from the secant's
    point there, then from the nearer and the farther end; (system, z) remeshed at s_end,
    or None when no guess converges."""
    theta = (s_end - s) / (s1 - s)
    send = system.at(param.at(system.params, s_end))
    for guess in (z + theta * (z1 - z), z1 if theta > 0.5 else z, z if theta > 0.5 else z1):
        if not send.admissible(guess):
            continue
        try:
            sys_end, zz = solve_on(send, guess, ctx, stage)
            ctx.record(param, s_end, "arclength", 0)
            return remesh(sys_end, zz, ctx, stage)
        except ConvergenceError:
            pass
    return None


def _runaway(s1, s_origin, params, param, ctx, stage) -> ConvergenceError:
    name = param.name
    return ConvergenceError(
        f"arclength continuation in {name} ran away from the target (reached "
        f"{name} = {param.value(s1):.4g}, beyond the leg's start "
        f"{name} = {param.value(s_origin):.4g})",
        residual=ctx.last_residual,
        iterations=ctx.iterations,
        params=params.to_dict(),
        stage=stage,
        status=Status.ARCLENGTH_RUNAWAY,
    )


def _out_of_steps(s_end, params, param, ctx, stage) -> ConvergenceError:
    name, st = param.name, ctx.settings
    folds = ", ".join(f"{v:.6g}" for _, v in ctx.folds[-3:]) or "none"
    return ConvergenceError(
        f"arclength continuation did not reach {name} = {param.value(s_end):.6g} within "
        f"{st.arc_max_steps} steps (last turning points passed near {name} = {folds})",
        residual=ctx.last_residual,
        iterations=ctx.iterations,
        params=params.to_dict(),
        stage=stage,
        status=Status.ARCLENGTH_STEPS,
    )


def _remeshed(system, z, s, tz, ts, param, ctx, stage):
    """The branch point remeshed (:func:`_remesh_on_branch`), or as it is where that fails
    for another reason than the node limit."""
    try:
        return _remesh_on_branch(system, z, s, tz, ts, param, ctx, stage)
    except ConvergenceError as exc:
        if exc.status is Status.NODE_LIMIT:
            raise
        return system, z, s  # keep the old mesh


def _orientation(old_tz, old_ts, old_x, w, x_new):
    """orient(a, b) = <t_new, t_old>_w with the old tangent's p part carried to the new
    nodes (the sign that keeps the branch's direction)."""

    def orient(a, b):
        tp_old = np.interp(x_new, old_x, old_tz[0:-1:2])
        dot = float(np.dot(w[0:-1:2] * a[0:-1:2], tp_old))
        return dot + w[-1] * a[-1] * old_tz[-1] + w[1] * a[1] * old_tz[1] + b * old_ts

    return orient


def _next_step(dsig: float, n_corr: int, st) -> float:
    """Grow the step after a quick corrector (<= arc_grow_iters), shrink it after a slow one."""
    if n_corr <= st.arc_grow_iters:
        return min(dsig * 1.6, st.arc_max_step)
    if n_corr > 2 * st.arc_grow_iters:
        return dsig * 0.7
    return dsig


def _remesh_on_branch(system, z, s, tz, ts, param, ctx, stage):
    """Adapt the mesh to the branch point (z, s) and re-solve there with the arclength
    constraint (the tangent carried to the new nodes), which stays regular at folds where
    a fixed-s solve is singular."""
    sys_new, z_new = adapted_guess(system, z, ctx)
    x_new = sys_new.mesh.x
    tz_new = np.empty_like(z_new)
    tz_new[0:-1:2] = np.interp(x_new, system.mesh.x, tz[0:-1:2])
    tz_new[1:-1:2] = tz[1]
    tz_new[-1] = tz[-1]
    z1, s1, _ = _corrector(
        sys_new, z_new, s, tz_new, ts, _weights(z_new, ctx.settings.arc_p_nodes), param, ctx, stage
    )
    return sys_new.at(param.at(sys_new.params, s1)), z1, s1


def _two_columns(a, b):
    """np.column_stack([a, b]) for two vectors, without its generality (a hot path)."""
    out = np.empty((a.size, 2))
    out[:, 0] = a
    out[:, 1] = b
    return out


def _positive_start(system, z, z_p):
    """The corrector's first iterate for the predictor z_p = z + dsig t_z: z_p, except
    where its film would be less than half of the film at z; there the film is continued
    geometrically, h = h_z exp((h_p - h_z)/h_z) (the same first-order change, never <= 0),
    at the predictor's c (film law h = p + g - c). The corrector's hyperplane stays
    through z_p. Near a closing gap the linear predictor makes h <= 0 at the front for all
    but tiny steps (lam = 1e-3, alpha = 0.1, beta = 1: 692 of 1644 correctors refused, the
    step halved each time); with this start 163 of 1089, 819 arclength steps instead of
    1236."""
    g = system.mesh.g
    film = system.model.film
    h0 = film(z[0:-1:2], g, z[-1])
    h1 = film(z_p[0:-1:2], g, z_p[-1])
    thin = h1 < 0.5 * h0
    if not thin.any():
        return z_p
    out = z_p.copy()
    h0t, h1t = h0[thin], h1[thin]
    out[0:-1:2][thin] += h0t * np.exp((h1t - h0t) / h0t) - h1t
    return out


def _corrector(system, z_p, s_p, tz, ts, w, param, ctx, stage, z0=None):
    """Newton on (z, s) with the arclength equation through the predictor (z_p, s_p),
    from z0 (default z_p). Returns (z, s, iterations)."""
    st = ctx.settings
    tol, max_iter = st.arc_corrector_tol, st.arc_corrector_iter
    params = system.params
    z, s = (z_p if z0 is None else z0).copy(), s_p
    ahead = None  # the evaluation the line search made at the next iterate
    for it in range(1, max_iter + 1):
        if ahead is None:
            sp = system.at(param.at(params, s))
            r, state = sp.trial(z)  # the residual and h > 0 in one evaluation
        else:
            sp, r, state = ahead
        if r is None:
            raise ConvergenceError(
                "h <= 0 in arclength corrector",
                params=sp.params.to_dict(),
                stage=stage,
                status=Status.INADMISSIBLE_GUESS,
            )
        J = sp.jacobian(state)
        rs = dr_ds(sp, z, param, r)
        g = float(np.dot(w * tz, z - z_p) + ts * (s - s_p))
        try:
            ab_sol = sp.solve(J, _two_columns(-r, -rs))
        except (np.linalg.LinAlgError, ValueError):
            raise ConvergenceError(
                "singular Jacobian in arclength corrector",
                params=sp.params.to_dict(),
                stage=stage,
                status=Status.SINGULAR_JACOBIAN,
            ) from None
        a, b = ab_sol[:, 0], ab_sol[:, 1]
        denom = float(np.dot(w * tz, b) + ts)
        if denom == 0.0 or not np.isfinite(denom):
            raise ConvergenceError(
                "degenerate arclength system",
                params=sp.params.to_dict(),
                stage=stage,
                status=Status.SINGULAR_JACOBIAN,
            )
        dsv = (-g - float(np.dot(w * tz, a))) / denom
        dz = a + dsv * b
        t = 1.0
        ahead = None
        while t > 1e-3:
            zt = z + t * dz
            st_t = system.at(param.at(params, s + t * dsv))
            with np.errstate(all="ignore"):
                r_t, state_t = st_t.trial(zt)
            if r_t is not None:
                ahead = (st_t, r_t, state_t)  # the next iteration starts here
                break
            t *= 0.5
        z, s = z + t * dz, s + t * dsv
        ctx.iterations += 1
        step = (
            max(
                np.abs(dz[0:-1:2]).max() / max(np.abs(z[0:-1:2]).max(), 1e-300),  # p parts
                abs(dsv) / max(1.0, abs(s)),
            )
            * t
        )
        if t == 1.0 and step < tol:
            return z, s, it
    raise ConvergenceError(
        "arclength corrector did not converge",
        residual=float(np.abs(r).max()),
        iterations=max_iter,
        params=params.to_dict(),
        stage=stage,
        status=Status.NEWTON_ITERATIONS,
    )
