"""Rerunnable benchmark: softlube's work-precision suite (the code is softlube.verification.bench.work_precision,
run by `softlube bench --suite work-precision`).

    python benchmarks/work_precision.py [--quick] [--out benchmarks/results]

Writes JSON/CSV (and PNG with matplotlib) to --out; prints the summary (see
softlube.verification.bench.suite).
"""

import sys

from softlube.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    if "--out" not in args:
        args += ["--out", "benchmarks/results"]
    sys.exit(main(["bench", "--suite", "work-precision", *args]))
