"""Semismooth (generalised) Newton on the discrete cavitation system.

The Fischer-Burmeister rows are piecewise smooth; Newton uses an element of their
generalised Jacobian (:func:`softlube.numerics.models.cavitation.fischer_burmeister`) and
converges locally superlinearly (Qi-Sun semismooth Newton). Steps are cut so that the film
stays positive and the max-norm residual decreases. Convergence is declared on the scaled
step (or at the residual floor). The meshes these states live on and their transfer are
:mod:`softlube.numerics.discretisation.cavitation_meshes`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sps

from ..discretisation.cavitation_rows import (
    CavJacobian,
    interval_state,
    midpoint_pressure_partials,
    min_film,
    residual_and_jacobian,
    solve_linear,
    unpack,
)
from ..discretisation.mesh import Mesh
from ..models.cavitation import cavity_indicator
from ..params import Params
from ..settings import DEFAULT_SETTINGS, CavitationSettings, SolverSettings
from .newton import newton as damped_newton

__all__ = ["CavProblem", "CavSystem", "corner_branches", "newton", "semismooth_settings"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class CavProblem:
    """One fixed-parameter discrete problem: parameters, cavitation pressure, FB scale, and
    the smoothing eps of the Fischer-Burmeister rows (0: exact), applied at the nodes and
    midpoints with |x| <= x_smooth only (outside, near the ambient far field where
    p -> 0 = p_cav, a smoothed row would cavitate the inlet film)."""

    params: Params
    p_cav: float
    P_s: float
    eps: float = 0.0
    x_smooth: float = 0.0
    cavity_weight: float | np.ndarray = 1.0

    def residual(self, mesh, z, jacobian=True):
        sm = None
        if self.eps > 0.0:
            sm = (
                self.eps * (np.abs(mesh.x) <= self.x_smooth),
                self.eps * (np.abs(mesh.xm) <= self.x_smooth),
            )
        return residual_and_jacobian(
            mesh,
            z,
            self.params,
            self.p_cav,
            self.P_s,
            jacobian,
            smoothing=sm,
            cavity_weight=self.cavity_weight,
        )


def _scaled_step(dz, z):
    dp, dth, dH, dm, dc = unpack(dz)
    p, _, H, _, c = unpack(z)
    return max(
        np.abs(dp).max() / max(np.abs(p).max(), 1e-300),
        np.abs(dth).max(),
        np.abs(dm).max() if dm.size else 0.0,
        abs(dc) / max(1.0, abs(c)),
        np.abs(dH).max() / max(abs(H[0]), 1e-300),
    )


@dataclass(frozen=True)
class CavSystem:
    """The discrete cavitation problem on one mesh, in the form the generic Newton of
    :mod:`softlube.numerics.solvers.newton` solves (residual, admissible, solve, step_size, params); the Jacobian it
    hands over is the generalised (semismooth) one of the Fischer-Burmeister rows."""

    mesh: Mesh
    prob: CavProblem
    #: the corner rule of :meth:`solve` on (the target's refinement; the continuation path
    #: keeps the plain semismooth steps)
    corners: bool = False
    #: |(a, b)| below which a midpoint's Fischer-Burmeister arguments are at the corner
    corner_radius: float = CavitationSettings.corner_radius

    @property
    def params(self) -> Params:
        return self.prob.params

    def residual(self, z, jacobian=True):
        r, J = self.prob.residual(self.mesh, z, jacobian)
        return r, (None if J is None else _Linearisation(J, z))

    def admissible(self, z) -> bool:
        return bool(min_film(self.mesh, z, self.prob.params.lam) > 0.0)

    def solve(self, lin, rhs):
        """The Newton step J dz = rhs; at the exact rows (eps = 0) re-solved with the
        corner rows of :func:`corner_branches` on their branch when there are any (with
        ``corners`` on only)."""
        dz = solve_linear(lin.J, rhs)
        if self.prob.eps > 0.0 or not self.corners:
            return dz
        fix = corner_branches(self.mesh, self.prob, lin.z, dz, self.corner_radius)
        if fix is None:
            return dz
        rows, A_rows, b_rows, rhs_rows = fix
        keep = np.ones(rhs.size - 1)
        keep[rows] = 0.0
        A = (sps.diags(keep) @ lin.J.A + A_rows).tocsc()
        b = lin.J.b * keep + b_rows
        rhs2 = rhs.copy()
        rhs2[rows] = rhs_rows
        log.debug("semismooth step: %d Fischer-Burmeister corner rows on a branch", rows.size)
        return solve_linear(CavJacobian(A=A, b=b, l=lin.J.l, d=lin.J.d), rhs2)

    @staticmethod
    def step_size(dz, z) -> float:
        """The scaled step (Newton's ``residual_floor`` stops it at rounding level)."""
        return _scaled_step(dz, z)


@dataclass(frozen=True)
class _Linearisation:
    """The Jacobian J at the state z (the corner rule of :meth:`CavSystem.solve` reads z)."""

    J: CavJacobian
    z: np.ndarray


def corner_branches(
    mesh: Mesh,
    prob: CavProblem,
    z: np.ndarray,
    dz: np.ndarray,
    radius: float = CavitationSettings.corner_radius,
):
    """The exact midpoint rows phi(a, b) = a + b - sqrt(a^2 + b^2) = 0, a = (p_m - p_cav)/P_s,
    b = 1 - m (w_i = 0: the plain Fischer-Burmeister row), whose linearisation the Newton
    step dz leaves: r = |(a, b)| < ``radius`` and |(da, db)| > r. phi is positively
    homogeneous of degree 1 with its kink at the corner a = b = 0, so its linearisation at z
    holds over a distance ~r only; a step that needs to
    go further (the solution on the other branch, far from the corner) was cut by the line
    search to ~r per iteration: the midpoint of an exit rupture interval at lam = 3572 ..
    8945 sat at (a, b) ~ (1e-9, 1e-9) while the solution had (0, 3.4e-5), and the iterates
    crept along the kink (t ~ 2e-4, residual 1e-9 for 60 iterations, numerics/NOTES.md).
    Each such row is put on the branch of the smaller of its predicted arguments, as in
    Newton on min(a, b) = 0 (primal-dual active set): a = 0 (cavitated, p_m = p_cav) if
    a + da < b + db, else b = 0 (full film, m = 1); the row then reads a + a'(z) dz = 0 or
    b + b'(z) dz = 0. Returns (rows, their sparse core
    rows, border entries, right-hand sides) or None when no row is at a corner."""
    lam = prob.params.lam
    _, th, _, m, _ = unpack(z)
    v = interval_state(mesh, z, lam)
    d = mesh.d
    a, b = (v["pm"] - prob.p_cav) / prob.P_s, 1.0 - m
    if np.isscalar(prob.cavity_weight):
        s = cavity_indicator(th)[0]
        w = prob.cavity_weight * s[:-1] * (1.0 - s[1:])
    else:
        w = np.asarray(prob.cavity_weight)
    dp, dth, dH, dm, dc = unpack(dz)
    cols, pm_c = midpoint_pressure_partials(d, v)
    step = (
        (cols[0] * dp[:-1] + cols[1] * dth[:-1] + cols[2] * dH[:-1] + cols[4] * dp[1:])
        + cols[5] * dth[1:]
        + pm_c * dc
    )
    da, db = step / prob.P_s, -dm
    rad = np.hypot(a, b)
    hit = np.flatnonzero((rad < radius) & (np.hypot(da, db) > rad) & (w == 0.0))
    if hit.size == 0:
        return None
    cav = (a + da)[hit] < (b + db)[hit]
    log.debug(
        "corner rows at x = %s: |(a, b)| = %s, step %s, on a = 0: %s",
        mesh.xm[hit],
        rad[hit],
        np.hypot(da, db)[hit],
        cav,
    )
    rows = 3 + 4 * hit
    n_core = z.size - 1
    ri, ci, vi = [], [], []
    for k, val in cols.items():  # a = 0: the partials of (p_m - p_cav)/P_s
        ri.append(rows[cav])
        ci.append(4 * hit[cav] + k)
        vi.append(val[hit[cav]] / prob.P_s)
    ri.append(rows[~cav])  # b = 0: the partial of 1 - m
    ci.append(4 * hit[~cav] + 3)
    vi.append(-np.ones(int((~cav).sum())))
    A_rows = sps.csc_matrix(
        (np.concatenate(vi), (np.concatenate(ri), np.concatenate(ci))), shape=(n_core, n_core)
    )
    b_rows = np.zeros(n_core)
    b_rows[rows[cav]] = pm_c[hit[cav]] / prob.P_s
    rhs_rows = np.where(cav, -a[hit], -b[hit])
    return rows, A_rows, b_rows, rhs_rows


def semismooth_settings(settings: SolverSettings) -> SolverSettings:
    """The caller's settings with the semismooth line search of ``settings.cavitation``: a
    weaker sufficient decrease and deeper cuts than the smooth model's (a generalised
    Jacobian is only locally a descent direction near the switching points)."""
    cav = settings.cavitation
    return replace(
        settings,
        line_search_decrease=cav.line_search_decrease,
        line_search_min=cav.line_search_min,
        line_search_floor=cav.line_search_floor,
    )


def newton(
    mesh: Mesh,
    z0: np.ndarray,
    prob: CavProblem,
    *,
    step_tol: float = 1e-11,
    max_iter: int = 40,
    stage: str = "newton",
    corners: bool = False,
    settings: SolverSettings = DEFAULT_SETTINGS,
):
    """Semismooth Newton: the generic damped Newton (:func:`softlube.numerics.solvers.newton.newton`) on
    :class:`CavSystem` (``corners``: its corner rule on), with the line search of
    :func:`semismooth_settings` and the residual floor ``settings.cavitation.residual_floor``
    max(1, P_s); returns (z, iterations). ConvergenceError on failure."""
    cav = settings.cavitation
    res = damped_newton(
        CavSystem(mesh, prob, corners, cav.corner_radius),
        z0,
        step_tol=step_tol,
        max_iter=max_iter,
        stage=stage,
        settings=semismooth_settings(settings),
        residual_floor=cav.residual_floor * max(1.0, prob.P_s),
    )
    return res.z, res.iterations
