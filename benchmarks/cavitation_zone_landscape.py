"""The zone-shooting reference's residuals over (c, h*): where a cavitating steady state can be.

    python benchmarks/cavitation_zone_landscape.py LAM ALPHA BETA grid --c C [C ...] --h H [H ...]
    python benchmarks/cavitation_zone_landscape.py LAM ALPHA BETA bisect --c C --h H_LO H_HI
                                              [--steps 40]      (a measurement, not a test)

A steady state of the continuous Elrod-Adams problem is a root (c, h*) of the two residuals
of the zone reference (tests/references/cavitation_zones.py: mesh-free shooting
through the zones, no softlube solver code): the inlet match p_back - p_fwd and the load
int p dx - 4/3. For a given (c, h*) its march is deterministic, so these are functions of
(c, h*) alone, and the zones come with them.

``grid`` prints, per (c, h*), the two residuals, mu and the cavities of the march (or why
no zone structure is admissible there). ``bisect`` halves [H_LO, H_HI] at fixed c on the
sign of the inlet match, printing per step h*, the interval width, both residuals and mu:
a continuous match crosses 0 and the steps converge to a root in h*; a match that jumps
across the interval without falling to 0 (as the width goes to rounding) has no root there
that double precision resolves (numerics/NOTES.md, lam = 1e-3, alpha = 0.1, beta = 1).
One line per march, printed as soon as it is done; a march at small lam takes 2-20 s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

# the reference is test code (tests/references/, not installed): put tests/ on the path
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from references import cavitation_zones as Z


def _line(c: float, h: float, sc: Z.Scene, st: Z.Settings) -> tuple[str, float | None]:
    t0 = time.perf_counter()
    try:
        m = Z.march(c, h, sc, st)
    except Z._Invalid as exc:
        return f"c={c!r} h*={h!r} no admissible zones ({exc})", None
    r = m.p_back - m.p_fwd
    cav = ", ".join(f"({a:.5g}, {b:.5g})" for a, b in m.cavities)
    return (
        f"c={c!r} h*={h!r} match={r:.6e} load-4/3={m.load - Z.LOAD:.6e} "
        f"mu={0.75 * m.drag:.8g} cavities {cav} [{time.perf_counter() - t0:.1f} s]",
        r,
    )


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("lam", type=float)
    ap.add_argument("alpha", type=float)
    ap.add_argument("beta", type=float)
    ap.add_argument("mode", choices=("grid", "bisect"))
    ap.add_argument("--c", type=float, nargs="+", required=True, help="c values (bisect: one)")
    ap.add_argument("--h", type=float, nargs="+", required=True, help="h* values (bisect: two)")
    ap.add_argument("--steps", type=int, default=40, help="bisect: at most this many halvings")
    ap.add_argument("--phase", type=float, default=0.0)
    a = ap.parse_args(argv)
    sc, st = Z.Scene(a.lam, a.alpha, a.beta, a.phase), Z.Settings()
    if a.mode == "grid":
        for c in a.c:
            for h in a.h:
                print(_line(c, h, sc, st)[0], flush=True)
        return
    if len(a.c) != 1 or len(a.h) != 2:
        ap.error("bisect takes one --c and two --h (the bracket)")
    (c,), (lo, hi) = a.c, sorted(a.h)
    text, r_lo = _line(c, lo, sc, st)
    print(f"lower end: {text}", flush=True)
    if r_lo is None:
        return
    for _ in range(a.steps):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            print("the bracket is at rounding level", flush=True)
            break
        text, r = _line(c, mid, sc, st)
        print(f"width {hi - lo:.2e} {text}", flush=True)
        if r is None:
            break
        lo, hi = (mid, hi) if (r < 0.0) == (r_lo < 0.0) else (lo, mid)


if __name__ == "__main__":
    main()
