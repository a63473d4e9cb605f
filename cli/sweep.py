"""``softlube sweep``: a resumable parameter sweep from the command line.

Solves the full problem p' = lam (h - h*)/h^3, h = p + x^2 + (beta/2) cos(pi x/alpha + phase)
- c, int p = 4/3 on the product of the --lam, --alpha, --beta, --phase values (softlube.sweep
in Python): each line along lam (or beta) is one continuation path (every point starts from
its neighbour's solution), lines run in parallel, every result is written to --out as it
finishes (one JSON file per point, atomically), and rerunning the same command resumes:
finished points are skipped; points computed with another tol, method or softlube version
are recomputed. Failed points are recorded with their error (exit code 3).

SPEC: a value (0.5), a list (0.1,0.2,0.5), or start:stop:num (linear) / start:stop:numlog
(log spaced, num <= 10000), e.g. --lam 0.01:100:9log.
"""

from __future__ import annotations

import json
import math
import sys

from .names import METHODS
from .output import add_figure_arguments, plot_target

__all__ = ["DESCRIPTION", "HELP", "add_arguments", "parse_spec", "run"]

HELP = "a resumable sweep over a grid of (lam, alpha, beta, phase)"
DESCRIPTION = __doc__.split("\n\n", 1)[1]

DEFAULTS = {
    "lam": "0.05:5:5log",
    "alpha": "0.1",
    "beta": "0,1",
    "phase": "0",
    "out": "softlube-sweep",
}
TABLE_KEYS = (
    "lam",
    "alpha",
    "beta",
    "phase",
    "status",
    "mu",
    "c",
    "h_star",
    "error_estimate",
    "iterations",
    "start",
)


#: the most values one SPEC may list (a grid of such lines is already far past a sweep's reach)
MAX_SPEC_VALUES = 10_000


def parse_spec(text: str, name: str) -> tuple[float, ...]:
    """Values of a SPEC (see the module docstring); ValueError naming ``name`` otherwise."""
    import numpy as np

    s = str(text).strip()
    usage = f"{name} must be a value, a list a,b,c, or start:stop:num[log], got {text!r}"
    try:
        if ":" in s:
            parts = s.split(":")
            if len(parts) != 3:
                raise ValueError
            log = parts[2].endswith("log")
            start, stop = float(parts[0]), float(parts[1])
            num = int(parts[2][:-3] if log else parts[2])
            if num < 1:
                raise ValueError
            if num > MAX_SPEC_VALUES:  # np.geomspace would allocate them first (745 GiB at 1e11)
                raise ValueError(
                    f"{name}: start:stop:num lists at most {MAX_SPEC_VALUES} values, got {num}"
                )
            if log:
                if not (start > 0 and stop > 0):
                    raise ValueError(f"{name}: log spacing needs start, stop > 0, got {text!r}")
                vals = np.geomspace(start, stop, num)
            else:
                vals = np.linspace(start, stop, num)
        else:
            vals = [float(v) for v in s.split(",")]
    except ValueError as exc:
        raise ValueError(str(exc) if str(exc).startswith(name) else usage) from None
    out = tuple(float(v) for v in vals)
    if not out or not all(math.isfinite(v) for v in out):
        raise ValueError(usage)
    return out


def add_arguments(ap) -> None:
    ap.add_argument(
        "--lam",
        default=DEFAULTS["lam"],
        metavar="SPEC",
        help="speeds lam > 0: a SPEC (value, list a,b,c or start:stop:num[log])",
    )
    ap.add_argument(
        "--alpha",
        default=DEFAULTS["alpha"],
        metavar="SPEC",
        help="pattern half-wavelengths a/ell > 0, a SPEC",
    )
    ap.add_argument(
        "--beta",
        default=DEFAULTS["beta"],
        metavar="SPEC",
        help="pattern amplitudes 2Rb/ell^2 (any real), a SPEC",
    )
    ap.add_argument(
        "--phase",
        default=DEFAULTS["phase"],
        metavar="SPEC",
        help="pattern phases, (beta/2) cos(pi x/alpha + phase), a SPEC",
    )
    ap.add_argument(
        "--out",
        default=DEFAULTS["out"],
        metavar="DIR",
        help="result store, created if absent; rerun to resume",
    )
    ap.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes (default: the CPU count; 1 runs in this process)",
    )
    ap.add_argument(
        "--along",
        choices=("lam", "beta"),
        default="lam",
        help="continuation direction of each line of the grid",
    )
    ap.add_argument(
        "--tol",
        type=float,
        default=1e-8,
        metavar="T",
        help="relative accuracy of c, h*, mu, in [1e-12, 1e-2]",
    )
    ap.add_argument(
        "--method",
        default="newton",
        choices=tuple(METHODS),
        help="newton (adaptive Hermite-Simpson + Newton) or bvp (solve_bvp cross-check)",
    )
    ap.add_argument(
        "--retry-failed", action="store_true", help="recompute points recorded as failed"
    )
    ap.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar on stderr (there is none under --json or when stderr is not "
        "a terminal either)",
    )
    ap.add_argument(
        "--plot",
        metavar="FILE",
        default=None,
        help="also draw mu against the --along parameter (log axes for lam), one line per "
        "value of the others, to FILE (.png, .pdf or .svg; needs matplotlib)",
    )
    add_figure_arguments(ap, per_file=True)
    ap.add_argument(
        "--json",
        action="store_true",
        help="print ONE JSON object: store, counts and one row per point",
    )


def _fmt(v):
    return f"{v:.8g}" if isinstance(v, float) else ("" if v is None else str(v))


def format_rows(rows, keys=TABLE_KEYS) -> str:
    cells = [[k for k in keys]] + [[_fmt(r.get(k)) for k in keys] for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(keys))]
    return "\n".join("  ".join(c[i].rjust(widths[i]) for i in range(len(keys))) for c in cells)


def run(a) -> int:
    from ..numerics.sweeps.sweep import sweep

    grid = {k: parse_spec(getattr(a, k), f"--{k}") for k in ("lam", "alpha", "beta", "phase")}
    if a.workers is not None and a.workers < 1:
        raise ValueError(f"--workers must be an integer >= 1, got {a.workers}")
    plot = plot_target(a)
    r = sweep(
        grid,
        store=a.out,
        tol=a.tol,
        method=a.method,
        along=a.along,
        workers=a.workers,
        progress=False if (a.no_progress or a.json) else None,
        retry_failed=a.retry_failed,
    )
    rows = r.rows()
    if plot is not None:
        from .plots import write_sweep_plot

        write_sweep_plot(rows, plot, x=a.along)
    if a.json:
        print(
            json.dumps(
                {
                    "store": str(a.out),
                    "points": len(rows),
                    "computed": r.computed,
                    "reused": r.reused,
                    "failed": r.failed,
                    "wall_s": r.wall_s,
                    "rows": rows,
                }
            )
        )
    else:
        print(format_rows(rows))
        for row in rows:
            if row["status"] != "ok":
                where = ", ".join(f"{k}={row[k]:g}" for k in ("lam", "alpha", "beta", "phase"))
                print(f"failed at {where}: {row.get('error', '')}")
        print(
            f"{len(rows)} points in {a.out}: {r.computed} computed, {r.reused} reused, "
            f"{r.failed} failed ({r.wall_s:.1f} s)"
        )
    if r.failed:
        print(
            f"softlube: {r.failed} point(s) failed; their errors are recorded in {a.out}",
            file=sys.stderr,
        )
        return 3
    return 0
