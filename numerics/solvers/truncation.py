"""A-posteriori estimate of the far-field truncation error of a converged solution.

The full problem (lam, alpha, beta as in :mod:`softlube.numerics.params`)

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,

is solved on [x_0, x_n] (|x| <= X) and closed by the far-field series of
:mod:`softlube.numerics.models.far_field`: p(x_0) = T(x_0), p(x_n) = T(x_n) and the load and drag tails.
The series' neglected terms make c, h* and mu depend on X. This module measures that
dependence instead of assuming it away: it re-solves the same discrete problem on the
converged mesh extended to |x| <= w X for w = 1.5 and 2 (the interior nodes, hence the
interior mesh error, are shared; the new far-field nodes follow the equidistributed
spacing of the mesh's last interval, d ~ |x|^(8/5) since F'''' ~ lam x^-8 there, capped at
0.005 |x| and 12 nodes per pattern period so that their own quadrature error is
negligible), and takes the largest change of (c, h*, mu) as the truncation error of the
original domain:

    err(X) = max_w SAFETY(w) |Q(w X) - Q(X)| / scale,   Q in (c, h*, mu),
    SAFETY(w) = 1/(1 - w^-5),   scale = (max(|c|, h*), h*, mu)

(the solver's relative measures). With err(X) ~ C X^-m, |Q(w X) - Q(X)| = err(X)(1 - w^-m),
so SAFETY covers any m >= 5. The measured rate on the reference panel at tol 1e-10
(``benchmarks/truncation.py``) is m ~ 9 for c and h* without a pattern and 7.5-9 with one,
but with a long pattern the error oscillates like cos(k X + phase) under its envelope: at
lam = 20, alpha = 1, beta = 1 it is 7.1e-10 at x_hat = 20 and 5.0e-10 at x_hat = 30 (mu,
against x_hat = 90), so one comparison (20 against 30) sees only 2e-10. Two widenings
make both comparisons unlucky only when the error at X is far below its envelope. The
estimate tracks the measured truncation error within a factor 0.8-1.8 at x_hat = 10-60 on
the panel and that case, wherever the error is above the far-field quadrature error of the
reference solution (~3e-11 in mu at tol 1e-10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..discretisation.forces import friction
from ..discretisation.hermite_simpson import System, pack, unpack
from ..discretisation.kernels import far_nodes
from ..params import Params
from ..relative_error import relative_errors
from ..settings import DEFAULT_SETTINGS, SolverSettings
from .newton import newton

__all__ = ["ORDER", "WIDENS", "TruncationEstimate", "extension_nodes", "truncation_estimate"]

WIDENS = (1.5, 2.0)  # the comparison domains are |x| <= w X for w in WIDENS
ORDER = 5.0  # SAFETY(w) = 1/(1 - w^-ORDER) covers a truncation error decaying like X^-m, m >= 5
_GRADING = 1.6  # far-field equidistribution: d ~ |F''''|^(-1/5) ~ |x|^(8/5)
EXT_SPACING = 0.005  # largest spacing of the added nodes relative to max(|x|, 1)


@dataclass(frozen=True)
class TruncationEstimate:
    """Estimated relative truncation errors of (c, h*, mu) (``rel_errors``), their max
    (``estimate``) and the Newton iterations the re-solves cost."""

    rel_errors: np.ndarray
    estimate: float
    iterations: int


def extension_nodes(x_end: float, d_last: float, x_far: float, params: Params) -> np.ndarray:
    """Nodes from x_end (excluded) out to x_far > x_end > 0 (included), fine enough that
    their own mesh error (mostly the Simpson error of the drag integrand ~ 2 lam/(3 x^2))
    is negligible against the truncation error being measured."""
    cap_pattern = np.inf if params.beta == 0.0 else params.alpha / 6.0  # 12 per period
    # the loop of thousands of steps compiled (kernels.far_nodes: the same expressions)
    out, d = far_nodes(
        float(x_end), float(d_last), float(x_far), cap_pattern, _GRADING, EXT_SPACING
    )
    if out.size > 1 and x_far - out[-2] < 0.5 * d:  # no sliver at the end
        out = np.delete(out, -2)
    return out


def _scalars(system: System, z):
    return np.array([z[-1], z[1], friction(system.mesh, z, system.params, system.model)])


def truncation_estimate(
    system: System,
    z: np.ndarray,
    *,
    widens: tuple = WIDENS,
    step_tol: float = 1e-11,
    settings: SolverSettings = DEFAULT_SETTINGS,
    stage: str = "truncation estimate",
) -> TruncationEstimate:
    """Estimate the relative far-field truncation error of the converged solution z of
    ``system`` (a :class:`~softlube.numerics.discretisation.hermite_simpson.System` on [x_0, x_n], x_0 < 0 < x_n; see the
    module docstring). The re-solve uses the system's model for the far-field pressure of
    the new nodes and its Newton settings.

    Raises
    ------
    ValueError
        a factor in ``widens`` not > 1, or a mesh that does not straddle x = 0.
    ConvergenceError
        The re-solve on the wider domain did not converge.
    """
    if not (len(widens) > 0 and all(w > 1.0 for w in widens)):
        raise ValueError(f"widens must be factors > 1, got {widens!r}")
    x = system.mesh.x
    if not (x[0] < 0.0 < x[-1]):
        raise ValueError(f"the mesh must straddle x = 0, got [{x[0]:g}, {x[-1]:g}]")
    params, tail = system.params, system.model.pressure_tail
    p, c, H = unpack(z)
    cc, HH = float(c[0]), float(H[0])
    q = _scalars(system, z)
    rel = np.zeros(3)
    iterations = 0
    for w in widens:
        right = extension_nodes(x[-1], x[-1] - x[-2], w * x[-1], params)
        left = -extension_nodes(-x[0], x[1] - x[0], -w * x[0], params)[::-1]
        xw = np.concatenate([left, x, right])
        # the far-field series on the added nodes, evaluated on the arrays at once
        pw = np.concatenate(
            [
                np.atleast_1d(tail(left, cc, HH, params)[0]),
                p,
                np.atleast_1d(tail(right, cc, HH, params)[0]),
            ]
        )
        wide = system.on(xw)
        res = newton(wide, pack(pw, cc, HH), step_tol=step_tol, stage=stage, settings=settings)
        iterations += res.iterations
        safety = 1.0 / (1.0 - w**-ORDER)
        rel = np.maximum(rel, safety * relative_errors(q, _scalars(wide, res.z)))
    return TruncationEstimate(rel_errors=rel, estimate=float(rel.max()), iterations=iterations)
