"""An independent route to a steady state: pseudo-transient relaxation (tests only).

The transient Reynolds equation at fixed load, in the scaling of the steady problem,

    dh/dt + d/dx (lam h*(x, t)) = 0,   p' = lam (h - h*)/h^3,   h = p + g(x) - c(t),
    int p dx = 4/3 at every t,

relaxes toward a steady state (h*(x) constant) by the physics of squeeze flow. It is
integrated by backward Euler, one linearised step per time step, on a FIXED mesh chosen
without looking at the solution (uniform spacing d0 on |x| < 1.3, graded outside), from
the smooth solution lifted by |beta|/2 (so h > 0 when the pattern is switched on). The
spatial rows are the Hermite-Simpson rows of :mod:`softlube.numerics.discretisation.hermite_simpson`; the mass of
interval i is lumped on node i+1. The time step grows while the film changes by less than
half its thickness per step. Nothing here uses continuation or mesh adaptation, so where
it converges it is an independent check of which steady state the solver returns.

What it shares with the Newton solver (so what it cannot check): the Hermite-Simpson
residual and Jacobian (``residual_and_jacobian``, hence the discretisation, the far-field
closure of :mod:`softlube.numerics.models.far_field` and the load row), the bordered solve, the
smooth start (a Newton solution) and the domain (``half_width`` with x_hat = 30). It
checks the branch (which steady state), not the discretisation or the truncation; for
those see tests/references/collocation.py, which shares only the equations.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from softlube import numerics as n
from softlube.numerics.discretisation.bordered import solve_linear
from softlube.numerics.discretisation.hermite_simpson import min_film, residual_and_jacobian
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.solvers.branch import half_width


def _fixed_nodes(X: float, d0: float, xc: float = 1.3) -> np.ndarray:
    right = [xc]
    while right[-1] < X:
        right.append(
            min(X, right[-1] + max(d0, 0.05 * right[-1] * (1 - math.exp(-(right[-1] - xc) / 0.3))))
        )
    right = np.array(right)
    mid = np.linspace(-xc, xc, int(2 * xc / d0) + 1)
    return np.concatenate([-right[::-1][:-1], mid, right[1:]])


def _film(m, z):
    return z[0:-1:2] + m.g - z[-1]


def relax(params: n.Params, d0: float = 2e-4, max_steps: int = 20000, tol: float = 1e-10):
    """Relax to a steady state; returns (c, h*) and the number of time steps.
    Raises RuntimeError when max_steps are not enough."""
    smooth = n.solve(replace(params, beta=0.0), tol=1e-8)
    x = _fixed_nodes(half_width(smooth.c, params.beta, 30.0), d0)
    m = make_mesh(x, params)
    z = np.empty(2 * x.size + 1)
    h = np.exp(np.interp(x, smooth.x, np.log(smooth.h)))  # the smooth film, positive
    z[-1] = smooth.c - 0.5 * abs(params.beta)
    z[0:-1:2] = h - x * x + smooth.c
    z[1:-1:2] = smooth.h_star
    tau = 1e-6  # lam * time step
    for step in range(max_steps):
        hold = _film(m, z)
        r, J = residual_and_jacobian(m, z, params)
        if np.abs(r).max() < tol:
            return z[-1], z[1], step
        # backward Euler, linearised at the old state: the rows h*_{i+1} - h*_i gain
        # (d_i/tau)(h_{i+1} - h_{i+1}^old), zero at z itself, so only the Jacobian changes
        w = m.d / tau
        J = replace(J, dd=J.dd.copy(), b=J.b.copy())
        J.dd[2:-1:2] += w
        J.b[2:-1:2] -= w
        dz = solve_linear(J, -r)
        t = 1.0
        while not min_film(m, z + t * dz, params) > 0.0:
            t *= 0.5
        z = z + t * dz
        change = np.abs(_film(m, z) / hold - 1.0).max()
        tau *= min(3.0, max(0.3, 0.5 / max(change, 1e-12))) if t == 1.0 else 0.3
    raise RuntimeError(f"relaxation did not reach a steady state in {max_steps} steps")


if __name__ == "__main__":  # python tests/references/relaxation.py LAM ALPHA BETA PHASE D0 [D0 ...]
    import sys
    import time

    lam, alpha, beta, phase = map(float, sys.argv[1:5])
    for d0 in map(float, sys.argv[5:]):
        t0 = time.perf_counter()
        c, h_star, steps = relax(n.Params(lam, alpha, beta, phase), d0=d0)
        print(
            f"d0={d0:g}  c={c:.12g}  h*={h_star:.12g}  steps={steps}  "
            f"wall_s={time.perf_counter() - t0:.1f}"
        )
