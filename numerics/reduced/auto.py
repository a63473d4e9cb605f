"""``model="auto"``: the cheapest model whose estimated error is below tol/2.

A reduced model is taken only if its error estimate is at most MARGIN * tol (MARGIN = 1/2,
the margin the full model keeps too: its estimate is below tol/2): each estimate carries its
own measured safety factor, and the margin covers what the measured sample did not (the
homogenised estimate was up to 2x below its error at beta ~ 10 before its clearance was
taken at the crest; benchmarks/auto_homogenised.py). Candidates, cheapest first, each with
its own error estimate (the size of its first neglected term; see the modules):

1. ``dry`` (closed form; smooth cylinder, lam <= 0.3): :func:`softlube.numerics.reduced.dry.dry_error`;
2. ``rigid`` (closed form; lam >= 13.7): :func:`softlube.numerics.reduced.rigid.rigid_error`;
3. ``homogenised`` (a smooth solve plus a continuation in beta on ~700 nodes; beta != 0):
   its estimate is a-posteriori, so it is solved and kept only if model error +
   discretisation <= tol/2; it is not tried when the O((alpha/pi)^2) scale of its error,
   (alpha/pi)^2, exceeds 100 tol (a screen that only saves time: the decision is always
   made on the computed estimate);
4. ``full`` with the requested method (its estimate is below tol/2 by construction).

The returned Solution is the chosen model's; ``Solution.notes`` lists, in order, each
candidate and why it was taken or passed over (its estimate against tol, or why it does not
apply), e.g. ``("dry: not applicable (beta != 0)", "rigid: estimate 3.1e-02 > tol/2 5e-09",
"homogenised: estimate 4.4e-07 <= tol/2 5e-07: chosen")``.
"""

from __future__ import annotations

import math
from dataclasses import replace

from ..errors import ConvergenceError
from ..params import Params
from ..solution import Solution
from .dry import dry_error, solve_dry
from .homogenised import solve_homogenised
from .rigid import rigid_error, solve_rigid

__all__ = ["MARGIN", "solve_auto"]

#: a reduced model is chosen only if its error estimate is <= MARGIN * tol
MARGIN = 0.5


def _closed_form(name, estimate, solver, params, tol, notes):
    try:
        est = estimate(params)
    except ValueError as exc:
        notes.append(f"{name}: not applicable ({exc})")
        return None
    if est <= MARGIN * tol:
        notes.append(f"{name}: estimate {est:.1e} <= tol/2 {MARGIN * tol:.0e}: chosen")
        return solver(params, tol)
    notes.append(f"{name}: estimate {est:.1e} > tol/2 {MARGIN * tol:.0e}")
    return None


def _dry_estimate(params):
    if params.beta != 0.0:
        raise ValueError("beta != 0")
    from .dry import LAM_MAX

    if params.lam > LAM_MAX:
        raise ValueError(f"lam > {LAM_MAX:g}")
    return dry_error(params)


def solve_auto(params: Params, tol: float, full_solver) -> Solution:
    """Pick and solve (module docstring). ``full_solver(params, tol)`` is the fallback."""
    notes: list[str] = []
    for name, est, solver in (
        ("dry", _dry_estimate, solve_dry),
        ("rigid", rigid_error, solve_rigid),
    ):
        sol = _closed_form(name, est, solver, params, tol, notes)
        if sol is not None:
            return replace(sol, notes=tuple(notes))
    if params.beta == 0.0:
        notes.append("homogenised: not applicable (beta = 0: it is the full smooth model)")
    elif (params.alpha / math.pi) ** 2 > 100.0 * tol:
        notes.append(
            f"homogenised: not tried ((alpha/pi)^2 = {(params.alpha / math.pi) ** 2:.1e} > 100 tol)"
        )
    else:
        try:
            sol = solve_homogenised(params, tol)
        except ConvergenceError as exc:
            notes.append(f"homogenised: failed ({exc.message})")
        else:
            est = sol.error_estimate
            if est <= MARGIN * tol:
                notes.append(f"homogenised: estimate {est:.1e} <= tol/2 {MARGIN * tol:.0e}: chosen")
                return replace(sol, notes=tuple(notes))
            notes.append(f"homogenised: estimate {est:.1e} > tol/2 {MARGIN * tol:.0e}")
    notes.append("full: chosen (no reduced model is accurate enough)")
    sol = full_solver(params, tol)
    return replace(sol, notes=tuple(notes))
