"""``softlube bench``: run the benchmarks (:mod:`softlube.verification.bench.suite`) and print what they measured.

Output: a table per scene and solver (tol, wall_s, error, converged) or, with ``--json``, ONE
JSON object {"work_precision": [rows...], "ratios": [...], "files": [...], ...}; the files
(JSON, CSV and the charts as PNG, PDF or SVG) are written to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import logging

from .output import add_figure_arguments, check_dpi, format_table
from .progress import bar_enabled, progress_bar

__all__ = ["DESCRIPTION", "add_arguments", "run"]

log = logging.getLogger(__name__)

DESCRIPTION = """\
Benchmarks of speed against accuracy. work-precision: each method (newton, bvp, shooting) and
model (rigid, homogenised, dry, auto) on a small panel at tol 1e-3 ... 1e-11: wall time
against the TRUE error (max relative over c, h*, mu, against the tightest solve of the best
independent method), a chart per scene (--format png|pdf|svg), a JSON/CSV table and the
speed ratios at equal accuracy from the same run. scaling: time per Newton step and per solve against N, and N
against 1/alpha and 1/lam. stability: over a (lam, beta) grid at a few alpha, which method
converges and how it fails. The full suites take from minutes (work-precision, scaling) to
about an hour (stability) on a shared 2-core machine; --quick is a short version. A progress
bar shows on stderr in a terminal (not with --json)."""


def add_arguments(ap) -> None:
    from .names import BENCH_SUITES as SUITES

    ap.add_argument(
        "--quick",
        action="store_true",
        help="two scenes at tol 1e-3 and 1e-5 (under a minute on an idle machine)",
    )
    ap.add_argument("--smoke", action="store_true", help=argparse.SUPPRESS)  # for the tests
    ap.add_argument(
        "--suite",
        action="append",
        choices=[*SUITES, "all"],
        default=None,
        help="which benchmark; repeatable; 'all' for every one (default: work-precision)",
    )
    ap.add_argument(
        "--out",
        metavar="DIR",
        default="bench-results",
        help="directory for the JSON, CSV and chart files (created if missing)",
    )
    ap.add_argument(
        "--json",
        action="store_true",
        help="print ONE JSON object (per scene and solver: tol, wall_s, error, "
        "converged; the ratios; the files written) instead of tables",
    )
    add_figure_arguments(ap, dpi=110)


def _files(res):
    out = []
    for v in res.values():
        if isinstance(v, dict):
            out += v.get("charts", [])
    return out


def run(a) -> int:
    from ..verification.bench.suite import SUITES, _clean, planned_steps, run_bench

    suites = a.suite or ["work-precision"]
    if "all" in suites:
        suites = list(SUITES)
    dpi = check_dpi(a.dpi)
    total = planned_steps(suites, quick=a.quick, smoke=a.smoke)
    with progress_bar("bench", total, enabled=bar_enabled(a)) as bar:

        def step(message):
            log.info(message)
            bar.set_postfix_str(message.split(":")[0])
            bar.update(1)

        res = run_bench(
            a.out, suites, quick=a.quick, smoke=a.smoke, log=step, fmt=a.format, dpi=dpi
        )
    wp = res.get("work-precision")
    keys = ("scene", "solver", "tol", "wall_s", "error", "converged")
    if a.json:
        d = {
            "suites": suites,
            "out": a.out,
            "wall_s": res["wall_s"],
            "matplotlib": res["matplotlib"],
            "files": _files(res),
        }
        if wp:
            d["work_precision"] = [
                {k: r[k] for k in (*keys, "error_estimate", "failure")} for r in wp["rows"]
            ]
            d["ratios"] = wp["ratios"]
        if "scaling" in res:
            d["scaling"] = res["scaling"]
        if "stability" in res:
            d["stability_summary"] = res["stability"]["summary"]
        print(json.dumps(_clean(d)))
        return 0
    if wp:
        print(" ".join(f"{k:>12s}" for k in keys))
        for r in wp["rows"]:
            print(
                " ".join(
                    f"{r[k]:>12.3g}" if isinstance(r[k], float) else f"{r[k]!s:>12s}" for k in keys
                )
            )
        for q in wp["ratios"]:
            if q["ratios"]:
                print(
                    f"ratio {q['solver']}/newton at equal error on {q['scene']}: median "
                    f"{q['median_ratio']:.3g}, min {q['min_ratio']:.3g}"
                )
    if "scaling" in res:
        s = res["scaling"]
        print(
            format_table(
                [
                    ("newton step slope vs N", s["per_step"]["slope_step"]),
                    ("bordered solve slope vs N", s["per_step"]["slope_solve"]),
                ]
            )
        )
    if "stability" in res:
        for m, v in res["stability"]["summary"].items():
            print(
                f"stability {m}: {v['converged']}/{v['total']} converged; failures "
                f"{v['failures'] or 'none'}"
            )
    print(f"files in {a.out}: {', '.join(_files(res)) or '(JSON/CSV only)'}")
    return 0
