"""The figures of ``softlube solve --plot FILE`` and ``softlube sweep --plot FILE``: a
solution's film, pressure and cumulative forces, and a sweep's mu against lam or beta, drawn
by :mod:`softlube.numerics.plotting` on a matplotlib Figure made without pyplot (no display
needed, nothing global touched) and saved by :func:`softlube.cli.output.save_figure`.
"""

from __future__ import annotations

from .output import save_figure

__all__ = ["new_figure", "write_solution_plot", "write_sweep_plot"]


def new_figure(rows: int, height: float):
    """A constrained-layout Figure with ``rows`` stacked Axes sharing x."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ValueError("--plot needs matplotlib: pip install 'softlube[plots]'") from None
    fig = Figure(figsize=(6.0, 0.6 + height * rows), layout="constrained")
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    return fig, list(axes)


def write_solution_plot(sol, target, *, scales=None):
    """h(x), p(x) and the cumulative drag and lift of ``sol`` (SI units at ``scales``)."""
    from ..numerics.plotting import PANELS, plot_solution

    fig, axes = new_figure(len(PANELS), 2.2)
    plot_solution(sol, axes, scales=scales)
    return save_figure(fig, target.path, fmt=target.format, dpi=target.dpi)


def write_sweep_plot(rows, target, *, x: str, y: str = "mu"):
    """``y`` against ``x`` of a sweep's rows, one line per value of the other parameters."""
    from ..numerics.plotting import plot_sweep

    fig, (ax,) = new_figure(1, 3.4)
    plot_sweep(rows, ax, x=x, y=y)
    return save_figure(fig, target.path, fmt=target.format, dpi=target.dpi)


def write_stribeck_plot(rows, target):
    """Friction coefficient against sliding speed (log-log) of ``solve --physical --speeds``
    rows (dicts with speed_m_per_s, friction_coefficient, status); failed speeds marked."""
    import numpy as np

    from ..numerics.plotting import label_log_axes

    fig, (ax,) = new_figure(1, 3.4)
    ok = [r for r in rows if r.get("friction_coefficient") is not None]
    ax.loglog(
        [r["speed_m_per_s"] for r in ok],
        [r["friction_coefficient"] for r in ok],
        "o-",
        ms=4,
        lw=1.2,
        label="friction coefficient F/L",
    )
    failed = [r["speed_m_per_s"] for r in rows if r.get("friction_coefficient") is None]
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
    ax.set_xlabel("sliding speed v [m/s]")
    ax.set_ylabel("friction coefficient F/L")
    ax.set_title("Stribeck curve (elastohydrodynamic branch: no asperity contact)", fontsize=9)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize=8)
    label_log_axes(ax)
    return save_figure(fig, target.path, fmt=target.format, dpi=target.dpi)
