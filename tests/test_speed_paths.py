"""The fast paths of issue 9 compute what the paths they replace computed.

Each fast path (System.trial/jacobian in Newton's line search, the arclength corrector's
reused evaluation, System.at keeping the mesh across lam, forces.friction, the vectorised
far-field pressure of the truncation estimate, the compiled rows and Jacobian, the end
tails from precomputed end terms, the compiled bordered solve) is checked against the
general code it short-cuts (numpy array expressions over the model's laws, the scalar tail
functions, a dense LU): same numbers, same decisions (admissible or not)."""

import numpy as np
import pytest
from scipy.linalg.lapack import dgtsv

from softlube.numerics import Params
from softlube.numerics.discretisation import kernels
from softlube.numerics.discretisation.bordered import Jacobian, solve_linear
from softlube.numerics.discretisation.forces import (
    cumulative_drag,
    cumulative_lift,
    forces,
    forces_and_cumulative,
    friction,
)
from softlube.numerics.discretisation.hermite_simpson import (
    System,
    evaluate,
    evaluate_arrays,
    jacobian_arrays,
    jacobian_of,
    min_film,
    pack,
)
from softlube.numerics.models.far_field import end_tails, end_terms, load_tail, pressure_tail
from softlube.numerics.solvers.newton import newton
from softlube.numerics.solvers.truncation import extension_nodes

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
        assert ok == system.admissible(zz) == (min_film(system.mesh, zz, PARAMS) > 0)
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


def _states(params, seed, nodes=1201):
    """States on a graded patterned or smooth mesh: admissible ones, one with the h* copies
    unequal (as after a Newton step), one with the film closed somewhere, one with a nan."""
    x = 30.0 * np.sinh(3.0 * np.linspace(-1.0, 1.0, nodes)) / np.sinh(3.0)
    system = System.build(x, params)
    rng = np.random.default_rng(seed)
    zs = []
    for k in range(4):
        z = pack(0.3 * np.exp(-x * x) + 0.01 * rng.standard_normal(x.size), -1.0, 1.3)
        if k == 1:
            z[1:-1:2] += 1e-7 * rng.standard_normal(x.size)
        if k == 2:
            z[nodes // 2] -= 5.0  # h < 0 at that node
        if k == 3:
            z[nodes // 3] = np.nan
        zs.append(z)
    return system, zs


@pytest.mark.parametrize(
    "params", [PARAMS, Params(3.0, 0.4, 0.0), Params(1e-3, 0.02, -8.7, 5.0), Params(1e4, 1.0, 2.0)]
)
def test_compiled_rows_and_jacobian_equal_the_array_expressions(params):
    system, zs = _states(params, 4)
    for z in zs:
        a, b = evaluate(system.mesh, z, params), evaluate_arrays(system.mesh, z, params)
        assert a.v is None and b.v is not None  # the compiled and the array path ran
        assert (a.h_min > 0) == (b.h_min > 0)
        if not b.h_min > 0:
            continue  # inadmissible: refused by both, its residual is never used
        assert a.h_min == b.h_min and np.array_equal(a.r, b.r) and a.tails == b.tails
        Ja, Jb = jacobian_of(a), jacobian_arrays(b)
        for name in ("dl", "dd", "du", "b", "l"):
            assert np.array_equal(getattr(Ja, name), getattr(Jb, name)), name
        assert Ja.d == Jb.d


@pytest.mark.parametrize("params", [PARAMS, Params(3.0, 0.4, 0.0), Params(20.0, 1.0, 1.0, 2.0)])
def test_end_tails_equal_the_scalar_tail_functions(params):
    xl, xr, c = -41.3, 37.9, -0.8
    ends = end_terms(xl, xr, params)
    for hl, hr in ((1.1, 1.1), (1.1, 1.1 + 1e-9)):
        t0, tn, w = end_tails(ends, c, hl, hr, params)
        assert t0 == pressure_tail(xl, c, hl, params)
        assert tn == pressure_tail(xr, c, hr, params)
        assert w == load_tail(xl, xr, c, hr, params)


def test_pairwise_sum_equals_numpy_sum():
    rng = np.random.default_rng(7)
    for size in [*range(0, 300), 1000, 1001, 4099, 8192, 12405, 100003]:
        a = rng.standard_normal(size) * np.exp(rng.uniform(-20.0, 20.0, size))
        assert kernels.pairwise_sum(a) == a.sum(), size


def _random_jacobian(rng, N, zero_copy_diagonal=True):
    dd = rng.standard_normal(N)
    if zero_copy_diagonal:
        dd[2::2] = 0.0  # the h*-copy rows have no diagonal entry: every one needs a pivot
    return Jacobian(
        dl=rng.standard_normal(N - 1),
        dd=dd,
        du=rng.standard_normal(N - 1),
        b=rng.standard_normal(N),
        l=rng.standard_normal(N),
        d=float(rng.standard_normal()),
    )


def _jacobians():
    rng = np.random.default_rng(11)
    for N in (2, 3, 8, 40):
        yield _random_jacobian(rng, N)
    system, zs = _states(PARAMS, 5, nodes=301)  # the Newton matrix itself, 602 x 602 core
    yield system.residual(zs[0])[1]


@pytest.mark.parametrize("J", list(_jacobians()), ids=lambda J: f"N{J.b.size}")
def test_bordered_solve_agrees_with_a_dense_lu(J):
    rng = np.random.default_rng(J.b.size)
    A = J.to_dense()
    cond = np.linalg.cond(A)
    N = J.b.size
    for rhs in (rng.standard_normal(N + 1), rng.standard_normal((N + 1, 3))):
        x = solve_linear(J, rhs)
        ref = np.linalg.solve(A, rhs)
        # both backward stable (residual at rounding level relative to |A| |x|), so they
        # differ by at most ~cond * eps (a factor 100 for the growth of both)
        assert np.abs(A @ x - rhs).max() <= 1e-13 * np.abs(A).max() * np.abs(x).max()
        assert np.abs(x - ref).max() <= 100 * cond * 2.2e-16 * np.abs(ref).max()


@pytest.mark.parametrize("J", list(_jacobians()), ids=lambda J: f"N{J.b.size}")
def test_tridiagonal_solve_equals_lapack_dgtsv(J):
    rng = np.random.default_rng(2)
    for m in (1, 2, 3):
        B = rng.standard_normal((J.b.size, m))
        *_, ref, info = dgtsv(J.dl, J.dd, J.du, B.copy())
        Bt = np.ascontiguousarray(B.T)
        assert kernels.tridiagonal_solve(J.dl, J.dd, J.du, Bt) == info == 0
        assert np.array_equal(Bt.T, ref)


def test_bordered_solve_raises_on_a_singular_core_and_a_singular_schur_complement():
    rng = np.random.default_rng(3)
    J = _random_jacobian(rng, 6, zero_copy_diagonal=False)
    # row 1 of the core zero: A is singular (elimination meets a zero pivot)
    dl, dd, du = J.dl.copy(), J.dd.copy(), J.du.copy()
    dl[0], dd[1], du[1] = 0.0, 0.0, 0.0
    sing = Jacobian(dl=dl, dd=dd, du=du, b=J.b, l=J.l, d=J.d)
    assert np.linalg.matrix_rank(sing.to_dense()[:-1, :-1]) < 6
    with pytest.raises(np.linalg.LinAlgError, match="singular tridiagonal core"):
        solve_linear(sing, rng.standard_normal(7))
    # core = identity, S = d - l.b = 0 exactly (small integers): the bordered matrix is
    # singular while its core is not
    one = np.ones(6)
    b, l = np.array([1.0, 2, 0, -1, 3, 1]), np.array([2.0, -1, 5, 1, 1, 0])
    schur0 = Jacobian(dl=0 * one[1:], dd=one, du=0 * one[1:], b=b, l=l, d=float(l @ b))
    assert np.linalg.matrix_rank(schur0.to_dense()) == 6
    with pytest.raises(np.linalg.LinAlgError, match="Schur"):
        solve_linear(schur0, rng.standard_normal(7))


def _extension_nodes_loop(x_end, d_last, x_far, params):
    # the Python loop truncation.extension_nodes ran before its loop was compiled
    cap = np.inf if params.beta == 0.0 else params.alpha / 6.0
    out, x = [], x_end
    while x < x_far:
        d = min(d_last * (x / x_end) ** 1.6, 0.005 * max(x, 1.0), cap)
        x = min(x + d, x_far)
        out.append(x)
    if len(out) > 1 and x_far - out[-2] < 0.5 * d:
        out.pop(-2)
    return np.array(out)


@pytest.mark.parametrize("params", [PARAMS, Params(3.0, 0.4, 0.0)])
@pytest.mark.parametrize("ends", [(37.1, 0.3, 55.65), (37.1, 0.3, 74.2), (0.4, 0.01, 0.9)])
def test_extension_nodes_equal_the_python_loop(params, ends):
    got = extension_nodes(*ends, params)
    assert got.size > 10 and np.array_equal(got, _extension_nodes_loop(*ends, params))
