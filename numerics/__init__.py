"""softlube.numerics: solvers for the lubricated, patterned, soft contact.

Components
----------
Params, Solution, ConvergenceError   parameter and result records, solver failure
solve(params, tol, method)           full fixed-load problem (Reynolds + Winkler + load)
dry_contact(alpha, beta, phase)      the lam -> 0 dry contact, exact
forces                               drag (friction), its parts, lift; cumulative forms
far_field                            the far-field series closing the truncated domain
hermite_simpson, newton, mesh        the discretisation, Newton iteration, adaptive meshes
"""

__version__ = "0.1.0"

from .errors import ConvergenceError
from .params import Params
from .solution import Solution

__all__ = ["Params", "Solution", "ConvergenceError", "__version__"]
