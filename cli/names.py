"""The names the command line offers as choices, written here so that ``softlube --help`` and
``--version`` import neither numpy nor the solvers (start-up in tens of milliseconds).

Each tuple is the library's own list, in the library's order; ``tests/test_cli_startup.py``
checks that they stay equal (a new model, method, figure or benchmark suite added to the
library fails that test until it is listed here).
"""

__all__ = [
    "BENCH_SUITES",
    "FIGURES",
    "FIGURE_FORMATS",
    "FIT_MODELS",
    "FIT_NAMES",
    "METHODS",
    "MODELS",
]

#: ``softlube.solve(method=...)``: softlube.numerics.solve.METHODS
METHODS = ("newton", "bvp", "shooting")
#: ``softlube.solve(model=...)``, "auto" last
MODELS = ("full", "cavitation", "rigid", "homogenised", "dry", "auto")
#: ``softlube figures --only``: softlube.verification.figures.paper.FIGURES
FIGURES = (
    "profiles",
    "mu_lambda",
    "mu_beta",
    "film_gap",
    "dry_pressure",
    "cumulative",
    "large_lambda",
    "dry_width",
)
#: ``softlube bench --suite``: softlube.verification.bench.suite.SUITES
BENCH_SUITES = ("work-precision", "scaling", "stability")
#: every figure output's ``--format``
FIGURE_FORMATS = ("png", "pdf", "svg")
#: ``softlube fit --fit``: softlube.numerics.fit.CONTACT_NAMES
FIT_NAMES = (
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
#: ``softlube fit --model``: softlube.numerics.fit.inputs.MODELS
FIT_MODELS = ("full", "cavitation")
