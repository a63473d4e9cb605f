"""The Hermite-Simpson discretisation: analytic Jacobian vs finite differences, and the
measured order of convergence (the slope is the claim: 4 for c, h*, mu)."""

import math

import numpy as np
import pytest

from softlube import numerics as n
from softlube.numerics.discretisation.bordered import solve_linear
from softlube.numerics.discretisation.forces import forces
from softlube.numerics.discretisation.hermite_simpson import (
    System,
    pack,
    residual_and_jacobian,
    unpack,
)
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.solvers.newton import newton
from softlube.verification.slopes import fit_slope


@pytest.mark.parametrize(
    "lam, alpha, beta, phase",
    [(0.7, 0.3, 1.3, 0.4), (50.0, 0.1, 0.0, 0.0), (0.01, 0.05, -2.0, 2.0)],
)
def test_jacobian_matches_finite_differences(lam, alpha, beta, phase):
    params = n.Params(lam, alpha, beta, phase)
    x = np.sort(np.concatenate([np.linspace(-6, 6, 31), [-5.5, 0.01, 3.3]]))
    mesh = make_mesh(x, params)
    rng = np.random.default_rng(1)
    c = -1.0
    p = 0.5 * np.exp(-x * x) + 0.01 * rng.standard_normal(x.size)
    # keep h > 0 for the random state (the residual is only defined there)
    p = np.maximum(p, -(mesh.g - c) + 0.2)
    z = pack(p, c, 1.7)
    _, jac = residual_and_jacobian(mesh, z, params)
    J = jac.to_dense()
    Jfd = np.zeros_like(J)
    for j in range(z.size):
        e = 1e-6 * max(1.0, abs(z[j]))
        dz = np.zeros(z.size)
        dz[j] = e
        Jfd[:, j] = (
            residual_and_jacobian(mesh, z + dz, params, False)[0]
            - residual_and_jacobian(mesh, z - dz, params, False)[0]
        ) / (2 * e)
    err = np.abs(J - Jfd).max() / np.abs(Jfd).max()
    # central differences with step 1e-6: truncation ~1e-12 x third derivatives, rounding ~1e-10
    assert err < 1e-7, f"Jacobian differs from central differences by {err:.2e} (relative)"
    # the bordered banded solve inverts the same matrix, backward stably: the residual is
    # at rounding level relative to |J| |x| (measured <= 5e-16 on these cases)
    rhs = rng.standard_normal(z.size)
    x = solve_linear(jac, rhs)
    backward = np.abs(J @ x - rhs).max() / (np.abs(J).max() * np.abs(x).max())
    assert backward < 1e-13, f"backward error {backward:.1e}"


def _solve_fixed_mesh(params, n_int, X=30.0, z0=None, x0=None):
    s = np.linspace(-1.0, 1.0, n_int + 1)
    x = X * np.sinh(4.0 * s) / math.sinh(4.0)
    mesh = make_mesh(x, params)
    if z0 is None:
        ref = n.solve(params, tol=1e-6)
        p = np.interp(x, ref.x, ref.p)
        z0 = pack(p, ref.c, ref.h_star)
    else:
        p = np.interp(x, x0, unpack(z0)[0])
        _, c, H = unpack(z0)
        z0 = pack(p, c[0], H[0])
    res = newton(System(mesh, params), z0, step_tol=1e-13)
    _, c, H = unpack(res.z)
    return np.array([c[0], H[0], forces(mesh, res.z, params).mu]), res.z, x


@pytest.mark.parametrize("lam, beta, alpha", [(2.0, 0.0, 0.1), (20.0, 1.0, 1.0)])
def test_mesh_convergence_order_is_four(lam, beta, alpha):
    """Errors against a 16x finer mesh on a fixed graded family: slope of log err vs log dx."""
    params = n.Params(lam, alpha, beta)
    sizes = [200, 400, 800, 1600]
    z, x = None, None
    out = []
    for m in [*sizes, 25600]:
        qm, z, x = _solve_fixed_mesh(params, m, z0=z, x0=x)
        out.append(qm)
    ref = out[-1]
    errs = np.abs(np.array(out[:-1]) - ref) / np.abs(ref)
    for k, name in enumerate(["c", "h*", "mu"]):
        slope = fit_slope(1.0 / np.array(sizes), errs[:, k]).slope
        assert abs(slope - 4.0) < 0.3, f"{name}: measured order {slope:.2f}, errors {errs[:, k]}"
