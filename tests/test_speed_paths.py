"""The fast paths of issue 9 compute what the paths they replace computed.

Each fast path (System.trial/jacobian in Newton's line search, the arclength corrector's
reused evaluation, System.at keeping the mesh across lam, forces.friction, the vectorised
far-field pressure of the truncation estimate) is checked against the general code it
short-cuts: same numbers to rounding, same decisions (admissible or not)."""

import numpy as np
import pytest

from softlube.numerics import Params
from softlube.numerics.far_field import pressure_tail
from softlube.numerics.forces import (
    cumulative_drag,
    cumulative_lift,
    forces,
    forces_and_cumulative,
    friction,
)
from softlube.numerics.hermite_simpson import System, min_film, pack
from softlube.numerics.newton import newton

PARAMS = Params(0.5, 0.1, 1.0, 0.3)


def _state():
    # a smooth film on a uniform mesh: p = 0 is admissible (h = x^2 + beta/2 cos - c > 0)
    x = np.linspace(-6.0, 6.0, 401)
    system = System.build(x, PARAMS)
    z = pack(0.05 * np.exp(-x * x), -1.0, 1.2)
    return system, z


def test_trial_matches_residual_and_jacobian():
    system, z = _state()
    r, state = system.trial(z)
    r0, J0 = system.residual(z)
    J = system.jacobian(state)
    assert np.array_equal(r, r0)
    for name in ("dl", "dd", "du", "b", "l"):
        assert np.array_equal(getattr(J, name), getattr(J0, name))
    assert J.d == J0.d


def test_trial_refuses_exactly_the_inadmissible_states():
    system, z = _state()
    seen = set()
    for shift in (-3.0, -1.6, -1.2, -1.0, -0.5, 0.0):  # lowering p closes the film somewhere
        zz = z.copy()
        zz[0:-1:2] += shift
        ok = system.trial(zz)[0] is not None
        assert ok == system.admissible(zz) == (min_film(system.mesh, zz, PARAMS.lam) > 0)
        seen.add(ok)
    assert seen == {True, False}  # both outcomes were exercised


class _Plain:
    """The same system without trial/jacobian: Newton's general path."""

    def __init__(self, system):
        self.s = system
        self.params = system.params

    def residual(self, z, jacobian=True):
        return self.s.residual(z, jacobian)

    def admissible(self, z):
        return self.s.admissible(z)

    def solve(self, J, rhs):
        return self.s.solve(J, rhs)

    def step_size(self, dz, z):
        return self.s.step_size(dz, z)


def test_newton_takes_the_same_iterates_with_and_without_trial():
    system, z = _state()
    a = newton(system, z, step_tol=1e-12, max_iter=40)
    b = newton(_Plain(system), z, step_tol=1e-12, max_iter=40)
    assert a.iterations == b.iterations and np.array_equal(a.z, b.z)


def test_at_reuses_the_mesh_only_when_the_surface_is_unchanged():
    system, z = _state()
    faster = system.at(Params(2.0, PARAMS.alpha, PARAMS.beta, PARAMS.phase))
    assert faster.mesh is system.mesh and faster.params.lam == 2.0
    rebuilt = System.build(system.mesh.x, faster.params)
    assert np.array_equal(faster.residual(z)[0], rebuilt.residual(z)[0])
    other = system.at(Params(PARAMS.lam, PARAMS.alpha, 2.0, PARAMS.phase))
    assert other.mesh is not system.mesh
    assert np.array_equal(other.mesh.g, System.build(system.mesh.x, other.params).mesh.g)


def test_friction_and_the_shared_integrands_equal_forces():
    system, z = _state()
    f = forces(system.mesh, z, PARAMS)
    assert friction(system.mesh, z, PARAMS) == f.mu
    f2, cd, cl = forces_and_cumulative(system.mesh, z, PARAMS)
    assert f2 == f
    assert np.array_equal(cd, cumulative_drag(system.mesh, z, PARAMS))
    assert np.array_equal(cl, cumulative_lift(system.mesh, z, PARAMS))


@pytest.mark.parametrize("params", [PARAMS, Params(3.0, 0.4, 0.0)])
def test_pressure_tail_on_an_array_equals_the_scalar_calls(params):
    x = np.array([-80.0, -41.5, 37.25, 90.0])
    arr = pressure_tail(x, -0.7, 0.9, params)[0]
    one = [pressure_tail(float(t), -0.7, 0.9, params)[0] for t in x]
    assert np.allclose(arr, one, rtol=1e-15, atol=0.0)
