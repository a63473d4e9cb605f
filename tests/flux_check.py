"""Test helper: defect of the constant-flux law h^3 p' - lam h = -lam h* between nodes."""

import numpy as np

from softlube.numerics.models.geometry import surface


def flux_defect(sol, t=0.25):
    """max |h^3 p' - lam (h - h*)| / max lam (|h| + h*) at x_i + t d_i, where p and p' are
    the cubic Hermite interpolant of the discrete solution (collocation points excluded)."""
    lam, x, p, h, H = sol.params.lam, sol.x, sol.p, sol.h, sol.h_star
    F = lam * (h - H) / h**3
    d = np.diff(x)
    h00, h10, h01, h11 = (
        2 * t**3 - 3 * t**2 + 1,
        t**3 - 2 * t**2 + t,
        -2 * t**3 + 3 * t**2,
        t**3 - t**2,
    )
    d00, d10, d01, d11 = 6 * t**2 - 6 * t, 3 * t**2 - 4 * t + 1, -6 * t**2 + 6 * t, 3 * t**2 - 2 * t
    pq = h00 * p[:-1] + h10 * d * F[:-1] + h01 * p[1:] + h11 * d * F[1:]
    dpq = (d00 * p[:-1] + d01 * p[1:]) / d + d10 * F[:-1] + d11 * F[1:]
    hq = pq + surface(x[:-1] + t * d, sol.params) - sol.c
    return np.abs(hq**3 * dpq - lam * (hq - H)).max() / (lam * (np.abs(hq) + H)).max()
