"""The cavitating Newton answer against an independent route: pseudo-transient relaxation
of the time-dependent Elrod-Adams equation with its own, conservative first-order
finite-volume discretisation (tests/cavitation_relaxation_reference.py).

The relaxation's own error is first order in its spacing d0 but not a clean power (its
graded far mesh; measured ratios of successive changes 1.5-1.9, see the numbers below), so
the bound is 3 times its own change between d0 = 4e-3 and 2e-3: a geometric error sequence
with ratio >= 4/3 has |error(d0)| <= 3 |Q(d0) - Q(2 d0)|. A different steady state would
differ by far more (full Sommerfeld against cavitation: 16-78% in mu).
"""

import numpy as np
import pytest
from cavitation_relaxation_reference import relax

from softlube import numerics as n

# Measured, `python tests/cavitation_relaxation_reference.py 0.05 0.1 0 4e-3 2e-3` (26 s and
# 56 s at load 3): c = 0.9113541, 0.9116417; h* = 0.0709220, 0.0706947; mu = 0.2181592,
# 0.2188416; Newton (tol 1e-8): c = 0.9122312, h* = 0.0704405, mu = 0.2196226, so the fine
# relaxation is off by 5.9e-4 (c), 2.5e-4 (h*), 7.8e-4 (mu) against 3x its own change of
# 8.6e-4, 6.8e-4, 2.0e-3. The patterned scene (5, 0.1, 1) is not in the test: the relaxation
# now finishes there (d0 = 4e-3, 2e-3, 1e-3: c = -0.74417, -0.74309, -0.74754 against
# Newton's -0.72491) but does not approach Newton's answer as d0 halves, so this bound fails
# there; open, numerics/NOTES.md.
SCENES = [n.Params(0.05, 0.1, 0.0)]


@pytest.mark.slow
@pytest.mark.parametrize("P", SCENES, ids=["smooth"])
def test_newton_matches_the_relaxed_elrod_adams_steady_state(P):
    s = n.solve(P, tol=1e-8, model="cavitation")
    coarse, fine = relax(P, d0=4e-3), relax(P, d0=2e-3)
    for key, val in (("c", s.c), ("h_star", s.h_star), ("mu", s.mu)):
        change = abs(fine[key] - coarse[key])
        assert abs(val - fine[key]) <= 3.0 * change + 1e-9, key
    # the relaxed state conserves mass by construction of its scheme: one flux through every
    # face at the steady state (measured spread 9.9e-8 relative)
    assert fine["flux_spread"] < 1e-6
    assert np.isfinite(s.mu)
