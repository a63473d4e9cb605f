"""Exact partial derivatives of the discrete fixed-load rows in the parameters.

The rows of :mod:`softlube.numerics.discretisation.hermite_simpson` (full-Sommerfeld laws,
h = p + g(x) - c, F = lam (h - h*)/h^3) depend on theta = (lam, alpha, beta, phase)
through the flux (F is linear in lam), the surface

    g(x) = x^2 + (beta/2) cos(k x + phase),   k = pi/alpha,
    dg/dbeta = cos(k x + phase)/2,   dg/dphase = -(beta/2) sin(k x + phase),
    dg/dalpha = (beta/2) sin(k x + phase) x k/alpha,

and the far-field closure (:mod:`softlube.numerics.models.far_field_partials`). On each
interval, with pm = (p_i + p_{i+1})/2 + d (F_L - F_R)/8 and s = theta,

    dF_L/ds = F_h(h_L) g_s(x_i) (+ F_L/lam for s = lam),   likewise F_R at x_{i+1},
    dpm/ds  = d (dF_L/ds - dF_R/ds)/8,    dF_m/ds = F_h(h_m) (dpm/ds + g_s(x_m)) (+ F_m/lam),
    d HS_i/ds = -d (dF_L/ds + 4 dF_m/ds + dF_R/ds)/6,   d Q_i/ds = d^2 (dF_L/ds - dF_R/ds)/12,

the boundary rows p_0 - T(x_0), p_n - T(x_n) give -dT/ds and the load row sum Q_i + W gives
sum dQ_i/ds + dW/ds. ``interval_partials`` holds the film and flux partials on the
intervals, which the force partials (:mod:`softlube.numerics.discretisation.force_partials`)
share.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models import far_field_partials as ffp
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from .hermite_simpson import compiled, unpack
from .interval import interval_values
from .mesh import Mesh

__all__ = ["IntervalPartials", "interval_partials", "residual_partials", "surface_partials"]

THETAS = ffp.THETAS


def surface_partials(x: np.ndarray, params: Params) -> np.ndarray:
    """dg/dtheta at x, shape (4, x.size) (the lam row is zero: the surface is geometry)."""
    x = np.asarray(x, dtype=float)
    k, half = params.k, 0.5 * params.beta
    arg = k * x + params.phase
    s, co = np.sin(arg), np.cos(arg)
    out = np.zeros((4, x.size))
    out[1] = half * s * x * k / params.alpha
    out[2] = 0.5 * co
    out[3] = -half * s
    return out


@dataclass(frozen=True)
class IntervalPartials:
    """Interval values ``v`` (:func:`~softlube.numerics.discretisation.interval.interval_values`)
    and the theta-partials of the film at the left node, midpoint and right node of every
    interval, and of the fluxes: each an ndarray of shape (4, n)."""

    v: dict
    hL: np.ndarray
    hm: np.ndarray
    hR: np.ndarray
    FL: np.ndarray
    Fm: np.ndarray
    FR: np.ndarray
    pm: np.ndarray


def check_model(model: Model) -> None:
    """The partials are written for the full-Sommerfeld film and flux laws and closure."""
    if not compiled(model):
        raise ValueError(
            f"parameter partials are derived for the full-Sommerfeld laws; model {model.name!r} "
            "has other film, flux or far-field laws"
        )


def interval_partials(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD
) -> IntervalPartials:
    """Film and flux partials in theta on every interval (module docstring)."""
    check_model(model)
    lam = params.lam
    p, c, H = unpack(z)
    v = interval_values(mesh, p, c, H, params, model)
    d = mesh.d
    g_nodes = surface_partials(mesh.x, params)
    gL, gR = g_nodes[:, :-1], g_nodes[:, 1:]
    gm = surface_partials(mesh.xm, params)
    FL = v["FhL"] * gL
    FR = v["FhR"] * gR
    FL[0] += v["FL"] / lam
    FR[0] += v["FR"] / lam
    pm = d * (FL - FR) / 8.0
    hm = pm + gm
    Fm = v["Fhm"] * hm
    Fm[0] += v["Fm"] / lam
    return IntervalPartials(v=v, hL=gL, hm=hm, hR=gR, FL=FL, Fm=Fm, FR=FR, pm=pm)


def residual_partials(
    mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD, ip=None
) -> np.ndarray:
    """dr/dtheta of the discrete rows at z, shape (2n+3, 4), ordered like the residual
    (BC left, (HS_i, copy_i) per interval, BC right, load)."""
    ip = interval_partials(mesh, z, params, model) if ip is None else ip
    d = mesh.d
    n = d.size
    _, c, H = unpack(z)
    cc = float(c[0])
    out = np.zeros((2 * n + 3, 4))
    out[0] = -ffp.pressure_tail_partials(mesh.x[0], cc, float(H[0]), params)
    out[1 : 2 * n + 1 : 2] = (-d * (ip.FL + 4.0 * ip.Fm + ip.FR) / 6.0).T
    out[2 * n + 1] = -ffp.pressure_tail_partials(mesh.x[-1], cc, float(H[-1]), params)
    Q = (d * d / 12.0) * (ip.FL - ip.FR)
    out[-1] = Q.sum(axis=1) + ffp.load_tail_partials(
        mesh.x[0], mesh.x[-1], cc, float(H[-1]), params
    )
    return out
