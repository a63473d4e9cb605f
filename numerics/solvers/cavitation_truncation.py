"""The far-field truncation estimate of the cavitation model (the strategy's truncation
hook): the exact state re-solved on wider domains whose added nodes take the far-field
series, as :mod:`softlube.numerics.solvers.truncation` does for the full model."""

from __future__ import annotations

import numpy as np

from ..discretisation import cavitation_forces
from ..discretisation.cavitation_rows import pack, unpack
from ..discretisation.mesh import make_mesh
from ..models.far_field import pressure_tail
from ..params import Params
from ..relative_error import relative_errors
from .cavitation_context import CavitationContext, exact_on
from .truncation import ORDER, WIDENS, TruncationEstimate, extension_nodes

__all__ = ["far_field_extension", "truncation"]


def far_field_extension(m, z, params: Params, p_cav: float, left, right):
    """The state z on its mesh extended by the nodes ``left`` (< x_0) and ``right`` (> x_n),
    which take the far-field series: p = T(x) on the left (full film), p = max(T(x), p_cav)
    on the right with theta = h*/h where T < p_cav (the cavity's Couette flux); (mesh, z)."""
    p, th, H, mm, c = unpack(z)
    Hs = float(H[0])
    x_w = np.concatenate([left, m.x, right])
    mw = make_mesh(x_w, params)
    nl, nr = left.size, right.size
    p_l = np.atleast_1d(pressure_tail(left, c, Hs, params)[0])
    p_r = np.maximum(np.atleast_1d(pressure_tail(right, c, Hs, params)[0]), p_cav)
    th_r = np.where(p_r > p_cav, 1.0, np.minimum(Hs / (p_r + mw.g[-nr:] - c), 1.0))
    xm_r = mw.xm[-nr:]
    pm_r = np.maximum(np.atleast_1d(pressure_tail(xm_r, c, Hs, params)[0]), p_cav)
    m_r = np.where(pm_r > p_cav, 1.0, np.minimum(Hs / (pm_r + mw.gm[-nr:] - c), 1.0))
    zw = pack(
        np.concatenate([p_l, p, p_r]),
        np.concatenate([np.ones(nl), th, th_r]),
        np.full(x_w.size, Hs),
        np.concatenate([np.ones(nl), mm, m_r]),
        c,
    )
    return mw, zw


def truncation(path: CavitationContext, m, z, params: Params, step_tol: float):
    """The far-field truncation estimate of :mod:`softlube.numerics.solvers.truncation` for
    the cavitation model: the exact state re-solved on the mesh extended to |x| <= w X
    (w in WIDENS; :func:`far_field_extension`), err(X) = max_w |Q(wX) - Q(X)|/(1 - w^-5)."""
    x = m.x
    q = cavitation_forces.scalars(m, z, params, path.p_cav, path.p_rounding)
    rel = np.zeros(3)
    it0 = path.iterations
    for w in WIDENS:
        right = extension_nodes(x[-1], x[-1] - x[-2], w * x[-1], params)
        left = -extension_nodes(-x[0], x[1] - x[0], -w * x[0], params)[::-1]
        mw, zw = far_field_extension(m, z, params, path.p_cav, left, right)
        mw, zw = exact_on(path, mw, zw, params, "cavitation truncation estimate", step_tol)
        q_w = cavitation_forces.scalars(mw, zw, params, path.p_cav, path.p_rounding)
        rel = np.maximum(rel, relative_errors(q, q_w) / (1.0 - w**-ORDER))
    spent, path.iterations = path.iterations - it0, it0  # the strategy counts them
    return TruncationEstimate(rel_errors=rel, estimate=float(rel.max()), iterations=spent)
