"""What a fit reports beside its optimum: each fitted value with its interval, the
correlations, the warnings (strong correlation, no weights, several minima, a model
discontinuity, a fold of the Stribeck curve) and the data against the model."""

from __future__ import annotations

import itertools
import math

import numpy as np

from . import intervals
from .parametrisation import to_value, value_derivative
from .result import FittedValue

__all__ = ["STRONG_CORRELATION", "diagnostics", "fitted_values", "is_minimum", "points"]

STRONG_CORRELATION = 0.95


def fitted_values(names, u, cov, q, scale, chi2, chi2_at, profile_at):
    """({name: FittedValue}, warnings): each interval by :func:`intervals.interval`."""
    fitted, warnings = {}, []
    for j, name in enumerate(names):
        if not np.all(np.isfinite(cov)):
            lo, hi, kind, ratios = math.nan, math.nan, "none", (math.nan, math.nan)
            warnings.append(f"{name}: singular Jacobian at the optimum, no interval")
        else:
            lo, hi, kind, ratios = intervals.interval(
                j, u, cov, q, scale, chi2, chi2_at, profile_at
            )
        sd = math.sqrt(cov[j, j]) if np.isfinite(cov[j, j]) else math.nan
        fitted[name] = FittedValue(
            name=name,
            value=to_value(name, float(u[j])),
            stderr=value_derivative(name, float(u[j])) * sd,
            ci95=tuple(
                None if v is None or not math.isfinite(v) else to_value(name, v) for v in (lo, hi)
            ),
            interval=kind,
            quadratic_ratio=tuple(float(x) for x in ratios),
        )
    return fitted, warnings


def is_minimum(fitted) -> bool:
    """False when chi2 is lower at an end of a Jacobian interval than at the optimum."""
    return not any(r < 0 for f in fitted.values() for r in f.quadratic_ratio)


def diagnostics(data, ev, cov, fitted, minima, scale):
    """(correlation {a: {b: r}}, warnings)."""
    names = data.names
    warnings = []
    if not is_minimum(fitted):
        warnings.append(
            "chi2 is lower at an end of a Jacobian interval than at the optimum: the polish "
            "stopped at a discontinuity of the model, not at a minimum (a fold of the "
            "Stribeck curve crossing a measured speed)"
        )
    folds = [
        float(v)
        for v, s in zip(data.speeds, ev.solutions, strict=True)
        if s is not None and s.path is not None and s.path.folds
    ]
    if folds:
        warnings.append(
            "the model's Stribeck curve passes a fold (two steady states) at speed "
            + ", ".join(f"{v:.4g}" for v in folds)
            + " m/s: the points slower than a fold are on the branch reached by decreasing "
            "the speed"
        )
    sd = np.sqrt(np.diag(cov))
    corr = cov / np.outer(sd, sd)
    correlation = {
        a: {b: float(corr[i, k]) for k, b in enumerate(names)} for i, a in enumerate(names)
    }
    for i, k in itertools.combinations(range(len(names)), 2):
        if abs(corr[i, k]) > STRONG_CORRELATION:
            warnings.append(
                f"{names[i]} and {names[k]} are strongly correlated (r = {corr[i, k]:+.3f}): "
                "the data constrain a combination of them better than either"
            )
    if not data.weighted:
        warnings.append(
            "no mu_err: unweighted fit; the noise is estimated from the residuals "
            f"(standard deviation {math.sqrt(scale):.3g}) and the intervals use Student's t"
        )
    if len(minima) > 1:
        warnings.append(
            f"{len(minima)} distinct minima (chi2 "
            + ", ".join(f"{m.chi2:.4g}" for m in minima)
            + "): the best is reported"
        )
    return correlation, warnings


def points(data, ev) -> tuple:
    """One dict per speed: speed, mu, mu_model, residual (mu - mu_model), error_estimate,
    and mu_err and normalised_residual when weighted."""
    out = []
    for i, v in enumerate(data.speeds):
        row = {
            "speed": float(v),
            "mu": float(data.mu[i]),
            "mu_model": float(ev.mu[i]),
            "residual": float(data.mu[i] - ev.mu[i]),
            "error_estimate": float(ev.error_estimates[i]),
        }
        if data.weighted:
            row["mu_err"] = float(data.mu_err[i])
            row["normalised_residual"] = row["residual"] / row["mu_err"]
        out.append(row)
    return tuple(out)
