"""How far the uncontrolled cylinder-form drag parts are from the controlled wall-form drag.

    python benchmarks/drag_split.py [--tols 1e-6 1e-8 1e-10]

For the reference panel and lam = 1000, alpha = 0.6, beta = 4, Newton at each tol: the
split miss |drag_shear + drag_pressure - drag| / drag (zero for the exact solution, see
numerics/discretisation/forces.py), next to the error estimate (which covers drag, not its parts).
"""

from __future__ import annotations

import argparse

from softlube import numerics as n
from softlube.numerics.reference_problems import PANEL, PAPER_PANEL


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tols", type=float, nargs="+", default=[1e-6, 1e-8, 1e-10])
    a = ap.parse_args(argv)
    cases = {**PANEL, "large_lam1000": PAPER_PANEL["large_lam1000"]}
    for tol in a.tols:
        for name, params in cases.items():
            s = n.solve(params, tol=tol)
            miss = abs(s.drag_shear + s.drag_pressure - s.drag) / s.drag
            print(
                f"tol {tol:.0e}  {name:14s} miss {miss:.2e}  miss/tol {miss / tol:6.2f}  "
                f"estimate {s.error_estimate:.2e}  nodes {s.nodes}",
                flush=True,
            )


if __name__ == "__main__":
    main()
