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

# measured with `python tests/cavitation_relaxation_reference.py LAM 0.1 BETA 4e-3 2e-3`
# and `python benchmarks/cavitation_mass.py LAM 0.1 BETA --tol 1e-8` (numerics/NOTES.md)
SCENES = [n.Params(0.05, 0.1, 0.0), n.Params(0.05, 0.1, 1.0)]


@pytest.mark.slow
@pytest.mark.parametrize("P", SCENES, ids=["smooth", "patterned"])
def test_newton_matches_the_relaxed_elrod_adams_steady_state(P):
    s = n.solve(P, tol=1e-8, model="cavitation")
    coarse, fine = relax(P, d0=4e-3), relax(P, d0=2e-3)
    for key, val in (("c", s.c), ("h_star", s.h_star), ("mu", s.mu)):
        change = abs(fine[key] - coarse[key])
        assert abs(val - fine[key]) <= 3.0 * change + 1e-9, key
    # the relaxed state conserves mass by construction of its scheme (one flux through
    # every face), and its cavity theta h = h* holds to its Newton tolerance
    assert fine["flux_spread"] < 1e-6 and fine["theta_h_defect"] < 1e-6
    assert np.isfinite(s.mu)
