"""The cavitation model's zone-form guard (Status.NOT_A_STEADY_STATE,
numerics/solvers/cavitation_guards.py; the zone form in numerics/crosscheck/zone_residual.py):
the march against closed forms and the independent zone reference, acceptance of verified
states, refusal of planted artefacts that pass the mass and front guards.

Reference roots come from the test-side zone shooting (tests/references/cavitation_zones.py,
its own far-field quadrature and Newton; nothing of numerics), solved from the solver's
(c, h*) as a start."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from references.cavitation_zones import Scene, solve_zones

from softlube import numerics as n
from softlube.numerics.crosscheck import zone_residual as zr
from softlube.numerics.discretisation import cavitation_rows as cd
from softlube.numerics.discretisation.cavitation_fronts import cavitated_zones, mass_defects
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.solvers import cavitation_context
from softlube.numerics.solvers.cavitation import solve_cavitation
from softlube.numerics.solvers.cavitation_context import CavitationContext
from softlube.numerics.solvers.cavitation_guards import discrete_guards, zone_guard

CAV = n.DEFAULT_SETTINGS.cavitation

# a random-box point whose discrete state without the front moves is an artefact
# (tests/test_cavitation.py FRONT_SCENE) and its zone-shooting reference root (c, h*)
FRONT_SCENE = n.Params(
    27.735004456897233, 0.562507812644836, 1.1841432149082713, 1.9097747902627993
)
FRONT_ROOT = (-4.266807379652822, 5.388105297651098)


def _right_full(s) -> bool:
    return not (s.cavitated_zones and math.isinf(s.cavitated_zones[-1][1]))


def _ends(c: float, beta: float, x_hat: float) -> tuple:
    w = x_hat * math.sqrt(max(1.0, abs(c) + 0.5 * abs(beta)))
    return (-w, w)


def _distance(s, ref) -> float:
    """The state's relative distance from the reference root in (c, h*)."""
    return max(
        abs(s.c - ref.c) / max(abs(ref.c), ref.h_star), abs(s.h_star - ref.h_star) / ref.h_star
    )


def _guard(s, theta=None, c=None, h_star=None, tol=1e-6):
    theta = s.theta if theta is None else theta
    c = s.c if c is None else c
    h_star = s.h_star if h_star is None else h_star
    return zone_guard(s.params, s.x, theta, c, h_star, s.p_cav, _right_full(s), tol, CAV)


def _discrete_guards(s, theta=None, c=None, h_star=None) -> None:
    """The mass and front guards on the state with theta, c or h* planted (p as solved)."""
    theta = s.theta if theta is None else theta
    c = s.c if c is None else c
    h_star = s.h_star if h_star is None else h_star
    m = make_mesh(s.x, s.params)
    z = cd.pack(s.p, theta, np.full(s.x.size, h_star), np.ones(s.x.size - 1), c)
    ctx = CavitationContext(s.p_cav, 1.0, n.DEFAULT_SETTINGS)
    discrete_guards(ctx, m, z, s.params, cavitated_zones(s.x, theta, _right_full(s)))


@pytest.fixture(scope="module")
def smooth():
    """(5, 0.1, 0) at tol 1e-6 and its zone-reference root."""
    s = n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6, model="cavitation")
    return s, solve_zones(Scene(5.0, 0.1, 0.0), s.c, s.h_star)


@pytest.fixture(scope="module")
def reforming():
    """(5, 0.1, 0) at p_cav = -0.05, tol 1e-6: an exit cavity that reforms at x ~ 3.1."""
    return n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6, model="cavitation", p_cav=-0.05)


def test_the_march_has_the_closed_form_rupture_and_the_reference_root(smooth):
    # at the independent reference's root the zone form asks for no step (the two far-field
    # closures differ: series against quadrature; measured 2.2e-12 at x_hat = 60); the
    # smooth cylinder's exit rupture is the closed form g(r) + p_cav = h*, r = sqrt(c + h* -
    # p_cav); a point moved by d from the root is asked for the step d (to O(d^2))
    _, ref = smooth
    P = n.Params(5.0, 0.1, 0.0)
    ends = _ends(ref.c, 0.0, 60.0)
    at_root = zr.zone_residual(P, ref.c, ref.h_star, 0.0, (), ends)
    assert at_root.step < 1e-10
    ((r, f),) = at_root.form.cavities
    assert r == pytest.approx(math.sqrt(ref.c + ref.h_star), rel=1e-13) and math.isinf(f)
    d = 1e-4
    moved = zr.zone_residual(P, ref.c, ref.h_star * (1 + d), 0.0, (), ends)
    assert moved.step == pytest.approx(d, rel=2e-3)
    form = zr.march(ref.c, ref.h_star, P, -0.05, ends)
    assert form.cavities[-1][0] == pytest.approx(math.sqrt(ref.c + ref.h_star + 0.05), rel=1e-13)


@pytest.mark.parametrize(
    "scene", [(2.0, 0.3, 0.4, 0.2), (5.0, 0.5, 1.0, 0.0)], ids=["lam2-pattern", "lam5-pattern"]
)
def test_the_guard_accepts_verified_states(scene, smooth):
    # each state verified against the zone reference (within tol in c and h*, the same
    # cavities) is accepted, and the guard's step is its distance from that root (they agree
    # to 0.2%: 1.451e-8/1.451e-8 and 1.901e-8/1.904e-8 measured; the guard's domain is the
    # state's, the reference's infinite)
    s = n.solve(n.Params(*scene), tol=1e-6, model="cavitation")
    ref = solve_zones(Scene(*scene), s.c, s.h_star)
    dist = _distance(s, ref)
    assert dist < 1e-6
    check = _guard(s)
    assert check.structure == "" and check.step == pytest.approx(dist, rel=0.02)
    assert len(check.form.cavities) == len(ref.cavities)
    s0, ref0 = smooth
    assert _guard(s0).step == pytest.approx(_distance(s0, ref0), rel=0.02)


@pytest.mark.parametrize("p_cav", [-0.05, -1e-3])
def test_the_guard_accepts_the_p_cav_below_zero_states(p_cav, reforming):
    # no independent p_cav < 0 reference exists on the test side: what is checked is that
    # the returned state's zone form (an exit cavity that reforms, at x ~ 3.1 and ~ 11.9)
    # has the state's cavities and asks for a step below tol (measured 1.8e-8, 5.0e-9)
    s = (
        reforming
        if p_cav == -0.05
        else n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6, model="cavitation", p_cav=p_cav)
    )
    check = _guard(s)
    (cavity,) = check.form.cavities
    assert check.structure == "" and check.step < 1e-6 and math.isfinite(cavity[1])


def test_a_moved_front_passes_the_other_guards_and_is_refused(reforming):
    # the state's reformation front moved upstream by 3 nodes (the cavity's last nodes set
    # full, p = p_cav there as solved): mass is conserved in the rest of the cavity and p
    # does not jump at the new front, so the mass and front guards pass; the zone form at
    # the same (c, h*) reforms where the state did, outside the moved front's bracket
    s = reforming
    cav = s.theta < 1.0 - 1e-9
    j = int(np.flatnonzero(cav[:-1] & ~cav[1:])[-1])
    theta = s.theta.copy()
    theta[j - 2 : j + 1] = 1.0
    _discrete_guards(s, theta=theta)
    _guard(s)  # as solved: accepted
    with pytest.raises(n.ConvergenceError, match="reformation at") as exc:
        _guard(s, theta=theta)
    assert exc.value.status is n.Status.NOT_A_STEADY_STATE
    assert exc.value.stage == "cavitation zone form"


@pytest.mark.parametrize("which", ["c", "h_star"])
def test_a_moved_root_passes_the_other_guards_and_is_refused(which, smooth):
    # (c, h*) moved by d relative from the verified state: the mass and front guards pass
    # (theta h/h* moves by ~d < mass_defect_limit); the guard asks for the step d back (to
    # the state's own distance from the root, 5.9e-9) and refuses it above its limit, but
    # accepts a move of tol/3
    s, ref = smooth
    scale = max(abs(s.c), s.h_star) if which == "c" else s.h_star
    limit = CAV.zone_step_factor * 1e-6 + CAV.zone_step_floor
    for d, refused in ((3.0 * limit, True), (1e-6 / 3.0, False)):
        value = (s.c if which == "c" else s.h_star) + d * scale
        moved = {which: value}
        _discrete_guards(s, **moved)
        if not refused:
            assert _guard(s, **moved).step == pytest.approx(d, abs=2 * _distance(s, ref))
            continue
        with pytest.raises(n.ConvergenceError, match="relative step") as exc:
            _guard(s, **moved)
        assert exc.value.status is n.Status.NOT_A_STEADY_STATE
        assert exc.value.residual == pytest.approx(d, abs=2 * _distance(s, ref) + 1e-3 * d)


def test_the_artefact_of_unmoved_fronts_is_refused_on_its_own(monkeypatch):
    # without the front moves the solver reaches a discrete state whose interior cavity
    # runs past the reference's reformation (0.9242 against 0.9143): its zones conserve
    # mass and its estimate is 8.8e-10 at tol 1e-8, but (c, h*) is 8.1e-7 off the root.
    # The front guard refuses it (R > 1.5); the zone guard refuses it on its own, the zone
    # form reforming outside the state's bracket, and asks for the step back to the root
    monkeypatch.setattr(cavitation_context, "moved_fronts", lambda *a: None)
    s = solve_cavitation(FRONT_SCENE, 1e-8, 0.0, check_mass=False)
    assert max(mass_defects(s.x, s.h, s.theta, s.h_star, s.cavitated_zones)) <= 1e-3
    with pytest.raises(n.ConvergenceError, match="times what the film builds"):
        _discrete_guards(s)
    with pytest.raises(n.ConvergenceError, match="reformation at") as exc:
        _guard(s, tol=1e-8)
    c, h = FRONT_ROOT
    dist = max(abs(s.c - c) / max(abs(c), h), abs(s.h_star - h) / h)
    assert dist > 50e-8 and exc.value.residual == pytest.approx(dist, rel=0.02)
    assert exc.value.status is n.Status.NOT_A_STEADY_STATE


def test_solve_refuses_a_state_through_the_guard(smooth):
    # wired into the solver: with a limit below the state's distance from the root (5.9e-9
    # at tol 1e-6) the same solve raises, with the step as its residual, instead of returning
    s, ref = smooth
    strict = replace(
        n.DEFAULT_SETTINGS,
        cavitation=replace(CAV, zone_step_factor=0.0, zone_step_floor=1e-10),
    )
    with pytest.raises(n.ConvergenceError, match="not a steady state") as exc:
        n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6, model="cavitation", settings=strict)
    assert exc.value.status is n.Status.NOT_A_STEADY_STATE
    assert exc.value.residual == pytest.approx(_distance(s, ref), rel=0.02)
    assert "cavities of the zone form" in exc.value.message


def test_the_zone_settings_are_checked():
    with pytest.raises(ValueError, match="zone_rtol"):
        replace(CAV, zone_rtol=0.0)
    with pytest.raises(ValueError, match="zone_step_factor"):
        replace(CAV, zone_step_factor=-1.0)
