"""An independent route to a cavitating steady state: pseudo-transient relaxation of the
time-dependent Elrod-Adams equation (tests only).

In the toolkit's scaling (coating sliding toward +x), at fixed load,

    d(h theta)/dt + dq/dx = 0,   q = lam h theta - h^3 p',   h = p + g(x) - c(t),
    g(x) = x^2 + (beta/2) cos(pi x/alpha + phase),
    p >= p_cav,  theta <= 1,  (p - p_cav)(1 - theta) = 0,   int p dx = 4/3 at every t,

relaxes toward a steady state (q constant = lam h*) by squeeze flow. The discretisation is
the classical mass-conserving Elrod-Adams finite-volume scheme, first order, and shares
nothing with :mod:`softlube.numerics.discretisation.cavitation_rows` but the equations: on nodes
x_0 = -X < ... < x_N = X (fixed, chosen without looking at the solution,
:func:`relaxation_nodes`: spacing d0 on |x| <= 1.3, growing linearly to 5 d0 over the next
0.4, 5 d0 out to X; with a pattern 5 d0 <= 2 alpha/10, i.e. >= 10 cells per period
everywhere), cell i = [x_{i-1/2}, x_{i+1/2}] of width V_i, face fluxes

    q_{i+1/2} = lam h_i theta_i - ((h_i + h_{i+1})/2)^3 (p_{i+1} - p_i)/(x_{i+1} - x_i)

(the Couette part upwind), the right end an outflow face q = lam h_N theta_N (the film is
cavitated there, p = p_cav = 0), theta_0 = 1 and the far-field value p_0 = lam/(3X^3) at
the inlet (p ~ -lam/(3x^3) as x -> -inf, from p' = lam (h - h*)/h^3 with h ~ x^2), the
complementarity by the Fischer-Burmeister function at every node, the load by the
trapezoidal rule plus the inlet tail lam/(6 X^2) of the same p. Each backward-Euler step
is solved by semismooth Newton (own residual and Jacobian; the Jacobian ordered node by node
is banded, bordered by the c column and the load row: two LAPACK banded solves and the
border's Schur complement); the time step grows while the film changes little. The steady
h* is the mean face flux over lam, and

    mu = (3/4) lam int [2 theta/(3h) - h*/(2h^2)] dx
         (+ the tails (3/4) [2 lam/(3X) at the inlet, lam h*/(18 X^3) in the exit cavity]),

the wall-form drag of :mod:`softlube.numerics.models.cavitation` by the trapezoidal rule. The
tails agree with the zone reference's far-field integrals (its ``left_tail`` and
``right_cavity_drag``) to 2e-5 relative at (5, 0.1, 1) and 7e-7 at (0.5, 0.1, 1).

What it shares with the Newton solver: the equations, the domain half-width
X = x_hat sqrt(max(1, |c| + |beta|/2)) with x_hat = 30 (c of the smooth solution), and the
start (the smooth beta = 0 cavitating Newton solution, lifted by |beta|/2 so that h > 0
when the pattern is on), or the relaxed state of a coarser d0 (``start``). It checks the
scheme (a different, conservative one), the solver and the branch. Its own error is first
order in d0 (the whole mesh scales with d0): measured ratios of successive changes 1.55-2.4
over d0 = 4e-3, 2e-3, 1e-3 (numerics/NOTES.md), so Richardson extrapolation applies.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import scipy.sparse as sps
from scipy.linalg import solve_banded

from softlube import numerics as n


def fixed_nodes(X: float, d0: float, xc: float = 1.3) -> np.ndarray:
    """The relaxation's nodes before 2026-12-18 (no longer used by :func:`relax`; kept for
    tests/cavitation_relaxation_inlet.py, the measurement of that scheme): d0 on |x| <= xc,
    graded to 5% of |x| beyond, d0-independent there (84-91 nodes on (-30.6, -1.3), spacing
    up to 1.5 against a pattern period 0.2)."""
    right = [xc]
    while right[-1] < X:
        right.append(
            min(X, right[-1] + max(d0, 0.05 * right[-1] * (1 - math.exp(-(right[-1] - xc) / 0.3))))
        )
    right = np.array(right)
    mid = np.linspace(-xc, xc, round(2 * xc / d0) + 1)
    return np.concatenate([-right[::-1][:-1], mid, right[1:]])


def relaxation_nodes(X: float, d0: float, xc: float = 1.3, m: float = 5.0, ell: float = 0.1):
    """The relaxation's nodes: spacing d0 on |x| <= xc, d0 min(m, 1 + (|x| - xc)/ell)
    beyond, out to |x| = X. The spacing is d0 times a fixed function of x, so halving d0
    halves it everywhere and the scheme's first-order error scales as d0 on the whole
    domain (the graded :func:`fixed_nodes` did not refine beyond xc: at (0.05, 0.1, 0) their
    c errors fell only 1.48x and 1.32x per halving, these 1.98x and 1.99x). A pattern needs
    m d0 <= 2 alpha/10 (checked by :func:`relax`)."""
    right = [xc]
    while right[-1] < X:
        right.append(min(X, right[-1] + d0 * min(m, 1.0 + (right[-1] - xc) / ell)))
    right = np.array(right)
    mid = np.linspace(-xc, xc, round(2 * xc / d0) + 1)
    return np.concatenate([-right[::-1][:-1], mid, right[1:]])


def _g(x, P: n.Params):
    return x * x + 0.5 * P.beta * np.cos(math.pi * x / P.alpha + P.phase)


def _fb(a, b):
    """The Fischer-Burmeister function a + b - sqrt(a^2 + b^2) and its partials, evaluated
    as 2ab/(a + b + r) where a + b > 0: the same function without the cancellation of a
    against b (in a cavity a = p/P_s -> 0 against b = 1 - theta ~ 1). Tried as the cure for
    the stall at (5, 0.1, 1), d0 = 2e-3 (it was not: the line search's merit was, see
    :func:`relax`); kept, as it is the same function."""
    r = np.sqrt(a * a + b * b)
    safe = np.where(r > 0, r, 1.0)
    s = a + b
    return (
        np.where(s > 0, 2.0 * a * b / np.where(s > 0, s + r, 1.0), s - r),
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
        self.p_inlet = self.lam / (3.0 * X**3)  # the far field p ~ lam/(3|x|^3) at x_0 = -X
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

    def rounding(self, z, mass_old=None, tau=None):
        """Per row, the rounding floor of :meth:`residual`: ROUNDING_ULPS machine epsilons
        times the sum of the magnitudes of the row's terms (a balance row in the far field
        carries K/dx |p| ~ 1e5 at x = 36 for a difference of 1e-5 .. 1)."""
        N = self.N
        p, th, _ = self.split(z)
        h, _, K, _, _ = self.fluxes(z)
        a = np.empty(N)  # the magnitude of the terms of q[i]
        a[:-1] = (
            self.lam * np.abs(h[:-1] * th[:-1]) + K * (np.abs(p[1:]) + np.abs(p[:-1])) / self.dx
        )
        a[-1] = self.lam * abs(h[-1] * th[-1])
        m = np.zeros(2 * N + 1)
        m[0] = abs(p[0]) + self.p_inlet
        m[1] = 1.0
        m[2 : N + 1] = a[1:] + a[:-1]
        if tau is not None:
            m[2 : N + 1] += self.V[1:] * (np.abs(h[1:] * th[1:]) + np.abs(mass_old[1:])) / tau
        m[N + 1 : 2 * N] = 1.0
        m[2 * N] = self.w @ np.abs(p) + 4.0 / 3.0
        return ROUNDING_ULPS * np.finfo(float).eps * m

    def residual(self, z, mass_old=None, tau=None, P_s=1.0, jacobian=True):
        """Rows [p_0 - lam/(3X^3), theta_0 - 1, balance_1..N, FB_1..N, load]; the balance has the
        backward-Euler term V (h theta - mass_old)/tau when tau is given."""
        N, lam = self.N, self.lam
        p, th, _ = self.split(z)
        h, hf, K, s, q = self.fluxes(z)
        r = np.empty(2 * N + 1)
        r[0] = p[0] - self.p_inlet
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


def bordered_banded_solve(J: sps.spmatrix, rhs: np.ndarray) -> np.ndarray:
    """Solve J dz = rhs for the rows and unknowns of :class:`Scheme`, reordered node by
    node ((p_i, theta_i) and rows (balance_i or inlet, FB_i or inlet)): a banded block
    A (bandwidth 2) bordered by the c column b and the load row w. One banded LU (LAPACK
    gbsv, partial pivoting) with two right-hand sides and the Schur complement of the border:
    A y1 = rhs_1, A y2 = b, dc = (w.y1 - rhs_2)/(w.y2 - J_cc), dz = y1 - dc y2.
    (scipy's sparse LU, spsolve, took 43 ms per solve at 819 nodes with the border, 89% of
    the run at (0.5, 0.1, 1), d0 = 4e-3, on the old graded nodes: 745 solves, 32 of 36 s.)"""
    N = (J.shape[0] - 1) // 2
    J = J.tocoo()
    col_new = np.where(J.col < N, 2 * J.col, np.where(J.col < 2 * N, 2 * (J.col - N) + 1, 2 * N))
    r = J.row
    row_new = np.where(
        r < 2, r, np.where(r < N + 1, 2 * (r - 1), np.where(r < 2 * N, 2 * (r - N) + 1, 2 * N))
    )
    M = 2 * N
    inner = (row_new < M) & (col_new < M)
    i, j, v = row_new[inner], col_new[inner], J.data[inner]
    lo, up = int(max(0, (i - j).max())), int(max(0, (j - i).max()))
    ab = np.zeros((lo + up + 1, M))
    np.add.at(ab, (up + i - j, j), v)
    b = np.zeros(M)
    sel = (row_new < M) & (col_new == M)
    np.add.at(b, row_new[sel], J.data[sel])
    w = np.zeros(M)
    sel = (row_new == M) & (col_new < M)
    np.add.at(w, col_new[sel], J.data[sel])
    corner = J.data[(row_new == M) & (col_new == M)].sum()
    f = np.empty(M)
    f[0:2] = rhs[0:2]
    f[2::2] = rhs[2 : N + 1]
    f[3::2] = rhs[N + 1 : 2 * N]
    y = solve_banded((lo, up), ab, np.column_stack([f, b]), check_finite=False)
    dc = (w @ y[:, 0] - rhs[2 * N]) / (w @ y[:, 1] - corner)
    dz = y[:, 0] - dc * y[:, 1]
    return np.concatenate([dz[0::2], dz[1::2], [dc]])


#: a backward-Euler step whose line search fails below this max-norm residual (plus the
#: rows' own rounding floor, :meth:`Scheme.rounding`) is converged (measured 2e-12 at
#: d0 = 2e-3 on the old graded nodes; the steady test is 1e-10)
ROUNDING_FLOOR = 1e-10
#: machine epsilons per unit of a row's term magnitudes in :meth:`Scheme.rounding`
ROUNDING_ULPS = 16.0


def relax(
    params: n.Params,
    d0: float = 1e-3,
    max_steps: int = 4000,
    tol: float = 1e-12,
    start: dict | None = None,
    far: float = 5.0,
    log=None,
):
    """Relax to a steady state; returns a dict with c, h_star, mu, the fluxes' spread
    (max - min)/(lam h*), the largest |theta h/h* - 1| in the cavities, the cavities (first
    and last cavitated node), the steps and Newton iterations taken, the nodes and the
    state (x, p, theta) for a ``start``. ConvergenceError (stage "relaxation", the worst
    steady row named) when max_steps are not enough.

    Nodes: :func:`relaxation_nodes` with spacing up to ``far`` d0, which must be
    <= 2 alpha/10 when the pattern is on (ValueError otherwise).
    ``start``: a result of an earlier call (another d0, same params), interpolated onto the
    new nodes; otherwise the smooth beta = 0 Newton solution, lifted by |beta|/2.
    ``log``: called after every step with (step, tau, max |steady residual|, accepted,
    max |step residual|)."""
    if start is not None and start["params"] != params:
        raise ValueError(f"start: a relaxed state of {params}, got one of {start['params']}")
    if params.beta != 0.0 and far * d0 > 0.2 * params.alpha * (1 + 1e-12):
        raise ValueError(
            f"d0 = {d0:g}: the far spacing far*d0 = {far * d0:g} must resolve the pattern "
            f"period 2 alpha = {2 * params.alpha:g} with >= 10 cells (far*d0 <= "
            f"{0.2 * params.alpha:g})"
        )
    smooth = n.solve(replace(params, beta=0.0), tol=1e-8, model="cavitation")
    X = 30.0 * math.sqrt(max(1.0, abs(smooth.c) + 0.5 * abs(params.beta)))
    x = relaxation_nodes(X, d0, m=far)
    S = Scheme(x, params)
    N = x.size
    if start is None:
        h0 = np.exp(np.interp(x, smooth.x, np.log(smooth.h)))
        c = smooth.c - 0.5 * abs(params.beta)
        p = np.maximum(h0 - S.g + c, 0.0)
        th = np.minimum(np.interp(x, smooth.x, smooth.theta), 1.0)
    else:
        c = start["c"]
        p = np.maximum(np.interp(x, start["x"], start["p"]), 0.0)
        th = np.minimum(np.interp(x, start["x"], start["theta"]), 1.0)
    th = np.where(p > 0, 1.0, th)
    z = np.concatenate([p, th, [c]])
    P_s = max(float(p.max()), 1e-12)
    tau = 1e-4
    steps = newton_its = refused = 0
    for steps in range(1, max_steps + 1):
        h, _, _, _, q = S.fluxes(z)
        mass_old = h * z[N : 2 * N]
        r_ss = S.residual(z, P_s=P_s, jacobian=False)[0]
        if np.all(np.abs(r_ss) <= tol + S.rounding(z)):
            break
        zt = z.copy()
        ok = False
        for _ in range(30):
            r, J = S.residual(zt, mass_old, tau, P_s)
            floor = S.rounding(zt, mass_old, tau)
            unit = 1e-13 + floor  # each row in units of its own convergence test
            merit = np.abs(r / unit).max()
            if merit <= 1.0:
                ok = True
                break
            dz = bordered_banded_solve(J, -r)
            newton_its += 1
            t = 1.0
            while True:
                zn = zt + t * dz
                hn = S.fluxes(zn)[0]
                if (
                    hn.min() > 0
                    and np.abs(S.residual(zn, mass_old, tau, P_s, False)[0] / unit).max()
                    <= (1 - 1e-4 * t) * merit
                ):
                    break
                t *= 0.5
                if t < 1e-6:
                    break
            if t < 1e-6:
                # the residual's rounding floor: at (5, 0.1, 1), d0 = 2e-3 the step's rows stop
                # at |r| ~ 2e-12 (flux differences of K/dx-sized terms), above the 1e-13 test
                # above, and the step was refused at every tau (|r_ss| stuck at 1.06e-4).
                # The merit is per row in units of its test: in the plain max-norm the far
                # inlet rows' rounding (1.5e-9 at d0 = 2e-3, lam = 5) hid the exit cavity's
                # real 1.4e-9 and every step was refused (tau fell to 3e-7)
                ok = bool(np.all(np.abs(r) <= ROUNDING_FLOOR + floor))
                break
            zt = zn
            if np.abs(dz).max() * t < 1e-14 * max(1.0, np.abs(zt).max()):
                ok = True
                break
        if log is not None:
            log(steps, tau, float(np.abs(r_ss).max()), ok, float(np.abs(r).max()))
        if not ok:
            refused += 1
            tau *= 0.3
            continue
        change = np.abs(S.fluxes(zt)[0] / h - 1.0).max()
        z = zt
        tau *= min(3.0, max(0.5, 0.3 / max(change, 1e-14)))
    else:
        r_ss = S.residual(z, P_s=P_s, jacobian=False)[0]
        k = int(np.argmax(np.abs(r_ss) / (tol + S.rounding(z))))
        kind, node = (
            ("inlet", 0)
            if k < 2
            else ("balance", k - 1)
            if k <= N
            else ("complementarity", k - N)
            if k < 2 * N
            else ("load", None)
        )
        where = "" if node is None else f" at x = {x[node]:.6g}"
        raise n.ConvergenceError(
            f"relaxation did not reach a steady state in {max_steps} steps: worst steady row "
            f"{kind}{where}, |r| = {abs(r_ss[k]):.3g} against tol {tol:g} + rounding "
            f"{S.rounding(z)[k]:.3g}; last tau {tau:.3g}",
            residual=float(np.abs(r_ss).max()),
            iterations=newton_its,
            params={"lam": params.lam, "alpha": params.alpha, "beta": params.beta, "d0": d0},
            stage="relaxation",
        )
    p, th, c = S.split(z)
    h, _, _, _, q = S.fluxes(z)
    H = float(q.mean() / params.lam)
    wall = params.lam * (2.0 * th / (3.0 * h) - H / (2.0 * h * h))
    # tails: inlet wall ~ 2 lam/(3 x^2); exit cavity wall = lam h*/(6 h^2) ~ lam h*/(6 x^4)
    mu = 0.75 * (S.w @ wall + 2.0 * params.lam / (3.0 * X) + params.lam * H / (18.0 * X**3))
    cav = th < 1 - 1e-9
    # cavitated nodes whose right face carries the Couette flux alone (p = 0 on both sides;
    # the last node of a cavity before a reformation also carries the film's pressure flux)
    pure = cav & np.concatenate([cav[1:], [True]])
    edges = np.flatnonzero(np.diff(np.concatenate([[0], cav.astype(int), [0]])))
    cavities = [
        (float(x[a]), math.inf if b == N else float(x[b - 1]))
        for a, b in zip(edges[::2], edges[1::2], strict=True)
    ]
    return {
        "c": float(c),
        "h_star": H,
        "mu": float(mu),
        "flux_spread": float((q.max() - q.min()) / (params.lam * H)),
        "theta_h_defect": float(np.abs(th[pure] * h[pure] / H - 1).max()) if pure.any() else 0.0,
        "cavities": cavities,
        "steps": steps,
        "newton_its": newton_its,
        "refused": refused,
        "nodes": N,
        "params": params,
        "x": x,
        "p": p.copy(),
        "theta": th.copy(),
    }


if __name__ == "__main__":
    # python tests/references/cavitation_relaxation.py LAM ALPHA BETA D0 [D0 ..] [--cold]
    # (each D0 after the first starts from the previous one's state unless --cold)
    import sys
    import time

    args = [a for a in sys.argv[1:] if a != "--cold"]
    lam, alpha, beta = map(float, args[:3])
    prev = None
    for d0 in map(float, args[3:]):
        t0 = time.perf_counter()
        out = relax(n.Params(lam, alpha, beta), d0=d0, start=prev)
        if "--cold" not in sys.argv:
            prev = out
        cav = ", ".join(f"({a:.4f}, {b:.4f})" for a, b in out["cavities"])
        print(
            f"d0={d0:g}  c={out['c']:.10g}  h*={out['h_star']:.10g}  mu={out['mu']:.10g}  "
            f"flux spread {out['flux_spread']:.1e}  cavity theta h/h* - 1 "
            f"{out['theta_h_defect']:.1e}  cavities {cav}  steps={out['steps']} "
            f"(newton {out['newton_its']}, refused {out['refused']})  nodes={out['nodes']}  "
            f"wall_s={time.perf_counter() - t0:.1f}",
            flush=True,
        )
