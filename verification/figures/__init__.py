"""The paper's figures: their data, the plots, and the run that writes both.

paper
    :func:`run_figures`: PNG + the data behind each + an index of what agrees.
data, profiles
    the data behind the friction figures (sweeps) and the profile figures.
plots
    the plot functions (matplotlib, imported lazily; no pyplot state).
"""
