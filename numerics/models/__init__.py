"""The models: the equations of each physical model, as records the solvers take.

model
    :class:`Model`, what a model hands to the discretisation, the solvers and the forces.
full_sommerfeld
    Reynolds + Winkler + load balance with negative pressures kept (the default model).
far_field
    the far-field (|x| -> infinity) series that close the truncated domain.
cavitation
    the mass-conserving Elrod-Adams laws (p >= p_cav, theta <= 1, complementarity).
"""
