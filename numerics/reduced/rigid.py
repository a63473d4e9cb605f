"""The rigid (small-deformation, lam -> infinity) model: ``model="rigid"``.

At large lam the cylinder floats (c < 0) and the coating barely deforms. In the fixed-gap
variables C = |c|, h = C H, x = C^(1/2) X, p = lam/(6 C^(3/2)) P, Lambda = lam/(6 C^(5/2)),
the drag and lift coefficients of the smooth cylinder are even series in Lambda,

    D(Lambda) = D0 + D2 Lambda^2 + D4 Lambda^4 + ...,   L(Lambda) = L0 + L2 Lambda^2 + ...,
    H*(Lambda) = 4/3 + S2 Lambda^2 + S4 Lambda^4 + ...,

and the fixed-load conditions are exactly (asymptotics.large_lambda)

    lam^2 L(Lambda) / (48 C^(7/2)) = 1,    mu = lam D(Lambda) / (8 C^(1/2)),   h* = C H*.

This model keeps the O(Lambda^2) terms and solves the load equation by expansion in
t = Lambda0^2 (Lambda0 at the Lambda -> 0 gap C0), keeping O(t): C = C0 (1 + C1 t), etc.
``error_estimate`` is the size of the first neglected terms, the O(t^2) ones, whose
coefficients follow exactly from the Lambda^4 coefficients D4, L4, S4 and the Lambda^2 ones
(C2, M2, H2 below). Range: lam >= LAM_MIN = 13.7 (where |C1| t <= 1/2); below, ValueError.

A pattern (beta != 0) is not in the model; its neglected leading effect, with the two-scale
(ahat = alpha/C^(1/2) -> 0) eps^2 coefficients (eps = beta/(2C)), is (2/7)(L2e/L0) eps^2 =
(8/7) eps^2 on C, (D2e/D0 - L2e/(7 L0)) eps^2 = (13/112) eps^2 on mu and
(-5/4 + 8/7) eps^2 on h*; it is added to the estimate as (8/7) eps^2 for ahat <= 1/4. For
longer waves the pattern acts more and more as a slow shift of the gap with O(eps) effects
(the odd coefficients D1, L1 of asymptotics.finite_ahat are not small there) and the
estimate adds 2|eps|. The sum is doubled (SAFETY, measured below).

Exact constants (closed forms here; numerics does not import asymptotics; the test
tests/test_reduced_models.py::test_rigid_constants_match_asymptotics compares them):
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..params import Params
from ..solution import Solution

__all__ = ["rigid_constants", "rigid_error", "rigid_gap", "rigid_pressure", "solve_rigid"]

PI = math.pi
# asymptotics.small_deformation.drag_coefficients() -> (2 pi, 0, -441 pi/640)
D0, D2 = 2.0 * PI, -441.0 * PI / 640.0
# asymptotics.small_deformation.lift_coefficients() -> (3 pi/8, 0, -2283 pi/2048)
L0, L2 = 3.0 * PI / 8.0, -2283.0 * PI / 2048.0
# asymptotics.small_deformation.flux_height(0), flux_height(2) -> 4/3, 319/320
S0, S2 = 4.0 / 3.0, 319.0 / 320.0
# the first neglected terms: smooth_hierarchy(5).D[4], .Lint[5], .S[4]
D4 = 12631312413.0 * PI / 4415488000.0
L4 = 25095846243.0 * PI / 4037017600.0
S4 = -2002319593.0 / 551936000.0
# asymptotics.two_scale.coefficient("L", 2) / L0 = (3 pi/2)/(3 pi/8) = 4: the eps^2 effect
# (2/7)*4 = 8/7 on C (the largest of C, h*, mu)
PATTERN_C_EPS2 = 8.0 / 7.0


def rigid_gap(lam: float) -> float:
    """C0 = |c| = (L0 lam^2/48)^(2/7) = (pi lam^2/128)^(2/7): the gap of the rigid cylinder
    at leading order (the fixed-load law with L = L0); its flux height is S0 C0 = 4 C0/3.
    The solvers start their paths here at large lam."""
    if lam < 1e150:
        return (PI * lam * lam / 128.0) ** (2.0 / 7.0)
    # lam^2 would overflow: the same power of lam alone (finite for every double lam)
    return (PI / 128.0) ** (2.0 / 7.0) * lam ** (4.0 / 7.0)


def rigid_pressure(x, lam: float, C: float):
    """p = (lam C^(-3/2)/6) P0(x/C^(1/2)), P0 = -2X/(1+X^2)^2: the leading-order pressure of
    the rigid cylinder at gap C (the coating moving toward +x, the inlet at x < 0)."""
    X = x / math.sqrt(C)
    return (lam * C**-1.5 / 6.0) * (-2.0 * X / (1.0 + X**2) ** 2)


def rigid_constants() -> dict:
    """The exact constants above, by name (for the comparison with asymptotics)."""
    return {
        "D0": D0,
        "D2": D2,
        "D4": D4,
        "L0": L0,
        "L2": L2,
        "L4": L4,
        "S0": S0,
        "S2": S2,
        "S4": S4,
        "pattern_c_eps2": PATTERN_C_EPS2,
    }


# Expanded fixed-load solution in t = Lambda0^2, Lambda0 = lam/(6 C0^(5/2)),
# C0 = (L0 lam^2/48)^(2/7):  C/C0 = 1 + C1 t + C2 t^2,  mu/mu0 = 1 + M1 t + M2 t^2,
# h*/(S0 C0) = 1 + H1 t + H2 t^2 (mu0 = lam D0/(8 C0^(1/2))). The model keeps the t terms;
# the t^2 terms (from the Lambda^4 coefficients and the square of the Lambda^2 ones) are the
# first neglected ones. C1, M1 are asymptotics.large_lambda.laws() "First Lambda^2
# correction"; the t^2 coefficients are derived the same way in the test.
C1 = 2.0 * L2 / (7.0 * L0)
C2 = (14.0 * L0 * L4 - 25.0 * L2**2) / (49.0 * L0**2)
M1 = (7.0 * D2 * L0 - D0 * L2) / (7.0 * D0 * L0)
M2 = -(D0 * L0 * L4 - 2.0 * D0 * L2**2 + 11.0 * D2 * L0 * L2 - 7.0 * D4 * L0**2) / (
    7.0 * D0 * L0**2
)
H1 = (7.0 * L0 * S2 + 2.0 * L2 * S0) / (7.0 * L0 * S0)
H2 = (49.0 * L0**2 * S4 - 56.0 * L0 * L2 * S2 + 14.0 * L0 * L4 * S0 - 25.0 * L2**2 * S0) / (
    49.0 * L0**2 * S0
)
# two-scale eps^2 effect on C is the largest; used for ahat = alpha/C^(1/2) <= AHAT_SHORT
AHAT_SHORT = 0.25
# error / (first neglected term) measured against the full model (tol 1e-10): 0.88-1.00
# smooth (lam = 30..1e4), up to 1.08 with a pattern (lam = 1e3, alpha = 1, beta = 0.5,
# ahat = 0.23), 0.04-0.77 elsewhere on alpha in {0.02, 0.1, 0.6, 1, 3}, beta in {0.5, 2, 4,
# 10}: the estimate is twice the first neglected term
SAFETY = 2.0


T_MAX = 0.5 / abs(C1)  # below this the O(t) correction changes C by less than half
# t = Lambda0^2 = (1/36) (48/L0)^(10/7) lam^(-6/7): the model's range is lam >= LAM_MIN
LAM_MIN = ((48.0 / L0) ** (10.0 / 7.0) / (36.0 * T_MAX)) ** (7.0 / 6.0)


def _expansion(lam: float):
    if not lam >= LAM_MIN:
        raise ValueError(
            f"lam must be >= {LAM_MIN:.4g} for model='rigid' (the small-deformation "
            f"expansion in Lambda0^2 breaks down below), got {lam!r}"
        )
    C0 = rigid_gap(lam)
    # t = (lam/(6 C0^(5/2)))^2 = (1/36)(48/L0)^(10/7) lam^(-6/7), written as a power of lam
    # alone: C0^(5/2) overflows from lam ~ 1e123 (lam = 1e300: C0 = 9.3e170)
    t = (48.0 / L0) ** (10.0 / 7.0) / 36.0 * lam ** (-6.0 / 7.0)
    return C0, t


def rigid_error(params: Params) -> float:
    """The first neglected terms (module docstring), as a relative error over (c, h*, mu)
    (c relative to max(|c|, h*) = h*, as everywhere in softlube)."""
    C0, t = _expansion(params.lam)
    C = C0 * (1.0 + C1 * t)
    H = S0 * C0 * (1.0 + H1 * t)
    err = max(abs(C2) * t * t * C0 / H, abs(M2) * t * t, abs(H2) * t * t)
    if params.beta != 0.0:
        eps = 0.5 * params.beta / C
        ahat = params.alpha / math.sqrt(C)
        err += PATTERN_C_EPS2 * eps * eps if ahat <= AHAT_SHORT else 2.0 * abs(eps)
    return SAFETY * float(err)


def solve_rigid(params: Params, tol: float = 1e-8) -> Solution:
    """The rigid model (module docstring). ``tol`` is not used to refine anything (the model
    has no discretisation); ``error_estimate`` is the model's own error, whatever tol is.

    The profile returned is the leading-order P0 = -2X/(1+X^2)^2 on |X| <= 30 (x = C^(1/2) X),
    h = C (1 + X^2) + Lambda-scaled p; the forces are from the series, not from the profile."""
    t0 = time.perf_counter()
    lam = params.lam
    C0, t = _expansion(lam)
    C = C0 * (1.0 + C1 * t)
    mu = lam * D0 / (8.0 * math.sqrt(C0)) * (1.0 + M1 * t)
    H = S0 * C0 * (1.0 + H1 * t)
    X = np.linspace(-30.0, 30.0, 601)
    x = math.sqrt(C) * X
    p = rigid_pressure(x, lam, C)
    h = C * (1.0 + X * X) + p
    load = 4.0 / 3.0  # imposed (the expansion satisfies it to O(t^2))
    return Solution(
        params=params,
        model="rigid",
        method="series",
        x=x,
        p=p,
        h=h,
        c=-C,
        h_star=H,
        mu=mu,
        drag=mu / 0.75,
        drag_shear=float("nan"),
        drag_pressure=float("nan"),
        load=float(load),
        error_estimate=rigid_error(params),
        nodes=int(x.size),
        iterations=0,
        wall_s=time.perf_counter() - t0,
    )
