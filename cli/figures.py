"""``softlube figures``: redraw the paper's figures with their data and an index.

Writes, for each figure, NAME.png (--format pdf or svg: vector figures; --dpi), the data it is
drawn from (CSV) and NAME.json (parameters, asymptotic laws with their prefactors, findings),
and INDEX.md: what each figure shows and where it agrees with or differs from the paper.
Sweeps are stored in DIR/_sweeps, so a rerun only redraws. A progress bar shows on stderr in a
terminal. Needs matplotlib (pip install 'softlube[plots]').
"""

from __future__ import annotations

import sys
import time

from .output import add_figure_arguments, check_dpi
from .progress import NullBar, progress_bar

__all__ = ["DESCRIPTION", "HELP", "add_arguments", "run"]

HELP = "redraw the paper's figures (PNG/PDF/SVG + CSV/JSON data + INDEX.md)"
DESCRIPTION = __doc__.split("\n\n", 1)[1]


def add_arguments(ap) -> None:
    from .names import FIGURES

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
    ap.add_argument(
        "--quiet",
        action="store_true",
        help="no per-figure timing and no progress bar on stderr",
    )
    add_figure_arguments(ap)


def run(a) -> int:
    from ..verification.figures.paper import run_figures
    from .names import FIGURES

    if a.workers is not None and a.workers < 1:
        raise ValueError(f"--workers must be an integer >= 1, got {a.workers}")
    dpi = check_dpi(a.dpi)
    t0 = time.perf_counter()
    n = len(a.only) if a.only else len(FIGURES)
    bar = progress_bar("figures", n, enabled=not a.quiet, unit="figure")
    if isinstance(bar, NullBar) and not a.quiet:  # no terminal: one line per figure
        log, done = (lambda m: print(f"softlube figures: {m}", file=sys.stderr)), None
    else:
        log, done = None, (lambda name: (bar.set_postfix_str(name), bar.update(1)))
    try:
        with bar:
            times = run_figures(
                a.out,
                only=a.only,
                workers=a.workers,
                progress=False,
                log=log,
                fmt=a.format,
                dpi=dpi,
                done=done,
            )
    except ImportError as exc:
        print(f"softlube: error: {exc}", file=sys.stderr)
        return 1
    print(
        f"{len(times)} figure(s) in {a.out} ({time.perf_counter() - t0:.1f} s); "
        f"see {a.out}/INDEX.md"
    )
    return 0
