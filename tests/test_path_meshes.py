"""The continuation path's shortcuts (issue 9) leave the target's accuracy contract alone.

The path runs on meshes with a halved pattern floor (``settings.path_n_pattern``) and the
arclength corrector starts from a film that stays positive where the linear predictor would
close it (``arclength._positive_start``). The first test checks that the target is still
solved on meshes with the full floor (``settings.n_pattern``); the second that the start
is the predictor wherever the film keeps half its thickness and has h > 0 everywhere."""

import numpy as np
import pytest

from softlube import numerics as n
from softlube.numerics.discretisation.hermite_simpson import System, pack
from softlube.numerics.settings import DEFAULT_SETTINGS
from softlube.numerics.solvers.arclength import _positive_start


def test_target_mesh_has_the_full_pattern_floor():
    st = DEFAULT_SETTINGS
    assert st.path_n_pattern < st.n_pattern  # otherwise this test checks nothing
    P = n.Params(5.0, 0.1, 1.0)
    s = n.solve(P, tol=1e-8)
    d = np.diff(s.x)
    # where the pattern is strong against the film (|beta|/2 >= weak_pattern h at both
    # ends of an interval) the floor is 2 alpha/n_pattern; the equidistribution puts the
    # nodes no wider (measured max d/floor there 0.971 at tol 1e-8); the path's floor would
    # be 2 alpha/path_n_pattern = 2x wider
    strong = 0.5 * abs(P.beta) >= st.weak_pattern * np.minimum(s.h[:-1], s.h[1:])
    assert strong.sum() > 100
    floor = 2.0 * P.alpha / st.n_pattern
    assert d[strong].max() <= 1.01 * floor, d[strong].max() / floor


@pytest.mark.hard_regime
def test_positive_start_is_the_predictor_except_where_the_film_would_close():
    P = n.Params(0.01, 0.1, 1.0)
    x = np.linspace(-3.0, 3.0, 601)
    system = System.build(x, P)
    c = -0.6  # h = x^2 + cos(pi x/alpha)/2 + 0.6 >= 0.1
    z = pack(np.zeros(x.size), c, 0.2)
    h0 = system.mesh.g - c
    assert h0.min() > 0.09
    tz = np.zeros(z.size)
    tz[0:-1:2] = -np.exp(-(x**2))  # closes the film around x = 0
    tz[1:-1:2] = 0.3
    tz[-1] = 0.1
    for dsig in (0.01, 0.2, 1.0, 5.0):
        z_p = z + dsig * tz
        out = _positive_start(system, z, z_p)
        h1 = z_p[0:-1:2] + system.mesh.g - z_p[-1]
        h = out[0:-1:2] + system.mesh.g - out[-1]
        keep = h1 >= 0.5 * h0
        assert np.array_equal(out[0:-1:2][keep], z_p[0:-1:2][keep])
        assert out[-1] == z_p[-1] and np.array_equal(out[1:-1:2], z_p[1:-1:2])
        assert h.min() > 0.0
        # where it differs, the film is h0 exp((h1 - h0)/h0): below h0, above zero
        thin = ~keep
        assert np.allclose(h[thin], h0[thin] * np.exp((h1[thin] - h0[thin]) / h0[thin]))
        if dsig >= 1.0:
            assert thin.any() and h1.min() <= 0.0  # the predictor itself is refused
    # a small step leaves the predictor as it is (the same object)
    z_p = z + 0.01 * tz
    assert _positive_start(system, z, z_p) is z_p
