"""The solvers: Newton, continuation, and the strategy that takes a model to a Solution.

newton
    damped Newton on any discrete system (knows no physics).
branch
    the continuation parameter, the bookkeeping of one solve, the shared primitives.
continuation, arclength
    natural-parameter and pseudo-arclength continuation (know no equations).
strategy
    the one strategy every full model runs through: start, path, retries, refinement,
    error estimate -> Solution; a model supplies its hooks (where a new full model plugs in).
full_hooks
    the full model's hooks: rigid start, beta and log-lam legs, Richardson, truncation.
truncation, non_unique
    the far-field truncation estimate; the evidence of a continuum of states.
cavitation
    the cavitation model's hooks (Swift-Stieber start, target, refinement, guards).
cavitation_guards
    the guards a returned cavitation state passes: mass, fronts, the zone form (steady state).
cavitation_context, cavitation_legs, cavitation_truncation
    its fixed-parameter solves (active set, fronts, ladder); its continuation legs in beta,
    log lam and p_cav; its truncation estimate.
cavitation_arclength, semismooth
    its pseudo-arclength in beta; its semismooth Newton (the corner rule).
sensitivities
    exact dQ/dtheta of a converged solution (implicit-function theorem) with error estimates.
"""
