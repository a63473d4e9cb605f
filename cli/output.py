"""How the ``softlube`` command line prints: aligned tables with the meaning and unit of every
row, one-line strict JSON, and the figure options (``--format``, ``--dpi``) with the writer
they share. The profile files are :mod:`softlube.cli.profile`.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import NamedTuple

from .names import FIGURE_FORMATS

__all__ = [
    "MEANINGS",
    "FigureTarget",
    "add_figure_arguments",
    "check_dpi",
    "figure_target",
    "format_table",
    "json_line",
    "plot_target",
    "save_figure",
]

#: row name -> what it is and its unit (the toolkit's dimensionless variables)
MEANINGS = {
    "lam": "speed, 32 eta v R^2/(L ell^2)",
    "alpha": "pattern half-wavelength, a/ell",
    "beta": "pattern amplitude, 2Rb/ell^2",
    "phase": "pattern phase [rad]: (beta/2) cos(pi x/alpha + phase)",
    "model": "equations solved",
    "method": "numerical method",
    "c": "penetration depth, in ell^2/(2R)",
    "h_star": "film height where p' = 0, in ell^2/(2R)",
    "mu": "friction coefficient, rescaled: mu 2R/ell (F/L itself is ell/2R times this)",
    "load": "int p dx, in 3L/4 (the fixed load is 4/3)",
    "drag": "drag, 4/3 mu 2R/ell (wall form, under the error estimate)",
    "drag_shear": "shear part of the drag on the cylinder (not under the error estimate)",
    "drag_pressure": "pressure part of the drag on the cylinder (not under the error estimate)",
    "error_estimate": "estimated largest relative error of c, h*, mu",
    "nodes": "mesh nodes of the returned solution",
    "iterations": "Newton iterations, the whole solve",
    "wall_s": "wall time of the solve [s]",
    "n_patches": "number of contact patches",
    "mean_patch_width": "mean patch width, in ell",
    "total_contact_width": "total contact width, in ell",
}


def _cell(v) -> str:
    if isinstance(v, float):
        return "n/a" if math.isnan(v) else f"{v:.10g}"
    return str(v)


def format_table(rows, meanings=None) -> str:
    """``key  value  meaning`` lines, columns padded to one width, floats to 10 significant
    digits (NaN as "n/a"). ``rows``: (key, value) pairs; the meaning of each key is taken
    from ``meanings`` (default :data:`MEANINGS`), empty when it has none."""
    meanings = MEANINGS if meanings is None else meanings
    cells = [(k, _cell(v), meanings.get(k, "")) for k, v in rows]
    wk = max(len(k) for k, _, _ in cells)
    wv = max(len(v) for _, v, _ in cells)
    return "\n".join(f"{k:<{wk}}  {v:<{wv}}  {m}".rstrip() for k, v, m in cells)


def _finite_or_none(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite_or_none(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite_or_none(x) for x in v]
    return v


def json_line(obj) -> str:
    """One line of strict JSON: non-finite floats (a nan residual, an infinite zone end)
    become null, since strict JSON has no NaN or Infinity."""
    return json.dumps(_finite_or_none(obj), allow_nan=False)


# ------------------------------------------------------------------------------- figures


DEFAULT_DPI = 150


def add_figure_arguments(ap, *, per_file: bool = False, dpi: float = DEFAULT_DPI) -> None:
    """``--format`` and ``--dpi`` of a command that writes figures. ``per_file``: the command
    writes one FILE (``--plot FILE``) whose extension names the format; both flags then
    default to None (given without --plot they would be ignored: the command refuses them)."""
    ap.add_argument(
        "--format",
        choices=FIGURE_FORMATS,
        default=None if per_file else "png",
        help="figure format: png (raster), pdf or svg (vector)"
        + ("; default: the --plot FILE's extension" if per_file else ""),
    )
    ap.add_argument(
        "--dpi",
        type=float,
        default=None if per_file else dpi,
        metavar="N",
        help="resolution of raster figures in dots per inch, 20 <= N <= 1200"
        + (f"; default {DEFAULT_DPI}" if per_file else ""),
    )


def plot_target(a, flag: str = "--plot") -> FigureTarget | None:
    """The checked target of ``a.plot`` with ``a.format`` and ``a.dpi`` (None without
    --plot); ValueError when --format or --dpi is given without --plot."""
    if a.plot is None:
        for name in ("format", "dpi"):
            if getattr(a, name) is not None:
                raise ValueError(f"--{name} is for {flag} FILE, which is not given")
        return None
    return figure_target(a.plot, a.format, DEFAULT_DPI if a.dpi is None else a.dpi, flag)


def check_dpi(dpi) -> float:
    """``--dpi`` as a float in [20, 1200]; ValueError naming it otherwise."""
    if not (isinstance(dpi, (int, float)) and 20 <= dpi <= 1200):
        raise ValueError(f"--dpi must be a number in [20, 1200], got {dpi!r}")
    return float(dpi)


class FigureTarget(NamedTuple):
    """Where and how a one-file figure is written."""

    path: Path
    format: str
    dpi: float


def figure_target(path, fmt: str | None, dpi, flag: str = "--plot") -> FigureTarget:
    """The checked (path, format, dpi) of a one-file figure output: the format is ``fmt`` or
    the extension's; ValueError naming ``flag`` when the extension names no format or
    contradicts ``fmt``, or naming --dpi when it is out of range."""
    p = Path(path)
    ext = p.suffix.lower().lstrip(".")
    if ext not in FIGURE_FORMATS:
        raise ValueError(
            f"{flag} must end in {', '.join('.' + f for f in FIGURE_FORMATS)}, got {str(path)!r}"
        )
    if fmt is not None and fmt != ext:
        raise ValueError(f"--format {fmt} contradicts {flag} {str(path)!r} (a .{ext} file)")
    return FigureTarget(p, ext, check_dpi(dpi))


def save_figure(fig, path, *, fmt: str, dpi: float) -> Path:
    """Save a matplotlib Figure to ``path`` in ``fmt`` at ``dpi`` (atomically: temp + rename);
    ValueError naming the path when it cannot be written."""
    from ..numerics.files import open_atomic

    path = Path(path)
    dpi = check_dpi(dpi)
    try:
        with open_atomic(path, "wb") as fh:
            fig.savefig(fh, format=fmt, dpi=dpi)
    except OSError as exc:
        raise ValueError(f"cannot write {str(path)!r}: {exc.strerror or exc}") from None
    return path
