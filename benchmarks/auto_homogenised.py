"""model="auto" in the homogenised regime: does the answer it returns stay within tol?

    nice python benchmarks/auto_homogenised.py [--tol 1e-2 1e-3] [--out FILE.json]

The sample is aimed at where auto picks the homogenised (two-scale) model: short patterns
(alpha 0.02-0.05) and strong ones (beta 4-10) at moderate speeds (lam 3-20), the 12 points
of the product lam {3, 5, 20} x alpha {0.02, 0.05} x beta {4, 10}, and 12 more drawn with
numpy's generator (seed 23): lam log-uniform in [2, 100], alpha uniform in [0.02, 0.1], beta
uniform in [2, 10]. For every point: the full Newton solve at tol 1e-10 (the reference), the
homogenised model alone (its true error against its error_estimate), and auto at each tol
(the model it chose, its estimate, the true error, and whether that exceeds tol). The
summary counts the points whose auto answer exceeds tol.
"""

from __future__ import annotations

import argparse
import itertools
import json

import numpy as np

from softlube import numerics as n
from softlube.numerics.relative_error import max_relative_error


def sample() -> list[tuple[float, float, float]]:
    grid = list(itertools.product((3.0, 5.0, 20.0), (0.02, 0.05), (4.0, 10.0)))
    rng = np.random.default_rng(23)
    drawn = [
        (
            float(10.0 ** rng.uniform(np.log10(2.0), 2.0)),
            float(rng.uniform(0.02, 0.1)),
            float(rng.uniform(2.0, 10.0)),
        )
        for _ in range(12)
    ]
    return grid + drawn


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tol", type=float, nargs="+", default=[1e-2, 1e-3])
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    rows, exceed = [], dict.fromkeys(a.tol, 0)
    for pt in sample():
        params = n.Params(*pt)
        try:
            ref = n.solve(params, tol=1e-10)
        except n.ConvergenceError as exc:
            print(f"{pt}: reference failed ({exc.message})", flush=True)
            continue
        row = {"params": list(pt)}
        try:
            h = n.solve(params, tol=1e-9, model="homogenised")
            row["homogenised"] = {
                "true": max_relative_error(ref, h),
                "estimate": h.error_estimate,
            }
        except n.ConvergenceError as exc:
            row["homogenised"] = {"failed": exc.message}
        for tol in a.tol:
            s = n.solve(params, tol=tol, model="auto")
            true = max_relative_error(ref, s)
            row[f"auto_{tol:g}"] = {
                "model": s.model,
                "estimate": s.error_estimate,
                "true": true,
                "exceeds": bool(true > tol),
            }
            exceed[tol] += true > tol
        rows.append(row)
        hm = row["homogenised"]
        ratio = f"{hm['true'] / hm['estimate']:.2f}" if "true" in hm else "failed"
        autos = "  ".join(
            f"tol {t:g}: {row[f'auto_{t:g}']['model']:11s} est {row[f'auto_{t:g}']['estimate']:.1e} "
            f"true {row[f'auto_{t:g}']['true']:.1e}{' EXCEEDS' if row[f'auto_{t:g}']['exceeds'] else ''}"
            for t in a.tol
        )
        print(
            f"lam {pt[0]:7.3g} alpha {pt[1]:.3f} beta {pt[2]:5.2f} | homogenised true/est "
            f"{ratio} | {autos}",
            flush=True,
        )
    ratios = [
        r["homogenised"]["true"] / r["homogenised"]["estimate"]
        for r in rows
        if "true" in r["homogenised"]
    ]
    print(
        f"\nhomogenised true/estimate over {len(ratios)} points: {min(ratios):.2f}-{max(ratios):.2f}"
    )
    for tol in a.tol:
        grid_n = sum(r[f"auto_{tol:g}"]["exceeds"] for r in rows[:12])
        print(
            f"auto at tol {tol:g}: {exceed[tol]} of {len(rows)} exceed tol "
            f"({grid_n} of the 12 grid points)"
        )
    if a.out:
        with open(a.out, "w") as f:
            json.dump({"rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
