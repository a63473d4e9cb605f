"""The truncated problem as scipy's solve_bvp sees it (:mod:`softlube.numerics.crosscheck.bvp`).

    y = (p - pg(x), Lam - Lg(x)),   p' = F (the model's flux law),   Lam' = p,
    unknown parameters k = (c, h*),
    p(x_0) = T(x_0),  Lam(x_0) = 0,  p(x_n) = T(x_n),  Lam(x_n) + W_tail = 4/3,

around a reference spline pg (Lg' = pg) through a known solution: the right-hand side, the
boundary conditions and their Jacobians (:func:`bvp_functions`); the forces on a solve_bvp
solution (:func:`bvp_forces`, Simpson with the midpoint values of its C1 interpolant); one
solve_bvp call (:func:`run_bvp`); and its collocation residual computed independently of
solve_bvp (:func:`collocation_residual`).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_bvp
from scipy.interpolate import CubicSpline

from ..discretisation.interval import simpson
from ..errors import ConvergenceError, Status
from ..models.model import Model
from ..params import Params

__all__ = [
    "bvp_forces",
    "bvp_functions",
    "bvp_scalars",
    "collocation_residual",
    "references",
    "run_bvp",
]


def bvp_functions(params: Params, model: Model, xa: float, xb: float, pg, dpg, Lg):
    """y = (p - pg(x), Lam - Lg(x)) with Lg' = pg: only the (small) departures from a
    reference are states, so collocation residuals are not swamped by rounding in
    differences of O(1) values on tiny intervals."""

    def film(x, y, c):
        return model.film(y[0] + pg(x), model.surface(x, params), c)

    def fun(x, y, k):
        c, H = k
        return np.vstack([model.flux(film(x, y, c), H, params)[0] - dpg(x), y[0]])

    def fun_jac(x, y, k):
        c, H = k
        _, Fh, FH = model.flux(film(x, y, c), H, params)
        n = x.size
        dfdy = np.zeros((2, 2, n))
        dfdy[0, 0] = Fh
        dfdy[1, 0] = 1.0
        dfdk = np.zeros((2, 2, n))
        dfdk[0, 0] = -Fh
        dfdk[0, 1] = FH
        return dfdy, dfdk

    def bc(ya, yb, k):
        c, H = k
        Ta = model.pressure_tail(xa, c, H, params)[0]
        Tb = model.pressure_tail(xb, c, H, params)[0]
        W = model.load_tail(xa, xb, c, H, params)[0]
        return np.array(
            [
                ya[0] + pg(xa) - Ta,
                ya[1] + Lg(xa),
                yb[0] + pg(xb) - Tb,
                yb[1] + Lg(xb) + W - model.load,
            ]
        )

    def bc_jac(ya, yb, k):
        c, H = k
        _, Tac, Tah = model.pressure_tail(xa, c, H, params)
        _, Tbc, Tbh = model.pressure_tail(xb, c, H, params)
        _, Wc, Wh = model.load_tail(xa, xb, c, H, params)
        dya = np.array([[1.0, 0], [0, 1.0], [0, 0], [0, 0]])
        dyb = np.array([[0, 0], [0, 0], [1.0, 0], [0, 1.0]])
        dk = np.array([[-Tac, -Tah], [0, 0], [-Tbc, -Tbh], [Wc, Wh]])
        return dya, dyb, dk

    return fun, fun_jac, bc, bc_jac


def bvp_forces(sol, c, H, params: Params, model: Model, pg):
    """Simpson on solve_bvp's mesh with midpoint values from its C1 interpolant."""
    x = sol.x
    sol_p = sol.sol
    xm = 0.5 * (x[:-1] + x[1:])
    d = np.diff(x)

    def tri(f):
        return simpson(d, f(x[:-1]), f(xm), f(x[1:]))

    def pfun(t):
        return sol_p(t)[0] + pg(t)

    def hfun(t):
        return model.film(pfun(t), model.surface(t, params), c)

    wall = tri(lambda t: model.wall_drag(hfun(t), H, params)).sum()
    shear_i = tri(lambda t: model.shear_drag(hfun(t), H, params))
    pres_i = tri(lambda t: -model.surface_slope(t, params) * pfun(t))
    lift_i = tri(pfun)
    a, b = x[0], x[-1]
    left_drag = model.shear_tail(a, None, c, H, params) + model.pressure_drag_tail(
        a, None, c, H, params
    )
    left_lift = model.load_tail(a, None, c, H, params)[0]
    cum_drag = left_drag + np.concatenate([[0.0], np.cumsum(shear_i + pres_i)])
    cum_lift = left_lift + np.concatenate([[0.0], np.cumsum(lift_i)])
    wall += model.friction_tail(a, b, c, H, params)
    shear = shear_i.sum() + model.shear_tail(a, b, c, H, params)
    pres = pres_i.sum() + model.pressure_drag_tail(a, b, c, H, params)
    lift = lift_i.sum() + model.load_tail(a, b, c, H, params)[0]
    return wall, shear, pres, lift, cum_drag, cum_lift


def bvp_scalars(res, params, model, pg):
    """(c, h*, mu, drag, shear, pressure drag, lift, cumulative drag, cumulative lift) of the
    solve_bvp result ``res`` (reference pg)."""
    c, H = res.p
    wall, shear, pres, lift, cum_drag, cum_lift = bvp_forces(res, c, H, params, model, pg)
    return c, H, 0.75 * wall, wall, shear, pres, lift, cum_drag, cum_lift


def run_bvp(params, model, refs, x, y, k, tol, max_nodes):
    """solve_bvp from (x, y, k) at tol; ConvergenceError unless it succeeds."""
    fun, fun_jac, bc, bc_jac = bvp_functions(params, model, x[0], x[-1], *refs)
    with np.errstate(all="ignore"):
        res = solve_bvp(
            fun,
            bc,
            x,
            y,
            p=k,
            fun_jac=fun_jac,
            bc_jac=bc_jac,
            tol=tol,
            max_nodes=max_nodes,
            bc_tol=tol,
        )
    if res.status != 0:
        raise ConvergenceError(
            f"solve_bvp failed: {res.message}",
            residual=float(np.max(res.rms_residuals)) if res.rms_residuals is not None else np.nan,
            iterations=int(res.niter),
            params=params.to_dict(),
            stage="solve_bvp",
            status=Status.BVP,
        )
    return res


def references(x, p):
    """The spline reference (pg, pg', int pg) through nodal p on x (see :func:`bvp_functions`)."""
    spline = CubicSpline(x, p)
    return spline, spline.derivative(), spline.antiderivative()


def collocation_residual(params: Params, model: Model, refs, x, y, k) -> float:
    """Largest scaled residual of solve_bvp's collocation equations (Lobatto IIIA, 3 stages)
    at the state (y, k) on nodes x, computed here from the equations (not by solve_bvp):

        r_i = y_{i+1} - y_i - d_i (f_i + 4 f_m + f_{i+1})/6,
        y_m = (y_i + y_{i+1})/2 - d_i (f_{i+1} - f_i)/8,   scaled by d_i (1 + |f_m|)."""
    fun = bvp_functions(params, model, x[0], x[-1], *refs)[0]
    d = np.diff(x)
    f = fun(x, y, k)
    xm = 0.5 * (x[:-1] + x[1:])
    ym = 0.5 * (y[:, :-1] + y[:, 1:]) - d * (f[:, 1:] - f[:, :-1]) / 8.0
    fm = fun(xm, ym, k)
    r = y[:, 1:] - y[:, :-1] - d * (f[:, :-1] + 4.0 * fm + f[:, 1:]) / 6.0
    return float(np.max(np.abs(r) / (d * (1.0 + np.abs(fm)))))
