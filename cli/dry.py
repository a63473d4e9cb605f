"""``softlube dry`` (the exact dry contact) and ``softlube constants`` (the derived
asymptotic constants): the two commands that solve nothing iteratively."""

from __future__ import annotations

from . import solve as cli_solve
from .output import format_table, json_line

__all__ = [
    "CONSTANTS_DESCRIPTION",
    "DRY_DESCRIPTION",
    "DRY_HELP",
    "constants_arguments",
    "constants_run",
    "dry_arguments",
    "dry_run",
]

DRY_HELP = "the dry (lam -> 0) contact: patches, c"


def dry_arguments(ap) -> None:
    d = cli_solve.DEFAULTS
    ap.add_argument(
        "--alpha",
        type=float,
        default=d["alpha"],
        metavar="A",
        help="pattern half-wavelength a/ell; any finite alpha > 0",
    )
    ap.add_argument(
        "--beta",
        type=float,
        default=d["beta"],
        metavar="B",
        help="pattern amplitude 2Rb/ell^2; any finite real",
    )
    ap.add_argument(
        "--phase",
        type=float,
        default=d["phase"],
        metavar="F",
        help="pattern phase, (beta/2) cos(pi x/alpha + phase); any finite real",
    )
    ap.add_argument(
        "--json",
        action="store_true",
        help="print ONE JSON object (with the patches) instead of a table",
    )


def dry_run(a) -> int:
    from ..numerics import dry_contact

    d = dry_contact(a.alpha, a.beta, a.phase).to_dict()
    if a.json:
        print(json_line(d))
    else:
        keys = [
            "alpha",
            "beta",
            "phase",
            "c",
            "n_patches",
            "mean_patch_width",
            "total_contact_width",
        ]
        print(format_table([(k, d[k]) for k in keys]))
    return 0


def constants_arguments(ap) -> None:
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


def constants_run(a) -> int:
    from ..asymptotics import constants_table

    table = constants_table(a.ahat)  # ValueError for an ahat outside AHAT_RANGE
    if a.json:
        print(json_line(table))
    else:
        print(format_table([(k, v["value"]) for k, v in table.items()]))
    return 0


DRY_DESCRIPTION = """\
The dry (lam -> 0) contact: h = 0 where the bodies touch, p = max(0, c - x^2 - (beta/2)
cos(pi x/alpha + phase)) with int p dx = 4/3, solved exactly (patch ends by root finding,
closed-form integrals). Prints c, the number of contact patches, their mean width and the
total contact width (lengths in units of ell)."""

CONSTANTS_DESCRIPTION = """\
The exact (SymPy-derived) asymptotic constants and laws: small-deformation drag and lift
coefficients, two-scale (ahat -> 0) coefficients, large-lam and small-lam laws, dry scalings.
The first run derives them (about ten seconds) and caches the table on disk: in $SOFTLUBE_CACHE_DIR if
set (SOFTLUBE_CACHE_DIR='' disables the cache), else the user cache directory
($XDG_CACHE_HOME/softlube or ~/.cache/softlube on Linux)."""
