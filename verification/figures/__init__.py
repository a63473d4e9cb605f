"""The paper's figures: their data, the plots, and the run that writes both.

paper
    :func:`run_figures`: the figures (PNG, PDF or SVG) + the data behind each + an index of
    what agrees with the paper.
data, large_lambda, profiles
    the data behind the friction figures (sweeps), the large-speed figure with its
    semi-analytic law, and the profile figures.
plots, plots_friction, style
    the plot functions of the profile and dry-contact figures and of the friction figures,
    and what they share (colours, markers, axes, log ticks); matplotlib imported lazily, no
    pyplot state.
"""
