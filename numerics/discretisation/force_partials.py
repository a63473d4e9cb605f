"""Exact linearisation of the drag and lift quadratures of
:mod:`softlube.numerics.discretisation.forces` in the state z and the parameters.

The wall-form drag (full-Sommerfeld integrand w(h, h*) = lam [2/(3h) - h*/(2h^2)],
w_h = lam [-2/(3h^2) + h*/h^3], w_h* = -lam/(2h^2)) is Simpson's rule with the Hermite
midpoint on each interval plus the far-field tail:

    D = sum_i d_i [w(h_L) + 4 w(h_m) + w(h_R)]/6 + D_tail(c, h*_0; theta),
    h_L = p_i + g_i - c,  h_R = p_{i+1} + g_{i+1} - c,  h_m = pm + g_m - c,
    pm = (p_i + p_{i+1})/2 + d_i (F_L - F_R)/8,

every interval using its left node's h*_i. The lift is the exact integral of the Hermite
cubic plus the load tail, sum_i Q_i + W(c, h*_0): the load row plus 4/3, so its
linearisation is that row's (:func:`lift_linearisation`). Each function returns
(dQ/dz, shape like z; dQ/dtheta, shape (4,)): with dz/dtheta from the implicit-function
theorem, dQ/dtheta|total = dQ/dz . dz/dtheta + dQ/dtheta.
"""

from __future__ import annotations

import numpy as np

from ..models import far_field_partials as ffp
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from .hermite_simpson import unpack
from .mesh import Mesh
from .parameter_partials import IntervalPartials, interval_partials

__all__ = ["drag_linearisation", "lift_linearisation"]


def _wall(h, H, lam):
    ih = 1.0 / h
    w = lam * (2.0 * ih / 3.0 - 0.5 * H * ih * ih)
    w_h = lam * (-2.0 * ih * ih / 3.0 + H * ih**3)
    w_H = -0.5 * lam * ih * ih
    return w, w_h, w_H


def _midpoint_state_partials(mesh: Mesh, v: dict):
    """d h_m/d(p_i, p_{i+1}, c, h*_i): the Hermite midpoint film's state partials, (n,) each."""
    d = mesh.d
    m_pi = 0.5 + d * v["FhL"] / 8.0
    m_pj = 0.5 - d * v["FhR"] / 8.0
    m_c = d * (v["FhR"] - v["FhL"]) / 8.0 - 1.0
    m_H = d * (v["FHL"] - v["FHR"]) / 8.0
    return m_pi, m_pj, m_c, m_H


def drag_linearisation(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    model: Model = FULL_SOMMERFELD,
    ip: IntervalPartials | None = None,
):
    """(dD/dz, dD/dtheta) of the wall-form drag D (mu = 3 D/4), module docstring."""
    ip = interval_partials(mesh, z, params, model) if ip is None else ip
    v, lam, d = ip.v, params.lam, mesh.d
    _, c, H = unpack(z)
    Hl = H[:-1]
    wL, whL, wHL = _wall(v["hL"], Hl, lam)
    wm, whm, wHm = _wall(v["hm"], Hl, lam)
    wR, whR, wHR = _wall(v["hR"], Hl, lam)
    s = d / 6.0
    m_pi, m_pj, m_c, m_H = _midpoint_state_partials(mesh, v)
    n = d.size
    gz = np.zeros(2 * n + 3)
    gz[0 : 2 * n : 2] += s * (whL + 4.0 * whm * m_pi)  # p_i
    gz[2 : 2 * n + 2 : 2] += s * (4.0 * whm * m_pj + whR)  # p_{i+1}
    gz[1 : 2 * n : 2] += s * (wHL + 4.0 * (whm * m_H + wHm) + wHR)  # h*_i
    xl, xr, cc, h0 = mesh.x[0], mesh.x[-1], float(c[0]), float(H[0])
    tail_c, tail_H = ffp.friction_tail_state_partials(xl, xr, cc, h0, params)
    gz[-1] = float(np.sum(s * (-whL + 4.0 * whm * m_c - whR))) + tail_c
    gz[1] += tail_H
    gt = (s * (whL * ip.hL + 4.0 * whm * ip.hm + whR * ip.hR)).sum(axis=1)
    gt[0] += float(np.sum(s * (wL + 4.0 * wm + wR))) / lam
    gt += ffp.friction_tail_partials(xl, xr, cc, h0, params)
    return gz, gt


def lift_linearisation(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    model: Model = FULL_SOMMERFELD,
    ip: IntervalPartials | None = None,
):
    """(dL/dz, dL/dtheta) of the lift L = sum_i Q_i + W(c, h*_0) (module docstring)."""
    ip = interval_partials(mesh, z, params, model) if ip is None else ip
    v, d = ip.v, mesh.d
    _, c, H = unpack(z)
    n = d.size
    d2 = d * d / 12.0
    gz = np.zeros(2 * n + 3)
    gz[0 : 2 * n : 2] += 0.5 * d + d2 * v["FhL"]
    gz[2 : 2 * n + 2 : 2] += 0.5 * d - d2 * v["FhR"]
    gz[1 : 2 * n : 2] += d2 * (v["FHL"] - v["FHR"])
    cc, h0 = float(c[0]), float(H[0])
    _, W_c, W_H = model.load_tail(mesh.x[0], mesh.x[-1], cc, h0, params)
    gz[-1] = float(np.sum(d2 * (v["FhR"] - v["FhL"]))) + W_c
    gz[1] += W_H
    gt = (d2 * (ip.FL - ip.FR)).sum(axis=1)
    gt += ffp.load_tail_partials(mesh.x[0], mesh.x[-1], cc, h0, params)
    return gz, gt
