"""The benchmarks behind ``softlube bench`` (benchmarks/*.py are thin wrappers of these).

suite
    runs the work-precision, scaling and stability-map benchmarks and writes them to disk.
work_precision
    wall time against true error, per method and model.
scaling
    cost per Newton step and per solve against N, and N against the parameters.
stability_map
    which method converges where over a (lam, beta) grid.
"""
