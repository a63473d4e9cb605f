"""The record a fit returns: fitted values with their intervals, the goodness of fit, the
minima the global stage found, and every point of the data against the model."""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["FitResult", "FittedValue", "Minimum"]


@dataclass(frozen=True)
class FittedValue:
    """One fitted contact value (SI units).

    ``stderr`` is the standard error of the value (the delta method through the fit
    variable); ``ci95`` the 95% interval, from the Jacobian at the optimum in the fit
    variable (ln value; the phase itself; the logit of 2 nu) mapped back, or from the
    profile likelihood where the Jacobian interval is not trusted (``interval`` says which:
    "jacobian", "profile", "profile (budget spent)" with the unreached ends None, or
    "jacobian (not at a minimum)" where chi2 is lower at a Jacobian end than at the optimum;
    ``quadratic_ratio`` is the measured Delta chi2 at the Jacobian interval's ends over the
    quadratic prediction, low end and high end, 1 for a linear model)."""

    name: str
    value: float
    stderr: float
    ci95: tuple
    interval: str
    quadratic_ratio: tuple

    def to_dict(self) -> dict:
        return {
            "value": self.value,
            "stderr": self.stderr,
            "ci95": list(self.ci95),
            "interval": self.interval,
            "quadratic_ratio": list(self.quadratic_ratio),
        }


@dataclass(frozen=True)
class Minimum:
    """A distinct local minimum of chi2 reached by the local polish: the fitted values, its
    chi2 and how many starts ended there."""

    values: dict
    chi2: float
    starts: int
    converged: bool

    def to_dict(self) -> dict:
        return {
            "values": dict(self.values),
            "chi2": self.chi2,
            "starts": self.starts,
            "converged": self.converged,
        }


@dataclass(frozen=True)
class FitResult:
    """A weighted (``mu_err`` given) or unweighted nonlinear least-squares fit of a
    Stribeck curve.

    Attributes
    ----------
    fitted : dict of name -> FittedValue
    chi2, dof, reduced_chi2 : float, int, float
        sum of squared (normalised, when weighted) residuals, points minus fitted names,
        chi2/dof.
    correlation : dict of name -> dict of name -> float
        Correlation matrix of the fitted values at the optimum (Jacobian).
    converged : bool
        The local polish of the best minimum stopped on a tolerance (not on its budget).
    iterations : int
        Jacobian evaluations of that polish.
    wall_s : float
    points : tuple of dict
        speed, mu (data), mu_model, residual (mu - mu_model), mu_err and
        normalised_residual (residual/mu_err) when weighted, error_estimate (the solve's
        relative estimate of mu_model).
    weighted : bool
    minima : tuple of Minimum
        The distinct minima the global stage's starts reached, best first.
    global_stage : dict
        The grid of starts (offsets in each fit variable), its size and its chi2 values.
    warnings : tuple of str
    model, tol : str, float
    contact : dict
        The contact at the optimum (SI names).
    evaluations, solves : int
        Line evaluations (each one continuation line and one bordered solve per point and
        parameter) and solves spent in all.
    failures : tuple
        (speed, message) of every point that failed at some trial parameters (those
        evaluations were rejected, never used as data); the optimum has none.
    """

    fitted: dict
    chi2: float
    dof: int
    reduced_chi2: float
    correlation: dict
    converged: bool
    iterations: int
    wall_s: float
    points: tuple
    weighted: bool
    minima: tuple
    global_stage: dict = field(repr=False)
    warnings: tuple = ()
    model: str = "full"
    tol: float = 1e-7
    contact: dict = field(default_factory=dict, repr=False)
    evaluations: int = 0
    solves: int = 0
    failures: tuple = ()

    def to_dict(self) -> dict:
        """The JSON record of ``softlube fit --json``."""
        return {
            "fitted": {k: v.to_dict() for k, v in self.fitted.items()},
            "chi2": self.chi2,
            "dof": self.dof,
            "reduced_chi2": self.reduced_chi2,
            "correlation": self.correlation,
            "converged": self.converged,
            "iterations": self.iterations,
            "wall_s": self.wall_s,
            "points": [dict(p) for p in self.points],
            "weighted": self.weighted,
            "minima": [m.to_dict() for m in self.minima],
            "global_stage": self.global_stage,
            "warnings": list(self.warnings),
            "model": self.model,
            "tol": self.tol,
            "contact": dict(self.contact),
            "evaluations": self.evaluations,
            "solves": self.solves,
            "failures": [list(f) for f in self.failures],
        }
