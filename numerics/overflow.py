"""Inputs whose arithmetic overflows double precision are bad input, not a crash.

Every (lam, alpha, beta, phase) that :class:`~softlube.numerics.params.Params` accepts is a
finite double, but a model's arithmetic can still leave the doubles (``lam**2`` at lam =
1e300, ``beta**1.75`` at beta = 1e300): Python's float operations then raise OverflowError.
:func:`refuse_overflow` turns that into the ValueError a user gets for any other unusable
input, naming the parameters whose size is extreme and the box the solvers are tested on.
(A result that is merely not finite is refused by :class:`~softlube.numerics.solution.
Solution` itself.)
"""

from __future__ import annotations

import functools
import math

from .params import Params
from .reference_problems import BOX

__all__ = ["overflow_message", "refuse_overflow"]

#: a parameter is named as the likely cause if its size is beyond 10^+-EXTREME_DECADES
EXTREME_DECADES = 6.0


def overflow_message(params: Params, exc: BaseException) -> str:
    """The one-line ValueError text for ``exc`` (an OverflowError) raised at ``params``."""
    values = params.to_dict()
    extreme = {
        k: v
        for k, v in values.items()
        if k != "phase" and v != 0.0 and abs(math.log10(abs(v))) > EXTREME_DECADES
    }
    named = extreme or {k: v for k, v in values.items() if k != "phase"}
    which = ", ".join(f"{k}={v!r}" for k, v in named.items())
    lo, hi = BOX["log10_lam"]
    return (
        f"{which}: the solve overflows double precision (a float operation overflowed); use "
        f"parameters of moderate "
        f"size (the solvers are tested on lam in [1e{lo:g}, 1e{hi:g}], alpha in "
        f"[{BOX['alpha'][0]:g}, {BOX['alpha'][1]:g}], |beta| <= {BOX['beta'][1]:g})"
    )


def refuse_overflow(solve):
    """Decorate ``solve(params, ...)``: an OverflowError becomes ValueError(overflow_message)."""

    @functools.wraps(solve)
    def guarded(params, *args, **kwargs):
        try:
            return solve(params, *args, **kwargs)
        except OverflowError as exc:
            if not isinstance(params, Params):
                raise
            raise ValueError(overflow_message(params, exc)) from None

    return guarded
