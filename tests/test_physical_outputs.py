"""Every SI output of ``--physical`` against values derived by hand in this file.

The scales are written here from the paper's definitions, not taken from the code:
K = l_s (1 - 2 nu)/(2 G (1 - nu)), ell = (3 L R K/2)^(1/3), heights in ell^2/(2R), pressure
in 3L/(4 ell), friction mu_dim = (ell/2R) mu, force mu_dim L. Each output is then the scale
times the dimensionless quantity it names, read off the Solution by its own definition
(h at x = 0 by the solution's own Hermite cubic and the film equation).
A second, physical check needs no solution at all: a slow smooth contact is the dry Winkler
contact, whose depth, half-length and peak pressure are ell^2/(2R), ell and 3L/(4 ell) in SI
to O(lam^(1/2)).
"""

import json
import math

import numpy as np
import pytest

from softlube import physical as ph
from softlube.cli import app as cli

SI = dict(
    radius=0.01, load=2.0, viscosity=1e-3, speed=0.01, thickness=20e-6, shear_modulus=10e3,
    poisson=0.3, amplitude=0.5e-6, wavelength=40e-6,
)  # fmt: skip


def hand_scales(si):
    K = si["thickness"] * (1 - 2 * si["poisson"]) / (2 * si["shear_modulus"] * (1 - si["poisson"]))
    ell = (1.5 * si["load"] * si["radius"] * K) ** (1 / 3)
    return ell, ell**2 / (2 * si["radius"]), 0.75 * si["load"] / ell


def h_at_zero(sol):
    """h(0) from the Hermite-Simpson solution's own cubic: p(0) by Hermite interpolation of
    p and p' = lam (h - h*)/h^3 on the interval holding 0, then the film equation
    h = p + x^2 + (beta/2) cos(phase) - c (fourth order, independent of the code's route)."""
    x, p, h = sol.x, sol.p, sol.h
    lam, H = sol.params.lam, sol.h_star
    i = int(np.searchsorted(x, 0.0)) - 1
    d, t = x[i + 1] - x[i], -x[i] / (x[i + 1] - x[i])
    dp = [lam * (h[j] - H) / h[j] ** 3 for j in (i, i + 1)]
    p0 = ((2 * t**3 - 3 * t**2 + 1) * p[i] + (t**3 - 2 * t**2 + t) * d * dp[0]
          + (3 * t**2 - 2 * t**3) * p[i + 1] + (t**3 - t**2) * d * dp[1])  # fmt: skip
    pr = sol.params
    return float(p0 + 0.5 * pr.beta * math.cos(pr.phase) - sol.c)


def test_every_si_output_is_its_scale_times_its_dimensionless_value():
    contact = ph.Contact(**SI)
    sol, dim = ph.solve_physical(contact, tol=1e-6)
    ell, depth, pressure = hand_scales(SI)
    mu_dim = sol.mu * ell / (2 * SI["radius"])
    want = {
        "friction_coefficient": mu_dim,
        "friction_force": mu_dim * SI["load"],
        "min_film_thickness": float(np.min(sol.h)) * depth,
        "central_film_thickness": h_at_zero(sol) * depth,
        "flux_film_thickness": sol.h_star * depth,
        "penetration_depth": sol.c * depth,
        "contact_half_length": ell,
        "peak_pressure": float(np.max(sol.p)) * pressure,
    }
    for name, value in want.items():
        # h(0): Hermite against the code's sixth-order polynomial, 2.3e-8 apart at tol 1e-6
        # (linear interpolation was 4.7e-4 off); the rest: exact products
        rel = 1e-6 if name == "central_film_thickness" else 1e-13
        assert getattr(dim, name) == pytest.approx(value, rel=rel), name
    # the README's hydrogel numbers, from the hand scales: mu_dim 0.00968, min film 0.34 um
    assert mu_dim == pytest.approx(0.00968, abs=5e-6)
    assert want["min_film_thickness"] == pytest.approx(3.4e-7, abs=5e-9)


def test_the_command_line_prints_the_same_si_values(capsys):
    args = [f"--{k.replace('_', '-')}={v}" for k, v in SI.items()]
    assert cli.main(["solve", "--physical", *args, "--tol", "1e-6", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ell, depth, pressure = hand_scales(SI)
    assert d["contact_half_length_m"] == pytest.approx(ell, rel=1e-13)
    assert d["depth_scale_m"] == pytest.approx(depth, rel=1e-13)
    assert d["pressure_scale_Pa"] == pytest.approx(pressure, rel=1e-13)
    assert d["flux_film_thickness_m"] == pytest.approx(d["h_star"] * depth, rel=1e-13)
    assert d["penetration_depth_m"] == pytest.approx(d["c"] * depth, rel=1e-13)
    assert d["friction_coefficient"] == pytest.approx(d["mu"] * ell / (2 * SI["radius"]), rel=1e-13)
    assert d["friction_force_N_per_m"] == pytest.approx(
        d["friction_coefficient"] * SI["load"], rel=1e-13
    )


def test_a_slow_smooth_contact_is_the_dry_winkler_contact_in_si():
    """v -> 0, no pattern: the dry Winkler contact p = (c - x^2/2R)/K on |x| < ell carries L
    with depth c = ell^2/(2R) and peak pressure 3L/(4 ell); the lubricated one differs by
    O(lam^(1/2)) (lam = 2.4e-6 here: 1 - c = 1.08 h*, h* = sqrt(2/27) lam^(1/2))."""
    si = {**SI, "speed": 1e-7, "amplitude": 0.0, "wavelength": None}
    contact = ph.Contact(**si)
    with pytest.warns(ph.PhysicalValidityWarning, match="outside the tested box"):
        _, dim = ph.solve_physical(contact, tol=1e-6)
    ell, depth, pressure = hand_scales(si)
    slack = 3 * math.sqrt(2 / 27) * math.sqrt(contact.params(warn=False).lam)
    assert dim.penetration_depth == pytest.approx(depth, rel=slack)
    assert dim.peak_pressure == pytest.approx(pressure, rel=slack)
    assert dim.contact_half_length == pytest.approx(ell, rel=1e-14)
    assert 0 < dim.flux_film_thickness < slack * depth
