"""The issue-2 table (``reference_problems.SOLVE_TABLE``) in the cavitation model.

    python benchmarks/cavitation_solve_table.py [--tol 1e-6] [--timeout 900]
                                                [--out results/cavitation_solve_table.tsv]
                                                [--beta 0 1 4] [--lam 5 0.5]

Every point of SOLVE_TABLE is solved with model="cavitation" (p_cav = 0) in its own
subprocess with a wall-clock limit (a point that takes longer is reported as "timeout"),
smooth cylinders (beta = 0) first (``--beta``/``--lam``: only the points with these values). One tab-separated row per point, appended as it
finishes: lam, alpha, beta, c, h*, mu, error estimate, the cavitated zones, the largest
zone mass defect max |theta h/h* - 1|, nodes, wall seconds, the error type if any.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

from softlube.numerics.reference_problems import SOLVE_TABLE

_ONE = """
import json, sys
from softlube import numerics as n
from softlube.numerics.solvers.cavitation import mass_defects
lam, alpha, beta, phase, tol = map(float, sys.argv[1:6])
try:
    s = n.solve(n.Params(lam, alpha, beta, phase), tol=tol, model="cavitation")
except n.ConvergenceError as exc:
    print(json.dumps({"error": type(exc).__name__ + ": " + str(exc)[:160]}))
    raise SystemExit(0)
d = mass_defects(s.x, s.h, s.theta, s.h_star, s.cavitated_zones)
print(json.dumps({"c": s.c, "h": s.h_star, "mu": s.mu, "est": s.error_estimate,
                  "zones": [[z0, None if z1 == float("inf") else z1]
                            for z0, z1 in s.cavitated_zones],
                  "defect": max(d) if d else 0.0, "nodes": s.nodes}))
"""


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--out", default="results/cavitation_solve_table.tsv")
    ap.add_argument("--beta", type=float, nargs="+", help="only these beta")
    ap.add_argument("--lam", type=float, nargs="+", help="only these lam")
    a = ap.parse_args(argv)
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    cols = "lam alpha beta c h_star mu estimate zones max_defect nodes wall_s error"
    with open(a.out, "w") as f:
        f.write("\t".join(cols.split()) + "\n")
    points = [
        p
        for p in sorted(SOLVE_TABLE, key=lambda p: (abs(p.beta) > 0, p.beta, -p.lam))
        if (a.beta is None or p.beta in a.beta) and (a.lam is None or p.lam in a.lam)
    ]
    for p in points:
        t0 = time.perf_counter()
        args = [str(v) for v in (p.lam, p.alpha, p.beta, p.phase, a.tol)]
        try:
            out = subprocess.run(
                [sys.executable, "-c", _ONE, *args],
                capture_output=True,
                text=True,
                timeout=a.timeout,
            )
            res = (
                json.loads(out.stdout.strip().splitlines()[-1])
                if out.stdout.strip()
                else {"error": "crash: " + out.stderr.strip()[-160:]}
            )
        except subprocess.TimeoutExpired:
            res = {"error": f"timeout after {a.timeout:g} s"}
        wall = time.perf_counter() - t0
        if "error" in res:
            vals = [p.lam, p.alpha, p.beta] + ["nan"] * 7 + [f"{wall:.1f}", res["error"]]
        else:
            zones = ";".join(
                f"({z0:.4g},{'inf' if z1 is None else format(z1, '.4g')})"
                for z0, z1 in res["zones"]
            )
            vals = [
                p.lam,
                p.alpha,
                p.beta,
                f"{res['c']:.10g}",
                f"{res['h']:.10g}",
                f"{res['mu']:.10g}",
                f"{res['est']:.1e}",
                zones,
                f"{res['defect']:.1e}",
                res["nodes"],
                f"{wall:.1f}",
                "",
            ]
        line = "\t".join(str(v) for v in vals)
        print(line, flush=True)
        with open(a.out, "a") as f:
            f.write(line + "\n")


if __name__ == "__main__":
    main()
