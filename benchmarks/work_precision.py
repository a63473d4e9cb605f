"""Rerunnable benchmark: `softlube bench --suite work-precision` with its files in benchmarks/results.

    python benchmarks/work_precision.py [--quick] [--json] [--out DIR]

The code is :mod:`softlube.verification.bench.work_precision` (run and written to disk by
:mod:`softlube.verification.bench.suite`); this script only sets the suite and the default
output directory (a later ``--out`` wins).
"""

import sys

from softlube.cli import main

if __name__ == "__main__":
    sys.exit(
        main(["bench", "--suite", "work-precision", "--out", "benchmarks/results", *sys.argv[1:]])
    )
