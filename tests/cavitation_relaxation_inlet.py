"""Why the relaxation reference missed the patterned cavitating answer: its inlet rows.

    python tests/cavitation_relaxation_inlet.py [D0 ...]     (a measurement, not a test)

A measurement of the relaxation as it was before 2026-12-18: its graded nodes
(:func:`cavitation_relaxation_reference.fixed_nodes`) and its inlet value p_0 = 0. The
relaxation now uses nodes that resolve the pattern everywhere
(:func:`cavitation_relaxation_reference.relaxation_nodes`) and p_0 = lam/(3X^3), the fix
this measurement pointed to; "the relaxation's nodes" below are the old ones.

A hybrid of the two tests-side references at (lam, alpha, beta) = (5, 0.1, 1): the zone
reference (tests/cavitation_zone_reference.py, exact film ODE and zones) with its inlet leg
(-inf, -1.3) replaced by the relaxation's own steady finite-volume rows
(tests/cavitation_relaxation_reference.py) on the relaxation's own nodes: full film, face
flux lam h_i - ((h_i + h_{i+1})/2)^3 (p_{i+1} - p_i)/dx = lam h* (upwind Couette part),
p = p_0 at x_0 = -X, load by the trapezoidal rule + lam/(6 X^2), drag by the trapezoidal
rule + 2 lam/(3 X) (the relaxation's tails), X = 30 sqrt(max(1, |c_smooth| + |beta|/2)).
From -1.3 on, the exact ODE and zones. Printed: (c, h*, mu) of the hybrid for the
relaxation's graded nodes at each D0 (p_0 = 0 as in the relaxation, and p_0 = lam/(3X^3)),
and for uniform inlet nodes (both p_0).
"""

from __future__ import annotations

import math
import sys

import cavitation_zone_reference as Z
import numpy as np
from cavitation_relaxation_reference import fixed_nodes

XC = 1.3


def discrete_inlet(c, hs, sc, x, p0):
    """p at x[-1] = -XC, load and drag over (-inf, -XC) by the relaxation's rules."""
    lam, g = sc.lam, Z.gap(x, c, sc)
    p = np.zeros(x.size)
    p[0] = p0
    for i in range(x.size - 1):  # one face row per step, solved for p_{i+1} by Newton
        dx, hi, q = x[i + 1] - x[i], p[i] + g[i], p[i]
        for _ in range(50):
            hf = 0.5 * (hi + q + g[i + 1])
            r = lam * (hi - hs) - hf**3 * (q - p[i]) / dx
            step = r / (1.5 * hf**2 * (q - p[i]) / dx + hf**3 / dx)
            q += step
            if abs(step) < 1e-15 * max(1.0, abs(q)):
                break
        p[i + 1] = q
    h = p + g
    wall = lam * (2.0 / (3.0 * h) - hs / (2.0 * h * h))
    X = -x[0]

    def trap(f):
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))

    return p[-1], trap(p) + lam / (6 * X * X), trap(wall) + 2 * lam / (3 * X)


def hybrid_residual(c, hs, sc, x, p0, st=None):
    st = Z.Settings() if st is None else st
    m = Z.march(c, hs, sc, st)  # zones and the inlet zone's backward leg, exact
    w = math.sqrt(max(1.0, abs(c) + abs(sc.b)))
    L, S = st.x_far * w, st.s_far * w
    tail = Z.left_tail(-L, c, hs, sc, st, S)
    _, ye, _, _ = Z._integrate(sc, c, hs, st, -L, m.match_point, [tail["p"], 0, 0], False)
    load, drag = m.load - tail["load"] - ye[1], m.drag - tail["drag"] - ye[2]
    p1, l1, d1 = discrete_inlet(c, hs, sc, x, p0)
    _, ye, _, _ = Z._integrate(sc, c, hs, st, -XC, m.match_point, [p1, 0, 0], False)
    return np.array([m.p_back - ye[0], load + l1 + ye[1] - Z.LOAD]), drag + d1 + ye[2]


def solve(sc, x, p0, c=-0.7249, hs=1.2263):
    z = np.array([c, hs])
    for _ in range(20):
        R, _ = hybrid_residual(*z, sc, x, p0)
        J = np.empty((2, 2))
        for j in range(2):
            dz = np.zeros(2)
            dz[j] = 1e-7
            J[:, j] = (hybrid_residual(*(z + dz), sc, x, p0)[0] - R) / 1e-7
        step = np.linalg.solve(J, -R)
        z = z + step
        if np.abs(step).max() < 1e-11:
            break
    return z[0], z[1], 0.75 * hybrid_residual(*z, sc, x, p0)[1]


if __name__ == "__main__":
    sc = Z.Scene(5.0, 0.1, 1.0)
    X = 30.0 * math.sqrt(max(1.0, 0.5412281569 + 0.5))  # the relaxation's domain
    tail_p = sc.lam / (3 * X**3)
    cases = []
    for d0 in map(float, sys.argv[1:] or ["4e-3", "1e-3"]):
        nodes = fixed_nodes(X, d0, XC)
        cases.append((f"graded, d0={d0:g}", nodes[nodes <= -XC + 1e-12]))
    for n in (8000, 32000, 128000):
        cases.append((f"uniform, {n} nodes", np.linspace(-X, -XC, n)))
    for name, x in cases:
        for p0, p0name in ((0.0, "p_0 = 0"), (tail_p, "p_0 = lam/(3X^3)")):
            c, hs, mu = solve(sc, x, p0)
            print(f"{name} ({x.size} inlet nodes), {p0name}: c={c:.10g} h*={hs:.10g} mu={mu:.10g}")
