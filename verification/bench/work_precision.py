"""Work-precision: wall time against the true error, for each method and model, per scene.

For every scene of a small panel (small lam with a pattern, moderate lam, large lam, small
alpha) and every solver (methods newton, bvp, shooting of the full model; the reduced models
rigid, homogenised, dry; model auto) at tol = 1e-3 ... 1e-11, record the wall time, the
returned error estimate and the TRUE error: the largest relative error over (c, h*, mu)
(:mod:`softlube.numerics.relative_error`) against a reference from the tightest solve of the
best independent method,

    newton       against the best independent solution of the run (the converged bvp or
                 shooting solve with the smallest error estimate, bvp at tol 1e-10 included:
                 independent discretisations and error control),
    every other  against newton at tol 1e-11,

(so the error floor of a row is the reference's own error, ~1e-11 to 1e-10). A solver that fails
records ``converged = False`` and why. Speed ratios at equal accuracy compare the time each
solver needs for a given true error, interpolated log-log along its curve, against newton's
at the same error, over the range of errors both reach (all from the same run).

Functions return plain dicts/lists (JSON-ready); :func:`plot_scene` draws one scene's chart
(matplotlib imported lazily; ``ax=None`` makes a figure; never shows).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...numerics import ConvergenceError, Params, solve
from ...numerics.relative_error import max_relative_error

__all__ = [
    "PANEL",
    "QUICK_PANEL",
    "SOLVERS",
    "equal_accuracy_ratios",
    "plot_scene",
    "run",
    "run_scene",
]

PANEL = {
    "small_lam_pattern": Params(0.05, 0.1, 1.0),
    "moderate": Params(2.0, 0.1, 1.0),
    "large_lam": Params(1000.0, 0.6, 4.0),
    "small_alpha": Params(20.0, 0.02, 1.0),
    "smooth_small_lam": Params(0.01, 0.1, 0.0),
}
QUICK_PANEL = {"moderate": PANEL["moderate"], "smooth_fast": Params(1e4, 0.1, 0.0)}
TOLS = tuple(10.0**-k for k in range(3, 12))
QUICK_TOLS = (1e-3, 1e-5)
#: solver label -> (method, model)
SOLVERS = {
    "newton": ("newton", "full"),
    "bvp": ("bvp", "full"),
    "shooting": ("shooting", "full"),
    "rigid": ("newton", "rigid"),
    "homogenised": ("newton", "homogenised"),
    "dry": ("newton", "dry"),
    "auto": ("newton", "auto"),
}
REDUCED = ("rigid", "homogenised", "dry")


def _timed(params, tol, method, model):
    t0 = time.perf_counter()
    try:
        s = solve(params, tol=tol, method=method, model=model)
    except (ConvergenceError, ValueError) as exc:
        return (
            None,
            time.perf_counter() - t0,
            f"{type(exc).__name__}: {getattr(exc, 'message', exc)}",
        )
    return s, time.perf_counter() - t0, ""


def references(params: Params) -> dict:
    """The two references: newton at 1e-11 and bvp at 1e-10 (None where it fails)."""
    out = {}
    for name, method, tol in (("newton", "newton", 1e-11), ("bvp", "bvp", 1e-10)):
        s, t, why = _timed(params, tol, method, "full")
        out[name] = {"solution": s, "wall_s": t, "failure": why, "tol": tol}
    return out


def run_scene(
    name: str,
    params: Params,
    tols=TOLS,
    solvers=tuple(SOLVERS),
    *,
    refs: dict | None = None,
    time_budget: float = 60.0,
) -> list[dict]:
    """Rows {scene, solver, method, model, tol, wall_s, error, error_estimate, converged,
    failure, reference} for one scene. A solver whose last solve took more than
    ``time_budget`` seconds is not run at tighter tolerances (row failure "skipped: ...").

    newton's rows are measured last, against the best independent solution of the run: the
    converged bvp or shooting solve (the bvp reference at 1e-10 included) with the smallest
    error estimate; the others against newton at 1e-11."""
    refs = references(params) if refs is None else refs
    rows, newton_sols = [], []
    indep = []  # (error_estimate, label, solution) of converged bvp/shooting solves
    if refs["bvp"]["solution"] is not None:
        s = refs["bvp"]["solution"]
        indep.append((s.error_estimate, f"bvp tol {refs['bvp']['tol']:g}", s))
    for label in solvers:
        method, model = SOLVERS[label]
        tl = (1e-8,) if label in REDUCED else tols  # reduced: the model error sets accuracy
        slow = None
        for tol in sorted(tl, reverse=True):
            row = {
                "scene": name,
                **params.to_dict(),
                "solver": label,
                "method": method,
                "model": model,
                "tol": tol,
                "chosen_model": "",
                "reference": "",
            }
            if slow is not None:
                rows.append(
                    {
                        **row,
                        "converged": False,
                        "wall_s": math.nan,
                        "error": math.nan,
                        "error_estimate": math.nan,
                        "failure": slow,
                    }
                )
                continue
            s, t, why = _timed(params, tol, method, model)
            rows.append(
                {
                    **row,
                    "converged": s is not None,
                    "wall_s": t,
                    "error": math.nan,
                    "error_estimate": s.error_estimate if s is not None else math.nan,
                    "chosen_model": s.model if s is not None else "",
                    "failure": why,
                }
            )
            if s is not None and label in ("bvp", "shooting"):
                indep.append((s.error_estimate, f"{label} tol {tol:g}", s))
            if label == "newton":
                newton_sols.append((rows[-1], s))
            elif s is not None and refs["newton"]["solution"] is not None:
                rows[-1]["error"] = max_relative_error(refs["newton"]["solution"], s)
                rows[-1]["reference"] = f"newton tol {refs['newton']['tol']:g}"
            if t > time_budget:
                slow = f"skipped: the solve at tol {tol:g} took {t:.0f} s (> {time_budget:g} s)"
    if indep:
        est, ref_label, ref = min(indep, key=lambda v: v[0])
        for row, s in newton_sols:
            if s is not None:
                row["error"] = max_relative_error(ref, s)
                row["reference"] = f"{ref_label} (estimate {est:.1e})"
    return rows


def equal_accuracy_ratios(
    rows: list[dict], baseline: str = "newton", points: int = 5
) -> list[dict]:
    """Per scene and solver: wall-time ratio solver/baseline at equal TRUE error.

    Each curve (error, wall_s) is made monotone (the fastest time reaching each error or
    better) and interpolated linearly in log-log; ratios are taken at ``points`` errors
    spread log-uniformly over the range both curves cover. Returns rows {scene, solver,
    errors, ratios, min_ratio, median_ratio} (empty lists where the ranges do not overlap)."""
    out = []
    scenes = sorted({r["scene"] for r in rows})
    for sc in scenes:
        curves = {}
        for r in rows:
            if r["scene"] == sc and r["converged"] and np.isfinite(r["error"]) and r["error"] > 0:
                curves.setdefault(r["solver"], []).append((r["error"], r["wall_s"]))
        if baseline not in curves:
            continue
        base = _monotone(curves[baseline])
        for solver, pts in curves.items():
            if solver == baseline:
                continue
            cur = _monotone(pts)
            lo = max(base[0][0], cur[0][0])
            hi = min(base[-1][0], cur[-1][0])
            errs, ratios = [], []
            if lo <= hi:
                for e in np.geomspace(lo, hi, points) if hi > lo else [lo]:
                    ratios.append(float(_interp(cur, e) / _interp(base, e)))
                    errs.append(float(e))
            out.append(
                {
                    "scene": sc,
                    "solver": solver,
                    "errors": errs,
                    "ratios": ratios,
                    "min_ratio": min(ratios) if ratios else math.nan,
                    "median_ratio": float(np.median(ratios)) if ratios else math.nan,
                }
            )
    return out


def _monotone(pts):
    """Sorted by error; time = the least time reaching that error or a smaller one."""
    pts = sorted(pts)
    best = math.inf
    mono = []
    for e, t in pts:
        best = min(best, t)
        mono.append((e, best))
    return mono


def _interp(curve, e):
    le = np.log([p[0] for p in curve])
    lt = np.log([p[1] for p in curve])
    if len(curve) == 1:
        return float(np.exp(lt[0]))
    return float(np.exp(np.interp(math.log(e), le, lt)))


def run(
    panel=None, tols=TOLS, solvers=tuple(SOLVERS), *, time_budget: float = 60.0, progress=None
) -> dict:
    """The whole work-precision benchmark: {"rows": [...], "ratios": [...], "references": {...}}.

    ``progress(name, rows)`` is called after each scene with every row so far (so a caller
    can write them: an interrupted run keeps its finished scenes)."""
    panel = PANEL if panel is None else panel
    rows, refs_out = [], {}
    for name, params in panel.items():
        refs = references(params)
        refs_out[name] = {
            k: {
                "wall_s": v["wall_s"],
                "failure": v["failure"],
                "tol": v["tol"],
                "c": v["solution"].c if v["solution"] else None,
                "h_star": v["solution"].h_star if v["solution"] else None,
                "mu": v["solution"].mu if v["solution"] else None,
            }
            for k, v in refs.items()
        }
        ok = [s for s in (refs["newton"]["solution"], refs["bvp"]["solution"]) if s is not None]
        if len(ok) == 2:
            refs_out[name]["newton_vs_bvp"] = max_relative_error(*ok)
        rows += run_scene(name, params, tols, solvers, refs=refs, time_budget=time_budget)
        if progress:
            progress(name, rows)
    return {"rows": rows, "ratios": equal_accuracy_ratios(rows), "references": refs_out}


_STYLE = {
    "newton": ("C0", "o-"),
    "bvp": ("C1", "s-"),
    "shooting": ("C3", "^-"),
    "rigid": ("C2", "D"),
    "homogenised": ("C4", "P"),
    "dry": ("C5", "X"),
    "auto": ("C7", "v--"),
}


def plot_scene(rows: list[dict], scene: str, ax=None):
    """Wall time (s) against true error for one scene, one curve per solver. Returns ax."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.4, 4.6))
    title = None
    for solver, (color, style) in _STYLE.items():
        pts = sorted(
            (r["error"], r["wall_s"])
            for r in rows
            if r["scene"] == scene
            and r["solver"] == solver
            and r["converged"]
            and np.isfinite(r["error"])
            and r["error"] > 0
        )
        bad = [
            r for r in rows if r["scene"] == scene and r["solver"] == solver and not r["converged"]
        ]
        if not pts and not bad:
            continue
        na = sum(1 for r in bad if r["failure"].startswith("ValueError"))
        skipped = sum(1 for r in bad if r["failure"].startswith("skipped"))
        failed = len(bad) - na - skipped
        extra = [
            f"{k} {w}" for k, w in ((failed, "failed"), (skipped, "skipped"), (na, "n/a")) if k
        ]
        label = solver + (f" ({', '.join(extra)})" if extra else "")
        if pts:
            e, t = zip(*pts, strict=True)
            ax.loglog(e, t, style, color=color, label=label, ms=5)
        else:
            ax.plot([], [], style, color=color, label=label)
        r0 = next(r for r in rows if r["scene"] == scene)
        title = f"{scene}: lam={r0['lam']:g}, alpha={r0['alpha']:g}, beta={r0['beta']:g}"
    ax.set_xlabel("true error, max relative over (c, h*, mu)")
    ax.set_ylabel("wall time [s]")
    ax.set_title(title or scene, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return ax
