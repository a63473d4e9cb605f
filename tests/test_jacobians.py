"""Every Newton system's Jacobian, entry by entry, against finite differences at a resolution
that sees its smallest terms.

A comparison against the largest entry (|J - J_fd| < 1e-7 max |J|) cannot see a wrong entry
that is 1e-7 of the largest: the far-field closure's partials (x^-5 and beyond) and the
border's small entries are such entries. Here each entry is compared with Richardson-
extrapolated central differences, to 1e-6 of itself plus the differences' own error, on a
short domain (|x| <= 2.7) where the highest retained far-field terms are ~1e-4 of the tail:
a wrong coefficient in any term shows. The far-field coefficient partials (d a_n/dc,
d a_n/dh*) are checked term by term (each a_n is a polynomial in c and h*, so central
differences are exact to rounding), and the tails' partials at |x| from 2.5 out to X.
The cavitation system's entries: tests/test_cavitation_jacobian.py.
"""

import numpy as np
import pytest

from softlube import numerics as n
from softlube.numerics.discretisation.hermite_simpson import System, pack, residual_and_jacobian
from softlube.numerics.discretisation.mesh import make_mesh
from softlube.numerics.models import far_field
from softlube.numerics.models.full_sommerfeld import FULL_SOMMERFELD
from softlube.numerics.models.homogenised import HOMOGENISED

EPS = np.finfo(float).eps


def richardson_jacobian(fun, z, rel_step=1e-5):
    """(J, err): Richardson-extrapolated central differences of fun at z, column by column,
    and their error: the difference between the two step sizes plus the rounding floor
    20 eps R_i/h_j (R_i the size of row i's terms, |r_i| + sum_j |J_ij z_j|)."""
    r0 = fun(z)
    J = np.empty((r0.size, z.size))
    err = np.empty_like(J)
    steps = np.empty(z.size)
    for j in range(z.size):
        h = steps[j] = rel_step * max(1.0, abs(z[j]))
        cols = []
        for step in (h, h / 2):
            dz = np.zeros(z.size)
            dz[j] = step
            cols.append((fun(z + dz) - fun(z - dz)) / (2 * step))
        J[:, j] = (4 * cols[1] - cols[0]) / 3
        err[:, j] = np.abs(cols[1] - cols[0])
    size = np.abs(r0) + np.abs(J * z).sum(axis=1)
    return J, err + 20 * EPS * size[:, None] / steps[None, :]


def assert_entrywise(J, Jfd, err, what, rel=1e-6):
    """Each entry within rel of itself plus the differences' error; returns the ratio of the
    smallest entry the comparison resolves to the largest (how small a term it sees)."""
    bad = np.abs(J - Jfd) > rel * np.abs(Jfd) + 3 * err
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise AssertionError(
            f"{what}: {bad.sum()} entries differ, first J[{i},{j}] = {J[i, j]!r} against "
            f"differences {Jfd[i, j]!r} (their error {err[i, j]:.1e})"
        )
    resolved = np.abs(Jfd)[np.abs(Jfd) > 30 * err]
    return resolved.min() / resolved.max()


def _state(x, params, model, seed):
    rng = np.random.default_rng(seed)
    mesh = make_mesh(x, params, model)
    c, H = -0.6, 1.3
    p = 0.4 * np.exp(-x * x) + 0.02 * rng.standard_normal(x.size)
    p = np.maximum(p, -(mesh.g - c) + model.film_floor(params) + 0.3)
    z = pack(p, c, H)
    assert System(mesh, params, model).admissible(z)
    return mesh, z


@pytest.mark.parametrize(
    "params, model",
    [
        (n.Params(0.7, 0.3, 1.3, 0.4), FULL_SOMMERFELD),
        (n.Params(40.0, 0.1, 0.0, 0.0), FULL_SOMMERFELD),
        (n.Params(0.05, 0.2, -1.5, 2.0), FULL_SOMMERFELD),
        (n.Params(0.7, 0.3, 1.3, 0.4), HOMOGENISED),
        (n.Params(3.0, 0.05, -2.0, 0.0), HOMOGENISED),
    ],
    ids=["full-pattern", "full-smooth-fast", "full-strong", "homogenised", "homogenised-strong"],
)
def test_hermite_simpson_jacobian_entry_by_entry(params, model):
    x = np.sort(np.concatenate([np.linspace(-2.5, 2.7, 23), [-2.2, 0.013, 1.9]]))
    mesh, z = _state(x, params, model, 3)
    J = residual_and_jacobian(mesh, z, params, True, model)[1].to_dense()
    Jfd, err = richardson_jacobian(
        lambda q: residual_and_jacobian(mesh, q, params, False, model)[0], z
    )
    spread = assert_entrywise(J, Jfd, err, f"{model.name} at {params}")
    assert spread < 1e-4  # entries over four decades were each checked


def test_far_field_coefficient_partials_term_by_term():
    """d a_n/dc and d a_n/dh* of every retained power n: a_n is a polynomial of degree <= 3
    in (c, h*), so Richardson central differences are exact up to rounding."""
    params = n.Params(0.9, 0.3, 1.7, 0.4)
    for c, H in [(-0.4, 1.1), (0.8, 0.3), (-12.0, 15.0)]:
        a, da_dc, da_dh = far_field.pressure_coefficients(c, H, params)
        for which, partial, shift in (("c", da_dc, (1, 0)), ("h*", da_dh, (0, 1))):
            for order in a:
                step = 1e-3 * max(1.0, abs(c), abs(H))

                def an(t, order=order, shift=shift, c=c, H=H):
                    cc, hh = c + t * shift[0], H + t * shift[1]
                    return far_field.pressure_coefficients(cc, hh, params)[0][order]

                fd = (8 * (an(step) - an(-step)) - (an(2 * step) - an(-2 * step))) / (12 * step)
                want = partial.get(order, 0.0)
                tol = 1e-10 * max(1.0, abs(a[order]) / max(abs(c), abs(H), 1.0))
                assert abs(want - fd) <= tol, (which, order, c, H, want, fd)


@pytest.mark.parametrize("x", [-2.5, 2.5, 6.0, -15.0, 30.0])
def test_far_field_tail_partials_from_near_to_the_domain_end(x):
    """dp/dc, dp/dh* of the far-field pressure (the closure rows' partials) and of the load
    tail, from |x| = 2.5 (every term ~1e-4 of the tail or more) out to X = 30."""
    params = n.Params(1.3, 0.3, 1.2, 0.7)
    c, H = -0.5, 1.2
    p, dc, dh = far_field.pressure_tail(x, c, H, params)
    for got, f in (
        (dc, lambda t: far_field.pressure_tail(x, c + t, H, params)[0]),
        (dh, lambda t: far_field.pressure_tail(x, c, H + t, params)[0]),
    ):
        fd = (8 * (f(1e-3) - f(-1e-3)) - (f(2e-3) - f(-2e-3))) / (12e-3)
        assert got == pytest.approx(fd, rel=1e-9, abs=1e-14 * abs(p)), x
    lo, hi = -abs(x), abs(x) + 0.3
    W, Wc, Wh = far_field.load_tail(lo, hi, c, H, params)
    for got, f in (
        (Wc, lambda t: far_field.load_tail(lo, hi, c + t, H, params)[0]),
        (Wh, lambda t: far_field.load_tail(lo, hi, c, H + t, params)[0]),
    ):
        fd = (8 * (f(1e-3) - f(-1e-3)) - (f(2e-3) - f(-2e-3))) / (12e-3)
        assert got == pytest.approx(fd, rel=1e-9, abs=1e-14 * abs(W)), x
