"""softlube verification: checks of numerics against asymptotics, and the command line.

Components
----------
cli      the ``softlube`` console script (solve, dry, constants).
"""
