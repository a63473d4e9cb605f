"""The paper's figures: PNG + the data they are drawn from + an index of what agrees.

    from .paper import FIGURES, run_figures
    run_figures("figures")                 # every figure
    run_figures("figures", only=["mu_beta"])

For each figure NAME the output directory gets NAME.png (or .pdf, .svg), NAME.json (parameters, laws and
their prefactors, findings, wall time) and one CSV per table (NAME.csv, or NAME-TABLE.csv),
and INDEX.md lists every figure in the directory: what it shows and where it agrees with or
differs from the paper (the findings, computed in the run). Sweeps are kept in
``DIR/_sweeps`` (a :func:`softlube.sweep` store), so a rerun only redraws.

Variables are the toolkit's dimensionless ones (x in ell, h in ell^2/(2R), p in 3L/(4 ell),
mu = mu 2R/ell). matplotlib is needed (the ``plots`` extra); no pyplot state is touched.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import NamedTuple

from ...numerics.files import open_atomic
from . import data as fd
from . import large_lambda as fl
from . import plots as fp
from . import profiles as fpr

__all__ = ["FIGURES", "IMAGE_FORMATS", "FigureSpec", "run_figures", "write_index"]

IMAGE_FORMATS = ("png", "pdf", "svg")


class FigureSpec(NamedTuple):
    name: str
    title: str
    shows: str
    compute: Callable
    draw: Callable  # (FigureData) -> matplotlib Figure


def _panels(n, width=5.0, height=3.8):
    _, Figure = fp.require_matplotlib()
    fig = Figure(figsize=(width * n, height), layout="constrained")
    return fig, [fig.add_subplot(1, n, i + 1) for i in range(n)]


def _label(ax, text):
    ax.text(
        -0.02,
        1.02,
        text,
        transform=ax.transAxes,
        ha="right",
        va="bottom",
        fontsize=11,
        fontweight="bold",
    )


def _draw_pair(left, right):
    def draw(data):
        fig, (a, b) = _panels(2)
        left(data, a)
        right(data, b)
        _label(a, "(a)")
        _label(b, "(b)")
        return fig

    return draw


def _draw_cumulative(data):
    """(a) drag and (b) lift, each with its h(x) in a strip below (no curve under a legend)."""
    _, Figure = fp.require_matplotlib()
    fig = Figure(figsize=(10.0, 4.6), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=(3, 1))
    for col, which, tag in ((0, "drag", "(a)"), (1, "lift", "(b)")):
        top = fig.add_subplot(grid[0, col])
        strip = fig.add_subplot(grid[1, col], sharex=top)
        fp.plot_cumulative(data, which, top, h_ax=strip)
        _label(top, tag)
    return fig


def _draw_single(fn, size=(5.5, 4.0)):
    def draw(data):
        fig, (a,) = _panels(1, *size)
        fn(data, a)
        return fig

    return draw


FIGURES: dict[str, FigureSpec] = {
    s.name: s
    for s in (
        FigureSpec(
            "profiles",
            "Film thickness and pressure profiles",
            "h(x) (a) and p(x) (b) at lam = 5, 0.5, 0.05 (alpha = 0.1, beta = 1)",
            fpr.profiles,
            _draw_pair(
                lambda d, ax: fp.plot_profiles(d, "h", ax),
                lambda d, ax: fp.plot_profiles(d, "p", ax),
            ),
        ),
        FigureSpec(
            "mu_lambda",
            "Friction against speed",
            "mu(lam) for alpha = 0.05, 0.1, 0.2, 0.4 at beta = 0.2 (a) and for beta = 0, "
            "0.2, 0.5, 0.8, 2, 5 at alpha = 0.1 (b), with the smooth small-lam law "
            "k' lam^(1/2) and large-lam law K lam^(5/7)",
            fd.mu_lambda,
            _draw_pair(
                lambda d, ax: fp.plot_mu_lambda(d, "alpha", ax),
                lambda d, ax: fp.plot_mu_lambda(d, "beta", ax),
            ),
        ),
        FigureSpec(
            "mu_beta",
            "Friction against amplitude",
            "mu(beta) at lam = 0.05, 0.2, 0.5, 2 (alpha = 0.1), the critical beta (maximum) "
            "marked (a); the paper's inset as panel (b): mu - mu0 at small beta, its even "
            "part against the beta^2 law",
            fd.mu_beta,
            _draw_pair(fp.plot_mu_beta, fp.plot_mu_beta_small),
        ),
        FigureSpec(
            "film_gap",
            "Films and gaps",
            "zoom of h(x) at lam = 0.05, beta = 1.6 (alpha = 0.1), the films (h <= 2 h*) "
            "shaded, the gaps between",
            fpr.film_gap,
            _draw_single(fp.plot_film_gap),
        ),
        FigureSpec(
            "dry_pressure",
            "Lubricated and dry pressure",
            "p(x) at lam = 0.05, beta = 4 (alpha = 0.1) with its dry contact and the smooth "
            "dry contact 1 - x^2",
            fpr.dry_pressure,
            _draw_single(fp.plot_dry_pressure),
        ),
        FigureSpec(
            "cumulative",
            "Cumulative drag and lift",
            "cumulative drag (a: the paper's cylinder form and the moving-wall form) and "
            "lift (b) at lam = 0.05, beta = 4 (alpha = 0.1), with h(x) in a strip below each",
            fpr.cumulative,
            _draw_cumulative,
        ),
        FigureSpec(
            "large_lambda",
            "Large speed: semi-analytic law",
            "mu against lam at alpha = 0.6, beta = 0, 4, 10, numerics and the semi-analytic "
            "law (a); mu - mu0 against beta at lam = 1000 with the law for each candidate "
            "eps^2 coefficient (b)",
            fl.large_lambda,
            _draw_pair(fp.plot_large_lambda_mu, fp.plot_large_lambda_dmu),
        ),
        FigureSpec(
            "dry_width",
            "Dry contact width",
            "n l_f (total width of the dry-contact patches) against beta at alpha = 0.1, "
            "with the scaling law sqrt(8/3) beta^(-1/4)",
            fd.dry_width,
            _draw_single(fp.plot_dry_width),
        ),
    )
}


def _write_csv(path: Path, rows):
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open_atomic(path, newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def _write_json(path: Path, obj):
    with open_atomic(path) as fh:
        fh.write(json.dumps(obj, indent=1, default=float))


def _save(spec: FigureSpec, data, out: Path, wall_s: float, fmt="png", dpi=150) -> list[Path]:
    files = []
    for table, rows in data.tables.items():
        name = f"{spec.name}.csv" if len(data.tables) == 1 else f"{spec.name}-{table}.csv"
        _write_csv(out / name, rows)
        files.append(out / name)
    fig = spec.draw(data)
    image = out / f"{spec.name}.{fmt}"
    fig.savefig(image, format=fmt, dpi=dpi)
    files.append(image)
    meta = {
        "name": spec.name,
        "title": spec.title,
        "shows": spec.shows,
        "meta": data.meta,
        "findings": data.findings,
        "wall_s": wall_s,
        "files": [f.name for f in files],
    }
    _write_json(out / f"{spec.name}.json", meta)
    return [*files, out / f"{spec.name}.json"]


_META_KEYS = {
    "name": str,
    "title": str,
    "shows": str,
    "findings": list,
    "wall_s": float,
    "files": list,
}


def _figure_meta(path: Path, name: str) -> dict | None:
    """The NAME.json that :func:`_save` wrote for figure ``name``, or None (absent, or any
    other file: unreadable, not JSON, another shape, another figure's name)."""
    try:
        m = json.loads(path.read_text()) if path.is_file() else None
    except (OSError, ValueError, RecursionError):
        return None
    ok = (
        isinstance(m, dict)
        and m.get("name") == name
        and all(
            isinstance(m.get(k), (int, float) if t is float else t) for k, t in _META_KEYS.items()
        )
    )
    return m if ok else None


def write_index(out) -> Path:
    """INDEX.md from every NAME.json of a registered figure in ``out``."""
    out = Path(out)
    lines = [
        "# softlube figures",
        "",
        "Each figure of the paper, redrawn by `softlube figures` from the data beside it "
        "(CSV; parameters, laws and findings in the JSON). Variables are dimensionless: "
        "x in ell, h in ell^2/(2R), p in 3L/(4 ell), mu = mu 2R/ell. The findings are "
        "computed in the run.",
        "",
    ]
    total = 0.0
    for name in FIGURES:
        m = _figure_meta(out / f"{name}.json", name)
        if m is None:  # not drawn yet, or a file softlube did not write (foreign NAME.json)
            continue
        total += m["wall_s"]
        image = next((x for x in m["files"] if x.rsplit(".", 1)[-1] in IMAGE_FORMATS), "")
        lines += [
            f"## {m['title']} (`{image}`)",
            "",
            f"Shows: {m['shows']}.",
            "",
            "Against the paper:",
            "",
        ]
        lines += [f"- {x}" for x in m["findings"]]
        lines += [
            "",
            f"Data: {', '.join(f'`{x}`' for x in m['files'] if x != image)}; "
            f"computed in {m['wall_s']:.1f} s.",
            "",
        ]
    lines += [f"Total compute time of the figures listed: {total:.1f} s."]
    path = out / "INDEX.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def run_figures(
    out="figures", only=None, workers=None, progress=None, log=None, fmt="png", dpi=150, done=None
) -> dict:
    """Compute and draw the figures ``only`` (names; all by default) into ``out``, as
    ``fmt`` (png, pdf or svg) at ``dpi``; ``done(name)`` is called after each figure.

    Returns {name: wall seconds}. Raises ValueError for an unknown name or format and
    ImportError (with the install hint) when matplotlib is missing."""
    if fmt not in IMAGE_FORMATS:
        raise ValueError(f"fmt must be one of {', '.join(IMAGE_FORMATS)}, got {fmt!r}")
    fp.require_matplotlib()
    names = list(FIGURES) if not only else list(only)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ValueError(f"unknown figure {unknown[0]!r}; choose from {', '.join(FIGURES)}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ctx = {"store": out / "_sweeps", "workers": workers, "progress": progress}
    times = {}
    for name in names:
        spec = FIGURES[name]
        t0 = time.perf_counter()
        data = spec.compute(ctx)
        wall = time.perf_counter() - t0
        _save(spec, data, out, wall, fmt, dpi)
        times[name] = time.perf_counter() - t0
        if log is not None:
            log(f"{name}: {times[name]:.1f} s")
        if done is not None:
            done(name)
    write_index(out)
    return times
