"""Slow: small lam with a pattern, where the branch folds (run with --runslow).

The second test is the point where the steady problem has a continuum of solutions.

At lam = 1e-3, alpha = 0.1, beta = 1 the branch followed down from lam = 5 passes a
cascade of folds (the exit-side gaps close one by one; the last one closes at nearly
constant lam ~ 3.74e-3, see numerics/NOTES.md). The steady state the solver returns is
checked against pseudo-transient relaxation on a fixed uniform mesh
(tests/references/relaxation.py), which uses neither continuation nor mesh adaptation.

Measured with `python tests/references/relaxation.py 1e-3 0.1 1 0 2e-4 1e-4`: d0 = 2e-4
and 1e-4 give c = 0.8622465207, 0.8622465859 and h* = 0.0030934277, 0.0030934272, so the
d0 = 1e-4 value is within |change|/15 ~ 5e-9 (c) and 1e-8 (h*) relative of its mesh limit;
the Newton solution at tol 1e-8 differs from it by 5e-9 (c) and 9e-9 (h*). The bound 3e-8
is the relaxation's estimated error plus the solver's tol plus margin; another steady
state would differ by more than 1e-2.
"""

import pytest
from references.relaxation import relax

from softlube import numerics as n


@pytest.mark.slow
@pytest.mark.hard_regime
def test_folded_branch_reaches_the_relaxed_steady_state():
    P = n.Params(1e-3, 0.1, 1.0, 0.0)
    s = n.solve(P, tol=1e-8)  # (raises unless its estimate is <= tol/2: nothing to assert)
    c_ref, h_ref, _ = relax(P, d0=1e-4)
    assert abs(s.c - c_ref) <= 3e-8 * abs(c_ref)
    assert abs(s.h_star - h_ref) <= 3e-8 * h_ref


@pytest.mark.slow
@pytest.mark.hard_regime
def test_continuum_of_steady_states_raises_and_says_so():
    # A point of `box_sweep.py --random 40 --seed 42` (numerics/NOTES.md): on the way down
    # in lam the fixed-lam Jacobian becomes singular to machine precision (a continuum of
    # steady states along which c and mu change). The solver must not return one of them
    # as "the" answer; it raises and names the cause.
    P = n.Params(0.00958834, 0.562955, -7.82849, 4.22381)
    with pytest.raises(n.NonUniqueSolutionError) as info:
        n.solve(P, tol=1e-8)
    assert isinstance(info.value, n.ConvergenceError)
    assert "numerically singular" in str(info.value)
    assert info.value.params["lam"] > P.lam  # where the continuation stopped
    ev = info.value.evidence
    # singular to machine precision relative to the largest singular value (issue 2's
    # dense SVD: 2.7e-16 against 1.2e4); the next one is regular
    assert ev["sigma_min"][0] < 1e-12 * ev["sigma_max"]
    assert ev["sigma_min"][1] > 1e3 * ev["sigma_min"][0]
    # along the null direction the residual stays converged while c and mu move
    assert ev["residual_moved"] <= max(10 * ev["residual"], 1e-10)
    assert abs(ev["dc"]) > 0 and abs(ev["dmu"]) > 0
