"""The ``softlube`` command line (also ``python -m softlube``).

    softlube [solve options]      solve (the default command): the paper's profile case
                                  lam=0.5, alpha=0.1, beta=1 with no arguments
    softlube solve --lam L --alpha A --beta B [--phase F] [--method M] [--tol T] [--json]
                   [--profile FILE.csv|FILE.npz] [-v|-vv]
    softlube dry --alpha A --beta B [--phase F] [--json]
    softlube constants [--ahat A] [--json]
    softlube bench [--quick] [--suite work-precision|scaling|stability|all] [--out DIR] [--json]
    softlube fit DATA.csv --params CONTACT.json --fit NAME[,NAME] [--model M] [--json] [--plot FILE]
    softlube --version

Exit codes: 0 success; 2 invalid input (one line naming the parameter, no traceback);
3 failure to converge (one line with the diagnostics); 4 no unique steady state
(``NonUniqueSolutionError``, a ``ConvergenceError``); 141 (128 + SIGPIPE) when the reader of
stdout goes away early, as for any Unix filter (``softlube | head -1`` ends quietly);
130 (128 + SIGINT) on Ctrl-C, one line, no traceback.

Adding a subcommand is one entry in :data:`COMMANDS`: its name, one-line help, description,
a function adding its arguments to an ``argparse`` parser, and a handler ``run(args) -> int``
that raises ValueError for bad input and ConvergenceError for failed solves (:func:`main`
maps them to exit codes). Every subcommand gets ``-v/--verbose``.
"""

from __future__ import annotations

import argparse
import logging
import os
import re
import sys
from collections.abc import Callable
from typing import NamedTuple

from . import bench as cli_bench
from . import figures as cli_figures
from . import fit as cli_fit
from . import physical as cli_physical
from . import solve as cli_solve
from . import sweep as cli_sweep
from . import verify as verify_cli
from .output import format_table, json_line

__all__ = [
    "COMMANDS",
    "EXIT_BROKEN_PIPE",
    "EXIT_INTERRUPTED",
    "EXIT_NOCONV",
    "EXIT_NONUNIQUE",
    "EXIT_OK",
    "EXIT_USAGE",
    "Command",
    "main",
]

EXIT_OK, EXIT_USAGE, EXIT_NOCONV, EXIT_NONUNIQUE = 0, 2, 3, 4
EXIT_BROKEN_PIPE = 128 + 13  # what a shell reports for a filter killed by SIGPIPE
EXIT_INTERRUPTED = 128 + 2  # ... and for one stopped by Ctrl-C (SIGINT)

DEFAULT_COMMAND = "solve"
LOG_FORMAT = "%(asctime)s %(levelname)s %(name)s: %(message)s"

log = logging.getLogger(__name__)


class Command(NamedTuple):
    name: str
    help: str
    description: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


class _Formatter(argparse.RawDescriptionHelpFormatter):
    """Appends "(default: X)" to every option that has a value default (not to on/off flags,
    counters or options that default to off); keeps the descriptions' line breaks."""

    def _get_help_string(self, action):
        text = action.help or ""
        off = action.default is None or action.default is False
        if "%(default)" in text or off or action.nargs == 0 or not action.option_strings:
            return text  # nargs == 0: on/off flags, counters, --help, --version
        return f"{text} (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # a negative number in any float notation (-1e-2, -.5, -3) is a value, not an
        # option: argparse's own pattern misses the exponent (--p-cav -1e-2 needed "=")
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

    def error(self, message):  # one line, exit 2, no usage dump
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


# ----------------------------------------------------------------------------- dry, constants


def _dry_arguments(ap) -> None:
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


def _dry_run(a) -> int:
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
    return EXIT_OK


def _constants_arguments(ap) -> None:
    ap.add_argument(
        "--ahat",
        type=float,
        default=None,
        metavar="A",
        help="also the finite-pattern coefficients D1, L1, D2_ahat, L2_ahat at "
        "this pattern scale ahat = alpha/|c|^(1/2); any finite ahat > 0 "
        "(without it: only the ahat -> 0 constants)",
    )
    ap.add_argument(
        "--json",
        action="store_true",
        help="print the whole table as ONE JSON object (exact form, value, "
        "description, accuracy of each constant) instead of name/value rows",
    )


def _constants_run(a) -> int:
    from ..asymptotics import constants_table

    if a.ahat is not None and not (0 < a.ahat < float("inf")):
        raise ValueError(f"ahat must be a finite number > 0, got {a.ahat!r}")
    table = constants_table(a.ahat)
    if a.json:
        print(json_line(table))
    else:
        print(format_table([(k, v["value"]) for k, v in table.items()]))
    return EXIT_OK


_DRY_DESCRIPTION = """\
The dry (lam -> 0) contact: h = 0 where the bodies touch, p = max(0, c - x^2 - (beta/2)
cos(pi x/alpha + phase)) with int p dx = 4/3, solved exactly (patch ends by root finding,
closed-form integrals). Prints c, the number of contact patches, their mean width and the
total contact width (lengths in units of ell)."""

_CONSTANTS_DESCRIPTION = """\
The exact (SymPy-derived) asymptotic constants and laws: small-deformation drag and lift
coefficients, two-scale (ahat -> 0) coefficients, large-lam and small-lam laws, dry scalings.
The first run derives them (about ten seconds) and caches the table on disk: in $SOFTLUBE_CACHE_DIR if
set (SOFTLUBE_CACHE_DIR='' disables the cache), else the user cache directory
($XDG_CACHE_HOME/softlube or ~/.cache/softlube on Linux)."""

COMMANDS: tuple[Command, ...] = (
    Command(
        "solve",
        "solve the full fixed-load problem (the default command)",
        cli_solve.DESCRIPTION,
        *cli_physical.with_physical(cli_solve.add_arguments, cli_solve.run),
    ),
    Command(
        "dry", "the dry (lam -> 0) contact: patches, c", _DRY_DESCRIPTION, _dry_arguments, _dry_run
    ),
    Command(
        "constants",
        "exact asymptotic constants (cached on disk)",
        _CONSTANTS_DESCRIPTION,
        _constants_arguments,
        _constants_run,
    ),
    Command("sweep", cli_sweep.HELP, cli_sweep.DESCRIPTION, cli_sweep.add_arguments, cli_sweep.run),
    Command(
        "figures",
        cli_figures.HELP,
        cli_figures.DESCRIPTION,
        cli_figures.add_arguments,
        cli_figures.run,
    ),
    Command(
        "verify", verify_cli.HELP, verify_cli.DESCRIPTION, verify_cli.add_arguments, verify_cli.run
    ),
    Command("fit", cli_fit.HELP, cli_fit.DESCRIPTION, cli_fit.add_arguments, cli_fit.run),
    Command(
        "bench",
        "benchmarks: work-precision, scaling, stability map",
        cli_bench.DESCRIPTION,
        cli_bench.add_arguments,
        cli_bench.run,
    ),
)

_EPILOG = """\
exit codes: 0 ok; 2 invalid input (one line naming the parameter); 3 no convergence (one line
with the diagnostics); 4 no unique steady state (NonUniqueSolutionError); 141 stdout closed
early by its reader (e.g. `softlube | head -1`); 130 interrupted (Ctrl-C).
Units: the toolkit's dimensionless variables; mu is the rescaled friction coefficient mu 2R/ell."""


def _build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    ap = _Parser(
        prog="softlube",
        formatter_class=_Formatter,
        epilog=_EPILOG,
        description=(
            "Lubricated sliding of soft, patterned surfaces (Reynolds film + Winkler\n"
            "coating + fixed load), in the toolkit's dimensionless variables.\n\n"
            "Without a command (`softlube`, `softlube --json`, `softlube --lam 2 -v`)\n"
            f"the options go to `{DEFAULT_COMMAND}`. `softlube COMMAND --help` shows "
            "each command's\noptions with their meaning, default and valid range."
        ),
    )
    ap.add_argument("--version", action="version", version=f"softlube {__version__}")
    sub = ap.add_subparsers(
        dest="command", parser_class=_Parser, metavar="COMMAND", title="commands"
    )
    for cmd in COMMANDS:
        s = sub.add_parser(
            cmd.name,
            help=cmd.help,
            description=cmd.description,
            formatter_class=_Formatter,
            epilog=_EPILOG,
        )
        cmd.add_arguments(s)
        s.add_argument(
            "-v",
            "--verbose",
            action="count",
            default=0,
            help="log progress on stderr: -v stages (INFO), -vv also Newton "
            "residuals (DEBUG); silent by default",
        )
        s.set_defaults(_run=cmd.run)
    return ap


def _with_default_command(argv: list[str]) -> list[str]:
    """Route options given without a command to ``solve``; leading -v/-vv go to the command."""
    names = {c.name for c in COMMANDS}
    lead = []
    while argv and (argv[0] == "--verbose" or (len(argv[0]) > 1 and argv[0].strip("v") == "-")):
        lead.append(argv.pop(0))
    if argv and argv[0] in ("-h", "--help", "--version"):
        return argv
    if not argv or argv[0].startswith("-"):
        argv = [DEFAULT_COMMAND, *argv]
    elif argv[0] not in names:  # a mistyped command: let argparse list the valid ones
        return argv
    return [argv[0], *lead, *argv[1:]]


def _configure_logging(verbosity: int) -> Callable[[], None]:
    """A stderr handler on the "softlube" logger: -v INFO, -vv DEBUG; nothing without -v.
    Returns the function that undoes it (main may be called in-process)."""
    logger = logging.getLogger("softlube")
    if verbosity <= 0:
        return lambda: None
    level = logger.level
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter(LOG_FORMAT, datefmt="%H:%M:%S"))
    logger.addHandler(handler)
    logger.setLevel(logging.INFO if verbosity == 1 else logging.DEBUG)

    def undo():
        logger.removeHandler(handler)
        logger.setLevel(level)

    return undo


def _nonunique_error_class():
    """``numerics.errors.NonUniqueSolutionError`` once it exists, else None."""
    try:
        from ..numerics.errors import NonUniqueSolutionError
    except ImportError:
        return None
    return NonUniqueSolutionError


def _report_failure(a, exc) -> int:
    nonunique = _nonunique_error_class()
    if nonunique is not None and isinstance(exc, nonunique):
        code, what = EXIT_NONUNIQUE, "no unique steady state"
    else:
        code, what = EXIT_NOCONV, "no convergence"
    print(f"softlube: {what}: {exc}".replace("\n", " "), file=sys.stderr)
    if getattr(a, "json", False):
        asked = {k: getattr(a, k) for k in ("lam", "alpha", "beta", "phase") if hasattr(a, k)}
        print(
            json_line(
                {
                    **asked,
                    "converged": False,
                    "error": str(exc),
                    "error_type": type(exc).__name__,
                    **exc.diagnostics(),
                }
            )
        )
    return code


def _dispatch(argv: list[str]) -> int:
    a = _build_parser().parse_args(_with_default_command(argv))
    # after parsing: --help and --version end above without importing numpy or the solvers
    from ..numerics.errors import ConvergenceError

    undo_logging = _configure_logging(a.verbose)
    try:
        return a._run(a)
    except ValueError as exc:  # invalid input: one line naming the parameter
        print(f"softlube: error: {exc}".replace("\n", " "), file=sys.stderr)
        return EXIT_USAGE
    except ConvergenceError as exc:
        return _report_failure(a, exc)
    finally:
        undo_logging()


def main(argv=None) -> int:
    """Run the command line; returns the exit code (``SystemExit`` from --help/--version and
    usage errors propagates, as argparse does)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        code = _dispatch(argv)
        sys.stdout.flush()  # a closed pipe shows up here, not at interpreter exit
    except BrokenPipeError:
        # the reader went away (`softlube | head -1`): stop quietly; point stdout at devnull so
        # that the interpreter's final flush does not raise again.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:  # Ctrl-C: one line, the shell's code for SIGINT, no traceback
        print("softlube: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    return code


if __name__ == "__main__":
    sys.exit(main())
