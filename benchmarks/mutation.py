"""Mutation score of the fast test suite: plant realistic bugs one at a time and see which
test catches each.

    nice python benchmarks/mutation.py                 # every mutant, a report at the end
    python benchmarks/mutation.py --check              # only: does each mutant's text match?
    python benchmarks/mutation.py --only far_b6 x_hat  # a few mutants by id
    python benchmarks/mutation.py --out results/mutation.json

Each mutant is (id, file, exact old text, new text, test subset, what it models). The old
text must occur exactly once in the file; a mutant whose text no longer matches (the code
moved or changed) is reported as STALE, not run, so the list can be rerun after a merge
and fixed by hand. For every mutant the repository (tracked and untracked, not ignored
files) is copied into a scratch directory named ``softlube`` (never the checkout's own
files), the text is replaced there and pytest runs with that copy first on sys.path:
first the mutant's relevant subset with ``-x``; if that passes, the whole fast suite
(``-x``, without tests/test_packaging.py, which checks the install location and so fails
in any scratch copy), so that "survived" means the fast suite missed it. Each run has a timeout
(``--timeout``, default 900 s); a timeout counts as caught only if no test passed it, and
is reported as TIMEOUT. One mutant at a time: this is slow on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# cheap, discriminating files first (-x stops at the first failure)
CORE = [
    "tests/test_discretisation.py",
    "tests/test_solver.py",
    "tests/test_truncation.py",
    "tests/test_independent_reference.py",
    "tests/test_properties.py",
]
FAR = [
    "tests/test_far_field.py",
    "tests/test_discretisation.py",
    "tests/test_truncation.py",
    "tests/test_solver.py",
]

# (id, file, old, new, subset, what it models)
MUTANTS = [
    # -- far-field series (coefficients, signs, orders) ---------------------------------
    (
        "far_b6",
        "numerics/models/far_field.py",
        "beta * beta / 12.0),",
        "beta * beta / 24.0),",
        FAR,
        "friction tail: beta^2/12 -> beta^2/24 (named survivor 1)",
    ),
    (
        "far_a5",
        "numerics/models/far_field.py",
        "5: -lam * (2 * c - H) / 5.0,",
        "5: -lam * (2 * c - H) / 6.0,",
        FAR,
        "pressure series a5 coefficient",
    ),
    (
        "far_a7_sign",
        "numerics/models/far_field.py",
        "7: -3 * lam * (8 * c * c - 8 * c * H + b2) / 56.0,",
        "7: -3 * lam * (8 * c * c + 8 * c * H + b2) / 56.0,",
        FAR,
        "pressure series a7 sign",
    ),
    (
        "far_a8_drop",
        "numerics/models/far_field.py",
        "8: -lam * lam / 12.0,",
        "8: 0.0 * lam,",
        FAR,
        "pressure series order: a8 dropped",
    ),
    (
        "far_shear_b2",
        "numerics/models/far_field.py",
        "2: -lam / 3.0,",
        "2: -lam / 6.0,",
        FAR,
        "shear tail leading coefficient",
    ),
    (
        "far_osc_sign",
        "numerics/models/far_field.py",
        "- 6 * u**7 * np.cos(arg) / (k * k))",
        "+ 6 * u**7 * np.cos(arg) / (k * k))",
        FAR,
        "oscillatory pressure tail: sign of u^7",
    ),
    (
        "far_pd_mean",
        "numerics/models/far_field.py",
        "- lam * beta * beta / 4.0",
        "- lam * beta * beta / 2.0",
        FAR,
        "pressure-drag tail: mean of the oscillatory product",
    ),
    (
        "far_b9_drop",
        "numerics/models/far_field.py",
        "9: lam * lam * (32 * c / 45.0 - 7 * H / 15.0),",
        "9: 0.0 * lam,",
        FAR,
        "friction tail order: b9 dropped",
    ),
    (
        "far_dadc",
        "numerics/models/far_field.py",
        "5: -2 * lam / 5.0,",
        "5: -2 * lam / 4.0,",
        FAR,
        "far-field Jacobian entry d a5/dc (Newton only)",
    ),
    (
        "far_load_osc",
        "numerics/models/far_field.py",
        "return lam * beta * x**-6 * np.cos(k * x + ph) / (k * k)",
        "return -lam * beta * x**-6 * np.cos(k * x + ph) / (k * k)",
        FAR,
        "oscillatory load tail sign",
    ),
    # -- the model's equations ----------------------------------------------------------
    (
        "model_wall",
        "numerics/models/full_sommerfeld.py",
        "return params.lam * (2.0 / (3.0 * h) - H / (2.0 * h * h))",
        "return params.lam * (2.0 / (3.0 * h) - H / (2.5 * h * h))",
        CORE,
        "wall-form drag integrand",
    ),
    (
        "model_Fh",
        "numerics/models/full_sommerfeld.py",
        "Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih",
        "Fh = lam * (3.0 * H - 2.1 * h) * ih3 * ih",
        CORE,
        "flux-law derivative dF/dh (Jacobian)",
    ),
    (
        "model_surface",
        "numerics/models/geometry.py",
        "return x * x + 0.5 * params.beta * np.cos(params.k * x + params.phase)",
        "return x * x + 0.5 * params.beta * np.cos(params.k * x - params.phase)",
        CORE,
        "pattern phase sign in the surface (slope left alone)",
    ),
    # -- discretisation -----------------------------------------------------------------
    (
        "hs_mid",
        "numerics/discretisation/interval.py",
        "return 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 8.0",
        "return 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 6.0",
        CORE,
        "Hermite midpoint coefficient",
    ),
    (
        "hs_load",
        "numerics/discretisation/interval.py",
        "d * d * (FL - FR) / 12.0",
        "d * d * (FL - FR) / 10.0",
        CORE,
        "Hermite load-integral coefficient",
    ),
    (
        "hs_simpson",
        "numerics/discretisation/interval.py",
        "return d * (fL + 4.0 * fm + fR) / 6.0",
        "return d * (fL + 2.0 * fm + fR) / 4.0",
        CORE,
        "Simpson weights of the array rows and the force integrals, one function (order 4 -> 2)",
    ),
    (
        "forces_mu",
        "numerics/discretisation/forces.py",
        "mu=0.75 * float(drag),",
        "mu=0.8 * float(drag),",
        CORE,
        "mu = (3/4) drag factor",
    ),
    # the compiled loops the full-Sommerfeld Newton step runs (numerics/discretisation/kernels.py)
    (
        "kern_simpson",
        "numerics/discretisation/kernels.py",
        "r[2 * i + 1] = p1 - p0 - di * (FL + 4.0 * Fm + FR) / 6.0",
        "r[2 * i + 1] = p1 - p0 - di * (FL + 2.0 * Fm + FR) / 4.0",
        CORE,
        "compiled collocation weights (order 4 -> 2)",
    ),
    (
        "kern_load",
        "numerics/discretisation/kernels.py",
        "q[i] = di * 0.5 * (p0 + p1) + di * di * (FL - FR) / 12.0",
        "q[i] = di * 0.5 * (p0 + p1) + di * di * (FL - FR) / 10.0",
        CORE,
        "compiled load-integral coefficient",
    ),
    (
        "kern_jac_c",
        "numerics/discretisation/kernels.py",
        "pm_c = di * (-FhL + FhR) / 8.0",
        "pm_c = di * (FhL - FhR) / 8.0",
        CORE,
        "compiled Jacobian: midpoint dp/dc sign (Newton slows, answers unchanged)",
    ),
    (
        "kern_jac_du",
        "numerics/discretisation/kernels.py",
        "du[k + 1] = 1.0 - di * (4.0 * Fm_pj + FhR) / 6.0",
        "du[k + 1] = 1.0 - di * (2.0 * Fm_pj + FhR) / 6.0",
        CORE,
        "compiled Jacobian: superdiagonal weight",
    ),
    # -- estimates, tolerances, domain, meshes ------------------------------------------
    (
        "richardson_15",
        "numerics/solvers/full_hooks.py",
        "richardson_divisor: float = 15.0",
        "richardson_divisor: float = 150.0",
        CORE,
        "Richardson factor 15 -> 150",
    ),
    (
        "sum_drop_trunc",
        "numerics/solvers/strategy.py",
        "err = err_mesh + err_trunc",
        "err = err_mesh",
        CORE,
        "estimate without the truncation part",
    ),
    (
        "kappa_exp",
        "numerics/solvers/strategy.py",
        "return (2880.0 * tol / settings.kappa_nodes) ** 0.2",
        "return (2880.0 * tol / settings.kappa_nodes) ** 0.25",
        CORE,
        "first mesh accuracy from tol",
    ),
    (
        "rigid_start",
        "numerics/solvers/full_hooks.py",
        "p = (lam * ac**-1.5 / 6.0) *",
        "p = (lam * ac**-1.5 / 3.0) *",
        CORE,
        "rigid start pressure amplitude",
    ),
    (
        "x_hat",
        "numerics/settings.py",
        "x_hat: float = 30.0",
        "x_hat: float = 10.0",
        CORE + FAR,
        "default truncation x_hat 30 -> 10 (named survivor 3)",
    ),
    (
        "safety",
        "numerics/settings.py",
        "estimate_safety: float = 0.5",
        "estimate_safety: float = 5.0",
        CORE,
        "estimate must be below 5 tol instead of tol/2",
    ),
    (
        "n_pattern",
        "numerics/settings.py",
        "n_pattern: int = 12",
        "n_pattern: int = 4",
        CORE,
        "pattern floor 12 -> 4 nodes per period",
    ),
    (
        "far_spacing",
        "numerics/settings.py",
        "far_spacing: float = 0.15",
        "far_spacing: float = 0.6",
        CORE,
        "far-field spacing cap",
    ),
    (
        "indicator_24",
        "numerics/discretisation/adaptation.py",
        "d4 = 24.0 * np.abs(dd)",
        "d4 = 2.4 * np.abs(dd)",
        CORE,
        "error indicator factor (fourth derivative)",
    ),
    (
        "indicator_order",
        "numerics/discretisation/adaptation.py",
        "for k in range(1, 5):",
        "for k in range(1, 4):",
        CORE,
        "indicator: third instead of fourth divided differences",
    ),
    (
        "even_intervals",
        "numerics/discretisation/adaptation.py",
        "n += n % 2",
        "n += 0",
        ["tests/test_richardson_mesh.py", *CORE],
        "mesh index: odd interval counts allowed (Richardson coarsening)",
    ),
    (
        "trunc_safety",
        "numerics/solvers/truncation.py",
        "safety = 1.0 / (1.0 - w**-ORDER)",
        "safety = 0.1",
        ["tests/test_truncation.py", *CORE],
        "truncation estimate factor",
    ),
    (
        "trunc_widens",
        "numerics/solvers/truncation.py",
        "WIDENS = (1.5, 2.0)",
        "WIDENS = (1.5,)",
        ["tests/test_truncation.py", *CORE],
        "truncation estimate: one comparison domain",
    ),
    # -- asymptotics --------------------------------------------------------------------
    (
        "ahat8_drop",
        "asymptotics/finite_ahat.py",
        "for o in (2, 4, 6, 8)",
        "for o in (2, 4, 6)",
        ["tests/test_asymptotics_finite_ahat.py"],
        "L2 ahat-series: ahat^8 dropped (named survivor 2)",
    ),
    (
        "ahat_switch",
        "asymptotics/finite_ahat.py",
        "if ahat_value < 0.04:",
        "if ahat_value < 0.4:",
        ["tests/test_asymptotics_finite_ahat.py"],
        "series branch used far outside its range",
    ),
    (
        "ahat_r3",
        "asymptotics/finite_ahat.py",
        "r3 = 6 * (3 * S0 * _a**-4 - 2 * _a**-3)",
        "r3 = 6 * (3 * S0 * _a**-4 - 3 * _a**-3)",
        ["tests/test_asymptotics_finite_ahat.py"],
        "cos-part of dP0'/deps",
    ),
    (
        "large_48",
        "asymptotics/large_lambda.py",
        "C0 = (lam**2 * L0 / 48) ** sp.Rational(2, 7)",
        "C0 = (lam**2 * L0 / 24) ** sp.Rational(2, 7)",
        ["tests/test_asymptotics_large_lambda.py"],
        "large-lam law prefactor 1/48",
    ),
    (
        "large_kC",
        "asymptotics/large_lambda.py",
        "kC_beta = sp.simplify(L2 / (14 * L0))",
        "kC_beta = sp.simplify(L2 / (7 * L0))",
        ["tests/test_asymptotics_large_lambda.py"],
        "large-lam beta^2 correction of c",
    ),
    (
        "dry_q",
        "asymptotics/dry_scaling.py",
        "q = sp.Rational(1, 4)",
        "q = sp.Rational(1, 3)",
        ["tests/test_asymptotics_dry_scaling.py"],
        "dry scaling exponent of c",
    ),
    (
        "dry_n",
        "asymptotics/dry_scaling.py",
        "beta_value**0.125 / alpha_value",
        "beta_value**0.25 / alpha_value",
        ["tests/test_asymptotics_dry_scaling.py"],
        "dry patch-count exponent",
    ),
    (
        "small_lam_emax",
        "asymptotics/small_lambda.py",
        "sp.diff(eta + 2 * x * eta**3, eta)",
        "sp.diff(eta + 3 * x * eta**3, eta)",
        ["tests/test_asymptotics_small_lambda.py"],
        "small-lam inlet maximum",
    ),
    (
        "two_scale_panels",
        "asymptotics/two_scale.py",
        "npan = max(n // 16, 8)",
        "npan = max(n // 64, 2)",
        ["tests/test_asymptotics_two_scale.py"],
        "two-scale quadrature resolution",
    ),
]


SOURCE = ROOT  # the tree that is copied and mutated (--source)


def _files() -> list[str]:
    out = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard"],
        cwd=SOURCE,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return [f for f in out if (SOURCE / f).is_file()]


def _copy(dest: Path) -> None:
    for f in _files():
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(SOURCE / f, target)


def check(mutant) -> int:
    _, path, old, *_ = mutant
    return (SOURCE / path).read_text().count(old)


def _pytest(pkg: Path, args: list[str], timeout: float, env: dict) -> tuple[str, str, float]:
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *args]
    try:
        proc = subprocess.run(
            cmd, cwd=pkg, env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        return "timeout", "", time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    m = re.search(r"^(FAILED|ERROR) (\S+)", out, re.M)
    if proc.returncode == 0:
        return "passed", "", time.perf_counter() - t0
    return "failed", (m.group(2) if m else f"exit {proc.returncode}"), time.perf_counter() - t0


def run(mutant, timeout: float, cache: Path) -> dict:
    mid, path, old, new, subset, what = mutant
    subset = list(dict.fromkeys(subset))  # each file once, in order
    with tempfile.TemporaryDirectory(prefix="softlube-mutant-") as tmp:
        pkg = Path(tmp) / "softlube"  # a folder named like the package: it is the package
        _copy(pkg)
        src = pkg / path
        src.write_text(src.read_text().replace(old, new, 1))
        env = dict(
            os.environ, PYTHONPATH=tmp, SOFTLUBE_CACHE_DIR=str(cache), PYTHONDONTWRITEBYTECODE="1"
        )
        status, test, wall = _pytest(pkg, subset, timeout, env)
        stage = "subset"
        if status == "passed":
            # test_packaging checks that the installed softlube is the checkout under test,
            # which a scratch copy never is: it would "catch" every mutant
            status, test, w2 = _pytest(pkg, ["--ignore=tests/test_packaging.py"], timeout, env)
            wall += w2
            stage = "fast suite"
    caught = status == "failed"
    return {
        "id": mid,
        "file": path,
        "what": what,
        "result": "caught" if caught else ("TIMEOUT" if status == "timeout" else "SURVIVED"),
        "by": test,
        "stage": stage,
        "wall_s": round(wall, 1),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only report whether each text matches")
    ap.add_argument("--only", nargs="*", default=None, help="mutant ids to run")
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per pytest run")
    ap.add_argument("--out", type=Path, default=None, help="write the results as JSON here")
    ap.add_argument(
        "--source",
        type=Path,
        default=ROOT,
        help="git checkout to copy and mutate (default: this one), e.g. a snapshot "
        "so that edits made during the run do not leak into it",
    )
    a = ap.parse_args(argv)
    global SOURCE
    SOURCE = a.source.resolve()
    mutants = [m for m in MUTANTS if a.only is None or m[0] in a.only]
    stale = [m for m in mutants if check(m) != 1]
    for m in stale:
        print(f"STALE  {m[0]:18s} {m[1]}: old text found {check(m)} times (need exactly 1)")
    if a.check:
        print(f"{len(mutants) - len(stale)} of {len(mutants)} mutants match")
        return 1 if stale else 0
    cache = Path(tempfile.mkdtemp(prefix="softlube-mutation-cache-"))
    results = []
    for m in mutants:
        if m in stale:
            continue
        r = run(m, a.timeout, cache)
        results.append(r)
        print(
            f"{r['result']:8s} {r['id']:18s} {r['wall_s']:7.1f}s  {r['by'] or '-'}  ({r['what']})",
            flush=True,
        )
        if a.out:
            a.out.parent.mkdir(parents=True, exist_ok=True)
            a.out.write_text(
                json.dumps({"results": results, "stale": [m[0] for m in stale]}, indent=1)
            )
    caught = sum(r["result"] == "caught" for r in results)
    print(
        f"\nmutation score: {caught}/{len(results)} caught"
        + (f", {len(stale)} stale (not run)" if stale else "")
    )
    for r in results:
        if r["result"] != "caught":
            print(f"  {r['result']}: {r['id']} ({r['what']})")
    shutil.rmtree(cache, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
