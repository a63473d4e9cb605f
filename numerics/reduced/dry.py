"""The dry (lam -> 0) model: ``model="dry"``, for the smooth cylinder.

As lam -> 0 the contact tends to the dry one (:func:`softlube.numerics.reduced.dry_contact`): p = max(0, c -
x^2 - (beta/2) cos(pi x/alpha + phase)), int p = 4/3; smooth: c = 1, p = 1 - x^2. The dry
contact alone gives c and p but no film, so no h* and no friction; for the smooth cylinder
the leading film asymptotics (asymptotics.small_lambda) give them:

    h* = sqrt(2/27) lam^(1/2),     mu = k' lam^(1/2),   k' = 0.926035545297965...

(k' = small_lambda.mu_prefactor(), h* prefactor = small_lambda.hstar_prefactor(); the test
compares these closed forms with the SymPy derivation).

Decision: with a pattern (beta != 0) this model raises ValueError. The film asymptotics
with a pattern (the paper's mu ~ lam^(1/2) beta^(-1/4) law) are not derived, and with a
strong pattern the lam -> 0 limit of the full model is not even the dry contact
(numerics/NOTES.md: alpha = 1, beta = 2 keeps max|p - p_dry| = 0.126 down to lam = 1e-3); for
the patterned dry contact's c and patches call :func:`softlube.numerics.reduced.dry_contact` directly.

Model error (``error_estimate``): the first neglected terms are not derived (the inner
structure at the inlet double root is open), so their size is measured against the full
model on lam in [1e-3, 0.3] (tol 1e-9): 1 - c = (1.049..1.096) h*, so the c estimate is
2 sqrt(2/27) lam^(1/2) (c is measured relative to max(|c|, h*) ~ 1); h* and mu have relative
errors (0.36..0.45) lam^(1/3) and (0.54..0.73) lam^(1/3) (lam^(1/3) is the decay the
asymptotics module reports), so their estimate is lam^(1/3). Range: lam <= 0.3.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..params import Params
from ..solution import Solution
from .dry_contact import dry_contact

__all__ = ["HSTAR_PREFACTOR", "LAM_MAX", "MU_PREFACTOR", "dry_error", "solve_dry"]

# asymptotics.small_lambda.hstar_prefactor() = sqrt(2/27)
HSTAR_PREFACTOR = math.sqrt(2.0 / 27.0)
# asymptotics.small_lambda.mu_prefactor(): (3/4)[G(y1) - G(1)], G(y) = sqrt6 (-40y^2+45y-12)/(30y^5),
# y1 = (1+sqrt2)^(1/3) - (sqrt2-1)^(1/3)
_Y1 = (1.0 + math.sqrt(2.0)) ** (1.0 / 3.0) - (math.sqrt(2.0) - 1.0) ** (1.0 / 3.0)


def _G(y: float) -> float:
    return math.sqrt(6.0) * (-40.0 * y * y + 45.0 * y - 12.0) / (30.0 * y**5)


MU_PREFACTOR = 0.75 * (_G(_Y1) - _G(1.0))
LAM_MAX = 0.3  # the range over which the error constants were measured


def dry_error(params: Params) -> float:
    """Estimated relative error over (c, h*, mu) (module docstring)."""
    lam = params.lam
    return float(max(2.0 * HSTAR_PREFACTOR * math.sqrt(lam), lam ** (1.0 / 3.0)))


def _check(params: Params):
    if params.beta != 0.0:
        raise ValueError(
            f"beta must be 0 for model='dry' (the film asymptotics that give h* and mu are "
            f"derived for the smooth cylinder only), got {params.beta!r}; for the c and patches "
            "of a patterned dry contact use softlube.dry_contact(alpha, beta, phase)"
        )
    if not params.lam <= LAM_MAX:
        raise ValueError(
            f"lam must be <= {LAM_MAX:g} for model='dry' (a lam -> 0 model), got {params.lam!r}"
        )


def solve_dry(params: Params, tol: float = 1e-8) -> Solution:
    """The dry model (module docstring): c and p from the dry contact, h* and mu from the
    leading film asymptotics. ``tol`` refines nothing; ``error_estimate`` is the model's."""
    _check(params)
    t0 = time.perf_counter()
    dc = dry_contact(params.alpha, 0.0, params.phase)
    lam = params.lam
    H = HSTAR_PREFACTOR * math.sqrt(lam)
    mu = MU_PREFACTOR * math.sqrt(lam)
    x = np.asarray(dc.x, dtype=float)
    p = np.asarray(dc.p, dtype=float)
    return Solution(
        params=params,
        model="dry",
        method="closed form",
        x=x,
        p=p,
        h=np.maximum(x * x - dc.c + p, 0.0),
        c=float(dc.c),
        h_star=H,
        mu=mu,
        drag=mu / 0.75,
        drag_shear=float("nan"),
        drag_pressure=float("nan"),
        load=4.0 / 3.0,
        error_estimate=dry_error(params),
        nodes=int(x.size),
        iterations=0,
        wall_s=time.perf_counter() - t0,
    )
