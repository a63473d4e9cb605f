"""Parameter sweeps: continuation along grid lines on any Executor, a resumable store.

sweep
    :func:`sweep` and its result (the grid, the lines, the run).
point
    one sweep task: solve a point from its neighbour's solution, failures recorded.
pool
    the executors, workers that ignore Ctrl-C and die with the sweep, stopping them.
store
    one JSON file per point, written atomically, keyed by the point and the settings.
"""
