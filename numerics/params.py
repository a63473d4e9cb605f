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
import numbers
import sys
from dataclasses import dataclass

import numpy as np

__all__ = ["ALPHA_MIN", "Params", "check_finite", "check_positive", "reduce_phase"]

#: the smallest alpha whose wavenumber pi/alpha is a finite double
ALPHA_MIN = math.pi / sys.float_info.max


def _real(value) -> float | None:
    """``value`` as a float if it is a real number (not a bool, not a string), else None."""
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf":
        return float(value)
    if isinstance(value, (bool, np.bool_, str, bytes)) or not isinstance(value, numbers.Real):
        return None
    return float(value)


def check_finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise ValueError naming the parameter (a bool or a
    numeric string is refused, not converted)."""
    v = _real(value)
    if v is None or not math.isfinite(v):
        raise ValueError(f"{name} must be a finite real number, got {value!r}")
    return v


def check_positive(name: str, value) -> float:
    """Return ``value`` as a float if it is a finite real number > 0, else raise ValueError."""
    v = _real(value)
    if v is None or not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def reduce_phase(phase: float) -> float:
    """``phase`` modulo 2 pi, in [-pi, pi]: the same pattern cos(pi x/alpha + phase).

    A phase in [-pi, pi] is returned unchanged. Any other is reduced with the true 2 pi and
    rounded once: mpmath holds 2 pi to 64 bits beyond the integer part of phase/(2 pi), so the
    result is the double nearest to (phase mod 2 pi). ``math.remainder(phase, 2 * math.pi)``
    is exact arithmetic too, but modulo the double 2 pi, which is 2.4e-16 short of 2 pi: off
    by phase * 3.9e-17 (0.39 rad at phase = 1e16), so it is not used.
    """
    if -math.pi <= phase <= math.pi:
        return phase
    import mpmath

    with mpmath.workprec(64 + max(0, math.frexp(phase)[1])):
        two_pi = 2 * mpmath.pi
        r = mpmath.fmod(mpmath.mpf(phase), two_pi)
        if r > mpmath.pi:
            r -= two_pi
        elif r < -mpmath.pi:
            r += two_pi
        return float(r)


@dataclass(frozen=True)
class Params:
    """Dimensionless parameters ``(lam, alpha, beta, phase)``, validated on construction.

    Parameters
    ----------
    lam : float
        Speed lam = 32 eta v R^2 / (L ell^2) > 0. The coating (bottom wall) slides toward
        +x under the fixed cylinder, so the inlet is at x < 0.
    alpha : float
        Pattern half-wavelength a / ell > 0 (at least ALPHA_MIN = 1.75e-308, where the
        wavenumber pi/alpha is still a finite double).
    beta : float
        Pattern amplitude 2 R b / ell^2 (the cylinder surface carries (beta/2) cos(...)).
        Any real value: beta < 0 is the same pattern shifted by half a period.
    phase : float
        Pattern phase; the pattern is (beta/2) cos(pi x / alpha + phase). Any finite real
        value; stored reduced modulo 2 pi to [-pi, pi] (:func:`reduce_phase`: exact, so a
        large phase gives the pattern it names, not the rounding of pi x/alpha + phase).

    Each value must be a real number: a bool or a numeric string is refused (ValueError).
    """

    lam: float
    alpha: float
    beta: float = 0.0
    phase: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "lam", check_positive("lam", self.lam))
        alpha = check_positive("alpha", self.alpha)
        if alpha < ALPHA_MIN:  # a denormal alpha: the wavenumber pi/alpha overflows
            raise ValueError(f"alpha must be >= {ALPHA_MIN:.3g} (pi/alpha finite), got {alpha!r}")
        object.__setattr__(self, "alpha", alpha)
        object.__setattr__(self, "beta", check_finite("beta", self.beta))
        object.__setattr__(self, "phase", reduce_phase(check_finite("phase", self.phase)))

    @property
    def k(self) -> float:
        """Pattern wavenumber pi / alpha."""
        return math.pi / self.alpha

    def to_dict(self) -> dict:
        return {"lam": self.lam, "alpha": self.alpha, "beta": self.beta, "phase": self.phase}
