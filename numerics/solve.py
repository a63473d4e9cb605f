"""The public entry point: ``solve(params, tol, method, model)`` validates and dispatches.

Models (the equations) are the entries of one registry, :data:`MODELS` (name ->
:class:`ModelSpec`): "full" (full Sommerfeld, the paper's model and the default: a
:class:`~softlube.numerics.models.model.Model` record,
:mod:`softlube.numerics.models.full_sommerfeld`); "cavitation" (mass-conserving Elrod-Adams
cavitation, :mod:`softlube.numerics.solvers.cavitation`); the reduced models "rigid",
"homogenised", "dry", whose error_estimate is the model's own error; and "auto", the cheapest
of them that meets tol (full otherwise). Every spec's solver has the one signature
``solver(params, tol, *, method, start, settings, p_cav) -> Solution``. Methods (how the full
model is solved), :data:`METHODS`: "newton" (adaptive Hermite-Simpson + Newton with
continuation, the primary solver), "bvp" (scipy's solve_bvp, a cross-check) and "shooting"
(the paper's RK45 shooting, a baseline), each ``method(params, tol, *, start, settings,
model) -> Solution``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .crosscheck.bvp import solve_bvp_method
from .crosscheck.shooting import solve_shooting
from .models.full_sommerfeld import FULL_SOMMERFELD
from .models.homogenised import HOMOGENISED
from .models.model import Model
from .overflow import refuse_overflow
from .params import Params
from .reduced.auto import solve_auto
from .reduced.dry import solve_dry
from .reduced.homogenised import solve_homogenised
from .reduced.rigid import solve_rigid
from .settings import DEFAULT_SETTINGS, SolverSettings
from .solution import Solution
from .solvers.cavitation import solve_cavitation
from .solvers.full_hooks import solve_newton

__all__ = ["METHODS", "MODELS", "TOL_RANGE", "ModelSpec", "solve"]

TOL_RANGE = (1e-12, 1e-2)


def _bvp(params, tol, *, start, settings, model) -> Solution:
    """scipy's solve_bvp on the truncated problem (``start`` not used)."""
    return solve_bvp_method(params, tol, settings=settings, model=model)


def _shooting(params, tol, *, start, settings, model) -> Solution:
    """The paper's RK45 shooting (``settings`` not used: its budgets are its own)."""
    return solve_shooting(params, tol, start=start, model=model)


#: method name -> solver(params, tol, *, start, settings, model) -> Solution
METHODS: dict[str, Callable[..., Solution]] = {
    "newton": solve_newton,
    "bvp": _bvp,
    "shooting": _shooting,
}


@dataclass(frozen=True)
class ModelSpec:
    """One model of :data:`MODELS`.

    Attributes
    ----------
    name : str
        The registry key (what ``Solution.model`` reports).
    solver : callable
        ``solver(params, tol, *, method, start, settings, p_cav) -> Solution``.
    methods : tuple of str
        The methods it accepts (empty: a reduced model, which ignores ``method``).
    p_cav : bool
        Whether it takes a cavitation pressure (every other model requires p_cav = 0).
    reduced : bool
        A reduced model (or "auto"): its error_estimate is the model's own error, and it
        ignores ``method``, ``start`` and ``settings``.
    model : Model or None
        The equations as a :class:`~softlube.numerics.models.model.Model` record, where the
        model is one (solved by the shared System, Newton and strategy).
    """

    name: str
    solver: Callable[..., Solution]
    methods: tuple[str, ...] = ()
    p_cav: bool = False
    reduced: bool = False
    model: Model | None = None


def _full(params, tol, *, method, start, settings, p_cav) -> Solution:
    """Full Sommerfeld by ``method``."""
    return METHODS[method](params, tol, start=start, settings=settings, model=FULL_SOMMERFELD)


def _cavitation(params, tol, *, method, start, settings, p_cav) -> Solution:
    """The Elrod-Adams cavitation model at p_cav (method "newton"; ``start`` not used)."""
    return solve_cavitation(params, tol, p_cav, settings=settings)


def _reduced(solver: Callable[[Params, float], Solution]) -> Callable[..., Solution]:
    """A reduced model's ``solver(params, tol)`` in the registry's signature."""

    def solve_reduced(params, tol, *, method, start, settings, p_cav) -> Solution:
        return solver(params, tol)

    solve_reduced.__doc__ = solver.__doc__
    return solve_reduced


def _auto(params, tol, *, method, start, settings, p_cav) -> Solution:
    """The cheapest model whose estimate is <= tol, else full with ``method``."""
    return solve_auto(
        params,
        tol,
        lambda p, t: METHODS[method](p, t, start=start, settings=settings, model=FULL_SOMMERFELD),
    )


#: model name -> :class:`ModelSpec`
MODELS: dict[str, ModelSpec] = {
    "full": ModelSpec("full", _full, tuple(METHODS), model=FULL_SOMMERFELD),
    "cavitation": ModelSpec("cavitation", _cavitation, ("newton",), p_cav=True),
    "rigid": ModelSpec("rigid", _reduced(solve_rigid), reduced=True),
    "homogenised": ModelSpec(
        "homogenised", _reduced(solve_homogenised), reduced=True, model=HOMOGENISED
    ),
    "dry": ModelSpec("dry", _reduced(solve_dry), reduced=True),
    "auto": ModelSpec("auto", _auto, reduced=True),
}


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
        The equations solved (:data:`MODELS`): "full" (full Sommerfeld) or "cavitation"
        (mass-conserving Elrod-Adams cavitation at p_cav, :mod:`softlube.numerics.models.cavitation`; method
        "newton" only, ``start`` not used; returns a ``CavitationSolution`` with theta);
        or a reduced model (rigid small deformation, lam >= 13.7; two-scale homogenised;
        dry, smooth lam <= 0.3) whose ``error_estimate`` is the model's own error; or
        "auto": the cheapest of these whose estimate is <= tol, else full with ``method``
        (``Solution.notes`` says which and why; :mod:`softlube.numerics.reduced.auto`).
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
        continuation stopped, the stage and the status.
    """
    if not isinstance(params, Params):
        raise TypeError(f"params must be a softlube.Params, got {type(params).__name__}")
    tol_f = _check_tol(tol)
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    spec = MODELS[model]
    if p_cav != 0.0 and not spec.p_cav:
        raise ValueError(
            f"p_cav applies to model cavitation only, got p_cav={p_cav!r} with model {model!r}"
        )
    if not spec.reduced:
        if not isinstance(settings, SolverSettings):
            raise TypeError(f"settings must be a SolverSettings, got {type(settings).__name__}")
        if method not in spec.methods:
            raise ValueError(
                f"method must be {' or '.join(spec.methods)} for model {model}, got {method!r}"
            )
    return spec.solver(params, tol_f, method=method, start=start, settings=settings, p_cav=p_cav)
