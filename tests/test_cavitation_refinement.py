"""The cavitation model's refinement solves at p_cav < 0: the active-set outer loop's settle
rule under rounding, and the carry that places a reformation front on a finer mesh.

At p_cav < 0 the exit cavity reforms into the far field where T(x) ~ -lam/(3 x^3) rises to
p_cav (an interior zone whose front the refinement must carry between meshes). The
references are the exact solve on the new mesh (the front it converges to) and the front's
closed form x_f = x_{i+1} - (p_{i+1} - p_cav)/F_{i+1} (p continuous at a reformation, rising
with the film's slope F = lam (h - h*)/h^3).
"""

import numpy as np
import pytest

from softlube import numerics as n
from softlube.numerics.discretisation import cavitation_meshes
from softlube.numerics.discretisation import cavitation_rows as cd
from softlube.numerics.solvers import cavitation_context
from softlube.numerics.solvers.cavitation import CavitationHooks

P = n.Params(5.0, 0.1, 0.0)
P_CAV = -1e-3


@pytest.fixture(scope="module")
def target_state():
    """(context, mesh, z) at (5, 0.1, 0), p_cav = -1e-3, after the path and the to-target
    step (the state the refinement's first round carries), for tol 1e-5."""
    hooks = CavitationHooks(n.DEFAULT_SETTINGS, P_CAV)
    ctx = hooks.context(1e-5)
    m, z, _ = hooks.to_target(hooks.follow_path(P, 100.0, ctx), P, ctx, 1e-5)
    return ctx, m, z


def _last_front(z):
    """Index of the last cavitated node before a full one (the exit cavity's reformation)."""
    th = cd.unpack(z)[1]
    cav = th < 1.0 - 1e-9
    return int(np.flatnonzero(cav[:-1] & ~cav[1:])[-1])


@pytest.mark.hard_regime  # the fixture's path state turns on the last bits
def test_the_active_set_settles_when_a_ramp_weight_moves_by_rounding(target_state, monkeypatch):
    # a node on the cavity indicator's ramp (0 < s < 1, ds/dtheta = -100) takes a weight
    # that moves 100x the rounding of its theta: each solve at the residual floor moved
    # theta there by 4e-14 .. 6e-14 (measured at this scene under OpenBLAS's SkylakeX
    # kernel), its weight by 1.5e-12 .. 4.1e-12, and a settle test of 1e-12 on the weights
    # alone never passed (16 outer iterations, then the fallbacks, then no convergence).
    # Weight changes of that size are injected here, alternating in sign, so that the
    # outcome does not depend on the kernel: the state solves the rows with either set of
    # weights to rounding (the ramp's rows g_i and FBm_i are both 0 there), so it settles
    # once that has held rounding_settle times in a row
    ctx, m, z = target_state
    real = cavitation_context.reformation_weights
    calls, solves = [], []

    def rounded_weights(zz, k_w=1.0):
        w = real(zz, k_w)
        calls.append(1)
        ramp = (w > 0.0) & (w < 1.0)
        assert ramp.any()  # the rupture's first cavitated nodes sit on the ramp
        return np.where(ramp, w + 3e-12 * (-1.0) ** len(calls), w)

    real_newton = cavitation_context.newton

    def counted_newton(*args, **kw):
        solves.append(1)
        return real_newton(*args, **kw)

    monkeypatch.setattr(cavitation_context, "reformation_weights", rounded_weights)
    monkeypatch.setattr(cavitation_context, "newton", counted_newton)
    ctx.eps = 0.0
    _, z1 = ctx.solve(m, z, P, "cavitation mesh refinement", 1e-8, max_iter=40)
    # settled after rounding_settle solves at the floor, not after the loop's 16
    assert len(solves) == n.DEFAULT_SETTINGS.cavitation.rounding_settle < 16
    assert np.abs(z1 - z).max() < 1e-6 * np.abs(z).max()  # the same state


def test_the_settle_rule():
    w = np.array([0.0, 0.5, 1.0])
    assert cavitation_context.weights_settled(w, w + 1e-13, 0, 3)
    # the weights moved: settled only after 3 solves in a row whose state solves the rows
    # with its own new weights to the residual floor
    assert not cavitation_context.weights_settled(w, w + 1e-5, 2, 3)
    assert cavitation_context.weights_settled(w, w + 1e-5, 3, 3)


@pytest.mark.parametrize("split", [4, 8, 16])
@pytest.mark.hard_regime  # the fixture's path state turns on the last bits
def test_a_carry_with_the_fronts_placed_starts_at_the_converged_front(target_state, split):
    # the path's reformation interval at x ~ 11.8 is 0.23 long; its nodes carried to a mesh
    # that splits it into `split` intervals. The nearest old point's regime puts the front
    # near the old midpoint or node (measured under OpenBLAS's Haswell kernel: 1, 4, 7 new
    # intervals downstream of where the exact solve on the new mesh puts it); with
    # fronts=True the carried front is on the side of x_f, and the exact solve moves it by
    # at most one new interval (x_f is the front's estimate, not the discrete front)
    ctx, m, z = target_state
    i = _last_front(z)
    p, _, H, _, c = cd.unpack(z)
    h = p[i + 1] + m.g[i + 1] - c
    F = P.lam * (h - H[0]) / h**3
    x_f = m.x[i + 1] - (p[i + 1] - P_CAV) / F
    assert m.x[i] < x_f < m.x[i + 1]
    x_new = np.unique(np.concatenate([m.x, np.linspace(m.x[i], m.x[i + 1], split + 1)]))
    m2, z2 = cavitation_meshes.interpolate(m, z, P, x_new, regimes=True, p_cav=P_CAV, fronts=True)
    p2, th2, _, _, _ = cd.unpack(z2)
    inside = (x_new > m.x[i]) & (x_new < m.x[i + 1])
    cav = th2 < 1.0 - 1e-9
    assert np.array_equal(cav[inside], x_new[inside] < x_f)
    full = inside & ~cav
    np.testing.assert_allclose(p2[full], P_CAV + F * (x_new[full] - x_f), rtol=0, atol=1e-15)
    assert np.all(p2[inside & cav] == P_CAV)
    ctx.eps = 0.0
    _, z3 = ctx.solve(m2, z2, P, "cavitation mesh refinement", 1e-9, max_iter=40)
    assert abs(_last_front(z3) - _last_front(z2)) <= 1
