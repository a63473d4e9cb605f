"""Scaling of the Newton solver: cost per Newton step and per solve against N, and N against
1/alpha and 1/lam.

* per step: a converged solution is carried (cubic Hermite interpolation) onto meshes of N
  nodes (the same node distribution, N scaled); one Newton step = residual + bordered
  Jacobian + bordered solve, timed (best of repeats: the machine is shared) next to the
  bordered tridiagonal solve alone, and the border's inner product by BLAS and by einsum;
  the log-log slope of time against N is fitted (1 means O(N)).
* per solve: the solve's wall time against its node count over tol = 1e-4 ... 1e-10.
* N(alpha), N(lam): nodes of the tol = 1e-8 solve, and the log-log slope of N against
  1/alpha (lam = 5, beta = 1) and against 1/lam (alpha = 0.1, beta = 0 and beta = 1).

Everything is measured in one run; the functions return JSON-ready dicts.
"""

from __future__ import annotations

import time

import numpy as np

from ...numerics import ConvergenceError, Params, solve
from ...numerics.discretisation.adaptation import interpolate_solution
from ...numerics.discretisation.hermite_simpson import System, pack

__all__ = ["SCENE", "n_growth", "per_solve", "per_step", "run", "slope"]

#: the paper's profile case, the default scene of the per-step and per-solve scalings
SCENE = Params(0.5, 0.1, 1.0)


def slope(x, y) -> float:
    """Least-squares slope of log y against log x."""
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def _best_time(f, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return float(np.min(ts))  # the least-disturbed run (the machine is shared)


def per_step(
    params: Params = SCENE, sizes=(1000, 3000, 10_000, 30_000, 100_000), repeats: int = 7
) -> dict:
    """Time of one Newton step and of one bordered solve against N (module docstring)."""
    s = solve(params, tol=1e-8)
    base = System.build(s.x, params)
    z0 = pack(s.p, s.c, s.h_star)
    rows = []
    for N in sizes:
        x = np.interp(np.linspace(0, s.x.size - 1, N), np.arange(s.x.size), s.x)
        system = System.build(x, params)
        z = interpolate_solution(base, z0, x)
        r, J = system.residual(z)

        def step(system=system, z=z):
            r, J = system.residual(z)
            system.solve(J, -r)

        t_step = _best_time(step, repeats)
        t_solve = _best_time(lambda J=J, r=r: System.solve(J, -r), repeats)
        # the border's inner product l.V, by BLAS (what bordered.solve_linear does) and by
        # einsum (no BLAS): multi-threaded BLAS on a loaded machine shows up here
        V = np.ones_like(J.l)
        t_blas = _best_time(lambda J=J, V=V: J.l @ V, repeats)
        t_einsum = _best_time(lambda J=J, V=V: np.einsum("i,i->", J.l, V), repeats)
        rows.append(
            {
                "N": int(N),
                "newton_step_s": t_step,
                "bordered_solve_s": t_solve,
                "step_over_solve": t_step / t_solve,
                "blas_dot_s": t_blas,
                "einsum_dot_s": t_einsum,
            }
        )
    return {
        "params": params.to_dict(),
        "rows": rows,
        "slope_step": slope([r["N"] for r in rows], [r["newton_step_s"] for r in rows]),
        "slope_solve": slope([r["N"] for r in rows], [r["bordered_solve_s"] for r in rows]),
    }


def per_solve(params: Params = SCENE, tols=(1e-4, 1e-6, 1e-8, 1e-10)) -> dict:
    rows = []
    for tol in tols:
        s = solve(params, tol=tol)
        rows.append({"tol": tol, "nodes": s.nodes, "wall_s": s.wall_s, "iterations": s.iterations})
    return {
        "params": params.to_dict(),
        "rows": rows,
        "slope_wall_vs_nodes": slope([r["nodes"] for r in rows], [r["wall_s"] for r in rows]),
    }


def n_growth(
    alphas=(0.4, 0.2, 0.1, 0.05, 0.025), lams=(1.0, 0.3, 0.1, 0.03, 0.01), tol: float = 1e-8
) -> dict:
    """Nodes of the tol solve against 1/alpha (lam 5, beta 1) and 1/lam (alpha 0.1)."""
    a_rows = [{"alpha": a, "nodes": solve(Params(5.0, a, 1.0), tol=tol).nodes} for a in alphas]
    out = {
        "tol": tol,
        "alpha": {
            "lam": 5.0,
            "beta": 1.0,
            "rows": a_rows,
            "slope_vs_inv_alpha": slope(
                [1 / r["alpha"] for r in a_rows], [r["nodes"] for r in a_rows]
            ),
        },
    }
    for beta in (0.0, 1.0):
        rows = []
        for lam in lams:
            try:
                rows.append({"lam": lam, "nodes": solve(Params(lam, 0.1, beta), tol=tol).nodes})
            except ConvergenceError as exc:  # recorded, not hidden
                rows.append({"lam": lam, "nodes": None, "failure": str(exc)})
        ok = [r for r in rows if r["nodes"]]
        out[f"lam_beta{beta:g}"] = {
            "alpha": 0.1,
            "beta": beta,
            "rows": rows,
            "slope_vs_inv_lam": slope([1 / r["lam"] for r in ok], [r["nodes"] for r in ok]),
        }
    return out


def run(quick: bool = False) -> dict:
    if quick:
        return {
            "per_step": per_step(sizes=(1000, 4000, 16000), repeats=3),
            "per_solve": per_solve(Params(5.0, 0.1, 0.0), tols=(1e-4, 1e-7)),
            "n_growth": n_growth(alphas=(0.2, 0.1), lams=(1.0, 0.3)),
        }
    return {"per_step": per_step(), "per_solve": per_solve(), "n_growth": n_growth()}
