"""The verification checks, one module per topic; each registers its checks.

parity, limits, exponents, mesh_order, agreement, friction, claims
    parity in epsilon and the (beta, phase) symmetry; the large-lam limits (2 pi, 3 pi/8,
    eps^2 coefficients); asymptotic exponents and prefactors; measured mesh orders;
    method agreement and honest estimates; friction against alpha and beta; the paper's
    claims and errata.
"""
