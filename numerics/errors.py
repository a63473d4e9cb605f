"""Exceptions raised by the solvers, and the failure status they carry as data."""

from __future__ import annotations

import enum
import math

__all__ = ["ConvergenceError", "NonUniqueSolutionError", "Status"]


class Status(enum.Enum):
    """What failed, as a code (the value is what the failure JSON's ``status`` field holds).

    Control flow and the failure tables read this, never the message text."""

    OTHER = "other"
    """A failure without a more specific code (e.g. raised by code outside the package)."""
    INADMISSIBLE_GUESS = "inadmissible guess"
    """Newton's initial guess closes the film (h <= 0 at a node or midpoint)."""
    SINGULAR_JACOBIAN = "singular Jacobian"
    """A linear solve (Newton step, tangent, bordered system) met a singular matrix."""
    NON_FINITE_STEP = "non-finite step"
    """A Newton step with NaN or infinite entries."""
    LINE_SEARCH = "line search failed"
    """Backtracking cut the Newton step below ``settings.line_search_min``."""
    NEWTON_ITERATIONS = "Newton iterations"
    """Newton did not converge within its iteration limit."""
    NODE_LIMIT = "node limit"
    """An adapted mesh would exceed ``settings.max_nodes``: a smaller step does not help."""
    ITERATION_BUDGET = "iteration budget"
    """The solve's budget of Newton iterations is spent."""
    CONTINUATION_RANGE = "continuation range"
    """A continuation step left the valid parameter range (a runaway, not user input)."""
    CONTINUATION_STALL = "continuation stall"
    """Natural continuation steps shrank below their limit without converging."""
    ARCLENGTH_LOST = "arclength lost"
    """Pseudo-arclength: no step converges (the branch is lost)."""
    ARCLENGTH_RUNAWAY = "arclength runaway"
    """Pseudo-arclength: the branch runs away past the leg's start."""
    ARCLENGTH_STEPS = "arclength steps"
    """Pseudo-arclength: the step limit was reached before the target."""
    ARCLENGTH_LANDING = "arclength landing"
    """Pseudo-arclength: the branch passed the target but the landing solve failed."""
    MESH_REFINEMENT = "mesh refinement"
    """The error estimate did not reach tol within the refinement rounds or node limit."""
    TRUNCATION = "truncation"
    """The far-field truncation error stayed above tol (domain widenings exhausted)."""
    NON_UNIQUE = "non-unique"
    """No isolated steady state (:class:`NonUniqueSolutionError`)."""
    ACTIVE_SET = "active set"
    """Cavitation: the reformation rows' weights and fronts did not settle."""
    MASS_DEFECT = "mass defect"
    """Cavitation: a cavitated zone of the converged state does not conserve mass."""
    REFORMATION_JUMP = "reformation jump"
    """Cavitation: p jumps at a reformation front (a discrete state, not a steady state)."""
    NOT_A_STEADY_STATE = "not a steady state"
    """Cavitation: the zone form of the continuous problem, integrated at the state's (c, h*),
    is not solved by it or has other zones (a discrete artefact, not a steady state)."""
    STIFF = "stiff"
    """Shooting: the explicit integrator's evaluation limit (a stiff film)."""
    NO_BRACKET = "no bracket"
    """Shooting/root finding: no bracket of the root (every h* tried closed the film)."""
    OUTER_ITERATION = "outer iteration"
    """Shooting: the outer iteration on c did not converge."""
    INNER_ITERATION = "inner iteration"
    """Shooting on h* / bracketed root finding did not converge."""
    RTOL_FLOOR = "rtol floor"
    """Shooting: the error estimate stays above tol at the smallest integrator rtol."""
    BVP = "solve_bvp"
    """scipy's solve_bvp failed or did not reach its tolerance."""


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
        Which stage failed (e.g. "continuation in beta", "mesh refinement"): where.
    status : Status
        What failed, as a code: control flow and failure tables read this.
    """

    def __init__(
        self,
        message: str,
        *,
        residual: float = float("nan"),
        iterations: int = 0,
        params: dict | None = None,
        stage: str = "",
        status: Status = Status.OTHER,
    ):
        if not isinstance(status, Status):
            raise TypeError(f"status must be a Status, got {status!r}")
        self.message = message
        self.status = status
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
            "status": self.status.value,
        }


class NonUniqueSolutionError(ConvergenceError):
    """No isolated steady state: the fixed-parameter Jacobian is singular to machine
    precision along the solution branch (a continuum of steady states, e.g. an open gap
    trapped between sealed films whose pressure the steady equations do not fix). Besides
    :class:`ConvergenceError`'s attributes it carries:

    Attributes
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
        kw.setdefault("status", Status.NON_UNIQUE)
        super().__init__(message, **kw)

    def diagnostics(self) -> dict:
        d = super().diagnostics()
        d["evidence"] = self.evidence
        return d
