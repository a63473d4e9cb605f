"""``softlube figures``: redraw the paper's figures with their data and an index.

Writes, for each figure, NAME.png, the data it is drawn from (CSV) and NAME.json (parameters,
asymptotic laws with their prefactors, findings), and INDEX.md: what each figure shows and
where it agrees with or differs from the paper. Sweeps are stored in DIR/_sweeps, so a rerun
only redraws. Needs matplotlib (pip install 'softlube[plots]').
"""

from __future__ import annotations

import sys
import time

__all__ = ["DESCRIPTION", "HELP", "add_arguments", "run"]

HELP = "redraw the paper's figures (PNG + CSV/JSON data + INDEX.md)"
DESCRIPTION = __doc__.split("\n\n", 1)[1]


def add_arguments(ap) -> None:
    from ..verification.figures.paper import FIGURES

    ap.add_argument(
        "--out", default="figures", metavar="DIR", help="output directory, created if absent"
    )
    ap.add_argument(
        "--only",
        action="append",
        default=None,
        metavar="NAME",
        choices=tuple(FIGURES),
        help="draw only this figure (repeatable): " + ", ".join(FIGURES),
    )
    ap.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="worker processes for the sweeps (default: the CPU count)",
    )
    ap.add_argument("--quiet", action="store_true", help="no per-figure timing on stderr")


def run(a) -> int:
    from ..verification.figures.paper import run_figures

    if a.workers is not None and a.workers < 1:
        raise ValueError(f"--workers must be an integer >= 1, got {a.workers}")
    t0 = time.perf_counter()
    try:
        times = run_figures(
            a.out,
            only=a.only,
            workers=a.workers,
            progress=False,
            log=None if a.quiet else (lambda m: print(f"softlube figures: {m}", file=sys.stderr)),
        )
    except ImportError as exc:
        print(f"softlube: error: {exc}", file=sys.stderr)
        return 1
    print(
        f"{len(times)} figure(s) in {a.out} ({time.perf_counter() - t0:.1f} s); "
        f"see {a.out}/INDEX.md"
    )
    return 0
