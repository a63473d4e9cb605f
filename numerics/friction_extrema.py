"""The critical amplitude beta_c (the peak of mu(beta)) and beta_0 (mu(beta_0) = mu(0)) by
Newton on the exact sensitivities.

At fixed (lam, alpha, phase) friction is non-monotonic in the pattern amplitude: mu(beta)
rises, peaks where

    g(beta) = d mu/d beta = 0                          (the critical beta, beta_c),

then falls below the smooth value mu0 = mu(0) where

    f(beta) = mu(beta) - mu0 = 0                       (beta_0).

Both roots are found by Newton's method with exact first derivatives
(:meth:`~softlube.numerics.solution.Solution.sensitivities`): for beta_0, f' = d mu/d beta
exactly; for beta_c, g' = d^2 mu/d beta^2 is the difference quotient of the exact g at the
last two iterates (the secant method on the exact g: order 1.6, no extra solve). Each
iterate is safeguarded by the bracket (a step leaving it, or not shrinking the residual,
is replaced by bisection), and each solve starts from the nearest solved amplitude.

Error estimate of a root r of a function q with estimated absolute error e_q (the solve's
error estimate of mu, or the sensitivity's of d mu/d beta, each within the solve's tol):

    err(r) = e_q(r)/|q'(r)| + e_q0/|q'(r)| + |last Newton step|,

e_q0 the error of mu0 (beta_0 only): the root of q +- e_q moves by e_q/|q'|. The
iteration stops when the step is below a tenth of that, so the last term is small.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ConvergenceError
from .params import Params
from .solve import solve

__all__ = ["FrictionRoot", "beta_smooth_again", "critical_beta"]

MAX_ITERATIONS = 30


@dataclass(frozen=True)
class FrictionRoot:
    """A root in beta of q(beta) at fixed (lam, alpha, phase).

    Attributes
    ----------
    kind : str
        "critical" (q = d mu/d beta: the peak of mu) or "smooth_again" (q = mu - mu0).
    lam, alpha, phase : float
    beta, error : float
        The root and its estimated absolute error (module docstring).
    mu, mu_error : float
        mu at the root and its absolute error estimate.
    slope : float
        q'(beta) at the root: d^2 mu/d beta^2 (critical) or d mu/d beta (smooth_again).
    mu0 : float
        The smooth value mu(0) (smooth_again; NaN for critical).
    iterations, solves : int
        Newton iterations and solves spent (the bracket's ends included).
    tol : float
        tol of every solve.
    history : tuple of (beta, q) pairs
        The iterates.
    """

    kind: str
    lam: float
    alpha: float
    phase: float
    beta: float
    error: float
    mu: float
    mu_error: float
    slope: float
    mu0: float
    iterations: int
    solves: int
    tol: float
    history: tuple

    def to_dict(self) -> dict:
        d = {k: getattr(self, k) for k in self.__dataclass_fields__ if k != "history"}
        d["history"] = [list(h) for h in self.history]
        return d


class _Line:
    """Solves along beta at fixed (lam, alpha, phase), each started from the nearest one."""

    def __init__(self, lam, alpha, phase, tol):
        self.lam, self.alpha, self.phase, self.tol = lam, alpha, phase, tol
        self.solutions = {}

    def __call__(self, beta: float):
        """(solution, sensitivities) at beta."""
        if beta not in self.solutions:
            near = min(self.solutions, key=lambda b: abs(b - beta), default=None)
            start = None if near is None else self.solutions[near][0]
            s = solve(Params(self.lam, self.alpha, beta, self.phase), tol=self.tol, start=start)
            self.solutions[beta] = (s, s.sensitivities())
        return self.solutions[beta]


def _safeguarded_root(q, lo, hi, step_tol):
    """Root of q in [lo, hi] (q(lo), q(hi) of opposite signs) by Newton/secant steps
    q -> (value, error, derivative or None), bisection where a step leaves the bracket
    or does not halve |q|. Returns (root, value, error, slope, last step, history)."""
    qlo, qhi = q(lo)[0], q(hi)[0]
    if not qlo * qhi < 0:
        raise ValueError(f"the bracket [{lo:g}, {hi:g}] does not change sign: q = {qlo:g}, {qhi:g}")
    history = [(lo, qlo), (hi, qhi)]
    # start at the secant root of the bracket
    prev, qprev = (lo, qlo) if abs(qlo) < abs(qhi) else (hi, qhi)
    x = lo - qlo * (hi - lo) / (qhi - qlo)
    for _ in range(MAX_ITERATIONS):
        qx, ex, dx = q(x)
        history.append((x, qx))
        if qx * qlo > 0:
            lo, qlo = x, qx
        else:
            hi, qhi = x, qx
        slope = dx if dx is not None else (qx - qprev) / (x - prev)
        new = x - qx / slope if slope != 0 and math.isfinite(slope) else math.nan
        if not (lo < new < hi) or (abs(qx) > 0.5 * abs(qprev) and len(history) > 3):
            new = 0.5 * (lo + hi)
        step = abs(new - x)
        if step <= step_tol(ex, slope) or hi - lo <= step_tol(ex, slope):
            return x, qx, ex, slope, step, tuple(history)
        prev, qprev, x = x, qx, new
    raise ConvergenceError(
        f"root of q in beta did not converge in {MAX_ITERATIONS} iterations "
        f"(bracket [{lo:.6g}, {hi:.6g}])",
        stage="friction root",
    )


def critical_beta(
    lam: float, alpha: float, bracket: tuple, *, phase: float = 0.0, tol: float = 1e-10
) -> FrictionRoot:
    """beta_c in ``bracket`` = (lo, hi), where d mu/d beta > 0 at lo and < 0 at hi
    (module docstring). Raises ValueError when d mu/d beta does not change sign there."""
    line = _Line(lam, alpha, phase, tol)

    def g(beta):
        S = line(beta)[1]
        return S.value("mu", "beta"), S.error("mu", "beta"), None

    def step_tol(e, slope):
        return 0.1 * e / abs(slope)

    b, _, e, slope, step, hist = _safeguarded_root(
        g, float(bracket[0]), float(bracket[1]), step_tol
    )
    s, _ = line(b)
    return FrictionRoot(
        kind="critical",
        lam=lam,
        alpha=alpha,
        phase=phase,
        beta=b,
        error=e / abs(slope) + step,
        mu=s.mu,
        mu_error=s.error_estimate * s.mu,
        slope=slope,
        mu0=math.nan,
        iterations=len(hist) - 2,
        solves=len(line.solutions),
        tol=tol,
        history=hist,
    )


def beta_smooth_again(
    lam: float, alpha: float, bracket: tuple, *, phase: float = 0.0, tol: float = 1e-10
) -> FrictionRoot:
    """beta_0 in ``bracket`` = (lo, hi), where mu > mu0 at lo and mu < mu0 at hi
    (module docstring). Raises ValueError when mu - mu0 does not change sign there."""
    line = _Line(lam, alpha, phase, tol)
    s0 = solve(Params(lam, alpha, 0.0, phase), tol=tol)
    mu0, e0 = s0.mu, s0.error_estimate * s0.mu

    def f(beta):
        s, S = line(beta)
        return s.mu - mu0, s.error_estimate * s.mu + e0, S.value("mu", "beta")

    def step_tol(e, slope):
        return 0.1 * e / abs(slope)

    b, _, e, slope, step, hist = _safeguarded_root(
        f, float(bracket[0]), float(bracket[1]), step_tol
    )
    s, _ = line(b)
    return FrictionRoot(
        kind="smooth_again",
        lam=lam,
        alpha=alpha,
        phase=phase,
        beta=b,
        error=e / abs(slope) + step,
        mu=s.mu,
        mu_error=s.error_estimate * s.mu,
        slope=slope,
        mu0=mu0,
        iterations=len(hist) - 2,
        solves=len(line.solutions) + 1,
        tol=tol,
        history=hist,
    )
