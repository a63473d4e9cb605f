"""Slow: the solver converges on the whole benchmark grid (run with --runslow).

The grid of benchmarks/box_sweep.py (7 lam x 3 alpha x 3 beta x 2 phases, tol 1e-8); the
last full run converged on 126/126 in about 5 minutes on one core.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

import numerics as n

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
from box_sweep import CASES


@pytest.mark.slow
@pytest.mark.parametrize("case", CASES, ids=[f"lam{c[0]:g}-a{c[1]:g}-b{c[2]:g}-ph{c[3]:g}" for c in CASES])
def test_grid_case_converges(case):
    s = n.solve(n.Params(*case), tol=1e-8)
    assert s.error_estimate <= 0.5e-8
    assert abs(s.load - 4 / 3) < 1e-10 and np.all(s.h > 0)
