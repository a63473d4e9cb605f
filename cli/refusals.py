"""Options that would be ignored are refused (ValueError, exit 2), never silently dropped.

:func:`refuse_ignored` runs on the parsed options before any work: an option the command
would not use in the combination given (``--lam`` with ``--physical``, which computes lam
from the SI quantities; ``--profile`` with ``--speeds``; an SI quantity without
``--physical``; ``--method`` with a reduced model; ``--solver-tol`` without ``--solver``, ...)
is an error naming the option and what it needs. (``--physical``'s own combinations are
refused by :mod:`softlube.cli.physical`, where they are read.) Options whose use depends on whether they
were given at all have ``None`` as their parser default, and the commands fill in the real
default (``cli.solve.DEFAULTS``), so that "given" can be told from "defaulted".
"""

from __future__ import annotations

__all__ = ["refuse_ignored"]

#: reduced models: closed forms or their own solver (no --method); the closed forms take no tol
_OWN_METHOD = ("rigid", "homogenised", "dry")
_NO_TOL = ("rigid", "dry")
#: models whose Solution has no cumulative drag and lift arrays (``--profile``); auto may
#: choose one of them
_NO_PROFILE = ("rigid", "homogenised", "dry", "auto")


def _given(a, dest) -> bool:
    return getattr(a, dest, None) is not None


def _solve_dimensionless(a) -> None:
    from .physical import SI_OPTIONS

    for dest, option in SI_OPTIONS:
        if _given(a, dest):
            raise ValueError(
                f"{option} needs --physical (without it the contact is given by --lam, "
                "--alpha, --beta in the toolkit's dimensionless variables)"
            )
    model = a.model
    if model in _OWN_METHOD and _given(a, "method"):
        raise ValueError(
            f"--method applies to the full model (and to auto's full fallback); model {model!r} "
            "is solved its own way, so --method would be ignored"
        )
    if model in _NO_TOL and _given(a, "tol"):
        raise ValueError(
            f"--tol would be ignored by model {model!r}: a closed form refines nothing, and its "
            "error_estimate is the model's own error whatever tol is"
        )
    if model in _NO_PROFILE and _given(a, "profile"):
        raise ValueError(
            f"--profile needs the cumulative drag and lift profile, which model {model!r} does "
            "not give (auto may choose such a model); use --model full or cavitation"
        )


def _solve_physical(a) -> None:
    for dest, instead in (
        ("lam", "--speed"),
        ("alpha", "--wavelength"),
        ("beta", "--amplitude"),
    ):
        if _given(a, dest):
            raise ValueError(
                f"--{dest} would be ignored with --physical (it is computed from the SI "
                f"quantities; give {instead} instead)"
            )
    if _given(a, "speeds"):
        if _given(a, "si_speed"):
            raise ValueError("give --speed (one speed) or --speeds (several), not both")
        if _given(a, "profile"):
            raise ValueError(
                "--profile writes one solution's profile; with --speeds there are several "
                "(use --speed for one speed)"
            )
        if _p_cav_given(a):
            raise ValueError("--p-cav cannot be used with --speeds (the sweep solves at p_cav = 0)")
    elif _given(a, "store"):
        raise ValueError("--store keeps the results of --speeds; without --speeds it is unused")


def _p_cav_given(a) -> bool:
    return getattr(a, "p_cav", None) not in (None, 0.0)


def _p_cav_needs_cavitation(a) -> None:
    if _p_cav_given(a) and a.model != "cavitation":
        raise ValueError(f"--p-cav applies to --model cavitation only, got --model {a.model}")


def _solve(a) -> None:
    _p_cav_needs_cavitation(a)
    if getattr(a, "physical", False):
        _solve_physical(a)
    else:
        _solve_dimensionless(a)


def _verify(a) -> None:
    if a.list:
        others = [
            opt
            for dest, opt in (
                ("quick", "--quick"),
                ("only", "--only"),
                ("solver", "--solver"),
                ("json", "--json"),
                ("out", "--out"),
            )
            if getattr(a, dest)
        ]
        if others:
            raise ValueError(
                f"--list prints the checks and runs none; {others[0]} would be ignored"
            )
    if a.solver is None:
        if _given(a, "solver_tol"):
            raise ValueError("--solver-tol applies to --solver only")
    else:
        for dest, opt in (("quick", "--quick"), ("only", "--only")):
            if getattr(a, dest):
                raise ValueError(
                    f"{opt} selects verification checks; with --solver the reference table is "
                    "run instead, so it would be ignored"
                )
    if a.no_figures and not a.out:
        raise ValueError("--no-figures applies to --out only (without --out no figure is drawn)")


_CHECKS = {"solve": _solve, "verify": _verify}


def refuse_ignored(a) -> None:
    """Raise ValueError if an option of the parsed ``a`` would be ignored (module docstring)."""
    check = _CHECKS.get(getattr(a, "command", None))
    if check is not None:
        check(a)
