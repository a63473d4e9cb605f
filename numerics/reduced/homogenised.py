"""The homogenised (two-scale, alpha -> 0) model: ``model="homogenised"``.

When the pattern is short against the contact, average the Reynolds equation over one
period 2 alpha at fixed mean gap b(x) = pbar + x^2 - c (the pressure fluctuation is
O(alpha), its effect on the mean O(alpha^2)): with a = beta/2, s = sqrt(b^2 - a^2),

    pbar' = lam ( <h^-2> - h* <h^-3> ),    <h^-1> = 1/s,  <h^-2> = b/s^3,
    <h^-3> = (2 b^2 + a^2)/(2 s^5),  <h^-4> = (2 b^3 + 3 a^2 b)/(2 s^7)

(<(b + a cos)^-n> = P_{n-1}(b/s)/s^n; asymptotics.averages derives them), pbar(+-inf) = 0,
int pbar dx = 4/3, and the wall-form friction mu = (3/4) lam int [2/3 <h^-1> - h*/2 <h^-2>] dx.
The equation is smooth (no pattern left), so a few hundred nodes resolve it: it is solved
by the same Hermite-Simpson / bordered-tridiagonal Newton as the full model (this module
holds its own residual; the linear algebra is :func:`softlube.numerics.discretisation.hermite_simpson.solve_linear`),
started from the smooth full solution at the same lam and continued in a = 0 -> beta/2.
Valid only while the mean gap stays above the pattern amplitude (b > |a|: no crest touches);
otherwise :class:`ConvergenceError`.

Model error (``error_estimate``). The two-scale expansion p = pbar + k^-1 p1(x, theta) + ...
(k = pi/alpha) has p1 = int (F - <F>) dtheta, odd in theta against the even F_h, so its mean
effect vanishes and the first neglected term is O(k^-2): the squares of the fluctuation
pressure and of the slow-variation scale of the gap, each against the thinnest film of the
period, the crest clearance m = b - |a| (where the averages' h^-n weights sit when the
crests nearly touch, b -> |a|):

    E = max_x [ (2 |F_1|/(k m))^2 + (|b'|/(k m))^2 ]   (times SAFETY = 2, measured),
    F_1 = <F cos theta> = lam ( -a/s^3 + (3/2) h* a b / s^5 ),

added to the Richardson estimate of the discretisation (every-other-node mesh). The bound is
checked against the full model in tests/test_reduced_models.py.
"""

from __future__ import annotations

import time

import numpy as np

from ..discretisation.bordered import Jacobian, solve_linear
from ..errors import ConvergenceError
from ..models.far_field import friction_tail, pressure_coefficients, series_tail, shear_tail
from ..params import Params
from ..solution import Solution

__all__ = ["homogenised_error", "solve_homogenised"]

LOAD = 4.0 / 3.0
# measured error / E (E without SAFETY) against the full model at tol 1e-10: 0.02-1.01 over 28
# scenes, (lam, alpha, beta) = (100, .1, 1), (1000, .6, 4), (1000, .1, 4), (5, .1, 1),
# (5, .05, 1), (20, .05, 2), (1e4, .02, 10), (2, .1, .5), (1, .3, .3), lam {3, 5, 20} x alpha
# {.02, .05} x beta {4, 10}, (8, .03, 10), (100, .05, 10), (1000, .05, 10), (3, .05, 6),
# (2, .02, 2), (50, .02, 10), (10, .05, 8); largest at beta = 10, lam = 100-1000 (1.01,
# 0.97). With the clearance s = sqrt(b^2 - a^2) in place of m the ratio reached 6.6 at
# beta = 10 (the estimate was up to 2x below the error after its factor 3). The estimate is
# 2 E (benchmarks/auto_homogenised.py measures error/estimate on a further 24 scenes).
SAFETY = 2.0


def _averages(b, a):
    D = b * b - a * a
    s = np.sqrt(D)
    A1 = 1.0 / s
    A2 = b / (s * D)
    A3 = (2 * b * b + a * a) / (2 * s * D * D)
    A4 = (2 * b**3 + 3 * a * a * b) / (2 * s * D**3)
    return s, A1, A2, A3, A4


def _flux(b, H, lam, a):
    _, _, A2, A3, A4 = _averages(b, a)
    return lam * (A2 - H * A3), lam * (3 * H * A4 - 2 * A3), -lam * A3


def _tail(x, c, H, params):
    a, da_dc, da_dh = pressure_coefficients(c, H, params)
    u = 1.0 / x
    return (
        sum(v * u**n for n, v in a.items()),
        sum(v * u**n for n, v in da_dc.items()),
        sum(v * u**n for n, v in da_dh.items()),
    )


def _load_tail(xl, xr, c, H, params):
    a, da_dc, da_dh = pressure_coefficients(c, H, params)
    return series_tail(a, xl, xr), series_tail(da_dc, xl, xr), series_tail(da_dh, xl, xr)


def _residual(x, z, params: Params, a: float, jacobian=True):
    """Hermite-Simpson residual of the homogenised problem, z = [p0, H0, ..., pn, Hn, c]."""
    lam = params.lam
    p, H = z[0:-1:2], z[1:-1:2]
    c = z[-1]
    n = p.size - 1
    d = np.diff(x)
    g = x * x
    xm = 0.5 * (x[:-1] + x[1:])
    Hl = H[:-1]
    bL, bR = p[:-1] + g[:-1] - c, p[1:] + g[1:] - c
    if min(bL.min(), bR.min()) <= abs(a):
        return None, None
    FL, FhL, FHL = _flux(bL, Hl, lam, a)
    FR, FhR, FHR = _flux(bR, Hl, lam, a)
    pm = 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 8.0
    bm = pm + xm * xm - c
    if bm.min() <= abs(a):
        return None, None
    Fm, Fhm, FHm = _flux(bm, Hl, lam, a)
    r = np.empty(z.size)
    T0, T0c, T0h = _tail(x[0], c, H[0], params)
    Tn, Tnc, Tnh = _tail(x[-1], c, H[-1], params)
    W, Wc, Wh = _load_tail(x[0], x[-1], c, H[-1], params)
    r[0] = p[0] - T0
    r[1 : 2 * n + 1 : 2] = p[1:] - p[:-1] - d * (FL + 4.0 * Fm + FR) / 6.0
    r[2 : 2 * n + 2 : 2] = H[1:] - H[:-1]
    r[2 * n + 1] = p[-1] - Tn
    Q = d * 0.5 * (p[:-1] + p[1:]) + d * d * (FL - FR) / 12.0
    r[-1] = Q.sum() + W - LOAD
    if not jacobian:
        return r, None
    pm_pi, pm_pj = 0.5 + d * FhL / 8.0, 0.5 - d * FhR / 8.0
    pm_c, pm_H = d * (FhR - FhL) / 8.0, d * (FHL - FHR) / 8.0
    Fm_pi, Fm_pj = Fhm * pm_pi, Fhm * pm_pj
    Fm_c, Fm_H = Fhm * (pm_c - 1.0), Fhm * pm_H + FHm
    E_pi = -1.0 - d * (FhL + 4.0 * Fm_pi) / 6.0
    E_pj = 1.0 - d * (4.0 * Fm_pj + FhR) / 6.0
    E_c = -d * (-FhL + 4.0 * Fm_c - FhR) / 6.0
    E_H = -d * (FHL + 4.0 * Fm_H + FHR) / 6.0
    d2 = d * d / 12.0
    N = 2 * (n + 1)
    dd = np.zeros(N)
    dd[0] = 1.0
    dd[1 : 2 * n + 1 : 2] = E_H
    dd[N - 1] = -Tnh
    dl = np.empty(N - 1)
    dl[0 : 2 * n : 2] = E_pi
    dl[1 : 2 * n : 2] = -1.0
    dl[N - 2] = 1.0
    du = np.empty(N - 1)
    du[0] = -T0h
    du[1 : 2 * n : 2] = E_pj
    du[2 : 2 * n + 1 : 2] = 1.0
    bcol = np.zeros(N)
    bcol[0] = -T0c
    bcol[1 : 2 * n + 1 : 2] = E_c
    bcol[N - 1] = -Tnc
    lrow = np.zeros(N)
    lrow[0:-2:2] += 0.5 * d + d2 * FhL
    lrow[2::2] += 0.5 * d - d2 * FhR
    lrow[1:-2:2] += d2 * (FHL - FHR)
    lrow[N - 1] += Wh
    return r, Jacobian(dl=dl, dd=dd, du=du, b=bcol, l=lrow, d=float((d2 * (FhR - FhL)).sum() + Wc))


def _newton(x, z0, params, a, max_iter=30, step_tol=1e-12):
    z = z0.copy()
    r, J = _residual(x, z, params, a)
    if r is None:
        raise ConvergenceError(
            "homogenised start has b <= |beta|/2",
            params=params.to_dict(),
            stage="homogenised newton",
        )
    for it in range(1, max_iter + 1):
        try:
            dz = solve_linear(J, -r)
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(
                f"singular homogenised Jacobian ({exc})",
                params=params.to_dict(),
                stage="homogenised newton",
            ) from None
        rn = np.abs(r).max()
        t = 1.0
        while t > 1e-4:
            zt = z + t * dz
            rt, _ = _residual(x, zt, params, a, jacobian=False)
            if rt is not None and np.abs(rt).max() <= (1 - 0.1 * t) * rn + 1e-14:
                break
            t *= 0.5
        else:
            raise ConvergenceError(
                "homogenised Newton line search failed (the mean gap meets the pattern amplitude?)",
                residual=rn,
                iterations=it,
                params=params.to_dict(),
                stage="homogenised newton",
            )
        z = zt
        r, J = _residual(x, z, params, a)
        step = t * max(
            np.abs(dz[0:-1:2]).max() / max(np.abs(z[0:-1:2]).max(), 1e-300),
            abs(dz[-1]) / max(1.0, abs(z[-1])),
            abs(dz[1]) / abs(z[1]),
        )
        if step < step_tol:
            return z, it
    raise ConvergenceError(
        f"homogenised Newton did not converge in {max_iter} iterations",
        residual=float(np.abs(r).max()),
        iterations=max_iter,
        params=params.to_dict(),
        stage="homogenised newton",
    )


def _scalars(x, z, params, a):
    lam = params.lam
    p, H = z[0:-1:2], z[1, None][0]
    c = z[-1]
    b = p + x * x - c
    F = _flux(b, H, lam, a)[0]
    d = np.diff(x)
    pm = 0.5 * (p[:-1] + p[1:]) + d * (F[:-1] - F[1:]) / 8.0
    bm = pm + (0.5 * (x[:-1] + x[1:])) ** 2 - c

    def wall(bb):
        _, A1, A2, _, _ = _averages(bb, a)
        return lam * (2.0 / 3.0 * A1 - 0.5 * H * A2)

    def shear(bb):
        _, A1, A2, _, _ = _averages(bb, a)
        return lam * (-1.0 / 3.0 * A1 + 0.5 * H * A2)

    drag = (d * (wall(b[:-1]) + 4 * wall(bm) + wall(b[1:])) / 6.0).sum()
    drag += friction_tail(x[0], x[-1], c, H, params)
    sh = (d * (shear(b[:-1]) + 4 * shear(bm) + shear(b[1:])) / 6.0).sum()
    sh += shear_tail(x[0], x[-1], c, H, params)
    Q = d * 0.5 * (p[:-1] + p[1:]) + d * d * (F[:-1] - F[1:]) / 12.0
    load = Q.sum() + _load_tail(x[0], x[-1], c, H, params)[0]
    return np.array([c, H, 0.75 * drag]), (drag, sh), load, b, F


def homogenised_error(x, z, params: Params) -> float:
    """The model's error estimate E (module docstring) for the solution z on nodes x."""
    a = 0.5 * abs(params.beta)
    if a == 0.0:
        return 0.0
    p, H, c = z[0:-1:2], z[1], z[-1]
    b = p + x * x - c
    s = np.sqrt(b * b - a * a)
    F = _flux(b, H, params.lam, a)[0]
    bp = F + 2.0 * x
    F1 = params.lam * (-a / s**3 + 1.5 * H * a * b / s**5)
    km = params.k * (b - a)  # k times the crest clearance m
    return SAFETY * float(np.max((2.0 * np.abs(F1) / km) ** 2 + (np.abs(bp) / km) ** 2))


def _rel(q, qc):
    c, H, mu = q
    scale = np.array([max(abs(c), abs(H)), abs(H), abs(mu)])
    return float((np.abs(q - qc) / scale).max())


def solve_homogenised(params: Params, tol: float = 1e-8) -> Solution:
    """Solve the homogenised model (module docstring). ``error_estimate`` = model error E +
    discretisation (Richardson, |Q_n - Q_n/2|/15)."""
    from ..solvers.strategy import solve_newton

    t0 = time.perf_counter()
    a_target = 0.5 * abs(params.beta)
    smooth = solve_newton(Params(params.lam, params.alpha, 0.0), tol=max(min(tol, 1e-6), 1e-10))
    x = smooth.x
    z = np.empty(2 * x.size + 1)
    z[0:-1:2], z[1:-1:2], z[-1] = smooth.p, smooth.h_star, smooth.c
    iters = smooth.iterations
    a, da = 0.0, a_target
    while a < a_target:
        a_new = min(a_target, a + da)
        try:
            z_new, it = _newton(x, z, params, a_new, step_tol=1e-6 if a_new < a_target else 1e-12)
        except ConvergenceError:
            da *= 0.5
            if da < 1e-4 * max(a_target, 1e-300):
                raise ConvergenceError(
                    f"homogenised model: continuation in beta/2 stalled at {a:.4g} of "
                    f"{a_target:.4g} (the mean gap reaches the pattern amplitude: crests touch, "
                    "the two-scale averages do not exist)",
                    iterations=iters,
                    params=params.to_dict(),
                    stage="homogenised continuation",
                ) from None
            continue
        z, a, iters = z_new, a_new, iters + it
        da *= 1.5
    if a_target == 0.0:
        z, it = _newton(x, z, params, 0.0)
        iters += it
    q, drag, load, b, _ = _scalars(x, z, params, a_target)
    zc = np.concatenate([z[0:-1:2][::2, None], z[1:-1:2][::2, None]], axis=1).ravel()
    zc = np.append(zc, z[-1])
    zc, it = _newton(x[::2], zc, params, a_target)
    iters += it
    qc = _scalars(x[::2], zc, params, a_target)[0]
    disc = _rel(q, qc) / 15.0
    model_err = homogenised_error(x, z, params)
    c, H = float(q[0]), float(q[1])
    drag, shear = drag
    # p is the mean pressure pbar, h the mean gap b; the shear part is the averaged shear on
    # the cylinder, the pressure part the rest of the drag (momentum balance); no cumulative
    # arrays (the fluctuations are not resolved)
    return Solution(
        params=params,
        model="homogenised",
        method="newton",
        x=x.copy(),
        p=z[0:-1:2].copy(),
        h=b,
        c=c,
        h_star=H,
        mu=float(q[2]),
        drag=float(drag),
        drag_shear=float(shear),
        drag_pressure=float(drag - shear),
        load=float(load),
        error_estimate=float(model_err + disc),
        nodes=int(x.size),
        iterations=int(iters),
        wall_s=time.perf_counter() - t0,
    )
