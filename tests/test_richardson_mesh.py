"""The Richardson part of Newton's estimate compares the solution on its mesh with the one
on every other node of it, |Q_n - Q_n/2|/15 (numerics/solvers/strategy.py, step 4). The 1/15
is the 4th-order Richardson factor for two discretisations of the SAME problem: the coarse
mesh must span the same domain [-X, X], so the refined mesh needs an even number of
intervals (with an odd one, x[::2] drops x_n and the coarse problem is closed by the far
field one interval early: a different truncated problem, whose truncation change enters
the "mesh" estimate). Found as a surviving mutant (benchmarks/mutation.py, even_intervals).
"""

import pytest

from softlube.numerics.reference_problems import PANEL


@pytest.mark.parametrize("name", list(PANEL))
def test_refined_mesh_coarsens_onto_the_same_domain(panel_solutions, name):
    s = panel_solutions[name]
    assert (s.x.size - 1) % 2 == 0, s.x.size
    coarse = s.x[::2]
    assert coarse[0] == s.x[0] and coarse[-1] == s.x[-1]
