"""How honest the full model's error_estimate is at each tol: true error / estimate.

    nice python benchmarks/estimate_ratio.py [--tol 1e-2 1e-3 1e-4 1e-6 1e-8] [--out FILE.json]

The true error is the largest relative error over (c, h*, mu) against the same scene solved
at tol 1e-11 (its own estimate below 1e-11; 1e-10 where 1e-11 needs more than max_nodes). Scenes: the seven of
``reference_problems.PANEL``, the issue's (lam, alpha, beta) = (8, 0.03, 10) and two short
strong patterns (5, 0.05, 4), (20, 0.02, 10). At tight tol the estimate tracks the error
(the mesh error dominates and Richardson sees it); at loose tol the solver's first meshes
already give errors far below tol, and the estimate, an estimate of the difference to the
every-other-node coarsening, can sit well below the error: the ratio's range depends on tol.
"""

from __future__ import annotations

import argparse
import json

from softlube import numerics as n
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import max_relative_error

SCENES = {
    **PANEL,
    "issue_8_0.03_10": n.Params(8.0, 0.03, 10.0),
    "short_5_0.05_4": n.Params(5.0, 0.05, 4.0),
    "short_20_0.02_10": n.Params(20.0, 0.02, 10.0),
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, nargs="+", default=[1e-2, 1e-3, 1e-4, 1e-6, 1e-8])
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    rows, by_tol = [], {t: [] for t in a.tol}
    for name, p in SCENES.items():
        try:
            ref = n.solve(p, tol=1e-11)
        except n.ConvergenceError:  # (20, 0.02, 10) needs more than max_nodes at 1e-11
            ref = n.solve(p, tol=1e-10)
        for tol in a.tol:
            s = n.solve(p, tol=tol)
            true = max_relative_error(ref, s)
            ratio = true / s.error_estimate
            by_tol[tol].append(ratio)
            rows.append({"scene": name, "tol": tol, "true": true, "estimate": s.error_estimate})
            print(
                f"{name:18s} tol {tol:.0e}: true {true:.2e} estimate {s.error_estimate:.2e} "
                f"ratio {ratio:6.2f}",
                flush=True,
            )
    print()
    for tol, r in by_tol.items():
        print(f"tol {tol:.0e}: true/estimate {min(r):.2f} .. {max(r):.2f} over {len(r)} scenes")
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
