"""Generate the regression table shipped as softlube/verification/reference_table.json.

    python benchmarks/make_reference_table.py [--work results/reference_table]
        [--out verification/reference_table.json] [--tol 1e-8] [--workers 1] [--table-only]

Scenes across the box (smooth and patterned, small alpha, small and large lam, nonzero phase),
each solved by two independent methods: Newton (adaptive Hermite-Simpson with continuation)
and scipy's solve_bvp (collocation, its own mesh control), both at ``tol``. The error bar of a
kept scene, per quantity, is
max(|newton - bvp|, est_newton + est_bvp) (relative; c relative to max(|c|, h*)), and its
values are Newton's. The solves are two ``softlube.sweep`` runs (one per method, every
scene on its own) with their stores under --work (newton/, bvp/): an interrupted run
resumes and reuses finished scenes; the JSON table is rewritten at the end (--table-only
writes it from the scenes finished so far). A scene is kept iff the two methods
agree within 2 tol (each within its tol) on c, h*, mu.
solve_bvp fails at alpha = 0.02 above 3e5 nodes, so the smallest alpha here is 0.05.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
from pathlib import Path

# smooth across lam; patterns at three alpha x two amplitudes x two phases at four speeds;
# small alpha; large lam with a pattern
SCENES = sorted(
    {
        *((lam, 0.1, 0.0, 0.0) for lam in (0.01, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4)),
        *(
            (lam, alpha, beta, phase)
            for lam, alpha, beta, phase in itertools.product(
                (0.05, 0.3, 3.0, 100.0), (0.1, 0.3, 1.0), (0.5, 2.0), (0.0, 1.0)
            )
        ),
        *((lam, 0.05, beta, 0.0) for lam in (0.3, 3.0) for beta in (0.5, 2.0)),
        (1e4, 0.3, 4.0, 2.5),
        (1e3, 0.6, 4.0, 0.0),
        (0.5, 0.1, 1.0, 0.0),
    }
)
KEYS = ("lam", "alpha", "beta", "phase")


def rel(a, b, scale):
    return abs(a - b) / scale


def scene_row(case, newton, bvp):
    """The table row of one scene from its two sweep records (None where missing)."""
    row = dict(zip(KEYS, case, strict=True))
    for name, r in (("newton", newton), ("bvp", bvp)):
        if r is None or r["status"] != "ok":
            why = "not solved yet" if r is None else r["error"]
            row.update(status="failed", error=f"{name}: {why}"[:300])
            return row
    a, b = newton, bvp
    scale_c = max(abs(a["c"]), a["h_star"])
    diff = {
        "c": rel(a["c"], b["c"], scale_c),
        "h_star": rel(a["h_star"], b["h_star"], a["h_star"]),
        "mu": rel(a["mu"], b["mu"], a["mu"]),
        "load": abs(a["load"] - b["load"]),
    }
    est = a["error_estimate"] + b["error_estimate"]
    row.update(
        status="ok",
        c=a["c"],
        h_star=a["h_star"],
        mu=a["mu"],
        load=a["load"],
        error_bar={q: max(diff[q], est) for q in ("c", "h_star", "mu")},
        newton_vs_bvp=diff,
        error_estimate={"newton": a["error_estimate"], "bvp": b["error_estimate"]},
        nodes={"newton": a["nodes"], "bvp": b["nodes"]},
        wall_s=a["wall_s"] + b["wall_s"],
    )
    return row


def solve_scenes(work, tol, workers, table_only):
    """Both methods over SCENES through the sweep stores in ``work``; the rows."""
    from softlube.numerics.params import Params
    from softlube.numerics.sweeps.store import SweepStore
    from softlube.numerics.sweeps.sweep import sweep

    recs = {}
    for method in ("newton", "bvp"):
        store = Path(work) / method
        if table_only:
            records = SweepStore(store).records() if store.exists() else []
        else:
            records = sweep(
                [Params(*c) for c in SCENES],
                store=store,
                tol=tol,
                method=method,
                continuation=False,
                workers=workers,
            ).records
        for r in records:
            if r["settings"]["tol"] == tol:
                recs[(method, tuple(r["params"][k] for k in KEYS))] = r
    rows = []
    for case in SCENES:
        flat = {m: recs.get((m, case)) for m in ("newton", "bvp")}
        flat = {
            m: (
                None
                if r is None
                else {
                    **r.get("result", {}),
                    "status": r["status"],
                    "error": (r.get("error") or {}).get("message", ""),
                }
            )
            for m, r in flat.items()
        }
        rows.append(scene_row(case, flat["newton"], flat["bvp"]))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--work", default="results/reference_table", help="directory of the stores")
    ap.add_argument("--out", default="verification/reference_table.json")
    ap.add_argument("--tol", type=float, default=1e-8)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument(
        "--table-only",
        action="store_true",
        help="write the JSON table from the rows finished so far (no solving)",
    )
    a = ap.parse_args(argv)
    rows = solve_scenes(a.work, a.tol, a.workers, a.table_only)
    order = {c: i for i, c in enumerate(SCENES)}

    def agree(r):  # both methods within their tol: |newton - bvp| <= 2 tol for c, h*, mu
        return (
            r.get("status") == "ok"
            and max(r["newton_vs_bvp"][q] for q in ("c", "h_star", "mu")) <= 2 * a.tol
        )

    good = sorted(
        (r for r in rows if agree(r)), key=lambda r: order.get(tuple(r[k] for k in KEYS), 1e9)
    )
    dropped = [r for r in rows if not agree(r)]
    from softlube import __version__

    table = {
        "description": "softlube reference table: (lam, alpha, beta, phase) -> c, h_star, mu, load "
        "with relative error bars (c relative to max(|c|, h_star))",
        "generator": "benchmarks/make_reference_table.py",
        "softlube_version": __version__,
        "methods": ["newton", "bvp"],
        "tol": a.tol,
        "agreement": "a scene is kept iff |newton - bvp| <= 2 tol for c, h_star, mu; "
        "error_bar = max(|newton - bvp|, est_newton + est_bvp); values are newton's",
        "dropped": [
            {k: r.get(k) for k in (*KEYS, "status", "error", "newton_vs_bvp")} for r in dropped
        ],
        "scenes": [
            {
                k: r[k]
                for k in (
                    *KEYS,
                    "c",
                    "h_star",
                    "mu",
                    "load",
                    "error_bar",
                    "newton_vs_bvp",
                    "error_estimate",
                    "nodes",
                )
            }
            for r in good
        ],
    }
    out = Path(a.out)
    tmp = out.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(table, indent=1))
    os.replace(tmp, out)
    print(f"{len(good)} scenes written to {out} ({len(dropped)} dropped)")


if __name__ == "__main__":
    main()
