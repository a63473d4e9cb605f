"""Exceptions raised by the solvers."""

from __future__ import annotations

__all__ = ["ConvergenceError"]


class ConvergenceError(RuntimeError):
    """A solve did not converge. Carries its diagnostics.

    Attributes
    ----------
    message : str
        What failed, without the diagnostics appended to ``str(exc)``.
    residual : float
        Max-norm of the discrete residual at the last iterate.
    iterations : int
        Newton iterations spent in the failing stage.
    params : dict
        Parameters (lam, alpha, beta, phase) at which the stage failed (where the
        continuation stopped).
    stage : str
        Which stage failed (e.g. "continuation in beta", "mesh refinement").
    """

    def __init__(self, message: str, *, residual: float = float("nan"), iterations: int = 0,
                 params: dict | None = None, stage: str = ""):
        self.message = message
        self.residual = float(residual)
        self.iterations = int(iterations)
        self.params = dict(params or {})
        self.stage = stage
        detail = (f"{message} [stage: {stage or 'solve'}; residual {self.residual:.3e}; "
                  f"iterations {self.iterations}; at {self.params}]")
        super().__init__(detail)

    def diagnostics(self) -> dict:
        return {"residual": self.residual, "iterations": self.iterations,
                "params": self.params, "stage": self.stage}
