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

import numpy as np

from ..errors import ConvergenceError, Status
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..params import Params
from ..reduced.dry_contact import dry_contact
from ..reduced.rigid import rigid_gap
from ..relative_error import max_relative_error
from ..settings import DEFAULT_SETTINGS
from ..solution import Solution
from .fixed_mesh import DiscreteSolution
from .shooting_runs import MAX_FEV, Run, Shooter, outer_iteration

__all__ = ["shoot_at_rtol", "solve_shooting"]

X_HAT = DEFAULT_SETTINGS.x_hat  # truncation as for the Newton solver
RTOL_MIN = 1e-13  # RK45 in double precision: scipy refuses rtol below 100 eps
# true error of the rtol/10 answer over |Q(rtol) - Q(rtol/10)|, measured against newton/bvp on
# the work-precision panel: 0.1-1.2 (1.2 at lam = 0.05, alpha = 0.1, beta = 1, tol 1e-6: the RK
# error is not strictly proportional to rtol), so the estimate is twice the difference
ESTIMATE_SAFETY = 2.0


def _guess(params: Params) -> tuple[float, float]:
    """Start (c, h*): the rigid fixed-load law at large lam, the dry contact at small lam.

    Rigid: |c| = (pi lam^2/128)^(2/7) (:func:`~softlube.numerics.reduced.rigid.rigid_gap`),
    h* = 4|c|/3 (asymptotics.large_lambda.laws,
    small_deformation.flux_height(0)); dry: c of :func:`dry_contact`, h* = sqrt(2/27) lam^(1/2)
    (asymptotics.small_lambda.hstar_prefactor). In between, log-linear in lam."""
    lam = params.lam
    ac = rigid_gap(lam)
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


def _scalars(sh: Shooter, run: Run):
    params, X = sh.params, sh.X
    c, H = run.c, run.H
    y = run.y[:, -1]
    drag = -y[2] + sh.model.friction_tail(-X, X, c, H, params)
    return c, H, 0.75 * drag, drag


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
        Only the full-Sommerfeld model (the default): the start guess and the stable
        direction are the full model's.

    Raises
    ------
    ConvergenceError
        stiffness, no bracket for h*, no convergence of the h* or c iteration, or the error
        estimate still above tol at rtol = 1e-13.
    """
    if model is not None and model is not FULL_SOMMERFELD:
        raise ValueError(
            f"model must be the full-Sommerfeld model for method='shooting' "
            f"(a baseline for the full model), got {getattr(model, 'name', model)!r}"
        )
    t0 = time.perf_counter()
    if start is None:
        c0, H0 = _guess(params)
    elif isinstance(start, Solution):
        c0, H0 = start.c, start.h_star
    else:
        c0, H0 = (float(v) for v in start)
    sh, run, q, err, integrations = _rtol_rounds(params, c0, H0, tol, max_fev, max_rounds)
    return _solution(params, sh, run, q, err, integrations, time.perf_counter() - t0)


def _rtol_rounds(params: Params, c0: float, H0: float, tol: float, max_fev: int, max_rounds: int):
    """The nested solve at rtol, rtol/10, ... until the estimate (module docstring) is <= tol:
    (shooter, run, scalars, estimate, integrations) of the last round."""
    model = FULL_SOMMERFELD
    X = X_HAT * math.sqrt(max(1.0, abs(c0) + 0.5 * abs(params.beta)))
    # RK45 controls the local error; the global error in (c, h*, mu), and the noise of the
    # residuals as functions of (c, h*), measured 1e2-1e3 times rtol (lam = 2 and 5,
    # alpha = 0.1, beta = 1), so start four decades below tol (noise ~ tol/10, which the
    # stagnation test accepts) and at 1e-7 or below (the load noise at rtol = 1e-6 is 1e-3:
    # the outer Newton on c then wanders)
    rtol = max(min(1e-4 * tol, 1e-7), RTOL_MIN * 10)
    scales = (max(1.0, params.lam / (6.0 * max(abs(c0), 1e-3) ** 1.5)), model.load, 1.0)
    integrations = 0
    prev, err = None, math.inf
    for _ in range(max_rounds + 1):
        sh = Shooter(params, X, rtol, scales, max_fev, tol, model)
        try:
            run = outer_iteration(sh, c0, H0, xtol=rtol)
        finally:
            integrations += sh.integrations
        q = _scalars(sh, run)
        scales = (float(np.max(np.abs(run.y[0]))), model.load, max(abs(q[3]), 1e-300))
        c0, H0 = run.c, run.H
        if prev is not None:
            err = ESTIMATE_SAFETY * max_relative_error(q[:3], prev[:3])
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
    return sh, run, q, err, integrations


def _solution(params, sh, run, q, err, integrations, wall):
    X = sh.X
    c, H, mu, drag = q
    x, y = run.x[::-1], run.y[:, ::-1]  # increasing x
    p = y[0]
    # cumulative integrals from -inf: the states y(x) = int_X^x were accumulated from +X, so
    # int_{-X}^x = y(x) - y(-X)
    model = sh.model
    L_left = model.load_tail(-X, None, c, H, params)[0]
    lift = (y[1] - y[1][0]) + L_left
    shear_cum = (y[7] - y[7][0]) + model.shear_tail(-X, None, c, H, params)
    pres_cum = (y[8] - y[8][0]) + model.pressure_drag_tail(-X, None, c, H, params)
    shear = shear_cum[-1] + model.shear_tail(None, X, c, H, params)
    pres = pres_cum[-1] + model.pressure_drag_tail(None, X, c, H, params)
    load = lift[-1] + model.load_tail(None, X, c, H, params)[0]
    return Solution(
        params=params,
        model=model.name,
        method="shooting",
        x=x.copy(),
        p=p.copy(),
        h=model.film(p, model.surface(x, params), c),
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
    scales = (p_scale, FULL_SOMMERFELD.load, 4.0 * float(start.mu) / 3.0)
    sh = Shooter(params, float(X), rtol, scales, max_fev, rtol)
    run = outer_iteration(sh, c0, H0, xtol=rtol)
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
