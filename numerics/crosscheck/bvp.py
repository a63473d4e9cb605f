"""Second, independent method: scipy.integrate.solve_bvp (4th-order collocation with its
own residual-controlled mesh refinement) on the same truncated problem,

    y = (p, Lam),   p' = lam (h - h*)/h^3,   Lam' = p,   unknown parameters (c, h*),
    p(x_0) = T(x_0),  Lam(x_0) = 0,  p(x_n) = T(x_n),  Lam(x_n) + W_tail = 4/3,

with the model's flux law and far-field closure T, W_tail (:mod:`softlube.numerics.models.full_sommerfeld`). Its
initial guess is the Newton solution at a loose tolerance (``settings.bvp_guess_tol``) on
its (coarse) mesh: solve_bvp
then converges to its own discrete solution, so agreement with the Newton method at
tight tolerance checks the solver (its own collocation Newton and sparse LU), the mesh
control and the error estimate, not the guess. It does not check the discretisation:
solve_bvp's 3-stage Lobatto IIIA collocation is the Hermite-Simpson scheme (the same
interval equation, and Lam' = p collocated is the Hermite load quadrature), so on one mesh
both methods have the same discrete solution (measured: 1.3e-15 relative,
``softlube verify --only mesh_order_bvp``).

:func:`solve_bvp_on_mesh` is the fixed-mesh entry point (refinement disabled) used to
measure the order (``numerics.fixed_mesh``).

The error estimate is the sum of two parts, as in :mod:`softlube.numerics.solvers.strategy`:

- mesh: the change of (c, h*, mu) between solve_bvp at its tolerance and at 10x tighter
  (relative, :mod:`softlube.numerics.relative_error`);
- far-field truncation: the approach of :mod:`softlube.numerics.solvers.truncation` with solve_bvp as the solver.
  The converged solution is extended to |x| <= w X for w in ``truncation.WIDENS`` (the
  far-field nodes of ``truncation.extension_nodes``, the pressure series as the start there,
  the interior nodes shared, so the interior collocation residuals are already below the
  tolerance and solve_bvp refines only where the new nodes need it), re-solved at the same
  tolerance, and err(X) = max_w SAFETY(w) |Q(w X) - Q(X)| / scale with SAFETY(w) =
  1/(1 - w^-5). The domain is the Newton guess's, chosen for the guess's tolerance
  (``settings.bvp_guess_tol``), so at a tighter tol its truncation can matter: where the
  truncation part exceeds tol/2 the 2X solution becomes the solution and its own
  truncation is estimated the same way (at most ``MAX_WIDENINGS`` times).
"""

from __future__ import annotations

import time

import numpy as np
from scipy.integrate import solve_bvp

from ..errors import ConvergenceError, Status
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from ..relative_error import max_relative_error, relative_errors
from ..settings import DEFAULT_SETTINGS, SolverSettings
from ..solution import Solution
from ..solvers.full_hooks import solve_newton
from ..solvers.truncation import ORDER, WIDENS, extension_nodes
from .bvp_problem import bvp_functions, bvp_scalars, collocation_residual, references, run_bvp
from .fixed_mesh import DiscreteSolution

__all__ = ["MAX_WIDENINGS", "solve_bvp_method", "solve_bvp_on_mesh"]

MAX_WIDENINGS = 3  # the 2X solution replaces the solution at most this many times


_FIXED = "solve_bvp on a fixed mesh"


def _fixed_mesh_call(system, params: Params, x, y, k, iters: int):
    """One solve_bvp call that may not refine x (max_nodes = x.size, a tolerance it cannot
    meet); ConvergenceError if its Jacobian was singular or it changed the mesh."""
    fun, fun_jac, bc, bc_jac = system
    with np.errstate(all="ignore"):
        res = solve_bvp(
            fun, bc, x, y, p=k, fun_jac=fun_jac, bc_jac=bc_jac,
            tol=1e-13, bc_tol=1e-13, max_nodes=x.size,
        )  # fmt: skip
    if res.status == 2 or not np.array_equal(res.x, x):
        why = (
            res.message if res.status == 2 else f"changed the mesh ({x.size} -> {res.x.size} nodes)"
        )
        raise ConvergenceError(
            f"{_FIXED}: {why}",
            iterations=iters + int(res.niter),
            params=params.to_dict(),
            stage=_FIXED,
            status=Status.BVP,
        )
    return res


def solve_bvp_on_mesh(
    params: Params,
    x,
    start,
    *,
    model: Model = FULL_SOMMERFELD,
    residual_tol: float = 1e-11,
    max_calls: int = 12,
) -> DiscreteSolution:
    """solve_bvp's collocation solution on the fixed nodes ``x``: no node is added.

    For measuring the method's mesh order (``numerics.fixed_mesh``). The unknowns and the
    reference functions are those of :func:`solve_bvp_method`, with the reference spline
    through ``start`` (any solution with ``x``, ``p``, ``c``, ``h_star``; the method uses the
    loose Newton solution). solve_bvp is called with ``max_nodes = x.size`` and a tolerance
    it cannot meet (1e-13), so after its Newton iterations it stops (status 1, "nodes
    exceeded") instead of refining; the call is repeated from its result until the
    collocation residual (:func:`collocation_residual`, computed independently of
    solve_bvp) is below ``residual_tol``. Raises ``ConvergenceError`` if it is not, if the
    mesh changed, or if solve_bvp reports a singular Jacobian.

    The reference spline's knots should be nodes of ``x`` (e.g. ``x`` a subdivision of
    ``start.x``): the spline's p''' jumps at its knots, and a knot inside an interval
    costs that interval one order.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 3 or not np.all(np.diff(x) > 0):
        raise ValueError("x must be a 1-d increasing array of at least 3 nodes")
    refs = references(start.x, start.p)
    system = bvp_functions(params, model, x[0], x[-1], *refs)
    y = np.zeros((2, x.size))
    k = np.array([start.c, start.h_star])
    iters, resid = 0, np.inf
    for _ in range(max_calls):
        res = _fixed_mesh_call(system, params, x, y, k, iters)
        iters += int(res.niter)
        y, k = res.y, res.p
        resid = collocation_residual(params, model, refs, x, y, k)
        if resid <= residual_tol:
            break
    else:
        raise ConvergenceError(
            f"{_FIXED}: collocation residual {resid:.2e} > {residual_tol:g} after {max_calls} calls",
            residual=resid,
            iterations=iters,
            params=params.to_dict(),
            stage=_FIXED,
            status=Status.BVP,
        )
    c, H, mu = bvp_scalars(res, params, model, refs[0])[:3]
    return DiscreteSolution(
        method="bvp",
        params=params,
        x=x,
        p=res.y[0] + refs[0](x),
        c=float(c),
        h_star=float(H),
        mu=float(mu),
        work=int(x.size - 1),
        steps=0,
        iterations=iters,
        residual=resid,
    )


def _truncation(params, model, res, refs, bvp_tol, max_nodes):
    """Relative truncation estimate of ``res`` (module docstring), the widest re-solve and
    its references, and the solve_bvp iterations spent."""
    c, H = res.p
    x = res.x
    p = res.y[0] + refs[0](x)
    q = bvp_scalars(res, params, model, refs[0])[:3]
    rel = np.zeros(3)
    iters = 0
    for w in WIDENS:
        right = extension_nodes(x[-1], x[-1] - x[-2], w * x[-1], params)
        left = -extension_nodes(-x[0], x[1] - x[0], -w * x[0], params)[::-1]
        tail = [model.pressure_tail(t, c, H, params)[0] for t in np.concatenate([left, right])]
        xw = np.concatenate([left, x, right])
        pw = np.concatenate([tail[: left.size], p, tail[left.size :]])
        refs_w = references(xw, pw)
        wide = run_bvp(params, model, refs_w, xw, np.zeros((2, xw.size)), res.p, bvp_tol, max_nodes)
        iters += int(wide.niter)
        safety = 1.0 / (1.0 - w**-ORDER)
        q_w = bvp_scalars(wide, params, model, refs_w[0])[:3]
        rel = np.maximum(rel, safety * relative_errors(q, q_w))
    return float(rel.max()), wide, refs_w, iters


def solve_bvp_method(
    params: Params,
    tol: float = 1e-8,
    *,
    settings: SolverSettings = DEFAULT_SETTINGS,
    model: Model = FULL_SOMMERFELD,
) -> Solution:
    """Solve with scipy's solve_bvp (see module docstring)."""
    t0 = time.perf_counter()
    max_nodes = settings.bvp_max_nodes
    guess = solve_newton(params, tol=settings.bvp_guess_tol, settings=settings, model=model)
    refs = references(guess.x, guess.p)  # the loose mesh resolves the pattern and the films
    res2, err, bvp_tol, iters = _tighten(params, model, refs, guess, tol, settings)
    # far-field truncation (module docstring); widen where it exceeds tol/2
    for _ in range(MAX_WIDENINGS):
        err_trunc, wide, refs_w, it = _truncation(params, model, res2, refs, bvp_tol, max_nodes)
        iters += it
        if err_trunc <= 0.5 * tol:
            break
        res2, refs = wide, refs_w
    else:
        raise ConvergenceError(
            f"solve_bvp: far-field truncation {err_trunc:.2e} above tol/2 = {0.5 * tol:.1e} "
            f"after {MAX_WIDENINGS} domain doublings (|x| <= {res2.x[-1]:g})",
            residual=err_trunc,
            iterations=iters,
            params=params.to_dict(),
            stage="solve_bvp truncation",
            status=Status.TRUNCATION,
        )
    # the mesh and the far-field truncation errors add
    return _solution(params, model, res2, refs, err + err_trunc, iters, time.perf_counter() - t0)


def _tighten(params: Params, model: Model, refs, guess: Solution, tol: float, settings):
    """solve_bvp from the guess at tol, tol/10, ... until two rounds agree to tol: (the last
    result, their relative difference, its solve_bvp tol, iterations)."""
    max_nodes = settings.bvp_max_nodes
    x = guess.x
    y = np.zeros((2, x.size))
    k = np.array([guess.c, guess.h_star])
    # solve_bvp's tol bounds the relative collocation residual, not the error in the
    # scalars: tighten it by 10x per round until successive rounds agree to tol.
    bvp_tol = tol
    res_prev = run_bvp(params, model, refs, x, y, k, bvp_tol, max_nodes)
    q_prev = bvp_scalars(res_prev, params, model, refs[0])
    iters = int(res_prev.niter)
    for _ in range(settings.bvp_rounds):
        bvp_tol /= 10.0
        res2 = run_bvp(params, model, refs, res_prev.x, res_prev.y, res_prev.p, bvp_tol, max_nodes)
        iters += int(res2.niter)
        q2 = bvp_scalars(res2, params, model, refs[0])
        err = max_relative_error(q2[:3], q_prev[:3])
        if err <= tol:
            break
        res_prev, q_prev = res2, q2
    else:
        raise ConvergenceError(
            f"solve_bvp did not reach tol={tol:g} (estimate {err:.2e})",
            residual=err,
            iterations=iters,
            params=params.to_dict(),
            stage="solve_bvp refinement",
            status=Status.BVP,
        )
    return res2, err, bvp_tol, iters


def _solution(params: Params, model: Model, res2, refs, err: float, iters: int, wall_s: float):
    """The Solution of the solve_bvp result ``res2`` with the estimate ``err``."""
    c2, H2, mu2, wall, shear, pres, lift, cum_drag, cum_lift = bvp_scalars(
        res2, params, model, refs[0]
    )
    xs = res2.x
    ps = res2.y[0] + refs[0](xs)
    return Solution(
        params=params,
        model=model.name,
        method="bvp",
        x=xs,
        p=ps,
        h=model.film(ps, model.surface(xs, params), c2),
        c=float(c2),
        h_star=float(H2),
        mu=float(mu2),
        drag=float(wall),
        drag_shear=float(shear),
        drag_pressure=float(pres),
        load=float(lift),
        error_estimate=float(err),
        nodes=int(xs.size),
        iterations=iters,
        wall_s=wall_s,
        cumulative_drag_values=cum_drag,
        cumulative_lift_values=cum_lift,
    )
