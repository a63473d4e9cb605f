"""Rerunnable benchmark: `softlube bench --suite scaling` with its files in benchmarks/results.

    python benchmarks/scaling.py [--quick] [--json] [--out DIR]

The code is :mod:`softlube.verification.bench.scaling` (run and written to disk by
:mod:`softlube.verification.bench.suite`); this script only sets the suite and the default
output directory (a later ``--out`` wins).
"""

import sys

from softlube.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "--suite", "scaling", "--out", "benchmarks/results", *sys.argv[1:]]))
