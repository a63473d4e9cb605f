"""softlube.numerics.fit: contact parameters from a measured Stribeck curve.

``fit(speeds, mu, contact, fit=[...], mu_err=None, model="full")`` fits named contact values
(SI units: radius, load, viscosity, thickness, shear_modulus, poisson, amplitude,
wavelength, phase) to friction measured against speed, by weighted nonlinear least squares
with the exact sensitivities of every point, after a global stage (the landscape is not
convex), and returns a :class:`FitResult` (values, standard errors, 95% intervals,
chi2, correlations, the distinct minima found, every point against the model).

Layout (each module has one job)
--------------------------------
inputs
    every check of the inputs before any solve, identifiability included.
parametrisation
    the fit variables, the chain rule to (ell/2R, lam/v, alpha, beta, phase), what a
    friction curve can separate.
stribeck
    the model of a curve: one continuation line and its exact Jacobian.
fitting
    the global stage, the local polish and the record.
intervals
    Jacobian and profile-likelihood intervals.
summary
    each fitted value with its interval, the correlations, the warnings, the points.
result
    the frozen records.
plot
    the figure of a fit on given matplotlib Axes.
"""

from .fitting import fit
from .parametrisation import COMPLIANCE_NAMES, CONTACT_NAMES
from .result import FitResult, FittedValue, Minimum

__all__ = ["COMPLIANCE_NAMES", "CONTACT_NAMES", "FitResult", "FittedValue", "Minimum", "fit"]
