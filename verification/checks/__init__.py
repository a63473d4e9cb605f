"""The verification checks, one module per topic; each registers its checks.

parity            parity in epsilon and the (beta, phase) symmetry
limits            the large-lam limits (2 pi, 3 pi/8, eps^2 coefficients)
exponents         asymptotic exponents and prefactors at large and small lam
dry_scalings      the dry contact's beta >> 1 scalings
mesh_order        measured mesh orders
agreement         method agreement and honest estimates
alpha_dependence  friction against alpha: the two-scale limit, the homogenised model
friction          friction against beta: mu(beta), its critical beta, the large-beta law,
                  the large-lam semi-analytic law
claims            the paper's claims and errata, each with a verdict
"""
