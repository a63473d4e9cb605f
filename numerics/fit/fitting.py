"""``fit``: contact parameters from a measured Stribeck curve (friction against speed).

Weighted nonlinear least squares on the physical friction coefficient,

    chi2(u) = sum_i ((mu_i - s mu(lam_i(u), alpha(u), beta(u), phase(u)))/sigma_i)^2,

sigma_i the measured standard deviations (``mu_err``; without them sigma_i = 1, the fit is
unweighted and the noise is estimated from the residuals), u the fit variables of the fitted
names (:mod:`softlube.numerics.fit.parametrisation`), each evaluation one continuation line
with exact derivatives (:mod:`softlube.numerics.fit.stribeck`).

chi2 is not convex: friction is non-monotonic in the pattern amplitude, so Stribeck curves of
different (stiffness, amplitude) cross and a local method started off the truth can stop in a
false minimum. The fit therefore runs a global stage first: chi2 on a grid of ``grid`` points
per fitted variable around the guess (offsets :data:`GRID_SPAN` in ln value, the phase and
the logit of 2 nu: the nearest grid point is within 0.23 in ln value of any truth within a
factor 2 of the guess); the grid's local minima (up to ``max_starts``, best first) start a
local polish each (scipy.optimize.least_squares, trust-region reflective, exact Jacobian);
the distinct minima reached are reported with their chi2, and the best is the fit. Where chi2
is lower at an end of the best's Jacobian intervals than at the best (the polish stopped at a
jump of chi2, a fold of the Stribeck curve crossing a measured speed), the polish goes on from
that end (at most ``MAX_ESCAPES`` times).

Intervals: :mod:`softlube.numerics.fit.intervals` (the Jacobian's where its quadratic
prediction holds, the profile likelihood's otherwise). A correlation |r| > 0.95 is a warning.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np
from scipy.optimize import least_squares

from ..errors import ConvergenceError
from ..settings import DEFAULT_SETTINGS, SolverSettings
from . import intervals, summary
from .inputs import check_inputs
from .parametrisation import to_value, to_variable
from .result import FitResult, Minimum
from .stribeck import StribeckModel

__all__ = ["GRID_SPAN", "fit"]

#: the global grid spans +- this in each fit variable (ln value; phase in rad; logit 2 nu)
GRID_SPAN = {"log": 0.46, "phase": 1.0, "poisson": 0.5}
SAME_MINIMUM = 1e-3  # two polished minima closer than this in every fit variable are one
POLISH = {"method": "trf", "ftol": 1e-10, "xtol": 1e-8, "gtol": 1e-10, "max_nfev": 40}
PROFILE_POLISH = {**POLISH, "max_nfev": 10}  # the other variables at one profile point
PROFILE_BUDGET = 120  # line evaluations for all the profile intervals of one fit
MAX_ESCAPES = 3  # re-polishes from a lower Jacobian-interval end (a polish stuck at a jump)


class _Objective:
    """Residuals, Jacobian and chi2 of the data against a StribeckModel."""

    def __init__(self, model: StribeckModel, mu, sigma, weighted: bool):
        self.model, self.mu, self.sigma, self.weighted = model, mu, sigma, weighted
        self.failures = {}
        self._chi2 = {}  # u -> chi2 (the interval checks revisit the escape's points)

    def residuals(self, u):
        ev = self.model.evaluate(u, jacobian=False)
        self.failures.update(dict(ev.failures))
        return (ev.mu - self.mu) / self.sigma  # NaN at a failed point: the step is rejected

    def jacobian(self, u):
        return self.model.evaluate(u).jacobian / self.sigma[:, None]

    def chi2(self, u) -> float:
        key = tuple(float(v) for v in u)
        if key not in self._chi2:
            r = self.residuals(u)
            self._chi2[key] = float(r @ r) if np.all(np.isfinite(r)) else math.inf
        return self._chi2[key]

    def jacobian_ends(self, u):
        """The ends u* +- q C e_j/sqrt(C_jj) of the Jacobian intervals at u (the points the
        interval check evaluates) and the covariance C there."""
        J = self.jacobian(u)
        r = self.residuals(u)
        dof = r.size - u.size
        scale = 1.0 if self.weighted else float(r @ r) / dof
        cov = intervals.covariance(J, scale)
        if not np.all(np.isfinite(cov)):
            return [], cov
        q = intervals.quantile(self.weighted, dof)
        ends = [u + t * cov[:, j] / math.sqrt(cov[j, j]) for j in range(u.size) for t in (-q, q)]
        return ends, cov


def _span(name: str) -> float:
    return GRID_SPAN.get(name, GRID_SPAN["log"])


def _grid(names, u0, points: int):
    offsets = [np.linspace(-_span(n), _span(n), points) if points > 1 else [0.0] for n in names]
    return [u0 + np.array(o) for o in itertools.product(*offsets)], [len(o) for o in offsets]


def _grid_minima(chi2, shape):
    """Indices of the grid's local minima (no lower neighbour, diagonals included), best first."""
    A = np.asarray(chi2).reshape(shape)
    out = []
    for idx in itertools.product(*(range(s) for s in shape)):
        nb = [
            tuple(i + d for i, d in zip(idx, ds, strict=True))
            for ds in itertools.product((-1, 0, 1), repeat=len(shape))
            if any(ds)
        ]
        nb = [k for k in nb if all(0 <= i < s for i, s in zip(k, shape, strict=True))]
        if np.isfinite(A[idx]) and all(A[idx] <= A[k] for k in nb):
            out.append(int(np.ravel_multi_index(idx, shape)))
    return sorted(out, key=lambda i: chi2[i])


def _polish(obj: _Objective, u0, fixed=None):
    """least_squares from u0; ``fixed`` = (j, value) holds variable j (the profile)."""
    if fixed is None:
        return least_squares(obj.residuals, u0, jac=obj.jacobian, **POLISH)
    j, value = fixed
    keep = [k for k in range(u0.size) if k != j]
    options = PROFILE_POLISH

    def full(v):
        u = np.empty(u0.size)
        u[keep], u[j] = v, value
        return u

    return least_squares(
        lambda v: obj.residuals(full(v)),
        u0[keep],
        jac=lambda v: obj.jacobian(full(v))[:, keep],
        **options,
    )


def _distinct(results, names):
    """Cluster the polished results into distinct minima, best first."""
    minima = []
    for res in sorted(results, key=lambda r: r.cost):
        for m in minima:
            if np.max(np.abs(m["u"] - res.x)) <= SAME_MINIMUM:
                m["starts"] += 1
                break
        else:
            minima.append({"u": res.x, "chi2": 2 * res.cost, "starts": 1, "ok": res.status > 0})
    return [
        Minimum(
            values={n: to_value(n, float(ui)) for n, ui in zip(names, m["u"], strict=True)},
            chi2=float(m["chi2"]),
            starts=m["starts"],
            converged=bool(m["ok"]),
        )
        for m in minima
    ]


def fit(
    speeds,
    mu,
    contact,
    fit,
    mu_err=None,
    model: str = "full",
    *,
    tol: float = 1e-7,
    grid: int = 3,
    max_starts: int = 3,
    settings: SolverSettings = DEFAULT_SETTINGS,
) -> FitResult:
    """Fit the named contact values to a measured Stribeck curve (module docstring).

    Parameters
    ----------
    speeds, mu : array-like, shape (n,)
        Sliding speeds [m/s] (> 0) and measured friction coefficients F/L.
    contact : mapping or :class:`~softlube.numerics.physical.Contact`
        The contact in SI units (radius, load, viscosity, thickness, shear_modulus,
        poisson, amplitude, wavelength, phase); the fitted names' values are the guesses.
    fit : sequence of str
        The names to fit.
    mu_err : array-like, optional
        One standard deviation of each mu; without it the fit is unweighted.
    model : {"full", "cavitation"}
        "cavitation" is refused (ValueError): its exact sensitivities, the fit's Jacobian,
        are not implemented.
    tol : float
        tol of every solve.
    grid, max_starts : int
        Grid points per fitted variable of the global stage, and local polishes started
        from its minima.

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        Bad input (one line naming it), or names the model cannot separate (naming what is
        identifiable), before any solve.
    ConvergenceError
        A point of the data fails at the optimum.
    """
    t0 = time.perf_counter()
    data = check_inputs(speeds, mu, contact, fit, mu_err, model, grid, max_starts)
    names, values = data.names, data.values
    sigma = data.mu_err if data.weighted else np.ones(data.mu.size)
    line = StribeckModel(data.speeds, values, names, model=model, tol=tol, settings=settings)
    obj = _Objective(line, data.mu, sigma, data.weighted)
    u0 = np.array([to_variable(n, values[n]) for n in names])
    points, shape = _grid(names, u0, grid)
    chi2_grid = [obj.chi2(u) for u in points]
    starts = _grid_minima(chi2_grid, shape)[:max_starts]
    if not starts:
        raise ConvergenceError(
            "every start of the global stage has a failed point: "
            + "; ".join(f"speed {v:g}: {m}" for v, m in sorted(obj.failures.items())),
            stage="fit: global stage",
        )
    results = [_polish(obj, points[i]) for i in starts]
    best = _escape(obj, results)
    minima = _distinct(results, names)
    u = best.x
    ev = line.evaluate(u)
    if ev.failures:
        raise ConvergenceError(
            "points fail at the optimum: " + "; ".join(f"speed {v:g}: {m}" for v, m in ev.failures),
            stage="fit: optimum",
        )
    return _record(data, obj, line, u, best, minima, chi2_grid, shape, t0, tol)


def _escape(obj, results: list):
    """The best of ``results``; where chi2 is lower at an end of its Jacobian intervals (a
    polish stopped at a jump of chi2) the polish goes on from there, at most MAX_ESCAPES
    times. Each further polish is appended to ``results``."""
    best = min(results, key=lambda r: r.cost)
    for _ in range(MAX_ESCAPES):
        ends, _ = obj.jacobian_ends(best.x)
        lower = min(ends, key=obj.chi2, default=None)
        if lower is None or not obj.chi2(lower) < 2 * best.cost:
            break
        res = _polish(obj, lower)
        results.append(res)
        if not res.cost < best.cost:
            break
        best = res
    return best


def _record(data, obj, line, u, best, minima, chi2_grid, shape, t0, tol) -> FitResult:
    names = data.names
    ev = line.evaluate(u)
    r = obj.residuals(u)
    chi2 = float(r @ r)
    dof = data.mu.size - len(names)
    scale = chi2 / dof if not data.weighted else 1.0
    Jw = ev.jacobian / obj.sigma[:, None]
    cov = intervals.covariance(Jw, scale)

    spent0 = line.evaluations

    def profile_at(j, value, guess):
        if line.evaluations - spent0 > PROFILE_BUDGET:
            raise intervals.ProfileBudget
        if len(names) == 1:
            return obj.chi2(np.array([value]))
        return 2 * _polish(obj, guess, fixed=(j, value)).cost

    fitted, warnings = summary.fitted_values(
        names, u, cov, intervals.quantile(data.weighted, dof), scale, chi2, obj.chi2, profile_at
    )
    converged = bool(best.status > 0) and summary.is_minimum(fitted)
    correlation, more = summary.diagnostics(data, ev, cov, fitted, minima, scale)
    return FitResult(
        fitted=fitted,
        chi2=chi2,
        dof=dof,
        reduced_chi2=chi2 / dof if dof > 0 else math.nan,
        correlation=correlation,
        converged=converged,
        iterations=int(best.njev or 0),
        wall_s=time.perf_counter() - t0,
        points=summary.points(data, ev),
        weighted=data.weighted,
        minima=tuple(minima),
        global_stage={
            "points_per_variable": list(shape),
            "span": {n: _span(n) for n in names},
            "chi2": [float(c) for c in chi2_grid],
            "polished_starts": sum(m.starts for m in minima),
        },
        warnings=tuple(warnings + more),
        model=line.model,
        tol=tol,
        contact=line.values_at(u),
        evaluations=line.evaluations,
        solves=line.solves,
        failures=tuple(sorted(obj.failures.items())),
    )
