"""The full fixed-load solver: adaptive Hermite-Simpson + Newton with continuation.

Solves, for given (lam, alpha, beta, phase),

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

for p(x), c and h* together (see :mod:`numerics.hermite_simpson` for the discrete system
and :mod:`numerics.far_field` for the closure of the truncated domain [-X, X],
X = x_hat * sqrt(max(1, |c| + |beta|/2))).

Strategy (no user guess needed):

1. smooth start: for lam >= 5 the rigid small-deformation solution
   p = (lam |c|^(-3/2)/6) P0(x/|c|^(1/2)), P0 = -2X/(1+X^2)^2, h* = 4|c|/3,
   |c| = (pi lam^2/128)^(2/7) is within Newton's basin; for smaller lam, continuation in
   log lam from lam = 5 downward;
2. continuation in beta from 0 (pattern switched on gradually);
   both continuations use a tangent predictor (dz/ds = -J^-1 dr/ds) and adaptive steps;
3. refinement: remesh by equidistributing the error indicator (:mod:`numerics.mesh`),
   re-solve, and estimate the error by Richardson against the every-other-node mesh;
   shrink the spacing until the estimate is below tol/2.
"""

from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
from scipy.linalg import solve_banded

from . import mesh as meshing
from .errors import ConvergenceError
from .forces import cumulative_drag, cumulative_lift, forces
from .hermite_simpson import BANDS, make_mesh, min_film, pack, residual_and_jacobian, unpack
from .newton import newton
from .params import Params
from .solution import Solution

__all__ = ["solve_newton", "X_HAT"]

X_HAT = 30.0
LAM_RIGID = 5.0
KAPPA_TOL_CONT = 1e-5


class _Counter:
    def __init__(self):
        self.iterations = 0


def _half_width(c: float, beta: float, x_hat: float) -> float:
    return x_hat * math.sqrt(max(1.0, abs(c) + 0.5 * abs(beta)))


def _rigid_start(params: Params, x_hat: float):
    lam = params.lam
    ac = (math.pi * lam * lam / 128.0) ** (2.0 / 7.0)
    c = -ac
    w = math.sqrt(ac)
    X = _half_width(c, 0.0, x_hat)
    s = np.linspace(-1.0, 1.0, 801)
    x = X * np.sinh(5.0 * s) / math.sinh(5.0)
    Xs = x / w
    p = (lam * ac**-1.5 / 6.0) * (-2.0 * Xs / (1.0 + Xs**2) ** 2)
    lc = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * np.diff(x))])
    return x, pack(p, c, 4.0 * ac / 3.0, lc)


def _kappa(tol: float, n_guess: int = 2000) -> float:
    return (2880.0 * tol / n_guess) ** 0.2


def _tangent(mesh, z, params: Params, which: str, ds: float):
    """dz/ds with s = log(lam) or s = beta, from J dz/ds = -dr/ds (dr/ds by differences)."""
    r0, ab = residual_and_jacobian(mesh, z, params)
    if which == "loglam":
        pp = replace(params, lam=params.lam * math.exp(ds))
    else:
        pp = replace(params, beta=params.beta + ds)
    r1 = residual_and_jacobian(make_mesh(mesh.x, pp), z, pp, jacobian=False)[0]
    return solve_banded(BANDS, ab, -(r1 - r0) / ds, overwrite_ab=True, check_finite=False)


def _solve_on(x, z_guess, params, counter, stage, max_iter=25, step_tol=1e-11):
    m = make_mesh(x, params)
    res = newton(m, z_guess, params, max_iter=max_iter, stage=stage, step_tol=step_tol)
    counter.iterations += res.iterations
    return m, res.z


def _remesh(m, z, params, kappa, x_hat, counter, stage, step_tol=1e-11):
    _, c, _, _ = unpack(z)
    X = _half_width(c[0], params.beta, x_hat)
    x_new = meshing.adapted_nodes(m, z, params, kappa, X)
    z_guess = meshing.interpolate_solution(m, z, params, x_new)
    return _solve_on(x_new, z_guess, params, counter, stage, step_tol=step_tol)


def _continue(m, z, params: Params, target: float, which: str, kappa, x_hat, counter):
    """Follow the solution branch from params to lam = target (which='loglam', s = log lam)
    or beta = target (which='beta'), with tangent predictor and step control."""
    s = math.log(params.lam) if which == "loglam" else params.beta
    s_end = math.log(target) if which == "loglam" else target
    ds = s_end - s
    if which == "loglam":
        ds = max(ds, -math.log(4.0)) if ds < 0 else min(ds, math.log(4.0))
    failures = 0
    while abs(s_end - s) > 1e-14:
        ds = math.copysign(min(abs(ds), abs(s_end - s)), s_end - s)
        pnew = replace(params, lam=math.exp(s + ds)) if which == "loglam" else replace(params, beta=s + ds)
        if abs(s_end - (s + ds)) < 1e-14:
            pnew = replace(params, lam=target) if which == "loglam" else replace(params, beta=target)
        try:
            t = _tangent(m, z, params, which, 1e-6 if which == "loglam" else 1e-6 * max(1.0, abs(s)))
            z_pred = z + ds * t
            mnew = make_mesh(m.x, pnew)
            if not min_film(mnew, z_pred, pnew.lam) > 0.0:
                z_pred = z  # fall back to the zeroth-order predictor
                if not min_film(mnew, z_pred, pnew.lam) > 0.0:
                    raise ConvergenceError("predictor has h <= 0", params=pnew.to_dict(),
                                           stage=f"continuation in {which}")
            res = newton(mnew, z_pred, pnew, max_iter=12, stage=f"continuation in {which}")
            counter.iterations += res.iterations
            m, z = _remesh(mnew, res.z, pnew, kappa, x_hat, counter, f"continuation in {which}")
        except ConvergenceError as exc:
            failures += 1
            ds *= 0.4
            if failures > 12 or abs(ds) < 1e-4 * max(1.0, abs(s)):
                raise ConvergenceError(
                    f"continuation in {'lam' if which == 'loglam' else 'beta'} stalled",
                    residual=exc.residual, iterations=counter.iterations,
                    params=params.to_dict(), stage=f"continuation in {which}") from None
            continue
        s += ds
        params = pnew
        if res.iterations <= 5:
            ds *= 2.0
    return m, z, params


def _scalars(m, z, params):
    _, c, H, _ = unpack(z)
    f = forces(m, z, params)
    return np.array([c[0], H[0], f.mu]), f


def _rel_errors(q_fine, q_coarse):
    c, H, mu = q_fine
    scale = np.array([max(abs(c), abs(H)), abs(H), abs(mu)])
    return np.abs(q_fine - q_coarse) / 15.0 / scale


def solve_newton(params: Params, tol: float = 1e-8, *, x_hat: float = X_HAT,
                 max_refinements: int = 8, max_nodes: int = 400_000) -> Solution:
    """Solve the full problem by adaptive Hermite-Simpson + Newton (see module docstring)."""
    t0 = time.perf_counter()
    counter = _Counter()
    kc = _kappa(max(tol, KAPPA_TOL_CONT))
    # 1. smooth start
    lam0 = max(params.lam, LAM_RIGID)
    p0 = Params(lam0, params.alpha, 0.0, params.phase)
    x, zg = _rigid_start(p0, x_hat)
    m, z = _solve_on(x, zg, p0, counter, "rigid start")
    m, z = _remesh(m, z, p0, kc, x_hat, counter, "rigid start")
    cur = p0
    # 2. pattern, switched on at the (large) start speed where it is a weak perturbation
    if params.beta != 0.0:
        x_new = meshing.adapted_nodes(m, z, params, kc, m.x[-1])
        m, z = _solve_on(x_new, meshing.interpolate_solution(m, z, cur, x_new), cur, counter,
                         "pattern mesh")
        m, z, cur = _continue(m, z, cur, params.beta, "beta", kc, x_hat, counter)
    # 3. continuation down in speed with the pattern present
    if params.lam < lam0:
        m, z, cur = _continue(m, z, cur, params.lam, "loglam", kc, x_hat, counter)
    cur = params
    # 4. refinement to tol
    kappa = _kappa(tol)
    step_tol = min(1e-11, 1e-3 * tol)
    err = np.inf
    for _ in range(max_refinements):
        m, z = _remesh(m, z, cur, kappa, x_hat, counter, "mesh refinement", step_tol=step_tol)
        q_f, f = _scalars(m, z, cur)
        xc = m.x[::2]
        zc = meshing.interpolate_solution(m, z, cur, xc)
        mc, zc = _solve_on(xc, zc, cur, counter, "Richardson coarse mesh", step_tol=step_tol)
        q_c, _ = _scalars(mc, zc, cur)
        err = float(_rel_errors(q_f, q_c).max())
        if err <= 0.5 * tol:
            break
        kappa *= min(0.9, max(0.3, (0.4 * tol / err) ** 0.25))
        if m.x.size > max_nodes:
            break
    else:
        pass
    if not err <= 0.5 * tol:
        raise ConvergenceError(f"mesh refinement did not reach tol={tol:g} (estimate {err:.2e}, "
                               f"{m.x.size} nodes)", residual=err, iterations=counter.iterations,
                               params=params.to_dict(), stage="mesh refinement")
    p, c, H, _ = unpack(z)
    h = p + m.g - c[0]
    return Solution(
        params=params, model="full", method="newton", x=m.x.copy(), p=p.copy(), h=h,
        c=float(c[0]), h_star=float(H[0]), mu=f.mu, drag=f.drag, drag_shear=f.drag_shear,
        drag_pressure=f.drag_pressure, load=f.lift, error_estimate=err, nodes=int(m.x.size),
        iterations=counter.iterations, converged=True, wall_s=time.perf_counter() - t0,
        cumulative_drag_values=cumulative_drag(m, z, params),
        cumulative_lift_values=cumulative_lift(m, z, params),
    )
