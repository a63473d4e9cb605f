"""Foundation table: the Newton solver across the box, cross-checked by solve_bvp.

    python benchmarks/solve_table.py [--out results/solve_table] [--tol 1e-8] [--workers 1]

For lam in {1e-3, 0.05, 0.5, 5, 100, 1e4} x beta in {0, 1, 4} at alpha = 0.1, plus
alpha = 0.02 at (lam, beta) = (0.05, 1) (the registry's SOLVE_TABLE): c, h*, mu,
error_estimate, the newton - bvp difference (max relative over c, h*, mu), wall_s and nodes.
Two ``softlube.sweep`` runs, one per method, every point solved on its own, each with its
store under --out (newton/, bvp/): an interrupted run resumes, finished points are reused.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from softlube.numerics.reference_problems import SOLVE_TABLE
from softlube.numerics.relative_error import max_relative_error
from softlube.numerics.sweeps.sweep import sweep

KEYS = ("lam", "alpha", "beta", "phase")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="results/solve_table", help="directory of the two stores")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--workers", type=int, default=1)
    a = ap.parse_args(argv)
    rows = {}
    for method in ("newton", "bvp"):
        res = sweep(
            SOLVE_TABLE,
            store=Path(a.out) / method,
            tol=a.tol,
            method=method,
            continuation=False,
            workers=a.workers,
        )
        for r in res.rows():
            rows.setdefault(tuple(r[k] for k in KEYS), {})[method] = r
    print("\n| lam | alpha | beta | c | h* | mu | err est | newton-bvp | wall_s | nodes |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for key in sorted(rows, key=lambda k: (k[1] != 0.1, k[0], k[2])):
        lam, alpha, beta, _ = key
        s, b = rows[key]["newton"], rows[key].get("bvp")
        if s["status"] != "ok":
            print(f"| {lam:g} | {alpha:g} | {beta:g} | failed: {s['error'][:80]} |")
            continue
        nb = (
            f"{max_relative_error(s, b):.1e}"
            if b and b["status"] == "ok"
            else f"bvp failed: {b['error'][:40]}"
            if b
            else "-"
        )
        print(
            f"| {lam:g} | {alpha:g} | {beta:g} | {s['c']:.10g} | {s['h_star']:.10g} | "
            f"{s['mu']:.10g} | {s['error_estimate']:.1e} | {nb} | {s['wall_s']:.3f} | "
            f"{s['nodes']} |"
        )


if __name__ == "__main__":
    main()
