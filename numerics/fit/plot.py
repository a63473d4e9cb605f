"""The figure of a fit: the measured friction against speed with the fitted curve, and the
residuals, on two given matplotlib Axes (the library never calls ``plt.show()``)."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_fit"]


def plot_fit(result, axes=None):
    """Draw ``result`` (a FitResult) on ``axes`` = (curve, residuals): the data with their
    error bars and the model at the optimum (log-log against speed in m/s), and the
    residuals (normalised by mu_err when weighted). New axes when None; returns them."""
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(2, 1, sharex=True)
    ax, ar = axes
    pts = result.points
    v = np.array([p["speed"] for p in pts])
    mu = np.array([p["mu"] for p in pts])
    model = np.array([p["mu_model"] for p in pts])
    err = np.array([p["mu_err"] for p in pts]) if result.weighted else None
    order = np.argsort(v)
    ax.errorbar(v, mu, yerr=err, fmt="o", ms=4, color="k", label="data", zorder=3)
    ax.plot(v[order], model[order], "-", color="C0", lw=1.6, label="fit (at the data's speeds)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_ylabel("friction coefficient F/L")
    fitted = ", ".join(f"{k} = {f.value:.4g} ± {f.stderr:.2g}" for k, f in result.fitted.items())
    ax.set_title(f"{fitted}\nchi2/dof = {result.reduced_chi2:.3g} ({result.dof} dof)", fontsize=9)
    ax.legend(frameon=False)
    key = "normalised_residual" if result.weighted else "residual"
    ar.axhline(0.0, color="0.5", lw=0.8)
    ar.plot(v, [p[key] for p in pts], "o", ms=4, color="k")
    ar.set_xscale("log")
    ar.set_xlabel("speed [m/s]")
    ar.set_ylabel("(data - fit)/mu_err" if result.weighted else "data - fit")
    return axes
