"""What model="auto" chooses on the paper panel, and why (its Solution.notes), in one run.

    python benchmarks/auto_choices.py [--tol 1e-8 1e-6 1e-4] [--out FILE.json]

For each tol and panel scene: the chosen model, its error estimate, the wall and CPU time of
the auto solve, the full Newton solve's CPU time, and the true error of the auto answer
against the full solve at tol 1e-11 (the largest relative error over c, h*, mu).
"""

from __future__ import annotations

import argparse
import json
import time

from softlube import numerics as n
from softlube.numerics.reference_problems import PAPER_PANEL
from softlube.numerics.relative_error import max_relative_error


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, nargs="+", default=[1e-8, 1e-6, 1e-4])
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    refs = {k: n.solve(p, tol=1e-11) for k, p in PAPER_PANEL.items()}
    rows = []
    for tol in a.tol:
        for k, p in PAPER_PANEL.items():
            c0 = time.process_time()
            n.solve(p, tol=tol)  # the full Newton solve, for its CPU time
            c1, w1 = time.process_time(), time.perf_counter()
            s = n.solve(p, tol=tol, model="auto")
            c2, w2 = time.process_time(), time.perf_counter()
            row = {
                "tol": tol,
                "scene": k,
                **p.to_dict(),
                "chosen": s.model,
                "error_estimate": s.error_estimate,
                "true_error": max_relative_error(refs[k], s),
                "auto_wall_s": w2 - w1,
                "auto_cpu_s": c2 - c1,
                "full_cpu_s": c1 - c0,
                "notes": list(s.notes),
            }
            rows.append(row)
            print(
                f"tol {tol:.0e} {k:16s} -> {s.model:12s} est {s.error_estimate:.1e} "
                f"true {row['true_error']:.1e} cpu auto/full {row['auto_cpu_s']:.3f}/"
                f"{row['full_cpu_s']:.3f} s | {'; '.join(s.notes)}",
                flush=True,
            )
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
