"""Cost of the exact sensitivities against the solve that produced them, in one run.

    python benchmarks/sensitivity_cost.py [--tol 1e-8] [--repeat 3] [--out FILE.json]

Target (issue 25): ``Solution.sensitivities()`` (the derivatives and their error estimate:
one Jacobian and one 4-column bordered solve on the mesh, the same on the Richardson coarse
mesh and on the two widened domains, each after re-converging the state there) costs <= 1.2x
the solve. Measured on the paper panel (cold solves: rigid start and continuation) and on a
Stribeck line of 30 speeds at alpha = 0.3, beta = 0.5 (warm solves: each point started from
its neighbour, the way ``softlube fit`` solves). Also the derivatives alone
(``estimate=False``), what the fit's Jacobian uses. Each time is the best of ``--repeat``
runs (CPU time of this process; wall time beside it); ratios are taken within one run.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from softlube import numerics as n
from softlube.numerics.reference_problems import PAPER_PANEL


def _best(f, repeat):
    best_cpu = best_wall = np.inf
    out = None
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        out = f()
        best_cpu = min(best_cpu, time.process_time() - c0)
        best_wall = min(best_wall, time.perf_counter() - t0)
    return out, best_cpu, best_wall


def _row(name, solve, repeat):
    sol, ts, ws = _best(solve, repeat)
    _, te, we = _best(lambda: sol.sensitivities(), repeat)
    _, tn, _ = _best(lambda: sol.sensitivities(estimate=False), repeat)
    return {
        "scene": name,
        "nodes": sol.nodes,
        "solve_cpu_s": ts,
        "sens_cpu_s": te,
        "sens_no_estimate_cpu_s": tn,
        "ratio": te / ts,
        "ratio_no_estimate": tn / ts,
        "wall_ratio": we / ws,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    load0 = os.getloadavg()
    n.solve(n.Params(5.0, 0.1, 1.0), tol=1e-6).sensitivities()  # warm up, not timed
    rows = [_row(k, lambda p=p: n.solve(p, tol=a.tol), a.repeat) for k, p in PAPER_PANEL.items()]
    speeds = np.logspace(2, -2, 30)
    prev = None
    for lam in speeds:
        p = n.Params(float(lam), 0.3, 0.5)
        start = prev
        r = _row(
            f"line lam={lam:.3g}", lambda p=p, s=start: n.solve(p, tol=a.tol, start=s), a.repeat
        )
        rows.append(r)
        prev = n.solve(p, tol=a.tol, start=start)
    print(f"{'scene':>22} {'nodes':>6} {'solve':>9} {'sens':>9} {'ratio':>6} {'no est':>7}")
    for r in rows:
        print(
            f"{r['scene']:>22} {r['nodes']:>6} {r['solve_cpu_s']:9.4f} {r['sens_cpu_s']:9.4f} "
            f"{r['ratio']:6.2f} {r['ratio_no_estimate']:7.2f}"
        )
    panel = [r for r in rows if not r["scene"].startswith("line")]
    line = [r for r in rows if r["scene"].startswith("line")]
    summary = {}
    for name, group in (("panel (cold solves)", panel), ("Stribeck line (warm solves)", line)):
        s = sum(r["solve_cpu_s"] for r in group)
        e = sum(r["sens_cpu_s"] for r in group)
        e0 = sum(r["sens_no_estimate_cpu_s"] for r in group)
        summary[name] = {
            "total_ratio": e / s,
            "total_ratio_no_estimate": e0 / s,
            "max_ratio": max(r["ratio"] for r in group),
            "median_ratio": float(np.median([r["ratio"] for r in group])),
        }
        print(
            f"{name}: sensitivities/solve = {e / s:.2f} in total (median "
            f"{summary[name]['median_ratio']:.2f}, max {summary[name]['max_ratio']:.2f}); "
            f"without the estimate {e0 / s:.2f}  (target <= 1.2)"
        )
    load1 = os.getloadavg()
    print(f"load average {load0[0]:.2f} -> {load1[0]:.2f}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(
                {"tol": a.tol, "rows": rows, "summary": summary, "load": [load0, load1]},
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
