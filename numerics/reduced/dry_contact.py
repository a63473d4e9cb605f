"""Dry (lam -> 0) contact of the patterned cylinder on a thin Winkler coating.

In the dry limit the film vanishes wherever the bodies touch (h = 0 there), so the
dimensionless pressure is given pointwise (docs/design.md section 1, "Dry contact"):

    p(x) = max(0, f(x)),     f(x) = c - x^2 - (beta/2) cos(pi x/alpha + phase),

with the penetration depth c fixed by the load balance  int p dx = 4/3.
Scaling: x in units of ell = (3 L R K / 2)^(1/3) (the smooth dry half-contact), p in units of
3L/(4 ell), c in units of ell^2/(2R); alpha = a/ell, beta = 2 R b/ell^2. Smooth case beta = 0:
c = 1 and p = 1 - x^2 on [-1, 1].

Algorithm (exact up to floating-point rounding)
-----------------------------------------------
1. The extrema of f do not depend on c. They are the sign changes of

       f'(x) = g(x) = -2x + (pi beta/(2 alpha)) sin(pi x/alpha + phase),

   and g is monotone between consecutive zeros of
   g'(x) = -2 + (pi^2 beta/(2 alpha^2)) cos(pi x/alpha + phase), which are known in closed form
   (cos(pi x/alpha + phase) = 4 alpha^2/(pi^2 beta), two per period 2 alpha). Each monotone
   piece of g therefore holds at most one zero of g: a sign change brackets it exactly.
2. For a given c, f is monotone between consecutive extrema, so each sign change of f between
   them brackets exactly one patch end. A crest that pokes above zero by any representable
   amount yields a patch, and no other patch can appear.
3. Patch integrals are closed form; the load W(c) = sum of patch integrals is continuous and
   increasing (W'(c) = total contact width). Bounding f between c -+ |beta|/2 - x^2 gives
   1 - |beta|/2 <= c <= 1 + |beta|/2, a guaranteed bracket for brentq on W(c) = 4/3.

All roots (steps 1 and 2) are found by one bracketed, safeguarded Newton-bisection iteration
(``rtsafe``) vectorised over all brackets at once, to ~1e-15 relative in x; brentq solves the
scalar load balance. Cost per load evaluation is O(x_max/alpha) array work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..models.model import LOAD
from ..params import check_finite, check_positive, reduce_phase
from .bracketed_roots import sign_change_roots

__all__ = ["DRY_LOAD", "DryContact", "dry_contact"]

#: The dimensionless load int p dx of every solution (the models' LOAD).
DRY_LOAD = LOAD

# refuse problems whose contact zone holds more pattern extrema: memory grows with them (the
# output grid has 16 points per extremum): peak RSS of `softlube dry` measured 0.22 / 0.39 /
# 1.10 GB at 1.4e4 / 1.4e5 / 1.4e6 extrema (alpha = 1e-4, 1e-5, 2e-6, beta = 1), so this bound
# keeps it below ~1.5 GB (2e7 extrema took 8.75 GB)
_MAX_EXTREMA = 2_000_000
_C_MARGIN = 1e-3  # widen the provable c bracket so its ends are strict
_PTS_PER_PERIOD = 32  # output grid: uniform spacing alpha/16 ...
_PTS_PER_PATCH = 21  # ... plus this many points across every patch (ends included)
_MIN_GRID = 801


# --------------------------------------------------------------------------------------------
# the gap function and its derivatives
# --------------------------------------------------------------------------------------------
def _f(x, c, alpha, beta, phase):
    """f(x) = c - x^2 - (beta/2) cos(pi x/alpha + phase); p = max(0, f)."""
    x = np.asarray(x, dtype=float)
    return c - x * x - 0.5 * beta * np.cos((np.pi / alpha) * x + phase)


def _df(x, alpha, beta, phase):
    """f'(x) = -2x + (pi beta/(2 alpha)) sin(pi x/alpha + phase)."""
    k = np.pi / alpha
    return -2.0 * x + 0.5 * beta * k * np.sin(k * x + phase)


def _d2f(x, alpha, beta, phase):
    """f''(x) = -2 + (pi^2 beta/(2 alpha^2)) cos(pi x/alpha + phase)."""
    k = np.pi / alpha
    return -2.0 + 0.5 * beta * k * k * np.cos(k * x + phase)


# --------------------------------------------------------------------------------------------
# the steps of the algorithm
# --------------------------------------------------------------------------------------------
def _extrema(alpha, beta, phase, x_max):
    """All local extrema of f in (-x_max, x_max): the sign changes of f' (independent of c).

    Returns
    -------
    nodes : ndarray, shape (m + 2,)
        ``[-x_max, x_1, ..., x_m, x_max]``, sorted; f is monotone between consecutive nodes.
    """
    k = math.pi / alpha
    th_lo, th_hi = -k * x_max + phase, k * x_max + phase
    n_est = (th_hi - th_lo) / math.pi  # zeros of f'' in the window: two per period
    if n_est > _MAX_EXTREMA:
        raise ValueError(
            f"alpha must be >= {alpha * n_est / _MAX_EXTREMA:.2g} at beta={beta!r} (the contact "
            f"zone may hold at most {_MAX_EXTREMA:.0e} pattern extrema, about 1.5 GB of memory), "
            f"got alpha={alpha!r} (~{n_est:.1e} extrema)"
        )
    # zeros of f'' = g': cos(theta) = kappa, kappa = 4 alpha^2/(pi^2 beta)
    kappa = 4.0 * alpha * alpha / (math.pi * math.pi * beta)
    if abs(kappa) < 1.0:
        s = math.acos(kappa)
        two_pi = 2.0 * math.pi
        j = np.arange(math.floor((th_lo - s) / two_pi) - 1, math.ceil((th_hi + s) / two_pi) + 2)
        th = np.concatenate((two_pi * j + s, two_pi * j - s))
        xs = (th - phase) / k
        xs = np.sort(xs[(xs > -x_max) & (xs < x_max)])
    else:  # |kappa| >= 1: f'' <= 0 everywhere, f is concave, f' decreasing
        xs = np.empty(0)
    g_nodes = np.concatenate(([-x_max], xs, [x_max]))

    def fun(x):
        return _df(x, alpha, beta, phase), _d2f(x, alpha, beta, phase)

    crit, _ = sign_change_roots(g_nodes, _df(g_nodes, alpha, beta, phase), fun, x_max)
    crit = np.unique(crit[(crit > -x_max) & (crit < x_max)])
    return np.concatenate(([-x_max], crit, [x_max]))


def _patches(c, nodes, alpha, beta, phase):
    """Contact patches {f > 0} for a given c.

    Parameters
    ----------
    nodes : ndarray
        From `_extrema`; f(nodes[0]) and f(nodes[-1]) must be negative.

    Returns
    -------
    left, right : ndarray, shape (n,)
        Patch ends, sorted, ``left[i] < right[i] <= left[i + 1]``.
    """
    x_max = float(nodes[-1])

    def fun(x):
        return _f(x, c, alpha, beta, phase), _df(x, alpha, beta, phase)

    values = _f(nodes, c, alpha, beta, phase)
    if not (values[0] < 0.0 and values[-1] < 0.0):
        raise RuntimeError(f"dry contact: window +-{x_max} too small for c={c!r}")
    roots, rising = sign_change_roots(nodes, values, fun, x_max)
    left, right = roots[rising], roots[~rising]
    if left.size != right.size or not np.all(rising[0::2]) or np.any(rising[1::2]):
        raise RuntimeError("dry contact: patch ends do not alternate (internal error)")
    return left, right


def _load(c, left, right, alpha, beta, phase):
    """W(c) = sum over patches of int_a^b f dx, in closed form.

    int_a^b f dx = c (b - a) - (b^3 - a^3)/3
                   - (beta/2)(alpha/pi) [sin(pi b/alpha + phase) - sin(pi a/alpha + phase)],

    evaluated as w [c - (3 s^2 + w^2)/12] - (beta alpha/pi) cos(pi s/(2 alpha) + phase)
    sin(pi w/(2 alpha)) with w = b - a, s = a + b, so every term is O(w) without cancellation.
    """
    w = right - left
    s = right + left
    k = math.pi / alpha
    cubic = w * (3.0 * s * s + w * w) / 12.0
    trig = (beta / k) * np.cos(0.5 * k * s + phase) * np.sin(0.5 * k * w)
    return float(np.sum(c * w - cubic - trig))


def _output_grid(c, beta, alpha, left, right):
    """Plotting grid over [-1.1 X, 1.1 X], X = sqrt(c + |beta|/2): uniform (32 points per
    pattern period when beta != 0) plus 21 points across each patch, ends included."""
    half = 1.1 * math.sqrt(c + 0.5 * abs(beta))
    n = _MIN_GRID
    if beta != 0.0:
        n = max(n, math.ceil(2.0 * half / (2.0 * alpha / _PTS_PER_PERIOD)) + 1)
    t = np.linspace(0.0, 1.0, _PTS_PER_PATCH)
    per_patch = (left[:, None] + (right - left)[:, None] * t[None, :]).ravel()
    return np.unique(np.concatenate((np.linspace(-half, half, n), per_patch)))


# --------------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class DryContact:
    """The dry (lam -> 0) contact: p(x) = max(0, c - x^2 - (beta/2) cos(pi x/alpha + phase)).

    Units: x in ell, p in 3L/(4 ell), c in ell^2/(2R) (see module docstring).

    Attributes
    ----------
    alpha, beta, phase : float
        Pattern half-wavelength a/ell, amplitude 2Rb/ell^2 and phase (as given).
    c : float
        Penetration depth, fixed by int p dx = 4/3.
    patches : tuple of (float, float)
        Contact patches (x_left, x_right), sorted; p > 0 exactly inside them.
    n_patches : int
        Number of patches.
    mean_patch_width : float
        Mean full width x_right - x_left of the patches (the paper's ell_f).
    total_contact_width : float
        Sum of the patch widths (= dW/dc, the contact's compliance in c).
    load : float
        int p dx of the returned c, in closed form (4/3 to ~1e-15 after the Newton polish;
        at worst tol * max(1, |c|) * total_contact_width).
    iterations : int
        brentq iterations of the load balance (0 for beta == 0, which is exact).
    x, p : ndarray
        Read-only plotting grid over [-1.1 X, 1.1 X], X = sqrt(c + |beta|/2) (outside |x| <= X
        p is zero), at least 32 points per pattern period and 21 per patch (ends included),
        with p evaluated exactly by the formula.
    """

    alpha: float
    beta: float
    phase: float
    c: float
    patches: tuple
    n_patches: int
    mean_patch_width: float
    total_contact_width: float
    load: float
    iterations: int
    x: np.ndarray = field(repr=False, compare=False)
    p: np.ndarray = field(repr=False, compare=False)

    def pressure(self, x):
        """Exact p(x) = max(0, c - x^2 - (beta/2) cos(pi x/alpha + phase)).

        Parameters
        ----------
        x : float or array_like
            Positions in units of ell.

        Returns
        -------
        p : float or ndarray, shape of ``x``
            Pressure in units of 3L/(4 ell).
        """
        p = np.maximum(0.0, _f(x, self.c, self.alpha, self.beta, self.phase))
        return float(p) if p.ndim == 0 else p

    def to_dict(self) -> dict:
        """JSON-serialisable summary: parameters, model, method, scalars and patches (no arrays)."""
        return {
            "model": "dry",
            "method": "exact patches (closed-form integrals) + brentq on c",
            "alpha": self.alpha,
            "beta": self.beta,
            "phase": self.phase,
            "c": self.c,
            "n_patches": self.n_patches,
            "mean_patch_width": self.mean_patch_width,
            "total_contact_width": self.total_contact_width,
            "load": self.load,
            "iterations": self.iterations,
            "patches": [[a, b] for a, b in self.patches],
            "version": _version(),
        }


def _version() -> str:
    from ... import __version__

    return __version__


def _load_balance(alpha: float, beta: float, phase: float, tol: float):
    """(c, brentq iterations, patch left ends, patch right ends) with W(c) = 4/3, beta != 0
    (module docstring, step 3)."""
    b2 = 0.5 * abs(beta)
    c_lo, c_hi = 1.0 - b2 - _C_MARGIN, 1.0 + b2 + _C_MARGIN
    # f < c + |beta|/2 - x^2 < 0 for |x| >= x_max and every c <= c_hi (the margin is at
    # most 1: a window that grew with a long wave's alpha would hold patch ends of size ~1
    # at x ~ alpha, where the root finder's 1e-15 relative precision is lost)
    x_max = 1.01 * math.sqrt(c_hi + b2) + min(alpha, 1.0)
    nodes = _extrema(alpha, beta, phase, x_max)

    def residual(c):
        left, right = _patches(c, nodes, alpha, beta, phase)
        return _load(c, left, right, alpha, beta, phase) - DRY_LOAD

    try:
        c, info = brentq(
            residual,
            c_lo,
            c_hi,
            xtol=tol,
            rtol=max(tol, 4.0 * np.finfo(float).eps),
            maxiter=500,
            full_output=True,
            disp=False,
        )
    except ValueError:  # no sign change or a nan: W(c) lost to rounding at these sizes
        raise ValueError(
            f"alpha={alpha!r}, beta={beta!r}: the load balance int p = 4/3 cannot be solved in "
            f"double precision (W(c) - 4/3 has no sign change on the provable bracket c in "
            f"[{c_lo:.6g}, {c_hi:.6g}]); use moderate alpha and |beta|"
        ) from None
    if not info.converged:
        raise RuntimeError(
            f"dry contact: load balance did not converge ({info.flag}) after "
            f"{info.iterations} iterations at alpha={alpha!r}, beta={beta!r}, "
            f"phase={phase!r}; last c={c!r}"
        )
    c, iterations = float(c), int(info.iterations)
    left, right = _patches(c, nodes, alpha, beta, phase)
    # polish: W'(c) = total contact width exactly, so Newton steps from the brentq answer
    # converge quadratically; keep a step only if it reduces the load residual
    res = _load(c, left, right, alpha, beta, phase) - DRY_LOAD
    for _ in range(2):
        c_new = c - res / float(np.sum(right - left))
        l_new, r_new = _patches(c_new, nodes, alpha, beta, phase)
        res_new = _load(c_new, l_new, r_new, alpha, beta, phase) - DRY_LOAD
        if not abs(res_new) < abs(res):
            break
        c, left, right, res = c_new, l_new, r_new, res_new
    return c, iterations, left, right


def dry_contact(alpha, beta, phase=0.0, tol=1e-12) -> DryContact:
    """Dry contact of the patterned cylinder on the Winkler coating (the lam -> 0 limit).

    Solves, exactly up to rounding,

        p(x) = max(0, c - x^2 - (beta/2) cos(pi x/alpha + phase)),    int p dx = 4/3,

    for c and the contact patches {p > 0}. Units: x in ell = (3LRK/2)^(1/3), p in 3L/(4 ell),
    c in ell^2/(2R); alpha = a/ell, beta = 2Rb/ell^2. For beta = 0: c = 1, p = 1 - x^2.

    Parameters
    ----------
    alpha : float
        Pattern half-wavelength a/ell; finite, > 0 (validated even when beta == 0).
    beta : float
        Pattern amplitude 2Rb/ell^2; finite. beta < 0 is the same pattern shifted by half a
        period: (beta, phase) and (-beta, phase + pi) are the same contact.
    phase : float, optional
        Pattern phase; finite, reduced modulo 2 pi to [-pi, pi] exactly (the ``phase`` of the
        result; :func:`softlube.numerics.params.reduce_phase`). phase -> -phase mirrors the
        contact, x -> -x.
    tol : float, optional
        Tolerance of the load balance in c (brentq xtol, and rtol = max(tol, 4 eps)). The
        brentq answer is then polished by up to two Newton steps (W'(c) = total contact width
        exactly), kept only if they reduce |W(c) - 4/3|; typically the load is then 4/3 to a
        few ulp.

    Returns
    -------
    DryContact

    Raises
    ------
    ValueError
        A parameter out of range (the message names it, its value and the valid range), or
        alpha so small that the contact zone holds more than 2e6 pattern extrema (memory), or
        inputs so extreme that the load balance has no root in double precision.
    RuntimeError
        The load balance did not converge (cannot happen for valid input; never silent).

    Notes
    -----
    See the module docstring for the algorithm. Every patch end is a root of f to ~1e-15
    relative in x; patches are never missed or invented (f is monotone between the bracketing
    nodes). Measured cost: ~3 ms for alpha = 0.1, beta = 4 (14 patches); ~15 ms for
    alpha = 0.005, beta = 100 (454 patches).
    """
    alpha = check_positive("alpha", alpha)
    beta = check_finite("beta", beta)
    phase = reduce_phase(check_finite("phase", phase))
    tol = check_positive("tol", tol)

    if beta == 0.0:
        c, iterations = 1.0, 0
        left, right = np.array([-1.0]), np.array([1.0])
    else:
        c, iterations, left, right = _load_balance(alpha, beta, phase, tol)

    widths = right - left
    total = float(np.sum(widths))
    x = _output_grid(c, beta, alpha, left, right)
    p = np.maximum(0.0, _f(x, c, alpha, beta, phase))
    x.setflags(write=False)
    p.setflags(write=False)
    return DryContact(
        alpha=alpha,
        beta=beta,
        phase=phase,
        c=c,
        patches=tuple((float(a), float(b)) for a, b in zip(left, right, strict=False)),
        n_patches=int(left.size),
        mean_patch_width=total / left.size,
        total_contact_width=total,
        load=_load(c, left, right, alpha, beta, phase),
        iterations=iterations,
        x=x,
        p=p,
    )
