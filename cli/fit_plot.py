"""The figure of ``softlube fit --plot``: data, fitted curve and residuals against speed."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_fit"]


def plot_fit(res, path) -> None:
    """Two panels sharing a log speed axis: mu (data with its error bars, the model at the
    optimum) and the residual (normalised by mu_err when weighted)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = res.points
    v = np.array([p["speed"] for p in pts])
    mu = np.array([p["mu"] for p in pts])
    model = np.array([p["mu_model"] for p in pts])
    err = np.array([p["mu_err"] for p in pts]) if res.weighted else None
    fig, (ax, ar) = plt.subplots(
        2, 1, sharex=True, figsize=(6.4, 5.6), gridspec_kw={"height_ratios": [3, 1.3]}
    )
    order = np.argsort(v)
    ax.errorbar(v, mu, yerr=err, fmt="o", ms=4, color="k", label="data", zorder=3)
    ax.plot(v[order], model[order], "-", color="C0", lw=1.6, label="fit")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel("friction coefficient F/L")
    fitted = ", ".join(f"{k} = {f.value:.4g} ± {f.stderr:.2g}" for k, f in res.fitted.items())
    ax.set_title(f"{fitted}\nchi2/dof = {res.reduced_chi2:.3g} ({res.dof} dof)", fontsize=9)
    ax.legend(frameon=False)
    r = np.array([p["normalised_residual" if res.weighted else "residual"] for p in pts])
    ar.axhline(0.0, color="0.5", lw=0.8)
    ar.plot(v, r, "o", ms=4, color="k")
    ar.set_xscale("log")
    ar.set_xlabel("speed [m/s]")
    ar.set_ylabel("(data - fit)/mu_err" if res.weighted else "data - fit")
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)
