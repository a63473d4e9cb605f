"""Checks of the zone-shooting reference for the cavitation model
(tests/references/cavitation_zones.py) against mathematics, and of softlube's cavitation
model against it (slow)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from references.cavitation_zones import (
    LOAD,
    Scene,
    Settings,
    gap,
    left_tail,
    profile,
    reference,
    solve_zones,
)
from scipy.integrate import simpson, solve_ivp

from softlube.asymptotics import swift_stieber
from softlube.numerics.errors import ConvergenceError


def _rel(a, b, scale):
    return abs(a - b) / scale


@pytest.mark.parametrize(("lam", "beta"), [(5.0, 0.0), (5.0, 1.0)])
def test_left_tail_matches_direct_integration_from_far(lam, beta):
    """The inlet tail (quadrature of the linearised film + closed-form series) against
    DOP853 integration of the film equation itself from x = -400, started on the
    tail's own value there (at |x| = 400 its error is ~ (20/400)^12 smaller): p, int p and
    the drag over (-inf, -20)."""
    sc, c, hs = Scene(lam, 0.1, beta), -0.3, 1.1
    st = Settings()
    X0, X = -400.0, -20.0
    tail = left_tail(X, c, hs, sc, st, S=2000.0)
    far = left_tail(X0, c, hs, sc, st, S=2000.0)
    k, b = sc.k, sc.b

    def f(x, y):
        h = y[0] + x * x + b * math.cos(k * x) - c
        return [lam * (h - hs) / h**3, y[0], lam * (2 / (3 * h) - hs / (2 * h * h))]

    sol = solve_ivp(f, (X0, X), [far["p"], 0.0, 0.0], method="DOP853", rtol=1e-13, atol=1e-18)
    p, W, D = sol.y[:, -1]
    # measured 1.1e-11, 6.1e-12, 3.6e-12 (lam = 5, beta = 1); 5e-9 at X = -10
    assert abs(p - tail["p"]) <= 1e-10 * tail["p"]
    assert abs(far["load"] + W - tail["load"]) <= 1e-10 * tail["load"]
    assert abs(far["drag"] + D - tail["drag"]) <= 1e-10 * tail["drag"]


def test_large_lam_approaches_swift_stieber():
    """beta = 0, lam = 1e2 and 1e3: the exact rigid Swift-Stieber limit with its O(Lambda0)
    correction (asymptotics.swift_stieber) leaves an O(Lambda0^2) ~ lam^-3 remainder: the
    remainder is small and falls by ~10^3 from lam = 1e2 to 1e3 (a 10^1.5 fall would mean
    the first-order correction is wrong, no fall a wrong limit). Measured: 1.26e-4, 1.29e-7
    (and 1.29e-10 at lam = 1e4), the largest of c, h*, mu."""
    rem = {}
    for lam in (1e2, 1e3):
        pred = swift_stieber.predicted(lam)
        s = solve_zones(Scene(lam, 0.1, 0.0), pred["c"], pred["h_star"])
        rem[lam] = max(
            _rel(s.c, pred["c"], abs(pred["c"])),
            _rel(s.h_star, pred["h_star"], pred["h_star"]),
            _rel(s.mu, pred["mu"], pred["mu"]),
        )
        # the rupture point is the Swift-Stieber exit (X_e + Lambda E1) |c|^(1/2) to
        # O(Lambda^2), Lambda = lam/(6 |c|^(5/2)) (measured remainder 0.16 Lambda^2 at 1e2)
        rl = swift_stieber.rigid_limit()
        lam_ = lam / (6.0 * (-s.c) ** 2.5)
        X_e = float(rl["X_e"]) + lam_ * float(rl["E1"])
        assert abs(s.cavities[-1][0] / math.sqrt(-s.c) - X_e) < lam_**2
    assert rem[1e3] < 1e-6
    assert 10**2.5 < rem[1e2] / rem[1e3] < 10**3.5


@pytest.fixture(scope="module")
def patterned():
    """(lam, alpha, beta) = (5, 0.3, 1): a pattern with an interior cavity, cheap (wider
    period). The start is a crude guess (the smooth cylinder's order of magnitude)."""
    return solve_zones(Scene(5.0, 0.3, 1.0), -0.6, 1.25)


def test_zone_conditions_hold(patterned):
    """The answer is an Elrod-Adams state: p >= 0 in every film zone, theta = h*/g <= 1 in
    every cavity, p = 0 at every zone edge, the Swift-Stieber condition g = h* at every
    rupture, and the load 4/3 re-integrated from the dense profile."""
    s = patterned
    sc = s.scene
    assert len(s.cavities) >= 2  # an interior cavity as well as the exit cavity
    x = np.linspace(-3.0, 3.0, 60001)
    p, theta = profile(s, x)
    assert p.min() >= -1e-12
    assert theta.max() <= 1.0 + 1e-12
    for a, b in s.cavities:
        xs = np.linspace(a, min(b, 3.0), 2001)
        assert gap(xs, s.c, sc).min() >= s.h_star * (1 - 1e-12)
        assert abs(float(gap(a, s.c, sc)) - s.h_star) < 1e-12 * s.h_star  # rupture: g = h*
    for a, _b in s.films:
        if math.isfinite(a):
            assert abs(profile(s, np.array([a]))[0][0]) < 1e-11  # reformation: p = 0
    # the load again, by Simpson's rule on the dense profile zone by zone, plus the inlet
    # beyond -L by its two-term series p ~ lam/(3|x|^3) + lam (2c - h*)/(5|x|^5)
    L = -20.0 * math.sqrt(max(1.0, abs(s.c) + abs(sc.b)))
    segs = [np.linspace(max(a, L), b, 40001) for a, b in s.films]
    p = profile(s, np.concatenate(segs))[0]
    load, i = 0.0, 0
    for seg in segs:
        load += simpson(p[i : i + seg.size], x=seg)
        i += seg.size
    load += sc.lam / (6.0 * L * L) + sc.lam * (2.0 * s.c - s.h_star) / (20.0 * L**4)
    assert abs(load - LOAD) < 1e-7  # the series remainder ~ lam c^2/(14 L^6) ~ 1e-8


def test_flux_is_conserved(patterned):
    """q = lam h theta - h^3 p' = lam h* at every point (p' by centred differences of the
    dense film profile, 0 in cavities): the one flux the zones are built on."""
    s = patterned
    x = np.concatenate([np.linspace(-3.0, 3.0, 3001)])
    e = 1e-5
    p, theta = profile(s, x)
    dp = (profile(s, x + e)[0] - profile(s, x - e)[0]) / (2 * e)
    h = p + gap(x, s.c, s.scene)
    near_edge = np.zeros(x.size, dtype=bool)
    for z in s.films + s.cavities:
        for edge in z:
            near_edge |= np.abs(x - edge) < 2 * e
    q = s.scene.lam * h * theta - h**3 * dp
    assert np.abs(q - s.scene.lam * s.h_star)[~near_edge].max() < 1e-6 * s.scene.lam * s.h_star


def test_error_estimate_is_small_on_a_smooth_scene():
    """lam = 5, beta = 0: the estimate (tolerances x10, far point x1.5, panels /2) is below
    1e-9 and the answer satisfies the two conditions to rounding."""
    ref = reference(Scene(5.0, 0.1, 0.0), -0.5, 1.3)
    assert ref.error_estimate < 1e-9
    assert max(abs(v) for v in ref.solution.residual) < 1e-12


def test_bad_input_and_failures():
    with pytest.raises(ValueError, match="lam"):
        Scene(0.0, 0.1, 1.0)
    with pytest.raises(ValueError, match="alpha"):
        Scene(1.0, -0.1, 1.0)
    with pytest.raises(ConvergenceError, match="not admissible"):
        solve_zones(Scene(5.0, 0.1, 0.0), -200.0, 1.0)  # g > h* everywhere


@pytest.mark.slow
@pytest.mark.parametrize(
    ("lam", "alpha", "beta", "guess"),
    [(5.0, 0.1, 0.0, (-0.5, 1.3)), (5.0, 0.1, 1.0, (-0.7, 1.2))],
)
def test_cavitation_model_agrees_with_zone_reference(lam, alpha, beta, guess):
    """softlube's cavitation model (semismooth Newton on its Hermite-Simpson mesh) against
    the zone reference, within the sum of the two error estimates (each relative, the c
    error relative to max(|c|, h*)), and the same zones."""
    import softlube

    ref = reference(Scene(lam, alpha, beta), *guess)
    sol = softlube.solve(
        softlube.Params(lam=lam, alpha=alpha, beta=beta), model="cavitation", tol=1e-6
    )
    r = ref.solution
    bound = sol.error_estimate + ref.error_estimate
    assert abs(sol.c - r.c) / max(abs(r.c), r.h_star) <= bound
    assert abs(sol.h_star - r.h_star) / r.h_star <= bound
    assert abs(sol.mu - r.mu) / r.mu <= bound
    assert len(sol.cavitated_zones) == len(r.cavities)
    for (a, b), (ra, rb) in zip(sorted(sol.cavitated_zones), r.cavities, strict=False):
        assert abs(a - ra) < 5e-3  # node positions of the mesh against exact edges
        assert (math.isinf(b) and math.isinf(rb)) or abs(b - rb) < 5e-3
