"""The paper's method as a baseline: adaptive explicit Runge-Kutta shooting (``method="shooting"``).

Solves the full fixed-load problem (paper eqs. 6a-c, overbars dropped)

    p' = F = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

on the truncated domain [-X, X] (X as for the Newton solver) with the far-field series of
:mod:`softlube.numerics.models.far_field` as boundary values, the way the paper did (ODE45), given its best
chance:

* **direction.** Linearising about a solution, a perturbation obeys dp' = F_h dp with
  F_h = lam (3h* - 2h)/h^4, positive inside a film (h ~ h*): errors grow like
  exp(int lam h*/h^4 dx) integrating toward +x and decay toward -x. So every integration
  runs from x = +X (start p(X) = far-field series T(X; c, h*)) down to x = -X, the stable
  direction, with scipy's RK45 (Dormand-Prince, adaptive, as ODE45).
* **shooting on h*.** At fixed c, h* is found so that p(-X) = T(-X; c, h*), by Newton with
  the exact sensitivity dp/dh* (variational equation integrated alongside, outside error
  control) inside a bracket: too small an h* makes the backward integration close the
  film (h -> 0, a blow-up, counted as "p(-X) too low"), too large an h* overshoots.
* **outer iteration on c** for the load int p dx + load tails = 4/3, Newton with the total
  derivative d/dc = d/dc|_{h*} - (dr1/dc)/(dr1/dh*) d/dh*|_c (sensitivity dp/dc also
  integrated), bracketed.
* **friction** from the wall form mu = (3/4) int lam [2/(3h) - h*/(2h^2)] dx (plus tails),
  which does not cancel between pattern slope and pressure (:mod:`softlube.numerics.discretisation.forces`).

Error estimate: the whole nested solve is run at RK tolerance rtol and again at rtol/10
(warm-started); ``error_estimate`` is twice the largest relative difference over (c, h*, mu)
(c relative to max(|c|, h*), as for Newton; the factor 2 is measured, see ESTIMATE_SAFETY),
for the rtol/10 answer that is returned. rtol starts at 1e-4 tol (<= 1e-7) and drops by 10
until the estimate is <= tol.

Failure modes (each raises :class:`ConvergenceError` with the stage and diagnostics):
stiffness (RK45's step is limited by |F_h| ~ lam h*/h^4 in thin films; the integration
stops once it needs more than ``max_fev`` right-hand-side evaluations, and the message names
the largest growth rate), blow-up for every bracketed h* (no bracket), and non-convergence
of the inner or outer iteration.

:func:`shoot_at_rtol` is the same nested solve at one fixed rtol (no refinement, no
estimate), used to measure the method's order (``numerics.fixed_mesh``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import ConvergenceError, Status
from ..models.far_field import (
    friction_tail,
    load_tail,
    pressure_drag_tail,
    pressure_tail,
    shear_tail,
)
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.geometry import surface
from ..params import Params
from ..reduced.dry_contact import dry_contact
from ..settings import DEFAULT_SETTINGS
from ..solution import Solution
from .fixed_mesh import DiscreteSolution

__all__ = ["shoot_at_rtol", "solve_shooting"]

X_HAT = DEFAULT_SETTINGS.x_hat  # truncation as for the Newton solver
LOAD = 4.0 / 3.0
RTOL_MIN = 1e-13  # RK45 in double precision: scipy refuses rtol below 100 eps
MAX_FEV = 300_000  # right-hand-side evaluations per integration before "stiff"
MAX_INNER, MAX_OUTER = 40, 40
# true error of the rtol/10 answer over |Q(rtol) - Q(rtol/10)|, measured against newton/bvp on
# the work-precision panel: 0.1-1.2 (1.2 at lam = 0.05, alpha = 0.1, beta = 1, tol 1e-6: the RK
# error is not strictly proportional to rtol), so the estimate is twice the difference
ESTIMATE_SAFETY = 2.0


class _Stiff(Exception):
    """Internal: the evaluation budget of one integration ran out."""


@dataclass(frozen=True)
class _Run:
    """One integration from +X to -X at (c, h*)."""

    c: float
    H: float
    blowup: bool
    x: np.ndarray | None = None
    y: np.ndarray | None = None
    r1: float = math.nan  # p(-X) - T(-X)
    r1_H: float = math.nan
    r1_c: float = math.nan
    r2: float = math.nan  # load - 4/3
    r2_H: float = math.nan
    r2_c: float = math.nan
    nfev: int = 0


class _Shooter:
    """Integrations of the full model for one (params, X, rtol)."""

    def __init__(self, params: Params, X: float, rtol: float, scales, max_fev: int, tol: float):
        self.params, self.X, self.rtol, self.max_fev, self.tol = params, X, rtol, max_fev, tol
        # error control on p, the load integral and the wall drag only; the sensitivities and
        # the cylinder-form parts ride along (atol = inf removes them from the error norm)
        ps, ls, ds = scales
        self.atol = np.array([rtol * ps, rtol * ls, rtol * ds] + [np.inf] * 6)
        self.nfev_total = 0
        self.integrations = 0
        self.max_rate = 0.0

    def _rhs(self, c: float, H: float):
        lam, hb = self.params.lam, 0.5 * self.params.beta
        k, ph = self.params.k, self.params.phase
        hbk = hb * k
        count = [0]
        max_fev = self.max_fev
        cos, sin = math.cos, math.sin

        def f(x, y):
            count[0] += 1
            if count[0] > max_fev:
                raise _Stiff
            p, sh, sc = y[0], y[3], y[4]
            arg = k * x + ph
            h = p + x * x + hb * cos(arg) - c
            ih = 1.0 / h
            ih2 = ih * ih
            ih3 = ih2 * ih
            F = lam * (h - H) * ih3
            Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih
            return np.array(
                [
                    F,
                    p,
                    lam * (2.0 / 3.0 * ih - 0.5 * H * ih2),
                    Fh * sh - lam * ih3,
                    Fh * (sc - 1.0),
                    sh,
                    sc,
                    lam * (-ih / 3.0 + 0.5 * H * ih2),
                    -(2.0 * x - hbk * sin(arg)) * p,
                ]
            )

        return f, count

    def run(self, c: float, H: float) -> _Run:
        params, X = self.params, self.X
        T, Tc, Th = pressure_tail(X, c, H, params)
        y0 = np.array([T, 0.0, 0.0, Th, Tc, 0.0, 0.0, 0.0, 0.0])
        f, count = self._rhs(c, H)
        gX = surface(X, params)
        floor = 1e-4 * H

        def closed(x, y):  # the film closes: a blow-up of the backward integration
            return (
                y[0] + x * x + 0.5 * params.beta * math.cos(params.k * x + params.phase) - c - floor
            )

        closed.terminal = True
        if not T + gX - c > floor:
            return _Run(c, H, blowup=True)
        self.integrations += 1
        try:
            with np.errstate(all="ignore"):
                sol = solve_ivp(
                    f, (X, -X), y0, method="RK45", rtol=self.rtol, atol=self.atol, events=closed
                )
        except _Stiff:
            self.nfev_total += count[0]
            raise ConvergenceError(
                f"RK45 needed more than {self.max_fev} right-hand-side evaluations for one "
                f"integration at rtol={self.rtol:.1e} (stiff: the film growth rate "
                f"lam(3h*-2h)/h^4 limits the explicit step; largest rate seen so far "
                f"{self.max_rate:.3g})",
                iterations=self.integrations,
                params=params.to_dict(),
                stage="shooting: stiffness",
                status=Status.STIFF,
            ) from None
        self.nfev_total += sol.nfev
        if sol.status == 1 or sol.status == -1 or not np.all(np.isfinite(sol.y[:, -1])):
            return _Run(c, H, blowup=True, nfev=sol.nfev)
        x, y = sol.t, sol.y
        h = y[0] + surface(x, params) - c
        self.max_rate = max(
            self.max_rate, float(np.max(np.abs(params.lam * (3.0 * H - 2.0 * h) / h**4)))
        )
        TL, TLc, TLh = pressure_tail(-X, c, H, params)
        W, Wc, Wh = load_tail(-X, X, c, H, params)
        pe = y[:, -1]
        return _Run(
            c,
            H,
            blowup=False,
            x=x,
            y=y,
            r1=pe[0] - TL,
            r1_H=pe[3] - TLh,
            r1_c=pe[4] - TLc,
            r2=-pe[1] + W - LOAD,
            r2_H=-pe[5] + Wh,
            r2_c=-pe[6] + Wc,
            nfev=sol.nfev,
        )


def _stagnated(step: float, prev_step: float, scale: float, tol: float) -> bool:
    """Newton has reached the noise floor of the adaptive integration: close to the root
    (|step| below min(1e-4, tol/10) of the scale, so that stopping there costs at most a
    tenth of the accuracy asked for) the step no longer halves. The RK solution is only a
    piecewise-smooth function of (c, h*) (its step sequence changes), so the residual is
    noisy at the integration-error level (measured 1e2-1e3 rtol, and rtol <= tol/1000); the
    rtol/10 comparison measures what is left."""
    return abs(step) < min(1e-4, 0.1 * tol) * scale and abs(step) > 0.5 * abs(prev_step)


def _inner(sh: _Shooter, c: float, H0: float, xtol: float) -> _Run:
    """Shoot on h* at fixed c: p(-X) = T(-X), Newton inside a bracket [lo, hi]."""
    lo, hi = 0.0, math.inf
    H = H0
    prev_step = math.inf
    for _ in range(MAX_INNER):
        run = sh.run(c, H)
        if run.blowup:
            lo = H
            H = 2.0 * H if math.isinf(hi) else 0.5 * (lo + hi)
            continue
        if run.r1 < 0.0:
            lo = H
        else:
            hi = H
        step = -run.r1 / run.r1_H if run.r1_H != 0.0 else math.nan
        if abs(step) <= xtol * H or _stagnated(step, prev_step, H, sh.tol):
            return run
        prev_step = step
        Hn = H + step
        if not (lo < Hn < hi) or not math.isfinite(Hn):
            Hn = 2.0 * H if math.isinf(hi) else 0.5 * (lo + hi)
        if hi - lo <= 0.1 * xtol * H:
            return run
        H = Hn
    raise ConvergenceError(
        f"shooting on h* did not converge at c={c:.6g} in {MAX_INNER} integrations (bracket "
        f"[{lo:.6g}, {hi:.6g}]{'; every h* tried closed the film: no bracket' if math.isinf(hi) else ''})",
        iterations=sh.integrations,
        params=sh.params.to_dict(),
        stage="shooting on h*",
        status=Status.NO_BRACKET if math.isinf(hi) else Status.INNER_ITERATION,
    )


def _outer(sh: _Shooter, c0: float, H0: float, xtol: float) -> _Run:
    """Newton on c for the load, each iterate shot on h* (bracketed: the load grows with c)."""
    lo, hi = -math.inf, math.inf
    c, H = c0, H0
    scale = max(1.0, abs(c0))
    prev_step = math.inf
    for _ in range(MAX_OUTER):
        run = _inner(sh, c, H, xtol)
        H = run.H
        if run.r2 < 0.0:
            lo = c
        else:
            hi = c
        dg = run.r2_c - run.r2_H * run.r1_c / run.r1_H
        step = -run.r2 / dg if dg != 0.0 else math.nan
        if abs(step) <= xtol * max(abs(c), H) or _stagnated(
            step, prev_step, max(abs(c), H), sh.tol
        ):
            return run
        prev_step = step
        cn = c + step
        if not (lo < cn < hi) or not math.isfinite(cn):
            if math.isinf(lo) or math.isinf(hi):
                cn = c + (0.25 * scale if math.isinf(hi) else -0.25 * scale)
            else:
                cn = 0.5 * (lo + hi)
        # carry h* along the c step with the implicit derivative dh*/dc = -r1_c/r1_H
        Hn = H - (cn - c) * run.r1_c / run.r1_H
        H = Hn if Hn > 0.0 else H
        c = cn
    raise ConvergenceError(
        f"outer iteration on c did not converge in {MAX_OUTER} steps "
        f"(last c={c:.6g}, load residual {run.r2:.2e})",
        residual=abs(run.r2),
        iterations=sh.integrations,
        params=sh.params.to_dict(),
        stage="shooting: outer iteration on c",
        status=Status.OUTER_ITERATION,
    )


def _guess(params: Params) -> tuple[float, float]:
    """Start (c, h*): the rigid fixed-load law at large lam, the dry contact at small lam.

    Rigid: |c| = (pi lam^2/128)^(2/7), h* = 4|c|/3 (asymptotics.large_lambda.laws,
    small_deformation.flux_height(0)); dry: c of :func:`dry_contact`, h* = sqrt(2/27) lam^(1/2)
    (asymptotics.small_lambda.hstar_prefactor). In between, log-linear in lam."""
    lam = params.lam
    ac = (math.pi * lam * lam / 128.0) ** (2.0 / 7.0)
    rigid = (-ac, 4.0 * ac / 3.0)
    c_dry = dry_contact(params.alpha, params.beta, params.phase).c
    dry = (c_dry, math.sqrt(2.0 / 27.0 * lam))
    if lam >= 5.0:
        return rigid
    if lam <= 0.2:
        return dry
    t = math.log(lam / 0.2) / math.log(25.0)
    return (
        (1 - t) * dry[0] + t * rigid[0],
        math.exp((1 - t) * math.log(dry[1]) + t * math.log(rigid[1])),
    )


def _scalars(sh: _Shooter, run: _Run):
    params, X = sh.params, sh.X
    c, H = run.c, run.H
    y = run.y[:, -1]
    drag = -y[2] + friction_tail(-X, X, c, H, params)
    return c, H, 0.75 * drag, drag


def _rel(a, b):
    c1, H1, m1 = a[:3]
    c2, H2, m2 = b[:3]
    return max(abs(c1 - c2) / max(abs(c2), abs(H2)), abs(H1 - H2) / abs(H2), abs(m1 - m2) / abs(m2))


def solve_shooting(
    params: Params,
    tol: float = 1e-8,
    *,
    start=None,
    max_fev: int = MAX_FEV,
    max_rounds: int = 4,
    model=None,
) -> Solution:
    """Solve the full problem by RK45 shooting (see the module docstring).

    Parameters
    ----------
    params : Params
    tol : float
        Target relative accuracy of c, h*, mu; the returned ``error_estimate`` (difference of
        the solves at RK rtol and rtol/10) is <= tol.
    start : Solution or (c, h_star), optional
        Start of the outer/inner iterations; default: the rigid or dry estimate (``_guess``).
    max_fev : int
        Right-hand-side evaluations allowed per integration (the stiffness limit).
    model : Model, optional
        Only the full-Sommerfeld model (the default) is implemented.

    Raises
    ------
    ConvergenceError
        stiffness, no bracket for h*, no convergence of the h* or c iteration, or the error
        estimate still above tol at rtol = 1e-13.
    """
    if model is not None and model is not FULL_SOMMERFELD:
        raise ValueError(
            f"model must be the full-Sommerfeld model for method='shooting' "
            f"(its right-hand side is coded for it), got {getattr(model, 'name', model)!r}"
        )
    t0 = time.perf_counter()
    if start is None:
        c0, H0 = _guess(params)
    elif isinstance(start, Solution):
        c0, H0 = start.c, start.h_star
    else:
        c0, H0 = (float(v) for v in start)
    X = X_HAT * math.sqrt(max(1.0, abs(c0) + 0.5 * abs(params.beta)))
    # RK45 controls the local error; the global error in (c, h*, mu), and the noise of the
    # residuals as functions of (c, h*), measured 1e2-1e3 times rtol (lam = 2 and 5,
    # alpha = 0.1, beta = 1), so start four decades below tol (noise ~ tol/10, which the
    # stagnation test accepts) and at 1e-7 or below (the load noise at rtol = 1e-6 is 1e-3:
    # the outer Newton on c then wanders)
    rtol = max(min(1e-4 * tol, 1e-7), RTOL_MIN * 10)
    scales = (max(1.0, params.lam / (6.0 * max(abs(c0), 1e-3) ** 1.5)), LOAD, 1.0)
    integrations = 0
    prev, err = None, math.inf
    for _ in range(max_rounds + 1):
        sh = _Shooter(params, X, rtol, scales, max_fev, tol)
        try:
            run = _outer(sh, c0, H0, xtol=rtol)
        finally:
            integrations += sh.integrations
        q = _scalars(sh, run)
        scales = (float(np.max(np.abs(run.y[0]))), LOAD, max(abs(q[3]), 1e-300))
        c0, H0 = run.c, run.H
        if prev is not None:
            err = ESTIMATE_SAFETY * _rel(prev, q)
            if err <= tol:
                break
        prev = q
        if rtol <= RTOL_MIN:
            break
        rtol = max(rtol / 10.0, RTOL_MIN)
    if not err <= tol:
        raise ConvergenceError(
            f"shooting error estimate {err:.2e} still above tol={tol:g} at rtol={rtol:.1e}",
            residual=err,
            iterations=integrations,
            params=params.to_dict(),
            stage="shooting: rtol refinement",
            status=Status.RTOL_FLOOR,
        )
    return _solution(params, sh, run, q, err, integrations, time.perf_counter() - t0)


def _solution(params, sh, run, q, err, integrations, wall):
    X = sh.X
    c, H, mu, drag = q
    x, y = run.x[::-1], run.y[:, ::-1]  # increasing x
    p = y[0]
    # cumulative integrals from -inf: the states y(x) = int_X^x were accumulated from +X, so
    # int_{-X}^x = y(x) - y(-X)
    L_left = load_tail(-X, None, c, H, params)[0]
    lift = (y[1] - y[1][0]) + L_left
    shear_cum = (y[7] - y[7][0]) + shear_tail(-X, None, c, H, params)
    pres_cum = (y[8] - y[8][0]) + pressure_drag_tail(-X, None, c, H, params)
    shear = shear_cum[-1] + shear_tail(None, X, c, H, params)
    pres = pres_cum[-1] + pressure_drag_tail(None, X, c, H, params)
    load = lift[-1] + load_tail(None, X, c, H, params)[0]
    return Solution(
        params=params,
        model="full",
        method="shooting",
        x=x.copy(),
        p=p.copy(),
        h=p + surface(x, params) - c,
        c=float(c),
        h_star=float(H),
        mu=float(mu),
        drag=float(drag),
        drag_shear=float(shear),
        drag_pressure=float(pres),
        load=float(load),
        error_estimate=float(err),
        nodes=int(x.size),
        iterations=int(integrations),
        wall_s=wall,
        cumulative_drag_values=shear_cum + pres_cum,
        cumulative_lift_values=lift,
    )


def shoot_at_rtol(
    params: Params,
    rtol: float,
    *,
    start,
    X: float | None = None,
    max_fev: int = MAX_FEV,
) -> DiscreteSolution:
    """The nested shooting solve at one fixed RK45 tolerance ``rtol`` (no rtol refinement,
    no error estimate): for measuring the method's order (``numerics.fixed_mesh``).

    ``start`` is a solution with ``c``, ``h_star`` (and ``p``, whose max sets the absolute
    tolerance scale of p; the load's is 4/3 and the drag's 4 mu/3); ``X`` the half-width
    of the truncated domain (default: as :func:`solve_shooting`). ``work`` is the number of
    right-hand-side evaluations of the final integration (at the converged c, h*),
    ``steps`` its RK45 steps, ``residual`` max(|p(-X) - T(-X)|, |load - 4/3|) there.
    """
    if not RTOL_MIN <= rtol < 1.0:
        raise ValueError(f"rtol must lie in [{RTOL_MIN:g}, 1), got {rtol!r}")
    c0, H0 = float(start.c), float(start.h_star)
    if X is None:
        X = X_HAT * math.sqrt(max(1.0, abs(c0) + 0.5 * abs(params.beta)))
    p_scale = float(np.max(np.abs(start.p))) if getattr(start, "p", None) is not None else 1.0
    scales = (p_scale, LOAD, 4.0 * float(start.mu) / 3.0)
    sh = _Shooter(params, float(X), rtol, scales, max_fev, rtol)
    run = _outer(sh, c0, H0, xtol=rtol)
    c, H, mu, _ = _scalars(sh, run)
    return DiscreteSolution(
        method="shooting",
        params=params,
        x=run.x[::-1].copy(),
        p=run.y[0][::-1].copy(),
        c=float(c),
        h_star=float(H),
        mu=float(mu),
        work=int(run.nfev),
        steps=int(run.x.size - 1),
        iterations=int(sh.integrations),
        residual=float(max(abs(run.r1), abs(run.r2))),
    )
