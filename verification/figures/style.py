"""Shared pieces of the paper's figures: colours, markers, axes made without pyplot, row
selection and plain-number log ticks (matplotlib imported lazily; no pyplot state)."""

from __future__ import annotations

import numpy as np

__all__ = [
    "COLORS",
    "LINESTYLES",
    "MARKERS",
    "ax_or_new",
    "label_log",
    "new_axes",
    "require_matplotlib",
    "xy",
]

COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf")


def require_matplotlib():
    """Import matplotlib (Agg-safe, no pyplot) or raise ImportError saying how to install it."""
    try:
        import matplotlib
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError(
            "softlube figures need matplotlib: pip install 'softlube[plots]'"
        ) from None
    return matplotlib, Figure


def new_axes(figsize=(5.0, 3.8)):
    _, Figure = require_matplotlib()
    fig = Figure(figsize=figsize, layout="constrained")
    return fig.add_subplot()


def ax_or_new(ax):
    return new_axes() if ax is None else ax


def label_log(ax):
    """Plain-number labels on the log axes, minor ticks labelled on short spans."""
    from ...numerics.plotting import label_log_axes

    label_log_axes(ax)


def xy(rows, xkey, ykey, **where):
    sel = sorted(
        (
            r
            for r in rows
            if all(r.get(k) == v for k, v in where.items())
            and r.get("status", "ok") == "ok"
            and r.get(ykey) is not None
        ),
        key=lambda r: r[xkey],
    )
    return np.array([r[xkey] for r in sel], float), np.array([r[ykey] for r in sel], float)


MARKERS = ("o", "s", "^", "D", "v", "P", "X")
LINESTYLES = ("-", "--", "-.", ":", "-", "--", "-.")
