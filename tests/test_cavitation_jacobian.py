"""The cavitation system's Jacobian entry by entry (tests/test_jacobians.py's comparison: each
entry to 1e-6 of itself plus the differences' error, not to a fraction of the largest), at
cavitation pressures p_cav = 0 and below it, with the smoothed and the exact
complementarity rows and the cavity rows' blend; and p_cav != 0 end to end: the solved
pressure never falls below p_cav, the cavity sits at p_cav, and a smooth cylinder sits
lower as p_cav falls (the suction in the cavity pulls it down at fixed load), by far more
than the solves' estimates.
"""

import numpy as np
import pytest
from test_jacobians import assert_entrywise, richardson_jacobian

from softlube import numerics as n
from softlube.numerics.discretisation import cavitation_rows as cd
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.models import cavitation


def random_state(P, mixed, seed=0, a=-3.0, b=3.2, n_inner=22):
    """A generic cavitation state on nodes from [a, b] (both ends and n_inner random ones):
    every complementarity pair away from (0, 0); ``mixed``: full nodes (theta = 1, s = 0),
    nodes on the indicator's ramp (1 - THETA_RAMP < theta < 1) and cavitated nodes (s = 1),
    in every order, each away from the ramp's kinks by more than a finite-difference step."""
    rng = np.random.default_rng(seed)
    x = np.sort(np.concatenate([[a, b], rng.uniform(a, b, n_inner)]))
    m = make_mesh(x, P)
    theta = 1 - 0.3 * rng.random(x.size)
    if mixed:
        r = cavitation.THETA_RAMP
        theta = rng.choice([1.0, 1.0 - 0.5 * r, 1.0 - 2 * r], x.size)
        theta += 0.1 * r * rng.random(x.size)
    z = cd.pack(
        0.5 * np.exp(-(x**2)) + 0.1 * rng.standard_normal(x.size),
        theta,
        np.full(x.size, 0.8),
        1 - 0.3 * rng.random(x.size - 1),
        0.3,
    )
    return m, z


@pytest.mark.parametrize("p_cav", [0.0, -0.05, -0.4])
@pytest.mark.parametrize("eps, mixed", [(0.0, False), (0.05, False), (0.0, True)])
def test_cavitation_jacobian_entry_by_entry(p_cav, eps, mixed):
    P = n.Params(2.0, 0.3, 0.4, 0.2)
    m, z = random_state(P, mixed)
    sm = None if eps == 0.0 else (eps * (np.abs(m.x) < 2), eps * (np.abs(m.xm) < 2))
    J = cd.residual_and_jacobian(m, z, P, p_cav, 0.7, smoothing=sm)[1].to_dense()
    Jfd, err = richardson_jacobian(
        lambda q: cd.residual_and_jacobian(m, q, P, p_cav, 0.7, False, smoothing=sm)[0],
        z,
        rel_step=1e-7,  # inside the complementarity's smooth pieces (kinks >= 1e-3 away)
    )
    assert_entrywise(J, Jfd, err, f"cavitation p_cav={p_cav} eps={eps} mixed={mixed}", rel=1e-5)


@pytest.mark.parametrize("p_cav", [-0.02, -0.1])
def test_p_cav_below_zero_end_to_end(p_cav):
    """A smooth fast cylinder at p_cav < 0: p >= p_cav everywhere (the complementarity), the
    cavity at p_cav exactly, the load 4/3; and the film lower than at p_cav = 0 (the suction
    p_cav in the cavity pulls the cylinder down at fixed load: c -3.04 -> -2.62 -> -2.09 at
    p_cav = 0, -0.02, -0.1, h* 4.04 -> 3.61 -> 3.11)."""
    P = n.Params(20.0, 0.1, 0.0)
    base = n.solve(P, tol=1e-6, model="cavitation")
    s = n.solve(P, tol=1e-6, model="cavitation", p_cav=p_cav)
    assert s.p.min() >= p_cav - 1e-9
    cav = s.theta < 1 - 1e-6
    assert cav.any() and np.abs(s.p[cav] - p_cav).max() <= 1e-9
    # the reported load is 4/3 to tol, not to rounding, at p_cav < 0: measured 4/3 + 1.5e-9
    # (p_cav = -0.02) and + 7.0e-8 (-0.1) at tol 1e-6 (at p_cav = 0: rounding)
    assert s.load == pytest.approx(4.0 / 3.0, rel=1e-6)
    assert s.c > base.c and s.h_star < base.h_star  # the cylinder sits lower
    assert abs(s.c - base.c) > 10 * (s.error_estimate + base.error_estimate) * abs(base.c)
