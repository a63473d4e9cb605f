"""The public entry point: ``solve(params, tol, method, model)`` validates and dispatches.

Models (the equations): "full" (full Sommerfeld, the paper's model and the default: a
:class:`~softlube.numerics.models.model.Model` record, :mod:`softlube.numerics.models.full_sommerfeld`); "cavitation" (mass-conserving
Elrod-Adams cavitation, its own unknowns and solver, :mod:`softlube.numerics.solvers.cavitation`); the reduced
models "rigid", "homogenised", "dry", whose error_estimate is the model's own error; and
"auto", the cheapest of them that meets tol (full otherwise). Methods (how the full model is
solved): "newton" (adaptive Hermite-Simpson + Newton with continuation, the primary solver),
"bvp" (scipy's solve_bvp, a cross-check) and "shooting" (the paper's RK45 shooting, a
baseline).
"""

from __future__ import annotations

from .crosscheck.bvp import solve_bvp_method
from .crosscheck.shooting import solve_shooting
from .models.full_sommerfeld import FULL_SOMMERFELD
from .overflow import refuse_overflow
from .params import Params
from .reduced.auto import solve_auto
from .reduced.dry import solve_dry
from .reduced.homogenised import solve_homogenised
from .reduced.rigid import solve_rigid
from .settings import DEFAULT_SETTINGS, SolverSettings
from .solution import Solution
from .solvers.cavitation import solve_cavitation
from .solvers.strategy import solve_newton

__all__ = ["METHODS", "MODELS", "OWN_SOLVER_MODELS", "REDUCED_MODELS", "TOL_RANGE", "solve"]

#: model name -> the model's equations (a :class:`~softlube.numerics.models.model.Model`)
MODELS = {"full": FULL_SOMMERFELD}
#: method name -> solver(params, tol, *, start, settings, model) -> Solution
METHODS = {
    "newton": solve_newton,
    "bvp": lambda params, tol, *, start, settings, model: solve_bvp_method(
        params, tol, settings=settings, model=model
    ),
    "shooting": lambda params, tol, *, start, settings, model: solve_shooting(
        params, tol, start=start, model=model
    ),
}
#: models with their own unknowns and solver (method "newton" only):
#: name -> solver(params, tol, *, p_cav, settings) -> Solution
OWN_SOLVER_MODELS = {
    "cavitation": lambda params, tol, *, p_cav, settings: solve_cavitation(
        params, tol, p_cav, settings=settings
    )
}
#: reduced models (and "auto"): name -> solver(params, tol) -> Solution whose
#: error_estimate is the model's own error; they take no method (the closed forms and the
#: homogenised solve are their own)
REDUCED_MODELS = {"rigid": solve_rigid, "homogenised": solve_homogenised, "dry": solve_dry}
TOL_RANGE = (1e-12, 1e-2)


def _check_tol(tol) -> float:
    lo, hi = TOL_RANGE
    try:
        tol_f = float(tol)
    except (TypeError, ValueError):
        raise ValueError(f"tol must be a number in [{lo:g}, {hi:g}], got {tol!r}") from None
    if not (lo <= tol_f <= hi):
        raise ValueError(f"tol must be a number in [{lo:g}, {hi:g}], got {tol!r}")
    return tol_f


@refuse_overflow
def solve(
    params: Params,
    tol: float = 1e-8,
    method: str = "newton",
    *,
    model: str = "full",
    start: Solution | None = None,
    settings: SolverSettings = DEFAULT_SETTINGS,
    p_cav: float = 0.0,
) -> Solution:
    """Solve the fixed-load problem (Reynolds + Winkler + load balance).

    Parameters
    ----------
    params : Params
        (lam, alpha, beta, phase), validated on construction.
    tol : float
        Target relative accuracy of c, h* and mu, in [1e-12, 1e-2]. The returned
        ``error_estimate`` is below tol/2 (newton) or tol (bvp).
    method : {"newton", "bvp", "shooting"}
        "newton": adaptive Hermite-Simpson with continuation (the primary solver).
        "bvp": scipy.integrate.solve_bvp, an independent cross-check (slower).
        "shooting": the paper's method, RK45 shooting (a baseline; :mod:`softlube.numerics.crosscheck.shooting`).
    model : {"full", "cavitation", "rigid", "homogenised", "dry", "auto"}
        The equations solved: "full" (full Sommerfeld, :data:`MODELS`) or "cavitation"
        (mass-conserving Elrod-Adams cavitation at p_cav, :mod:`softlube.numerics.models.cavitation`; method
        "newton" only, ``start`` not used; returns a ``CavitationSolution`` with theta);
        or a reduced model (:data:`REDUCED_MODELS`: rigid small deformation, lam >= 13.7;
        two-scale homogenised; dry, smooth lam <= 0.3) whose ``error_estimate`` is the
        model's own error; or "auto": the cheapest of these whose estimate is <= tol, else
        full with ``method`` (``Solution.notes`` says which and why; :mod:`softlube.numerics.reduced.auto`).
        Reduced models ignore ``method``, ``start``, ``settings``.
    p_cav : float
        Cavitation pressure (<= 0; 0 is the ambient pressure) of model "cavitation".
    start : Solution, optional
        A solution at other (lam, beta) with the same alpha and phase: the continuation
        path begins there (a sweep passes each point's solution to its neighbour). If that
        path fails, the solver falls back to its own start. Used by method "newton".
    settings : SolverSettings
        Budgets and tolerances (:mod:`softlube.numerics.settings`); the defaults are the tested ones.

    Returns
    -------
    Solution

    Raises
    ------
    ValueError
        Bad ``tol``, ``method``, ``model`` or ``start``, or parameters whose arithmetic
        overflows double precision (:mod:`softlube.numerics.overflow`).
    ConvergenceError
        The solve did not converge; carries residual, iterations, the parameters where
        continuation stopped and the stage.
    """
    if not isinstance(params, Params):
        raise TypeError(f"params must be a softlube.Params, got {type(params).__name__}")
    tol_f = _check_tol(tol)
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    names = [*MODELS, *OWN_SOLVER_MODELS, *REDUCED_MODELS, "auto"]
    if model not in names:
        raise ValueError(f"model must be one of {', '.join(names)}, got {model!r}")
    if model in REDUCED_MODELS or model == "auto":
        if p_cav != 0.0:
            raise ValueError(
                f"p_cav applies to model cavitation only, got p_cav={p_cav!r} with model {model!r}"
            )
        if model != "auto":
            return REDUCED_MODELS[model](params, tol_f)
        return solve_auto(
            params,
            tol_f,
            lambda p, t: METHODS[method](
                p, t, start=start, settings=settings, model=MODELS["full"]
            ),
        )
    if not isinstance(settings, SolverSettings):
        raise TypeError(f"settings must be a SolverSettings, got {type(settings).__name__}")
    if model in OWN_SOLVER_MODELS:
        if method != "newton":
            raise ValueError(f"method must be newton for model {model}, got {method!r}")
        return OWN_SOLVER_MODELS[model](params, tol_f, p_cav=p_cav, settings=settings)
    if p_cav != 0.0:
        raise ValueError(
            f"p_cav applies to model cavitation only, got p_cav={p_cav!r} with model {model!r}"
        )
    return METHODS[method](params, tol_f, start=start, settings=settings, model=MODELS[model])
