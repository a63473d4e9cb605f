"""Is numerics/warm_start.py's homogenised start worth wiring in? Measured in one run.

    python benchmarks/warm_start_value.py [--tol 1e-8]

For each patterned scene of the paper panel: CPU time of the homogenised start itself, of the
full solve started from it (``solve(params, tol, start=...)``, which falls back to the rigid
path when the start's own re-solve fails), and of the default path; which start the solve
used; and the largest relative difference of (c, h*, mu) between the two answers. A warm
start pays only if start + warm solve < default path.
"""

from __future__ import annotations

import argparse
import time

from softlube import numerics as n
from softlube.numerics.reference_problems import PAPER_PANEL
from softlube.numerics.relative_error import max_relative_error
from softlube.numerics.warm_start import homogenised_start


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, default=1e-8)
    a = ap.parse_args(argv)
    n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6)  # warm up
    print(
        f"{'scene':18s} {'start_s':>8s} {'warm_s':>8s} {'path_s':>8s} {'used':>9s} {'(start+warm)/path':>18s} {'max rel diff':>12s}"
    )
    for name, p in PAPER_PANEL.items():
        if p.beta == 0.0:
            continue
        t0 = time.process_time()
        st = homogenised_start(p)
        t1 = time.process_time()
        if st is None:
            print(f"{name:18s} {t1 - t0:8.3f}  (no start: the homogenised model does not apply)")
            continue
        warm = n.solve(p, tol=a.tol, start=st)
        t2 = time.process_time()
        ref = n.solve(p, tol=a.tol)
        t3 = time.process_time()
        print(
            f"{name:18s} {t1 - t0:8.3f} {t2 - t1:8.3f} {t3 - t2:8.3f} {warm.path.start:>9s} "
            f"{(t2 - t0) / (t3 - t2):18.2f} {max_relative_error(warm, ref):12.1e}"
        )


if __name__ == "__main__":
    main()
