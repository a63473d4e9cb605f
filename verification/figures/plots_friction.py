"""Plot functions of the paper's friction figures: mu against lam (several alpha, several
beta), mu against beta with the critical beta, the small-beta even part, and the large-lam
semi-analytic law. Each takes the figure's FigureData and ``ax=None`` and returns the Axes.
Units: mu = mu 2R/ell (the toolkit's rescaled friction coefficient).
"""

from __future__ import annotations

import numpy as np

from .style import COLORS, LINESTYLES, MARKERS, ax_or_new, label_log, xy

__all__ = [
    "plot_large_lambda_dmu",
    "plot_large_lambda_mu",
    "plot_mu_beta",
    "plot_mu_beta_small",
    "plot_mu_lambda",
]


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


def _alpha_spread_inset(ax, rows, values, lam_range):
    """An inset of mu(alpha)/mu(alpha_ref) - 1 in percent against lam: the alpha curves of
    the main panel lie within a few percent of each other (the paper's claim 1)."""
    ref = values[-1]
    lam_r, mu_r = xy(rows, "lam", "mu", alpha=ref, beta=0.2)
    ins = ax.inset_axes([0.53, 0.07, 0.44, 0.36])
    for i, a in enumerate(values[:-1]):
        lam, mu = xy(rows, "lam", "mu", alpha=a, beta=0.2)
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
    label_log(ins)
    return ins


def plot_mu_lambda(data, family="alpha", ax=None):
    """mu(lam) for several alpha at beta = 0.2 (family="alpha", with an inset of their
    relative differences) or several beta at alpha = 0.1."""
    ax = ax_or_new(ax)
    rows = data.tables["mu"]
    if family == "alpha":
        key, values, fixed = "alpha", data.meta["alphas_at_beta_0.2"], {"beta": 0.2}
        ax.set_title(r"$\beta = 0.2$", fontsize=9)
    else:
        key, values, fixed = "beta", data.meta["betas_at_alpha_0.1"], {"alpha": 0.1}
        ax.set_title(r"$\alpha = 0.1$", fontsize=9)
    sym = {"alpha": r"\alpha", "beta": r"\beta"}[key]
    for i, v in enumerate(values):
        lam, mu = xy(rows, "lam", "mu", **{key: v}, **fixed)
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
    label_log(ax)
    if family == "alpha":
        _alpha_spread_inset(ax, rows, values, lams)
    return ax


def plot_mu_beta(data, ax=None):
    """mu(beta) at each lam, the critical beta (maximum) marked, mu0 dotted."""
    ax = ax_or_new(ax)
    rows = [r for r in data.tables["mu"] if r["beta"] in data.meta["betas"]]
    for i, lam in enumerate(data.meta["lams"]):
        b, mu = xy(rows, "beta", "mu", lam=lam)
        ax.plot(b, mu, "o-", ms=3, lw=1.0, color=COLORS[i], label=rf"$\lambda = {lam:g}$")
        bc, mc = data.meta["critical_beta"][str(lam)]
        ax.plot([bc], [mc], marker="v", ms=8, color=COLORS[i], mec="k", ls="none")
        ax.axhline(mu[b == 0.0][0], color=COLORS[i], ls=":", lw=0.7)
    ax.plot([], [], marker="v", ms=8, color="w", mec="k", ls="none", label=r"critical $\beta$")
    ax.plot([], [], color="0.4", ls=":", lw=0.7, label=r"smooth $\mu_0$")
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi * 2.2)  # room for the legend above the curves
    label_log(ax)
    ax.set_xlabel(r"amplitude $\beta$")
    ax.set_ylabel(r"friction $\mu\,2R/\ell$")
    ax.set_title(r"$\alpha = 0.1$", fontsize=9)
    ax.legend(fontsize=7, loc="upper center", ncol=3)
    return ax


def plot_mu_beta_small(data, ax=None):
    """Small beta: the even part (mu(beta) + mu(-beta))/2 - mu0 (filled) with the beta^2 law
    (dashed), and the raw mu - mu0 (open, where positive)."""
    ax = ax_or_new(ax)
    rows = data.tables["small_beta"]
    for i, lam in enumerate(data.meta["lams"]):
        b, even = xy(rows, "beta", "even", lam=lam)
        _, raw = xy(rows, "beta", "mu_minus_mu0", lam=lam)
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
    label_log(ax)
    return ax


def plot_large_lambda_mu(data, ax=None):
    """mu against lam at alpha = 0.6: numerics (markers) and the semi-analytic law (lines)."""
    ax = ax_or_new(ax)
    rows = data.tables["mu"]
    for i, b in enumerate(data.meta["betas"]):
        lam, mu = xy(rows, "lam", "mu", beta=b)
        _, law = xy(rows, "lam", "mu_law", beta=b)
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
    label_log(ax)
    return ax


def plot_large_lambda_dmu(data, ax=None):
    """mu - mu0 against beta at lam = 1000: numerics and the law for each eps^2 candidate."""
    ax = ax_or_new(ax)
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
    label_log(ax)
    return ax
