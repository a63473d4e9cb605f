"""Measured order of each method's discretisation (newton, bvp, shooting), never the nominal one.

All three solve the same truncated problem (p = T at x = +-X, far-field load tails) on
X = 30; the fixed-discretisation entry points of ``numerics.fixed_mesh`` keep the
discretisation the caller's (``softlube.solve`` adapts its mesh and domain, so the order
cannot be read off it). The reference is the Newton (Hermite-Simpson) solution on the
sinh-graded mesh x = X sinh(4 s)/sinh(4), s uniform, with 25600 intervals; its own error
is measured against 12800 intervals and recorded.

- newton: sinh-graded meshes with N = 200 .. 1600 intervals; error of c, h*, mu ~ N^-4.
- bvp: solve_bvp with refinement disabled (``bvp_solver.solve_bvp_on_mesh``: max_nodes = the
  mesh size; the hook checks that the mesh is unchanged and computes the collocation
  residual itself) on the N0 = 200 sinh mesh with every interval split into m = 1, 2, 4, 8
  equal parts (the reference spline's knots stay nodes); error ~ N^-4. solve_bvp's
  3-stage Lobatto IIIA collocation is the Hermite-Simpson scheme (same interval equation,
  same load quadrature), so on one mesh its discrete solution is Newton's: the difference is
  measured and recorded.
- shooting: the nested RK45 shooting at fixed rtol (``shooting.shoot_at_rtol``), rtol =
  1e-7 .. 1e-12 (the method never integrates above 1e-7). Dormand-Prince controls the
  error per step of the 4th-order estimate to ~rtol and propagates the 5th-order solution,
  so h ~ rtol^(1/5), the local error ~ h^6 and the global error ~ N h^6 ~ rtol
  (tolerance proportionality: slope 1 in rtol), i.e. error ~ N^-5 in the step count N.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ...numerics import Params
from ...numerics.crosscheck.bvp import solve_bvp_on_mesh
from ...numerics.crosscheck.fixed_mesh import newton_on_mesh
from ...numerics.crosscheck.shooting import shoot_at_rtol
from ..records import CheckRecord
from ..registry import check
from ..slopes import fit_slope, local_slopes, rate_tolerance
from ..solves import solution

ORDER_SCENES = ((2.0, 0.1, 0.0), (20.0, 1.0, 1.0))
ORDER_SIZES = (200, 400, 800, 1600)
ORDER_REFERENCE = 25600
X_DOMAIN = 30.0
BVP_SPLITS = (1, 2, 4, 8)
SHOOT_RTOLS = tuple(10.0**-k for k in range(7, 13))
NAMES = ("c", "h_star", "mu")


def sinh_mesh(n_int: int, X: float = X_DOMAIN) -> np.ndarray:
    """x = X sinh(4 s)/sinh(4), s uniform on [-1, 1] with ``n_int`` intervals."""
    s = np.linspace(-1.0, 1.0, n_int + 1)
    return X * np.sinh(4.0 * s) / math.sinh(4.0)


def subdivide(x: np.ndarray, m: int) -> np.ndarray:
    """Every interval of ``x`` split into ``m`` equal parts."""
    t = np.arange(m) / m
    return np.concatenate([(x[:-1, None] + np.diff(x)[:, None] * t[None, :]).ravel(), x[-1:]])


@functools.cache
def _reference(scene):
    params = Params(*scene)
    start = solution(*scene, tol=1e-6)
    mid = newton_on_mesh(params, sinh_mesh(ORDER_REFERENCE // 2), start)
    ref = newton_on_mesh(params, sinh_mesh(ORDER_REFERENCE), mid)
    own = float(np.max(np.abs(mid.scalars - ref.scalars) / np.abs(ref.scalars)))
    return params, start, ref, own


def _rel(d, ref) -> np.ndarray:
    return np.abs(d.scalars - ref.scalars) / np.abs(ref.scalars)


def _order_fits(work, errs, x_label: str, nominal: float) -> tuple[dict, bool, tuple]:
    """Per quantity: log-log fit of error against ``work`` and the verdict |order - nominal|
    <= 3 stderr + half the spread of the local orders + 0.05; the worst (order, tol)."""
    per_q, ok, worst = {}, True, None
    for k, name in enumerate(NAMES):
        fit = fit_slope(work, errs[:, k], x_label=x_label, y_label=f"relative error of {name}")
        loc = -local_slopes(work, errs[:, k])
        tol = rate_tolerance(fit, loc)
        good = abs(-fit.slope - nominal) <= tol
        ok &= good
        per_q[name] = {
            "fit": fit.to_dict(),
            "local_orders": list(loc),
            "tolerance": tol,
            "passed": good,
        }
        if worst is None or abs(-fit.slope - nominal) > abs(worst[0] - nominal):
            worst = (-fit.slope, tol)
    return per_q, ok, worst


@check("mesh_order_newton", "quick")
def mesh_order_newton() -> CheckRecord:
    """Measured order of convergence of the Newton method's discretisation: 4."""
    out, worst, ok = {}, None, True
    for scene in ORDER_SCENES:
        params, start, ref, own = _reference(scene)
        errs, prev = [], start
        for m in ORDER_SIZES:
            prev = newton_on_mesh(params, sinh_mesh(m), prev)
            errs.append(_rel(prev, ref))
        per_q, good, w = _order_fits(ORDER_SIZES, np.array(errs), "intervals N", 4.0)
        ok &= good
        out[f"lam={scene[0]:g},alpha={scene[1]:g},beta={scene[2]:g}"] = {
            **per_q,
            "reference_own_error": own,
        }
        if worst is None or abs(w[0] - 4) > abs(worst[0] - 4):
            worst = w
    return CheckRecord(
        name="mesh_order_newton",
        claim="Hermite-Simpson + Newton converges at 4th order in the mesh spacing (c, h*, mu)",
        expected="4",
        expected_value=4.0,
        measured=worst[0],
        tolerance=worst[1],
        why=(
            "3 standard errors of the fitted order + half the spread of the local orders + 0.05 "
            "(the reference's own error, against half its intervals, is in the evidence)"
        ),
        passed=ok,
        evidence={"sizes": list(ORDER_SIZES), "reference": ORDER_REFERENCE, "scenes": out},
    )


@check("mesh_order_bvp", "quick")
def mesh_order_bvp() -> CheckRecord:
    """Measured order of solve_bvp's collocation on fixed meshes (refinement disabled): 4."""
    out, worst, ok = {}, None, True
    for scene in ORDER_SCENES:
        params, start, ref, own = _reference(scene)
        base = newton_on_mesh(params, sinh_mesh(ORDER_SIZES[0]), start)
        errs, work, resid, same = [], [], [], []
        for m in BVP_SPLITS:
            x = subdivide(base.x, m)
            d = solve_bvp_on_mesh(params, x, base)  # raises if the mesh changed
            errs.append(_rel(d, ref))
            work.append(d.work)
            resid.append(d.residual)
            same.append(float(np.max(_rel(d, newton_on_mesh(params, x, d)))))
        per_q, good, w = _order_fits(work, np.array(errs), "intervals N", 4.0)
        ok &= good
        out[f"lam={scene[0]:g},alpha={scene[1]:g},beta={scene[2]:g}"] = {
            **per_q,
            "intervals": work,
            "collocation_residual": resid,
            "relative_difference_to_newton_on_the_same_mesh": same,
            "reference_own_error": own,
        }
        if worst is None or abs(w[0] - 4) > abs(worst[0] - 4):
            worst = w
    diff = max(max(v["relative_difference_to_newton_on_the_same_mesh"]) for v in out.values())
    return CheckRecord(
        name="mesh_order_bvp",
        claim="solve_bvp's collocation (3-stage Lobatto IIIA) on fixed meshes converges at 4th "
        "order in the mesh spacing (c, h*, mu)",
        expected="4 (Lobatto IIIA, 3 stages, is Hermite-Simpson)",
        expected_value=4.0,
        measured=worst[0],
        tolerance=worst[1],
        why=(
            "3 standard errors + half the spread of the local orders + 0.05; meshes: the 200-interval "
            "sinh mesh split 1, 2, 4, 8 times, max_nodes = mesh size, mesh checked unchanged, "
            f"collocation residual <= 1e-11; on each mesh bvp equals newton to {diff:.1e} relative "
            "(the same discrete equations)"
        ),
        passed=ok,
        evidence={"splits": list(BVP_SPLITS), "reference": ORDER_REFERENCE, "scenes": out},
    )


@check("mesh_order_shooting", "full")
def mesh_order_shooting() -> CheckRecord:
    """Measured order of the RK45 shooting: error ~ rtol (tolerance proportionality), ~ N^-5 in RK45 steps."""
    out, ok, orders = {}, True, []
    for scene in ORDER_SCENES:
        params, start, ref, own = _reference(scene)
        rows = []
        for rtol in SHOOT_RTOLS:
            d = shoot_at_rtol(params, rtol, start=start, X=X_DOMAIN)
            rows.append((rtol, d.steps, d.work, *_rel(d, ref)))
        r = np.array(rows)
        err = r[:, 3:].max(axis=1)  # the (c, h*, mu) error the method's estimate bounds
        f_rtol = fit_slope(
            r[:, 0], err, x_label="RK45 rtol", y_label="max relative error (c, h*, mu)"
        )
        f_steps = fit_slope(
            r[:, 1], err, x_label="RK45 steps N", y_label="max relative error (c, h*, mu)"
        )
        tol_rtol = 3 * f_rtol.stderr + 0.05
        order = -f_steps.slope
        # one-sided in N: below rtol ~ 1e-9 the steps still grow slower than rtol^(-1/5)
        # (steps per decade of rtol in the evidence, -> 10^(1/5) = 1.585), which steepens
        # the apparent order; the order must not fall below 5
        # one-sided in rtol as well: the method's estimate, 2 |Q(rtol) - Q(rtol/10)| for the
        # rtol/10 answer, bounds its error when the error falls at least ~ rtol; faster is
        # safe (lam = 20, alpha = 1, beta = 1: error/rtol falls from ~200 to ~1 on the window)
        good = f_rtol.slope >= 1.0 - tol_rtol and order >= 5.0 - 3 * f_steps.stderr
        ok &= good
        orders.append((order, 3 * f_steps.stderr))
        out[f"lam={scene[0]:g},alpha={scene[1]:g},beta={scene[2]:g}"] = {
            "rtol": list(r[:, 0]),
            "steps": list(r[:, 1]),
            "rhs_evaluations": list(r[:, 2]),
            "errors_c_hstar_mu": r[:, 3:].tolist(),
            "error_over_rtol": list(err / r[:, 0]),
            "fit_error_vs_rtol": f_rtol.to_dict(),
            "rtol_slope_tolerance": tol_rtol,
            "fit_error_vs_steps": f_steps.to_dict(),
            "local_orders_in_steps": list(-local_slopes(r[:, 1], err)),
            "steps_per_decade_of_rtol": list(r[1:, 1] / r[:-1, 1]),
            "reference_own_error": own,
            "passed": good,
        }
    low = min(orders)
    return CheckRecord(
        name="mesh_order_shooting",
        claim="RK45 shooting: the error of (c, h*, mu) falls at least like rtol and like N^-5 or "
        "faster in the RK45 step count N (rtol = 1e-7 .. 1e-12)",
        expected="5 in N (Dormand-Prince 5th-order propagation); slope >= 1 in rtol",
        expected_value=5.0,
        measured=low[0],
        tolerance=low[1],
        why=(
            "order in N: one-sided, >= 5 - 3 standard errors (the step count still grows slower "
            "than rtol^(-1/5) on the window, which steepens the apparent order); slope in rtol "
            ">= 1 - 3 standard errors - 0.05 (what the method's rtol/(rtol/10) estimate relies on; "
            "the RK step sequence changes discontinuously with rtol, so the error is proportional "
            "to rtol only on average, and on the patterned scene it falls faster, slope ~1.4)"
        ),
        passed=ok,
        evidence={"scenes": out, "X": X_DOMAIN},
    )
