"""``softlube constants``: the exact (SymPy-derived) asymptotic constants, cached on disk."""

from __future__ import annotations

from .output import format_table, json_line

HELP = "exact asymptotic constants (cached on disk)"
DESCRIPTION = """\
The exact (SymPy-derived) asymptotic constants and laws: small-deformation drag and lift
coefficients, two-scale (ahat -> 0) coefficients, large-lam and small-lam laws, dry scalings.
The first run derives them (about ten seconds) and caches the table on disk: in $SOFTLUBE_CACHE_DIR if
set (SOFTLUBE_CACHE_DIR='' disables the cache), else the user cache directory
($XDG_CACHE_HOME/softlube or ~/.cache/softlube on Linux)."""


def add_arguments(ap) -> None:
    ap.add_argument(
        "--ahat",
        type=float,
        default=None,
        metavar="A",
        help="also the finite-pattern coefficients D1, L1, D2_ahat, L2_ahat at "
        "this pattern scale ahat = alpha/|c|^(1/2); ahat in [1e-6, 10] "
        "(without it: only the ahat -> 0 constants)",
    )
    ap.add_argument(
        "--json",
        action="store_true",
        help="print the whole table as ONE JSON object (exact form, value, "
        "description, accuracy of each constant) instead of name/value rows",
    )


def run(a) -> int:
    from ..asymptotics import constants_table

    table = constants_table(a.ahat)  # ValueError for an ahat outside AHAT_RANGE
    if a.json:
        print(json_line(table))
    else:
        meanings = {k: v.get("description", "") for k, v in table.items()}
        print(format_table([(k, v["value"]) for k, v in table.items()], meanings))
    return 0
