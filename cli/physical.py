"""``softlube solve --physical``: a real contact in SI units (and a Stribeck curve).

Maps the SI inputs to (lam, alpha, beta) with :mod:`softlube.physical` (lam = 32 eta v R^2/
(L ell^2), alpha = a/ell, beta = 2Rb/ell^2, ell = (3LRK/2)^(1/3), K = l_s(1-2nu)/(2G(1-nu))),
solves, and adds the dimensional outputs (friction coefficient, friction force per length,
minimum, central and flux film thickness, penetration depth, contact half-length, peak
pressure). ``--speeds SPEC`` solves a list of speeds as one continuation line through
:func:`softlube.sweep` (a Stribeck curve: friction coefficient against speed). Stretched
modelling assumptions are reported on stderr (and under "warnings" in --json).
"""

from __future__ import annotations

import json
import sys
import warnings

from .output import MEANINGS, format_table, json_line, plot_target
from .profile import check_profile_path, write_profile
from .progress import bar_enabled

#: the SI rows of ``solve --physical`` and what they are
SI_MEANINGS = {
    "friction_coefficient": "friction coefficient F/L = (ell/2R) mu",
    "mu": "the same, rescaled: mu 2R/ell (the toolkit's mu)",
    "friction_force_N_per_m": "friction force per unit length [N/m]",
    "min_film_thickness_m": "minimum film thickness [m]",
    "central_film_thickness_m": "film thickness at x = 0 [m]",
    "flux_film_thickness_m": "film thickness where p' = 0, h* [m]",
    "penetration_depth_m": "penetration depth c [m] (< 0: the cylinder floats)",
    "contact_half_length_m": "smooth dry contact half-length ell [m]",
    "peak_pressure_Pa": "peak pressure [Pa]",
    "pressure_scale_Pa": "pressure scale 3L/(4 ell) [Pa]",
}

__all__ = ["SI_OPTIONS", "add_arguments", "run", "with_physical"]

_QUANTITIES = (
    ("radius", "cylinder radius R [m]"),
    ("load", "load per unit length L [N/m]"),
    ("viscosity", "liquid viscosity eta [Pa s]"),
    ("speed", "sliding speed v [m/s]"),
    ("thickness", "coating thickness l_s [m]"),
    ("shear_modulus", "coating shear modulus G [Pa]"),
    ("poisson", "coating Poisson ratio nu, in [0, 0.5)"),
    ("amplitude", "pattern cosine amplitude b/2 [m] (default 0: smooth)"),
    ("wavelength", "pattern wavelength 2a [m] (needed with --amplitude)"),
)


#: (argparse dest, option) of every option that only --physical reads
SI_OPTIONS = (
    *((f"si_{name}", f"--{name.replace('_', '-')}") for name, _ in _QUANTITIES),
    ("speeds", "--speeds"),
    ("store", "--store"),
)


def add_arguments(ap) -> None:
    """Add --physical and the SI quantities to the ``solve`` parser."""
    g = ap.add_argument_group(
        "physical units (with --physical; --lam/--alpha/--beta are then computed, not read)"
    )
    g.add_argument(
        "--physical",
        action="store_true",
        help="read the contact in SI units and add dimensional outputs",
    )
    for name, text in _QUANTITIES:
        g.add_argument(
            f"--{name.replace('_', '-')}",
            dest=f"si_{name}",
            type=float,
            default=None,
            metavar="X",
            help=text,
        )
    g.add_argument(
        "--speeds",
        default=None,
        metavar="SPEC",
        help="several speeds [m/s] (a value, a,b,c or start:stop:num[log]): a "
        "Stribeck curve, solved as one continuation line",
    )
    g.add_argument(
        "--store",
        default=None,
        metavar="DIR",
        help="with --speeds: keep the results in this sweep store (resumable)",
    )


def with_physical(add_solve_arguments, run_solve):
    """(add_arguments, run) of ``solve`` extended by --physical: the solve options plus the SI
    ones; runs :func:`run` when --physical is given, else ``run_solve``."""

    def add(ap):
        add_solve_arguments(ap)
        add_arguments(ap)

    def dispatch(a):
        return run(a) if a.physical else run_solve(a)

    return add, dispatch


def _contact(a, speed):
    from ..numerics.physical import Contact

    kw = {}
    for name, _ in _QUANTITIES:
        v = speed if name == "speed" else getattr(a, f"si_{name}")
        if v is None and name not in ("amplitude", "wavelength"):
            flag = "--speed or --speeds" if name == "speed" else f"--{name.replace('_', '-')}"
            raise ValueError(f"{flag} is required with --physical")
        if v is not None:
            kw[name] = v
    kw["phase"] = getattr(a, "phase", 0.0) or 0.0
    return Contact(**kw)


def _issues(contact) -> list[str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return contact.validity_issues()


def run(a) -> int:
    from .solve import fill_defaults
    from .sweep import parse_spec

    fill_defaults(a, ("phase", "tol", "method"))  # lam, alpha, beta come from the contact
    if a.speeds is None:
        return _run_one(a, _contact(a, a.si_speed))
    speeds = parse_spec(a.speeds, "--speeds")
    return _run_stribeck(a, [_contact(a, v) for v in speeds])


def _run_one(a, contact) -> int:
    from ..numerics import solve
    from ..numerics.physical import dimensional

    issues = _issues(contact)
    for m in issues:
        print(f"softlube: warning: {m}", file=sys.stderr)
    params = contact.params(warn=False)
    profile = check_profile_path(a.profile) if getattr(a, "profile", None) else None
    plot = plot_target(a)
    sol = solve(params, tol=a.tol, method=a.method, model=a.model, p_cav=a.p_cav)
    scales = contact.scales()
    if profile is not None:
        from .. import __version__

        extra = {"contact": contact.to_dict(), "scales": scales.to_dict()}
        write_profile(profile, sol, version=__version__, scales=scales, extra=extra)
    if plot is not None:
        from .plots import write_solution_plot

        write_solution_plot(sol, plot, scales=scales)
    dim = dimensional(sol, scales)
    d = {
        **sol.to_dict(),
        **dim.to_dict(),
        **scales.to_dict(),
        "contact": contact.to_dict(),
        "warnings": issues,
    }
    if a.json:
        print(json_line(d))
    else:
        rows = [
            ("lam", params.lam),
            ("alpha", params.alpha),
            ("beta", params.beta),
            ("friction_coefficient", dim.friction_coefficient),
            ("mu", sol.mu),
            *((k, v) for k, v in dim.to_dict().items() if k != "friction_coefficient"),
            ("pressure_scale_Pa", scales.pressure),
            ("error_estimate", sol.error_estimate),
        ]
        print(format_table(rows, {**MEANINGS, **SI_MEANINGS}))
    return 0


def _run_stribeck(a, contacts) -> int:
    from ..numerics.physical import dimensional, dimensional_from_scalars
    from ..numerics.sweeps.sweep import sweep

    plot = plot_target(a)
    issues = sorted({m for c in contacts for m in _issues(c)})
    for m in issues:
        print(f"softlube: warning: {m}", file=sys.stderr)
    params = [c.params(warn=False) for c in contacts]
    r = sweep(
        params,
        store=a.store,
        tol=a.tol,
        method=a.method,
        model=a.model,
        workers=1,
        keep_solutions=True,
        progress=None if bar_enabled(a) else False,  # the sweep's bar, in a terminal only
    )
    scales = contacts[0].scales()
    out = []
    for c, p in zip(contacts, params, strict=True):
        sol = r.solutions.get(p)
        rec = next(x for x in r.records if x["params"] == p.to_dict())
        row = {"speed_m_per_s": c.speed, **rec["params"], "status": rec["status"]}
        if sol is not None:
            row.update(mu=sol.mu, **dimensional(sol, scales).to_dict())
        elif rec["status"] == "ok":  # from the store: its scalars
            res = rec["result"]
            row.update(mu=res["mu"], **dimensional_from_scalars(res, scales).to_dict())
        else:
            row["error"] = rec["error"]["message"]
        out.append(row)
    if plot is not None:
        from .plots import write_stribeck_plot

        write_stribeck_plot(out, plot)
    if a.json:
        print(
            json.dumps(
                {
                    "contact": contacts[0].to_dict(),
                    **scales.to_dict(),
                    "points": out,
                    "warnings": issues,
                }
            )
        )
    else:
        keys = (
            "speed_m_per_s",
            "lam",
            "friction_coefficient",
            "mu",
            "friction_force_N_per_m",
            "min_film_thickness_m",
            "flux_film_thickness_m",
        )
        heads = {"friction_coefficient": "friction_coeff_F/L", "mu": "mu_2R/ell"}
        print("  ".join(f"{heads.get(k, k):>22}" for k in keys))
        for row in out:
            print("  ".join(f"{row.get(k, float('nan')):>22.6g}" for k in keys))
        for row in out:
            if row["status"] != "ok":
                print(f"failed at {row['speed_m_per_s']:.6g} m/s: {row.get('error', '')}")
    return 3 if r.failed else 0
