"""The solvers: Newton, continuation, and the strategy that takes a model to a Solution.

newton
    damped Newton on any discrete system (knows no physics).
branch
    the continuation parameter, the bookkeeping of one solve, the shared primitives.
continuation, arclength
    natural-parameter and pseudo-arclength continuation (know no equations).
strategy
    the full solver: start, path, retries, refinement, error estimate.
truncation, non_unique
    the far-field truncation estimate; the evidence of a continuum of states.
sensitivities
    exact dQ/dtheta of a converged solution (implicit-function theorem) with error estimates.
cavitation, cavitation_arclength, semismooth
    the cavitation model's solver, its arclength in beta, its semismooth Newton and meshes.
"""
