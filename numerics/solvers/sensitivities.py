"""Exact parameter sensitivities of a converged solution by the implicit-function theorem.

At the converged state z = [p_0, h*_0, ..., p_n, h*_n, c] the discrete fixed-load rows
F(z; theta) = 0 (:mod:`softlube.numerics.discretisation.hermite_simpson`) define z(theta),
theta = (lam, alpha, beta, phase), and

    dz/dtheta = -F_z^{-1} F_theta,

F_z the bordered Jacobian (one O(n) bordered tridiagonal solve with four right-hand sides)
and F_theta the rows' exact partials (:mod:`softlube.numerics.discretisation.parameter_partials`).
A quantity Q in (c, h_star, mu, drag, lift) computed from z by the solver's quadrature
(:mod:`softlube.numerics.discretisation.forces`) then has

    dQ/dtheta = Q_z . dz/dtheta + Q_theta

(:mod:`softlube.numerics.discretisation.force_partials`, tails included): the exact
derivative of the discrete answer. The lift is fixed by the load row (4/3), so its
derivative vanishes to rounding; it is computed through its own quadrature all the same.

Error estimate (per derivative, absolute, in the units of dQ/dtheta): the same two parts as
the values' estimate (:mod:`softlube.numerics.solvers.strategy`): the mesh error by
Richardson between the mesh and its every-other-node coarsening, |S_n - S_n/2|/15 (the
derivative of a 4th-order discretisation on a fixed mesh is the 4th-order discretisation of
the linearised problem), plus the far-field truncation error, max_w |S(wX) - S(X)|/(1 - w^-5)
on the mesh extended to |x| <= w X, w = 1.5, 2 (:mod:`softlube.numerics.solvers.truncation`).
Each comparison re-solves the state on its own mesh (Newton from the nodal values) and
differentiates there. An estimate, not a bound, like the values'.

At beta = 0 the solution's mesh does not resolve the pattern, but d/dbeta does (the surface
gains cos(pi x/alpha + phase)/2): the sensitivities are then computed on the solution's
nodes subdivided to the pattern floor 2 alpha/n_pattern, the state re-solved there.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ..discretisation.adaptation import interpolate_solution
from ..discretisation.force_partials import drag_linearisation, lift_linearisation
from ..discretisation.hermite_simpson import System, pack
from ..discretisation.parameter_partials import (
    THETAS,
    interval_partials,
    residual_partials,
)
from ..errors import ConvergenceError
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..params import Params
from ..settings import DEFAULT_SETTINGS, SolverSettings
from .newton import newton
from .truncation import ORDER, WIDENS, extension_nodes

__all__ = [
    "QUANTITIES",
    "THETAS",
    "Sensitivities",
    "discrete_sensitivities",
    "quantity_sensitivities",
    "sensitivities",
    "solution_system",
    "state_sensitivities",
]

QUANTITIES = ("c", "h_star", "mu", "drag", "lift")
#: largest residual max-norm of a returned solution's state taken as converged as it is
#: (the solver stops at a scaled step <= 1e-11; its residuals are then ~1e-14)
CONVERGED_RESIDUAL = 1e-11


@dataclass(frozen=True)
class Sensitivities:
    """dQ/dtheta of a solution, Q in :data:`QUANTITIES`, theta in :data:`THETAS`.

    Attributes
    ----------
    params : Params
    model : str
    values, errors : ndarray, shape (5, 4), read-only
        dQ/dtheta (rows Q, columns theta) and its absolute error estimate (module
        docstring); ``errors`` is NaN with ``estimate=False``.
    mesh_errors, truncation_errors : ndarray, shape (5, 4), read-only
        The two parts of ``errors``.
    nodes : int
        Nodes of the mesh the derivatives were computed on.
    wall_s : float
        Wall time of the computation (the estimate's re-solves included).
    notes : tuple of str
        How the derivatives were obtained where that differs from the rule above.
    """

    params: Params
    model: str
    values: np.ndarray = field(repr=False)
    errors: np.ndarray = field(repr=False)
    mesh_errors: np.ndarray = field(repr=False, compare=False)
    truncation_errors: np.ndarray = field(repr=False, compare=False)
    nodes: int = 0
    wall_s: float = 0.0
    notes: tuple = ()

    def __post_init__(self):
        for name in ("values", "errors", "mesh_errors", "truncation_errors"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def value(self, q: str, theta: str) -> float:
        """dq/dtheta."""
        return float(self.values[_index(QUANTITIES, q), _index(THETAS, theta)])

    def error(self, q: str, theta: str) -> float:
        """The error estimate of dq/dtheta."""
        return float(self.errors[_index(QUANTITIES, q), _index(THETAS, theta)])

    def to_dict(self) -> dict:
        """{"sensitivities": {Q: {theta: dQ/dtheta}}, "sensitivity_errors": same shape}
        (NaN estimates as None, JSON null)."""

        def nested(a):
            return {
                q: {
                    t: (None if math.isnan(a[i, j]) else float(a[i, j]))
                    for j, t in enumerate(THETAS)
                }
                for i, q in enumerate(QUANTITIES)
            }

        return {"sensitivities": nested(self.values), "sensitivity_errors": nested(self.errors)}


def _index(names, name) -> int:
    try:
        return names.index(name)
    except ValueError:
        raise ValueError(f"must be one of {', '.join(names)}, got {name!r}") from None


def state_sensitivities(system: System, z: np.ndarray, J=None):
    """(dz/dtheta, shape (len(z), 4); the interval partials), dz/dtheta = -F_z^-1 F_theta
    at the converged state z of ``system`` (``J`` its Jacobian there, if at hand). Raises
    ConvergenceError when the Jacobian is singular there (a fold or a continuum of
    states: no derivative)."""
    mesh, params, model = system.mesh, system.params, system.model
    if J is None:
        _, J = system.residual(z)
    ip = interval_partials(mesh, z, params, model)
    Ft = residual_partials(mesh, z, params, model, ip=ip)
    try:
        return -system.solve(J, Ft), ip
    except np.linalg.LinAlgError as exc:
        raise ConvergenceError(
            f"singular Jacobian at the solution: no parameter derivative ({exc})",
            params=params.to_dict(),
            stage="sensitivities",
        ) from None


def quantity_sensitivities(system: System, z: np.ndarray, dz: np.ndarray, ip) -> np.ndarray:
    """dQ/dtheta, shape (5, 4), Q in :data:`QUANTITIES`, from dz/dtheta."""
    mesh, params, model = system.mesh, system.params, system.model
    gz, gt = drag_linearisation(mesh, z, params, model, ip=ip)
    lz, lt = lift_linearisation(mesh, z, params, model, ip=ip)
    dD = gz @ dz + gt
    return np.array([dz[-1], dz[1], 0.75 * dD, dD, lz @ dz + lt])


def discrete_sensitivities(system: System, z: np.ndarray, J=None) -> np.ndarray:
    """dQ/dtheta, shape (5, 4), of the discrete solution z of ``system`` (converged:
    F(z) = 0 to the solver's step tolerance; ``J`` its Jacobian there, if at hand)."""
    dz, ip = state_sensitivities(system, z, J)
    return quantity_sensitivities(system, z, dz, ip)


def _pattern_nodes(x: np.ndarray, alpha: float, n_pattern: int) -> np.ndarray:
    """x with every interval wider than 2 alpha/n_pattern split into equal parts."""
    d_pat = 2.0 * alpha / n_pattern
    parts = np.maximum(1, np.ceil(np.diff(x) / d_pat).astype(int))
    if np.all(parts == 1):
        return x
    pieces = [
        np.linspace(a, b, m, endpoint=False) for a, b, m in zip(x[:-1], x[1:], parts, strict=True)
    ]
    return np.concatenate([*pieces, x[-1:]])


def _converge(system: System, z: np.ndarray, settings: SolverSettings, stage: str):
    """(z, J): the state converged from a guess within Newton's quadratic range (nodal
    values of a solution on the coarsening or the widened domain, which differ from that
    mesh's solution by the mesh or truncation error) and the Jacobian there. A scaled step
    s below sqrt(step_tol) leaves an error ~ s^2 < step_tol: one undamped step; a guess
    further off gets the damped Newton iteration."""
    r, J = system.residual(z)
    if np.all(np.isfinite(r)):
        dz = system.solve(J, -r)
        if system.step_size(dz, z) < math.sqrt(settings.newton_step_tol):
            z = z + dz
            if system.admissible(z):
                return z, system.residual(z)[1]
    z = newton(system, z, step_tol=settings.newton_step_tol, stage=stage, settings=settings).z
    return z, system.residual(z)[1]


def solution_system(solution, settings: SolverSettings = DEFAULT_SETTINGS):
    """(system, z, J): the solution's discrete problem, its state and the Jacobian there.
    The solver's state is converged to its step tolerance on its nodes (the residual is
    checked); at beta = 0 the state is re-converged on the pattern-floor subdivision of
    the nodes."""
    params = solution.params
    z = pack(np.asarray(solution.p, dtype=float), float(solution.c), float(solution.h_star))
    system = System.build(np.asarray(solution.x, dtype=float), params, FULL_SOMMERFELD)
    x_pat = _pattern_nodes(system.mesh.x, params.alpha, settings.n_pattern)
    if params.beta == 0.0 and x_pat.size > system.mesh.x.size:
        target = system.on(x_pat)
        z = interpolate_solution(system, z, x_pat, target=target)
        return (target, *_converge(target, z, settings, "sensitivities"))
    r, J = system.residual(z)
    if not np.abs(r).max() <= CONVERGED_RESIDUAL:
        return (system, *_converge(system, z, settings, "sensitivities"))
    return system, z, J


def _wide(system: System, z: np.ndarray, w: float) -> tuple[System, np.ndarray]:
    """The system on its mesh extended to |x| <= w X, and the far-field series there as the
    guess (as :func:`softlube.numerics.solvers.truncation.truncation_estimate`)."""
    x, params, tail = system.mesh.x, system.params, system.model.pressure_tail
    cc, HH = float(z[-1]), float(z[1])
    right = extension_nodes(x[-1], x[-1] - x[-2], w * x[-1], params)
    left = -extension_nodes(-x[0], x[1] - x[0], -w * x[0], params)[::-1]
    p = np.concatenate(
        [
            np.atleast_1d(tail(left, cc, HH, params)[0]),
            z[0:-1:2],
            np.atleast_1d(tail(right, cc, HH, params)[0]),
        ]
    )
    return system.on(np.concatenate([left, x, right])), pack(p, cc, HH)


def _estimate(system, z, S, settings):
    """(mesh_errors, truncation_errors), each shape (5, 4) (module docstring)."""
    xc = system.mesh.x[::2]  # the solver's Richardson pair (strategy.solve_newton)
    coarse = system.on(xc)
    zc = interpolate_solution(system, z, xc)
    zc, Jc = _converge(coarse, zc, settings, "sensitivities: Richardson coarse mesh")
    mesh_err = np.abs(S - discrete_sensitivities(coarse, zc, Jc)) / 15.0
    trunc = np.zeros_like(S)
    for w in WIDENS:
        wide, zg = _wide(system, z, w)
        zw, Jw = _converge(wide, zg, settings, "sensitivities: truncation estimate")
        Sw = discrete_sensitivities(wide, zw, Jw)
        trunc = np.maximum(trunc, np.abs(Sw - S) / (1.0 - w**-ORDER))
    return mesh_err, trunc


def sensitivities(
    solution, *, estimate: bool = True, settings: SolverSettings = DEFAULT_SETTINGS
) -> Sensitivities:
    """The sensitivities of a ``Solution`` of the full model by method "newton" (module
    docstring), with error estimates unless ``estimate=False``.

    Raises
    ------
    ValueError
        A solution of another model or method (its discrete problem is not this one).
    ConvergenceError
        The re-converged state or a comparison mesh did not converge, or the Jacobian is
        singular at the solution.
    """
    t0 = time.perf_counter()
    if solution.model != "full" or solution.method != "newton":
        raise ValueError(
            "sensitivities need a solution of model 'full' by method 'newton' (the "
            "Hermite-Simpson system; the cavitation model's are not implemented); got model "
            f"{solution.model!r}, method {solution.method!r}"
        )
    system, z, J = solution_system(solution, settings)
    S = discrete_sensitivities(system, z, J)
    notes = []
    if system.mesh.x.size != np.size(solution.x):
        notes.append(
            f"beta = 0: computed on the solution's nodes subdivided to the pattern floor "
            f"2 alpha/{settings.n_pattern} ({system.mesh.x.size} nodes)"
        )
    if estimate:
        mesh_err, trunc = _estimate(system, z, S, settings)
    else:
        mesh_err = trunc = np.full_like(S, np.nan)
    return Sensitivities(
        params=solution.params,
        model=solution.model,
        values=S,
        errors=mesh_err + trunc,
        mesh_errors=mesh_err,
        truncation_errors=trunc,
        nodes=int(system.mesh.x.size),
        wall_s=time.perf_counter() - t0,
        notes=tuple(notes),
    )
