"""Dimensionless parameters of the fixed-load problem.

The problem (overbars dropped, paper eqs. 6a-c) is

    d/dx ( h^3 p' - lam h ) = 0,
    h(x) = p + x^2 + (beta/2) cos(pi x / alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

with lengths in units of the smooth dry half-contact ell, heights and c in units of
ell^2/(2R) and pressures in units of 3L/(4 ell).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["Params", "check_finite", "check_positive"]


def check_finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise ValueError naming the parameter."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite real number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return v


def check_positive(name: str, value) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise ValueError."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


@dataclass(frozen=True)
class Params:
    """Dimensionless parameters ``(lam, alpha, beta, phase)``, validated on construction.

    Parameters
    ----------
    lam : float
        Speed lam = 32 eta v R^2 / (L ell^2) > 0. The coating (bottom wall) slides toward
        +x under the fixed cylinder, so the inlet is at x < 0.
    alpha : float
        Pattern half-wavelength a / ell > 0.
    beta : float
        Pattern amplitude 2 R b / ell^2 (the cylinder surface carries (beta/2) cos(...)).
        Any real value: beta < 0 is the same pattern shifted by half a period.
    phase : float
        Pattern phase; the pattern is (beta/2) cos(pi x / alpha + phase). Any real value.
    """

    lam: float
    alpha: float
    beta: float = 0.0
    phase: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "lam", check_positive("lam", self.lam))
        object.__setattr__(self, "alpha", check_positive("alpha", self.alpha))
        object.__setattr__(self, "beta", check_finite("beta", self.beta))
        object.__setattr__(self, "phase", check_finite("phase", self.phase))

    @property
    def k(self) -> float:
        """Pattern wavenumber pi / alpha."""
        return math.pi / self.alpha

    def to_dict(self) -> dict:
        return {"lam": self.lam, "alpha": self.alpha, "beta": self.beta, "phase": self.phase}
