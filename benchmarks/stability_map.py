"""Rerunnable benchmark: `softlube bench --suite stability` with its files in benchmarks/results.

    python benchmarks/stability_map.py [--quick] [--json] [--out DIR]

The code is :mod:`softlube.verification.bench.stability_map` (run and written to disk by
:mod:`softlube.verification.bench.suite`); this script only sets the suite and the default
output directory (a later ``--out`` wins).
"""

import sys

from softlube.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", "--suite", "stability", "--out", "benchmarks/results", *sys.argv[1:]]))
