"""The solver converges on the benchmark grid: a representative subset behind --runslow,
the rest of the grid behind --runsweep (a parameter sweep, not a test).

The registry's BOX_GRID (as in benchmarks/box_sweep.py): 7 lam x 3 alpha x 3 beta x 2
phases = 126 cases at tol 1e-8. The whole grid dominated ``--runslow`` (126 of its 139
tests; the lam = 1e-3 cases cost 4.6-18 s of CPU each, 21-81 s of wall at load 6.5), so
``--runslow`` runs only ``SUBSET`` (0.1-9.6 s of CPU per case, 22 s in all): one case
per lam level, the alpha, beta and phase levels assigned by seeded random permutations
(seed 12, numpy's default_rng; each factor's sequence starts with a full permutation of its
levels, so every level of every factor occurs at least once). The seed was fixed before the
cost of its cases was known. ``pytest --runslow --runsweep`` runs all 126 cases, each once.
"""

import numpy as np
import pytest
from flux_check import flux_defect

from softlube import numerics as n
from softlube.numerics.reference_problems import BOX_GRID

SEED = 12


def representative_subset(grid=BOX_GRID, seed=SEED):
    """One case per lam level of ``grid`` covering every alpha, beta and phase level."""
    levels = [sorted({getattr(p, f) for p in grid}) for f in ("lam", "alpha", "beta", "phase")]
    k = len(levels[0])
    if any(len(v) > k for v in levels[1:]):
        raise ValueError("the lam levels must be at least as many as any other factor's")
    rng = np.random.default_rng(seed)

    def sequence(m):  # a full permutation first: every level occurs
        return np.concatenate([rng.permutation(m) for _ in range(-(-k // m))])[:k]

    idx = [np.arange(k)] + [sequence(len(v)) for v in levels[1:]]
    chosen = {tuple(v[i[j]] for v, i in zip(levels, idx, strict=True)) for j in range(k)}
    return tuple(p for p in grid if (p.lam, p.alpha, p.beta, p.phase) in chosen)


SUBSET = representative_subset()
REST = tuple(p for p in BOX_GRID if p not in SUBSET)


def _id(p):
    return f"lam{p.lam:g}-a{p.alpha:g}-b{p.beta:g}-ph{p.phase:g}"


def _check(params):
    # solve() raises unless its estimate is <= tol/2, the load is imposed and h > 0 kept:
    # what is measured is the discrete solution between the nodes, where nothing imposes
    # the flux law (measured 9e-9 .. 3.3e-6 on the 7-point subset at tol 1e-8)
    s = n.solve(params, tol=1e-8)
    assert flux_defect(s) < 1e-4


def test_subset_covers_every_level():
    assert len(SUBSET) == 7 and len(SUBSET) + len(REST) == len(BOX_GRID)
    for f in ("lam", "alpha", "beta", "phase"):
        assert {getattr(p, f) for p in SUBSET} == {getattr(p, f) for p in BOX_GRID}, f


@pytest.mark.slow
@pytest.mark.parametrize("params", SUBSET, ids=[_id(p) for p in SUBSET])
def test_grid_case_converges(params):
    _check(params)


@pytest.mark.sweep
@pytest.mark.parametrize("params", REST, ids=[_id(p) for p in REST])
def test_rest_of_grid_converges(params):
    _check(params)
