"""Solution-adapted meshes by equidistribution, and moving a solution between meshes.

Hermite-Simpson's local error on an interval of width d is ~ d^5 |F''''|/2880 (F = p').
Equidistributing it gives the spacing

    d(x) = min( kappa / |F''''(x)|^(1/5),  2 alpha / n_pattern,  d_far(x) ),

(``n_pattern``, d_far and the growth limit are fields of
:class:`~softlube.numerics.settings.SolverSettings`)

where kappa sets the accuracy (tuned by the solver from Richardson estimates), the second
term keeps at least ``n_pattern`` nodes per pattern period everywhere (so the pattern is
never aliased) and d_far = 0.15 max(|x|, 1) bounds the far-field grading. F'''' is
estimated by 4th divided differences of F on the nodes and Hermite midpoints of the
current solution. In thin films (h ~ lam^(1/2) on the crests) F varies on the scale h/|h'|
and the estimate puts the nodes there: N grows like the number of films times a
lam-independent count per film edge rather than like 1/lam^(1/2) over the whole domain.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConvergenceError, Status
from ..params import Params
from ..settings import SolverSettings
from .hermite_simpson import System, pack, unpack
from .interval import interval_values

__all__ = [
    "NODE_CAP_STAGE",
    "adapted_nodes",
    "fourth_derivative",
    "interpolate_solution",
]

NODE_CAP_STAGE = "mesh adaptation"
"""The stage of the ConvergenceError raised when a mesh would exceed settings.max_nodes
(continuation does not retry it with a smaller step: the branch needs those nodes)."""


def _merged(system: System, z: np.ndarray):
    """Nodes and midpoints interleaved, with F (= p') and p there. Shapes (2n+1,)."""
    mesh = system.mesh
    p, c, H = unpack(z)
    v = interval_values(mesh, p, c, H, system.params, system.model)
    n = mesh.d.size
    y = np.empty(2 * n + 1)
    F = np.empty(2 * n + 1)
    P = np.empty(2 * n + 1)
    y[0::2] = mesh.x
    y[1::2] = mesh.xm
    F[0:-1:2] = v["FL"]
    F[-1] = v["FR"][-1]
    F[1::2] = v["Fm"]
    P[0::2] = p
    P[1::2] = v["pm"]
    return y, F, P


def fourth_derivative(y: np.ndarray, f: np.ndarray) -> np.ndarray:
    """|f''''| at the points y from 4th divided differences (24 f[y_j..y_j+4]), shape y."""
    dd = f.copy()
    for k in range(1, 5):
        dd = (dd[1:] - dd[:-1]) / (y[k:] - y[:-k])
    d4 = 24.0 * np.abs(dd)
    out = np.empty_like(y)
    out[2:-2] = d4
    out[:2] = d4[0]
    out[-2:] = d4[-1]
    return out


def limit_ratio(rho: np.ndarray, y: np.ndarray, growth: float) -> np.ndarray:
    """Smooth the density so that rho(y) >= rho(y') exp(-growth |int_y^y' rho|): i.e. the
    spacing changes by at most a factor e^growth per cell (two sweeps, vectorised via
    cumulative maxima in the stretched coordinate)."""
    s = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(y))])
    logr = np.log(rho)
    # forward: log rho_i >= max_j<i (log rho_j - growth (s_i - s_j))
    fwd = np.maximum.accumulate(logr + growth * s) - growth * s
    bwd = (np.maximum.accumulate((logr - growth * s)[::-1]) + growth * s[::-1])[::-1]
    return np.exp(np.maximum(fwd, bwd))


def _equidistribute(y: np.ndarray, rho: np.ndarray) -> np.ndarray:
    s = np.concatenate([[0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(y))])
    n = max(int(np.ceil(s[-1])), 8)
    n += n % 2  # even number of intervals: the coarse Richardson mesh takes every other node
    x = np.interp(np.linspace(0.0, s[-1], n + 1), s, y)
    x[0], x[-1] = y[0], y[-1]
    return x


def pattern_spacing(params: Params, n_pattern: int) -> float:
    """The pattern floor 2 alpha/n_pattern (infinite for a smooth cylinder)."""
    return np.inf if params.beta == 0.0 else 2.0 * params.alpha / n_pattern


def adapted_nodes(
    system: System, z: np.ndarray, kappa: float, X: float, settings: SolverSettings
) -> np.ndarray:
    """New nodes on [-X, X] equidistributing the HS error indicator of the solution z."""
    params, n_pattern = system.params, settings.n_pattern
    y, F, P = _merged(system, z)

    def _far_spacing(y):
        return settings.far_spacing * np.maximum(np.abs(y), 1.0)

    d4 = fourth_derivative(y, F)
    with np.errstate(divide="ignore"):
        d_err = kappa / np.maximum(d4, 1e-300) ** 0.2
    d_pat = pattern_spacing(params, n_pattern)
    if np.isfinite(d_pat):
        # where the pattern is a weak perturbation of the film (|beta|/2 < WEAK h) half the
        # floor suffices along the path (the error indicator still sees it); the final
        # meshes set weak_pattern = 0 so that Richardson's x[::2] resolves the pattern
        h = system.model.film(P, system.model.surface(y, params), z[-1])
        d_pat = np.where(0.5 * abs(params.beta) < settings.weak_pattern * h, 2.0 * d_pat, d_pat)
    d = np.minimum(np.minimum(d_err, _far_spacing(y)), d_pat)
    rho = limit_ratio(1.0 / d, y, settings.spacing_growth)
    if X > y[-1] or -X < y[0]:  # extend with the far-field spacing
        yl = np.linspace(-X, y[0], 50, endpoint=False) if -X < y[0] else np.empty(0)
        yr = np.linspace(y[-1], X, 51)[1:] if X > y[-1] else np.empty(0)
        ye = np.concatenate([yl, y, yr])
        d_pat = pattern_spacing(params, n_pattern)
        re = np.concatenate(
            [
                1.0 / np.minimum(_far_spacing(yl), d_pat),
                rho,
                1.0 / np.minimum(_far_spacing(yr), d_pat),
            ]
        )
        y, rho = ye, re
    keep = (y >= -X) & (y <= X)
    y, rho = y[keep], rho[keep]
    if y[0] > -X:
        y, rho = np.concatenate([[-X], y]), np.concatenate([[rho[0]], rho])
    if y[-1] < X:
        y, rho = np.concatenate([y, [X]]), np.concatenate([rho, [rho[-1]]])
    return equidistribute_capped(y, rho, params, settings)


def equidistribute_capped(y, rho, params: Params, settings: SolverSettings) -> np.ndarray:
    """Nodes equidistributing the density rho(y), refused (ConvergenceError) when they would
    be more than ``settings.max_nodes``."""
    total = np.sum(0.5 * (rho[1:] + rho[:-1]) * np.diff(y))
    if total > settings.max_nodes:
        raise ConvergenceError(
            f"adapted mesh would need {int(total)} nodes "
            f"(> settings.max_nodes = {settings.max_nodes})",
            params=params.to_dict(),
            stage=NODE_CAP_STAGE,
            status=Status.NODE_LIMIT,
        )
    return _equidistribute(y, rho)


def interpolate_solution(
    system: System, z: np.ndarray, x_new: np.ndarray, target: System | None = None
) -> np.ndarray:
    """Initial guess on nodes x_new from the solution z of ``system``.

    p is the cubic Hermite interpolant (nodal p and p' = F), which keeps the O(d^4)
    accuracy of the discretisation; where that would make the film thinner than half of
    a positivity-preserving interpolant of h (piecewise linear in log h through nodes and
    Hermite midpoints), the latter is used instead, so the guess has h > 0 at the nodes.
    c and h* are carried over.

    With ``target`` (the system on x_new) the guess is also checked at the new Hermite
    midpoints: in a sealed film (h near h*, where F = lam (h - h*)/h^3 changes by
    lam (3h* - 2h)/h^4 per unit of h) the cubic of an under-resolved path mesh dips
    between its nodes, the new nodes inherit the dip, and their F puts the new midpoints
    at h <= 0. Such a guess is replaced by the log-h interpolant everywhere (h smooth
    through the old nodes and midpoints, F consistent with it)."""
    mesh, params, model = system.mesh, system.params, system.model
    p, c, H = unpack(z)
    cc, HH = c[0], H[0]
    x = mesh.x
    h = model.film(p, mesh.g, cc)
    F = model.flux(h, HH, params)[0]
    i = np.clip(np.searchsorted(x, x_new, side="right") - 1, 0, x.size - 2)
    d = x[i + 1] - x[i]
    t = (x_new - x[i]) / d
    t2, t3 = t * t, t * t * t
    p_new = (
        (2 * t3 - 3 * t2 + 1) * p[i]
        + (t3 - 2 * t2 + t) * d * F[i]
        + (-2 * t3 + 3 * t2) * p[i + 1]
        + (t3 - t2) * d * F[i + 1]
    )
    g_new = model.surface(x_new, params)
    h_herm = model.film(p_new, g_new, cc)
    y, _, P = _merged(system, z)
    h_log = np.exp(np.interp(x_new, y, np.log(model.film(P, model.surface(y, params), cc))))
    bad = ~(h_herm > 0.5 * h_log)
    p_new[bad] = h_log[bad] - g_new[bad] + cc
    guess = pack(p_new, cc, HH)
    if target is not None and not target.admissible(guess):
        guess = pack(h_log - g_new + cc, cc, HH)
    return guess
