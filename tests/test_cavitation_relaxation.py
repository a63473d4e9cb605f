"""The cavitating Newton answer against an independent route: pseudo-transient relaxation
of the time-dependent Elrod-Adams equation with its own, conservative first-order
finite-volume discretisation (tests/references/cavitation_relaxation.py).

The relaxation's mesh scales with its spacing d0 everywhere (>= 10 cells per pattern
period), so its error is e(d0) = a d0 + b d0^2 + ...: measured, the changes Q(d0) - Q(2 d0)
fall by 1.55-2.4 per halving of d0 (c, h*, mu on the three scenes below; 2 is first order).
With the changes D1 = Q(2e-3) - Q(4e-3), D2 = Q(1e-3) - Q(2e-3), the Richardson value
R = 2 Q(1e-3) - Q(2e-3) has the error -2e-6 b = (D1 - 2 D2)/3 to that order; the bound is
3 times it, |D1 - 2 D2| (measured: that estimate is 0.72-1.36 times R's actual error
against the zone reference on c, h*, mu of all three scenes, so the bound holds with margins
2.2-4.1; numerics/NOTES.md. It is for these spacings: at (1e-3, 5e-4) the estimate of mu at
(5, 0.1, 1) was 0.34 of the error, margin 1.0). A different steady state would
differ by far more: the old relaxation (unresolved pattern, p_0 = 0) missed (5, 0.1, 1) by
2.5% in c; full Sommerfeld against cavitation differs by 16-78% in mu.
"""

import math

import pytest
from references.cavitation_relaxation import relax

from softlube import numerics as n

# Measured (`python tests/references/cavitation_relaxation.py LAM ALPHA BETA 4e-3 2e-3 1e-3`,
# each spacing started from the previous one's state; load 2.5-3.8), against the zone reference
# (tests/references/cavitation_zones.py):
#   (0.05, 0.1, 0): c = 0.9115717, 0.9118981, 0.9120639; R = 0.9122296, off by 1.6e-6
#     against the bound 5.1e-6 (h*: 9.2e-7 vs 2.7e-6; mu: 2.8e-6 vs 1.2e-5); 7 s.
#   (0.5, 0.1, 1), the small-lam patterned scene: c = 0.3788376, 0.3751216, 0.3733639;
#     R = 0.3716062, off by 7.4e-5 against the bound 2.0e-4 (h*: 1.6e-5 vs 4.3e-5; mu:
#     2.3e-4 vs 7.6e-4); 19 s (9 s of it the first, cold, run).
#   (5, 0.1, 1): c = -0.7274785, -0.7264032, -0.7257098; R = -0.7250164, off by 1.1e-4
#     against the bound 3.1e-4 (h*: 1.3e-5 vs 2.9e-5; mu: 1.4e-4 vs 3.1e-4); 9 s.
# Newton (tol 1e-8) agrees with the zone reference to <= 4e-8. The relaxed states have the
# reference's zones (d0 = 1e-3: one exit cavity from 0.928 against 0.927602 for
# (0.5, 0.1, 1); (0.747, 0.803), (0.926, inf) against (0.746444, 0.802961), (0.924951, inf)
# for (5, 0.1, 1)). With the old inlet value p_0 = 0 put back, (5, 0.1, 1) gives
# R = -0.7233521 (1.6e-3 off, 5x the bound) and this test fails at c.
SCENES = [n.Params(0.05, 0.1, 0.0), n.Params(0.5, 0.1, 1.0), n.Params(5.0, 0.1, 1.0)]
SPACINGS = (4e-3, 2e-3, 1e-3)
#: Newton at tol 1e-8 (<= 4e-8 from the zone reference here) and the relaxation's steady
#: residual (flux spread <= 2e-8 relative), amplified 3x by R = 2 Q(1e-3) - Q(2e-3)
SLACK = 1e-7
#: zone edges: the relaxation's first cavitated node against Newton's last full node, first
#: order in d0 = 1e-3 (measured offsets from the reference <= 1.1e-3)
EDGE_TOL = 5e-3


def _relaxed(P):
    out, prev = [], None
    for d0 in SPACINGS:
        prev = relax(P, d0=d0, start=prev)
        out.append(prev)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("P", SCENES, ids=["smooth", "small-lam-patterned", "patterned"])
def test_newton_matches_the_relaxed_elrod_adams_steady_state(P):
    s = n.solve(P, tol=1e-8, model="cavitation")
    coarse, mid, fine = _relaxed(P)
    for key, val in (("c", s.c), ("h_star", s.h_star), ("mu", s.mu)):
        d1, d2 = mid[key] - coarse[key], fine[key] - mid[key]
        # first order (ratio -> 2; measured 1.55-2.4): the premise of the Richardson value
        assert 1.25 <= d1 / d2 <= 3.2, (key, d1, d2)
        richardson = 2.0 * fine[key] - mid[key]
        assert abs(val - richardson) <= abs(d1 - 2.0 * d2) + SLACK * max(1.0, abs(val)), key
    # the relaxed state conserves mass by construction of its scheme: one flux through every
    # face at the steady state (measured spread <= 2e-8 relative)
    assert fine["flux_spread"] < 1e-6
    # and it has Newton's zones
    zones = sorted(s.cavitated_zones)
    assert len(zones) == len(fine["cavities"]), (zones, fine["cavities"])
    for (a, b), (ra, rb) in zip(zones, fine["cavities"], strict=True):
        assert abs(a - ra) < EDGE_TOL
        assert (math.isinf(b) and math.isinf(rb)) or abs(b - rb) < EDGE_TOL


def test_relaxation_refuses_a_spacing_that_does_not_resolve_the_pattern():
    with pytest.raises(ValueError, match="d0"):
        relax(n.Params(5.0, 0.1, 1.0), d0=8e-3)


def test_relaxation_refuses_a_start_from_another_scene():
    with pytest.raises(ValueError, match="start"):
        relax(n.Params(5.0, 0.1, 1.0), d0=4e-3, start={"params": n.Params(5.0, 0.1, 0.0)})
