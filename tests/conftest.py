"""Shared fixtures: a registry of reference problems solved once per session."""

import pytest
from reference_problems import PANEL

import numerics as n


@pytest.fixture(scope="session")
def panel_solutions():
    return {k: n.solve(n.Params(*v), tol=1e-8) for k, v in PANEL.items()}
