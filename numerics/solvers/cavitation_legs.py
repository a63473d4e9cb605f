"""The cavitation model's continuation legs in beta and log lam (the strategy's path hook):
natural steps with a secant predictor and the step rule of :func:`step_growth`, a front
switch at a stalled beta step, and (``settings.cavitation.arclength_beta``) pseudo-arclength
in beta.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from ..discretisation.cavitation_fronts import flank_ratio, reformation_weights
from ..discretisation.cavitation_meshes import interpolate
from ..discretisation.cavitation_rows import min_film, pack, unpack
from ..discretisation.mesh import make_mesh
from ..errors import ConvergenceError, Status
from ..models.far_field import pressure_tail
from ..params import Params
from ..path import PathStep
from .cavitation_arclength import ArcPoint, arclength_beta, resolve_at_c, tangent
from .cavitation_context import BudgetSpent, CavitationContext

__all__ = ["continue_leg", "p_cav_leg", "projected_to_p_cav", "step_growth"]

log = logging.getLogger(__name__)


def step_growth(iterations: int, after_failure: bool) -> float:
    """Step factor after an accepted continuation step that took this many Newton
    iterations (its first solve, before the remesh; the limit is 25): keep the step when
    the attempt before it failed or it took 16-20 iterations, halve it after a step near
    the limit (> 20), double it otherwise. Measured (one run each, loads 3-6):

    - doubling after every success (the previous rule): lam = 0.5, alpha = 0.1, beta = 1
      failed 20 times (25 iterations each, ~60% of the leg's 140 s), each right after a
      success that had followed a failure or needed 15-25 iterations;
    - doubling only at <= 10 iterations: the smooth cylinder lam = 0.5 took 5x longer
      (every step there takes 13-15 iterations at any step size, the rupture node moving);
    - doubling at <= 20: lam = 5, beta = 1 failed 5 times against 2 (<= 10)."""
    if after_failure or 15 < iterations <= 20:
        return 1.0
    return 0.5 if iterations > 20 else 2.0


def _film_kept(m, mnew, z):
    """z with the film h = p + g - c of its full nodes kept on the surface of mnew (p takes
    the surface's change, as the coating does in a contact); cavitated nodes keep p. The
    beta leg's guess where z itself would close the film on the new surface: at lam = 1e-3
    (h* ~ 0.009) a step of 0.03 in beta moves g by 0.016."""
    p, th, H, mm, c = unpack(z)
    p = np.where(th >= 1.0 - 1e-6, p - (mnew.g - m.g), p)
    return pack(p, th, H, mm, c)


def _guess(m, mnew, z, prev, s: float, s_new: float, which: str, lam: float):
    """The step's start on the nodes of m at the new parameters (mesh mnew): the secant
    through the last two states where it keeps the film open (a constant predictor instead,
    at lam = 5, alpha = 0.1, beta = 1: steps stuck at ~1% in lam, > 700 s for the leg against
    ~65 s), else z; in beta where z closes the film, z with its full films kept."""
    guess = z
    if prev is not None and prev[0].size == z.size:
        trial = z + (s_new - s) / (s - prev[1]) * (z - prev[0])
        if min_film(mnew, trial, lam) > 0.0:
            guess = trial
    if guess is z and which == "beta" and not min_film(mnew, z, lam) > 0.0:
        guess = _film_kept(m, mnew, z)
    return guess


def _step(path: CavitationContext, mnew, guess, pnew: Params, stage: str, which: str):
    """One corrector at pnew on mnew and the remesh: (mesh, z, the corrector's iterations)."""
    cav = path.cav
    it0 = path.iterations
    _, z1 = path.solve(
        mnew, guess, pnew, stage, cav.path_step_tol, max_iter=cav.natural_newton_iter
    )
    used = path.iterations - it0
    try:
        m1, z1 = path.remesh(mnew, z1, pnew, stage, cav.path_step_tol)
    except BudgetSpent:
        raise
    except ConvergenceError as exc:
        # the step's own mesh kept: at small lam the film is so thin that the state
        # carried to new nodes can close it (lam = 1e-3, alpha = 0.1, beta = 0.4136:
        # a new node at the rupture got F = p' = -47 from its interpolated film,
        # its Hermite midpoint h = -3.5e-3, and every step failed there)
        log.info("%s: the remesh at %s failed (%s)", stage, which, exc.message)
        m1 = mnew
    return m1, z1, used


def _stalled(path: CavitationContext, m, z, cur: Params, which, target, exc, stage, switched):
    """A step below min_step: in the exact beta leg, once per stall, a front switch (a
    reformation front that must cross a node: that node carried as cavitated); then, with
    ``arclength_beta``, pseudo-arclength past the stall; else the stall raises with its
    diagnosis. Returns (mesh, z, params, "switch" or "arclength", switched)."""
    cav = path.cav
    if which == "beta" and path.eps == 0.0 and not switched:
        switched = True
        step = _front_switch_step(path, m, z, cur, target)
        if step is not None:
            return (*step, "switch", switched)
    if which == "beta" and cav.arclength_beta and path.eps == 0.0:
        # a stall of the exact beta leg: pseudo-arclength past it (a near-vertical branch
        # at lam = 1e-3), then natural steps again
        return (*_arclength_leg(path, m, z, cur, target), "arclength", switched)
    s = math.log(cur.lam) if which == "loglam" else cur.beta
    raise ConvergenceError(
        f"{stage} stalled at {which} = {s:.6g} (step < {cav.min_step:g})"
        + (_beta_stall_diagnosis(path, m, z, cur) if which == "beta" else ""),
        residual=exc.residual,
        iterations=path.iterations,
        params=cur.to_dict(),
        stage=stage,
        status=Status.CONTINUATION_STALL,
    ) from None


def continue_leg(path: CavitationContext, m, z, cur: Params, which: str, target: float):
    """Natural continuation in 'beta' or 'loglam' to target: secant predictor
    (:func:`_guess`), one corrector and remesh per step (:func:`_step`), the step halved on
    a failure and grown by :func:`step_growth`; a stall is handled by :func:`_stalled`.
    Accepted steps are recorded in ``path.steps``. Returns (mesh, z, params) at target."""
    s_of = (lambda q: math.log(q.lam)) if which == "loglam" else (lambda q: q.beta)

    def at(s):
        return replace(cur, lam=math.exp(s)) if which == "loglam" else replace(cur, beta=s)

    s, s_end = s_of(cur), (math.log(target) if which == "loglam" else target)
    cav = path.cav
    first = cav.ds_first_loglam if which == "loglam" else cav.ds_first_beta
    ds = math.copysign(min(abs(s_end - s), first), s_end - s)
    prev, failed, switched = None, False, False
    name = "lam" if which == "loglam" else "beta"
    stage = f"cavitation continuation in {name}"
    while s != s_end:
        s_new = s_end if abs(s_end - s) <= abs(ds) * (1 + 1e-12) else s + ds
        pnew = at(s_new)
        mnew = make_mesh(m.x, pnew)
        guess = _guess(m, mnew, z, prev, s, s_new, which, pnew.lam)
        try:
            m1, z1, used = _step(path, mnew, guess, pnew, stage, which)
        except BudgetSpent:
            raise
        except ConvergenceError as exc:
            log.info("%s: %s %.6g -> %.6g failed (%s)", stage, which, s, s_new, exc.message)
            failed = True
            ds *= 0.5
            if abs(ds) >= cav.min_step:
                continue
            m, z, cur, how, switched = _stalled(
                path, m, z, cur, which, target, exc, stage, switched
            )
            prev, failed = None, how == "switch"
            s = s_of(cur)
            restart = cav.front_switch_step if how == "switch" else 1e-3
            ds = math.copysign(min(abs(s_end - s), restart), s_end - s)
            continue
        log.info(
            "%s: %s %.6g -> %.6g, %d iterations, %d nodes, %d in all",
            stage,
            which,
            s,
            s_new,
            used,
            m1.x.size,
            path.iterations,
        )
        path.steps.append(
            PathStep(name, pnew.lam if which == "loglam" else pnew.beta, "natural", used)
        )
        prev = (interpolate(m, z, cur, m1.x)[1], s) if m1.x.size != m.x.size else (z, s)
        m, z, s, cur = m1, z1, s_new, pnew
        ds = math.copysign(min(step_growth(used, failed) * abs(ds), cav.max_step), s_end - s)
        failed, switched = False, False
    return m, z, cur


def _beta_stall_diagnosis(path: CavitationContext, m, z, params: Params) -> str:
    """A stall's diagnostics: dc/dbeta and the largest |dp/dbeta| on the branch's tangent at
    the last converged state (the exact rows; a fold or a near-vertical branch makes them
    large), and :func:`flank_ratio`."""
    out, near = [], None
    if path.eps == 0.0:
        try:
            w = reformation_weights(z, path.cavity_weight)
            t = tangent(ArcPoint(m.x, z, params.beta), params, path.p_cav, w)
            dz = t[:-1] / t[-1]
            dp = unpack(dz)[0]
            k = int(np.argmax(np.abs(dp)))
            near = float(m.x[k])
            out.append(
                f"dc/dbeta = {dz[-1]:.3g}, max |dp/dbeta| = {abs(dp[k]):.3g} at x = {m.x[k]:.4g}"
            )
        except (np.linalg.LinAlgError, ValueError, FloatingPointError):
            out.append("tangent not computed (singular Jacobian)")
    ratio, xr = flank_ratio(m, z, params, near)
    where = "" if near is None else f" within alpha of x = {near:.4g}"
    out.append(
        f"steepest flank under the sealed film{where}: -g' / (4 lam/(27 h*^2)) = {ratio:.4g} "
        f"at x = {xr:.4g}"
    )
    return "; " + "; ".join(out)


def _arclength_leg(path: CavitationContext, m, z, cur: Params, target: float):
    """Pseudo-arclength in beta from the converged (m, z) at cur toward beta = target on
    m's nodes, until the branch is past cur.beta and heading to the target; (mesh, z,
    params) there. Counts its Newton iterations in the path's budget."""
    stage = "cavitation arclength in beta"

    def count(it):
        path.iterations += it
        path.check_budget(m.x.size, cur, stage)

    def weights_of(zz):
        return reformation_weights(zz, path.cavity_weight)

    def remesh(pt):
        # the path's mesh rule at the branch point, then the point re-solved there at
        # fixed c (beta free; the branch can be vertical in beta)
        q = replace(cur, beta=pt.beta)
        mq = make_mesh(pt.x, q)
        x_new = path.path_nodes(mq, pt.z, q)
        m2, z2 = interpolate(mq, pt.z, q, x_new)
        if not min_film(m2, z2, q.lam) > 0.0:
            m2, z2 = interpolate(mq, pt.z, q, x_new, film_linear=True)
        try:
            return resolve_at_c(
                x_new, z2, pt.beta, q, path.p_cav, weights_of, stage, settings=path.settings
            )
        except ConvergenceError as exc:
            count(exc.iterations or 0)
            raise

    log.info("%s: from beta %.8g (%d nodes)", stage, cur.beta, m.x.size)
    pt, _ = arclength_beta(
        ArcPoint(m.x, z, cur.beta),
        cur,
        path.p_cav,
        weights_of,
        target,
        ds0=1e-4,
        escape=1e-3 / max(abs(target - cur.beta), 1e-12),
        max_steps=path.cav.arc_max_steps,
        count=count,
        remesh=remesh if path.cav.arc_remesh_every else None,
        remesh_every=max(path.cav.arc_remesh_every, 1),
        stage=stage,
        settings=path.settings,
    )
    new = replace(cur, beta=pt.beta)
    return make_mesh(pt.x, new), pt.z, new


def _front_switch_step(path: CavitationContext, m, z, cur: Params, target: float):
    """At a stall of the beta leg: if the first full node after some reformation carries
    p - p_cav < front_switch_p max|p - p_cav|, a step of front_switch_step toward the
    target from the state with that node cavitated (p = p_cav, theta = h*/h, and the
    midpoint before it theta = h*/h_m): (mesh, z, params) or None. Measured (numerics/NOTES.md):
    at (0.0120, 0.689, 4.895, 6.079) the stall at beta = 3.36199 had that node's p at 5e-8
    relative (it falls to 0 as beta grows: the zone must take the node) and the reformation
    interval's m = -0.25; from the switched node steps of 1e-6 .. 1e-3 converge in 4-5
    iterations where the plain guess does not in 25."""
    p, th, H, mm, c = unpack(z)
    cav = th < 1.0 - 1e-9
    ends = np.flatnonzero(cav[:-1] & ~cav[1:])
    if ends.size == 0:
        return None
    scale = max(float(np.abs(p - path.p_cav).max()), 1e-300)
    j = int(ends[np.argmin(p[ends + 1])]) + 1
    cav = path.cav
    if not (p[j] - path.p_cav) / scale < cav.front_switch_p or j + 1 >= p.size:
        return None
    b_new = cur.beta + math.copysign(
        min(cav.front_switch_step, abs(target - cur.beta)), target - cur.beta
    )
    pnew = replace(cur, beta=b_new)
    mnew = make_mesh(m.x, pnew)
    p2, th2, mm2 = p.copy(), th.copy(), mm.copy()
    p2[j] = path.p_cav
    h = p2[j] + mnew.g[j] - c
    hm = 0.5 * (p2[j - 1] + p2[j]) + mnew.gm[j - 1] - c
    if not (h > 0.0 and hm > 0.0):
        return None
    th2[j] = min(H[0] / h, 1.0)
    mm2[j - 1] = min(H[0] / hm, 1.0)
    stage = "cavitation continuation in beta"
    try:
        _, z1 = path.solve(
            mnew,
            pack(p2, th2, H, mm2, c),
            pnew,
            stage,
            cav.path_step_tol,
            max_iter=cav.natural_newton_iter,
        )
    except BudgetSpent:
        raise
    except ConvergenceError as exc:
        log.info("%s: front switch at x = %.6g failed (%s)", stage, m.x[j], exc.message)
        return None
    log.info("%s: front switch at x = %.6g, beta %.8g -> %.8g", stage, m.x[j], cur.beta, b_new)
    return mnew, z1, pnew


def projected_to_p_cav(m, z, params: Params, p_cav: float):
    """A converged state at another cavitation pressure carried to p_cav: its cavitated
    nodes at p = p_cav, and the nodes right of the exit cavity where the far-field series
    T(x) >= p_cav (the cavity's reformation into the far field, x_r with T(x_r) = p_cav)
    full film with p = T(x)."""
    p, th, H, mm, c = unpack(z)
    cav = th < 1.0 - 1e-9
    T = np.atleast_1d(pressure_tail(np.where(m.x > 0.0, m.x, 1.0), c, H[0], params)[0])
    full = (m.x > 0.0) & (T >= p_cav)
    full &= np.cumsum(~full[::-1])[::-1] == 0  # a run up to the right end
    full &= cav | (np.cumsum(cav[::-1])[::-1] == 0)  # in or beyond the exit cavity
    p = np.where(full, T, np.where(cav, p_cav, p))
    mm = np.where(full[:-1] & full[1:], 1.0, mm)
    return pack(p, np.where(full, 1.0, th), H, mm, c)


def p_cav_leg(path: CavitationContext, m, z, cur: Params, p_cav: float):
    """From the state at p_cav = 0 to p_cav < 0 on the smooth cylinder at cur: the state
    projected (:func:`projected_to_p_cav`) and solved with the reformation rows (the exit
    cavity is an interior zone once it reforms), through p_cav/2 where that fails."""
    stage = "cavitation continuation in p_cav"
    for levels in ((p_cav,), (0.5 * p_cav, p_cav)):
        try:
            m1, z1 = m, z
            for q in levels:
                path.p_cav = q
                z1 = projected_to_p_cav(m1, z1, cur, q)
                m1, z1 = path.solve(m1, z1, cur, stage, path.cav.path_step_tol)
            return m1, z1
        except BudgetSpent:
            raise
        except ConvergenceError as exc:
            log.info("%s: %s failed (%s)", stage, levels, exc.message)
            error = exc
    raise error
