"""softlube verify: run the verification checks, print the table, exit 0 iff all pass.

    softlube verify [--quick] [--only NAME ...] [--json] [--out DIR] [--no-figures]
    softlube verify --solver module:function [--solver-tol T]

Progress goes to stderr; --json prints the list of records instead of the table; --out DIR
writes report.md, records.json and one figure per fit (needs matplotlib). --solver checks a
user's fn(lam, alpha, beta, phase) -> (c, h_star, mu) against the shipped reference table.
Exit codes: 0 all passed, 1 a check failed, 2 invalid input.
"""

from __future__ import annotations

import json
import sys

from .output import DEFAULT_DPI, add_figure_arguments, check_dpi
from .progress import bar_enabled, progress_bar

__all__ = ["DESCRIPTION", "HELP", "add_arguments", "run"]

SOLVER_TOL = 1e-6  # --solver-tol's default

HELP = "check numerics against asymptotics and the paper's claims (exit 0 iff all pass)"
DESCRIPTION = """\
Runs the verification checks (each measured from the full numerics) and prints one line per
check: expected, measured, deviation, tolerance, pass/FAIL (and the verdict for the paper's
claims). --quick runs the quick group (< 60 s), the default the full one (~5-10 min on 2
cores); progress goes to stderr (a bar in a terminal). --out DIR writes report.md,
records.json and a figure per fit (needs matplotlib; --format png|pdf|svg, --dpi).
--solver module:function checks fn(lam, alpha, beta, phase) -> (c, h_star, mu) against the
shipped reference table instead.
Exit codes: 0 all passed, 1 a check failed, 2 invalid input."""


def add_arguments(v) -> None:
    """The ``verify`` options, added to an argparse parser."""
    v.add_argument("--quick", action="store_true", help="the quick group only (< 60 s)")
    v.add_argument("--only", nargs="+", metavar="NAME", help="run only these checks")
    v.add_argument("--list", action="store_true", help="list the checks and their groups")
    v.add_argument("--json", action="store_true", help="print the records as JSON")
    v.add_argument(
        "--out", metavar="DIR", help="write report.md, records.json and a figure per fit"
    )
    v.add_argument("--no-figures", action="store_true", help="with --out: no figures")
    add_figure_arguments(v)
    v.add_argument(
        "--solver",
        metavar="MODULE:FUNCTION",
        help="check fn(lam, alpha, beta, phase) -> (c, h_star, mu) against the table",
    )
    v.add_argument(
        "--solver-tol",
        type=float,
        default=None,
        metavar="T",
        help=f"relative tolerance for --solver (default: {SOLVER_TOL:g})",
    )


def _progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def _run_checks(a, registry):
    """The records of the chosen checks; a progress bar in a terminal (without --json), the
    per-check lines on stderr otherwise."""
    group = "quick" if a.quick else "full"
    if not bar_enabled(a):
        return registry.run(group, only=a.only, progress=_progress)
    n = len(a.only) if a.only else len(registry.checks_of(group))
    with progress_bar("verify", n, unit="check") as bar:

        def started(msg):
            bar.set_postfix_str(msg.split("] ", 1)[-1].removesuffix(" ..."))

        def done(i, n, rec):
            bar.update(1)
            if not rec.passed:
                bar.write(f"[{i}/{n}] {rec.name}: FAIL")

        return registry.run(group, only=a.only, progress=started, done=done)


def run(a) -> int:
    from ..verification import registry, report

    if a.list:
        for name, fn in registry.checks_of("full").items():
            group = "quick" if name in registry.checks_of("quick") else "full"
            print(f"{name:32s} {group:5s}  {(fn.__doc__ or '').strip().splitlines()[0]}")
        return 0
    if a.out is None and (a.format != "png" or a.dpi != DEFAULT_DPI):
        raise ValueError("--format and --dpi are for the figures of --out DIR, which is not given")
    if a.solver:
        from ..verification.reference_table import check_solver, load_solver

        solver = load_solver(a.solver)
        tol = SOLVER_TOL if a.solver_tol is None else a.solver_tol
        if bar_enabled(a):
            with progress_bar("verify --solver", unit="scene") as bar:
                records = check_solver(
                    solver, tol, progress=lambda m: bar.update(1), stdout_fails=a.json
                )
        else:
            records = check_solver(solver, tol, progress=_progress, stdout_fails=a.json)
    else:
        records = _run_checks(a, registry)
    if a.out:
        try:
            info = report.write_report(
                records, a.out, figures=not a.no_figures, fmt=a.format, dpi=check_dpi(a.dpi)
            )
        except RuntimeError as exc:  # matplotlib missing
            print(f"softlube: error: {exc}", file=sys.stderr)
            return 2
        _progress(f"wrote {info['report']}, {info['json']} and {info['figures']} figures")
    if a.json:
        print(json.dumps([r.to_dict() for r in records]))
    else:
        print(report.table(records))
    return 0 if all(r.passed for r in records) else 1
