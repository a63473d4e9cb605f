"""Continuation of the discrete solution branch in log(lam) or beta.

Two steppers share one context (Newton iteration count, mesh accuracy kappa, domain size):

* natural-parameter continuation: step s (s = log lam or beta), predict with the tangent
  dz/ds = -J^-1 dr/ds, correct by Newton at fixed s, remesh; adaptive steps.
* pseudo-arclength continuation (Keller), used when the natural one stalls: the unknowns
  are (z, s) with the extra equation  <t_z, z - z_pred>_w + t_s (s - s_pred) = 0, solved by
  block elimination with two banded solves per Newton step (J a = -r, J b = -dr/ds).
  It passes turning points (folds) in s; if the branch turns back and never reaches the
  target, a ConvergenceError reports the fold.

The weighted inner product uses the RMS of p (scaled by max|p|), c (scaled by max(1,|c|)),
h* (scaled by h*) and s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from . import mesh as meshing
from .errors import ConvergenceError
from .hermite_simpson import make_mesh, min_film, residual_and_jacobian, solve_linear, unpack
from .newton import newton
from .params import Params

ARC_P_NODES = 50  # p enters the arclength norm as an RMS over this many nodes
ARC_MAX_STEP = 50.0  # largest pseudo-arclength step (weighted norm)
ARC_REMESH_EVERY = 3  # remesh after every k-th accepted arclength step
ARC_CORRECTOR_TOL = 1e-9  # the final solve at the target is the accurate one
ARC_ESCAPE = 0.05  # leave arclength once this far past the stall (in s)
ARC_RUNAWAY = 4.0  # give up once |s - target| exceeds this times the leg's length (+1)
ARC_GROW_ITERS = 6  # grow the step after correctors this short, shrink after twice this

_SINGULAR = ("; the fixed-parameter Jacobian is numerically singular along the branch: a "
             "continuum of steady states, see numerics/NOTES.md")

__all__ = [
    "Context",
    "arclength_continuation",
    "half_width",
    "natural_continuation",
    "remesh",
    "solve_on",
]


@dataclass
class Context:
    """Mutable bookkeeping of one solve (not a result): iterations, accuracy, domain."""

    kappa: float
    x_hat: float
    iterations: int = 0
    folds: list = field(default_factory=list)
    max_iterations: int = 60000  # Newton iterations per solve before giving up
    path_step_tol: float = 1e-6  # Newton step tolerance on the way (the target is re-solved)
    last_residual: float = float("nan")  # residual of the latest failed attempt

    def check_budget(self, params: Params, stage: str):
        if self.iterations > self.max_iterations:
            raise ConvergenceError(
                f"iteration budget exhausted ({self.iterations} > {self.max_iterations} Newton "
                "iterations)", residual=self.last_residual, iterations=self.iterations,
                params=params.to_dict(), stage=stage)


def half_width(c: float, beta: float, x_hat: float) -> float:
    """Truncation X = x_hat sqrt(max(1, |c| + |beta|/2)): the contact scale times x_hat."""
    return x_hat * math.sqrt(max(1.0, abs(c) + 0.5 * abs(beta)))


def solve_on(x, z_guess, params, ctx: Context, stage, max_iter=25, step_tol=None):
    m = make_mesh(x, params)
    step_tol = ctx.path_step_tol if step_tol is None else step_tol
    res = newton(m, z_guess, params, max_iter=max_iter, stage=stage, step_tol=step_tol)
    ctx.iterations += res.iterations
    return m, res.z


def _adapted_guess(m, z, params, ctx: Context, kappa=None):
    """Nodes adapted to the solution z on [-X, X] and z interpolated onto them."""
    X = half_width(z[-1], params.beta, ctx.x_hat)
    x_new = meshing.adapted_nodes(m, z, params, ctx.kappa if kappa is None else kappa, X)
    return x_new, meshing.interpolate_solution(m, z, params, x_new)


def remesh(m, z, params, ctx: Context, stage, kappa=None, step_tol=None):
    """Adapt the mesh to the solution z, interpolate and re-solve at fixed params."""
    x_new, z_guess = _adapted_guess(m, z, params, ctx, kappa)
    return solve_on(x_new, z_guess, params, ctx, stage, step_tol=step_tol)


def _with_s(params: Params, which: str, s: float) -> Params:
    try:
        return replace(params, lam=math.exp(s)) if which == "loglam" else replace(params, beta=s)
    except (ValueError, OverflowError):  # a runaway step (lam under/overflow): not user input
        raise ConvergenceError(f"continuation step left the valid range ({which} = {s:g})",
                               params=params.to_dict(), stage=f"continuation in {which}") from None


def _s_of(params: Params, which: str) -> float:
    return math.log(params.lam) if which == "loglam" else params.beta


def _dr_ds(m, z, params, which, r0):
    s = _s_of(params, which)
    ds = 1e-7 * max(1.0, abs(s))
    pp = _with_s(params, which, s + ds)
    r1 = residual_and_jacobian(make_mesh(m.x, pp), z, pp, jacobian=False)[0]
    return (r1 - r0) / ds


def tangent(m, z, params: Params, which: str):
    """dz/ds from J dz/ds = -dr/ds."""
    r0, J = residual_and_jacobian(m, z, params)
    try:
        return solve_linear(J, -_dr_ds(m, z, params, which, r0))
    except np.linalg.LinAlgError as exc:
        raise ConvergenceError(f"singular Jacobian for the tangent ({exc})", params=params.to_dict(),
                               stage=f"continuation in {which}") from None


def natural_continuation(m, z, params: Params, target: float, which: str, ctx: Context):
    """Follow the branch to s = target by natural-parameter steps; on a stall switch to
    pseudo-arclength continuation from the last converged point."""
    s = s0 = _s_of(params, which)
    s_end = math.log(target) if which == "loglam" else target
    ds = s_end - s
    if which == "loglam":
        ds = math.copysign(min(abs(ds), math.log(4.0)), ds)
    failures = 0
    stage = f"continuation in {'lam' if which == 'loglam' else 'beta'}"
    while s != s_end:
        ctx.check_budget(params, stage)
        ds = math.copysign(min(abs(ds), abs(s_end - s)), s_end - s)
        s_new = s_end if abs(s_end - (s + ds)) < 1e-13 * max(1.0, abs(s_end)) else s + ds
        pnew = _with_s(params, which, s_new)
        try:
            z_pred = z + (s_new - s) * tangent(m, z, params, which)
            mnew = make_mesh(m.x, pnew)
            if not min_film(mnew, z_pred, pnew.lam) > 0.0:
                z_pred = z
            res = newton(mnew, z_pred, pnew, max_iter=12, stage=stage, step_tol=ctx.path_step_tol)
            ctx.iterations += res.iterations
            m, z = remesh(mnew, res.z, pnew, ctx, stage)
        except ConvergenceError as exc:
            ctx.last_residual = exc.residual
            ctx.iterations += exc.iterations  # failed attempts count against the budget
            failures += 1
            ds *= 0.4
            if failures >= 3 and abs(ds) < 0.05 * max(1.0, abs(s_end - s)):
                # stalled (turning point or a sharp transition): walk past it by arclength
                m, z, params = arclength_continuation(m, z, params, s_end, which, ctx, origin=s0,
                                                      escape=ARC_ESCAPE)
                s = _s_of(params, which)
                failures = 0
                ds = 0.05 * math.copysign(1.0, s_end - s)
            continue
        s, params = s_new, pnew
        if res.iterations <= 5:
            ds *= 2.0
    return m, z, params


def _weights(z):
    p, _, H, _ = unpack(z)
    n = p.size
    w = np.zeros(z.size)
    w[0:-1:2] = 1.0 / (min(n, ARC_P_NODES) * max(np.abs(p).max(), 1e-300) ** 2)
    w[1] = 1.0 / max(abs(H[0]), 1e-300) ** 2
    w[-1] = 1.0 / max(1.0, abs(z[-1])) ** 2
    return w


def _unit_tangent(m, z, params, which, w, orient):
    b = tangent(m, z, params, which)
    norm = math.sqrt(float(np.dot(w * b, b)) + 1.0)
    tz, ts = b / norm, 1.0 / norm
    if orient(tz, ts) < 0:
        tz, ts = -tz, -ts
    return tz, ts


def arclength_continuation(m, z, params: Params, s_end: float, which: str, ctx: Context,
                           max_steps: int = 4000, escape: float | None = None,
                           origin: float | None = None):
    """Pseudo-arclength continuation from a converged (m, z, params) toward s = s_end.

    Returns at s_end, or (with ``escape``) as soon as s has moved past the starting
    point by ``escape`` toward s_end with the branch heading there (|t_s| > 0.5), so that
    cheaper natural continuation can resume. Gives up (ConvergenceError) once the branch
    is more than ARC_RUNAWAY times the length of the leg from ``origin`` (the start of the
    continuation leg; default: here), plus one, away from s_end."""
    name = "lam" if which == "loglam" else "beta"
    stage = f"arclength continuation in {name}"
    s = _s_of(params, which)
    direction = math.copysign(1.0, s_end - s)
    w = _weights(z)
    tz, ts = _unit_tangent(m, z, params, which, w, lambda a, b: direction * b)
    dsig = 0.05
    s_start = s
    s_origin = s if origin is None else origin
    accepted = 0
    for _ in range(max_steps):
        ctx.check_budget(params, stage)
        z_p, s_p = z + dsig * tz, s + dsig * ts
        try:
            z1, s1, n_corr = _corrector(m, z_p, s_p, tz, ts, w, params, which, ctx, stage)
        except ConvergenceError as exc:
            ctx.last_residual = exc.residual
            dsig *= 0.5
            if dsig < 1e-6:
                why = _SINGULAR if abs(ts) < 1e-10 else ""
                raise ConvergenceError(f"arclength continuation in {name} failed: no step "
                                       f"converges (tangent {which}-component {abs(ts):.1e}{why})",
                                       residual=ctx.last_residual, iterations=ctx.iterations,
                                       params=params.to_dict(), stage=stage) from None
            continue
        if (s1 - s_end) * (s - s_end) <= 0.0:  # crossed the target: land on it
            theta = (s_end - s) / (s1 - s)
            pend = _with_s(params, which, s_end)
            mend = make_mesh(m.x, pend)
            for guess in (z + theta * (z1 - z), z1 if theta > 0.5 else z, z if theta > 0.5 else z1):
                if not min_film(mend, guess, pend.lam) > 0.0:
                    continue
                try:
                    mm, zz = solve_on(m.x, guess, pend, ctx, stage)
                    return (*remesh(mm, zz, pend, ctx, stage), pend)
                except ConvergenceError:
                    pass
            dsig *= 0.5  # could not land from this step: take a shorter one
            if dsig < 1e-6:
                raise ConvergenceError(f"arclength continuation in {name} could not land on the "
                                       "target", residual=ctx.last_residual, iterations=ctx.iterations, params=params.to_dict(),
                                       stage=stage)
            continue
        if abs(s1 - s_end) > ARC_RUNAWAY * abs(s_origin - s_end) + 1.0:
            raise ConvergenceError(f"arclength continuation in {name} ran away from the target "
                                   f"(reached {name} = {math.exp(s1) if which == 'loglam' else s1:.4g})",
                                   residual=ctx.last_residual, iterations=ctx.iterations,
                                   params=params.to_dict(), stage=stage)
        p1 = _with_s(params, which, s1)
        if ts * direction < 0 or (s1 - s) * direction < 0:
            ctx.folds.append((name, math.exp(s) if which == "loglam" else s))
        accepted += 1
        x_prev = m.x
        if accepted % ARC_REMESH_EVERY == 0:
            try:
                m, z1, s1 = _remesh_on_branch(make_mesh(m.x, p1), z1, s1, tz, ts, p1, which, ctx,
                                              stage)
                p1 = _with_s(params, which, s1)
            except ConvergenceError:
                pass  # keep the old mesh
        old_tz, old_ts, old_x = tz, ts, x_prev
        w = _weights(z1)

        def orient(a, b, old=(old_tz, old_ts, old_x), w=w, x_new=m.x):
            # <t_new, t_old>_w with the old tangent's p part carried to the new nodes
            tz_old, ts_old, x_old = old
            tp_old = np.interp(x_new, x_old, tz_old[0:-1:2])
            dot = float(np.dot(w[0:-1:2] * a[0:-1:2], tp_old))
            return dot + w[-1] * a[-1] * tz_old[-1] + w[1] * a[1] * tz_old[1] + b * ts_old

        z, s, params = z1, s1, p1
        tz, ts = _unit_tangent(m, z, params, which, w, orient)
        if n_corr <= ARC_GROW_ITERS:
            dsig = min(dsig * 1.6, ARC_MAX_STEP)
        elif n_corr > 2 * ARC_GROW_ITERS:
            dsig *= 0.7
        if escape is not None and (s - s_start) * direction > escape and ts * direction > 0.5:
            return m, z, params
    folds = ", ".join(f"{v:.6g}" for _, v in ctx.folds[-3:]) or "none"
    raise ConvergenceError(
        f"arclength continuation did not reach {name} = "
        f"{math.exp(s_end) if which == 'loglam' else s_end:.6g} within {max_steps} steps "
        f"(last turning points passed near {name} = {folds})",
        residual=ctx.last_residual, iterations=ctx.iterations, params=params.to_dict(), stage=stage)


def _remesh_on_branch(m, z, s, tz, ts, params, which, ctx, stage):
    """Adapt the mesh to the branch point (z, s) and re-solve there with the arclength
    constraint (the tangent carried to the new nodes), which stays regular at folds where
    a fixed-s solve is singular."""
    x_new, z_new = _adapted_guess(m, z, params, ctx)
    tz_new = np.empty_like(z_new)
    tz_new[0:-1:2] = np.interp(x_new, m.x, tz[0:-1:2])
    tz_new[1:-1:2] = tz[1]
    tz_new[-1] = tz[-1]
    m_new = make_mesh(x_new, params)
    z1, s1, _ = _corrector(m_new, z_new, s, tz_new, ts, _weights(z_new), params, which, ctx,
                           stage)
    return m_new, z1, s1


def _corrector(m, z_p, s_p, tz, ts, w, params, which, ctx, stage, max_iter=15, tol=None):
    tol = ARC_CORRECTOR_TOL if tol is None else tol
    z, s = z_p.copy(), s_p
    for it in range(1, max_iter + 1):
        pp = _with_s(params, which, s)
        mm = make_mesh(m.x, pp)
        if not min_film(mm, z, pp.lam) > 0.0:
            raise ConvergenceError("h <= 0 in arclength corrector", params=pp.to_dict(), stage=stage)
        r, J = residual_and_jacobian(mm, z, pp)
        rs = _dr_ds(mm, z, pp, which, r)
        g = float(np.dot(w * tz, z - z_p) + ts * (s - s_p))
        try:
            ab_sol = solve_linear(J, np.column_stack([-r, -rs]))
        except (np.linalg.LinAlgError, ValueError):
            raise ConvergenceError("singular Jacobian in arclength corrector", params=pp.to_dict(),
                                   stage=stage) from None
        a, b = ab_sol[:, 0], ab_sol[:, 1]
        denom = float(np.dot(w * tz, b) + ts)
        if denom == 0.0 or not np.isfinite(denom):
            raise ConvergenceError("degenerate arclength system", params=pp.to_dict(), stage=stage)
        dsv = (-g - float(np.dot(w * tz, a))) / denom
        dz = a + dsv * b
        t = 1.0
        while t > 1e-3:
            zt = z + t * dz
            if min_film(make_mesh(m.x, _with_s(params, which, s + t * dsv)), zt, math.exp(s + t * dsv) if which == "loglam" else pp.lam) > 0.0:
                break
            t *= 0.5
        z, s = z + t * dz, s + t * dsv
        ctx.iterations += 1
        step = max(np.abs(unpack(dz)[0]).max() / max(np.abs(unpack(z)[0]).max(), 1e-300),
                   abs(dsv) / max(1.0, abs(s))) * t
        if t == 1.0 and step < tol:
            return z, s, it
    raise ConvergenceError("arclength corrector did not converge", residual=float(np.abs(r).max()),
                           iterations=max_iter, params=params.to_dict(), stage=stage)
