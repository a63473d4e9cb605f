"""Start-up time of the command line against a bare interpreter, measured in one run.

    python benchmarks/startup.py [--repeat 15]

Runs ``python -c pass`` and, interleaved with it, ``python -m softlube --version``, the
console script ``softlube --version`` and ``softlube COMMAND --help`` for every command, each
``--repeat`` times in fresh processes, and prints the median wall time of each and its ratio to
``python -c pass`` (the target: at most 5x, and under 0.3 s). Interleaving makes the ratio
robust to the load of a shared machine; the absolute times are the machine's, not softlube's.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import time

COMMANDS = ("solve", "dry", "constants", "sweep", "figures", "verify", "bench", "fit")


def _wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15, help="runs of each command (default 15)")
    a = ap.parse_args(argv)
    script = shutil.which("softlube")
    cases = {"python -c pass": [sys.executable, "-c", "pass"]}
    cases["python -m softlube --version"] = [sys.executable, "-m", "softlube", "--version"]
    if script:
        cases["softlube --version"] = [script, "--version"]
        cases["softlube --help"] = [script, "--help"]
        for c in COMMANDS:
            cases[f"softlube {c} --help"] = [script, c, "--help"]
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(a.repeat):
        for k, cmd in cases.items():  # interleaved: the same load for every case
            times[k].append(_wall(cmd))
    base = statistics.median(times["python -c pass"])
    width = max(map(len, cases))
    print(f"{'command':<{width}}  median s  ratio to python -c pass")
    for k, ts in times.items():
        m = statistics.median(ts)
        print(f"{k:<{width}}  {m:8.3f}  {m / base:5.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
