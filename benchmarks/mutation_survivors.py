"""Why the cost-only and equivalent mutants of benchmarks/mutation.py survive: each is
emulated in-process and its answers compared with the default solver's.

    python benchmarks/mutation_survivors.py far_spacing   # settings.far_spacing 0.15 -> 0.6
    python benchmarks/mutation_survivors.py indicator     # indicator factor 24 -> 2.4
    python benchmarks/mutation_survivors.py two_scale     # two-scale panels n//16 -> n//64

far_spacing and indicator: the reference panel at tol 1e-8, |mutant - default| (max
relative over c, h*, mu) against the sum of the two error estimates, and the cost (nodes,
Newton iterations). two_scale: the homogenised coefficients' largest relative change.
"""

from __future__ import annotations

import dataclasses
import inspect
import sys

from softlube import numerics as n
from softlube.numerics.discretisation import adaptation
from softlube.numerics.reference_problems import PANEL
from softlube.numerics.relative_error import relative_errors
from softlube.numerics.settings import DEFAULT_SETTINGS

TOL = 1e-8


def _two_scale():
    from softlube.asymptotics import two_scale as ts

    src = inspect.getsource(ts.homogenised_coefficients)
    ns: dict = {}
    code = src.replace("npan = max(n // 16, 8)", "npan = max(n // 64, 2)")
    exec(compile(code, ts.__file__, "exec"), ts.__dict__, ns)  # the mutant, in-process
    for e in (0.05, 0.3, 0.9):
        b, m = ts.homogenised_coefficients(e), ns["homogenised_coefficients"](e)
        keys = [k for k in b if isinstance(b[k], (int, float))]
        d = max(abs(float(m[k]) - float(b[k])) / max(abs(float(b[k])), 1e-300) for k in keys)
        print(f"two_scale eps {e}: largest relative change {d:.2e}")


def main(which: str) -> None:
    if which == "two_scale":
        _two_scale()
        return
    base = {k: n.solve(p, tol=TOL) for k, p in PANEL.items()}
    if which == "far_spacing":
        st = dataclasses.replace(DEFAULT_SETTINGS, far_spacing=0.6)
        mut = {k: n.solve(p, tol=TOL, settings=st) for k, p in PANEL.items()}
    elif which == "indicator":
        orig = adaptation.fourth_derivative
        adaptation.fourth_derivative = lambda y, f: 0.1 * orig(y, f)
        mut = {k: n.solve(p, tol=TOL) for k, p in PANEL.items()}
    else:
        raise ValueError(f"which must be far_spacing, indicator or two_scale, got {which!r}")
    for k in PANEL:
        a, b = base[k], mut[k]
        e = relative_errors(a, b).max()
        s = a.error_estimate + b.error_estimate
        print(
            f"{which} {k:12s} |mutant - default| {e:.2e}, estimates {s:.2e} ({e / s:.2f}); "
            f"nodes {a.nodes} -> {b.nodes}, iterations {a.iterations} -> {b.iterations}"
        )


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "far_spacing")
