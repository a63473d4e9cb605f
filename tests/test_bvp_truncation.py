"""solve_bvp's error estimate covers the far-field truncation (numerics/crosscheck/bvp.py).

At lam = 20, alpha = 1, beta = 1 the default domain (x_hat = 30, the domain of bvp's
tol-1e-4 Newton guess) has a truncation error of 5.0e-10 in mu (against x_hat = 90,
numerics/solvers/truncation.py), five times tol = 1e-10. Measured: bvp's truncation part is 5.3e-10
there, so it widens the domain to 2X (then 5.9e-12) and ends 1.6e-11 from Newton at tol
1e-10. The reference is Newton on the doubled domain (x_hat = 60): a different method on a
domain whose own truncation is far below tol, so without the truncation part bvp would
miss it by ~5e-10 = 25x the summed estimates.
"""

import dataclasses

import pytest

from softlube import numerics as n
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS

BAND = 3.0  # the estimates are estimates, not bounds (as tests/test_properties.py)


@pytest.mark.slow
def test_bvp_estimate_covers_truncation_on_a_long_pattern():
    P = n.Params(20.0, 1.0, 1.0)
    ref = n.solve(P, tol=1e-10, settings=dataclasses.replace(DEFAULT_SETTINGS, x_hat=60.0))
    b = n.solve(P, tol=1e-10, method="bvp")
    x0 = DEFAULT_SETTINGS.x_hat * max(1.0, abs(ref.c) + abs(P.beta) / 2) ** 0.5
    assert b.x[-1] > 1.9 * x0  # the domain was widened (2X)
    err = relative_errors(ref, b).max()
    assert err <= BAND * (b.error_estimate + ref.error_estimate), (err, b.error_estimate)
