"""The cavitation model where full Sommerfeld has no unique steady state.

    python benchmarks/cavitation_nonunique.py [--lam0 100 400]

At the three random-box points where the full-Sommerfeld solver raises
NonUniqueSolutionError (issue 2's two, and the 300-point sample's (seed 42) second) and at (lam, alpha, beta) = (0.01, 0.5, 2),
where two isolated full-Sommerfeld states were found (shooting c = 0.84322, newton
c = 1.04082), solve model="cavitation" along two different paths (the default start
lam0 = 100 and lam0 = 400, i.e. a different continuation in lam) and print c, h*, mu, the
cavitated zones and the smallest two singular values of the exact (eps = 0) generalised
Jacobian at the solution against the largest one (ARPACK on its sparse LU, as
``numerics.non_unique``). Two paths agreeing to tol say the cavitating state is isolated
there. The unscaled sigma_min alone does not: it is 1e-15 .. 1e-12 at well-posed answers too
(6.5e-15 at (lam, alpha, beta) = (1e-3, 0.1, 0.3), 2.9e-13 at (0.05, 0.1, 1); the far-field
rows' scaling sets it, numerics/NOTES.md), so read it against a well-posed neighbour's.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import LinearOperator, splu, svds

from softlube import numerics as n
from softlube.numerics.discretisation.cavitation_rows import pack, residual_and_jacobian
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.errors import ConvergenceError
from softlube.numerics.reference_problems import random_box


def _index(count: int, seed: int, lam: float) -> int:
    return next(i for i, p in enumerate(random_box(count, seed)) if p.lam == lam)


POINTS = (
    random_box(40, 42)[_index(40, 42, 0.009588344357930809)],  # the issue-2 point
    random_box(200, 11)[_index(200, 11, 0.01188609195288267)],  # the second one
    random_box(300, 42)[_index(300, 42, 0.0014540959888245304)],  # the seed-42 sample's other
    n.Params(0.01, 0.5, 2.0, 0.0),
)


def singular_values(sol):
    params = sol.params
    m = make_mesh(sol.x, params)
    th = np.asarray(sol.theta)
    z = pack(sol.p, th, np.full(th.size, sol.h_star), np.interp(m.xm, sol.x, th), sol.c)
    P_s = float(np.abs(sol.p).max())
    J = residual_and_jacobian(m, z, params, sol.p_cav, P_s)[1]
    A = sps.bmat([[J.A, J.b[:, None]], [J.l[None, :], np.array([[J.d]])]], format="csc")
    lu, lut = splu(A), splu(A.T.tocsc())
    inv = LinearOperator(A.shape, matvec=lu.solve, rmatvec=lut.solve, dtype=float)
    s = svds(inv, k=2, tol=1e-10, random_state=0, return_singular_vectors=False)
    smax = svds(A, k=1, return_singular_vectors=False, random_state=0)[0]
    return sorted(1.0 / s), float(smax)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lam0", type=float, nargs="+", default=[100.0, 400.0], help="start speeds")
    a = ap.parse_args(argv)
    for params in POINTS:
        for lam0 in a.lam0:
            cav = replace(n.DEFAULT_SETTINGS.cavitation, lam_rigid=lam0)
            try:
                s = n.solve(
                    params,
                    tol=1e-6,
                    model="cavitation",
                    settings=replace(n.DEFAULT_SETTINGS, cavitation=cav),
                )
            except ConvergenceError as exc:
                print(f"{params} lam0={lam0:g}: ConvergenceError {exc}")
                continue
            smin, smax = singular_values(s)
            print(
                f"{params} lam0={lam0:g}: c={s.c:.10g} h*={s.h_star:.10g} mu={s.mu:.10g} "
                f"err={s.error_estimate:.1e} nodes={s.nodes} zones={len(s.cavitated_zones)} "
                f"sigma_min={smin[0]:.2e},{smin[1]:.2e} sigma_max={smax:.2e} wall={s.wall_s:.0f}s"
            )


if __name__ == "__main__":
    main()
