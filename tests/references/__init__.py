"""Independent reference solvers: test code, not installed, sharing only the equations
(and none of the code) with softlube.

collocation
    the full problem by Radau collocation on the mapped whole line (scipy's solve_ivp-free
    route): c, h*, mu to compare the Newton solver with.
relaxation
    the full problem by pseudo-transient relaxation on a fixed uniform mesh (no
    continuation): which steady state a path-free method reaches.
cavitation_zones
    the cavitation model by shooting through the Elrod-Adams zones (mesh-free, from a
    given c and h*: the film and cavity zones, the inlet match and the load).
cavitation_relaxation
    the cavitation model by a time-dependent Elrod-Adams relaxation from rest.

Tests import them as ``references.NAME`` (pytest puts tests/ on sys.path); the benchmark
scripts that use them put tests/ on sys.path themselves.
"""
