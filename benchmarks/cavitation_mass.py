"""Mass conservation and wall time of one cavitating solve.

    python benchmarks/cavitation_mass.py [LAM ALPHA BETA] [--tol 1e-6] [--p-cav 0]
                                         [--log] [--phase PHASE] [--arclength]

Solves the scene (default lam = 5, alpha = 0.1, beta = 1) with
``solve_cavitation(..., check_mass=False)`` and prints c, h*, mu, the node count, the error
estimate, the Newton iterations, the wall time, and per cavitated zone its ends and
max |theta h/h* - 1| over its cavitated nodes (in a cavity p' = 0 and the flux is Couette,
theta h = h*), together with the largest |p - p_cav| where theta < 1 and the largest
1 - theta where p > p_cav (the complementarity). ``--log`` prints every continuation step
(parameter, Newton iterations, nodes, seconds since the start; the arclength steps in
beta too); ``--arclength`` turns on pseudo-arclength in beta at a stall of the beta leg
(``settings.cavitation.arclength_beta``, off by default).
"""

from __future__ import annotations

import argparse
import logging
import os
import time
from dataclasses import replace

import numpy as np

from softlube import numerics as n
from softlube.numerics.solvers import cavitation as cs
from softlube.numerics.solvers import cavitation_arclength as ca
from softlube.numerics.solvers.cavitation import mass_defects, solve_cavitation


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene", nargs="*", type=float)
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--p-cav", type=float, default=0.0)
    ap.add_argument("--save", help="write x, p, h, theta, c, h* to this .npz")
    ap.add_argument("--log", action="store_true", help="print every continuation step")
    ap.add_argument("--phase", type=float, default=0.0, help="the pattern's phase")
    ap.add_argument(
        "--arclength", action="store_true", help="settings.cavitation.arclength_beta = True"
    )
    a = ap.parse_args(argv)
    if a.log:
        logging.basicConfig(format="%(relativeCreated)9.0f ms %(message)s")
        cs.log.setLevel(logging.INFO)
        ca.log.setLevel(logging.INFO)
    cav = replace(n.DEFAULT_SETTINGS.cavitation, arclength_beta=a.arclength)
    settings = replace(n.DEFAULT_SETTINGS, cavitation=cav)
    lam, alpha, beta = a.scene if a.scene else (5.0, 0.1, 1.0)
    t0 = time.perf_counter()
    s = solve_cavitation(
        n.Params(lam, alpha, beta, a.phase),
        tol=a.tol,
        p_cav=a.p_cav,
        settings=settings,
        check_mass=False,
    )
    wall = time.perf_counter() - t0
    print(
        f"lam={lam:g} alpha={alpha:g} beta={beta:g} tol={a.tol:g}: c={s.c:.10g} "
        f"h*={s.h_star:.10g} mu={s.mu:.10g} nodes={s.nodes} estimate={s.error_estimate:.2e} "
        f"iterations={s.iterations} wall={wall:.1f} s (load {os.getloadavg()[0]:.2f})"
    )
    if a.save:
        np.savez(a.save, x=s.x, p=s.p, h=s.h, theta=s.theta, c=s.c, h_star=s.h_star, lam=lam)
    d = mass_defects(s.x, s.h, s.theta, s.h_star, s.cavitated_zones)
    cav = s.theta < 1.0 - 1e-9
    for (x0, x1), e in zip(s.cavitated_zones, d, strict=True):
        sel = np.nonzero(cav & (s.x >= x0) & (s.x <= x1))[0]
        last = f"; 1 - theta at its last node {1 - s.theta[sel[-1]]:.3g}" if np.isfinite(x1) else ""
        print(f"  zone ({x0:.6g}, {x1:.6g}): max |theta h/h* - 1| = {e:.2e}{last}")
    scale = np.abs(s.p).max()
    print(
        f"  complementarity: max |p - p_cav|/max|p| where theta < 1: "
        f"{np.abs(s.p[cav] - s.p_cav).max() / scale if cav.any() else 0.0:.1e}; "
        f"max 1 - theta where p - p_cav > 1e-8 max|p|: "
        f"{(1 - s.theta[s.p - s.p_cav > 1e-8 * scale]).max():.1e}; min theta {s.theta.min():.4f}"
    )


if __name__ == "__main__":
    main()
