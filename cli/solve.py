"""``softlube solve``: the full fixed-load problem at one parameter point (the default command).

Solves p' = lam (h - h*)/h^3, h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
p(+-inf) = 0, int p dx = 4/3 with :func:`softlube.solve`, and prints c, h*, mu (the rescaled
friction coefficient mu 2R/ell), the load and the diagnostics, as a table or one JSON object;
``--profile FILE`` also writes x, p, h and the cumulative drag and lift (see :mod:`softlube.cli.profile`).
Failures are raised (ValueError, ConvergenceError) and mapped to exit codes by ``cli.main``.
"""

from __future__ import annotations

import logging

from .names import METHODS, MODELS
from .output import add_figure_arguments, format_table, json_line, plot_target
from .profile import PROFILE_FORMATS, check_profile_path, write_profile

__all__ = ["DEFAULTS", "add_arguments", "fill_defaults", "run", "sensitivity_table"]

log = logging.getLogger(__name__)

# the paper's profile case (its figure of profiles at lam = 0.5, alpha = 0.1, beta = 1)
DEFAULTS = {"lam": 0.5, "alpha": 0.1, "beta": 1.0, "phase": 0.0, "tol": 1e-8, "method": "newton"}

DESCRIPTION = """\
Solve the full fixed-load problem (full-Sommerfeld: negative pressures kept) at one point,
in the toolkit's dimensionless variables:

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,            int p dx = 4/3,

lengths in units of ell = (3 L R K/2)^(1/3), heights in ell^2/(2R), pressure in 3L/(4 ell).
Prints the penetration depth c, the flux height h*, mu = the rescaled friction coefficient
mu 2R/ell = (3/4) drag, the load (4/3) and the diagnostics (error_estimate: the largest
relative error over c, h*, mu). With no arguments, `softlube` runs this command on the
paper's profile case lam=0.5, alpha=0.1, beta=1."""


def add_arguments(ap) -> None:
    """The parameters, the model, the method and the tolerance, then the outputs."""
    ap.add_argument(
        "--lam",
        type=float,
        default=None,  # None: not given (cli.refusals); run() fills in DEFAULTS
        metavar="L",
        help="speed lam = 32 eta v R^2/(L ell^2); any finite lam > 0",
    )
    ap.add_argument(
        "--alpha",
        type=float,
        default=None,  # None: not given (cli.refusals); run() fills in DEFAULTS
        metavar="A",
        help="pattern half-wavelength a/ell; any finite alpha > 0",
    )
    ap.add_argument(
        "--beta",
        type=float,
        default=None,  # None: not given (cli.refusals); run() fills in DEFAULTS
        metavar="B",
        help="pattern amplitude 2Rb/ell^2; any finite real (beta < 0 is the "
        "pattern shifted by half a period)",
    )
    ap.add_argument(
        "--phase",
        type=float,
        default=None,  # None: not given (cli.refusals); run() fills in DEFAULTS
        metavar="F",
        help="pattern phase, (beta/2) cos(pi x/alpha + phase); any finite real, reduced "
        f"modulo 2 pi to [-pi, pi] (default: {DEFAULTS['phase']:g})",
    )
    ap.add_argument(
        "--method",
        default=None,
        choices=METHODS,
        help="newton: adaptive Hermite-Simpson + Newton with continuation; "
        "bvp: scipy solve_bvp, an independent cross-check; shooting: the "
        "paper's RK45 shooting, a (slow) baseline (default: newton; reduced models "
        "take none)",
    )
    ap.add_argument(
        "--model",
        default="full",
        choices=MODELS,
        help="full: Reynolds + Winkler + load (full Sommerfeld, the paper's "
        "model); cavitation: mass-conserving Elrod-Adams cavitation at "
        "--p-cav (smooth cylinders only so far); rigid (lam >= 13.7), "
        "homogenised (two-scale), dry (smooth, lam <= 0.3): reduced models "
        "whose error_estimate is the model's own error; auto: the cheapest "
        "model with estimate <= tol (the notes say which and why)",
    )
    ap.add_argument(
        "--p-cav",
        type=float,
        default=0.0,
        metavar="P",
        dest="p_cav",
        help="cavitation pressure of --model cavitation, in the toolkit's pressure "
        "scale 3L/(4 ell); any finite P <= 0 (0: the ambient pressure)",
    )
    ap.add_argument(
        "--tol",
        type=float,
        default=None,  # None: not given (cli.refusals); run() fills in DEFAULTS
        metavar="T",
        help="target relative accuracy of c, h*, mu; in [1e-12, 1e-2] "
        f"(default: {DEFAULTS['tol']:g})",
    )
    add_output_arguments(ap)


def add_output_arguments(ap) -> None:
    """--json, --profile, --plot, --format, --dpi."""
    ap.add_argument(
        "--json",
        action="store_true",
        help="print ONE JSON object (lam, alpha, beta, phase, model, method, c, "
        "h_star, mu, load, error_estimate, nodes, iterations, wall_s, ...) "
        "instead of a table",
    )
    ap.add_argument(
        "--sensitivities",
        action="store_true",
        help="also the exact derivatives dQ/dtheta of Q = c, h_star, mu, drag, lift in "
        "theta = lam, alpha, beta, phase, with their error estimates (JSON fields "
        '"sensitivities" and "sensitivity_errors"); --model full, --method newton',
    )
    ap.add_argument(
        "--profile",
        metavar="FILE",
        default=None,
        help="also write x, p, h, cumulative drag and cumulative lift at the "
        f"nodes (SI units under --physical); the format is chosen by the extension: "
        f"{' (plain CSV; metadata in FILE.csv.json) or '.join(PROFILE_FORMATS)} (numpy "
        "arrays + metadata)",
    )
    ap.add_argument(
        "--plot",
        metavar="FILE",
        default=None,
        help="also draw the film, the pressure and the cumulative drag and lift to FILE "
        "(.png, .pdf or .svg; SI units under --physical; needs matplotlib)",
    )
    add_figure_arguments(ap, per_file=True)


TABLE_KEYS = (
    "lam",
    "alpha",
    "beta",
    "phase",
    "model",
    "method",
    "c",
    "h_star",
    "mu",
    "load",
    "drag",
    "drag_shear",
    "drag_pressure",
    "error_estimate",
    "nodes",
    "iterations",
    "wall_s",
)


def fill_defaults(a, names=("lam", "alpha", "beta", "phase", "tol", "method")) -> None:
    """Set each option of ``names`` that was not given (None) to its DEFAULTS value."""
    for name in names:
        if getattr(a, name, None) is None:
            setattr(a, name, DEFAULTS[name])


def run(a) -> int:
    from .. import __version__
    from .. import numerics as n

    fill_defaults(a)
    profile = check_profile_path(a.profile) if a.profile is not None else None
    if a.sensitivities and (a.model != "full" or a.method != "newton"):
        raise ValueError(
            "--sensitivities needs --model full with --method newton (the cavitation "
            f"model's are not implemented), got --model {a.model} --method {a.method}"
        )
    plot = plot_target(a)
    params = n.Params(a.lam, a.alpha, a.beta, a.phase)
    log.info(
        "solving lam=%g alpha=%g beta=%g phase=%g (method %s, tol %g)",
        params.lam,
        params.alpha,
        params.beta,
        params.phase,
        a.method,
        a.tol,
    )
    extra = {} if a.model == "full" else {"model": a.model}  # the default call is unchanged
    if a.p_cav != 0.0:
        extra["p_cav"] = a.p_cav
    sol = n.solve(params, tol=a.tol, method=a.method, **extra)
    log.info(
        "solved in %.2f s: %d nodes, %d Newton iterations, error estimate %.2e",
        sol.wall_s,
        sol.nodes,
        sol.iterations,
        sol.error_estimate,
    )
    if profile is not None:
        write_profile(profile, sol, version=__version__)
        log.info("profile (%d nodes) written to %s", sol.x.size, profile)
    if plot is not None:
        from .plots import write_solution_plot

        write_solution_plot(sol, plot)
        log.info("plot written to %s", plot.path)
    d = sol.to_dict()
    sens = sol.sensitivities().to_dict() if a.sensitivities else {}
    d.update(sens)
    if a.json:
        print(json_line(d))
    else:
        print(format_table([(k, d[k]) for k in TABLE_KEYS]))
        if sens:
            print(sensitivity_table(sens))
        for note in sol.notes:
            print(f"note  {note}")
    return 0


def sensitivity_table(sens: dict) -> str:
    """dQ/dtheta as a table: one row per Q, one column per theta, each "value +- error"."""
    values, errors = sens["sensitivities"], sens["sensitivity_errors"]
    thetas = list(next(iter(values.values())))
    w = 25
    head = "d/d".ljust(8) + "".join(f"{t:>{w}}" for t in thetas)
    rows = [head]
    for q, row in values.items():
        cells = []
        for t in thetas:
            e = errors[q][t]
            cell = f"{row[t]:.6g}" + ("" if e is None else f" +- {e:.1e}")
            cells.append(f"{cell:>{w}}")
        rows.append(q.ljust(8) + "".join(cells))
    return "\n".join(rows)
