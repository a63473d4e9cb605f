"""Independent methods for the full model, to check the primary solver against.

bvp
    scipy's solve_bvp on the same BVP (``method="bvp"``).
shooting
    the paper's RK45 shooting (``method="shooting"``, a baseline).
fixed_mesh
    discrete solutions at a fixed discretisation (for convergence orders).
"""
