"""Plot functions for the paper's figures (matplotlib, imported lazily; no pyplot state).

Each function takes the :class:`~softlube.verification.figures.data.FigureData` of its figure and ``ax=None``
(a new Figure with one Axes is made when None) and returns the Axes; nothing is shown.
Units: the toolkit's dimensionless variables (x in ell, h in ell^2/(2R), p in 3L/(4 ell),
mu = mu 2R/ell).
"""

from __future__ import annotations

import itertools

import numpy as np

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


def _ax(ax):
    return new_axes() if ax is None else ax


def _label_log(ax):
    """Plain-number labels on the log axes, minor ticks labelled on short spans."""
    from ...numerics.plotting import label_log_axes

    label_log_axes(ax)


def _col(rows, key, **where):
    sel = [
        r
        for r in rows
        if all(r.get(k) == v for k, v in where.items())
        and r.get("status", "ok") == "ok"
        and r.get(key) is not None
    ]
    return np.array([r[key] for r in sel], float), sel


def _xy(rows, xkey, ykey, **where):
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


def plot_profiles(data, quantity="h", ax=None):
    """h(x) (quantity="h") or p(x) ("p") at each lam of the profile figure."""
    ax = _ax(ax)
    rows = data.tables["profiles"]
    for i, lam in enumerate(data.meta["lams"]):
        x, y = _xy(rows, "x", quantity, lam=lam)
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
    ax = _ax(ax)
    x, h = _xy(data.tables["profile"], "x", "h")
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
    ax = _ax(ax)
    x, p = _xy(data.tables["lubricated"], "x", "p")
    xd, pd = _xy(data.tables["dry"], "x", "p")
    xs, ps = _xy(data.tables["smooth_dry"], "x", "p")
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
    ax = _ax(ax)
    rows = data.tables["profile"]
    x, y = _xy(rows, "x", f"cumulative_{which}")
    if which == "drag":
        _, w = _xy(rows, "x", "cumulative_drag_wall")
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
    _, h = _xy(rows, "x", "h")
    h_ax.plot(x, h, color=COLORS[1], lw=0.8)
    h_ax.set_ylim(0.0, 1.05 * float(h[np.abs(x) <= 1.5].max()))
    h_ax.set_ylabel(r"film $\bar h$", color=COLORS[1])
    h_ax.set_xlabel(r"$\bar x$")
    ax.tick_params(labelbottom=False)
    return ax


def _smooth_law_lines(ax, meta, lam):
    k = meta["small_lam_law"]["k'"]
    K, e = meta["large_lam_law"]["K"], meta["large_lam_law"]["exponent"]
    lo = lam[lam <= 1.0]
    hi = lam[lam >= 5.0]
    ax.plot(
        lo,
        k * np.sqrt(lo),
        color="k",
        ls="--",
        lw=0.9,
        label=rf"small $\lambda$: ${k:.3f}\,\lambda^{{1/2}}$",
    )
    ax.plot(
        hi,
        K * hi**e,
        color="k",
        ls=":",
        lw=1.1,
        label=rf"large $\lambda$: ${K:.3f}\,\lambda^{{5/7}}$",
    )


MARKERS = ("o", "s", "^", "D", "v", "P", "X")
LINESTYLES = ("-", "--", "-.", ":", "-", "--", "-.")


def _alpha_spread_inset(ax, rows, values, lam_range):
    """An inset of mu(alpha)/mu(alpha_ref) - 1 in percent against lam: the alpha curves of
    the main panel lie within a few percent of each other (the paper's claim 1)."""
    ref = values[-1]
    lam_r, mu_r = _xy(rows, "lam", "mu", alpha=ref, beta=0.2)
    ins = ax.inset_axes([0.53, 0.07, 0.44, 0.36])
    for i, a in enumerate(values[:-1]):
        lam, mu = _xy(rows, "lam", "mu", alpha=a, beta=0.2)
        common, ia, ib = np.intersect1d(lam, lam_r, return_indices=True)
        ins.plot(
            common,
            100 * (mu[ia] / mu_r[ib] - 1),
            marker=MARKERS[i],
            ms=2.5,
            lw=0.8,
            ls=LINESTYLES[i],
            color=COLORS[i],
        )
    ins.axhline(0.0, color=COLORS[len(values) - 1], lw=0.8, ls=LINESTYLES[len(values) - 1])
    ins.set_xscale("log")
    ins.set_xlim(*lam_range)
    ins.tick_params(labelsize=6)
    ins.set_title(rf"$\mu/\mu(\alpha = {ref:g}) - 1$ [%]", fontsize=7, pad=2)
    ins.patch.set_alpha(0.92)
    _label_log(ins)
    return ins


def plot_mu_lambda(data, family="alpha", ax=None):
    """mu(lam) for several alpha at beta = 0.2 (family="alpha", with an inset of their
    relative differences) or several beta at alpha = 0.1."""
    ax = _ax(ax)
    rows = data.tables["mu"]
    if family == "alpha":
        key, values, fixed = "alpha", data.meta["alphas_at_beta_0.2"], {"beta": 0.2}
        ax.set_title(r"$\beta = 0.2$", fontsize=9)
    else:
        key, values, fixed = "beta", data.meta["betas_at_alpha_0.1"], {"alpha": 0.1}
        ax.set_title(r"$\alpha = 0.1$", fontsize=9)
    sym = {"alpha": r"\alpha", "beta": r"\beta"}[key]
    for i, v in enumerate(values):
        lam, mu = _xy(rows, "lam", "mu", **{key: v}, **fixed)
        ax.plot(
            lam,
            mu,
            marker=MARKERS[i],
            ms=3.5,
            mfc="none",
            lw=1.0,
            ls=LINESTYLES[i],
            color=COLORS[i],
            label=rf"${sym} = {v:g}$",
        )
    lams = (min(data.meta["lams"]), max(data.meta["lams"]))
    _smooth_law_lines(ax, data.meta, np.geomspace(*lams, 50))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"speed $\lambda$")
    ax.set_ylabel(r"friction $\mu\,2R/\ell$")
    ax.legend(fontsize=7, loc="upper left")
    _label_log(ax)
    if family == "alpha":
        _alpha_spread_inset(ax, rows, values, lams)
    return ax


def plot_mu_beta(data, ax=None):
    """mu(beta) at each lam, the critical beta (maximum) marked, mu0 dotted."""
    ax = _ax(ax)
    rows = [r for r in data.tables["mu"] if r["beta"] in data.meta["betas"]]
    for i, lam in enumerate(data.meta["lams"]):
        b, mu = _xy(rows, "beta", "mu", lam=lam)
        ax.plot(b, mu, "o-", ms=3, lw=1.0, color=COLORS[i], label=rf"$\lambda = {lam:g}$")
        bc, mc = data.meta["critical_beta"][str(lam)]
        ax.plot([bc], [mc], marker="v", ms=8, color=COLORS[i], mec="k", ls="none")
        ax.axhline(mu[b == 0.0][0], color=COLORS[i], ls=":", lw=0.7)
    ax.plot([], [], marker="v", ms=8, color="w", mec="k", ls="none", label=r"critical $\beta$")
    ax.plot([], [], color="0.4", ls=":", lw=0.7, label=r"smooth $\mu_0$")
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 2.2)  # room for the legend above the curves
    _label_log(ax)
    ax.set_xlabel(r"amplitude $\beta$")
    ax.set_ylabel(r"friction $\mu\,2R/\ell$")
    ax.set_title(r"$\alpha = 0.1$", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", ncol=3)
    return ax


def plot_mu_beta_small(data, ax=None):
    """Small beta: the even part (mu(beta) + mu(-beta))/2 - mu0 (filled) with the beta^2 law
    (dashed), and the raw mu - mu0 (open, where positive)."""
    ax = _ax(ax)
    rows = data.tables["small_beta"]
    for i, lam in enumerate(data.meta["lams"]):
        b, even = _xy(rows, "beta", "even", lam=lam)
        _, raw = _xy(rows, "beta", "mu_minus_mu0", lam=lam)
        ax.plot(b, even, "o-", ms=4, lw=1.0, color=COLORS[i], label=rf"$\lambda = {lam:g}$")
        pos = raw > 0
        ax.plot(b[pos], raw[pos], "o", ms=6, mfc="none", color=COLORS[i])
        k = data.meta["small_beta"][str(lam)]["prefactor_from_smallest_beta"]
        ax.plot(b, k * b**2, color=COLORS[i], ls="--", lw=0.8)
    ax.plot([], [], "o", ms=6, mfc="none", color="0.4", label=r"raw $\mu - \mu_0$")
    ax.plot([], [], "--", color="0.4", lw=0.8, label=r"$k\,\beta^2$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"amplitude $\beta$")
    ax.set_ylabel(r"$\frac{1}{2}[\mu(\beta) + \mu(-\beta)] - \mu_0$")
    ax.set_title(r"small $\beta$: even part, $\alpha = 0.1$", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    _label_log(ax)
    return ax


def plot_large_lambda_mu(data, ax=None):
    """mu against lam at alpha = 0.6: numerics (markers) and the semi-analytic law (lines)."""
    ax = _ax(ax)
    rows = data.tables["mu"]
    for i, b in enumerate(data.meta["betas"]):
        lam, mu = _xy(rows, "lam", "mu", beta=b)
        _, law = _xy(rows, "lam", "mu_law", beta=b)
        keep = np.isin(lam, data.meta["lams"])
        ax.plot(
            lam[keep], mu[keep], "o", ms=4, color=COLORS[i], label=rf"numerics, $\beta = {b:g}$"
        )
        ax.plot(lam[keep], law[keep], "--", lw=1.0, color=COLORS[i])
    ax.plot([], [], "k--", lw=1.0, label=r"semi-analytic law ($\hat\alpha \to 0$)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"speed $\lambda$")
    ax.set_ylabel(r"friction $\mu\,2R/\ell$")
    ax.set_title(rf"$\alpha = {data.meta['alpha']:g}$", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    _label_log(ax)
    return ax


def plot_large_lambda_dmu(data, ax=None):
    """mu - mu0 against beta at lam = 1000: numerics and the law for each eps^2 candidate."""
    ax = _ax(ax)
    rows = data.tables["mu_minus_mu0"]
    b = np.array([r["beta"] for r in rows])
    ax.plot(b, [r["mu_minus_mu0"] for r in rows], "ko", ms=4, label="numerics")
    styles = (":", "-.", "--", "-")
    for i, (name, v) in enumerate(data.meta["variants"].items()):
        ax.plot(
            b,
            [r[name] for r in rows],
            styles[i % len(styles)],
            color=COLORS[i + 1],
            lw=1.1,
            label=v.get("label", name),
        )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"amplitude $\beta$")
    ax.set_ylabel(r"$(\mu - \mu_0)\,2R/\ell$")
    ax.set_title(rf"$\lambda = 1000$, $\alpha = {data.meta['alpha']:g}$", fontsize=9)
    ax.legend(fontsize=6.5, loc="upper left")
    _label_log(ax)
    return ax


def plot_dry_width(data, ax=None):
    """Total dry contact width n l_f against beta at alpha = 0.1, with the scaling law."""
    ax = _ax(ax)
    rows = data.tables["dry"]
    b, w = _xy(rows, "beta", "n_l_f")
    _, law = _xy(rows, "beta", "law")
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
    _label_log(ax)
    return ax
