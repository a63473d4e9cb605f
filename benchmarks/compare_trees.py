"""Same answers, same speed? Two source trees of softlube solved case by case in one run.

    python benchmarks/compare_trees.py --before TREE [--after TREE]
                                       [--cases paper,grid,random,table,panel]
                                       [--scenes "lam,alpha,beta[,phase];..."]
                                       [--model full] [--method newton] [--p-cav 0] [--n-random 40] [--seed 0]
                                       [--tol 1e-8] [--repeat 1]
                                       [--out results/compare_trees.jsonl]

TREE is a checkout of softlube or a git revision of this repository (e.g. ``098e1f7``,
``main``): a revision is exported once with ``git archive`` into results/trees/<commit>.
A checkout has either the layout with top-level packages (`import numerics`, before 0.2)
or the current one (the checkout root is the package `softlube`, whatever the folders
inside it). --after defaults to this checkout. The cases: ``paper``
(reference_problems.PAPER_PANEL), ``grid`` (the 126-scene BOX_GRID), ``random``
(random_box(--n-random, --seed)), ``table`` (SOLVE_TABLE, the issue-2 table), ``panel``
(PANEL); ``--scenes`` adds the listed ones (set ``scenes``); ``--model``, ``--method`` and
``--p-cav`` are passed to ``solve`` (a tree that has not the
model fails every case). Each tree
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
import subprocess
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


def _solve(case, tol, model="full", p_cav=0.0, method="newton"):
    n = _NUMERICS
    kwargs = {} if model == "full" else {"model": model}
    if method != "newton":
        kwargs["method"] = method
    if p_cav != 0.0:
        kwargs["p_cav"] = p_cav
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        s = n.solve(n.Params(*case), tol=tol, **kwargs)
    except (n.ConvergenceError, ValueError) as exc:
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
    from softlube.numerics.reference_problems import (
        BOX_GRID,
        PANEL,
        PAPER_PANEL,
        SOLVE_TABLE,
        random_box,
    )

    unknown = set(names) - {"paper", "grid", "random", "table", "panel"}
    if unknown:
        raise SystemExit(f"--cases: unknown case sets {sorted(unknown)}")
    out = []
    if "paper" in names:
        out += [("paper", k, p) for k, p in PAPER_PANEL.items()]
    if "grid" in names:
        out += [("grid", f"{p.lam:g},{p.alpha:g},{p.beta:g},{p.phase:g}", p) for p in BOX_GRID]
    if "random" in names:
        out += [("random", f"{seed}:{i}", p) for i, p in enumerate(random_box(n_random, seed))]
    if "table" in names:
        out += [("table", f"{p.lam:g},{p.alpha:g},{p.beta:g}", p) for p in SOLVE_TABLE]
    if "panel" in names:
        out += [("panel", k, p) for k, p in PANEL.items()]
    return out


def _tree(spec: str, repo: Path) -> str:
    """A checkout directory as given, or the git revision ``spec`` of ``repo`` exported
    (once) into results/trees/<commit>."""
    if Path(spec).is_dir():
        return spec
    try:
        sha = subprocess.run(
            ["git", "-C", str(repo), "rev-parse", "--verify", spec + "^{commit}"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.strip()
    except subprocess.CalledProcessError:
        raise SystemExit(f"{spec!r} is neither a directory nor a git revision of {repo}") from None
    dest = Path("results/trees") / sha
    if not (dest / "__init__.py").exists() and not (dest / "numerics").is_dir():
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(
            ["git", "-C", str(repo), "archive", sha], check=True, capture_output=True
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    return str(dest)


def _rel(a, b):
    scale = [max(abs(a["c"]), abs(a["h_star"])), abs(a["h_star"]), abs(a["mu"])]
    return max(abs(a[k] - b[k]) / s for k, s in zip(("c", "h_star", "mu"), scale, strict=True))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    here = Path(__file__).resolve().parent.parent
    ap.add_argument(
        "--before", required=True, help="checkout or git revision of the reference tree"
    )
    ap.add_argument(
        "--after",
        default=str(here),
        help="checkout or git revision of the tree under test (default: this checkout)",
    )
    ap.add_argument(
        "--cases", default="paper,grid", help="comma list of: paper, grid, random, table, panel"
    )
    ap.add_argument(
        "--scenes", default="", help='extra scenes "lam,alpha,beta[,phase];..." (set scenes)'
    )
    ap.add_argument("--model", default="full", help="solve(model=...) on both sides")
    ap.add_argument("--method", default="newton", help="solve(method=...) on both sides")
    ap.add_argument("--p-cav", type=float, default=0.0, help="solve(p_cav=...) (cavitation)")
    ap.add_argument("--n-random", type=int, default=40, help="random-box scenes (cases random)")
    ap.add_argument("--seed", type=int, default=0, help="random_box seed (cases random)")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--repeat", type=int, default=1, help="solves per case and side (min time)")
    ap.add_argument("--out", default="results/compare_trees.jsonl")
    a = ap.parse_args(argv)
    before, after = _tree(a.before, here), _tree(a.after, here)
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = {}
    if out.exists():
        for line in out.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                key = (r.get("model", "full"), r.get("method", "newton"), r.get("p_cav", 0.0))
                if (*key, r.get("tol")) == (a.model, a.method, a.p_cav, a.tol):
                    done[(r["set"], r["name"])] = r
    # spawned, not forked: a forked worker inherits this process's modules, and _cases has
    # imported softlube (this checkout) here, so both sides would run the same tree
    spawn = multiprocessing.get_context("spawn")
    pools = {
        side: cf.ProcessPoolExecutor(1, mp_context=spawn, initializer=_load_tree, initargs=(root,))
        for side, root in (("before", before), ("after", after))
    }
    try:
        cases = _cases([c for c in a.cases.split(",") if c], a.n_random, a.seed)
        cases += [("scenes", s.strip(), s) for s in a.scenes.split(";") if s.strip()]
        for i, (group, name, p) in enumerate(cases):
            if (group, name) in done:
                continue
            case = (
                tuple(float(v) for v in p.split(","))
                if isinstance(p, str)
                else (p.lam, p.alpha, p.beta, p.phase)
            )
            order = ("before", "after") if i % 2 == 0 else ("after", "before")
            row = {
                "set": group,
                "name": name,
                "params": list(case),
                "model": a.model,
                "method": a.method,
                "p_cav": a.p_cav,
                "tol": a.tol,
            }
            for _ in range(a.repeat):
                for side in order:
                    r = pools[side].submit(_solve, case, a.tol, a.model, a.p_cav, a.method).result()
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
        est_change = max(
            abs(r["after"]["error_estimate"] - r["before"]["error_estimate"])
            / r["before"]["error_estimate"]
            for r in g
        )
        print(
            f"{group}: {len(g)} cases, max relative difference over (c, h*, mu) "
            f"{max(diffs):.2e} (largest difference/(sum of the two estimates) "
            f"{ratio_est:.2f}; largest relative change of error_estimate {est_change:.2e}); "
            f"identical iteration counts {same_iters}/{len(g)}; CPU-time "
            f"ratio after/before median {statistics.median(ratios):.3f}, "
            f"quartiles {ratios[len(ratios) // 4]:.3f}-{ratios[3 * len(ratios) // 4]:.3f}, "
            f"total {ta:.1f} s / {tb:.1f} s = {ta / tb:.3f}"
        )


if __name__ == "__main__":
    main()
