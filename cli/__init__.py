"""softlube.cli: the ``softlube`` command line (also ``python -m softlube``).

Modules
-------
app
    the parser, the subcommand table and :func:`main` (exit codes, signals, logging).
solve, physical
    ``softlube solve`` in dimensionless and in SI units (``--physical``, ``--speeds``).
sweep, figures, bench, verify, dry, constants
    ``softlube sweep``, ``softlube figures``, ``softlube bench``, ``softlube verify``,
    ``softlube dry``, ``softlube constants``.
output
    aligned tables, one-line JSON, profile files.
refusals, paths
    options that would be ignored, and outputs that cannot be written, refused (exit 2)
    before any work.
process
    SIGTERM as an exception (exit 143), a stdout that cannot be written.
"""

from .app import main

__all__ = ["main"]
