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
    SymPy derivations: exact constants and laws.
verification
    checks of numerics against asymptotics, the paper's figures, the benchmarks.
cli
    the ``softlube`` command line.

The names a user needs first are re-exported here: :class:`Params`, :func:`solve`,
:class:`Solution`, :class:`ConvergenceError` (and its :class:`NonUniqueSolutionError`),
:func:`dry_contact`, :class:`DryContact`, :func:`sweep` (resumable parameter sweeps,
:mod:`softlube.numerics.sweeps.sweep`), :func:`fit` (contact parameters from a measured
Stribeck curve, :mod:`softlube.numerics.fit`) and the module :mod:`physical` (SI units <->
lam, alpha, beta; :mod:`softlube.numerics.physical`).

Every name is imported on first use (PEP 562), so ``import softlube`` and the command line's
``--version`` and ``--help`` load neither numpy nor the solvers.
"""

__version__ = "0.2.0"

# public name -> (submodule of this package, attribute or None for the submodule itself)
_EXPORTS = {
    "METHODS": ("numerics", "METHODS"),
    "ConvergenceError": ("numerics", "ConvergenceError"),
    "DryContact": ("numerics", "DryContact"),
    "NonUniqueSolutionError": ("numerics", "NonUniqueSolutionError"),
    "Params": ("numerics", "Params"),
    "Solution": ("numerics", "Solution"),
    "dry_contact": ("numerics", "dry_contact"),
    "solve": ("numerics", "solve"),
    "sweep": ("numerics.sweeps.sweep", "sweep"),
    "fit": ("numerics.fit", "fit"),
    "physical": ("physical", None),
    "asymptotics": ("asymptotics", None),
    "cli": ("cli", None),
    "numerics": ("numerics", None),
    "verification": ("verification", None),
}

__all__ = ["__version__", *sorted(_EXPORTS)]


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from importlib import import_module

    module, attr = _EXPORTS[name]
    value = import_module(f".{module}", __name__)
    if attr is not None:
        value = getattr(value, attr)
    globals()[name] = value  # the next access is a plain lookup
    return value


def __dir__():
    return sorted({*__all__, *(k for k in globals() if k.startswith("__"))})
