"""The cavitation model (Elrod-Adams, model="cavitation"): Jacobian, input checks, the exact
large-lam limit (rigid cylinder with the Reynolds exit condition) and its approach rate,
the lam -> 0 dry limit, and mass conservation / complementarity of the discrete solution.

Reference values come from ``asymptotics.swift_stieber`` (mpmath, tested there against
quadrature and shooting), from the dry contact (c = 1, p = 1 - x^2) and from conservation.
"""

from dataclasses import replace

import numpy as np
import pytest
from test_cavitation_jacobian import random_state

from softlube import numerics as n
from softlube.asymptotics import swift_stieber as ss
from softlube.numerics.discretisation import cavitation_forces, cavitation_meshes
from softlube.numerics.discretisation import cavitation_rows as cd
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.models import cavitation


def _cav(**fields):
    """The default settings with these cavitation fields changed."""
    return replace(n.DEFAULT_SETTINGS, cavitation=replace(n.DEFAULT_SETTINGS.cavitation, **fields))


@pytest.mark.parametrize(
    ("p_cav", "eps", "mixed"),
    [(0.0, 0.0, False), (-0.05, 0.0, False), (0.0, 0.05, False), (0.0, 0.0, True)],
)
def test_jacobian_matches_finite_differences(p_cav, eps, mixed):
    # a generic state: every complementarity pair away from (0, 0), the right end ruptured
    # (p_cav = 0: T(x_n) < 0) or full (p_cav = -0.05 < T(x_n) = -8e-5)
    P = n.Params(2.0, 0.3, 0.4, 0.2)
    m, z = random_state(P, mixed, a=-20.0, b=20.0, n_inner=30)
    theta = cd.unpack(z)[1]
    if mixed:  # the blend's weight w_i = s_i (1 - s_{i+1}) takes the values 0, 1 and between
        s = cavitation.cavity_indicator(theta)[0]
        w = s[:-1] * (1 - s[1:])
        assert (w == 1).any() and ((w > 0) & (w < 1)).any() and (w == 0).any()
    # eps > 0: the smoothed Fischer-Burmeister rows of the continuation path (here on the
    # nodes and midpoints with |x| < 10 only, as the solver's window does)
    sm = None if eps == 0.0 else (eps * (np.abs(m.x) < 10), eps * (np.abs(m.xm) < 10))
    J = cd.residual_and_jacobian(m, z, P, p_cav, 0.7, smoothing=sm)[1].to_dense()
    Jfd = np.empty_like(J)
    for k in range(z.size):
        e = 1e-7 * max(1.0, abs(z[k]))
        zp, zm = z.copy(), z.copy()
        zp[k] += e
        zm[k] -= e
        Jfd[:, k] = (
            cd.residual_and_jacobian(m, zp, P, p_cav, 0.7, False, smoothing=sm)[0]
            - cd.residual_and_jacobian(m, zm, P, p_cav, 0.7, False, smoothing=sm)[0]
        ) / (2 * e)
    # central differences at e = 1e-7: measured max error 3.3e-7 against max |J| = 4.8e2
    assert np.abs(J - Jfd).max() < 1e-8 * np.abs(J).max() * 1e2


def test_p_cav_and_model_options_are_validated():
    P = n.Params(1.0, 0.1, 0.0)
    for bad in (0.1, float("nan"), "x"):
        with pytest.raises(ValueError, match="p_cav"):
            n.solve(P, model="cavitation", p_cav=bad)
    with pytest.raises(ValueError, match="p_cav"):
        n.solve(P, model="full", p_cav=-0.1)
    with pytest.raises(ValueError, match="method"):
        n.solve(P, model="cavitation", method="bvp")


@pytest.fixture(scope="module")
def large_lam():
    return n.solve(n.Params(1000.0, 0.1, 0.0), tol=1e-8, model="cavitation")


def test_large_lam_is_the_rigid_swift_stieber_cylinder(large_lam):
    s, law = large_lam, ss.scaling_laws()
    lam = 1000.0
    L0 = law["Lambda0_prefactor"] * lam**-1.5  # Lambda0 = 5.8e-4
    e_c = -s.c / (law["c_prefactor"] * lam) - 1
    e_mu = s.mu / (law["mu_prefactor"] * lam**0.5) - 1
    e_h = s.h_star / (-s.c) / law["h_star_over_c"] - 1
    # leading order |c| = lam L_SS/8 holds to O(Lambda0), and the O(Lambda0) terms are the
    # derived ones: the remainders are O(Lambda0^2); measured (tol 1e-10, 1e-8 alike)
    # (e - k Lambda0)/Lambda0^2 = -0.39 (c), 0.19 (mu), -0.39 (h*)
    for e, k in ((e_c, law["k_c"]), (e_mu, law["k_mu"]), (e_h, law["k_h_star"])):
        assert abs(e) < 2 * abs(k) * L0
        assert abs(e - k * L0) < 1.0 * L0**2
    assert s.load == pytest.approx(4 / 3, abs=1e-10)
    # one cavity, from the exit X_e = 0.4751 |c|^(1/2) to the right far field
    (zone,) = s.cavitated_zones
    x_e = float(ss.rigid_limit()["X_e"]) * (-s.c) ** 0.5
    assert zone[1] == np.inf and abs(zone[0] - x_e) < 2e-2 * x_e


@pytest.mark.slow
def test_approach_rate_to_the_rigid_limit():
    law = ss.scaling_laws()
    lams = np.array([300.0, 1000.0, 3000.0])
    e = []
    for lam in lams:
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10, model="cavitation")
        e.append(-s.c / (law["c_prefactor"] * lam) - 1)
    slope = np.polyfit(np.log(lams), np.log(e), 1)[0]
    # the next term is O(Lambda0) ~ lam^(-3/2); measured slope -1.513 (the O(Lambda0^2)
    # remainder is 4% of e at lam = 300)
    assert abs(slope + 1.5) < 0.03


def test_complementarity_and_constant_flux(large_lam):
    s = large_lam
    lam = s.params.lam
    th, p, h, x = s.theta, s.p, s.h, s.x
    full = th > 1 - 1e-12
    assert np.all(th <= 1 + 1e-12) and np.all(th > 0)
    # p = p_cav (= 0) wherever theta < 1, theta = 1 wherever p > p_cav (to Newton's precision)
    assert np.abs(p[~full]).max() < 1e-12 * np.abs(p).max()
    assert np.all(full[p > 1e-10 * np.abs(p).max()])
    # the flux lam h theta - h^3 p' with p' from finite differences of the nodal p (not the
    # scheme's F): constant = lam h* in the film and in the cavity
    dp = np.gradient(p, x)
    q = lam * h * th - h**3 * dp
    inner = np.abs(x) < 1.5 * (-s.c) ** 0.5  # the contact, where the mesh is fine (dx < 0.25)
    ref = lam * s.h_star
    # measured: 1.45e-4 relative in the film (np.gradient's own O(dx^2) error, worst at
    # x = -11.4 where dx = 0.22); in the cavity theta h = h* to 5.7e-12
    assert np.abs(q[inner & full] / ref - 1).max() < 5e-4
    cav = inner & ~full
    assert cav.any() and np.abs(h[cav] * th[cav] / s.h_star - 1).max() < 1e-10


def test_mass_defects_and_the_guard(large_lam):
    from softlube.numerics.solvers import cavitation as cs

    # closed form: theta = h*/h in the zone gives no defect; theta 10% low gives 0.1
    x = np.linspace(0.0, 1.0, 11)
    h = 1.0 + x**2
    theta = np.where(x > 0.5, 0.8 / h, 1.0)
    assert cs.mass_defects(x, h, theta, 0.8, ((0.5, 1.0),))[0] < 1e-15
    low = np.where(x > 0.5, 0.9 * 0.8 / h, 1.0)
    assert cs.mass_defects(x, h, low, 0.8, ((0.5, 1.0),)) == (pytest.approx(0.1, abs=1e-15),)
    # the exit cavity of the smooth solution conserves mass to far below the guard (measured
    # 3.6e-8 over the whole zone, worst in the far field; 5.7e-12 on the contact, above)
    s = large_lam
    d = cs.mass_defects(s.x, s.h, s.theta, s.h_star, s.cavitated_zones)
    assert len(d) == 1 and d[0] < 1e-6 < n.DEFAULT_SETTINGS.cavitation.mass_defect_limit
    # a limit below that defect: the answer is refused with the diagnostics, not returned
    with pytest.raises(n.ConvergenceError, match="does not conserve mass") as exc:
        n.solve(
            n.Params(1000.0, 0.1, 0.0),
            tol=1e-6,
            model="cavitation",
            settings=_cav(mass_defect_limit=0.0),
        )
    assert exc.value.stage == "cavitation mass conservation" and 0 < exc.value.residual < 1e-6
    assert exc.value.status is n.Status.MASS_DEFECT


def test_small_lam_tends_to_the_dry_contact():
    out = []
    for lam in (0.05, 0.005):
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-8, model="cavitation")
        out.append((1 - s.c, np.abs(s.p - np.maximum(0.0, 1 - s.x**2)).max()))
    (c1, p1), (c2, p2) = out
    # smooth dry contact: c = 1, p = 1 - x^2; the film ~ lam^(1/2): measured slopes over the
    # decade 0.57 (c) and 0.45 (max |p - p_dry|)
    for a, b in ((c1, c2), (p1, p2)):
        slope = np.log10(a / b)
        assert 0.35 < slope < 0.75
    assert c2 < 0.03 and p2 < 0.05


@pytest.fixture(scope="module")
def patterned():
    # the scene that stalled before the smoothed continuation ("continuation in lam stalled
    # at lam = 95.05") and whose interior zone carried a flux defect of 0.54 before the
    # cavity rows; solve() refuses an answer whose zones do not conserve mass
    # tol 1e-6: the refinement's re-solves start from the carried regimes and the exact
    # solve from each zone's Couette flux (numerics/NOTES.md); ~80 s at load 3
    return n.solve(n.Params(5.0, 0.1, 1.0), tol=1e-6, model="cavitation")


@pytest.mark.slow
def test_patterned_solve_has_several_zones_and_complementarity(patterned):
    s = patterned
    th, p = s.theta, s.p
    assert s.error_estimate <= 0.5e-6 and s.load == pytest.approx(4 / 3, abs=1e-9)
    # the pattern's trough at the exit opens its own zone ahead of the exit cavity
    assert len(s.cavitated_zones) >= 2 and s.cavitated_zones[-1][1] == np.inf
    full = th > 1 - 1e-12
    assert np.all(th <= 1 + 1e-12) and np.all(th > 0)
    # complementarity to Newton's precision: p = p_cav where theta < 1, theta = 1 where p > 0
    assert np.abs(p[~full]).max() < 1e-10 * np.abs(p).max()
    assert np.all(full[p > 1e-8 * np.abs(p).max()])


@pytest.mark.slow
def test_patterned_zones_conserve_mass(patterned):
    # In a cavity p' = 0 and the flux is Couette, theta h = h*. Measured
    # (`python benchmarks/cavitation_mass.py 5 0.1 1 --tol 1e-6`): 4.4e-16 in the interior
    # zone (0.746, 0.803) (the reformation rows pin F = 0 there; the plain rows left 0.54)
    # and in the exit zone (the right-end row pins it; at tol 1e-4, from an unprojected
    # start, its far field carried 1.7e-5 of Newton's step tolerance)
    s = patterned
    from softlube.numerics.solvers.cavitation import mass_defects

    d = mass_defects(s.x, s.h, s.theta, s.h_star, s.cavitated_zones)
    assert len(d) >= 2 and max(d) < 1e-9


def test_a_carried_state_keeps_each_nodes_regime():
    # an exact-looking state with an interior zone (a reformation, where theta jumps to 1)
    # and an exit zone: p > 0 and theta = 1 outside the zones, p = 0 and theta = h*/h inside

    P = n.Params(1.0, 0.1, 0.5)
    x = np.linspace(-3.0, 3.0, 61)
    m = make_mesh(x, P)
    c, H = -0.5, 0.3

    def state(xx, g):
        cav = ((xx > 0.5) & (xx < 1.2)) | (xx > 2.0)
        p = np.where(cav, 0.0, 0.1 * (1.0 - (xx / 3.0) ** 2))
        return cav, p, np.where(cav, H / (p + g - c), 1.0)

    cav_n, p, th = state(x, m.g)
    # a midpoint is cavitated when both its nodes are (so the scheme's midpoint pressure,
    # from the nodes' p and fluxes, is 0 there and > 0 on the rupture/reformation intervals)
    cav_m = cav_n[:-1] & cav_n[1:]
    thm = np.where(cav_m, state(m.xm, m.gm)[2], 1.0)
    z = cd.pack(p, th, np.full(x.size, H), thm, c)
    rng = np.random.default_rng(1)
    x_new = np.unique(np.concatenate([x, m.xm, rng.uniform(-3.0, 3.0, 200)]))
    m2, z2 = cavitation_meshes.interpolate(m, z, P, x_new, regimes=True)
    p2, th2, _, mm2, c2 = cd.unpack(z2)
    cav2 = th2 < 1.0
    # the complementarity holds exactly, and a cavity carries its Couette flux theta h = h*
    assert np.all(p2[cav2] == 0.0) and np.all(th2[~cav2] == 1.0)
    assert np.abs(th2[cav2] * (p2[cav2] + m2.g[cav2] - c2) / H - 1.0).max() < 1e-14
    assert np.all((mm2 == 1.0) | (mm2 < 1.0 - 0.3))  # midpoints: full or well inside a zone
    # a new node at an old node or midpoint keeps its regime
    for xs, cs_ in ((x, cav_n), (m.xm, cav_m)):
        k = np.searchsorted(x_new, xs)
        assert np.array_equal(cav2[k], cs_)
    # linear interpolation of theta across the jump (regimes=False) leaves new nodes with
    # 0.7 < theta < 1 and p > 0 next to the reformation point: what this avoids
    _, zl = cavitation_meshes.interpolate(m, z, P, x_new)
    pl, thl = cd.unpack(zl)[:2]
    assert np.any((thl < 1.0) & (thl > 0.7) & (pl > 1e-3))


def test_the_iteration_budget_ends_a_solve_with_diagnostics():
    # a solve that does not converge must end: past the budget the next Newton solve raises
    # (here after the rigid start's first solve, which takes more than 3 iterations)
    with pytest.raises(n.ConvergenceError, match="budget of 3 Newton iterations") as exc:
        n.solve(
            n.Params(100.0, 0.1, 0.0),
            tol=1e-6,
            model="cavitation",
            settings=_cav(iteration_budget=3),
        )
    assert exc.value.stage == "cavitation rigid start" and exc.value.iterations > 3
    assert exc.value.status is n.Status.ITERATION_BUDGET
    # every attempt of the shared strategy ran: the coarse-path retry too
    assert "(and the path on meshes for tol 0.001)" in str(exc.value)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("lam", "beta", "ref"),
    [
        # the zone-shooting reference (tests/references/cavitation_zones.py: an ODE shooting
        # across each zone's exact edges, its own variants agree to 1e-12):
        # c, h*, mu and the zones
        (0.5, 1.0, (0.371680311324, 0.165258088393, 0.859659463678, 1)),
        (5.0, 4.0, (-1.88087397666, 0.854398823162, 2.73521423338, 2)),
    ],
)
def test_patterned_small_lam_solves_match_the_zone_shooting_reference(lam, beta, ref):
    # below lam0 = 100 the path goes down in lam on the smooth cylinder and switches the
    # pattern on in beta at the target lam (the lam leg with the pattern on did not finish
    # in 600 s for either scene). Measured (tol 1e-6): (0.5, 1) within 4.9e-9 (c),
    # 1.8e-9 (h*), 2.6e-8 (mu) of the reference, estimate 1.6e-7; (5, 4) within 8.2e-9,
    # 1.6e-8 and 3.2e-7 (mu; estimate 3.2e-7). The bound is tol: the estimate did not always
    # cover the error (6.7e-7 in mu against 1.5e-7 on another path, numerics/NOTES.md)
    s = n.solve(n.Params(lam, 0.1, beta), tol=1e-6, model="cavitation")
    c, h, mu, zones = ref
    assert len(s.cavitated_zones) == zones
    assert abs(s.c - c) / max(abs(c), h) < 1e-6
    assert abs(s.h_star - h) / h < 1e-6 and abs(s.mu - mu) / mu < 1e-6


def test_front_ratio_and_front_move_closed_form():
    from softlube.numerics.solvers import cavitation as cs

    # nodes 0-3 full, 4-6 cavitated, 7-10 full on a uniform mesh (d = 0.2), h = p + x^2 - c;
    # the first full node after the cavity carries p_7, against the film's slope there
    # F_7 = lam (h_7 - h*)/h_7^3: R = p_7/(d F_7), and a move puts the front at
    # x_f = x_7 - p_7/F_7 with p = F_7 (x - x_f) on the cavity's nodes right of it
    lam, c, H = 2.0, -1.0, 1.0
    P = n.Params(lam, 0.1, 0.0)
    x = np.linspace(-1.0, 1.0, 11)
    mesh = make_mesh(x, P)
    theta = np.array([1.0] * 4 + [0.9, 0.8, 0.7] + [1.0] * 4)

    def state(p7):
        p = np.array([0.3, 0.2, 0.1, 0.05, 0.0, 0.0, 0.0, p7, 0.3, 0.35, 0.4])
        return cd.pack(p, theta, np.full(11, H), np.ones(10), c), p

    for p7, moves in ((0.03, False), (0.2, True)):
        z, p = state(p7)
        h7 = p7 + 0.4**2 - c
        F7 = lam * (h7 - H) / h7**3
        ends, R, _ = cs.front_ratios(mesh, z, P, 0.0)
        assert list(ends) == [6] and R[0] == pytest.approx(p7 / (0.2 * F7), rel=1e-12)
        moved = cs.moved_fronts(mesh, z, P, 0.0)
        if not moves:  # R = 0.66 <= front_ratio
            assert moved is None
            continue
        x_f = 0.4 - p7 / F7  # -0.299: nodes 4, 5, 6 (x = -0.2, 0, 0.2) join the film
        pm, thm, _, mm, cm = cd.unpack(moved)
        assert np.all(thm == 1.0) and np.all(mm == 1.0) and cm == c
        assert pm[4:7] == pytest.approx(F7 * (x[4:7] - x_f), rel=1e-12)
        assert np.array_equal(pm[:4], p[:4]) and np.array_equal(pm[7:], p[7:])
        assert cs.front_ratios(mesh, moved, P, 0.0)[0].size == 0
    # a cavitated node's p is p_cav only to rounding: p_6 = +1e-24 (as a solve left it at
    # (0.05, 0.1, 4), where that front had R = 1015) is a reformation front for the final
    # guard and the integrals (front_p_rounding), not for the path's moves
    z, p = state(0.2)
    p[6] = 1e-24
    z = cd.pack(p, theta, np.full(11, H), np.ones(10), c)
    rounding = n.DEFAULT_SETTINGS.cavitation.front_p_rounding
    assert list(cs.front_ratios(mesh, z, P, 0.0, rounding)[0]) == [6]
    assert cs.front_ratios(mesh, z, P, 0.0)[0].size == 0


def test_reformation_interval_integrals_are_split_at_the_front():
    # cavitation_solver._reformation_intervals: on the reformation interval (node 6
    # cavitated, node 7 full) the drag, shear, pressure-drag and lift integrands jump with
    # theta at x_f = x_7 - p_7/F_7; split there, each piece by 3-point Gauss, they match
    # adaptive quadrature of the piecewise integrands (cavity: p = 0, theta = h*/h; film:
    # theta = 1, p linear from 0 at x_f to p_7) to the Gauss rule's error on pieces of
    # 0.07 and 0.13 (measured 6e-9 and 1.2e-8 for the 1/h, 1/h^2 integrands, exact for p).
    # Simpson's rule across the interval was 12% off in the wall drag here
    from scipy.integrate import quad

    lam, c, H, p7 = 2.0, -1.0, 1.0, 0.03
    P = n.Params(lam, 0.1, 0.0)
    x = np.linspace(-1.0, 1.0, 11)
    mesh = make_mesh(x, P)
    theta = np.array([1.0] * 4 + [0.9, 0.8, 0.7] + [1.0] * 4)
    p = np.array([0.3, 0.2, 0.1, 0.05, 0.0, 0.0, 0.0, p7, 0.3, 0.35, 0.4])
    z = cd.pack(p, theta, np.full(11, H), np.ones(10), c)
    h7 = p7 + 0.4**2 - c
    x_f = 0.4 - p7 / (lam * (h7 - H) / h7**3)

    def pf(t):
        return p7 * (t - x_f) / (0.4 - x_f)

    def two(f_cav, f_film):
        kw = {"epsabs": 0.0, "epsrel": 1e-13}
        return quad(f_cav, 0.2, x_f, **kw)[0] + quad(f_film, x_f, 0.4, **kw)[0]

    def hc(t):
        return t * t - c

    def hf(t):
        return pf(t) + t * t - c

    ref = [
        two(
            lambda t: lam * H / (6 * hc(t) ** 2),
            lambda t: lam * (2 / (3 * hf(t)) - H / (2 * hf(t) ** 2)),
        ),
        two(
            lambda t: lam * H / (6 * hc(t) ** 2),
            lambda t: lam * (-1 / (3 * hf(t)) + H / (2 * hf(t) ** 2)),
        ),
        two(lambda t: 0.0, lambda t: -2 * t * pf(t)),
        two(lambda t: 0.0, pf),
    ]
    (e, parts), *rest = cavitation_forces.reformation_intervals(
        mesh, z, P, 0.0, n.DEFAULT_SETTINGS.cavitation.front_p_rounding
    )
    assert e == 6 and not rest
    assert np.array(parts) == pytest.approx(ref, rel=1e-7)


# (lam, alpha, beta, phase) of a random-box point (benchmarks/box_sweep.py --random 300
# --seed 42) and its zone-shooting reference: c, h*, mu, zones (its variants agree to 7e-14)
FRONT_SCENE = n.Params(
    27.735004456897233, 0.562507812644836, 1.1841432149082713, 1.9097747902627993
)
FRONT_REF = (-4.266807379652822, 5.388105297651098, 6.842724711089207, 2)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("P", "ref"),
    [
        (FRONT_SCENE, FRONT_REF),
        # the zone-shooting reference (tests/references/cavitation_zones.py, beta path 0 -> 1)
        (n.Params(0.05, 0.1, 1.0), (0.665235587725, 0.0267864938478, 0.29078144242, 1)),
    ],
    ids=["lam27.7", "lam0.05"],
)
def test_reformation_fronts_sit_where_p_is_continuous(P, ref):
    # Without the front moves both scenes reach discrete states whose interior cavity runs
    # past the reference's front, with the missing film's pressure rise as a jump at the
    # first full node: at lam 27.7 the front at 0.9384 against 0.9143 (R = 24.7), c 3.9e-6
    # and h* 4.5e-6 off at tol 1e-6 and 1e-8 alike (estimates 1.3e-7, 1.8e-9); at lam 0.05 a
    # groove cavity (0.758, 0.819) the reference does not have (refused by the old jump
    # guard). With them (tol 1e-6): 2.6e-8, 2.8e-8, 1.9e-8 (estimate 3.5e-8), and 6.2e-10,
    # 6.9e-9, 1.5e-8 (estimate 1.4e-7) in c, h*, mu
    from softlube.numerics.solvers import cavitation as cs

    s = n.solve(P, tol=1e-6, model="cavitation")
    c, h, mu, zones = ref
    assert len(s.cavitated_zones) == zones
    assert abs(s.c - c) / max(abs(c), h) < 1e-6
    assert abs(s.h_star - h) / h < 1e-6 and abs(s.mu - mu) / mu < 1e-6
    mesh = make_mesh(s.x, s.params)
    z = cd.pack(s.p, s.theta, np.full(s.x.size, s.h_star), np.ones(s.x.size - 1), s.c)
    cav = n.DEFAULT_SETTINGS.cavitation
    assert np.all(
        cs.front_ratios(mesh, z, s.params, 0.0, cav.front_p_rounding)[1] <= cav.front_ratio
    )


@pytest.mark.slow
def test_small_lam_box_point_with_interior_fronts_matches_the_zone_reference():
    # a random-box point (seed 42) that raised at the refinement until the path's spacing
    # floor was removed in steps (cavitation_solver._floor_removal); with that alone its mu
    # came out 3.9e-6 off the zone reference (estimate 3.6e-7): Simpson's rule across the
    # reformation intervals. With the integrals split at the fronts
    # (_reformation_intervals): c, h*, mu 7.6e-11, 3.1e-10, 6.1e-9 off, estimate 9.4e-8; with
    # the target's front moves taking p_cav to rounding (FRONT_P_ROUNDING) as well, 5.3e-7
    # off at most, against an estimate of 1.7e-7: within tol, not within the estimate (the
    # estimate's under-coverage, numerics/NOTES.md), so only tol is asserted.
    # Reference: tests/references/cavitation_zones.py `reference` (its variants agree to 1.4e-12)
    P = n.Params(0.009798762240735013, 0.45928070098926405, -2.1485456831616023, 0.5029644828559608)
    c, h, mu = 0.7666133253853452, 0.01346267924586563, 0.15076495032123344
    s = n.solve(P, tol=1e-6, model="cavitation")
    assert len(s.cavitated_zones) == 3
    err = max(abs(s.c - c) / max(abs(c), h), abs(s.h_star - h) / h, abs(s.mu - mu) / mu)
    assert err < 1e-6


@pytest.mark.slow
def test_a_front_that_is_not_moved_is_refused(monkeypatch):
    # the guard behind the moves: with them disabled the lam 27.7 scene's state (R = 24.7)
    # is refused with the diagnostics, not returned
    from softlube.numerics.solvers import cavitation_context

    monkeypatch.setattr(cavitation_context, "moved_fronts", lambda *a: None)
    with pytest.raises(n.ConvergenceError, match="times what the film builds") as exc:
        n.solve(FRONT_SCENE, tol=1e-6, model="cavitation")
    assert exc.value.stage == "cavitation reformation"
    assert exc.value.residual > n.DEFAULT_SETTINGS.cavitation.front_ratio
    assert exc.value.status is n.Status.REFORMATION_JUMP


def test_corner_rows_are_solved_on_their_branch():
    # cavitation_newton.corner_branches: an exact midpoint row phi(a, b) = 0 whose Newton
    # step moves (a, b) by more than its distance r from the kink a = b = 0 (r below
    # settings.cavitation.corner_radius) is re-solved on one branch, a = 0 (p_m = p_cav) if
    # the step's point has a + da < b + db, else b = 0 (m = 1). With the radius inf on a generic state
    # (pairs away from (0, 0), so at the solver's 1e-6 no row is at a corner) many rows
    # qualify; checked against central differences of p_m along the step, not the code's
    # partials: which rows and branches, each branch equation to first order, and the
    # other rows' linearisation J dz = -r
    from softlube.numerics.solvers import semismooth as cn

    P = n.Params(2.0, 0.3, 0.4, 0.2)
    rng = np.random.default_rng(1)
    x = np.sort(np.concatenate([[-20, 20], rng.uniform(-20, 20, 30)]))
    m = make_mesh(x, P)
    z = cd.pack(
        0.5 * np.exp(-(x**2)) + 0.1 * rng.standard_normal(x.size),
        1 - 0.3 * rng.random(x.size),
        np.full(x.size, 0.8),
        1 - 0.3 * rng.random(x.size - 1),
        0.3,
    )
    prob = cn.CavProblem(P, 0.0, 0.7, cavity_weight=0.0)
    system = cn.CavSystem(m, prob, corners=True)
    r, lin = system.residual(z)
    dz0 = cd.solve_linear(lin.J, -r)
    assert cn.corner_branches(m, prob, z, dz0) is None

    def ab(zz):
        return cd.interval_state(m, zz, P.lam)["pm"] / 0.7, 1 - cd.unpack(zz)[3]

    def along(dz, e=1e-7):  # (a, b) and their derivatives along dz, by central differences
        (ap, bp), (am, bm) = ab(z + e * dz), ab(z - e * dz)
        return (ap - am) / (2 * e), (bp - bm) / (2 * e)

    a, b = ab(z)
    da, db = along(dz0)
    hit = np.flatnonzero(np.hypot(da, db) > np.hypot(a, b))
    cav = a[hit] + da[hit] < b[hit] + db[hit]
    assert cav.any() and (~cav).any()
    rows = cn.corner_branches(m, prob, z, dz0, np.inf)[0]
    assert np.array_equal(rows, 3 + 4 * hit)
    dz = cn.CavSystem(m, prob, corners=True, corner_radius=np.inf).solve(lin, -r)
    da = along(dz)[0]
    # central differences at e = 1e-7: truncation ~5e-9 on the largest step (5.5e-7 at
    # e = 1e-6), rounding ~1e-9
    assert np.abs(a[hit[cav]] + da[hit[cav]]).max() < 1e-7
    dm = cd.unpack(dz)[3]  # b = 1 - m is linear: m + dm = 1 (to the LU solve's rounding)
    assert np.abs(b[hit[~cav]] - dm[hit[~cav]]).max() < 1e-12
    J = lin.J
    lin_r = np.append(J.A @ dz[:-1] + J.b * dz[-1], J.l @ dz[:-1] + J.d * dz[-1]) + r
    other = np.setdiff1d(np.arange(z.size), rows)
    assert np.abs(lin_r[other]).max() < 1e-10 * np.abs(r).max()


# a random-box point (benchmarks/box_sweep.py --random 300 --seed 42) whose refinement
# stalled at a Fischer-Burmeister corner, and its zone-shooting reference
# (tests/references/cavitation_zones.py from the solver's (c, h*); variants agree to 1.7e-13)
CORNER_SCENE = n.Params(
    3571.842032509957, 0.44914595645477823, -2.333603544451803, 4.584750523620625
)
CORNER_REF = (-546.388417743, 669.751462604, 78.2048667639)


@pytest.mark.slow
def test_a_rupture_midpoint_at_the_corner_converges():
    # without the corner rule (corner_radius = 0) the Richardson coarse mesh's exact solve
    # creeps along the kink of the exit rupture interval's midpoint row and raises (20 s);
    # with it the scene converges (6 s) to 1.2e-8, 1.1e-8, 9.4e-9 of the reference in c, h*,
    # mu (estimate 4.6e-8). Both without the path floor's removal (floor_steps = 0), which
    # came later and gives this scene another start for the refinement, from which it
    # converges without the rule too
    with pytest.raises(n.ConvergenceError, match="no convergence in 60 Newton"):
        n.solve(
            CORNER_SCENE,
            tol=1e-6,
            model="cavitation",
            settings=_cav(floor_steps=0, corner_radius=0.0),
        )
    s = n.solve(CORNER_SCENE, tol=1e-6, model="cavitation", settings=_cav(floor_steps=0))
    c, h, mu = CORNER_REF
    assert abs(s.c - c) / max(abs(c), h) < 1e-6
    assert abs(s.h_star - h) / h < 1e-6 and abs(s.mu - mu) / mu < 1e-6
    assert s.error_estimate <= 0.5e-6


def test_arclength_step_solves_the_extended_system():
    # pseudo-arclength in beta (cavitation_arclength): dr/dbeta against a central difference
    # at another step, the block elimination against a dense solve of
    # [[J_z, dr/dbeta], [t_z, t_b]], and the tangent against J_z t_z + dr/dbeta t_b = 0
    from dataclasses import replace

    from softlube.numerics.solvers import cavitation_arclength as ca

    P = n.Params(2.0, 0.3, 0.4, 0.2)
    rng = np.random.default_rng(1)
    x = np.sort(np.concatenate([[-20, 20], rng.uniform(-20, 20, 30)]))
    m = make_mesh(x, P)
    p = 0.5 * np.exp(-(x**2)) + 0.1 * rng.standard_normal(x.size)
    z = cd.pack(
        p, 1 - 0.3 * rng.random(x.size), np.full(x.size, 0.8), 1 - 0.3 * rng.random(x.size - 1), 0.3
    )
    w = rng.choice([0.0, 1.0], x.size - 1)  # reformation rows held fixed, as in the solver
    P_s = float(np.abs(p).max())
    J = cd.residual_and_jacobian(m, z, P, 0.0, P_s, cavity_weight=w)[1]
    rb = ca.beta_derivative(x, z, P, 0.0, P_s, w)
    e = 1e-4
    rpm = [
        cd.residual_and_jacobian(make_mesh(x, q), z, q, 0.0, P_s, False, cavity_weight=w)[0]
        for q in (replace(P, beta=P.beta + e), replace(P, beta=P.beta - e))
    ]
    assert np.abs(rb - (rpm[0] - rpm[1]) / (2 * e)).max() < 1e-6 * np.abs(rb).max()
    tz, tb, rhs = rng.standard_normal(z.size), 0.3, rng.standard_normal(z.size + 1)
    dense = np.block([[J.to_dense(), rb[:, None]], [tz[None, :], np.array([[tb]])]])
    want = np.linalg.solve(dense, rhs)
    got = ca._bordered(J, rb, tz, tb, rhs)
    assert np.abs(got - want).max() < 1e-9 * np.abs(want).max()
    t = ca.tangent(ca.ArcPoint(x, z, P.beta), P, 0.0, w)
    assert t[-1] > 0.0
    assert np.abs(J.to_dense() @ t[:-1] + rb * t[-1]).max() < 1e-9 * np.abs(J.to_dense()).max()


def test_a_carried_state_beyond_the_old_ends_takes_the_far_field():
    # the target's mesh can reach past the path's (its half-width grows with |c| + |beta|/2):
    # with the film carried log-linearly, new nodes there take the far-field pressure
    # (far_field.pressure_tail: p ~ lam/(3x^3) on the left, max(T, p_cav) on the right with
    # theta = h*/h in a ruptured exit), not the log-linear film's constant extrapolation
    # (p = -151 at lam = 7.9e-3, numerics/NOTES.md)
    from softlube.numerics.models.far_field import pressure_tail

    P = n.Params(1.0, 0.1, 0.5)
    x = np.linspace(-20.0, 20.0, 401)
    m = make_mesh(x, P)
    c, H = 0.5, 0.2
    cav = x > 1.0
    p = np.where(cav, 0.0, np.maximum(1.0 - x**2, 0.0) + P.lam / (3.0 * (np.abs(x) + 1.0) ** 3))
    th = np.where(cav, np.minimum(H / (p + m.g - c), 1.0), 1.0)
    thm = np.where(cav[:-1] & cav[1:], np.minimum(H / (m.gm - c), 1.0), 1.0)
    z = cd.pack(p, th, np.full(x.size, H), thm, c)
    x_new = np.linspace(-24.0, 24.0, 961)
    for kw in ({"film_linear": True}, {"regimes": True, "film_linear": True}):
        m2, z2 = cavitation_meshes.interpolate(m, z, P, x_new, **kw)
        p2, th2 = cd.unpack(z2)[:2]
        left, right = x_new < -20.0, x_new > 20.0
        T = np.zeros(x_new.size)
        T[left | right] = pressure_tail(x_new[left | right], c, H, P)[0]
        assert np.abs(p2[left] - T[left]).max() <= 1e-15 * np.abs(T[left]).max()
        assert np.all(p2[right] == np.maximum(T[right], 0.0)) and np.all(T[right] < 0.0)
        h2 = p2 + m2.g - c
        assert np.abs(th2[right] * h2[right] / H - 1.0).max() < 1e-14


@pytest.mark.slow
def test_the_small_lam_beta_stall_is_diagnosed():
    # lam = 1e-3, alpha = 0.1, beta = 1: the beta leg stalls at beta ~ 0.62 where the sealed
    # film in the contact can no longer follow the pattern's steepest descending flank: in a
    # thin full film p' = F(h) = lam (h - h*)/h^3 balances -g', and F is at most
    # 4 lam/(27 h*^2) (at h = 3h*/2, elementary calculus), so the leg stalls once -g' on that
    # flank reaches this bound (measured 1.006 at the stall, 0.999 at beta = 0.588; the
    # arclength branch beyond is vertical in beta, numerics/NOTES.md). The error names it.
    import re

    with pytest.raises(n.ConvergenceError, match="stalled at beta") as exc:
        n.solve(n.Params(1e-3, 0.1, 1.0), tol=1e-6, model="cavitation")
    assert exc.value.stage == "cavitation continuation in beta"
    ratio = float(re.search(r"27 h\*\^2\)\) = ([0-9.eE+-]+)", exc.value.message).group(1))
    # the tangent peaks in the contact's first groove, x ~ -0.765 (the flank at -0.75)
    x_peak = float(
        re.search(r"dp/dbeta\| = [0-9.eE+-]+ at x = ([0-9.eE+-]+)", exc.value.message).group(1)
    )
    assert -0.85 < x_peak < -0.65
    assert 0.99 < ratio < 1.03, exc.value.message
    # measured stalls 0.6181-0.6196 (the rounding of the linear algebra moves it)
    beta = float(re.search(r"stalled at beta = ([0-9.]+)", exc.value.message).group(1))
    assert 0.6 < beta < 0.64


@pytest.mark.slow
def test_a_reformation_front_crossing_a_node_does_not_stall_the_beta_leg():
    # (lam, alpha, beta, phase) = (0.0120, 0.689, 4.895, 6.079) of the random-box sweep: the
    # beta leg stalled at beta = 3.36199, where the first full node after the reformation at
    # x = 0.358 reaches p = p_cav (its p fell from 4.4e-3 to 5e-8 max|p| while beta rose
    # by 0.018: the zone must take that node); with that node carried as cavitated the leg
    # passes (4-5 iterations per step, numerics/NOTES.md). The scene then fails in the
    # refinement (not solved yet): what is tested is only that the leg no longer stalls there
    with pytest.raises(n.ConvergenceError) as exc:
        n.solve(
            n.Params(
                0.012023376435078816, 0.6893879741776056, 4.895243118156342, 6.079042935383881
            ),
            tol=1e-6,
            model="cavitation",
        )
    assert exc.value.stage == "cavitation mesh refinement"
    assert exc.value.params["beta"] == pytest.approx(4.895243118156342, rel=1e-12)


@pytest.mark.hard_regime  # the p_cav leg's path turns on the last bits (node counts)
def test_negative_p_cav_is_continuous_as_p_cav_goes_to_zero():
    # p_cav < 0 (a liquid that holds some tension): behind the exit the cavity reforms into
    # the full-film far field where T(x) ~ -lam/(3 x^3) rises to p_cav, at x_r =
    # (lam/(3|p_cav|))^(1/3). The cavity's load deficit, ~p_cav x_r ~ -|p_cav|^(2/3), moves c
    # by ~|p_cav|^(2/3); the full film beyond x_r adds the Couette drag int_{x_r}^inf
    # 2 lam/(3 x^2) = 2 lam/(3 x_r) ~ |p_cav|^(1/3) to mu. So both go to the p_cav = 0 answer
    # with those exponents (measured 0.65-0.66 and 0.34-0.35 here), and p >= p_cav
    P = n.Params(5.0, 0.1, 0.0)
    s0 = n.solve(P, tol=1e-6, model="cavitation")
    dc, dmu = [], []
    for p_cav in (-1e-5, -1e-4, -1e-3):
        s = n.solve(P, tol=1e-6, model="cavitation", p_cav=p_cav)
        assert s.p_cav == p_cav and s.to_dict()["p_cav"] == p_cav
        assert s.p.min() >= p_cav - 1e-15 * abs(s.p).max() and s.theta.max() <= 1.0
        dc.append(abs(s.c - s0.c))
        dmu.append(abs(s.mu - s0.mu))
    slope_c = np.polyfit(np.log10([1e-5, 1e-4, 1e-3]), np.log10(dc), 1)[0]
    slope_mu = np.polyfit(np.log10([1e-5, 1e-4, 1e-3]), np.log10(dmu), 1)[0]
    assert abs(slope_c - 2 / 3) < 0.05 and abs(slope_mu - 1 / 3) < 0.05, (slope_c, slope_mu)
    # the reformation point where the series says (the zone's end is the first full node)
    x_r = (P.lam / (3 * 1e-3)) ** (1 / 3)
    assert abs(s.cavitated_zones[-1][1] - x_r) < 0.05 * x_r


_SI = [
    "--radius", "0.01", "--load", "100", "--viscosity", "0.1", "--speed", "0.2",
    "--thickness", "1e-4", "--shear-modulus", "1e6", "--poisson", "0.3",
]  # fmt: skip


@pytest.mark.hard_regime  # the p_cav leg's path turns on the last bits (node counts)
def test_physical_solve_honours_model_cavitation_and_p_cav(capsys):
    # `softlube solve --physical ... --model cavitation --p-cav P` solves the cavitation
    # model at the contact's lam (the same answer as the dimensionless solve there), and
    # refuses, with exit 2 naming it, a flag it would ignore; a negative value parses
    # without "=" (--p-cav -1e-3)
    import json

    from softlube.cli.app import main

    cav = ["--model", "cavitation", "--p-cav", "-1e-3", "--tol", "1e-5", "--json"]
    assert main(["solve", "--physical", *_SI, *cav]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["model"] == "cavitation" and d["p_cav"] == -1e-3 and d["cavitated_zones"]
    P = n.Params(d["lam"], d["alpha"], d["beta"], d["phase"])
    s = n.solve(P, tol=1e-5, model="cavitation", p_cav=-1e-3)
    assert (s.c, s.h_star, s.mu) == (d["c"], d["h_star"], d["mu"])
    for flag in (["--lam", "2"], ["--alpha", "0.1"], ["--beta", "1"]):
        assert main(["solve", "--physical", *_SI, *flag]) == 2
        assert flag[0] in capsys.readouterr().err
    assert main(["solve", "--physical", *_SI, "--p-cav", "-1e-3"]) == 2  # full model
    assert "--p-cav" in capsys.readouterr().err


@pytest.mark.hard_regime  # the p_cav leg's path turns on the last bits (node counts)
def test_cavitation_profiles_carry_theta_and_p_cav(tmp_path, capsys):
    from softlube.cli.app import main

    out = tmp_path / "prof.npz"
    args = ["solve", "--lam", "5", "--beta", "0", "--model", "cavitation", "--tol", "1e-5"]
    assert main([*args, "--p-cav", "-1e-3", "--profile", str(out)]) == 0
    z = np.load(out)
    assert float(z["p_cav"]) == -1e-3
    theta, h, p = z["theta"], z["h"], z["p"]
    cav = theta < 1.0
    # in a cavity p = p_cav and theta h = h* (the Couette flux), elsewhere theta = 1
    assert cav.any() and np.all(np.abs(p[cav] + 1e-3) < 1e-12)
    assert np.abs(theta[cav] * h[cav] / float(z["h_star"]) - 1.0).max() < 1e-8
    csv = tmp_path / "prof.csv"
    assert main([*args, "--profile", str(csv)]) == 0
    assert csv.read_text().splitlines()[0].split(",")[-1] == "theta"
    import json

    meta = json.loads((tmp_path / "prof.csv.json").read_text())
    assert meta["p_cav"] == 0.0 and "theta" in meta["columns"]


def test_the_truncation_estimate_widens_a_too_short_domain():
    # the strategy's far-field truncation estimate, which the cavitation model gained with
    # the shared strategy: on |x| <= 3 sqrt(|c|) (x_hat = 3) the answer is 2.7e-4 off with a
    # mesh estimate of 2.4e-7 alone (the solver before the shared strategy returned that);
    # now the re-solves on 1.5 X and 2 X see the domain's error and the domain is widened
    # until the sum is below tol/2 (measured: 1.4e-9 off, |x| <= 12). Reference: the default
    # domain (x_hat = 30) at tol 1e-8, whose estimate includes its own truncation part.
    P = n.Params(5.0, 0.1, 0.0)
    ref = n.solve(P, tol=1e-8, model="cavitation")
    assert ref.error_estimate <= 0.5e-8
    s = n.solve(P, tol=1e-6, model="cavitation", settings=n.SolverSettings(x_hat=3.0))
    err = max(
        abs(s.c - ref.c) / max(abs(ref.c), ref.h_star),
        abs(s.h_star - ref.h_star) / ref.h_star,
        abs(s.mu - ref.mu) / ref.mu,
    )
    assert err < 1e-6 and s.error_estimate <= 0.5e-6
    assert s.x[-1] > 2.0 * 3.0 * np.sqrt(abs(s.c))  # widened
