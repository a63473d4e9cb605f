"""Pseudo-arclength continuation in beta for the cavitation model's beta leg.

The discrete cavitation system r(z; beta) = 0 of :mod:`softlube.numerics.discretisation.cavitation_rows`
(reformation rows' weights w held fixed within each corrector, as in the solver's outer
loop) is extended by beta as an unknown and Keller's constraint

    <t_z, z - z_pred>_W + t_b (beta - beta_pred) = 0,

so that the corrector stays regular where the fixed-beta Jacobian dr/dz is singular (a fold
in beta). The bordered Newton step solves J_z [y1 y2] = [-r, dr/dbeta] with one LU (the
two right-hand sides of :func:`solve_linear`) and eliminates dbeta; dr/dbeta is a central
difference in beta (r depends on beta through the surface g only).

Why (numerics/NOTES.md, "This session"): at lam = 1e-3, alpha = 0.1, beta ~ 0.62 the
sealed film in the contact follows the slow manifold F(h) = lam (h - h*)/h^3 = -g'(x) on
the pattern's flanks; F has its maximum (4/27) lam/h*^2 at h = 3h*/2, so where the
descending flank's -g' reaches that value the manifold has no root and the film in that
groove must open: the natural beta steps stall there (dp/dbeta grows from 0.56 to 362 at
the groove in 5e-4 of beta, dc/dbeta from -0.06 to -0.54).

The inner product W scales p by max|p| and averages over the nodes (RMS), theta and m by
1 (RMS), h* by h*, c by max(1, |c|), beta by 1.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace

import numpy as np

from ..discretisation.cavitation_rows import min_film, residual_and_jacobian, solve_linear, unpack
from ..discretisation.mesh import make_mesh
from ..errors import ConvergenceError, Status
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from .newton import newton as damped_newton
from .semismooth import _scaled_step, semismooth_settings

__all__ = ["ArcPoint", "arclength_beta", "tangent"]

log = logging.getLogger(__name__)

#: relative step of the central difference dr/dbeta
FD_BETA = 1e-6


def _weights(z: np.ndarray) -> np.ndarray:
    p, _, H, _, c = unpack(z)
    n = p.size
    w = np.empty(z.size + 1)
    core = w[:-2]
    core[0::4] = 1.0 / (n * max(float(np.abs(p).max()), 1e-300) ** 2)
    core[1::4] = 1.0 / n
    core[2::4] = 0.0
    core[3::4] = 1.0 / n
    core[2] = 1.0 / max(abs(H[0]), 1e-300) ** 2  # h* once (it is copied node by node)
    w[-2] = 1.0 / max(1.0, abs(c)) ** 2
    w[-1] = 1.0
    return w


def _at(params: Params, beta: float) -> Params:
    return replace(params, beta=float(beta))


def beta_derivative(x, z, params: Params, p_cav: float, P_s: float, w) -> np.ndarray:
    """dr/dbeta at fixed z by a central difference (the surface g is linear in beta)."""
    b = params.beta
    d = FD_BETA * max(1.0, abs(b))
    out = []
    for bb in (b + d, b - d):
        pb = _at(params, bb)
        out.append(
            residual_and_jacobian(make_mesh(x, pb), z, pb, p_cav, P_s, False, cavity_weight=w)[0]
        )
    return (out[0] - out[1]) / (2.0 * d)


@dataclass(frozen=True)
class ArcPoint:
    """A converged point of the branch on the nodes x: state z, parameter beta."""

    x: np.ndarray
    z: np.ndarray
    beta: float


def _bordered(Jz, rb, tz, tb, rhs):
    """Solve [[Jz, rb], [tz, tb]] [dz; db] = rhs by block elimination (one LU of Jz)."""
    Y = solve_linear(Jz, np.column_stack([rhs[:-1], rb]))
    y1, y2 = Y[:, 0], Y[:, 1]
    den = tb - float(tz @ y2)
    if not np.isfinite(den) or den == 0.0:
        raise np.linalg.LinAlgError("singular bordered arclength system")
    db = (rhs[-1] - float(tz @ y1)) / den
    return np.concatenate([y1 - db * y2, [db]])


def tangent(pt: ArcPoint, params: Params, p_cav: float, w) -> np.ndarray:
    """The unit (in W) tangent (dz, dbeta) at pt, oriented to increasing beta:
    (-J_z^-1 dr/dbeta, 1), normalised."""
    pb = _at(params, pt.beta)
    P_s = max(float(np.abs(unpack(pt.z)[0]).max()), 1e-12)
    _, Jz = residual_and_jacobian(make_mesh(pt.x, pb), pt.z, pb, p_cav, P_s, True, cavity_weight=w)
    rb = beta_derivative(pt.x, pt.z, pb, p_cav, P_s, w)
    y = solve_linear(Jz, rb)
    t = np.concatenate([-y, [1.0]])
    W = _weights(pt.z)
    return t / math.sqrt(float(W @ (t * t)))


@dataclass(frozen=True)
class _ArcSystem:
    """The extended system in the form the generic Newton solves; Z = [z, beta]."""

    x: np.ndarray
    base: Params
    p_cav: float
    P_s: float
    w: np.ndarray
    tz: np.ndarray  # W-weighted tangent (the constraint row's z part)
    tb: float
    Z_pred: np.ndarray

    @property
    def params(self) -> Params:
        return self.base

    def residual(self, Z, jacobian=True):
        z, b = Z[:-1], Z[-1]
        pb = _at(self.base, b)
        r, Jz = residual_and_jacobian(
            make_mesh(self.x, pb), z, pb, self.p_cav, self.P_s, jacobian, cavity_weight=self.w
        )
        a = float(self.tz @ (z - self.Z_pred[:-1])) + self.tb * (b - self.Z_pred[-1])
        R = np.concatenate([r, [a]])
        if not jacobian:
            return R, None
        rb = beta_derivative(self.x, z, pb, self.p_cav, self.P_s, self.w)
        return R, (Jz, rb)

    def admissible(self, Z) -> bool:
        pb = _at(self.base, Z[-1])
        return bool(min_film(make_mesh(self.x, pb), Z[:-1], pb.lam) > 0.0)

    def solve(self, J, rhs):
        Jz, rb = J
        return _bordered(Jz, rb, self.tz, self.tb, rhs)

    @staticmethod
    def step_size(dZ, Z) -> float:
        return max(_scaled_step(dZ[:-1], Z[:-1]), abs(dZ[-1]))


def _solve_constrained(x, Z, tw, Zp, params, p_cav, P_s, weights_of, stage, max_iter, settings):
    """Newton on r(z; beta) = 0, <tw, Z - Zp> = 0 from Z on the nodes x; the reformation
    rows' weights from Z, updated from each solution until they settle (at most
    ``settings.cavitation.outer_max`` times)."""
    iters = 0
    w = weights_of(Z[:-1])
    cav = settings.cavitation
    for _ in range(cav.outer_max):
        sysm = _ArcSystem(x, params, p_cav, P_s, w, tw[:-1], float(tw[-1]), Zp)
        res = damped_newton(
            sysm,
            Z,
            step_tol=cav.path_step_tol,
            max_iter=max_iter,
            stage=stage,
            settings=semismooth_settings(settings),
            residual_floor=cav.residual_floor * max(1.0, P_s),
        )
        Z, iters = res.z, iters + res.iterations
        w_next = weights_of(Z[:-1])
        if np.abs(w_next - w).max() <= 1e-12:
            return ArcPoint(x, Z[:-1], float(Z[-1])), iters
        w = w_next
    raise ConvergenceError(
        "arclength corrector: the reformation rows' weights did not settle",
        iterations=iters,
        params=_at(params, Z[-1]).to_dict(),
        stage=stage,
        status=Status.ACTIVE_SET,
    )


def _correct(pt: ArcPoint, t, ds, params, p_cav, weights_of, stage, max_iter, settings):
    """Predictor pt + ds t, then the extended system's Newton (Keller's constraint)."""
    W = _weights(pt.z)
    Zp = np.concatenate([pt.z, [pt.beta]]) + ds * t
    P_s = max(float(np.abs(unpack(pt.z)[0]).max()), 1e-12)
    return _solve_constrained(
        pt.x, Zp, W * t, Zp, params, p_cav, P_s, weights_of, stage, max_iter, settings
    )


def resolve_at_c(
    x, z, beta, params, p_cav, weights_of, stage, max_iter=30, settings=DEFAULT_SETTINGS
):
    """The branch point on the nodes x with c = z's c (beta free): the re-solve after a
    remesh, regular where the branch is vertical in beta (a fixed-beta solve is not)."""
    Z = np.concatenate([z, [beta]])
    tw = np.zeros(Z.size)
    tw[-2] = 1.0
    P_s = max(float(np.abs(unpack(z)[0]).max()), 1e-12)
    return _solve_constrained(
        x, Z, tw, Z.copy(), params, p_cav, P_s, weights_of, stage, max_iter, settings
    )


def _after_failure(exc, ds, pt, t, params, count, stage) -> float:
    """A failed corrector: its iterations counted, the step halved; ConvergenceError
    (Status.ARCLENGTH_LOST, with the tangent's beta component) below a step of 1e-7."""
    if count is not None and exc.iterations:
        count(exc.iterations)
    ds *= 0.5
    log.info("%s: step %.3g failed at beta %.8g (%s)", stage, 2 * ds, pt.beta, exc.message)
    if ds < 1e-7:
        raise ConvergenceError(
            f"{stage}: no step converges at beta = {pt.beta:.8g} (tangent beta "
            f"component {t[-1]:.3g})",
            residual=exc.residual,
            iterations=exc.iterations,
            params=_at(params, pt.beta).to_dict(),
            stage=stage,
            status=Status.ARCLENGTH_LOST,
        ) from None
    return ds


def _remeshed(pt, t, params, p_cav, weights_of, remesh, count, stage):
    """The branch point on remeshed nodes with the tangent there, oriented as t (its c
    component): (point, tangent), or None when the remesh fails (the old nodes are kept)."""
    try:
        moved, it_r = remesh(pt)
        if count is not None:
            count(it_r)
        t_r = tangent(moved, params, p_cav, weights_of(moved.z))
        if t_r[-2] * t[-2] < 0.0:
            t_r = -t_r
        log.info("%s: remeshed at beta %.8g, %d nodes", stage, moved.beta, moved.x.size)
        return moved, t_r
    except (ConvergenceError, np.linalg.LinAlgError) as exc:
        log.info("%s: remesh at beta %.8g failed (%s)", stage, pt.beta, exc)
        return None


def arclength_beta(
    pt: ArcPoint,
    params: Params,
    p_cav: float,
    weights_of,
    beta_end: float,
    *,
    ds0: float = 1e-3,
    escape: float = 1e-2,
    max_steps: int = 400,
    count=None,
    on_point=None,
    remesh=None,
    remesh_every: int = 5,
    stage: str = "cavitation arclength in beta",
    settings: SolverSettings = DEFAULT_SETTINGS,
):
    """Pseudo-arclength steps from the converged pt toward beta_end on pt's nodes.

    Returns the first point that is ``escape`` (relative to the leg) past pt's beta toward
    beta_end with the branch heading there (|t_b| > 0.5 in W), or beta_end's side reached;
    ``count(iterations)`` is called after every corrector (the solver's budget).
    ConvergenceError when the step falls below 1e-7 (with the tangent's beta component),
    after ``max_steps`` steps, or when the branch runs back past its start by more than
    the leg's length."""
    sgn = 1.0 if beta_end >= pt.beta else -1.0
    beta0, leg = pt.beta, abs(beta_end - pt.beta)
    t = tangent(pt, params, p_cav, weights_of(pt.z)) * sgn
    ds = ds0
    prev, accepted = None, 0
    for _ in range(max_steps):
        try:
            new, it = _correct(pt, t, ds, params, p_cav, weights_of, stage, 20, settings)
            if count is not None:
                count(it)
        except ConvergenceError as exc:
            ds = _after_failure(exc, ds, pt, t, params, count, stage)
            continue
        # secant tangent, W-normalised
        dZ = np.concatenate([new.z - pt.z, [new.beta - pt.beta]])
        prev, pt, t = pt, new, dZ / math.sqrt(float(_weights(new.z) @ (dZ * dZ)))
        accepted += 1
        if on_point is not None:
            on_point(pt)
        if remesh is not None and accepted % remesh_every == 0:
            moved = _remeshed(pt, t, params, p_cav, weights_of, remesh, count, stage)
            if moved is not None:
                prev, (pt, t) = None, moved
        log.info(
            "%s: beta %.8g, c %.8g, t_b %.3g, ds %.3g, %d iterations",
            stage,
            pt.beta,
            pt.z[-1],
            t[-1],
            ds,
            it,
        )
        if sgn * (pt.beta - beta_end) >= 0.0 or (
            sgn * (pt.beta - beta0) >= escape * leg and sgn * t[-1] > 0.5
        ):
            return pt, prev
        if sgn * (beta0 - pt.beta) > leg:
            raise ConvergenceError(
                f"{stage}: the branch ran back to beta = {pt.beta:.6g} from {beta0:.6g}",
                iterations=it,
                params=_at(params, pt.beta).to_dict(),
                stage=stage,
                status=Status.ARCLENGTH_RUNAWAY,
            )
        ds = min(ds * (2.0 if it <= 4 else 1.0 if it <= 8 else 0.5), 0.05)
    raise ConvergenceError(
        f"{stage}: {max_steps} steps without passing beta = {beta0:.6g}",
        params=_at(params, pt.beta).to_dict(),
        stage=stage,
        status=Status.ARCLENGTH_STEPS,
    )
