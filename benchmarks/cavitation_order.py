"""Measured convergence order of the cavitation scheme on fixed meshes.

    python benchmarks/cavitation_order.py [LAM ALPHA BETA] [--tol 1e-6]

Solves the scene with model="cavitation" (default: the smooth cylinder lam = 1000,
alpha = 0.1, beta = 0, and then the pattern lam = 100, alpha = 0.1, beta = 1), takes the
returned mesh, and re-solves the same discrete problem (exact complementarity, no
adaptation) on that mesh with every interval split into k = 1, 2, 4, 8 equal parts. With
Q_k = (c, h*, mu) on the k-split mesh, the observed order between successive splits is

    q = log2( |Q_k - Q_2k| / |Q_2k - Q_4k| ),

printed for each of c, h*, mu. It sets the Richardson divisor 2^q - 1 of
``numerics.cavitation_solver``.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from softlube import numerics as n
from softlube.numerics.discretisation.cavitation_forces import scalars
from softlube.numerics.discretisation.cavitation_meshes import interpolate
from softlube.numerics.discretisation.cavitation_rows import pack
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.cavitation_context import CavitationContext


def split(x: np.ndarray, k: int) -> np.ndarray:
    t = np.arange(k) / k
    inner = (x[:-1, None] + (x[1:] - x[:-1])[:, None] * t[None, :]).ravel()
    return np.append(inner, x[-1])


def quantities(params, sol, k: int):
    m0 = make_mesh(sol.x, params)
    theta = np.asarray(sol.theta)
    z0 = pack(sol.p, theta, np.full(sol.x.size, sol.h_star), np.interp(m0.xm, sol.x, theta), sol.c)
    m, z = interpolate(m0, z0, params, split(sol.x, k))
    path = CavitationContext(sol.p_cav, 1.0, DEFAULT_SETTINGS)
    path.eps = 0.0
    path.cavity_weight = 1.0  # the scheme's reformation rows, as at the solver's target
    m, z = path.solve(m, z, params, "order study", 1e-13, max_iter=60)
    rounding = DEFAULT_SETTINGS.cavitation.front_p_rounding
    return scalars(m, z, params, sol.p_cav, rounding), m.x.size


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene", nargs="*", type=float)
    ap.add_argument("--tol", type=float, default=1e-6)
    a = ap.parse_args(argv)
    scenes = [tuple(a.scene)] if a.scene else [(1000.0, 0.1, 0.0), (100.0, 0.1, 1.0)]
    for lam, alpha, beta in scenes:
        params = n.Params(lam, alpha, beta)
        sol = n.solve(params, tol=a.tol, model="cavitation")
        rows = [quantities(params, sol, k) for k in (1, 2, 4, 8)]
        print(f"lam={lam:g} alpha={alpha:g} beta={beta:g}: zones {len(sol.cavitated_zones)}")
        for k, (q, nodes) in zip((1, 2, 4, 8), rows, strict=True):
            print(f"  split {k}: nodes {nodes:6d}  c={q[0]:.12g}  h*={q[1]:.12g}  mu={q[2]:.12g}")
        for j in range(len(rows) - 2):
            d1 = np.abs(rows[j][0] - rows[j + 1][0])
            d2 = np.abs(rows[j + 1][0] - rows[j + 2][0])
            qs = [
                math.log2(u / v) if v > 0 and u > 0 else math.nan
                for u, v in zip(d1, d2, strict=True)
            ]
            print(
                f"  order (splits {2**j},{2 ** (j + 1)},{2 ** (j + 2)}): "
                f"c {qs[0]:.2f}  h* {qs[1]:.2f}  mu {qs[2]:.2f}  "
                f"(|dQ| {d1[0]:.1e} {d1[1]:.1e} {d1[2]:.1e})"
            )


if __name__ == "__main__":
    main()
