"""The zone-form guard of the cavitation model (Status.NOT_A_STEADY_STATE) on verified
states and on planted artefacts, and its cost.

    nice -n 10 python benchmarks/zone_guard.py [--timeout 150] [--out DIR]

Every scene is solved with model="cavitation" in its own subprocess (a wall-clock limit; a
scene that takes longer is reported as "timeout"): the cavitation tests' scenes, the issue-2
table (``reference_problems.SOLVE_TABLE``) at tol 1e-6 without the rows that took over 60 s
of CPU (lam = 1e4 with a pattern, (0.05, 0.1, 4)) or did not converge (lam = 1e-3 with a
pattern) in benchmarks/measured/2026-12-24-strategy, and p_cav < 0 on a smooth and two
patterned scenes. Per converged scene: the guard's step/tol (the zone form's relative Newton
step in (c, h*) over tol), its structure verdict and its wall time as a ratio to the solve's
(both in the same process). Then two planted artefacts on converged states: (c, h*) moved by
1e-4 relative (the guard's step/tol there) and the last cavitated nodes before a reformation
front set full (the front moved upstream by 3 nodes), each also through the mass and front
guards; and the discrete artefact the front moves remove (FRONT_SCENE solved without them),
its step/tol at tol 1e-6 and 1e-8. Prints a table and the summary; ``--out`` writes
zone_guard.tsv and summary.txt there.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys

from softlube.numerics.reference_problems import SOLVE_TABLE

# the cavitation tests' scenes: (lam, alpha, beta, phase, p_cav, tol, where)
TEST_SCENES = (
    (5.0, 0.1, 0.0, 0.0, 0.0, 1e-6, "test_zone_guard"),
    (1000.0, 0.1, 0.0, 0.0, 0.0, 1e-8, "test_cavitation large lam"),
    (0.05, 0.1, 0.0, 0.0, 0.0, 1e-8, "test_cavitation small lam"),
    (1.0, 0.1, 0.5, 0.0, 0.0, 1e-6, "test_cavitation patterned"),
    (2.0, 0.3, 0.4, 0.2, 0.0, 1e-6, "test_zone_guard patterned"),
    (5.0, 0.5, 1.0, 0.0, 0.0, 1e-6, "test_zone_guard patterned"),
    (
        27.735004456897233,
        0.562507812644836,
        1.1841432149082713,
        1.9097747902627993,
        0.0,
        1e-6,
        "FRONT_SCENE",
    ),
    (
        0.009798762240735013,
        0.45928070098926405,
        -2.1485456831616023,
        0.5029644828559608,
        0.0,
        1e-6,
        "interior fronts, lam 9.8e-3",
    ),
    (
        3571.842032509957,
        0.44914595645477823,
        -2.333603544451803,
        4.584750523620625,
        0.0,
        1e-6,
        "CORNER_SCENE",
    ),
    (5.0, 0.1, 0.0, 0.0, -0.05, 1e-6, "p_cav < 0"),
    (5.0, 0.1, 0.0, 0.0, -0.1, 1e-6, "p_cav < 0"),
    (5.0, 0.1, 0.0, 0.0, -0.001, 1e-6, "p_cav < 0"),
    (5.0, 0.5, 1.0, 0.0, -0.01, 1e-6, "p_cav < 0"),
    (2.0, 0.3, 0.4, 0.2, -0.05, 1e-6, "p_cav < 0"),
)
# over 60 s of CPU, or no convergence (lam = 1e-3 with a pattern), in that benchmark
SLOW_ROWS = {(1e4, 0.1, 1.0), (1e4, 0.1, 4.0), (0.05, 0.1, 4.0), (1e-3, 0.1, 1.0), (1e-3, 0.1, 4.0)}
TABLE = tuple(
    (P.lam, P.alpha, P.beta, P.phase, 0.0, 1e-6, "issue-2 table")
    for P in SOLVE_TABLE
    if (P.lam, P.alpha, P.beta) not in SLOW_ROWS
)
ARTEFACT_SCENES = ((5.0, 0.1, 0.0, 0.0, -0.05, 1e-6), (5.0, 0.1, 1.0, 0.0, 0.0, 1e-6))

_ONE = r"""
import json, math, sys, time
from softlube import numerics as n
from softlube.numerics.solvers.cavitation_guards import zone_guard
lam, alpha, beta, phase, p_cav, tol = map(float, sys.argv[1:7])
P = n.Params(lam, alpha, beta, phase)
t0 = time.perf_counter()
try:
    s = n.solve(P, tol=tol, model="cavitation", p_cav=p_cav)
except n.ConvergenceError as exc:
    out = {"status": exc.status.value, "step": exc.residual, "why": exc.message[:300]}
    out["solve_s"] = time.perf_counter() - t0
    print(json.dumps(out))
    raise SystemExit(0)
solve_s = time.perf_counter() - t0
right_full = not (s.cavitated_zones and math.isinf(s.cavitated_zones[-1][1]))
t0 = time.perf_counter()
r = zone_guard(P, s.x, s.theta, s.c, s.h_star, p_cav, right_full, tol,
               n.DEFAULT_SETTINGS.cavitation)
guard_s = time.perf_counter() - t0
print(json.dumps({"status": "ok", "step": r.step, "structure": r.structure,
                  "solve_s": solve_s, "guard_s": guard_s, "marches": r.marches,
                  "zones": len(s.cavitated_zones), "nodes": s.nodes}))
"""

_ARTEFACTS = r"""
import json, math, sys
import numpy as np
from softlube import numerics as n
from softlube.numerics.discretisation import cavitation_rows as cd
from softlube.numerics.discretisation.cavitation_fronts import cavitated_zones
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.solvers.cavitation_context import CavitationContext
from softlube.numerics.solvers.cavitation_guards import discrete_guards, zone_guard
lam, alpha, beta, phase, p_cav, tol = map(float, sys.argv[1:7])
P = n.Params(lam, alpha, beta, phase)
cav = n.DEFAULT_SETTINGS.cavitation
s = n.solve(P, tol=tol, model="cavitation", p_cav=p_cav)
right_full = not (s.cavitated_zones and math.isinf(s.cavitated_zones[-1][1]))

def verdicts(theta, c, h):
    m = make_mesh(s.x, P)
    p = s.p  # the discrete pressure as solved; only (c, h*) or theta are planted
    z = cd.pack(p, theta, np.full(s.x.size, h), np.ones(s.x.size - 1), c)
    ctx = CavitationContext(p_cav, 1.0, n.DEFAULT_SETTINGS)
    try:
        discrete_guards(ctx, m, z, P, cavitated_zones(s.x, theta, right_full))
        others = "pass"
    except n.ConvergenceError as exc:
        others = exc.status.value
    try:
        r = zone_guard(P, s.x, theta, c, h, p_cav, right_full, tol, cav)
        return others, "accepted", r.step, r.structure
    except n.ConvergenceError as exc:
        return others, exc.status.value, exc.residual, exc.message[:200]

rows = [("as solved", *verdicts(s.theta, s.c, s.h_star))]
d = 1e-4
rows.append(("c moved by 1e-4 rel",
             *verdicts(s.theta, s.c + d * max(abs(s.c), s.h_star), s.h_star)))
rows.append(("h* moved by 1e-4 rel", *verdicts(s.theta, s.c, s.h_star * (1 + d))))
cavd = s.theta < 1 - 1e-9
ends = np.flatnonzero(cavd[:-1] & ~cavd[1:])
if ends.size:
    th = s.theta.copy()
    j = int(ends[-1])
    th[j - 2 : j + 1] = 1.0
    rows.append(("reformation moved upstream 3 nodes", *verdicts(th, s.c, s.h_star)))
print(json.dumps(rows))
"""

# the discrete artefact the front moves remove (tests/test_cavitation.py FRONT_SCENE, its
# zone-shooting root): solved without them and without the guards, then the zone guard
_UNMOVED = r"""
import json, math, sys
from softlube import numerics as n
from softlube.numerics.solvers import cavitation_context
from softlube.numerics.solvers.cavitation import solve_cavitation
from softlube.numerics.solvers.cavitation_guards import zone_guard
cavitation_context.moved_fronts = lambda *a: None
P = n.Params(27.735004456897233, 0.562507812644836, 1.1841432149082713, 1.9097747902627993)
c0, h0 = -4.266807379652822, 5.388105297651098
rows = []
for tol in (1e-6, 1e-8):
    s = solve_cavitation(P, tol, 0.0, check_mass=False)
    dist = max(abs(s.c - c0) / max(abs(c0), h0), abs(s.h_star - h0) / h0)
    right_full = not math.isinf(s.cavitated_zones[-1][1])
    try:
        r = zone_guard(P, s.x, s.theta, s.c, s.h_star, 0.0, right_full, tol,
                       n.DEFAULT_SETTINGS.cavitation)
        verdict, step, why = "accepted", r.step, ""
    except n.ConvergenceError as exc:
        verdict, step, why = exc.status.value, exc.residual, exc.message[:200]
    rows.append((f"unmoved fronts, tol {tol:g}: distance from the root {dist:.3g}, "
                 f"estimate {s.error_estimate:.2g}", "not run", verdict, step / tol, why))
print(json.dumps(rows))
"""


def _run(code: str, args, timeout: float):
    env = dict(os.environ, PYTHONWARNINGS="ignore")
    cmd = [sys.executable, "-c", code, *map(repr, args)]
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env)
    except subprocess.TimeoutExpired:
        return None
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith(("{", "["))]
    if not lines:
        raise RuntimeError(f"no result from {args}: {out.stderr[-2000:]}")
    return json.loads(lines[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--timeout", type=float, default=150.0, help="wall seconds per solve")
    ap.add_argument("--out", default=None, help="directory for zone_guard.tsv, summary.txt")
    a = ap.parse_args(argv)
    columns = "lam alpha beta phase p_cav tol where status step/tol structure guard/solve solve_s"
    head = columns.replace(" ", "\t")
    rows, ratios, costs, lines = [], [], [], [head]
    for scene in (*TEST_SCENES, *TABLE):
        *args, where = scene
        r = _run(_ONE, args, a.timeout)
        if r is None:
            r = {"status": "timeout", "step": float("nan"), "solve_s": a.timeout}
        tol = args[5]
        guarded = r["status"] in ("ok", "not a steady state")
        ratio = r["step"] / tol if guarded else float("nan")  # another error's residual
        cost = r["guard_s"] / (r["solve_s"] - r["guard_s"]) if r["status"] == "ok" else float("nan")
        if r["status"] == "ok":
            ratios.append(ratio)
            costs.append(cost)
        line = "\t".join(
            [
                *(f"{v:.6g}" for v in args),
                where,
                r["status"],
                f"{ratio:.3g}",
                repr(r.get("structure", r.get("why", ""))),
                f"{cost:.3g}",
                f"{r['solve_s']:.1f}",
            ]
        )
        lines.append(line)
        print(line, flush=True)
        rows.append(r)
    art = []
    for args in ARTEFACT_SCENES:
        for name, others, verdict, step, why in _run(_ARTEFACTS, args, 10 * a.timeout):
            art.append(
                f"{args}\t{name}\tother guards: {others}\tzone guard: {verdict}\t"
                f"step/tol {step / args[5]:.3g}\t{why}"
            )
            print(art[-1], flush=True)
    for name, _others, verdict, ratio, why in _run(_UNMOVED, (), 10 * a.timeout):
        art.append(f"FRONT_SCENE\t{name}\tzone guard: {verdict}\tstep/tol {ratio:.3g}\t{why}")
        print(art[-1], flush=True)
    summary = [
        f"converged {len(ratios)} of {len(rows)} scenes "
        f"({sum(r['status'] == 'timeout' for r in rows)} timeouts); refused by the zone guard: "
        f"{sum(r['status'] == 'not a steady state' for r in rows)}",
        f"accepted step/tol: max {max(ratios):.3g}, median {statistics.median(ratios):.3g}",
        f"guard time / solve time: max {max(costs):.3g}, median {statistics.median(costs):.3g}",
        *art,
    ]
    print("\n".join(summary))
    if a.out:
        os.makedirs(a.out, exist_ok=True)
        with open(os.path.join(a.out, "zone_guard.tsv"), "w") as fh:
            fh.write("\n".join(lines) + "\n")
        with open(os.path.join(a.out, "summary.txt"), "w") as fh:
            fh.write("\n".join(summary) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
