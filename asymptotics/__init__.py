"""softlube.asymptotics: exact asymptotic results for the patterned soft-lubrication problem.

Components (each module has one job; all derivations are SymPy, cached, run on first call):

- ``small_deformation``: smooth cylinder, fixed-gap Lambda series. P_n, H*_n, drag
  D0 + Dlam2 Lambda^2, lift L0 + Llam2 Lambda^2 (D0 = 2 pi, L0 = 3 pi/8).
- ``averages``: closed-form period averages <(b + eps cos)^-n>.
- ``two_scale``: ahat -> 0 homogenised problem; exact eps^2, eps^4 coefficients D2, L2, D4, L4,
  and the non-expanded homogenised coefficients for |eps| < 1.
- ``finite_ahat``: D1, L1, D2 (closed forms in k = pi/ahat) and L2 (quadrature) at finite ahat;
  the ahat^2, ahat^4 coefficients of L2(ahat).
- ``large_lambda``: the fixed-load law lam^2 L/(48|c|^{7/2}) = 1, mu 2R/ell = lam D/(8|c|^{1/2});
  power laws with exact prefactors and the beta^2 and Lambda^2 corrections.
- ``dry_scaling``: dry contact at beta >> 1, alpha << 1 (continuum of parabolic patches).
- ``small_lambda``: smooth lam -> 0 leading order h*, mu and 1 - c.
- ``constants``: ``constants_table(ahat=None)``, the JSON-ready table of all of them.

Conventions: lam > 0 means the coating slides towards +x under a fixed cylinder (pressure
positive for x < 0); friction is reported positive, mu 2R/ell = (3/4) int[lam/(6h) + h p'/2] dx.
Fixed-gap variables: h = |c| H, x = |c|^{1/2} X, p = lam/(6|c|^{3/2}) P, Lambda = lam/(6|c|^{5/2}),
eps = beta/(2|c|), ahat = alpha/|c|^{1/2}.

Importing this package does not import SymPy; names are resolved lazily.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "constants_table": "constants",
    "average_inverse_power": "averages",
    "average_inverse_power_series": "averages",
    "pressure": "small_deformation",
    "flux_height": "small_deformation",
    "drag_coefficients": "small_deformation",
    "lift_coefficients": "small_deformation",
    "two_scale_coefficient": ("two_scale", "coefficient"),
    "homogenised_coefficients": "two_scale",
    "finite_ahat_numeric": "finite_ahat",
    "drag_eps1": "finite_ahat",
    "drag_eps2": "finite_ahat",
    "lift_eps1": "finite_ahat",
    "large_lambda_laws": ("large_lambda", "laws"),
    "semi_analytic_law": "large_lambda",
    "dry_scaling_laws": ("dry_scaling", "laws"),
    "dry_predictions": "dry_scaling",
    "small_lam_hstar_prefactor": ("small_lambda", "hstar_prefactor"),
    "small_lam_mu_prefactor": ("small_lambda", "mu_prefactor"),
    "small_lam_gap_prefactor": ("small_lambda", "gap_prefactor"),
}
_MODULES = (
    "averages",
    "small_deformation",
    "two_scale",
    "finite_ahat",
    "large_lambda",
    "dry_scaling",
    "small_lambda",
    "constants",
)

__all__ = sorted(_EXPORTS) + list(_MODULES)


def __getattr__(name: str):
    if name in _MODULES:
        return importlib.import_module(f".{name}", __name__)
    if name in _EXPORTS:
        target = _EXPORTS[name]
        mod, attr = target if isinstance(target, tuple) else (target, name)
        return getattr(importlib.import_module(f".{mod}", __name__), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
