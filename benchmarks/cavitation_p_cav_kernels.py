"""The cavitation model at p_cav < 0 under several OpenBLAS kernels: does each scene converge,
and do the kernels' answers agree within their error estimates?

    for k in Haswell SkylakeX Zen Sandybridge; do
        OPENBLAS_CORETYPE=$k OMP_NUM_THREADS=1 python benchmarks/cavitation_p_cav_kernels.py run $k >> F.jsonl
    done
    python benchmarks/cavitation_p_cav_kernels.py table F.jsonl

(a measurement, not a test). OpenBLAS picks its kernel when it is loaded, so each kernel is
one process. The scenes are those of the p_cav tests (tests/test_cavitation.py): (5, 0.1, 0)
at p_cav = 0 .. -1e-2, (5, 0.1, 1) at -0.01 and -0.1, the --physical test's scene
(lam = 5.2259, alpha = 1, beta = 0) and the profile test's at tol 1e-5. ``table`` prints one
line per scene: c and mu of the first kernel, the largest pairwise relative difference over
(c, h*, mu) as a fraction of the larger of the two estimates, and each kernel's node count.
"""

from __future__ import annotations

import argparse
import itertools
import json
import time

SCENES = [((5.0, 0.1, 0.0), 1e-6, p) for p in (0.0, -1e-5, -1e-4, -1e-3, -1e-2)]
SCENES += [((5.0, 0.1, 1.0), 1e-6, p) for p in (-0.01, -0.1)]
SCENES += [((5.225940942321501, 1.0, 0.0), 1e-5, -1e-3), ((5.0, 0.1, 0.0), 1e-5, -1e-3)]


def run(kernel: str) -> None:
    from softlube import numerics as n

    for P, tol, p_cav in SCENES:
        t0 = time.perf_counter()
        rec = dict(kernel=kernel, scene=list(P), tol=tol, p_cav=p_cav)
        try:
            s = n.solve(n.Params(*P), tol=tol, model="cavitation", p_cav=p_cav)
            rec.update(c=s.c, h_star=s.h_star, mu=s.mu, est=s.error_estimate, nodes=s.nodes)
        except n.ConvergenceError as exc:
            rec.update(fail=str(exc))
        rec["wall_s"] = time.perf_counter() - t0
        print(json.dumps(rec), flush=True)


def table(path: str) -> None:
    from softlube.numerics.relative_error import max_relative_error

    rows = [json.loads(line) for line in open(path)]
    scenes: dict = {}
    for r in rows:
        scenes.setdefault((tuple(r["scene"]), r["tol"], r["p_cav"]), []).append(r)
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    print("scene (lam, alpha, beta) tol p_cav | c, mu (first kernel) | worst diff/est | nodes")
    print("  kernels:", ", ".join(kernels))
    for (P, tol, p_cav), rs in scenes.items():
        ok = [r for r in rs if "fail" not in r]
        failed = [r["kernel"] for r in rs if "fail" in r]
        worst = max(
            (
                max_relative_error(a, b) / max(a["est"], b["est"])
                for a, b in itertools.combinations(ok, 2)
            ),
            default=float("nan"),
        )
        nodes = "/".join(str(r.get("nodes", "FAIL")) for r in rs)
        head = f"{ok[0]['c']:.10f} {ok[0]['mu']:.10f}" if ok else "-"
        fail = f" FAILED: {', '.join(failed)}" if failed else ""
        print(f"{P} {tol:.0e} {p_cav:g} | {head} | {worst:.2f} | {nodes}{fail}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("run").add_argument("kernel")
    sub.add_parser("table").add_argument("path")
    a = ap.parse_args(argv)
    run(a.kernel) if a.cmd == "run" else table(a.path)


if __name__ == "__main__":
    main()
