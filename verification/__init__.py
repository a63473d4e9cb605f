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
                    local_slopes, rate_tolerance: the one fitting helper of checks and tests.
solves              the cached full solves the checks share.
derived             the derived constants, from the asymptotics' disk-cached table.
registry            check(name, group) decorator, checks_of(group), run(group, only, progress).
checks/             the checks, one module per topic (its docstring lists them): parity,
                    limits, exponents, dry_scalings, mesh_order, agreement,
                    alpha_dependence, friction, claims.
reference_table     check_solver(fn, tol) against the shipped reference_table.json.
report              stdout table, Markdown report and JSON of the records.
fit_plots           one PNG per fit of a record (matplotlib, lazy).
figures/            the paper's figures: their data, plots and the INDEX.
bench/              the benchmark suites of ``softlube bench`` (work-precision, scaling,
                    stability map).

The command line (``softlube verify``, ``figures``, ``bench``) is :mod:`softlube.cli`.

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
