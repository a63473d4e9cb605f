"""The data behind the paper's profile figures: h, p, films and gaps, dry pressure, and the
cumulative drag and lift, from a few solves (no store: they take seconds).

Variables are the toolkit's: x in ell, h and c in ell^2/(2R), p in 3L/(4 ell), mu = mu 2R/ell.
"""

from __future__ import annotations

import math

import numpy as np

from ...numerics import Params, dry_contact
from ...numerics.models.full_sommerfeld import wall_drag
from ...numerics.sweeps.sweep import sweep
from .data import TOL, FigureData

__all__ = [
    "cumulative",
    "dry_pressure",
    "film_gap",
    "film_intervals",
    "profiles",
    "wall_drag_cumulative",
]

PROFILE_LAMS = (5.0, 0.5, 0.05)


def _profile_solutions(ctx):
    pts = [Params(lam, 0.1, 1.0) for lam in PROFILE_LAMS] + [
        Params(0.05, 0.1, 1.6),
        Params(0.05, 0.1, 4.0),
    ]
    if "profiles" not in ctx:
        res = sweep(
            pts,
            tol=TOL,
            workers=ctx.get("workers"),
            keep_solutions=True,
            progress=ctx.get("progress"),
        )
        missing = [p for p in pts if p not in res.solutions]
        if missing:
            raise RuntimeError(f"profile solves failed at {missing}")
        ctx["profiles"] = res.solutions
    return ctx["profiles"]


def _profile_rows(sol, x_max=None):
    x, D = sol.cumulative_drag()
    _, Lc = sol.cumulative_lift()
    x, D, Lc = x[:-1], D[:-1], Lc[:-1]  # the nodes (the last entry is x = +inf, the totals)
    keep = np.ones_like(x, bool) if x_max is None else np.abs(x) <= x_max
    return [
        dict(
            lam=sol.params.lam,
            beta=sol.params.beta,
            x=float(a),
            h=float(b),
            p=float(c),
            cumulative_drag=float(d),
            cumulative_lift=float(e),
        )
        for a, b, c, d, e in zip(x[keep], sol.h[keep], sol.p[keep], D[keep], Lc[keep], strict=True)
    ]


FILM_FACTOR = 2.0  # a "film" is where h <= FILM_FACTOR * h*; a "gap" is the rest of |x| < 1


def film_intervals(x, h, h_star, factor=FILM_FACTOR):
    """Maximal node intervals (x_left, x_right) where h <= factor * h*."""
    thin = np.asarray(h) <= factor * h_star
    out, i = [], 0
    while i < thin.size:
        if thin[i]:
            j = i
            while j + 1 < thin.size and thin[j + 1]:
                j += 1
            out.append((float(x[i]), float(x[j])))
            i = j + 1
        else:
            i += 1
    return out


def profiles(ctx) -> FigureData:
    sols = _profile_solutions(ctx)
    rows = []
    findings = []
    for lam in PROFILE_LAMS:
        s = sols[Params(lam, 0.1, 1.0)]
        rows += _profile_rows(s, x_max=3.0)
        films = film_intervals(s.x, s.h, s.h_star)
        findings.append(
            f"lam={lam:g}: min h = {s.h.min():.3g} (beta = 1), h* = {s.h_star:.3g}, "
            f"c = {s.c:.3g}, max p = {s.p.max():.3g}; {len(films)} thin films "
            f"(h <= {FILM_FACTOR:g} h*)"
        )
    s5 = sols[Params(5.0, 0.1, 1.0)]
    findings.append(
        "the paper: small lam gives localized thin films separated by thicker gaps "
        "(seen above: the film count), large lam a film thicker than beta; at "
        f"lam = 5 min h / beta = {s5.h.min():.2f}, so lam = 5 is not yet in that "
        "regime"
    )
    return FigureData(
        "profiles",
        {"profiles": rows},
        {"alpha": 0.1, "beta": 1.0, "lams": list(PROFILE_LAMS), "tol": TOL},
        findings,
    )


def film_gap(ctx) -> FigureData:
    s = _profile_solutions(ctx)[Params(0.05, 0.1, 1.6)]
    rows = _profile_rows(s, x_max=1.2)
    films = film_intervals(s.x, s.h, s.h_star)
    widths = np.array([b - a for a, b in films])
    inner = np.abs(s.x) < 1.0
    gap = inner & (s.h > FILM_FACTOR * s.h_star)
    dry = dry_contact(0.1, 1.6)
    findings = [
        f"{len(films)} films (h <= {FILM_FACTOR:g} h*) of mean width {widths.mean():.3g} "
        f"(alpha = 0.1: period 0.2) with h = {s.h[~gap & inner].min():.3g}.."
        f"{FILM_FACTOR * s.h_star:.3g}, h* = {s.h_star:.3g} = {s.h_star / math.sqrt(0.05):.3g} "
        f"lam^(1/2); the gaps between reach h = {float(s.h[gap].max()):.3g}: thin films on "
        "the teeth and thick gaps between, as in the paper's schematic",
        f"the dry contact at beta = 1.6 has {dry.n_patches} patches of mean width "
        f"{dry.mean_patch_width:.3g} (total {dry.total_contact_width:.3g}): "
        f"{'as many as' if dry.n_patches == len(films) else 'not as many as'} the films, "
        "and wider",
    ]
    return FigureData(
        "film_gap",
        {"profile": rows},
        {
            "lam": 0.05,
            "alpha": 0.1,
            "beta": 1.6,
            "films": films,
            "film_definition": f"h <= {FILM_FACTOR:g} h*",
            "h_star": s.h_star,
            "tol": TOL,
        },
        findings,
    )


def dry_pressure(ctx) -> FigureData:
    s = _profile_solutions(ctx)[Params(0.05, 0.1, 4.0)]
    dry = dry_contact(0.1, 4.0)
    rows = _profile_rows(s, x_max=2.0)
    xs = np.linspace(-1.0, 1.0, 201)
    dry_rows = [dict(x=float(x), p=float(p)) for x, p in zip(dry.x, dry.p, strict=True)]
    smooth_rows = [dict(x=float(x), p=float(1 - x * x)) for x in xs]
    inside = np.abs(s.x) < 1.0
    dev_lub = float(np.sqrt(np.mean((s.p[inside] - (1 - s.x[inside] ** 2)) ** 2)))
    xd = np.asarray(dry.x)
    ind = np.abs(xd) < 1.0
    dev_dry = float(np.sqrt(np.mean((np.asarray(dry.p)[ind] - (1 - xd[ind] ** 2)) ** 2)))
    findings = [
        f"lubricated max p = {s.p.max():.3g} against the dry contact's {dry.p.max():.3g} "
        f"({dry.n_patches} patches) and the smooth dry 1; RMS distance from the smooth "
        f"dry 1 - x^2 over |x| < 1: lubricated {dev_lub:.3f}, dry {dev_dry:.3f}: the "
        "lubricated pressure stays near the smooth one, as the paper says (node and grid "
        "averages, not integrals)"
    ]
    return FigureData(
        "dry_pressure",
        {"lubricated": rows, "dry": dry_rows, "smooth_dry": smooth_rows},
        {
            "lam": 0.05,
            "alpha": 0.1,
            "beta": 4.0,
            "dry_c": dry.c,
            "dry_n_patches": dry.n_patches,
            "tol": TOL,
        },
        findings,
    )


def wall_drag_cumulative(sol):
    """Cumulative drag in the moving-wall form, int_{-inf}^x lam (4h - 3h*)/(6 h^2) ds
    (= lam/(6h) + h p'/2 with p' = lam (h - h*)/h^3): trapezoid on the nodes plus the left
    tail 2 lam/(3 |x_0|) (h ~ x^2 there). Equal to the cylinder form at x = +inf by the
    momentum balance over the film."""
    x, h, lam, hs = sol.x, sol.h, sol.params.lam, sol.h_star
    f = wall_drag(h, hs, sol.params)
    return 2 * lam / (3 * abs(x[0])) + np.concatenate(
        ([0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))
    )


def cumulative(ctx) -> FigureData:
    s = _profile_solutions(ctx)[Params(0.05, 0.1, 4.0)]
    _, D_all = s.cumulative_drag()
    _, L_all = s.cumulative_lift()
    x, D, Lc = s.x, D_all[:-1], L_all[:-1]  # at the nodes; [-1] of *_all: x = +inf
    W = wall_drag_cumulative(s)
    W_total = W[-1] + 2 * s.params.lam / (3 * abs(x[-1]))  # the right tail, h ~ x^2
    keep = np.abs(x) <= 2.0
    rows = _profile_rows(s, x_max=2.0)
    for r, w in zip(rows, W[keep], strict=True):
        r["cumulative_drag_wall"] = float(w)
    films = film_intervals(x, s.h, s.h_star)
    thin = np.zeros_like(x, bool)
    for a, b in films:
        thin |= (x >= a) & (x <= b)
    mid = thin[1:] & thin[:-1]
    share_wall = float(np.diff(W)[mid].sum() / np.diff(W).sum())
    share_lift = float(np.diff(Lc)[mid].sum() / np.diff(Lc).sum())
    width = sum(b - a for a, b in films)
    findings = [
        f"{len(films)} films (h <= {FILM_FACTOR:g} h*, total width {width:.3g}, "
        f"{100 * width / 2:.0f}% of the contact length 2) accumulate "
        f"{100 * share_wall:.0f}% of the drag (moving-wall form) and "
        f"{100 * share_lift:.0f}% of the lift: drag concentrated in the films, lift "
        "spread over the contact, as the paper describes",
        "the paper's cylinder-form D(x) (shear on the cylinder plus the pressure "
        "projection h_top' p) swings by several times its final value across each tooth "
        f"(range {D.min():.3g}..{D.max():.3g} against the total {D_all[-1]:.3g}): the pressure "
        "and slope terms cancel tooth by tooth; the moving-wall form (dashed) is "
        "monotone where h > 3h*/4 and carries the same total",
        f"totals with both far-field tails: cylinder form {D_all[-1]:.5g}, wall form "
        f"{W_total:.5g} (trapezoid on the nodes; solver drag {s.drag:.5g}, mu = 3/4 drag = "
        f"{s.mu:.4g}); lift {L_all[-1]:.5g} (= 4/3)",
    ]
    return FigureData(
        "cumulative",
        {"profile": rows},
        {
            "lam": 0.05,
            "alpha": 0.1,
            "beta": 4.0,
            "films": films,
            "drag_share_in_films": share_wall,
            "lift_share_in_films": share_lift,
            "tol": TOL,
        },
        findings,
    )
