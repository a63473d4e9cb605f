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
from softlube.numerics.models import far_field
from softlube.numerics.models.full_sommerfeld import FULL_SOMMERFELD
from softlube.numerics.models.homogenised import HOMOGENISED
from softlube.numerics.solvers.newton import newton
from softlube.verification.slopes import fit_slope


def _random_state(x, params, model, rng):
    """An admissible random state: h above the model's film floor by 0.2 everywhere (the
    residual is only defined above it)."""
    mesh = make_mesh(x, params, model)
    c = -1.0
    p = 0.5 * np.exp(-x * x) + 0.01 * rng.standard_normal(x.size)
    p = np.maximum(p, -(mesh.g - c) + model.film_floor(params) + 0.2)
    z = pack(p, c, 1.7)
    assert System(mesh, params, model).admissible(z)  # at the Hermite midpoints too
    return mesh, z


@pytest.mark.parametrize(
    "lam, alpha, beta, phase, model",
    [
        (0.7, 0.3, 1.3, 0.4, FULL_SOMMERFELD),
        (50.0, 0.1, 0.0, 0.0, FULL_SOMMERFELD),
        (0.01, 0.05, -2.0, 2.0, FULL_SOMMERFELD),
        (0.7, 0.3, 1.3, 0.4, HOMOGENISED),
        (2.0, 0.05, -2.0, 0.0, HOMOGENISED),
    ],
    ids=["full-pattern", "full-smooth", "full-strong", "homogenised", "homogenised-strong"],
)
def test_jacobian_matches_finite_differences(lam, alpha, beta, phase, model):
    params = n.Params(lam, alpha, beta, phase)
    x = np.sort(np.concatenate([np.linspace(-6, 6, 31), [-5.5, 0.01, 3.3]]))
    rng = np.random.default_rng(1)
    mesh, z = _random_state(x, params, model, rng)
    _, jac = residual_and_jacobian(mesh, z, params, True, model)
    J = jac.to_dense()
    Jfd = np.zeros_like(J)
    for j in range(z.size):
        e = 1e-6 * max(1.0, abs(z[j]))
        dz = np.zeros(z.size)
        dz[j] = e
        Jfd[:, j] = (
            residual_and_jacobian(mesh, z + dz, params, False, model)[0]
            - residual_and_jacobian(mesh, z - dz, params, False, model)[0]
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


def test_homogenised_rows_at_beta_zero_are_the_full_rows():
    """With no pattern the period averages are the plain powers (<h^-n> = b^-n at a = 0),
    so the two models' residuals agree to rounding."""
    params = n.Params(3.0, 0.1, 0.0)
    x = np.linspace(-6, 6, 61)
    mesh, z = _random_state(x, params, FULL_SOMMERFELD, np.random.default_rng(2))
    r_full = residual_and_jacobian(mesh, z, params, False)[0]
    r_hom = residual_and_jacobian(make_mesh(x, params, HOMOGENISED), z, params, False, HOMOGENISED)[
        0
    ]
    assert np.abs(r_hom - r_full).max() <= 1e-13 * np.abs(r_full).max()


def test_homogenised_states_below_the_pattern_amplitude_are_inadmissible():
    """The averages exist only where the mean gap exceeds |beta|/2 (no crest touches)."""
    params = n.Params(0.05, 0.1, -1.0)
    x = np.linspace(-6, 6, 61)
    system = System.build(x, params, HOMOGENISED)
    c = -0.4  # b = x^2 + 0.4 + p: p = 0 leaves b < |beta|/2 = 0.5 near x = 0, p = 0.2 not
    low = pack(np.zeros(x.size), c, 1.0)
    high = pack(np.full(x.size, 0.2), c, 1.0)
    assert not system.admissible(low) and system.trial(low) == (None, None)
    assert system.admissible(high) and system.trial(high)[0] is not None


def test_end_terms_are_computed_when_the_system_is_built():
    """The far-field end terms belong to the domain's ends and the pattern: built with the
    system, shared by the systems at other lam, rebuilt for another pattern, and absent for a
    model whose rows do not run compiled."""
    params = n.Params(2.0, 0.3, 1.0, 0.5)
    x = np.linspace(-7.5, 8.0, 41)
    system = System.build(x, params)
    ref = far_field.end_terms(x[0], x[-1], params)
    assert system.ends is not None
    for name in ("beta", "uL", "uR", "g", "oscL", "oscR", "osc_load"):
        assert getattr(system.ends, name) == getattr(ref, name), name
    assert system.at(n.Params(7.0, 0.3, 1.0, 0.5)).ends is system.ends
    other = system.at(n.Params(2.0, 0.3, 2.5, 0.5))
    assert other.ends is not system.ends and other.ends.beta == 2.5
    assert System.build(x, params, HOMOGENISED).ends is None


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
