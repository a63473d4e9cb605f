"""Same answers, same speed? Two source trees of softlube solved case by case in one run.

    python benchmarks/compare_trees.py --before DIR [--after DIR] [--cases grid,paper,random]
                                       [--n-random 40] [--seed 0] [--tol 1e-8] [--repeat 1]
                                       [--out results/compare_trees.jsonl]

DIR is a checkout of softlube (e.g. `git worktree add ../before <commit>`): either the
layout with top-level packages (`import numerics`, before 0.2) or the current one (the
checkout root is the package `softlube`). --after defaults to this checkout. Each tree
runs in its own worker process; the two solve each case one after the other, alternating
which goes first, so the machine's load falls on both alike; with --repeat K each side
solves each case K times (alternating) and the smallest CPU time is kept. Finished rows are appended
to the JSONL file (an interrupted run resumes). Reports the largest relative difference
over (c, h*, mu), that difference against the sum of the two solves' error estimates
(a change within the estimates is a change within the accuracy contract), and the
distribution of the CPU-time ratio after/before (CPU time of
the worker process: less sensitive than wall time to other load on a shared machine).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import importlib
import importlib.util
import json
import multiprocessing
import os
import statistics
import sys
import time
from pathlib import Path

_NUMERICS = None


def _load_tree(root: str):
    """Import the numerics package of the tree at root into this (worker) process."""
    global _NUMERICS
    root = Path(root).resolve()
    if (root / "__init__.py").exists():  # current layout: the root is the package
        spec = importlib.util.spec_from_file_location(
            "softlube", root / "__init__.py", submodule_search_locations=[str(root)]
        )
        mod = importlib.util.module_from_spec(spec)
        sys.modules["softlube"] = mod
        spec.loader.exec_module(mod)
        _NUMERICS = importlib.import_module("softlube.numerics")
    else:  # top-level packages
        sys.path.insert(0, str(root))
        _NUMERICS = importlib.import_module("numerics")
    # warm up (imports, numba's cache load, first calls) so that the first case is not timed
    # with them
    _NUMERICS.solve(_NUMERICS.Params(5.0, 0.1, 0.0), tol=1e-6)


def _solve(case, tol):
    n = _NUMERICS
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        s = n.solve(n.Params(*case), tol=tol)
    except n.ConvergenceError as exc:
        return {
            "ok": False,
            "error": str(exc)[:200],
            "wall_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0,
        }
    return {
        "ok": True,
        "c": s.c,
        "h_star": s.h_star,
        "mu": s.mu,
        "wall_s": s.wall_s,
        "cpu_s": time.process_time() - c0,
        "error_estimate": s.error_estimate,
        "nodes": s.nodes,
        "iterations": s.iterations,
        "file": n.__file__,
    }


def _cases(names, n_random=40, seed=0):
    from softlube.numerics.reference_problems import BOX_GRID, PAPER_PANEL, random_box

    out = []
    if "paper" in names:
        out += [("paper", k, p) for k, p in PAPER_PANEL.items()]
    if "grid" in names:
        out += [("grid", f"{p.lam:g},{p.alpha:g},{p.beta:g},{p.phase:g}", p) for p in BOX_GRID]
    if "random" in names:
        out += [("random", f"{seed}:{i}", p) for i, p in enumerate(random_box(n_random, seed))]
    return out


def _rel(a, b):
    scale = [max(abs(a["c"]), abs(a["h_star"])), abs(a["h_star"]), abs(a["mu"])]
    return max(abs(a[k] - b[k]) / s for k, s in zip(("c", "h_star", "mu"), scale, strict=True))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", required=True, help="checkout of the reference tree")
    ap.add_argument(
        "--after",
        default=str(Path(__file__).resolve().parent.parent),
        help="checkout of the tree under test (default: this one)",
    )
    ap.add_argument("--cases", default="paper,grid", help="comma list of: paper, grid, random")
    ap.add_argument("--n-random", type=int, default=40, help="random-box scenes (cases random)")
    ap.add_argument("--seed", type=int, default=0, help="random_box seed (cases random)")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--repeat", type=int, default=1, help="solves per case and side (min time)")
    ap.add_argument("--out", default="results/compare_trees.jsonl")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = {}
    if out.exists():
        for line in out.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                done[(r["set"], r["name"])] = r
    # spawned, not forked: a forked worker inherits this process's modules, and _cases has
    # imported softlube (this checkout) here, so both sides would run the same tree
    spawn = multiprocessing.get_context("spawn")
    pools = {
        side: cf.ProcessPoolExecutor(1, mp_context=spawn, initializer=_load_tree, initargs=(root,))
        for side, root in (("before", a.before), ("after", a.after))
    }
    try:
        for i, (group, name, p) in enumerate(_cases(a.cases.split(","), a.n_random, a.seed)):
            if (group, name) in done:
                continue
            case = (p.lam, p.alpha, p.beta, p.phase)
            order = ("before", "after") if i % 2 == 0 else ("after", "before")
            row = {"set": group, "name": name, "params": list(case)}
            for _ in range(a.repeat):
                for side in order:
                    r = pools[side].submit(_solve, case, a.tol).result()
                    if side not in row or r["cpu_s"] < row[side]["cpu_s"]:
                        row[side] = r
            with out.open("a") as fh:
                fh.write(json.dumps(row) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
            done[(group, name)] = row
            print(
                f"{group} {name}: cpu {row['before']['cpu_s']:.3f} s -> "
                f"{row['after']['cpu_s']:.3f} s",
                file=sys.stderr,
            )
    finally:
        for pool in pools.values():
            pool.shutdown()
    rows = list(done.values())
    same = [r["name"] for r in rows if r["before"].get("file") == r["after"].get("file")]
    if same:
        print(f"WARNING: both sides imported the same package in {len(same)} cases: {same[:3]}")
    both = [r for r in rows if r["before"]["ok"] and r["after"]["ok"]]
    print(
        f"{len(rows)} cases; both converged: {len(both)}; "
        f"before only: {sum(r['before']['ok'] and not r['after']['ok'] for r in rows)}; "
        f"after only: {sum(r['after']['ok'] and not r['before']['ok'] for r in rows)}"
    )
    for group in sorted({r["set"] for r in both}):
        g = [r for r in both if r["set"] == group]
        diffs = [_rel(r["before"], r["after"]) for r in g]
        ratios = sorted(r["after"]["cpu_s"] / r["before"]["cpu_s"] for r in g)
        tb = sum(r["before"]["cpu_s"] for r in g)
        ta = sum(r["after"]["cpu_s"] for r in g)
        same_iters = sum(r["before"]["iterations"] == r["after"]["iterations"] for r in g)
        est = [
            r["before"].get("error_estimate", float("nan"))
            + r["after"].get("error_estimate", float("nan"))
            for r in g
        ]
        ratio_est = max(d / e for d, e in zip(diffs, est, strict=True))
        print(
            f"{group}: {len(g)} cases, max relative difference over (c, h*, mu) "
            f"{max(diffs):.2e} (largest difference/(sum of the two estimates) "
            f"{ratio_est:.2f}); identical iteration counts {same_iters}/{len(g)}; CPU-time "
            f"ratio after/before median {statistics.median(ratios):.3f}, "
            f"quartiles {ratios[len(ratios) // 4]:.3f}-{ratios[3 * len(ratios) // 4]:.3f}, "
            f"total {ta:.1f} s / {tb:.1f} s = {ta / tb:.3f}"
        )


if __name__ == "__main__":
    main()
