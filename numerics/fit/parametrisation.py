"""The fit's variables: the contact's SI names, the unconstrained variables the least squares
moves, the chain rule to the dimensionless groups, and what the model can separate.

A contact (radius R, load L, viscosity eta, coating thickness l_s, shear modulus G, Poisson
ratio nu, pattern amplitude b/2 and wavelength 2a, phase; :mod:`softlube.numerics.physical`)
enters the friction coefficient measured at speed v only through

    mu_phys(v) = s mu(lam, alpha, beta, phase),       s = ell/(2R),
    lam = 32 eta v R^2/(L ell^2),  alpha = a/ell,  beta = 2 R b/ell^2,
    ell = (3 L R K/2)^(1/3),       K = l_s (1 - 2 nu)/(2 G (1 - nu)),

so in logarithms the groups (ln s, ln(lam/v), ln alpha, ln beta, phase) are linear in
(ln R, ln L, ln eta, ln K, ln(b/2), ln(2a), phase), with the exponents of :data:`EXPONENTS`,
and l_s, G, nu enter through ln K alone (d ln K/d ln l_s = 1, d ln K/d ln G = -1,
d ln K/d nu = -2/(1 - 2 nu) + 1/(1 - nu)). A set of fitted names is identifiable only when
these columns are independent (on the rows that matter: without a pattern alpha, beta and
phase do not enter).

Fit variables u: ln(value) for the positive quantities, the logit u = ln(2 nu/(1 - 2 nu))
for nu in (0, 1/2), the phase itself.
"""

from __future__ import annotations

import math
from fractions import Fraction as Fr

import numpy as np

__all__ = [
    "COMPLIANCE_NAMES",
    "CONTACT_NAMES",
    "EXPONENTS",
    "group_jacobian",
    "groups",
    "identifiability_problem",
    "to_value",
    "to_variable",
    "value_derivative",
]

CONTACT_NAMES = (
    "radius",
    "load",
    "viscosity",
    "thickness",
    "shear_modulus",
    "poisson",
    "amplitude",
    "wavelength",
    "phase",
)
COMPLIANCE_NAMES = ("thickness", "shear_modulus", "poisson")
GROUPS = ("ln s", "ln lam/v", "ln alpha", "ln beta", "phase")
BASE = ("radius", "load", "viscosity", "compliance", "amplitude", "wavelength", "phase")
#: d(group)/d(ln base variable): rows GROUPS, columns BASE (phase: d phase/d phase = 1)
EXPONENTS = (
    (Fr(-2, 3), Fr(1, 3), 0, Fr(1, 3), 0, 0, 0),
    (Fr(4, 3), Fr(-5, 3), 1, Fr(-2, 3), 0, 0, 0),
    (Fr(-1, 3), Fr(-1, 3), 0, Fr(-1, 3), 0, 1, 0),
    (Fr(1, 3), Fr(-2, 3), 0, Fr(-2, 3), 1, 0, 0),
    (0, 0, 0, 0, 0, 0, 1),
)
_SYMBOLS = {"radius": "R", "load": "L", "viscosity": "eta", "compliance": "K"}
_SYMBOLS.update(amplitude="b/2", wavelength="2a", phase="phase")


def to_variable(name: str, value: float) -> float:
    """The fit variable u of a contact value."""
    if name == "phase":
        return float(value)
    if name == "poisson":
        return math.log(2 * value / (1 - 2 * value))
    return math.log(value)


def to_value(name: str, u: float) -> float:
    """The contact value of a fit variable u (inverse of :func:`to_variable`)."""
    if name == "phase":
        return float(u)
    if name == "poisson":
        return 0.5 / (1.0 + math.exp(-u))
    return math.exp(u)


def value_derivative(name: str, u: float) -> float:
    """d value/d u."""
    if name == "phase":
        return 1.0
    if name == "poisson":
        nu = to_value(name, u)
        return nu * (1 - 2 * nu)
    return math.exp(u)


def _base_column(name: str, values: dict) -> tuple[str, float]:
    """(base variable, d ln base/d u) of a fitted name."""
    if name in COMPLIANCE_NAMES:
        if name == "thickness":
            return "compliance", 1.0
        if name == "shear_modulus":
            return "compliance", -1.0
        nu = values["poisson"]
        return "compliance", (-2 / (1 - 2 * nu) + 1 / (1 - nu)) * nu * (1 - 2 * nu)
    return name, 1.0


def group_jacobian(names, values: dict) -> np.ndarray:
    """d(ln s, ln(lam/v), ln alpha, ln beta, phase)/d u for the fitted names, shape (5, m)."""
    E = np.array(EXPONENTS, dtype=float)
    out = np.empty((5, len(names)))
    for j, name in enumerate(names):
        base, factor = _base_column(name, values)
        out[:, j] = E[:, BASE.index(base)] * factor
    return out


def groups(values: dict) -> dict:
    """s = ell/(2R), lam/v, alpha, beta and phase of a contact's values."""
    nu = values["poisson"]
    K = values["thickness"] * (1 - 2 * nu) / (2 * values["shear_modulus"] * (1 - nu))
    R, L = values["radius"], values["load"]
    ell = (1.5 * L * R * K) ** (1 / 3)
    wl = values.get("wavelength")
    return {
        "s": ell / (2 * R),
        "lam_per_speed": 32 * values["viscosity"] * R * R / (L * ell * ell),
        "alpha": 1.0 if wl is None else 0.5 * wl / ell,
        "beta": 4 * R * values.get("amplitude", 0.0) / (ell * ell),
        "phase": values.get("phase", 0.0),
    }


def _monomial(row, columns) -> str:
    parts = []
    for e, c in zip(row, columns, strict=True):
        if e == 0:
            continue
        sym = _SYMBOLS[c]
        parts.append(sym if e == 1 else f"{sym}^({e})")
    return " ".join(parts) if parts else "1"


def identifiability_problem(names, values: dict) -> str | None:
    """Why the fitted names cannot be separated by a friction curve, naming what can be
    identified; None when they can (structurally: the exponent columns are independent)."""
    k_names = [n for n in names if n in COMPLIANCE_NAMES]
    if len(k_names) > 1:
        return (
            f"{', '.join(k_names)} cannot be fitted together: the Winkler coating enters only "
            "through its compliance K = l_s (1 - 2 nu)/(2 G (1 - nu)) (thickness l_s, "
            "shear_modulus G, poisson nu); fit one of them with the others fixed (that fits K)"
        )
    patterned = values.get("amplitude", 0.0) > 0
    if not patterned:
        bad = [n for n in names if n in ("wavelength", "phase")]
        if bad:
            return (
                f"{', '.join(bad)}: with amplitude 0 (a smooth cylinder) the pattern does not "
                "enter the friction; give the amplitude a positive guess to fit it"
            )
    rows = [0, 1, 2, 3, 4] if patterned else [0, 1]
    cols = []
    for name in names:
        base = _base_column(name, values)[0]
        cols.append(base)
    M = [[EXPONENTS[r][BASE.index(c)] for c in cols] for r in rows]
    rank = np.linalg.matrix_rank(np.array(M, dtype=float))
    if rank == len(names):
        return None
    labels_g = ("ell/(2R)", "lam/v", "alpha", "beta", "phase")
    combos = ", ".join(
        f"{labels_g[r]} ~ {_monomial(row, cols)}"
        for r, row in zip(rows, M, strict=True)
        if any(row)
    )
    labels = [("K via " + n if n in COMPLIANCE_NAMES else n) for n in names]
    return (
        f"{', '.join(labels)} cannot be separated by a friction curve: it depends on them only "
        f"through {rank} independent combination{'s' if rank != 1 else ''} of "
        f"{combos}; fit at most {rank} of them"
    )
