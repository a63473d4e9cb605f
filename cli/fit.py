"""``softlube fit DATA.csv --params CONTACT.json --fit NAME[,NAME]``: contact parameters from a
measured Stribeck curve (:func:`softlube.numerics.fit.fit`).

DATA.csv has a header and the columns ``speed`` (m/s), ``mu`` (the friction coefficient F/L)
and optionally ``mu_err`` (one standard deviation; without it the fit is unweighted and says
so). CONTACT.json is one JSON object with the names of ``softlube solve --physical`` (radius,
load, viscosity, thickness, shear_modulus, poisson, amplitude, wavelength, phase) in SI
units; the fitted names' values are the guesses. Every unusable input is exit 2 with one line
naming it, before any solve.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from .names import FIT_MODELS, FIT_NAMES
from .output import add_figure_arguments, json_line, plot_target, save_figure

__all__ = ["DESCRIPTION", "HELP", "add_arguments", "run"]

HELP = "fit contact parameters to a measured Stribeck curve (friction against speed)"
DESCRIPTION = """\
Fit contact parameters to friction measured against speed, by weighted nonlinear least
squares on the friction coefficient with the exact sensitivities of every point (each speed
a point on one continuation line), after a global stage (chi2 on a grid around the guess:
the landscape is not convex); prints the fitted values with standard errors and 95%
intervals (from the Jacobian, or the profile likelihood where the Jacobian interval is not
trusted: the table says which), chi2, correlations, the distinct minima found, warnings, and
the data against the model.

DATA.csv: columns speed [m/s], mu [F/L], optional mu_err [1 sd].
CONTACT.json: {"radius": R, "load": L, "viscosity": eta, "thickness": l_s,
"shear_modulus": G, "poisson": nu, "amplitude": b/2, "wavelength": 2a, "phase": phi} (SI;
amplitude, wavelength, phase optional for a smooth cylinder). In the Winkler coating
thickness, shear_modulus and poisson enter only through K = l_s (1 - 2 nu)/(2 G (1 - nu)):
fit at most one of them."""

COLUMNS = ("speed", "mu", "mu_err")


def add_arguments(ap) -> None:
    ap.add_argument("data", metavar="DATA.csv", help="the measured curve: speed, mu[, mu_err]")
    ap.add_argument(
        "--params",
        required=True,
        metavar="CONTACT.json",
        help="the contact in SI units (the --physical names); the fitted names' values are "
        "the starting guesses",
    )
    ap.add_argument(
        "--fit",
        required=True,
        metavar="NAME[,NAME]",
        help=f"the names to fit, comma-separated: any of {', '.join(FIT_NAMES)}",
    )
    ap.add_argument(
        "--model",
        default="full",
        choices=FIT_MODELS,
        help="full: full Sommerfeld (negative pressures kept); cavitation: mass-conserving "
        "cavitation (refused: its exact sensitivities are not implemented)",
    )
    ap.add_argument(
        "--tol",
        type=float,
        default=1e-7,
        metavar="T",
        help="tol of every solve; in [1e-12, 1e-2]",
    )
    ap.add_argument(
        "--grid",
        type=int,
        default=3,
        metavar="N",
        help="points per fitted variable of the global stage's grid (>= 1)",
    )
    ap.add_argument("--json", action="store_true", help="print ONE JSON object instead of tables")
    ap.add_argument(
        "--plot",
        default=None,
        metavar="FILE",
        help="also plot data, fitted curve and residuals (.png, .pdf or .svg; needs matplotlib)",
    )
    add_figure_arguments(ap, per_file=True)


def read_data(path: str) -> dict:
    """{speed, mu[, mu_err]} lists from the CSV; ValueError naming the file and the problem."""
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"DATA.csv: no such file {path!r}")
    with p.open(newline="") as f:
        rows = list(csv.reader(f))
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise ValueError(f"{path}: empty (needs a header: speed,mu[,mu_err])")
    head = [c.strip() for c in rows[0]]
    for c in head:
        if c not in COLUMNS:
            raise ValueError(f"{path}: unknown column {c!r} (the columns are speed, mu, mu_err)")
    for c in ("speed", "mu"):
        if c not in head:
            raise ValueError(f"{path}: missing column {c!r} (columns: {', '.join(head)})")
    out = {c: [] for c in head}
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != len(head):
            raise ValueError(f"{path} line {k}: {len(row)} fields for {len(head)} columns")
        for c, v in zip(head, row, strict=True):
            try:
                x = float(v)
            except ValueError:
                raise ValueError(f"{path} line {k}: {c} = {v.strip()!r} is not a number") from None
            if not math.isfinite(x):
                raise ValueError(f"{path} line {k}: {c} = {v.strip()} is not finite")
            out[c].append(x)
    if not out["speed"]:
        raise ValueError(f"{path}: no data rows")
    return out


def read_contact(path: str) -> dict:
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"--params: no such file {path!r}")
    try:
        d = json.loads(p.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"--params {path}: not JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(d, dict):
        raise ValueError(f"--params {path}: must be one JSON object of the contact's names")
    return d


def _check_plot(a):
    target = plot_target(a)
    if target is not None:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            raise ValueError("--plot needs matplotlib: pip install 'softlube[plots]'") from None
        if not target.path.parent.exists():
            raise ValueError(f"--plot: directory {str(target.path.parent)!r} does not exist")
    return target


def run(a) -> int:
    from ..numerics.fit import fit
    from ..numerics.solve import _check_tol

    _check_tol(a.tol)
    plot = _check_plot(a)
    data = read_data(a.data)
    contact = read_contact(a.params)
    res = fit(
        data["speed"],
        data["mu"],
        contact,
        fit=a.fit,
        mu_err=data.get("mu_err"),
        model=a.model,
        tol=a.tol,
        grid=a.grid,
    )
    if plot is not None:
        from ..numerics.fit.plot import plot_fit
        from .plots import new_figure

        fig, axes = new_figure(2, 2.4)
        plot_fit(res, axes)
        save_figure(fig, plot.path, fmt=plot.format, dpi=plot.dpi)
    if a.json:
        print(json_line(res.to_dict()))
    else:
        print(format_result(res))
    return 0


def format_result(res) -> str:
    """The tables of a fit: fitted values, goodness of fit, minima, warnings, points."""
    lines = [
        f"{'name':<14} {'value':>12} {'stderr':>10} {'ci95 low':>12} {'ci95 high':>12}  interval"
    ]
    for name, f in res.fitted.items():
        lo, hi = (f"{v:12.5g}" if v is not None else f"{'unbounded':>12}" for v in f.ci95)
        lines.append(f"{name:<14} {f.value:12.5g} {f.stderr:10.3g} {lo} {hi}  {f.interval}")
    lines.append(
        f"chi2 {res.chi2:.4g}, dof {res.dof}, reduced chi2 {res.reduced_chi2:.4g}, "
        f"{'weighted by mu_err' if res.weighted else 'unweighted'}, converged {res.converged}, "
        f"{res.iterations} iterations, {res.evaluations} line evaluations, {res.wall_s:.1f} s"
    )
    names = list(res.fitted)
    if len(names) > 1:
        lines.append(
            "correlation: "
            + ", ".join(
                f"r({a}, {b}) = {res.correlation[a][b]:+.3f}"
                for i, a in enumerate(names)
                for b in names[i + 1 :]
            )
        )
    lines.append(
        f"minima found: {len(res.minima)} ("
        + "; ".join(
            ", ".join(f"{k} = {v:.4g}" for k, v in m.values.items()) + f": chi2 {m.chi2:.4g}"
            for m in res.minima
        )
        + ")"
    )
    lines += [f"warning: {w}" for w in res.warnings]
    lines.append(f"{'speed [m/s]':>12} {'mu':>12} {'mu_model':>12} {'residual':>12}")
    for p in res.points:
        lines.append(
            f"{p['speed']:12.5g} {p['mu']:12.5g} {p['mu_model']:12.5g} {p['residual']:12.3g}"
        )
    return "\n".join(lines)
