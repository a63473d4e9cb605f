"""Interval coverage, bias and cost of ``softlube.fit`` on synthetic Stribeck curves.

    nice -n 10 python benchmarks/fit_coverage.py [--seeds 200] [--out DIR] [--fit shear_modulus,amplitude]

Synthetic data from the model itself: the contact TRUTH (alpha = 0.60, beta = 0.40; or
FOLD_TRUTH with ``--truth fold``), 30
speeds log-spaced over lam = 1e-3 .. 1e2, the true curve solved once at tol 1e-9 along one
continuation line; per seed s (numpy default_rng(s)): mu_i = mu_true,i (1 + 0.02 e_i), e_i
standard normal, mu_err = 0.02 mu_true (known), and each fitted value's guess the truth
times 2^U(-1, 1) (up to a factor 2 off, log-uniform). Each seed is one ``softlube.fit`` with
the defaults (grid 3, tol 1e-7).

Reported (targets of issue 25): the fraction of seeds whose 95% interval contains the truth,
per parameter and jointly, with its 95% Wilson interval (target 93-97%); the bias, as the
mean of (estimate - truth)/stderr (unbiased: 0 within its standard error 1/sqrt(N)) and the
mean relative error; how often the best minimum is the global one (its chi2 not above the
chi2 at the truth); the distinct minima; the intervals used (Jacobian or profile); each
fit's CPU and wall time (target: a two-parameter fit <= 5 s on one core). Rows are appended
to DIR/rows.jsonl as they finish: an interrupted run resumes.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

import numpy as np

import softlube
from softlube.numerics.fit.parametrisation import groups, to_variable
from softlube.numerics.fit.stribeck import StribeckModel

TRUTH = {
    "radius": 0.01,
    "load": 100.0,
    "viscosity": 0.1,
    "thickness": 5e-5,
    "shear_modulus": 1e5,
    "poisson": 0.3,
    "amplitude": 3.6e-6,
    "wavelength": 7.2e-4,
    "phase": 0.0,
}
#: a second truth where the box of guesses reaches a fold of the Stribeck curve (alpha = 0.30,
#: beta = 0.50: two steady states near lam = 0.017 at beta >~ 0.55, chi2 jumps where the fold
#: crosses a measured speed): ``--truth fold``
FOLD_TRUTH = {**TRUTH, "amplitude": 4.5e-6, "wavelength": 3.6e-4}
TRUTHS = {"default": TRUTH, "fold": FOLD_TRUTH}
NOISE = 0.02
N_SPEEDS = 30


def true_curve(names, truth):
    g = groups(truth)
    speeds = np.logspace(-3, 2, N_SPEEDS) / g["lam_per_speed"]
    line = StribeckModel(speeds, truth, names, tol=1e-9)
    ev = line.evaluate(np.array([to_variable(n, truth[n]) for n in names]), jacobian=False)
    if ev.failures:
        raise RuntimeError(f"the true curve fails: {ev.failures}")
    return speeds, ev.mu


def one_seed(seed, names, speeds, mu_true, truth):
    rng = np.random.default_rng(seed)
    mu = mu_true * (1.0 + NOISE * rng.standard_normal(mu_true.size))
    guess = dict(truth)
    for n in names:
        guess[n] = truth[n] * 2.0 ** rng.uniform(-1.0, 1.0)
    t0, c0 = time.perf_counter(), time.process_time()
    row = {"seed": seed, "guess": {n: guess[n] for n in names}}
    try:
        r = softlube.fit(speeds, mu, guess, fit=names, mu_err=NOISE * mu_true)
    except Exception as exc:  # recorded, never dropped
        row.update(error=f"{type(exc).__name__}: {exc}")
        return row
    row.update(
        cpu_s=time.process_time() - c0,
        wall_s=time.perf_counter() - t0,
        chi2=r.chi2,
        converged=r.converged,
        minima=[m.chi2 for m in r.minima],
        evaluations=r.evaluations,
        warnings=list(r.warnings),
        fitted={n: f.to_dict() for n, f in r.fitted.items()},
    )
    # chi2 at the truth with this seed's noise (is the reported minimum the global one?)
    row["chi2_truth"] = float(np.sum(((mu - mu_true) / (NOISE * mu_true)) ** 2))
    return row


def wilson(k, n, z=1.96):
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (c - h, c + h)


def summarise(rows, names, truth):
    ok = [r for r in rows if "error" not in r]
    n = len(ok)
    out = {"seeds": len(rows), "fits": n, "errors": [r for r in rows if "error" in r]}
    inside_all = np.ones(n, dtype=bool)
    for name in names:
        lo = np.array([r["fitted"][name]["ci95"][0] or -np.inf for r in ok])
        hi = np.array([r["fitted"][name]["ci95"][1] or np.inf for r in ok])
        val = np.array([r["fitted"][name]["value"] for r in ok])
        se = np.array([r["fitted"][name]["stderr"] for r in ok])
        inside = (lo <= truth[name]) & (truth[name] <= hi)
        inside_all &= inside
        z = (val - truth[name]) / se
        out[name] = {
            "coverage": float(inside.mean()),
            "coverage_wilson95": wilson(int(inside.sum()), n),
            "mean_z": float(z.mean()),
            "mean_z_stderr": float(z.std(ddof=1) / math.sqrt(n)),
            "sd_z": float(z.std(ddof=1)),
            "mean_relative_error": float(np.mean(val / truth[name] - 1)),
            "median_relative_stderr": float(np.median(se / val)),
            "profile_intervals": int(sum(r["fitted"][name]["interval"] == "profile" for r in ok)),
        }
    out["joint_coverage"] = float(inside_all.mean())
    out["joint_coverage_wilson95"] = wilson(int(inside_all.sum()), n)
    # the best minimum is the global one when its chi2 is not above the truth's
    out["global_found"] = float(np.mean([r["chi2"] <= r["chi2_truth"] + 1e-6 for r in ok]))
    out["several_minima"] = int(sum(len(r["minima"]) > 1 for r in ok))
    out["not_converged"] = int(sum(not r["converged"] for r in ok))
    cpu = np.array([r["cpu_s"] for r in ok])
    wall = np.array([r["wall_s"] for r in ok])
    out["cpu_s"] = {
        "median": float(np.median(cpu)),
        "p90": float(np.percentile(cpu, 90)),
        "max": float(cpu.max()),
    }
    out["wall_s"] = {
        "median": float(np.median(wall)),
        "p90": float(np.percentile(wall, 90)),
        "max": float(wall.max()),
    }
    out["evaluations_median"] = float(np.median([r["evaluations"] for r in ok]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=200)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--fit", default="shear_modulus,amplitude")
    ap.add_argument("--out", default="benchmarks/measured/fit_coverage")
    ap.add_argument("--truth", choices=TRUTHS, default="default")
    a = ap.parse_args(argv)
    truth = TRUTHS[a.truth]
    names = tuple(a.fit.split(","))
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "rows.jsonl"
    done = {}
    if path.exists():
        for line in path.read_text().splitlines():
            r = json.loads(line)
            done[r["seed"]] = r
    t0 = time.perf_counter()
    speeds, mu_true = true_curve(names, truth)
    print(
        f"true curve: {N_SPEEDS} speeds {speeds[0]:.3g} .. {speeds[-1]:.3g} m/s; groups {groups(truth)}"
    )
    load0 = os.getloadavg()
    with path.open("a") as f:
        for seed in range(a.first, a.first + a.seeds):
            if seed in done:
                continue
            row = one_seed(seed, names, speeds, mu_true, truth)
            done[seed] = row
            f.write(json.dumps(row) + "\n")
            f.flush()
            msg = (
                row.get("error")
                or " ".join(f"{n}={row['fitted'][n]['value']:.4g}" for n in names)
                + f" chi2={row['chi2']:.1f} cpu={row['cpu_s']:.1f}s"
            )
            print(f"seed {seed}: {msg}", flush=True)
    rows = [done[s] for s in range(a.first, a.first + a.seeds) if s in done]
    summary = summarise(rows, names, truth)
    summary.update(
        truth=truth,
        fitted=names,
        noise=NOISE,
        speeds=N_SPEEDS,
        run_wall_s=time.perf_counter() - t0,
        load=[load0, os.getloadavg()],
    )
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(json.dumps({k: v for k, v in summary.items() if k != "errors"}, indent=1))
    print(f"errors: {len(summary['errors'])}")


if __name__ == "__main__":
    main()
