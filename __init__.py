"""softlube: lubricated sliding of soft, patterned surfaces.

A sinusoidally textured rigid cylinder pressed with a fixed load onto a thin (Winkler)
elastic coating, separated by a viscous film. In the toolkit's dimensionless variables::

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,            int p dx = 4/3,

lengths in units of ell = (3 L R K/2)^(1/3), heights in ell^2/(2R), pressure in 3L/(4 ell);
``mu`` is the rescaled friction coefficient mu 2R/ell.

Subpackages
-----------
numerics
    the equations of each model, the solvers, forces, dry contact, reference problems.
asymptotics
    SymPy derivations: exact constants and laws (imported lazily: SymPy is slow to import).
verification
    checks of numerics against asymptotics, and the ``softlube`` command line.

The names a user needs first are re-exported here: :class:`Params`, :func:`solve`,
:class:`Solution`, :class:`ConvergenceError` (and its :class:`NonUniqueSolutionError`),
:func:`dry_contact`, :class:`DryContact`, :func:`sweep` (resumable parameter sweeps,
:mod:`softlube.numerics.sweeps.sweep`), :func:`fit` (contact parameters from a measured
Stribeck curve, :mod:`softlube.numerics.fit`; imported on first use) and the module
:mod:`physical` (SI units <-> lam, alpha, beta; :mod:`softlube.numerics.physical`).
"""

__version__ = "0.2.0"

import importlib
import sys

from .numerics import (
    METHODS,
    ConvergenceError,
    DryContact,
    NonUniqueSolutionError,
    Params,
    Solution,
    dry_contact,
    physical,
    solve,
)
from .numerics.sweeps.sweep import sweep

# ``import softlube.physical`` names the same module as ``softlube.numerics.physical``
sys.modules.setdefault(f"{__name__}.physical", physical)

_LAZY = ("asymptotics", "verification")

__all__ = [
    "METHODS",
    "ConvergenceError",
    "DryContact",
    "NonUniqueSolutionError",
    "Params",
    "Solution",
    "__version__",
    "asymptotics",
    "dry_contact",
    "fit",
    "numerics",
    "physical",
    "solve",
    "sweep",
    "verification",
]


def __getattr__(name: str):
    if name in _LAZY:
        return importlib.import_module(f".{name}", __name__)
    if name == "fit":  # resolved on first use
        return importlib.import_module(".numerics.fit", __name__).fit
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
