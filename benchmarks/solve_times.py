"""Solve times of the Newton solver against issue 9's targets, measured in one run.

    python benchmarks/solve_times.py [--n-random 40] [--seed 0] [--tol 1e-8] [--out FILE.json]

Targets (tol 1e-8): paper panel median <= 10 ms and every scene <= 30 ms; random-box median
<= 30 ms and 99th percentile <= 1 s; lam = 1e-3, alpha = 0.1, beta = 1 <= 2 s. Prints each
measured value next to its target and the ratio; failures (ConvergenceError) are listed, not
timed. With fewer than 100 random scenes the "99th percentile" is the sample maximum's
neighbour (numpy's linear interpolation), said in the output. Each row gives the wall time
and, beside it, the process CPU time (less sensitive to a shared machine's load); the load
average at the start and the end is printed and saved.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from softlube import numerics as n
from softlube.numerics.reference_problems import PAPER_PANEL, random_box

CPU = {}  # id(params) -> CPU seconds of its solve


def _time(p, tol):
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        s = n.solve(p, tol=tol)
    except n.ConvergenceError as exc:
        return None, f"{exc.stage}: {exc.message}"[:160]
    CPU[id(p)] = time.process_time() - c0
    return time.perf_counter() - t0, s.iterations


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-random", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    load0 = os.getloadavg()
    n.solve(n.Params(5.0, 0.1, 0.0), tol=1e-6)  # warm up (imports, first calls), not timed
    panel = {k: _time(p, a.tol) for k, p in PAPER_PANEL.items()}
    rnd = [(p, *_time(p, a.tol)) for p in random_box(a.n_random, a.seed)]
    hard_p = n.Params(1e-3, 0.1, 1.0)
    hard = _time(hard_p, a.tol)
    cpu = {k: CPU.get(id(PAPER_PANEL[k])) for k in panel}
    pt = np.array([v[0] for v in panel.values() if v[0] is not None])
    pc = np.array([v for v in cpu.values() if v is not None])
    rt = np.array([t for _, t, _ in rnd if t is not None])
    rc = np.array([CPU[id(p)] for p, t, _ in rnd if t is not None])
    nan = float("nan")
    rows = [
        ("panel median [s]", float(np.median(pt)), float(np.median(pc)), 0.010),
        ("panel max [s]", float(pt.max()), float(pc.max()), 0.030),
        ("random-box median [s]", float(np.median(rt)), float(np.median(rc)), 0.030),
        (
            f"random-box p99 [s] (n = {rt.size})",
            float(np.percentile(rt, 99)),
            float(np.percentile(rc, 99)),
            1.0,
        ),
        (
            "lam=1e-3 alpha=0.1 beta=1 [s]",
            hard[0] if hard[0] is not None else nan,
            CPU.get(id(hard_p), nan),
            2.0,
        ),
    ]
    load1 = os.getloadavg()
    print(f"load average {load0[0]:.2f} at the start, {load1[0]:.2f} at the end (2 cores)")
    print(f"{'':36s} {'wall':>9s}   {'cpu':>9s}   {'target':>7s}   wall/target cpu/target")
    for name, v, c, target in rows:
        print(
            f"{name:36s} {v:9.4f}   {c:9.4f}   {target:7.3f}   {v / target:6.2f} {c / target:6.2f}"
        )
    for k, (t, it) in panel.items():
        print(
            f"  panel {k:16s} {t if t is not None else nan:8.4f} s wall "
            f"{cpu[k] if cpu[k] is not None else nan:8.4f} s cpu  iterations {it}"
        )
    fails = [(p, why) for p, t, why in rnd if t is None]
    for p, why in fails:
        print(f"  random failure {p}: {why}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(
                {
                    "tol": a.tol,
                    "seed": a.seed,
                    "load_average": [load0[0], load1[0]],
                    "targets": [
                        {"name": r[0], "wall_s": r[1], "cpu_s": r[2], "target_s": r[3]}
                        for r in rows
                    ],
                    "panel": {k: {"wall_s": v[0], "cpu_s": cpu[k]} for k, v in panel.items()},
                    "random": [
                        {**p.to_dict(), "wall_s": t, "cpu_s": CPU.get(id(p))} for p, t, _ in rnd
                    ],
                    "failures": [{**p.to_dict(), "why": w} for p, w in fails],
                },
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
