"""Validation of Params and of solve()'s arguments: clear ValueErrors naming the parameter."""

import dataclasses
import math

import pytest

from softlube import numerics as n


def test_valid_params_are_floats():
    p = n.Params(1, 2, -3, 2)
    assert (p.lam, p.alpha, p.beta, p.phase) == (1.0, 2.0, -3.0, 2.0)
    assert isinstance(p.lam, float)
    assert p.k == pytest.approx(math.pi / 2)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(lam=0.0, alpha=0.1), "lam"),
        (dict(lam=-1.0, alpha=0.1), "lam"),
        (dict(lam=math.nan, alpha=0.1), "lam"),
        (dict(lam=math.inf, alpha=0.1), "lam"),
        (dict(lam="fast", alpha=0.1), "lam"),
        (dict(lam=1.0, alpha=0.0), "alpha"),
        (dict(lam=1.0, alpha=-0.5), "alpha"),
        (dict(lam=1.0, alpha=math.inf), "alpha"),
        (dict(lam=1.0, alpha=0.1, beta=math.nan), "beta"),
        (dict(lam=1.0, alpha=0.1, beta=math.inf), "beta"),
        (dict(lam=1.0, alpha=0.1, beta=None), "beta"),
        (dict(lam=1.0, alpha=0.1, phase=-math.inf), "phase"),
    ],
)
def test_invalid_params_name_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} must be"):
        n.Params(**kwargs)


def test_params_are_frozen():
    p = n.Params(1.0, 0.1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.lam = 2.0
    assert dataclasses.replace(p, lam=2.0).lam == 2.0


@pytest.mark.parametrize("tol", [0.0, -1e-8, 1e-14, 0.5, math.nan, "x"])
def test_solve_rejects_bad_tol(tol):
    with pytest.raises(ValueError, match=r"^tol must be"):
        n.solve(n.Params(1.0, 0.1), tol=tol)


def test_solve_rejects_bad_method():
    with pytest.raises(ValueError, match=r"^method must be one of newton, bvp"):
        n.solve(n.Params(1.0, 0.1), method="rk45")


def test_solve_rejects_non_params():
    with pytest.raises(TypeError, match="Params"):
        n.solve({"lam": 1.0})
