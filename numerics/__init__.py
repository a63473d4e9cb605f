"""softlube.numerics: the equations of each model, and the solvers that take a model.

The dimensionless fixed-load problem (paper eqs. 6a-c, overbars dropped)::

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,            int p dx = 4/3,

lengths in units of ell = (3 L R K/2)^(1/3), heights in ell^2/(2R), pressure in 3L/(4 ell).

Components
----------
Params, Solution, SolvePath, ConvergenceError (with its Status), NonUniqueSolutionError,
SolverSettings
    parameter and result records; the path a solve took; the error a failed solve raises
    (with diagnostics and a status code); every budget and tolerance of the solvers.
solve(params, tol=1e-8, method="newton", *, model="full", start=None, settings=..., p_cav=0)
    one point of any model of the registry MODELS (full, cavitation, rigid, homogenised,
    dry, auto) by any method of METHODS (newton, bvp, shooting).
dry_contact(alpha, beta, phase=0.0) -> DryContact
    the lam -> 0 dry contact, exact (patch ends by root finding, closed-form integrals).

Layout (folders are layers; each module has one job; docs/design.md is the design,
numerics/NOTES.md the numerical design)
--------------------------------------------------------------------------------------
params, settings, errors, solution, path, relative_error
    the records: parameters, every budget and tolerance, the errors a failed solve raises,
    the result, the path it took; the relative error every comparison uses.
solve
    the public entry point: validation, the model registry MODELS, the methods METHODS.
physical
    SI units <-> (lam, alpha, beta): the scales of a real contact and dimensional outputs.
reference_problems
    named parameter sets shared by tests, benchmarks and verification.
plotting
    plots of a solution and of a sweep on given matplotlib Axes (matplotlib on first use).
friction_extrema
    the critical beta (peak of mu(beta)) and beta_0 (mu = mu0) by Newton on the exact
    sensitivities, with error estimates.
overflow, files
    inputs whose arithmetic overflows doubles refused as ValueError (``solve``); atomic
    file writes from a new random O_EXCL temporary (what every writer uses).
models/
    the equations of each model (:mod:`softlube.numerics.models`): where a new model goes.
discretisation/
    meshes, the Hermite-Simpson rows and Jacobians, linear solves, forces, compiled loops.
solvers/
    Newton, continuation (natural, arclength: where a new continuation parameter goes),
    the strategy, the truncation estimate, non-uniqueness; the cavitation solver.
crosscheck/
    independent methods for the full model (solve_bvp, shooting, fixed meshes): where a new
    solver method goes.
reduced/
    the rigid, homogenised and dry models solved, the exact dry contact, ``model="auto"``.
sweeps/
    resumable parameter sweeps on any Executor.
fit/
    contact parameters from a measured Stribeck curve (``softlube.fit``).
"""

from .errors import ConvergenceError, NonUniqueSolutionError, Status
from .params import Params
from .path import PathStep, SolvePath
from .reduced.dry_contact import DryContact, dry_contact
from .settings import DEFAULT_SETTINGS, SolverSettings
from .solution import Solution
from .solve import METHODS, MODELS, solve

__all__ = [
    "DEFAULT_SETTINGS",
    "METHODS",
    "MODELS",
    "ConvergenceError",
    "DryContact",
    "NonUniqueSolutionError",
    "Params",
    "PathStep",
    "Solution",
    "SolvePath",
    "SolverSettings",
    "Status",
    "dry_contact",
    "solve",
]
