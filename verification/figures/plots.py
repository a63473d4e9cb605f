"""Plot functions for the paper's figures (matplotlib, imported lazily; no pyplot state).

Each function takes the :class:`~softlube.verification.figures.data.FigureData` of its figure and ``ax=None``
(a new Figure with one Axes is made when None) and returns the Axes; nothing is shown.
Units: the toolkit's dimensionless variables (x in ell, h in ell^2/(2R), p in 3L/(4 ell),
mu = mu 2R/ell).
"""

from __future__ import annotations

import itertools

import numpy as np

from .plots_friction import (
    plot_large_lambda_dmu,
    plot_large_lambda_mu,
    plot_mu_beta,
    plot_mu_beta_small,
    plot_mu_lambda,
)
from .style import COLORS, ax_or_new, label_log, new_axes, require_matplotlib, xy

__all__ = [
    "new_axes",
    "plot_cumulative",
    "plot_dry_pressure",
    "plot_dry_width",
    "plot_film_gap",
    "plot_large_lambda_dmu",
    "plot_large_lambda_mu",
    "plot_mu_beta",
    "plot_mu_beta_small",
    "plot_mu_lambda",
    "plot_profiles",
    "require_matplotlib",
]


def plot_profiles(data, quantity="h", ax=None):
    """h(x) (quantity="h") or p(x) ("p") at each lam of the profile figure."""
    ax = ax_or_new(ax)
    rows = data.tables["profiles"]
    for i, lam in enumerate(data.meta["lams"]):
        x, y = xy(rows, "x", quantity, lam=lam)
        ax.plot(x, y, color=COLORS[i], lw=1.0, label=rf"$\lambda = {lam:g}$")
    ax.set_xlim(-2.0, 2.0)
    ax.set_xlabel(r"$\bar x$")
    if quantity == "h":  # every curve whole inside the window (lam = 5 reaches h = 5.5)
        top = max(float(ln.get_ydata()[np.abs(ln.get_xdata()) <= 2.0].max()) for ln in ax.lines)
        ax.set_ylim(0.0, 1.08 * top)
        ax.set_ylabel(r"film thickness $\bar h$")
    else:
        ax.set_ylabel(r"pressure $\bar p$")
    ax.set_title(rf"$\alpha = {data.meta['alpha']:g}$, $\beta = {data.meta['beta']:g}$", fontsize=9)
    # h: above the contact's middle, where the films are thin; p: upper right, past the exit
    ax.legend(fontsize=8, loc="upper center" if quantity == "h" else "upper right")
    return ax


def _shade_patches(ax, patches, label):
    for i, (a, b) in enumerate(patches):
        ax.axvspan(a, b, color="0.85", lw=0, label=label if i == 0 else None)


def plot_film_gap(data, ax=None):
    """Zoom of h(x) at lam = 0.05, beta = 1.6, the films (h <= 2 h*) shaded."""
    ax = ax_or_new(ax)
    x, h = xy(data.tables["profile"], "x", "h")
    _shade_patches(ax, data.meta["films"], r"film ($\bar h \leq 2\bar h^*$)")
    ax.plot(x, h, color=COLORS[0], lw=1.0, label=r"$\bar h$")
    ax.axhline(data.meta["h_star"], color="0.3", ls=":", lw=0.8, label=r"$\bar h^*$")
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(0.0, 1.25 * float(h[np.abs(x) <= 0.6].max()))
    ax.set_xlabel(r"$\bar x$")
    ax.set_ylabel(r"film thickness $\bar h$")
    films = sorted(data.meta["films"])
    gaps = [
        (b1, a2) for (_, b1), (a2, _) in itertools.pairwise(films) if -0.6 < 0.5 * (b1 + a2) < 0.6
    ]
    for b1, a2 in gaps[:1] + gaps[-1:]:  # label two gaps, under their arches
        ax.text(0.5 * (b1 + a2), 0.2 * float(h.max()), "gap", ha="center", fontsize=8, color="0.3")
    ax.set_title(
        rf"films and gaps: $\lambda = {data.meta['lam']:g}$, "
        rf"$\alpha = {data.meta['alpha']:g}$, $\beta = {data.meta['beta']:g}$",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="upper center", ncol=3)
    return ax


def plot_dry_pressure(data, ax=None):
    """p(x) at lam = 0.05, beta = 4 with its dry contact and the smooth dry contact."""
    ax = ax_or_new(ax)
    x, p = xy(data.tables["lubricated"], "x", "p")
    xd, pd = xy(data.tables["dry"], "x", "p")
    xs, ps = xy(data.tables["smooth_dry"], "x", "p")
    ax.plot(xd, pd, color="0.6", lw=0.8, label=rf"dry, $\beta = {data.meta['beta']:g}$")
    ax.plot(xs, ps, color="k", ls="--", lw=1.0, label=r"dry, smooth: $1 - \bar x^2$")
    ax.plot(x, p, color=COLORS[1], lw=1.2, label=rf"lubricated, $\lambda = {data.meta['lam']:g}$")
    ax.set_xlim(-1.6, 1.6)
    ax.set_xlabel(r"$\bar x$")
    ax.set_ylabel(r"pressure $\bar p$")
    ax.set_title(rf"$\alpha = {data.meta['alpha']:g}$, $\beta = {data.meta['beta']:g}$", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    return ax


def plot_cumulative(data, which="drag", ax=None, h_ax=None):
    """Cumulative drag (which="drag": the paper's cylinder form and the moving-wall form) or
    lift ("lift") on ``ax``, and h(x) on ``h_ax`` (a strip below sharing x; none: no h)."""
    ax = ax_or_new(ax)
    rows = data.tables["profile"]
    x, y = xy(rows, "x", f"cumulative_{which}")
    if which == "drag":
        _, w = xy(rows, "x", "cumulative_drag_wall")
        ax.plot(x, y, color=COLORS[0], lw=1.2, label=r"$\mathcal{D}(\bar x)$, cylinder (paper)")
        ax.plot(x, w, color="k", ls="--", lw=1.2, label="moving wall (same total)")
        ax.set_ylabel(r"cumulative drag $\mathcal{D}$")
    else:
        ax.plot(x, y, color=COLORS[0], lw=1.2, label=r"$\mathcal{L}(\bar x)$")
        ax.set_ylabel(r"cumulative lift $\mathcal{L}$")
    ax.set_xlim(-1.5, 1.5)
    ax.set_title(
        rf"$\lambda = {data.meta['lam']:g}$, $\alpha = {data.meta['alpha']:g}$, "
        rf"$\beta = {data.meta['beta']:g}$",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="upper left", framealpha=0.9)
    ax.grid(True, lw=0.3, alpha=0.5)
    if h_ax is None:
        ax.set_xlabel(r"$\bar x$")
        return ax
    _, h = xy(rows, "x", "h")
    h_ax.plot(x, h, color=COLORS[1], lw=0.8)
    h_ax.set_ylim(0.0, 1.05 * float(h[np.abs(x) <= 1.5].max()))
    h_ax.set_ylabel(r"film $\bar h$", color=COLORS[1])
    h_ax.set_xlabel(r"$\bar x$")
    ax.tick_params(labelbottom=False)
    return ax


def plot_dry_width(data, ax=None):
    """Total dry contact width n l_f against beta at alpha = 0.1, with the scaling law."""
    ax = ax_or_new(ax)
    rows = data.tables["dry"]
    b, w = xy(rows, "beta", "n_l_f")
    _, law = xy(rows, "beta", "law")
    ax.plot(b, w, "-", color=COLORS[0], lw=1.2, label=r"dry contact (exact)")
    ax.plot(
        b,
        law,
        "k--",
        lw=1.0,
        label=rf"${data.meta['prefactor']:.3f}\,\beta^{{-1/4}}$ ($\sqrt{{8/3}}$)",
    )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"amplitude $\beta$")
    ax.set_ylabel(r"total contact width $n\,\bar\ell_f$")
    ax.set_title(rf"$\alpha = {data.meta['alpha']:g}$", fontsize=9)
    ax.legend(fontsize=8)
    label_log(ax)
    return ax
