"""Least-squares fits with standard errors: the one slope helper of checks and tests.

``fit_slope(x, y)`` fits log y = a + s log x (``log_x``/``log_y`` switch either axis to
linear, e.g. log y against k for an exponential rate) by ordinary least squares and returns
the slope s with its standard error

    se(s) = sqrt( sum r_i^2 / (n - 2) / sum (u_i - mean u)^2 ),   u = log x, r = residuals,

the window (min x, max x) and the points. ``fit_series(x, y, exponents)`` fits
y = sum_j a_j x^q_j (e.g. a leading constant plus a fitted first correction) with the
standard error of every coefficient. With two points (or as many points as coefficients)
the fit is exact and the standard error is reported as 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SeriesFit", "SlopeFit", "fit_series", "fit_slope", "local_slopes", "rate_tolerance"]


@dataclass(frozen=True)
class SlopeFit:
    """Result of :func:`fit_slope`: y ~ exp(intercept) x^slope (for log-log)."""

    slope: float
    stderr: float
    intercept: float
    intercept_stderr: float
    window: tuple[float, float]
    x: tuple[float, ...]
    y: tuple[float, ...]
    log_x: bool
    log_y: bool
    max_residual: float
    x_label: str = "x"
    y_label: str = "y"

    @property
    def prefactor(self) -> float:
        """exp(intercept) for a log-y fit (the K of y = K x^s), else the intercept."""
        return math.exp(self.intercept) if self.log_y else self.intercept

    def to_dict(self) -> dict:
        return {
            "slope": self.slope,
            "stderr": self.stderr,
            "intercept": self.intercept,
            "intercept_stderr": self.intercept_stderr,
            "prefactor": self.prefactor,
            "window": list(self.window),
            "x": list(self.x),
            "y": list(self.y),
            "log_x": self.log_x,
            "log_y": self.log_y,
            "max_residual": self.max_residual,
            "x_label": self.x_label,
            "y_label": self.y_label,
        }


def _as_arrays(x, y):
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"x and y must be 1-d of equal length, got {x.shape} and {y.shape}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("x and y must be finite")
    return x, y


def fit_slope(
    x, y, log_x: bool = True, log_y: bool = True, x_label: str = "x", y_label: str = "y"
) -> SlopeFit:
    """Least-squares slope of (log) y against (log) x, with its standard error (labels name
    the axes in plots)."""
    x, y = _as_arrays(x, y)
    if x.size < 2:
        raise ValueError(f"need at least 2 points, got {x.size}")
    if (log_x and np.any(x <= 0)) or (log_y and np.any(y <= 0)):
        raise ValueError("log axes need positive values (take |y| first if that is meant)")
    u = np.log(x) if log_x else x
    v = np.log(y) if log_y else y
    um = u.mean()
    suu = float(np.sum((u - um) ** 2))
    if suu == 0.0:
        raise ValueError("x values must not all be equal")
    s = float(np.sum((u - um) * (v - v.mean())) / suu)
    a = float(v.mean() - s * um)
    r = v - (a + s * u)
    n = u.size
    if n > 2:
        s2 = float(np.sum(r**2)) / (n - 2)
        se = math.sqrt(s2 / suu)
        se_a = math.sqrt(s2 * (1.0 / n + um**2 / suu))
    else:
        se = se_a = 0.0
    return SlopeFit(
        s,
        se,
        a,
        se_a,
        (float(x.min()), float(x.max())),
        tuple(map(float, x)),
        tuple(map(float, y)),
        log_x,
        log_y,
        float(np.max(np.abs(r))),
        x_label,
        y_label,
    )


def local_slopes(x, y) -> np.ndarray:
    """Slopes of log y against log x between consecutive points."""
    x, y = _as_arrays(x, y)
    return np.diff(np.log(y)) / np.diff(np.log(x))


@dataclass(frozen=True)
class SeriesFit:
    """Result of :func:`fit_series`: y = sum_j coef[j] x^exponents[j]."""

    exponents: tuple[float, ...]
    coef: tuple[float, ...]
    stderr: tuple[float, ...]
    window: tuple[float, float]
    x: tuple[float, ...]
    y: tuple[float, ...]
    max_residual: float
    x_label: str = "x"
    y_label: str = "y"

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return sum(c * x**q for c, q in zip(self.coef, self.exponents, strict=True))

    def to_dict(self) -> dict:
        return {
            "exponents": list(self.exponents),
            "coef": list(self.coef),
            "stderr": list(self.stderr),
            "window": list(self.window),
            "x": list(self.x),
            "y": list(self.y),
            "max_residual": self.max_residual,
            "x_label": self.x_label,
            "y_label": self.y_label,
        }


def rate_tolerance(fit: SlopeFit, local) -> float:
    """Tolerance on a fitted rate or order: 3 standard errors of the fit + half the spread of
    the local slopes on the window (how far the rate still drifts) + 0.05."""
    return 3 * fit.stderr + 0.5 * float(np.ptp(local)) + 0.05


def fit_series(x, y, exponents, x_label: str = "x", y_label: str = "y") -> SeriesFit:
    """Least squares y = sum_j a_j x^q_j; standard errors from the residual variance."""
    x, y = _as_arrays(x, y)
    q = tuple(float(e) for e in exponents)
    if x.size < len(q):
        raise ValueError(f"need at least {len(q)} points, got {x.size}")
    A = np.column_stack([x**e for e in q])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    r = y - A @ coef
    dof = x.size - len(q)
    if dof > 0:
        cov = np.linalg.inv(A.T @ A) * float(np.sum(r**2)) / dof
        se = tuple(float(math.sqrt(max(v, 0.0))) for v in np.diag(cov))
    else:
        se = (0.0,) * len(q)
    return SeriesFit(
        q,
        tuple(map(float, coef)),
        se,
        (float(x.min()), float(x.max())),
        tuple(map(float, x)),
        tuple(map(float, y)),
        float(np.max(np.abs(r))),
        x_label,
        y_label,
    )
