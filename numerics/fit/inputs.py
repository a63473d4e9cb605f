"""The fit's inputs checked before any solve: each bad input is a ValueError of one line
naming it (the data, the contact, the fitted names and their guesses, identifiability)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..physical import Contact
from .parametrisation import CONTACT_NAMES, identifiability_problem

__all__ = ["FitData", "check_inputs"]

MODELS = ("full", "cavitation")
REQUIRED = ("radius", "load", "viscosity", "thickness", "shear_modulus", "poisson")


@dataclass(frozen=True)
class FitData:
    """Checked inputs: speeds, mu, mu_err (None: unweighted), the contact values (every
    name of :data:`CONTACT_NAMES`; wavelength None for a smooth cylinder) and the names."""

    speeds: np.ndarray
    mu: np.ndarray
    mu_err: np.ndarray | None
    values: dict
    names: tuple

    @property
    def weighted(self) -> bool:
        return self.mu_err is not None


def _array(name: str, v, positive: bool) -> np.ndarray:
    try:
        a = np.asarray(v, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of numbers") from None
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name} must be a non-empty 1-d sequence of numbers, got shape {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a) | ((a <= 0) if positive else False))
    if bad.size:
        what = "finite numbers > 0" if positive else "finite numbers"
        raise ValueError(f"{name} must be {what}: {name}[{bad[0]}] = {float(a[bad[0]])!r}")
    return a


def _contact_values(contact) -> dict:
    if isinstance(contact, Contact):
        d = {k: getattr(contact, k) for k in CONTACT_NAMES}
    elif isinstance(contact, Mapping):
        unknown = [k for k in contact if k not in CONTACT_NAMES]
        if unknown:
            extra = " (the speeds are the data's)" if unknown[0] == "speed" else ""
            raise ValueError(
                f"contact: unknown name {unknown[0]!r}{extra}; the names are {', '.join(CONTACT_NAMES)}"
            )
        missing = [k for k in REQUIRED if k not in contact]
        if missing:
            raise ValueError(f"contact: {missing[0]} is missing (required: {', '.join(REQUIRED)})")
        d = {"amplitude": 0.0, "wavelength": None, "phase": 0.0, **dict(contact)}
    else:
        raise ValueError(f"contact must be a mapping of {', '.join(CONTACT_NAMES)} or a Contact")
    Contact(speed=1.0, **d)  # validates every value (ValueError naming it)
    return {k: (None if d[k] is None else float(d[k])) for k in CONTACT_NAMES}


def _names(fit, values: dict) -> tuple:
    if isinstance(fit, str):
        fit = [s.strip() for s in fit.split(",") if s.strip()]
    names = tuple(fit)
    if not names:
        raise ValueError(f"fit must name at least one of {', '.join(CONTACT_NAMES)}")
    for n in names:
        if n not in CONTACT_NAMES:
            raise ValueError(f"fit: unknown name {n!r}; the names are {', '.join(CONTACT_NAMES)}")
    dup = [n for n in names if names.count(n) > 1]
    if dup:
        raise ValueError(f"fit: {dup[0]} is named twice")
    for n in names:
        v = values[n]
        if v is None:
            raise ValueError(f"fit: {n} has no guess (give it in the contact)")
        if n == "poisson" and not 0.0 < v < 0.5:
            raise ValueError(f"fit: the poisson guess must be in (0, 0.5), got {v!r}")
        if n == "amplitude" and not v > 0.0:
            raise ValueError(f"fit: the amplitude guess must be > 0 (the pattern's b/2), got {v!r}")
    return names


def check_inputs(speeds, mu, contact, fit, mu_err, model, grid, max_starts) -> FitData:
    """Every check of the fit's inputs, in the order a user would fix them."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    if model != "full":
        raise ValueError(
            f"model {model}: the fit's Jacobian needs that model's exact sensitivities, which "
            "are implemented for model full only"
        )
    for name, v, lo in (("grid", grid, 1), ("max_starts", max_starts, 1)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ValueError(f"{name} must be an integer >= {lo}, got {v!r}")
    s = _array("speeds", speeds, positive=True)
    m = _array("mu", mu, positive=False)
    if m.size != s.size:
        raise ValueError(f"mu must have one value per speed: {m.size} values for {s.size} speeds")
    err = None
    if mu_err is not None:
        err = _array("mu_err", mu_err, positive=True)
        if err.size != s.size:
            raise ValueError(f"mu_err must have one value per speed: {err.size} for {s.size}")
    values = _contact_values(contact)
    names = _names(fit, values)
    need = len(names) + (0 if err is not None else 1)
    if s.size < need:
        raise ValueError(
            f"fewer points ({s.size}) than the fit needs ({need}: one per fitted name"
            + ("" if err is not None else ", one more to estimate the noise without mu_err")
            + ")"
        )
    if np.unique(s).size != s.size:
        raise ValueError("speeds must be distinct (average repeated measurements into mu, mu_err)")
    problem = identifiability_problem(names, values)
    if problem:
        raise ValueError(problem)
    return FitData(speeds=s, mu=m, mu_err=err, values=values, names=names)
