"""Independent methods for the full model, to check the primary solver against.

A new solver method goes here (and into the method registry of :mod:`softlube.numerics.solve`).

bvp
    scipy's solve_bvp on the same BVP (``method="bvp"``): the tolerance rounds, the
    truncation estimate, the fixed-mesh entry point.
bvp_problem
    the problem as solve_bvp sees it: right-hand side, boundary conditions, Jacobians, forces,
    the independent collocation residual.
shooting
    the paper's RK45 shooting (``method="shooting"``, a baseline): start, rtol rounds, result.
shooting_runs
    one RK45 integration from +X to -X and the nested Newton iterations on h* and c.
fixed_mesh
    discrete solutions at a fixed discretisation (for convergence orders).
zone_residual
    the cavitation problem's zone form (DOP853 per zone) at a given (c, h*): the Newton step
    to the continuous root and its cavities (the cavitation solver's steady-state guard).
"""
