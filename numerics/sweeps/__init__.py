"""Parameter sweeps: continuation along grid lines on any Executor, a resumable store.

sweep
    :func:`sweep` and its result (the grid, the lines, the executor).
store
    one JSON file per point, written atomically, keyed by the point and the settings.
"""
