"""The nested iterations of the shooting baseline (:mod:`softlube.numerics.crosscheck.shooting`).

:class:`Shooter` integrates the model from x = +X down to x = -X (the stable direction)
with RK45 at (c, h*): the state y = (p, int p, wall drag, dp/dh*, dp/dc, the load's
sensitivities, shear, pressure projection), each accumulated from +X, with the model's
film and flux laws, drag integrands and surface. :func:`inner_iteration` shoots on h* at fixed c
(p(-X) = T(-X), Newton inside a bracket), :func:`outer_iteration` on c for the load (Newton with the
total derivative, bracketed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..errors import ConvergenceError, Status
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params

__all__ = [
    "MAX_FEV",
    "MAX_INNER",
    "MAX_OUTER",
    "Run",
    "Shooter",
    "inner_iteration",
    "outer_iteration",
]

MAX_FEV = 300_000  # right-hand-side evaluations per integration before "stiff"
MAX_INNER, MAX_OUTER = 40, 40


class _Stiff(Exception):
    """Internal: the evaluation budget of one integration ran out."""


@dataclass(frozen=True)
class Run:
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


class Shooter:
    """Integrations of the full model for one (params, X, rtol)."""

    def __init__(
        self,
        params: Params,
        X: float,
        rtol: float,
        scales,
        max_fev: int,
        tol: float,
        model: Model = FULL_SOMMERFELD,
    ):
        self.params, self.X, self.rtol, self.max_fev, self.tol = params, X, rtol, max_fev, tol
        self.model = model
        # error control on p, the load integral and the wall drag only; the sensitivities and
        # the cylinder-form parts ride along (atol = inf removes them from the error norm)
        ps, ls, ds = scales
        self.atol = np.array([rtol * ps, rtol * ls, rtol * ds] + [np.inf] * 6)
        self.nfev_total = 0
        self.integrations = 0
        self.max_rate = 0.0

    def _rhs(self, c: float, H: float):
        params, model = self.params, self.model
        film, flux, surface, slope = model.film, model.flux, model.surface, model.surface_slope
        wall_drag, shear_drag = model.wall_drag, model.shear_drag
        count = [0]
        max_fev = self.max_fev

        def f(x, y):
            count[0] += 1
            if count[0] > max_fev:
                raise _Stiff
            p, sh, sc = y[0], y[3], y[4]
            h = film(p, surface(x, params), c)
            F, Fh, FH = flux(h, H, params)
            return np.array(
                [
                    F,
                    p,
                    wall_drag(h, H, params),
                    Fh * sh + FH,
                    Fh * (sc - 1.0),
                    sh,
                    sc,
                    shear_drag(h, H, params),
                    -slope(x, params) * p,
                ]
            )

        return f, count

    def run(self, c: float, H: float) -> Run:
        params, X, model = self.params, self.X, self.model
        T, Tc, Th = model.pressure_tail(X, c, H, params)
        y0 = np.array([T, 0.0, 0.0, Th, Tc, 0.0, 0.0, 0.0, 0.0])
        f, count = self._rhs(c, H)
        floor = 1e-4 * H

        def closed(x, y):  # the film closes: a blow-up of the backward integration
            return model.film(y[0], model.surface(x, params), c) - floor

        closed.terminal = True
        if not model.film(T, model.surface(X, params), c) > floor:
            return Run(c, H, blowup=True)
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
            return Run(c, H, blowup=True, nfev=sol.nfev)
        x, y = sol.t, sol.y
        h = model.film(y[0], model.surface(x, params), c)
        rate = model.flux(h, H, params)[1]  # the growth rate dF/dh of a perturbation
        self.max_rate = max(self.max_rate, float(np.max(np.abs(rate))))
        TL, TLc, TLh = model.pressure_tail(-X, c, H, params)
        W, Wc, Wh = model.load_tail(-X, X, c, H, params)
        pe = y[:, -1]
        return Run(
            c,
            H,
            blowup=False,
            x=x,
            y=y,
            r1=pe[0] - TL,
            r1_H=pe[3] - TLh,
            r1_c=pe[4] - TLc,
            r2=-pe[1] + W - model.load,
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


def inner_iteration(sh: Shooter, c: float, H0: float, xtol: float) -> Run:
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


def outer_iteration(sh: Shooter, c0: float, H0: float, xtol: float) -> Run:
    """Newton on c for the load, each iterate shot on h* (bracketed: the load grows with c)."""
    lo, hi = -math.inf, math.inf
    c, H = c0, H0
    scale = max(1.0, abs(c0))
    prev_step = math.inf
    for _ in range(MAX_OUTER):
        run = inner_iteration(sh, c, H, xtol)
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
