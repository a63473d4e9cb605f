"""softlube.cli: the ``softlube`` command line (also ``python -m softlube``).

Modules
-------
app
    the parser, the subcommand table and :func:`main` (exit codes, signals, logging).
solve, physical
    ``softlube solve`` in dimensionless and in SI units (``--physical``, ``--speeds``).
sweep, figures, bench, verify
    ``softlube sweep``, ``softlube figures``, ``softlube bench``, ``softlube verify``.
output
    aligned tables, one-line JSON, profile files.
"""

from .app import main

__all__ = ["main"]
