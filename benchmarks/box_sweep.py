"""Where the full solver converges, and what it costs: a sweep over the parameter box.

    python benchmarks/box_sweep.py [--out results/box_sweep] [--tol 1e-8] [--workers 1]
                                   [--random N --seed S] [--model full|cavitation]

Grid: the registry's BOX_GRID, lam in {1e-3, 1e-2, 0.05, 0.3, 3, 100, 1e4} x alpha in
{0.02, 0.1, 1} x beta in {0.5, 2, 10} x phase in {0, 1}. With --random N: N points of
``random_box(N, S)`` (uniform in log10(lam) in [-3, 4], alpha in [0.02, 1], beta in
[-10, 10], phase in [0, 2 pi)). Every point is solved on its own (no shared continuation:
the cost is that of a single solve) by ``softlube.sweep``, whose store (one checksummed
file per point in --out) makes an interrupted run resume. --model picks the equations
(default "full", full Sommerfeld, whose store keys are those of runs made before the option
existed; "cavitation", the Elrod-Adams model at p_cav = 0). Prints the failures (split into
"no unique steady state" and other), and the wall-time quantiles.
"""

from __future__ import annotations

import argparse

from softlube.numerics.reference_problems import BOX_GRID, random_box
from softlube.numerics.sweeps.sweep import sweep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="results/box_sweep", help="sweep store (a directory)")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--random", type=int, default=0, help="sample N random points instead")
    ap.add_argument("--seed", type=int, default=42)
    ap.add_argument("--model", choices=("full", "cavitation"), default="full")
    a = ap.parse_args(argv)
    cases = BOX_GRID if a.random == 0 else random_box(a.random, a.seed)
    res = sweep(cases, store=a.out, tol=a.tol, continuation=False, workers=a.workers, model=a.model)
    rows = res.rows()
    ok = sorted(r["wall_s"] for r in rows if r["status"] == "ok")
    nonunique = [r for r in rows if r["status"] != "ok" and "NonUniqueSolutionError" in r["error"]]
    print(
        f"{len(ok)}/{len(rows)} converged, {len(nonunique)} no unique steady state, "
        f"{len(rows) - len(ok) - len(nonunique)} other failures "
        f"({res.computed} computed now, {res.reused} from the store)"
    )
    for r in rows:
        if r["status"] != "ok":
            print(
                f"FAILED lam={r['lam']:g} alpha={r['alpha']:g} beta={r['beta']:g} "
                f"phase={r['phase']:g}: {r['error'][:160]}"
            )
    if ok:
        q = [ok[int(f * (len(ok) - 1))] for f in (0.5, 0.9)]
        print(f"wall_s: median {q[0]:.3f}, 90th percentile {q[1]:.2f}, max {ok[-1]:.2f}")


if __name__ == "__main__":
    main()
