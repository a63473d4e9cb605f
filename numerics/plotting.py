"""Plots of a solution and of a sweep (matplotlib, imported on first use; nothing is shown).

:func:`plot_solution` draws h(x), p(x) and the cumulative drag D(x) and lift L(x) of a
:class:`~softlube.numerics.solution.Solution` (``Solution.plot``), in the toolkit's
dimensionless variables (x in ell, h in ell^2/(2R), p in 3L/(4 ell), forces in 3L/4) or, given
the scales of a real contact, in SI units (x and h in m, p in Pa, forces per unit length in
N/m: friction F(x) = (3L/4)(ell/2R) D(x), lift (3L/4) L(x)). :func:`plot_sweep` draws mu
against lam (log-log) or beta of a sweep's rows (``SweepResult.plot``), one line per value
of the other parameters, the failed points marked on the x axis.

Axes are taken from the caller, or made with pyplot when none are given (so that they show
in a notebook); the library never calls ``plt.show()``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PANELS", "contact_window", "label_log_axes", "plot_solution", "plot_sweep"]

PANELS = ("film", "pressure", "forces")
COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf")


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("plots need matplotlib: pip install 'softlube[plots]'") from None
    return plt


def _axes(ax, n: int, height: float = 2.2):
    """``n`` Axes: the caller's (one Axes or a sequence of n) or a new pyplot figure's."""
    if ax is None:
        _, axes = _pyplot().subplots(
            n, 1, figsize=(6.0, 0.6 + height * n), sharex=True, layout="constrained", squeeze=False
        )
        return list(axes[:, 0])
    axes = list(np.atleast_1d(np.asarray(ax, dtype=object)).ravel())
    if len(axes) != n:
        raise ValueError(f"ax must hold {n} Axes (one per panel), got {len(axes)}")
    return axes


def label_log_axes(ax) -> None:
    """Enough labels on the log axes of ``ax``, written as plain numbers (0.05, 2, 300, not
    5x10^-2): a span of under three decades also labels the minor ticks at 2 and 5 (matplotlib
    labels only the powers of ten beyond one decade); outside 1e-4 ... 1e5 the labels keep
    matplotlib's a x 10^k form."""
    import math

    from matplotlib.ticker import (
        FuncFormatter,
        LogFormatterSciNotation,
        LogLocator,
        NullFormatter,
    )

    def plain(v, _pos=None):
        return f"{v:g}" if v > 0 else ""

    for axis, scale, lim in (
        (ax.xaxis, ax.get_xscale(), ax.get_xlim()),
        (ax.yaxis, ax.get_yscale(), ax.get_ylim()),
    ):
        if scale != "log" or min(lim) <= 0:
            continue
        lo, hi = sorted(lim)
        readable = 1e-4 <= lo and hi <= 1e5
        if readable:
            axis.set_major_formatter(FuncFormatter(plain))
        decades = math.log10(hi / lo)
        if decades < 3:
            subs = (2.0, 3.0, 5.0) if decades < 1.2 else (2.0, 5.0)
            axis.set_minor_locator(LogLocator(base=10.0, subs=subs))
            sci = LogFormatterSciNotation(labelOnlyBase=False)
            axis.set_minor_formatter(FuncFormatter(plain) if readable else sci)
        else:
            axis.set_minor_formatter(NullFormatter())


def contact_window(x, p, fraction: float = 0.05, widen: float = 0.25) -> tuple[float, float]:
    """The x range where |p| exceeds ``fraction`` of its peak, widened by ``widen`` of its
    width on each side and kept inside the nodes."""
    x, p = np.asarray(x, float), np.asarray(p, float)
    big = np.flatnonzero(np.abs(p) >= fraction * np.abs(p).max())
    lo, hi = x[big[0]], x[big[-1]]
    pad = widen * (hi - lo)
    return max(lo - pad, x[0]), min(hi + pad, x[-1])


def _units(sol, scales):
    """Arrays to draw and their labels: dimensionless, or SI at ``scales``."""
    _, D = sol.cumulative_drag()
    _, L = sol.cumulative_lift()
    D = None if D is None else D[:-1]  # the nodes (the +inf entry is the total)
    L = None if L is None else L[:-1]
    if scales is None:
        return {
            "x": np.asarray(sol.x),
            "h": np.asarray(sol.h),
            "h_star": sol.h_star,
            "p": np.asarray(sol.p),
            "D": D,
            "L": L,
            "labels": {
                "x": r"$\bar x = x/\ell$",
                "h": r"film thickness $\bar h$",
                "p": r"pressure $\bar p$",
                "D": r"cumulative drag $\mathcal{D}(\bar x)$",
                "L": r"cumulative lift $\mathcal{L}(\bar x)$",
            },
            "unit": {},
        }
    force = 0.75 * scales.load
    return {
        "x": np.asarray(sol.x) * scales.half_length,
        "h": np.asarray(sol.h) * scales.depth,
        "h_star": sol.h_star * scales.depth,
        "p": np.asarray(sol.p) * scales.pressure,
        "D": None if D is None else D * force * scales.half_length / (2.0 * scales.radius),
        "L": None if L is None else L * force,
        "labels": {
            "x": "x",
            "h": "film thickness h",
            "p": "pressure p",
            "D": "friction force up to x",
            "L": "load carried up to x",
        },
        "unit": {"x": "m", "h": "m", "p": "Pa", "D": "N/m", "L": "N/m"},
    }


def _eng(axis, unit):
    if unit:
        from matplotlib.ticker import EngFormatter

        axis.set_major_formatter(EngFormatter(unit=unit))


def _title(sol) -> str:
    q = sol.params
    model = {"full": "full Sommerfeld", "cavitation": "cavitation"}.get(sol.model, sol.model)
    return (
        rf"$\lambda = {q.lam:.4g}$, $\alpha = {q.alpha:.4g}$, $\beta = {q.beta:.4g}$"
        + (rf", phase ${q.phase:.3g}$" if q.phase else "")
        + f" ({model})"
    )


def _film(ax, u, sol, window):
    ax.plot(u["x"], u["h"], color=COLORS[0], lw=1.2, label=u["labels"]["h"].split(" ", 2)[-1])
    ax.axhline(u["h_star"], color="0.35", ls=":", lw=0.9, label=r"$h^*$ (where $p' = 0$)")
    inside = (u["x"] >= window[0]) & (u["x"] <= window[1])
    ax.set_ylim(0.0, 1.15 * float(u["h"][inside].max()))
    ax.set_ylabel(u["labels"]["h"])
    _eng(ax.yaxis, u["unit"].get("h"))
    ax.legend(fontsize=8, loc="upper center", ncol=2, framealpha=0.9)


def _pressure(ax, u, sol, window):
    ax.plot(u["x"], u["p"], color=COLORS[1], lw=1.2)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_ylabel(u["labels"]["p"])
    _eng(ax.yaxis, u["unit"].get("p"))


def _forces(ax, u, sol, window):
    if u["D"] is None:
        ax.text(
            0.5,
            0.5,
            f"model {sol.model!r} gives no profile of the forces",
            transform=ax.transAxes,
            ha="center",
            va="center",
        )
        return
    ax.plot(u["x"], u["D"], color=COLORS[0], lw=1.2, label=u["labels"]["D"])
    ax.set_ylabel(u["labels"]["D"].replace("cumulative ", "cumulative\n"), color=COLORS[0])
    _eng(ax.yaxis, u["unit"].get("D"))
    twin = ax.twinx()
    twin.plot(u["x"], u["L"], color=COLORS[4], lw=1.2, ls="--", label=u["labels"]["L"])
    twin.set_ylabel(u["labels"]["L"].replace("cumulative ", "cumulative\n"), color=COLORS[4])
    _eng(twin.yaxis, u["unit"].get("L"))
    lines = ax.get_lines() + twin.get_lines()
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=8, loc="upper left")


_DRAW = {"film": _film, "pressure": _pressure, "forces": _forces}


def plot_solution(sol, ax=None, *, what=PANELS, scales=None, xlim=None):
    """Draw ``sol``'s panels ``what`` (see :meth:`Solution.plot`); returns the Axes."""
    what = (what,) if isinstance(what, str) else tuple(what)
    bad = [w for w in what if w not in _DRAW]
    if bad or not what:
        raise ValueError(f"what must list panels among {', '.join(PANELS)}, got {what!r}")
    from matplotlib.ticker import MaxNLocator

    axes = _axes(ax, len(what))
    u = _units(sol, scales)
    window = contact_window(u["x"], u["p"]) if xlim is None else tuple(xlim)
    for name, a in zip(what, axes, strict=True):
        _DRAW[name](a, u, sol, window)
        a.set_xlim(*window)
        a.xaxis.set_major_locator(MaxNLocator(7 if scales is None else 5))
        a.grid(True, lw=0.3, alpha=0.5)
    axes[-1].set_xlabel(u["labels"]["x"])
    _eng(axes[-1].xaxis, u["unit"].get("x"))
    axes[0].set_title(_title(sol), fontsize=9)
    return axes[0] if len(axes) == 1 else np.array(axes, dtype=object)


_SYMBOL = {"lam": r"\lambda", "alpha": r"\alpha", "beta": r"\beta", "phase": r"\phi"}
_AXIS_LABEL = {
    "lam": r"speed $\lambda$",
    "beta": r"amplitude $\beta$",
    "alpha": r"half-wavelength $\alpha$",
    "phase": r"phase $\phi$",
    "mu": r"friction $\mu\,2R/\ell$",
    "c": r"penetration depth $\bar c$",
    "h_star": r"flux film height $\bar h^*$",
    "h_min": r"minimum film $\bar h_{\min}$",
}


def _line_key(row, x):
    return tuple((k, row[k]) for k in ("lam", "alpha", "beta", "phase") if k != x)


def _label(key, varying) -> str:
    parts = [rf"${_SYMBOL[k]} = {v:.4g}$" for k, v in key if k in varying]
    return ", ".join(parts) or None


def plot_sweep(rows, ax=None, *, x="lam", y="mu"):
    """``y`` against ``x`` for a sweep's rows (dicts with lam, alpha, beta, phase, status
    and the result scalars); one line per value of the other parameters; failed points as
    red crosses on the x axis. lam is drawn on a log axis, y on a log axis when it is
    positive and spans more than a decade. Returns the Axes."""
    if x not in _SYMBOL:
        raise ValueError(f"x must be one of {', '.join(_SYMBOL)}, got {x!r}")
    (ax,) = _axes(ax, 1, height=3.4)
    rows = list(rows)
    lines: dict[tuple, list] = {}
    for r in rows:
        lines.setdefault(_line_key(r, x), []).append(r)
    varying = {k for k in _SYMBOL if k != x and len({r[k] for r in rows}) > 1}
    ys = []
    for i, (key, line) in enumerate(lines.items()):
        ok = sorted(
            (r for r in line if r.get("status") == "ok" and r.get(y) is not None),
            key=lambda r: r[x],
        )
        if ok:
            xv = [r[x] for r in ok]
            yv = [r[y] for r in ok]
            ys += yv
            ax.plot(
                xv,
                yv,
                "o-",
                ms=3.5,
                lw=1.1,
                color=COLORS[i % len(COLORS)],
                label=_label(key, varying),
            )
    failed = [r[x] for r in rows if r.get("status") != "ok"]
    if failed:
        ax.plot(
            failed,
            np.zeros(len(failed)),
            "x",
            color="red",
            ms=7,
            mew=1.5,
            clip_on=False,
            transform=ax.get_xaxis_transform(),
            label=f"failed ({len(failed)})",
        )
    if x == "lam":
        ax.set_xscale("log")
    ys = np.asarray(ys, float)
    if ys.size and ys.min() > 0 and ys.max() > 10 * ys.min():
        ax.set_yscale("log")
    ax.set_xlabel(_AXIS_LABEL.get(x, x))
    ax.set_ylabel(_AXIS_LABEL.get(y, y))
    fixed = [
        rf"${_SYMBOL[k]} = {rows[0][k]:.4g}$"
        for k in _SYMBOL
        if k != x and k not in varying and not (k == "phase" and rows[0][k] == 0.0)
    ]
    if fixed and rows:
        ax.set_title(", ".join(fixed), fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    label_log_axes(ax)
    return ax
