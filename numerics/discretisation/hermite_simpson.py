"""Hermite-Simpson (4th-order Lobatto IIIA) discretisation of the fixed-load problem.

The first-order system on the truncated domain [x_0, x_n] is

    p'  = F(x, p; c, h*) = lam (h - h*)/h^3,   h = p + g(x) - c,   h*' = 0,

with boundary conditions p(x_0) = T(x_0; c, h*), p(x_n) = T(x_n; c, h*) and the load

    sum_i Q_i + W_tail(c, h*) = 4/3,

where F, T and W_tail come from the model (:mod:`softlube.numerics.models.full_sommerfeld`
by default: the flux law and the far-field series of
:mod:`softlube.numerics.models.far_field`). On each interval [x_i, x_{i+1}] of width d_i
the Hermite-Simpson equations are (:mod:`softlube.numerics.discretisation.interval`)

    p_m  = (p_i + p_{i+1})/2 + d_i (F_i - F_{i+1})/8,
    p_{i+1} - p_i = d_i (F_i + 4 F_m + F_{i+1})/6,
    Q_i  = d_i (p_i + p_{i+1})/2 + d_i^2 (F_i - F_{i+1})/12,

(Q_i is the exact integral of the cubic Hermite interpolant of p). The unknowns are
z = [p_0, h*_0, p_1, h*_1, ..., p_n, h*_n, c]: h* is carried node by node (h*_{i+1} = h*_i)
so that the fixed-c core is tridiagonal, and c borders it. The Jacobian is

    [ A  b ]     A: (2n+2) x (2n+2), one sub- and one super-diagonal,
    [ l  d ]     b = dr/dc (column), l = d(load)/d(p, h*) (row), d = d(load)/dc,

with core rows [BC left, (HS_0, h*_1 - h*_0), ..., (HS_{n-1}, h*_n - h*_{n-1}), BC right]::

    BC_L : x x . . . .
    HS_0 : x x x . . .        (p_0, h*_0, p_1)
    copy : . x . x . .        (h*_0, h*_1)
    HS_1 : . . x x x .
    ...
    BC_R : . . . . x x

The bordered solve (:mod:`softlube.numerics.discretisation.bordered`) costs O(n) per
Newton step. :class:`System` bundles a mesh, the parameters and the model: it is what
Newton and continuation solve, for every model whose unknowns are (p, h*, c).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..models import far_field, full_sommerfeld
from ..models.full_sommerfeld import FULL_SOMMERFELD
from ..models.model import Model
from ..params import Params
from . import kernels
from .bordered import Jacobian, solve_linear
from .interval import hermite_load, interval_values, min_film, simpson
from .mesh import Mesh, make_mesh

__all__ = [
    "Evaluation",
    "System",
    "compiled",
    "evaluate",
    "evaluate_arrays",
    "jacobian_arrays",
    "jacobian_of",
    "pack",
    "residual_and_jacobian",
    "unpack",
]


def pack(p: np.ndarray, c: float, h_star) -> np.ndarray:
    """z = [p_0, h*_0, ..., p_n, h*_n, c]."""
    z = np.empty(2 * p.size + 1)
    z[0:-1:2] = p
    z[1:-1:2] = h_star
    z[-1] = c
    return z


def unpack(z: np.ndarray):
    """(p, c, h*): p and h* per node; c broadcast to the nodes (a read-only view)."""
    p = z[0:-1:2]
    H = z[1:-1:2]
    c = np.broadcast_to(z[-1], p.shape)
    return p, c, H


@dataclass(frozen=True)
class System:
    """The discrete fixed-load problem on one mesh at one parameter point: what Newton and
    continuation solve. ``at(params)`` and ``on(x)`` give the same system elsewhere.

    ``ends`` holds what the far-field closure computes from the domain's ends and the
    pattern alone (:class:`softlube.numerics.models.far_field.EndTerms`), for a model whose
    rows run compiled (:func:`compiled`; None otherwise): computed when the system is built,
    shared by the systems of :meth:`at` while the pattern is unchanged."""

    mesh: Mesh
    params: Params
    model: Model = FULL_SOMMERFELD
    ends: far_field.EndTerms | None = field(default=None, compare=False, repr=False)

    def __post_init__(self):
        if self.ends is None and compiled(self.model):
            x = self.mesh.x
            object.__setattr__(self, "ends", far_field.end_terms(x[0], x[-1], self.params))

    @classmethod
    def build(cls, x, params: Params, model: Model = FULL_SOMMERFELD) -> System:
        return cls(make_mesh(x, params, model), params, model)

    def at(self, params: Params) -> System:
        """The same mesh nodes at other parameters (the surface and the end terms are
        re-evaluated when the pattern changes; they do not depend on lam)."""
        p0 = self.params
        if (params.alpha, params.beta, params.phase) == (p0.alpha, p0.beta, p0.phase):
            return System(self.mesh, params, self.model, self.ends)
        return System.build(self.mesh.x, params, self.model)

    def on(self, x) -> System:
        """The same parameters on other nodes."""
        return System.build(x, self.params, self.model)

    def residual(self, z, jacobian: bool = True):
        """(r, J): residual, shape like z, and the bordered Jacobian (None if not asked)."""
        ev = evaluate(self.mesh, z, self.params, self.model, self.ends)
        return ev.r, (jacobian_of(ev) if jacobian else None)

    def admissible(self, z) -> bool:
        """h above the model's film floor (h > 0) at every node and Hermite midpoint."""
        floor = self.model.film_floor(self.params)
        return bool(min_film(self.mesh, z, self.params, self.model) > floor)

    def trial(self, z):
        """(r, state) at z if z is admissible (:meth:`admissible`), else (None, None);
        ``jacobian(state)`` is the Jacobian there without re-evaluating."""
        ev = evaluate(self.mesh, z, self.params, self.model, self.ends)
        if not ev.h_min > self.model.film_floor(self.params):
            return None, None
        return ev.r, ev

    @staticmethod
    def jacobian(state) -> Jacobian:
        """The Jacobian at the point of a :meth:`trial` state."""
        return jacobian_of(state)

    @staticmethod
    def solve(J: Jacobian, rhs):
        """J^-1 rhs by the bordered tridiagonal solve (LinAlgError if singular)."""
        return solve_linear(J, rhs)

    @staticmethod
    def step_size(dz, z) -> float:
        """Scaled size of a Newton step: the largest of |dp|/max|p|, |dc|/max(1, |c|) and
        |dh*|/h*."""
        sp = max(np.abs(z[0:-1:2]).max(), 1e-300)
        return max(
            np.abs(dz[0:-1:2]).max() / sp,
            abs(dz[-1]) / max(1.0, abs(z[-1])),
            np.abs(dz[1:-1:2]).max() / max(abs(z[1]), 1e-300),
        )


def residual_and_jacobian(
    mesh: Mesh, z: np.ndarray, params: Params, jacobian: bool = True, model: Model = FULL_SOMMERFELD
):
    """Residual r(z), shape (2n+3,) ordered like z (core rows, then the load), and the
    bordered :class:`~softlube.numerics.discretisation.bordered.Jacobian` (None when
    ``jacobian`` is False): :meth:`System.residual` of the system on ``mesh``."""
    return System(mesh, params, model).residual(z, jacobian)


@dataclass(frozen=True)
class Evaluation:
    """The residual at z and what its Jacobian is assembled from (the interval values, the
    far-field tails' partials), so that Newton's line search, which needs r and h > 0 at a
    trial point, and the Jacobian at the accepted point share one evaluation. ``v`` is None
    for a compiled evaluation (its Jacobian is computed from ``z`` in one compiled pass)."""

    mesh: Mesh
    r: np.ndarray
    h_min: float
    v: dict | None
    tails: tuple
    z: np.ndarray | None = None
    lam: float = float("nan")


def compiled(model: Model) -> bool:
    """True when the model's film and flux laws and far-field closure are the full-Sommerfeld
    ones, for which the rows and their Jacobian run in the compiled loops of :mod:`softlube.numerics.discretisation.kernels`
    and the end tails come from :func:`softlube.numerics.models.far_field.end_tails`."""
    return (
        model.film is full_sommerfeld.film
        and model.flux is full_sommerfeld.flux
        and model.pressure_tail is far_field.pressure_tail
        and model.load_tail is far_field.load_tail
    )


def evaluate(
    mesh: Mesh,
    z: np.ndarray,
    params: Params,
    model: Model = FULL_SOMMERFELD,
    ends: far_field.EndTerms | None = None,
):
    """The residual r(z) and the smallest film over nodes and Hermite midpoints, as an
    :class:`Evaluation` (:func:`jacobian_of` assembles the Jacobian from it). The
    full-Sommerfeld rows run compiled (:func:`softlube.numerics.discretisation.kernels.hs_rows`,
    the same floating-point operations as :func:`evaluate_arrays`, which serves any other
    model), with the far-field end terms ``ends`` of the domain and pattern (computed here
    when not given)."""
    if not compiled(model):
        return evaluate_arrays(mesh, z, params, model)
    if ends is None:
        ends = far_field.end_terms(mesh.x[0], mesh.x[-1], params)
    lam = params.lam
    z = np.ascontiguousarray(z, dtype=float)
    n = mesh.d.size
    cc = z[-1]
    r = np.empty(2 * n + 3)
    h_min, qsum = kernels.hs_rows(mesh.d, mesh.g, mesh.gm, z, lam, r, np.empty(n))
    with np.errstate(all="ignore"):
        (T0, T0c, T0h), (Tn, Tnc, Tnh), (W, Wc, Wh) = far_field.end_tails(
            ends, cc, z[1], z[-2], params
        )
        r[0] = z[0] - T0
        r[2 * n + 1] = z[-3] - Tn
        r[-1] = qsum + W - model.load
    return Evaluation(
        mesh=mesh,
        r=r,
        h_min=float(h_min),
        v=None,
        tails=(T0c, T0h, Tnc, Tnh, Wc, Wh),
        z=z,
        lam=lam,
    )


def evaluate_arrays(mesh: Mesh, z: np.ndarray, params: Params, model: Model = FULL_SOMMERFELD):
    """:func:`evaluate` by numpy array expressions over the model's film and flux laws."""
    p, H = z[0:-1:2], z[1:-1:2]  # unpack without the broadcast view of c (a hot path)
    cc = z[-1]
    nn = p.size
    n = nn - 1
    with np.errstate(all="ignore"):  # an inadmissible trial (h <= 0) is refused by h_min
        v = interval_values(mesh, p, np.full(nn, cc), H, params, model)
        FL, FR, Fm = v["FL"], v["FR"], v["Fm"]
        h_min = min(v["hL"].min(), v["hR"].min(), v["hm"].min())
        r = np.empty(2 * nn + 1)
        x0, xn = mesh.x[0], mesh.x[-1]
        T0, T0c, T0h = model.pressure_tail(x0, cc, H[0], params)
        Tn, Tnc, Tnh = model.pressure_tail(xn, cc, H[-1], params)
        W, Wc, Wh = model.load_tail(x0, xn, cc, H[-1], params)
        Q = hermite_load(mesh.d, p, FL, FR)
        r[0] = p[0] - T0
        r[1 : 2 * n + 1 : 2] = p[1:] - p[:-1] - simpson(mesh.d, FL, Fm, FR)
        r[2 : 2 * n + 2 : 2] = H[1:] - H[:-1]
        r[2 * n + 1] = p[-1] - Tn
        r[-1] = Q.sum() + W - model.load
    return Evaluation(mesh=mesh, r=r, h_min=float(h_min), v=v, tails=(T0c, T0h, Tnc, Tnh, Wc, Wh))


def jacobian_of(ev: Evaluation) -> Jacobian:
    """The bordered Jacobian at the point of the evaluation ``ev`` (compiled,
    :func:`softlube.numerics.discretisation.kernels.hs_jacobian`, for a compiled evaluation; else :func:`jacobian_arrays`)."""
    if ev.v is not None:
        return jacobian_arrays(ev)
    mesh = ev.mesh
    T0c, T0h, Tnc, Tnh, Wc, Wh = ev.tails
    n = mesh.d.size
    N = 2 * n + 2
    dl, dd, du = np.empty(N - 1), np.empty(N), np.empty(N - 1)
    b, l = np.empty(N), np.empty(N)
    qc = kernels.hs_jacobian(mesh.d, mesh.g, mesh.gm, ev.z, ev.lam, dl, dd, du, b, l, np.empty(n))
    dd[N - 1] = -Tnh
    dl[N - 2] = 1.0
    du[0] = -T0h
    b[0] = -T0c
    b[N - 1] = -Tnc
    l[N - 1] = 0.0 + Wh
    return Jacobian(dl=dl, dd=dd, du=du, b=b, l=l, d=float(qc + Wc))


def jacobian_arrays(ev: Evaluation) -> Jacobian:
    """:func:`jacobian_of` by numpy array expressions from the interval values ``ev.v``."""
    mesh, v = ev.mesh, ev.v
    T0c, T0h, Tnc, Tnh, Wc, Wh = ev.tails
    d = mesh.d
    n = d.size
    nn = n + 1
    FhL, FhR, Fhm = v["FhL"], v["FhR"], v["Fhm"]
    FHL, FHR, FHm = v["FHL"], v["FHR"], v["FHm"]
    pm_pi = 0.5 + d * FhL / 8.0
    pm_pj = 0.5 - d * FhR / 8.0
    pm_c = d * (-FhL + FhR) / 8.0
    pm_H = d * (FHL - FHR) / 8.0
    Fm_pi = Fhm * pm_pi
    Fm_pj = Fhm * pm_pj
    Fm_c = Fhm * (pm_c - 1.0)
    Fm_H = Fhm * pm_H + FHm
    E1_pi = -1.0 - d * (FhL + 4.0 * Fm_pi) / 6.0
    E1_pj = 1.0 - d * (4.0 * Fm_pj + FhR) / 6.0
    E1_c = -d * (-FhL + 4.0 * Fm_c - FhR) / 6.0
    E1_H = -d * (FHL + 4.0 * Fm_H + FHR) / 6.0
    d2 = d * d / 12.0
    Q_pi = 0.5 * d + d2 * FhL
    Q_pj = 0.5 * d - d2 * FhR
    Q_c = d2 * (-FhL + FhR)
    Q_H = d2 * (FHL - FHR)

    N = 2 * nn
    dd = np.zeros(N)
    dd[0] = 1.0
    dd[1 : 2 * n + 1 : 2] = E1_H
    dd[N - 1] = -Tnh
    dl = np.empty(N - 1)
    dl[0 : 2 * n : 2] = E1_pi
    dl[1 : 2 * n : 2] = -1.0
    dl[N - 2] = 1.0
    du = np.empty(N - 1)
    du[0] = -T0h
    du[1 : 2 * n : 2] = E1_pj
    du[2 : 2 * n + 1 : 2] = 1.0
    b = np.zeros(N)
    b[0] = -T0c
    b[1 : 2 * n + 1 : 2] = E1_c
    b[N - 1] = -Tnc
    l = np.zeros(N)
    l[0:-2:2] += Q_pi
    l[2::2] += Q_pj
    l[1:-2:2] += Q_H
    l[N - 1] += Wh
    return Jacobian(dl=dl, dd=dd, du=du, b=b, l=l, d=float(Q_c.sum() + Wc))
