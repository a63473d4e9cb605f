"""An independent route to a cavitating steady state: pseudo-transient relaxation of the
time-dependent Elrod-Adams equation (tests only).

In the toolkit's scaling (coating sliding toward +x), at fixed load,

    d(h theta)/dt + dq/dx = 0,   q = lam h theta - h^3 p',   h = p + g(x) - c(t),
    p >= p_cav,  theta <= 1,  (p - p_cav)(1 - theta) = 0,   int p dx = 4/3 at every t,

relaxes toward a steady state (q constant = lam h*) by squeeze flow. The discretisation is
the classical mass-conserving Elrod-Adams finite-volume scheme, first order, and shares
nothing with :mod:`softlube.numerics.cavitation_discretisation` but the equations: on nodes
x_0 < ... < x_N (fixed, chosen without looking at the solution: uniform spacing d0 on
|x| < 1.3, graded outside), cell i = [x_{i-1/2}, x_{i+1/2}] of width V_i, face fluxes

    q_{i+1/2} = lam h_i theta_i - ((h_i + h_{i+1})/2)^3 (p_{i+1} - p_i)/(x_{i+1} - x_i)

(the Couette part upwind), the right end an outflow face q = lam h_N theta_N (the film is
cavitated there, p = p_cav = 0), p_0 = 0 and theta_0 = 1 at the inlet, the complementarity
by the Fischer-Burmeister function at every node, the load by the trapezoidal rule plus the
inlet tail lam/(6 X^2) of p ~ lam/(3|x|^3). Each backward-Euler step is solved by
semismooth Newton (own residual and sparse Jacobian, scipy's sparse LU); the time step
grows while the film changes little. The steady h* is the mean face flux over lam, and

    mu = (3/4) lam int [2 theta/(3h) - h*/(2h^2)] dx   (+ the inlet tail 2 lam/(3X) (3/4)),

the wall-form drag of :mod:`softlube.numerics.cavitation` by the trapezoidal rule.

What it shares with the Newton solver: the equations, the domain half-width
x_hat sqrt(max(1, |c| + |beta|/2)) with x_hat = 30, and the start (the smooth beta = 0
cavitating Newton solution, lifted by |beta|/2 so that h > 0 when the pattern is on). It
checks the scheme (a different, conservative one), the solver and the branch; its own error
is first order in d0, measured by running two spacings.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import spsolve

from softlube import numerics as n


def fixed_nodes(X: float, d0: float, xc: float = 1.3) -> np.ndarray:
    right = [xc]
    while right[-1] < X:
        right.append(
            min(X, right[-1] + max(d0, 0.05 * right[-1] * (1 - math.exp(-(right[-1] - xc) / 0.3))))
        )
    right = np.array(right)
    mid = np.linspace(-xc, xc, round(2 * xc / d0) + 1)
    return np.concatenate([-right[::-1][:-1], mid, right[1:]])


def _g(x, P: n.Params):
    return x * x + 0.5 * P.beta * np.cos(math.pi * x / P.alpha + P.phase)


def _fb(a, b):
    r = np.sqrt(a * a + b * b)
    safe = np.where(r > 0, r, 1.0)
    return (
        a + b - r,
        np.where(r > 0, 1 - a / safe, 1 - math.sqrt(0.5)),
        np.where(r > 0, 1 - b / safe, 1 - math.sqrt(0.5)),
    )


class Scheme:
    """The Elrod-Adams finite-volume rows on fixed nodes (p_cav = 0)."""

    def __init__(self, x: np.ndarray, P: n.Params):
        self.x, self.P, self.lam = x, P, P.lam
        self.g = _g(x, P)
        self.dx = np.diff(x)
        V = np.empty(x.size)
        V[1:-1] = 0.5 * (x[2:] - x[:-2])
        V[0] = 0.5 * self.dx[0]
        V[-1] = 0.5 * self.dx[-1]
        self.V = V
        self.w = V.copy()  # trapezoidal weights
        X = -x[0]
        self.load_tail = self.lam / (6.0 * X * X)
        self.N = x.size

    def split(self, z):
        N = self.N
        return z[:N], z[N : 2 * N], z[-1]

    def fluxes(self, z):
        p, th, c = self.split(z)
        h = p + self.g - c
        hf = 0.5 * (h[:-1] + h[1:])
        K = hf**3
        s = (p[1:] - p[:-1]) / self.dx
        q = np.empty(self.N)  # q[i] = flux through the right face of node i
        q[:-1] = self.lam * h[:-1] * th[:-1] - K * s
        q[-1] = self.lam * h[-1] * th[-1]
        return h, hf, K, s, q

    def residual(self, z, mass_old=None, tau=None, P_s=1.0, jacobian=True):
        """Rows [p_0, theta_0 - 1, balance_1..N, FB_1..N, load]; the balance has the
        backward-Euler term V (h theta - mass_old)/tau when tau is given."""
        N, lam = self.N, self.lam
        p, th, _ = self.split(z)
        h, hf, K, s, q = self.fluxes(z)
        r = np.empty(2 * N + 1)
        r[0] = p[0]
        r[1] = th[0] - 1.0
        bal = q[1:] - q[:-1]
        if tau is not None:
            bal = bal + self.V[1:] * (h[1:] * th[1:] - mass_old[1:]) / tau
        r[2 : N + 1] = bal
        fb, fa, fbb = _fb(p[1:] / P_s, 1.0 - th[1:])
        r[N + 1 : 2 * N] = fb
        r[2 * N] = self.w @ p + self.load_tail - 4.0 / 3.0
        if not jacobian:
            return r, None
        rows, cols, vals = [], [], []

        def add(rr, cc, vv):
            rr, cc, vv = np.broadcast_arrays(rr, cc, vv)
            rows.append(rr.ravel())
            cols.append(cc.ravel())
            vals.append(vv.ravel())

        ip, it, ic = 0, N, 2 * N  # column offsets of p, theta and c
        add(0, ip, 1.0)
        add(1, it, 1.0)
        # dq_i (i = 0..N-2): partials wrt p_i, p_{i+1}, th_i, c
        Kp = 1.5 * hf**2  # dK/dh_i = dK/dh_{i+1}
        dq_pi = lam * th[:-1] - Kp * s + K / self.dx
        dq_pj = -Kp * s - K / self.dx
        dq_ti = lam * h[:-1]
        dq_c = -lam * th[:-1] + 2.0 * Kp * s
        # last flux q_{N-1} = lam h_N th_N
        dqN = (lam * th[-1], lam * h[-1], -lam * th[-1])
        # balance row k (node k = 1..N): + q[k] - q[k-1]
        k = np.arange(1, N)
        rk = 2 + (k - 1)
        # + q[k] for k <= N-2 (interior flux), q[N-1] is the outflow
        kk = k[k <= N - 2]
        rr = 2 + (kk - 1)
        add(rr, ip + kk, dq_pi[kk])
        add(rr, ip + kk + 1, dq_pj[kk])
        add(rr, it + kk, dq_ti[kk])
        bc = np.zeros(2 * N + 1)
        bc[rr] += dq_c[kk]
        rl = 2 + (N - 2)
        add(rl, ip + N - 1, dqN[0])
        add(rl, it + N - 1, dqN[1])
        bc[rl] += dqN[2]
        # - q[k-1]
        km = k - 1
        add(rk, ip + km, -dq_pi[km])
        add(rk, ip + km + 1, -dq_pj[km])
        add(rk, it + km, -dq_ti[km])
        bc[rk] -= dq_c[km]
        if tau is not None:
            Vt = self.V[1:] / tau
            add(rk, ip + k, Vt * th[1:])
            add(rk, it + k, Vt * h[1:])
            bc[rk] -= Vt * th[1:]
        rf = N + 1 + (k - 1)
        add(rf, ip + k, fa / P_s)
        add(rf, it + k, -fbb)
        add(2 * N, ip + np.arange(N), self.w)
        bc_rows = np.nonzero(bc)[0]
        add(bc_rows, ic, bc[bc_rows])
        J = sps.csc_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(2 * N + 1, 2 * N + 1),
        )
        return r, J


#: a backward-Euler step whose line search fails below this max-norm residual is converged
#: (its rows' rounding floor, measured 2e-12 at d0 = 2e-3; the steady test is 1e-10)
ROUNDING_FLOOR = 1e-10


def relax(params: n.Params, d0: float = 1e-3, max_steps: int = 4000, tol: float = 1e-10):
    """Relax to a steady state; returns a dict with c, h_star, mu, the fluxes' spread, the
    largest complementarity violations, the steps taken. RuntimeError when max_steps are
    not enough."""
    smooth = n.solve(replace(params, beta=0.0), tol=1e-8, model="cavitation")
    X = 30.0 * math.sqrt(max(1.0, abs(smooth.c) + 0.5 * abs(params.beta)))
    x = fixed_nodes(X, d0)
    S = Scheme(x, params)
    N = x.size
    h0 = np.exp(np.interp(x, smooth.x, np.log(smooth.h)))
    c = smooth.c - 0.5 * abs(params.beta)
    p = np.maximum(h0 - S.g + c, 0.0)
    th = np.minimum(np.interp(x, smooth.x, smooth.theta), 1.0)
    th = np.where(p > 0, 1.0, th)
    z = np.concatenate([p, th, [c]])
    P_s = max(float(p.max()), 1e-12)
    tau = 1e-4
    steps = 0
    for steps in range(1, max_steps + 1):  # noqa: B007 (steps is reported)
        h, _, _, _, q = S.fluxes(z)
        mass_old = h * z[N : 2 * N]
        r_ss = S.residual(z, P_s=P_s, jacobian=False)[0]
        if np.abs(r_ss).max() < tol:
            break
        zt = z.copy()
        ok = False
        for _ in range(30):
            r, J = S.residual(zt, mass_old, tau, P_s)
            if np.abs(r).max() < 1e-13:
                ok = True
                break
            dz = spsolve(J, -r)
            t = 1.0
            while True:
                zn = zt + t * dz
                hn = S.fluxes(zn)[0]
                if (
                    hn.min() > 0
                    and np.abs(S.residual(zn, mass_old, tau, P_s, False)[0]).max()
                    <= (1 - 1e-4 * t) * np.abs(r).max()
                ):
                    break
                t *= 0.5
                if t < 1e-6:
                    break
            if t < 1e-6:
                # the residual's rounding floor: at (5, 0.1, 1), d0 = 2e-3 the step's rows stop
                # at |r| ~ 2e-12 (flux differences of K/dx-sized terms), above the 1e-13 test
                # above, and the step was refused at every tau (|r_ss| stuck at 1.06e-4)
                ok = np.abs(r).max() < ROUNDING_FLOOR
                break
            zt = zn
            if np.abs(dz).max() * t < 1e-14 * max(1.0, np.abs(zt).max()):
                ok = True
                break
        if not ok:
            tau *= 0.3
            continue
        change = np.abs(S.fluxes(zt)[0] / h - 1.0).max()
        z = zt
        tau *= min(3.0, max(0.5, 0.3 / max(change, 1e-14)))
    else:
        raise RuntimeError(f"relaxation did not reach a steady state in {max_steps} steps")
    p, th, c = S.split(z)
    h, _, _, _, q = S.fluxes(z)
    H = float(q.mean() / params.lam)
    wall = params.lam * (2.0 * th / (3.0 * h) - H / (2.0 * h * h))
    mu = 0.75 * (S.w @ wall + 2.0 * params.lam / (3.0 * X))
    cav = th < 1 - 1e-9
    return {
        "c": float(c),
        "h_star": H,
        "mu": float(mu),
        "flux_spread": float((q.max() - q.min()) / (params.lam * H)),
        "theta_h_defect": float(np.abs(th[cav] * h[cav] / H - 1).max()) if cav.any() else 0.0,
        "steps": steps,
        "nodes": N,
    }


if (
    __name__ == "__main__"
):  # python tests/cavitation_relaxation_reference.py LAM ALPHA BETA D0 [D0 ..]
    import sys
    import time

    lam, alpha, beta = map(float, sys.argv[1:4])
    for d0 in map(float, sys.argv[4:]):
        t0 = time.perf_counter()
        out = relax(n.Params(lam, alpha, beta), d0=d0)
        print(
            f"d0={d0:g}  c={out['c']:.10g}  h*={out['h_star']:.10g}  mu={out['mu']:.10g}  "
            f"flux spread {out['flux_spread']:.1e}  cavity theta h/h* - 1 "
            f"{out['theta_h_defect']:.1e}  steps={out['steps']}  nodes={out['nodes']}  "
            f"wall_s={time.perf_counter() - t0:.1f}",
            flush=True,
        )
