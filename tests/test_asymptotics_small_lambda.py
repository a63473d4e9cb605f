"""Small-lam smooth leading order: h* prefactor and mu prefactor by independent quadrature."""

import mpmath as mp
import numpy as np
from scipy.optimize import minimize_scalar

from softlube.asymptotics import small_lambda
from softlube.verification.slopes import fit_slope


def test_hstar_prefactor_is_the_inlet_double_root():
    # largest eta* with a root of eta* = eta + 2 x eta^3 for every x in [-1, 0]: min_x max_eta
    def max_over_eta(x):
        r = minimize_scalar(
            lambda e: -(e + 2 * x * e**3), bounds=(0, 5), method="bounded", options={"xatol": 1e-12}
        )
        return -r.fun

    worst = min(max_over_eta(x) for x in np.linspace(-1, -0.05, 40))
    assert abs(worst - float(small_lambda.hstar_prefactor())) < 1e-9
    assert abs(float(small_lambda.hstar_prefactor()) - np.sqrt(2 / 27)) < 1e-15


ES = mp.sqrt(mp.mpf(2) / 27)


def _eta(x):
    """Lower positive root of 2 x eta^3 + eta - eta* = 0 (the branch through eta* at x = 0),
    by bisection."""
    if x == 0:
        return ES
    lo, hi = mp.mpf(0), (1 / mp.sqrt(6) if x < 0 else ES)  # f(lo) < 0 <= f(hi)
    for _ in range(100):
        mid = (lo + hi) / 2
        if 2 * x * mid**3 + mid - ES < 0:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def test_mu_prefactor_by_quadrature_in_x():
    eta = _eta
    with mp.workdps(20):
        k = mp.quad(lambda x: mp.mpf(3) / 4 * (1 / (6 * eta(x)) - x * eta(x)), [-1, -0.5, 0, 1])
    assert abs(k - float(small_lambda.mu_prefactor())) < 1e-10, k


def test_gap_prefactor_by_quadrature_in_x_and_closed_form():
    # K_g = (1/2) int_{-1}^{1} eta dx by quadrature in x (bisection roots), against the SymPy
    # integral in y; and the hand form (3/(2 sqrt6)) (1/y1 - 1)^2
    with mp.workdps(20):
        k = mp.quad(_eta, [-1, -0.5, 0, 1]) / 2
    K = float(small_lambda.gap_prefactor())
    assert abs(k - K) < 1e-10, k
    y1 = np.cbrt(1 + np.sqrt(2)) - np.cbrt(np.sqrt(2) - 1)
    assert abs(y1**3 + 3 * y1 - 2) < 1e-15  # the x = +1 end
    assert abs(K - 3 * (1 / y1 - 1) ** 2 / (2 * np.sqrt(6))) < 1e-15


def _fd_solve(lam, x, p, c, hs, iters=60):
    """Fixed-load smooth problem by finite differences + Newton (bordered unknowns c, h*).

    Midpoint rule for p' = lam (h - h*)/h^3, h = p + x^2 - c; p = 0 at both ends; trapezoid load.
    """
    import scipy.sparse as sps
    import scipy.sparse.linalg as spl

    N = x.size
    dx = np.diff(x)
    M = N - 1
    i = np.arange(M)
    wts = np.zeros(N)
    wts[:-1] += 0.5 * dx
    wts[1:] += 0.5 * dx
    for _ in range(iters):
        hm = 0.5 * ((p + x**2 - c)[1:] + (p + x**2 - c)[:-1])
        g = lam * (hm - hs) / hm**3
        dg = lam * (1 / hm**3 - 3 * (hm - hs) / hm**4)
        F = np.concatenate([(p[1:] - p[:-1]) / dx - g, [p[0], p[-1], wts @ p - 4 / 3]])
        rows = np.concatenate([i, i, i, i, [M, M + 1], np.full(N, M + 2)])
        cols = np.concatenate(
            [i, i + 1, np.full(M, N), np.full(M, N + 1), [0, N - 1], np.arange(N)]
        )
        vals = np.concatenate(
            [-1 / dx - 0.5 * dg, 1 / dx - 0.5 * dg, dg, lam / hm**3, [1.0, 1.0], wts]
        )
        J = sps.csc_matrix((vals, (rows, cols)), shape=(N + 2, N + 2))
        d = spl.spsolve(J, -F)
        t = 1.0
        while np.min(p + t * d[:N] + x**2 - c - t * d[N]) <= 0:
            t *= 0.5
        p, c, hs = p + t * d[:N], c + t * d[N], hs + t * d[N + 1]
        if np.max(np.abs(d)) * t < 1e-12:
            break
    return p, c, hs


def test_leading_order_against_finite_difference_solve():
    """Independent check: full smooth fixed-load solves down to lam = 3e-5, extrapolated."""
    x = np.linspace(-2.5, 2.5, 20001)
    lam = 0.125
    p, c, hs = np.maximum(0, 1 - x**2), 0.87, 0.33 * np.sqrt(0.125)
    out = []
    while lam > 2e-5:
        p, c, hs = _fd_solve(lam, x, p, c, hs)
        h = p + x**2 - c
        mu = 0.75 * np.trapezoid(lam / (6 * h) + 0.5 * h * np.gradient(p, x), x)
        out.append((lam, hs / np.sqrt(lam), mu / np.sqrt(lam), (1 - c) / np.sqrt(lam)))
        lam /= 2
    out = np.array(out)[-6:]
    # fit A + B lam^(1/3) + C lam^(2/3): the corrections observed decay roughly like lam^(1/3)
    A = np.vstack([np.ones(6), out[:, 0] ** (1 / 3), out[:, 0] ** (2 / 3)]).T
    kh = np.linalg.lstsq(A, out[:, 1], rcond=None)[0][0]
    km = np.linalg.lstsq(A, out[:, 2], rcond=None)[0][0]
    kg = np.linalg.lstsq(A, out[:, 3], rcond=None)[0][0]
    assert abs(kh - float(small_lambda.hstar_prefactor())) < 1e-3, kh
    assert abs(km / float(small_lambda.mu_prefactor()) - 1) < 0.01, km
    # 1 - c: measured 0.28094 against 0.281208 (0.095%; raw (1 - c)/lam^(1/2) falls from 0.2956
    # to 0.2853 over lam = 1e-3 .. 3e-5), the same extrapolation gives h* to 0.04%: 3x
    assert abs(kg / float(small_lambda.gap_prefactor()) - 1) < 0.003, kg
    slope = fit_slope(out[:, 0], out[:, 1] * np.sqrt(out[:, 0])).slope
    assert abs(slope - 0.5) < 0.02, slope
