"""The sweep store's key: everything that changes a point's answer is in it, so a stored
result is never served for another point or other settings.

- each of lam, alpha, beta, phase and of model, method, tol, version and every field of
  SolverSettings (nested ones too) changes the key on its own;
- a resume across every swept field at once reuses exactly the points asked before, and each
  record it serves holds the parameters asked for.
"""

import dataclasses
import itertools

import pytest

import softlube
from softlube.numerics.settings import DEFAULT_SETTINGS, SolverSettings
from softlube.numerics.sweeps import sweep as sw
from softlube.numerics.sweeps.store import key_settings, point_key, settings_digest

P = {"lam": 0.5, "alpha": 0.1, "beta": 1.0, "phase": 0.3}
S = key_settings("full", "newton", 1e-8, DEFAULT_SETTINGS)


def test_the_key_is_a_function_of_its_inputs_only():
    assert point_key(P, S) == point_key(dict(reversed(list(P.items()))), dict(S))
    assert point_key(P, S) == point_key({**P, "unused": 1.0}, S)
    assert len(point_key(P, S)) == 64


@pytest.mark.parametrize("name", list(P))
def test_each_parameter_changes_the_key(name):
    for new in (P[name] * 1.5 + 0.25, P[name] + 1e-12, -P[name] - 1.0):
        assert point_key({**P, name: new}, S) != point_key(P, S), (name, new)


@pytest.mark.parametrize(
    "name, value",
    [
        ("model", "cavitation"),
        ("method", "bvp"),
        ("tol", 1e-7),
        ("tol", 1e-8 * (1 + 2**-50)),
        ("version", "0.0.0-other"),
        ("solver_settings", settings_digest(dataclasses.replace(DEFAULT_SETTINGS, x_hat=31.0))),
    ],
)
def test_each_setting_changes_the_key(name, value):
    assert point_key(P, {**S, name: value}) != point_key(P, S)


def test_key_settings_name_every_argument_that_changes_the_answer():
    # model, method, tol and settings are sweep()'s solve arguments; the version the code
    assert set(S) == {"model", "method", "tol", "version", "solver_settings"}
    assert S["version"] == softlube.__version__
    assert key_settings("full", "newton", 1e-6, DEFAULT_SETTINGS)["tol"] == 1e-6
    assert key_settings("cavitation", "newton", 1e-8, DEFAULT_SETTINGS)["model"] == "cavitation"
    assert key_settings("full", "bvp", 1e-8, DEFAULT_SETTINGS)["method"] == "bvp"


def test_key_settings_carry_the_settings_digest():
    other = dataclasses.replace(DEFAULT_SETTINGS, x_hat=31.0)
    a = key_settings("full", "newton", 1e-8, DEFAULT_SETTINGS)["solver_settings"]
    b = key_settings("full", "newton", 1e-8, other)["solver_settings"]
    assert a == settings_digest(DEFAULT_SETTINGS) and b == settings_digest(other) and a != b


def test_a_sweep_with_other_settings_recomputes(tmp_path):
    grid = {"lam": [2.0], "alpha": [0.1], "beta": [0.0]}
    sw.sweep(grid, store=tmp_path, tol=1e-4, workers=1)
    other = dataclasses.replace(DEFAULT_SETTINGS, x_hat=31.0)
    r = sw.sweep(grid, store=tmp_path, tol=1e-4, workers=1, settings=other)
    assert (r.computed, r.reused) == (1, 0)


def _perturbed(value):
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1
    if isinstance(value, float):
        return value * 1.5 + 1e-3
    if isinstance(value, tuple):
        return (*value, value[-1] if value else 1)
    if isinstance(value, str):
        return value + "x"
    return None


def _fields(record, prefix=()):
    for f in dataclasses.fields(record):
        value = getattr(record, f.name)
        if dataclasses.is_dataclass(value):
            yield from _fields(value, (*prefix, f.name))
        else:
            yield (*prefix, f.name), value


def _replace(record, path, value):
    if len(path) == 1:
        return dataclasses.replace(record, **{path[0]: value})
    inner = getattr(record, path[0])
    return dataclasses.replace(record, **{path[0]: _replace(inner, path[1:], value)})


def test_every_solver_settings_field_changes_the_digest():
    base = settings_digest(DEFAULT_SETTINGS)
    seen = 0
    for path, value in _fields(DEFAULT_SETTINGS):
        new = _perturbed(value)
        assert new is not None, f"no perturbation for {path} = {value!r}: extend the test"
        changed = _replace(DEFAULT_SETTINGS, path, new)
        assert isinstance(changed, SolverSettings)
        assert settings_digest(changed) != base, path
        seen += 1
    assert seen >= 40  # the shared settings and the cavitation ones


GRID = {"lam": [2.0, 5.0], "alpha": [0.1, 0.3], "beta": [0.0, 0.5], "phase": [0.0, 1.0]}


def test_a_resume_across_every_swept_field_reuses_exactly_the_points_asked_before(tmp_path):
    first = sw.sweep(GRID, store=tmp_path, tol=1e-4, workers=1)
    assert (first.computed, first.reused, first.failed) == (16, 0, 0)
    bigger = {k: [*v, v[-1] + 0.25] for k, v in GRID.items()}  # one new value on every axis
    second = sw.sweep(bigger, store=tmp_path, tol=1e-4, workers=1)
    n_old, n_all = 16, 3**4
    assert (second.computed, second.reused) == (n_all - n_old, n_old)
    asked = {tuple(c) for c in itertools.product(*(bigger[k] for k in P))}
    served = {tuple(rec["params"][k] for k in P) for rec in second.records}
    assert served == {tuple(softlube.Params(*c).to_dict()[k] for k in P) for c in asked}
    old = {
        tuple(softlube.Params(*c).to_dict()[k] for k in P)
        for c in itertools.product(*(GRID[k] for k in P))
    }
    by_params = {tuple(r["params"][k] for k in P): r for r in second.records}
    first_by = {tuple(r["params"][k] for k in P): r for r in first.records}
    for pt in old:  # reused records are the very ones stored, for their own parameters
        assert by_params[pt]["key"] == first_by[pt]["key"]
        assert by_params[pt]["result"]["mu"] == first_by[pt]["result"]["mu"]
    # and a point differing from a stored one in one field only is never served from it
    for name in P:
        shifted = {k: ([v[0] + 0.125] if k == name else [v[0]]) for k, v in GRID.items()}
        r = sw.sweep(shifted, store=tmp_path, tol=1e-4, workers=1)
        assert (r.computed, r.reused) == (1, 0), name
