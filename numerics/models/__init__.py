"""The models: the equations of each physical model, as records the solvers take.

A new model goes here: a module that builds a :class:`~.model.Model` record (its film law,
flux law, drag integrands and far-field closure), solved by the shared discretisation and
Newton.

model
    :class:`Model`, what a model hands to the discretisation, the solvers and the forces;
    the fixed load LOAD.
geometry
    the cylinder's surface g(x) and g'(x), and the smooth cylinder x^2 alone.
far_field
    the far-field (|x| -> infinity) series that close the truncated domain.
far_field_partials
    the partials of those series in (lam, alpha, beta, phase) (the sensitivities' tails).
full_sommerfeld
    Reynolds + Winkler + load balance with negative pressures kept (the default model).
homogenised
    the two-scale (alpha -> 0) period-averaged model and its model-error estimate.
cavitation
    the mass-conserving Elrod-Adams laws (p >= p_cav, theta <= 1, complementarity).
"""
