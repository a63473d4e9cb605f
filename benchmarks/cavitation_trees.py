"""The cavitation model in one source tree: the issue-2 table and a seeded box sample.

    python benchmarks/cavitation_trees.py run --tree DIR --out FILE.jsonl
                                          [--n-random 50] [--seed 42] [--tol 1e-6]
                                          [--cpu-limit 300] [--timeout 3600] [--no-table]
                                          [--reverse] [--retry-timeouts] [--only-ok-in F]
    python benchmarks/cavitation_trees.py compare BEFORE.jsonl AFTER.jsonl[,AFTER2.jsonl]
                                          [--ref-timeout 120] [--checks CHECKS.jsonl]
                                          (a measurement, not a test)

``run`` solves every point of ``reference_problems.SOLVE_TABLE`` and of
``random_box(n_random, seed)`` with model "cavitation" (p_cav = 0) using the softlube tree
at DIR (a checkout, e.g. ``git worktree add ../before <commit>``), each point in its own
subprocess with a limit on its CPU time (--cpu-limit, the measure that a loaded machine
does not distort) and a wall-clock safety limit (--timeout); one JSON line per point is
appended to FILE as it
finishes (an interrupted run resumes; ``--reverse`` takes the points from the end, so that a
second process with its own FILE shares the work; ``--retry-timeouts`` recomputes the points
recorded as a timeout; ``--only-ok-in F`` solves only the points that converged in the run F,
e.g. the reference tree's, cheapest first by its CPU time; ``--shard K N`` only every N-th
point from the K-th, so that N processes share the run). ``compare`` pairs two such files point by point:
which converged on each side, and, for every point that converged on the second side,
the independent zone-shooting reference (tests/references/cavitation_zones.py, started at
the answer's (c, h*), as ``cavitation_box_check.py`` does) and the answer's largest
relative difference from it over (c, h*, mu).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

_ONE = r"""
import importlib.util, json, sys
root = sys.argv[1]
spec = importlib.util.spec_from_file_location(
    "softlube", root + "/__init__.py", submodule_search_locations=[root])
mod = importlib.util.module_from_spec(spec)
sys.modules["softlube"] = mod
spec.loader.exec_module(mod)
from softlube import numerics as n
lam, alpha, beta, phase, tol = map(float, sys.argv[2:7])
try:
    s = n.solve(n.Params(lam, alpha, beta, phase), tol=tol, model="cavitation")
except n.ConvergenceError as exc:
    print(json.dumps({"ok": False, "error": type(exc).__name__,
                      "stage": exc.stage, "message": exc.message[:200],
                      "iterations": exc.iterations}))
    raise SystemExit(0)
print(json.dumps({"ok": True, "c": s.c, "h_star": s.h_star, "mu": s.mu,
                  "error_estimate": s.error_estimate, "nodes": s.nodes,
                  "iterations": s.iterations, "wall_s": s.wall_s,
                  "cavitated_zones": [[a, None if b == float("inf") else b]
                                      for a, b in s.cavitated_zones],
                  "file": n.__file__}))
"""


def _points(n_random: int, seed: int, table: bool):
    from softlube.numerics.reference_problems import SOLVE_TABLE, random_box

    out = [("table", p) for p in SOLVE_TABLE] if table else []
    return out + [(f"random{seed}", p) for p in random_box(n_random, seed)]


def _key(group, p) -> str:
    return f"{group}:{p.lam!r},{p.alpha!r},{p.beta!r},{p.phase!r}"


def _run(a) -> None:
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = set()
    if out.exists():
        rows = [json.loads(s) for s in out.read_text().splitlines() if s.strip()]
        last = {r["key"]: r for r in rows}
        done = {k for k, r in last.items() if not (a.retry_timeouts and _timed_out(r))}
    tree = str(Path(a.tree).resolve())
    points = _points(a.n_random, a.seed, not a.no_table)
    if a.only_ok_in:
        ref = {k: r for k, r in _load(a.only_ok_in).items() if r["ok"]}
        points = [(g, p) for g, p in points if _key(g, p) in ref]
        # the cheapest first (the reference run's CPU time): most points per hour
        points.sort(key=lambda gp: ref[_key(*gp)]["cpu"])
    k_shard, n_shard = a.shard
    points = [gp for i, gp in enumerate(points) if i % n_shard == k_shard]
    for group, p in reversed(points) if a.reverse else points:
        key = _key(group, p)
        if key in done:
            continue
        args = [str(v) for v in (p.lam, p.alpha, p.beta, p.phase, a.tol)]
        t0, c0 = time.perf_counter(), _children_cpu()
        try:
            r = subprocess.run(
                [sys.executable, "-c", _ONE, tree, *args],
                capture_output=True,
                text=True,
                timeout=a.timeout,
                preexec_fn=_cpu_limit(a.cpu_limit),
            )
            lines = r.stdout.strip().splitlines()
            res = (
                json.loads(lines[-1])
                if lines
                else {"ok": False, "error": "crash", "message": r.stderr.strip()[-200:]}
            )
            if not lines and r.returncode == -24:  # SIGXCPU: the CPU limit
                res = {"ok": False, "error": "timeout", "message": f"cpu > {a.cpu_limit:g} s"}
        except subprocess.TimeoutExpired:
            res = {"ok": False, "error": "timeout", "message": f"timeout after {a.timeout:g} s"}
        res.update(
            key=key,
            group=group,
            params=[p.lam, p.alpha, p.beta, p.phase],
            wall=time.perf_counter() - t0,
            cpu=_children_cpu() - c0,
        )
        with out.open("a") as fh:
            fh.write(json.dumps(res) + "\n")
        print(
            f"{key}: {'ok' if res['ok'] else res['error']} ({res['wall']:.1f} s)",
            file=sys.stderr,
            flush=True,
        )


def _timed_out(row: dict) -> bool:
    return not row["ok"] and row.get("error") == "timeout"


def _cpu_limit(seconds: float):
    """A preexec_fn that limits the child's CPU time (SIGXCPU past it)."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_CPU, (int(seconds), int(seconds) + 5))

    return limit


def _children_cpu() -> float:
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return ru.ru_utime + ru.ru_stime


def _load(path) -> dict:
    return {
        r["key"]: r for r in map(json.loads, Path(path).read_text().splitlines()) if r.get("key")
    }


def _compare(a) -> None:
    import importlib.util

    # the zone check of benchmarks/cavitation_box_check.py (a script beside this one)
    spec = importlib.util.spec_from_file_location(
        "cavitation_box_check", Path(__file__).resolve().parent / "cavitation_box_check.py"
    )
    box_check = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(box_check)
    check = box_check.check

    before = _load(a.before)
    after = {}
    for f in a.after.split(","):
        after.update(_load(f))
    cache = _load(a.checks) if a.checks and Path(a.checks).exists() else {}
    keys = [k for k in before if k in after]
    lost = [k for k in keys if before[k]["ok"] and not after[k]["ok"]]
    gained = [k for k in keys if after[k]["ok"] and not before[k]["ok"]]
    print(
        f"{len(keys)} points: converged before {sum(before[k]['ok'] for k in keys)}, "
        f"after {sum(after[k]['ok'] for k in keys)}; lost {len(lost)}, gained {len(gained)}"
    )
    for k in lost:
        print(f"  LOST {k}: {after[k].get('stage', '')} {after[k].get('message', '')[:120]}")
    for k in gained:
        print(f"  gained {k}")
    worst = 0.0
    for k in [k for k in keys if after[k]["ok"]]:
        r = after[k]
        lam, alpha, beta, phase = r["params"]
        res = {
            "lam": lam,
            "alpha": alpha,
            "beta": beta,
            "phase": phase,
            **{q: r[q] for q in ("c", "h_star", "mu", "error_estimate", "nodes")},
            "cavitated_zones": r["cavitated_zones"],
        }
        row = cache.get(k)
        if row is None:
            row = {"key": k, **check(res, a.ref_timeout)}
            if a.checks:
                with open(a.checks, "a") as fh:
                    fh.write(json.dumps(row) + "\n")
        d = row.get("diff", float("nan"))
        if row["status"] == "ok":
            worst = max(worst, d)
        b = before[k]
        db = (
            max(abs(b[q] - r[q]) / max(abs(b[q]), 1e-300) for q in ("c", "h_star", "mu"))
            if b["ok"]
            else float("nan")
        )
        ratio = r["cpu"] / b["cpu"] if b["ok"] else float("nan")
        print(
            f"  {k}: reference {row['status']} diff {d:.2e} (est {r['error_estimate']:.1e}); "
            f"vs before {db:.1e}; cpu {b['cpu']:.1f} -> {r['cpu']:.1f} s ({ratio:.2f}); "
            f"iterations {b.get('iterations', '-')} -> {r['iterations']}",
            flush=True,
        )
    print(f"largest difference from the zone reference: {worst:.2e}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--tree", required=True)
    r.add_argument("--out", required=True)
    r.add_argument("--n-random", type=int, default=50)
    r.add_argument("--seed", type=int, default=42)
    r.add_argument("--tol", type=float, default=1e-6)
    r.add_argument("--cpu-limit", type=float, default=300.0)
    r.add_argument("--timeout", type=float, default=3600.0)
    r.add_argument("--no-table", action="store_true")
    r.add_argument("--reverse", action="store_true", help="the points in reverse order")
    r.add_argument("--retry-timeouts", action="store_true")
    r.add_argument("--only-ok-in", default=None, metavar="F")
    r.add_argument("--shard", type=int, nargs=2, default=(0, 1), metavar=("K", "N"))
    c = sub.add_parser("compare")
    c.add_argument("before")
    c.add_argument("after")
    c.add_argument("--ref-timeout", type=float, default=120.0)
    c.add_argument("--checks", default=None, help="JSONL cache of the zone checks (resumes)")
    a = ap.parse_args(argv)
    (_run if a.cmd == "run" else _compare)(a)


if __name__ == "__main__":
    main()
