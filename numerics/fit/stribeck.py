"""The model of a measured Stribeck curve: friction at each speed and its exact derivatives
in the fit variables, from one continuation line.

At fit variables u (:mod:`softlube.numerics.fit.parametrisation`) the contact has groups
s = ell/(2R), lam_i = (lam/v) v_i, alpha, beta, phase, and

    mu_i(u) = s mu(lam_i, alpha, beta, phase),
    d mu_i/d u_j = mu_i d ln s/d u_j + s [lam_i mu_lam d ln lam/d u_j
                   + alpha mu_alpha d ln alpha/d u_j + beta mu_beta d ln beta/d u_j
                   + mu_phase d phase/d u_j],

mu_theta the exact sensitivities of each solution
(:meth:`~softlube.numerics.solution.Solution.sensitivities`, one bordered solve per
point). The speeds are one continuation line: solved from the fastest (where the solver's
own path starts) to the slowest, each from its neighbour's solution. A point that fails is
retried from the other side of the line (from the nearest slower solution, then from the
solver's own start); a point that still fails is reported (``failures``) and its value is
NaN, never dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConvergenceError
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solve import solve
from .parametrisation import group_jacobian, groups, to_value

__all__ = ["LineEvaluation", "StribeckModel"]


@dataclass(frozen=True)
class LineEvaluation:
    """The model at one u: ``mu`` (physical friction coefficient per speed, NaN where a point
    failed), ``jacobian`` (d mu/d u, shape (n, m), NaN rows where failed; None when not asked for), ``params`` and
    ``solutions`` per speed (None where failed), ``failures`` ((speed, message) pairs),
    ``error_estimates`` (each solve's relative estimate, NaN where failed)."""

    mu: np.ndarray
    jacobian: np.ndarray | None
    params: tuple
    solutions: tuple
    failures: tuple
    error_estimates: np.ndarray


class StribeckModel:
    """Friction against speed for the contact ``values`` (SI names) with ``names`` fitted."""

    def __init__(
        self,
        speeds,
        values: dict,
        names,
        *,
        model: str = "full",
        tol: float = 1e-6,
        settings: SolverSettings = DEFAULT_SETTINGS,
    ):
        self.speeds = np.asarray(speeds, dtype=float)
        self.values = dict(values)
        self.names = tuple(names)
        self.model, self.tol, self.settings = model, tol, settings
        self.evaluations = self.solves = 0
        self._last = None

    def values_at(self, u) -> dict:
        """The contact values with the fitted names at the variables u."""
        out = dict(self.values)
        for name, ui in zip(self.names, u, strict=True):
            out[name] = to_value(name, float(ui))
        return out

    def _solve(self, p: Params, start):
        self.solves += 1
        if self.model == "full":
            return solve(p, tol=self.tol, start=start, settings=self.settings)
        return solve(p, tol=self.tol, model=self.model, settings=self.settings)

    def _line(self, params):
        """Solutions along the line (None where a point failed twice) and the failures."""
        order = np.argsort([-p.lam for p in params])  # fast to slow
        sols, errors = [None] * len(params), {}
        prev = None
        for i in order:
            try:
                sols[i] = prev = self._solve(params[i], prev)
            except ConvergenceError as exc:
                errors[i] = exc
        for i in sorted(errors, key=lambda k: params[k].lam):  # the other side: slow to fast
            slower = [k for k in order if sols[k] is not None and params[k].lam < params[i].lam]
            for start in ([sols[slower[0]]] if slower else []) + [None]:
                try:
                    sols[i] = self._solve(params[i], start)
                    break
                except ConvergenceError as exc:
                    errors[i] = exc
        failures = tuple(
            (float(self.speeds[i]), f"{errors[i].stage}: {errors[i].message}")
            for i in sorted(errors)
            if sols[i] is None
        )
        return sols, failures

    def evaluate(self, u, jacobian: bool = True) -> LineEvaluation:
        """The model at u and, with ``jacobian``, its derivatives (the last evaluation is
        cached; its Jacobian is added when asked for later)."""
        key = tuple(float(v) for v in u)
        if self._last is not None and self._last[0] == key:
            ev = self._last[1]
            if jacobian and ev.jacobian is None:
                ev = self._with_jacobian(ev, self.values_at(u))
                self._last = (key, ev)
            return ev
        self.evaluations += 1
        vals = self.values_at(u)
        g = groups(vals)
        params = tuple(
            Params(g["lam_per_speed"] * v, g["alpha"], g["beta"], g["phase"]) for v in self.speeds
        )
        sols, failures = self._line(params)
        mu = np.array([np.nan if sol is None else g["s"] * sol.mu for sol in sols])
        est = np.array([np.nan if sol is None else sol.error_estimate for sol in sols])
        ev = LineEvaluation(mu, None, params, tuple(sols), failures, est)
        if jacobian:
            ev = self._with_jacobian(ev, vals)
        self._last = (key, ev)
        return ev

    def _with_jacobian(self, ev: LineEvaluation, vals: dict) -> LineEvaluation:
        """``ev`` with d mu/d u (a point whose sensitivities fail becomes a failure)."""
        g = groups(vals)
        G = group_jacobian(self.names, vals)
        mu = ev.mu.copy()
        jac = np.full((mu.size, len(self.names)), np.nan)
        failed = dict(ev.failures)
        for i, (sol, p) in enumerate(zip(ev.solutions, ev.params, strict=True)):
            if sol is None:
                continue
            try:
                S = sol.sensitivities(estimate=False)
            except ConvergenceError as exc:  # a singular Jacobian: no derivative there
                failed[float(self.speeds[i])] = f"sensitivities: {exc.message}"
                mu[i] = np.nan
                continue
            dmu = np.array(
                [
                    p.lam * S.value("mu", "lam"),
                    p.alpha * S.value("mu", "alpha"),
                    p.beta * S.value("mu", "beta"),
                    S.value("mu", "phase"),
                ]
            )
            jac[i] = mu[i] * G[0] + g["s"] * (dmu @ G[1:])
        return LineEvaluation(
            mu, jac, ev.params, ev.solutions, tuple(sorted(failed.items())), ev.error_estimates
        )
