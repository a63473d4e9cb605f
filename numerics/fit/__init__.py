"""softlube.numerics.fit: contact parameters from a measured Stribeck curve.

``fit(speeds, mu, contact, fit=[...], mu_err=None, model="full")`` fits named contact values
(SI units: radius, load, viscosity, thickness, shear_modulus, poisson, amplitude,
wavelength, phase) to friction measured against speed, by weighted nonlinear least squares
with the exact sensitivities of every point, after a global stage (the landscape is not
convex), and returns a :class:`FitResult` (values, standard errors, 95% intervals,
chi2, correlations, the distinct minima found, every point against the model).

Modules: ``inputs`` (checks, identifiability), ``parametrisation`` (fit variables and the
chain rule to lam, alpha, beta, phase), ``stribeck`` (one continuation line and its
Jacobian), ``intervals`` (Jacobian and profile-likelihood intervals), ``fitting`` (the
global stage and the polish), ``result`` (the record).
"""

from .fitting import fit
from .parametrisation import COMPLIANCE_NAMES, CONTACT_NAMES
from .result import FitResult, FittedValue, Minimum

__all__ = ["COMPLIANCE_NAMES", "CONTACT_NAMES", "FitResult", "FittedValue", "Minimum", "fit"]
