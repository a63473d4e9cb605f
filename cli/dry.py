"""``softlube dry``: the exact dry (lam -> 0) contact at one pattern."""

from __future__ import annotations

from .output import format_table, json_line
from .solve import DEFAULTS

HELP = "the dry (lam -> 0) contact: patches, c"
DESCRIPTION = """\
The dry (lam -> 0) contact: h = 0 where the bodies touch, p = max(0, c - x^2 - (beta/2)
cos(pi x/alpha + phase)) with int p dx = 4/3, solved exactly (patch ends by root finding,
closed-form integrals). Prints c, the number of contact patches, their mean width and the
total contact width (lengths in units of ell)."""


def add_arguments(ap) -> None:
    d = DEFAULTS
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


def run(a) -> int:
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
