"""Check a cavitation sweep's answers against the independent zone-shooting reference.

    python benchmarks/cavitation_box_check.py STORE [--out FILE.jsonl] [--timeout 300]
                                         [--lam-max L] [--shard K N]   (a measurement, not a test)

STORE is a ``softlube.sweep`` store written by ``benchmarks/box_sweep.py --model
cavitation``. For every point that converged there, the zone reference
(tests/references/cavitation_zones.py: mesh-free shooting through the Elrod-Adams zones, which
shares no code with the solver) is started at the answer's (c, h*): first its two residuals
at that (c, h*) (inlet match, load - 4/3), then its Newton (``solve_zones``) to 1e-12. Per
point it records both, the relative differences of c (relative to max(|c|, h*), as the
reference does), h* and mu, and the number of cavities in each. A steady state of the
continuous problem is a root of the reference's residuals, so a solver answer whose
residual is large, or from which the reference converges elsewhere, is not one.

One JSON line per point is appended to --out as soon as it is done, so an interrupted run
resumes (points already in --out are skipped). A point whose reference solve runs past
--timeout seconds is recorded as "timeout". --lam-max checks only points with lam <= L;
--shard K N only the points whose place in the store's sorted listing is K mod N (N
processes, each with its own --out, share the work).
Prints a summary: how many points agree within their own error estimate, within 1e-6, and
which do not.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import time
from pathlib import Path

# the reference is test code (tests/references/, not installed): put tests/ on the path
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from references import cavitation_zones as Z


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout


def points(store: Path):
    for f in sorted((store / "points").glob("*.json")):
        r = json.loads(f.read_text())
        if r["status"] == "ok":
            yield r["key"], r["result"]


def check(res: dict, timeout: float) -> dict:
    sc = Z.Scene(res["lam"], res["alpha"], res["beta"], res["phase"])
    st = Z.Settings()
    row = {
        k: res[k]
        for k in ("lam", "alpha", "beta", "phase", "c", "h_star", "mu", "error_estimate", "nodes")
    }
    row["solver_cavities"] = len(res["cavitated_zones"])
    t0 = time.perf_counter()
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(int(timeout))
    try:
        row["residual_at_answer"] = [float(v) for v in Z.residual(res["c"], res["h_star"], sc, st)]
        z = Z.solve_zones(sc, res["c"], res["h_star"], st)
        signal.alarm(0)
        row.update(
            status="ok",
            ref_c=z.c,
            ref_h_star=z.h_star,
            ref_mu=z.mu,
            ref_cavities=len(z.cavities),
            diff_c=abs(z.c - res["c"]) / max(abs(z.c), z.h_star),
            diff_h_star=abs(z.h_star - res["h_star"]) / z.h_star,
            diff_mu=abs(z.mu - res["mu"]) / z.mu,
        )
        row["diff"] = max(row["diff_c"], row["diff_h_star"], row["diff_mu"])
    except _Timeout:
        row["status"] = "timeout"
    except Exception as e:  # the reference's own failure (no admissible zones, Newton)
        signal.alarm(0)
        row.update(status="reference failed", error=f"{type(e).__name__}: {e}"[:300])
    row["wall_s"] = time.perf_counter() - t0
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("store", type=Path)
    ap.add_argument(
        "--out", type=Path, default=None, help="JSON lines (default STORE/zone_check.jsonl)"
    )
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--lam-max", type=float, default=float("inf"))
    ap.add_argument("--shard", type=int, nargs=2, default=(0, 1), metavar=("K", "N"))
    a = ap.parse_args(argv)
    k_shard, n_shard = a.shard
    out = a.out or a.store / "zone_check.jsonl"
    done = {}
    if out.exists():
        for line in out.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                done[r["key"]] = r
    for i, (key, res) in enumerate(points(a.store)):
        if key in done or res["lam"] > a.lam_max or i % n_shard != k_shard:
            continue
        row = {"key": key, **check(res, a.timeout)}
        with out.open("a") as f:
            f.write(json.dumps(row) + "\n")
        done[key] = row
        print(
            f"lam={row['lam']:.4g} alpha={row['alpha']:.3f} beta={row['beta']:.3f}: "
            f"{row['status']} diff={row.get('diff', float('nan')):.2e} "
            f"est={row['error_estimate']:.1e} cavities {row['solver_cavities']}/"
            f"{row.get('ref_cavities', '-')} ({row['wall_s']:.1f} s)",
            flush=True,
        )
    rows = [r for r in done.values() if r["lam"] <= a.lam_max]  # this --out's points
    ok = [r for r in rows if r["status"] == "ok"]
    within_est = [r for r in ok if r["diff"] <= max(r["error_estimate"], 1e-10)]
    within_1e6 = [r for r in ok if r["diff"] <= 1e-6]
    print(
        f"{len(rows)} checked: {len(ok)} reference converged ({len(within_est)} within the "
        f"solver's estimate, {len(within_1e6)} within 1e-6), "
        f"{sum(r['status'] == 'timeout' for r in rows)} timeouts, "
        f"{sum(r['status'] == 'reference failed' for r in rows)} reference failures"
    )
    for r in sorted(ok, key=lambda r: -r["diff"])[:10]:
        if r["diff"] > 1e-6:
            print(
                f"  differs: lam={r['lam']:.4g} alpha={r['alpha']:.3f} beta={r['beta']:.3f} "
                f"phase={r['phase']:.3f}: diff {r['diff']:.2e} (c {r['diff_c']:.1e}, h* "
                f"{r['diff_h_star']:.1e}, mu {r['diff_mu']:.1e}), est {r['error_estimate']:.1e}, "
                f"residual {r['residual_at_answer']}, cavities {r['solver_cavities']}/"
                f"{r['ref_cavities']}"
            )


if __name__ == "__main__":
    main()
