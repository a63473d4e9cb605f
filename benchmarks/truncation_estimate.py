"""The truncation estimate against the measured truncation error.

    python benchmarks/truncation_estimate.py                 # the panel and a long wave
    python benchmarks/truncation_estimate.py 20 1 1 0        # one case: LAM ALPHA BETA PHASE

For each case: a tol-1e-10 solution on |x| <= 90 w (w = sqrt(max(1, |c| + |beta|/2))); its
nodes in |x| <= x_hat w re-solved for x_hat = 10, 20, 30, 45, 60 (only the truncation
changes); the measured truncation error (relative, max over c, h*, mu, against x_hat = 90)
and numerics.truncation's estimate on the restricted problem, with their ratio.
"""

import dataclasses
import sys

import numpy as np

from softlube import numerics as n
from softlube.numerics.discretisation.forces import forces
from softlube.numerics.discretisation.hermite_simpson import System, pack
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.branch import half_width
from softlube.numerics.solvers.full_hooks import solve_newton
from softlube.numerics.solvers.newton import newton
from softlube.numerics.solvers.truncation import truncation_estimate


def _restricted(sol, x_hat):
    P = sol.params
    keep = np.abs(sol.x) <= half_width(sol.c, P.beta, x_hat)
    system = System.build(sol.x[keep], P)
    z = newton(system, pack(sol.p[keep].copy(), sol.c, sol.h_star), step_tol=1e-13).z
    return system, z, np.array([z[-1], z[1], forces(system.mesh, z, P).mu])


def main(argv):
    cases = (
        {"case": n.Params(*map(float, argv[:4]))}
        if argv
        else {**PANEL, "long_wave": n.Params(20.0, 1.0, 1.0, 0.0)}
    )
    wide = dataclasses.replace(DEFAULT_SETTINGS, x_hat=90.0)
    for name, P in cases.items():
        sol = solve_newton(P, tol=1e-10, settings=wide)
        q_ref = _restricted(sol, 90.0)[2]
        out = []
        for x_hat in (10.0, 20.0, 30.0, 45.0, 60.0):
            system, z, q = _restricted(sol, x_hat)
            true = relative_errors(q_ref, q).max()
            est = truncation_estimate(system, z).estimate
            out.append(f"x_hat {x_hat:g}: true {true:.1e} est {est:.1e} ({est / true:.2f})")
        print(f"{name:12s} " + " | ".join(out), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
