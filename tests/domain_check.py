"""Test helper: a solution's discrete problem re-solved on its own nodes in |x| <= x_hat w
(w = sqrt(max(1, |c| + |beta|/2))), so that only the far-field truncation changes."""

import numpy as np

from softlube.numerics.discretisation.forces import forces
from softlube.numerics.discretisation.hermite_simpson import System, pack
from softlube.numerics.solvers.branch import half_width
from softlube.numerics.solvers.newton import newton


def restricted(sol, x_hat):
    """(system, z, (c, h*, mu)) on the nodes of ``sol`` with |x| <= x_hat w, re-solved."""
    P = sol.params
    keep = np.abs(sol.x) <= half_width(sol.c, P.beta, x_hat)
    system = System.build(sol.x[keep], P)
    z = newton(system, pack(sol.p[keep].copy(), sol.c, sol.h_star), step_tol=1e-13).z
    return system, z, np.array([z[-1], z[1], forces(system.mesh, z, P).mu])
