"""The critical beta (peak of mu(beta)) and beta_0 (mu = mu0) at alpha = 0.1, exactly, and
how far the earlier locations were.

    nice -n 10 python benchmarks/critical_beta.py [--lams 0.05,0.2,0.5,2] [--out FILE.json]

New: ``verification.checks.friction.friction_curve`` (Newton on the exact d mu/d beta and
on mu - mu0, solves at tol 1e-8, each root with its error estimate), and the same roots
from solves at tol 1e-10 as a check of those estimates. Earlier: (a) the verification
suite's central differences of d mu/d beta (step 0.01, solves at tol 1e-8) and brentq to
xtol 1e-4 on the same brackets, and brentq on mu - mu0 likewise; (b) the figures' parabola
through the three highest points of their beta grid (solves at tol 1e-6).
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from scipy.optimize import brentq

from softlube.numerics import Params, solve
from softlube.numerics.friction_extrema import beta_smooth_again, critical_beta
from softlube.verification.checks.friction import FRICTION_BETAS, _mu, friction_curve
from softlube.verification.figures.data import BETA_GRID, TOL, _peak

OLD_STEP = 0.01


def _old_verification(lam, curve):
    mus = curve["mu"]
    i = int(np.argmax(mus))

    def dmu(b):
        return (_mu(lam, b + OLD_STEP) - _mu(lam, b - OLD_STEP)) / (2 * OLD_STEP)

    lo = max(FRICTION_BETAS[i - 1], 0.05)
    bc = brentq(dmu, lo, FRICTION_BETAS[i + 1], xtol=1e-4)
    j = next(k for k in range(i + 1, len(mus)) if mus[k] < mus[0])
    b0 = brentq(lambda b: _mu(lam, b) - mus[0], FRICTION_BETAS[j - 1], FRICTION_BETAS[j], xtol=1e-4)
    return bc, b0


def _old_figure(lam):
    ms = [solve(Params(lam, 0.1, b), tol=TOL).mu for b in BETA_GRID]
    return _peak(np.array(BETA_GRID), np.array(ms))[0]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lams", default="0.05,0.2,0.5,2")
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    rows = []
    for lam in (float(v) for v in a.lams.split(",")):
        t0 = time.perf_counter()
        c = friction_curve(lam)
        t_new = time.perf_counter() - t0
        crit, back = c["critical"], c["smooth_again"]
        # the same roots from tighter solves: is the estimate honest?
        br_c = (crit["history"][0][0], crit["history"][1][0])
        br_0 = (back["history"][0][0], back["history"][1][0])
        tight_c = critical_beta(lam, 0.1, br_c, tol=1e-10)
        tight_0 = beta_smooth_again(lam, 0.1, br_0, tol=1e-10)
        old_c, old_0 = _old_verification(lam, c)
        fig_c = _old_figure(lam)
        rows.append(
            {
                "lam": lam,
                "beta_critical": c["beta_critical"],
                "beta_critical_error": c["beta_critical_error"],
                "beta_critical_tol1e-10": tight_c.beta,
                "beta_critical_tol1e-10_error": tight_c.error,
                "beta_critical_old_verification": old_c,
                "beta_critical_old_figure": fig_c,
                "beta_0": c["beta_smooth_again"],
                "beta_0_error": c["beta_smooth_again_error"],
                "beta_0_tol1e-10": tight_0.beta,
                "beta_0_tol1e-10_error": tight_0.error,
                "beta_0_old_verification": old_0,
                "newton_solves": crit["solves"] + back["solves"],
                "wall_s_new": t_new,
            }
        )
        r = rows[-1]
        print(
            f"lam={lam:g}: beta_c = {r['beta_critical']:.10f} +- {r['beta_critical_error']:.1e} "
            f"(tol 1e-10: {tight_c.beta:.10f} +- {tight_c.error:.1e}; "
            f"|diff| {abs(tight_c.beta - r['beta_critical']):.1e}); old verification "
            f"{old_c:.6f} ({old_c - r['beta_critical']:+.2e}, "
            f"{(old_c / r['beta_critical'] - 1):+.1e} rel), old figure {fig_c:.4f} "
            f"({fig_c - r['beta_critical']:+.2e})"
        )
        print(
            f"        beta_0 = {r['beta_0']:.10f} +- {r['beta_0_error']:.1e} "
            f"(tol 1e-10: {tight_0.beta:.10f} +- {tight_0.error:.1e}; "
            f"|diff| {abs(tight_0.beta - r['beta_0']):.1e}); old verification {old_0:.6f} "
            f"({old_0 - r['beta_0']:+.2e}, {(old_0 / r['beta_0'] - 1):+.1e} rel)"
        )
    if a.out:
        with open(a.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
