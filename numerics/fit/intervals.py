"""Confidence intervals of a least-squares fit: from the Jacobian at the optimum, checked
against the chi2 it predicts, and from the profile likelihood where that check fails.

With residuals r_i = (mu_i - m_i(u))/sigma_i (sigma_i = 1 unweighted) and Jacobian J at the
optimum u*, the covariance of u is C = s^2 (J^T J)^-1, s^2 = 1 with measured errors and
s^2 = chi2/dof without them; the 95% interval of u_j is u*_j +- q sqrt(C_jj), q the normal
(weighted) or Student-t (dof, unweighted) 97.5% quantile.

That interval is the linear model's. Along its profile direction d_j = C e_j/sqrt(C_jj) the
linear model predicts chi2(u* + t d_j) - chi2(u*) = s^2 t^2: the ends t = +-q are evaluated
and the interval is trusted when both measured Delta chi2 are within ``TRUST`` of
s^2 q^2. Otherwise each end is the root of the profile likelihood

    P_j(t) = min over the other variables of chi2 at u_j = u*_j + t sqrt(C_jj),
    P_j(t) - chi2(u*) = s^2 q^2,

found by the secant method from the Jacobian end, the other variables polished at each t
(for one fitted variable, P_j is chi2 itself). Where chi2 is lower at a Jacobian end than at
u* (u* is no minimum: the polish stopped at a jump of chi2), no profile is computed and the
kind says so. An end the profile does not reach within
``PROFILE_REACH`` q is unbounded (None). ``profile_at`` may raise :class:`ProfileBudget`
when the fit's budget for profiles is spent: the end is then None too and the interval's
kind says "profile (budget spent)".
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats

__all__ = ["PROFILE_REACH", "TRUST", "ProfileBudget", "covariance", "interval", "quantile"]

TRUST = 0.2  # |measured/predicted Delta chi2 - 1| at both Jacobian ends
PROFILE_REACH = 4.0  # the profile end is searched for up to 4 q from the optimum
PROFILE_RTOL = 0.02  # |Delta chi2/target - 1| at a profile end
PROFILE_STEPS = 6


class ProfileBudget(Exception):
    """Raised by a profile evaluation when the fit's budget for profiles is spent."""


def covariance(J: np.ndarray, scale: float) -> np.ndarray:
    """C = scale (J^T J)^-1 for the normalised-residual Jacobian J, shape (n, m)."""
    _, s, Vt = np.linalg.svd(J, full_matrices=False)
    if not s.min() > 1e-12 * s.max():
        return np.full((J.shape[1], J.shape[1]), np.inf)
    return scale * (Vt.T / s**2) @ Vt


def quantile(weighted: bool, dof: int) -> float:
    """The 97.5% quantile: normal (measured errors) or Student t with dof (estimated)."""
    return float(stats.norm.ppf(0.975) if weighted else stats.t.ppf(0.975, dof))


def interval(j: int, u_opt, cov, q: float, scale: float, chi2_opt: float, chi2_at, profile_at):
    """(lo, hi, kind, ratios) of variable j: the Jacobian interval where trusted, else the
    profile-likelihood one (module docstring). ``chi2_at(u)`` evaluates chi2;
    ``profile_at(j, value, guess)`` the profile at u_j = value from the guess u."""
    sd = math.sqrt(cov[j, j])
    d = cov[:, j] / sd
    target = scale * q * q
    ratios = tuple((chi2_at(u_opt + t * d) - chi2_opt) / target for t in (-q, q))
    lin = (u_opt[j] - q * sd, u_opt[j] + q * sd)
    if all(abs(r - 1.0) <= TRUST for r in ratios):
        return lin[0], lin[1], "jacobian", ratios
    if any(r < 0 for r in ratios):  # not a minimum: no likelihood interval around it
        return lin[0], lin[1], "jacobian (not at a minimum)", ratios
    ends, kind = [], "profile"
    for sign, r in zip((-1.0, 1.0), ratios, strict=True):
        try:
            ends.append(_profile_end(j, u_opt, d, sd, sign, q, r, target, chi2_opt, profile_at))
        except ProfileBudget:
            ends.append(None)
            kind = "profile (budget spent)"
    return ends[0], ends[1], kind, ratios


def _profile_end(j, u_opt, d, sd, sign, q, ratio, target, chi2_opt, profile_at):
    """The u_j on one side where the profile reaches the target (None: not within reach)."""

    def excess(t):  # profile Delta chi2 over the target at u_j = u*_j + sign t sd
        return profile_at(j, u_opt[j] + sign * t * sd, u_opt + sign * t * d) - chi2_opt - target

    reach = PROFILE_REACH * q
    t_lo, f_lo = 0.0, -target
    t_hi = q / math.sqrt(ratio) if math.isfinite(ratio) and ratio > 0 else 0.5 * q
    t_hi = min(t_hi, reach)
    f_hi = excess(t_hi)
    while f_hi < 0:  # bracket the end
        if t_hi >= reach:
            return None
        t_lo, f_lo, t_hi = t_hi, f_hi, min(2.0 * t_hi, reach)
        f_hi = excess(t_hi)
    for _ in range(PROFILE_STEPS):  # regula falsi inside [t_lo, t_hi]
        if abs(f_hi) <= PROFILE_RTOL * target:
            break
        t = t_hi - f_hi * (t_hi - t_lo) / (f_hi - f_lo)
        f = excess(t)
        if f < 0:
            t_lo, f_lo = t, f
            if abs(f) <= PROFILE_RTOL * target:
                t_hi = t
                break
        else:
            t_hi, f_hi = t, f
    return u_opt[j] + sign * t_hi * sd
