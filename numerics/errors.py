"""Exceptions raised by the solvers."""

from __future__ import annotations

import math

__all__ = ["ConvergenceError", "NonUniqueSolutionError"]


class ConvergenceError(RuntimeError):
    """A solve did not converge. Carries its diagnostics.

    Attributes
    ----------
    message : str
        What failed, without the diagnostics appended to ``str(exc)``.
    residual : float
        Max-norm of the discrete residual at the last iterate (NaN where the failing stage
        evaluated none; ``str(exc)`` then leaves it out).
    iterations : int
        Newton iterations spent in the failing stage.
    params : dict
        Parameters (lam, alpha, beta, phase) at which the stage failed (where the
        continuation stopped).
    stage : str
        Which stage failed (e.g. "continuation in beta", "mesh refinement").
    """

    def __init__(
        self,
        message: str,
        *,
        residual: float = float("nan"),
        iterations: int = 0,
        params: dict | None = None,
        stage: str = "",
    ):
        self.message = message
        self.residual = float(residual)
        self.iterations = int(iterations)
        self.params = dict(params or {})
        self.stage = stage
        # a stage that failed before any residual was evaluated (a guard, a budget) has
        # none to report: the diagnostics then leave it out rather than print "nan"
        res = f"residual {self.residual:.3e}; " if math.isfinite(self.residual) else ""
        detail = (
            f"{message} [stage: {stage or 'solve'}; {res}iterations {self.iterations}; "
            f"at {self.params}]"
        )
        super().__init__(detail)

    def diagnostics(self) -> dict:
        return {
            "residual": self.residual,
            "iterations": self.iterations,
            "params": self.params,
            "stage": self.stage,
        }


class NonUniqueSolutionError(ConvergenceError):
    """No isolated steady state: the fixed-parameter Jacobian is singular to machine
    precision along the solution branch (a continuum of steady states, e.g. an open gap
    trapped between sealed films whose pressure the steady equations do not fix).

    Attributes (besides :class:`ConvergenceError`'s)
    ----------
    evidence : dict
        ``sigma_min`` (the two smallest singular values of the Jacobian at the last
        converged point) and ``sigma_max``; ``step`` (how far along the null vector the
        state was moved), ``residual_moved`` (the residual there, still converged),
        ``dc`` and ``dmu`` (how much c and mu moved); ``gap_x`` and ``gap_h`` (where the
        null vector changes the film most, and the film there: the trapped gap).
    """

    def __init__(self, message: str, *, evidence: dict | None = None, **kw):
        self.evidence = dict(evidence or {})
        super().__init__(message, **kw)

    def diagnostics(self) -> dict:
        d = super().diagnostics()
        d["evidence"] = self.evidence
        return d
