"""softlube verification: the numerics checked against the asymptotics, the paper's claims
given verdicts, a regression table for other solvers, and the command line.

Each check is a function returning a frozen :class:`CheckRecord` (name, claim, expected
expression and value, measured, tolerance and why, passed, verdict for the paper's claims,
evidence with the fitted points, slopes with standard errors and windows). Checks are
registered in groups ``quick`` (< 60 s) and ``full`` (everything, ~20 min budget).

Components
----------
records             CheckRecord (frozen, JSON-ready).
slopes              fit_slope (log-log least squares with the standard error), fit_series,
                    local_slopes: the one fitting helper of checks and tests.
solves              the cached full solves the checks share.
derived             the derived constants, from the asymptotics' disk-cached table.
registry            check(name, group) decorator, checks_of(group), run(group, only, progress).
checks_parity       exact (beta, phase) -> (-beta, phase + pi); odd part ~ e^{-pi/ahat}; even slope 2.
checks_limits       D0 = 2 pi, L0 = 3 pi/8, D2, L2 (small and finite ahat), D1, L1 from full solutions.
checks_slopes       large-lam 4/7, 5/7, 13/448; small-lam lam^(1/2) prefactors; dry scalings.
checks_mesh         measured mesh order of the Newton method.
checks_agreement    newton vs bvp on the panel; error estimates against tight solves.
checks_friction     two-scale limit in alpha, non-monotonic mu(beta), mu ~ lam^(1/2) beta^(-1/4),
                    the large-lam semi-analytic law.
checks_claims       one record per paper claim (1-5) and per erratum, with a verdict.
reference_table     check_solver(fn, tol) against the shipped reference_table.json.
report              stdout table, Markdown report, JSON and one PNG per fit (matplotlib, lazy).
verify_cli          ``softlube verify`` (one entry in cli.COMMANDS).
cli, cli_solve,     the ``softlube`` console script (registration list), the solve command,
cli_output          table output.

Example::

    from . import run, check_solver
    records = run("quick")
    assert all(r.passed for r in records)
"""

from .records import VERDICTS, CheckRecord
from .reference_table import check_solver, load_table
from .registry import checks_of, run
from .slopes import fit_series, fit_slope, local_slopes

__all__ = [
    "VERDICTS",
    "CheckRecord",
    "check_solver",
    "checks_of",
    "fit_series",
    "fit_slope",
    "load_table",
    "local_slopes",
    "run",
]
