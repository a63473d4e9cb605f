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
130 (128 + SIGINT) on Ctrl-C and 143 (128 + SIGTERM) on SIGTERM, one line, no traceback,
no live child process (a sweep stops its workers); 1 when writing fails (a full disk, or
stdout on /dev/full), one line. Options that would be ignored (:mod:`softlube.cli.refusals`)
and outputs that cannot be written (:mod:`softlube.cli.paths`) are refused with exit code 2
before any work. numpy's RuntimeWarnings (overflow, invalid value) are not shown (``-vv``
shows them): a result that is not finite is refused by the library, never returned.

Adding a subcommand is one entry in :data:`COMMANDS`: its name, one-line help, description,
a function adding its arguments to an ``argparse`` parser, and a handler ``run(args) -> int``
that raises ValueError for bad input and ConvergenceError for failed solves (:func:`main`
maps them to exit codes). Every subcommand gets ``-v/--verbose``.
"""

from __future__ import annotations

import argparse
import logging
import re
import sys
import warnings
from collections.abc import Callable
from typing import NamedTuple

from . import bench as cli_bench
from . import constants as cli_constants
from . import dry as cli_dry
from . import figures as cli_figures
from . import fit as cli_fit
from . import physical as cli_physical
from . import solve as cli_solve
from . import sweep as cli_sweep
from . import verify as verify_cli
from .output import json_line
from .paths import check_outputs
from .process import Terminated, sigterm_raises, silence_stdout, stdout_fails
from .refusals import refuse_ignored

__all__ = [
    "COMMANDS",
    "EXIT_BROKEN_PIPE",
    "EXIT_INTERRUPTED",
    "EXIT_NOCONV",
    "EXIT_NONUNIQUE",
    "EXIT_OK",
    "EXIT_TERMINATED",
    "EXIT_USAGE",
    "EXIT_WRITE_FAILED",
    "Command",
    "main",
]

EXIT_OK, EXIT_USAGE, EXIT_NOCONV, EXIT_NONUNIQUE = 0, 2, 3, 4
EXIT_BROKEN_PIPE = 128 + 13  # what a shell reports for a filter killed by SIGPIPE
EXIT_INTERRUPTED = 128 + 2  # ... and for one stopped by Ctrl-C (SIGINT)
EXIT_TERMINATED = 128 + 15  # ... and by SIGTERM
EXIT_WRITE_FAILED = 1  # an output (a file, stdout) could not be written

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


COMMANDS: tuple[Command, ...] = (
    Command(
        "solve",
        "solve the full fixed-load problem (the default command)",
        cli_solve.DESCRIPTION,
        *cli_physical.with_physical(cli_solve.add_arguments, cli_solve.run),
    ),
    Command("dry", cli_dry.HELP, cli_dry.DESCRIPTION, cli_dry.add_arguments, cli_dry.run),
    Command(
        "constants",
        cli_constants.HELP,
        cli_constants.DESCRIPTION,
        cli_constants.add_arguments,
        cli_constants.run,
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
exit codes: 0 ok; 2 invalid input, an option that would be ignored or an output that cannot be
written (one line naming it); 3 no convergence (one line with the diagnostics); 4 no unique
steady state (NonUniqueSolutionError); 1 a write failed (a full disk); 141 stdout closed
early by its reader (e.g. `softlube | head -1`); 130 interrupted (Ctrl-C); 143 terminated.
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
        asked = {
            k: getattr(a, k)
            for k in ("lam", "alpha", "beta", "phase")
            if getattr(a, k, None) is not None
        }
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
        if a.verbose < 2:  # numpy's overflow/invalid-value chatter is not for users
            warnings.simplefilter("ignore", RuntimeWarning)
        refuse_ignored(a)  # an option the run would not use: exit 2 before any work
        check_outputs(a)  # an output that cannot be written: exit 2 before any work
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
        with sigterm_raises(), warnings.catch_warnings():
            code = _dispatch(argv)
            sys.stdout.flush()  # a closed pipe shows up here, not at interpreter exit
    except BrokenPipeError:
        # the reader went away (`softlube | head -1`): stop quietly
        silence_stdout()
        return EXIT_BROKEN_PIPE
    except KeyboardInterrupt:  # Ctrl-C: one line, the shell's code for SIGINT, no traceback
        print("softlube: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Terminated:
        print("softlube: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except OSError as exc:  # a write failed: a full disk, stdout on /dev/full
        if stdout_fails():
            silence_stdout()
        where = f" ({exc.filename})" if exc.filename else " (stdout)"
        print(f"softlube: error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_WRITE_FAILED
    return code


if __name__ == "__main__":
    sys.exit(main())
