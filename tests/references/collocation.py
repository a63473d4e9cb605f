"""An independent reference for the full problem (tests only): Radau collocation on the
whole real line, mapped at its ends.

It shares nothing with softlube's solvers but the equations (it imports no softlube code):

    p' = lam (h - h*)/h^3,   h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
    p(+-inf) = 0,   int p dx = 4/3,   mu = (3/4) int lam [2/(3h) - h*/(2h^2)] dx.

Domain: no truncation and no far-field series. The line is split at x_L < 0 < x_R
(|x| ~ X1 = 40 w, w = sqrt(max(1, |c| + |beta|/2)) with the rigid estimate of c, each end
moved to a zero of sin(k x + phase) so that the leading oscillatory part of the far-field
pressure, ~ lam beta x^-6 sin(k x + phase)/k, vanishes there). Beyond, s = 1/|x| maps
|x| in [X1, inf) onto [0, 1/X1], where p(s = 0) = 0 is imposed exactly; there the pattern
is replaced by its period average, in closed form:

    <h^-2> = h0/(h0^2 - b^2)^(3/2),  <h^-3> = (2 h0^2 + b^2)/(2 (h0^2 - b^2)^(5/2)),
    <h^-1> = (h0^2 - b^2)^(-1/2),    h0 = p + x^2 - c,  b = beta/2,

which in s (S = 1 + s^2 (p - c), D = S^2 - b^2 s^4) is smooth down to s = 0:
dp/ds = +-lam [S s^2 D^(-3/2) - h* s^4 (2 S^2 + b^2 s^4)/(2 D^(5/2))]. Averaging drops the
oscillatory pressure ~ lam beta s^7/k^2 at the junction, a load error ~ lam |beta| X1^-6/k^2.

Discretisation: elements of Radau IIA collocation (degree q = 10, order 2q - 1 at the
element ends) with widths min(0.005 w in |x| < 2 w, 0.15 max(|x|, 1), alpha/2 in
|x| < 3 w and alpha beyond); the core width was measured: at lam = 0.5, alpha = 0.1,
beta = 1 (thin crest films) mu changes by 6e-6, 1.4e-8 and 2e-15 going from core 0.04,
0.02 and 0.005 to 0.004 (degree 16 at 0.01: 2e-13). Loads and drags by (q + 1)-point Gauss-Legendre on the collocation
polynomial. Newton on the whole sparse system (scipy.sparse.linalg.splu, minimum-degree
ordering on A^T + A), Jacobian by
complex-step differentiation. Path (its own, different from the solver's): the rigid film
at lam0 = max(lam, 5) with no pattern, down in lam with no pattern, then the pattern on
in beta at the target lam. Its error estimate is the change of (c, h*, mu) when every
element is made 1.5 times smaller and X1 1.5 times larger.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import splu

Q_DEGREE = 10
LOAD = 4.0 / 3.0


@dataclass(frozen=True)
class Reference:
    c: float
    h_star: float
    mu: float
    error_estimate: float  # max relative change (c vs max(|c|, h*), h*, mu) under refinement
    unknowns: int


def _radau(q):
    """Nodes 0 = t_0 < t_1 < ... < t_q = 1 (t_1.. the right Radau points), the
    differentiation matrix on them, Gauss-Legendre points/weights on [0, 1] and the
    interpolation matrix from the nodes to the Gauss points."""
    c = np.zeros(q + 1)
    c[q], c[q - 1] = 1.0, -1.0
    r = np.sort(np.polynomial.legendre.legroots(c).real)
    t = np.concatenate([[0.0], 0.5 * (r + 1.0)])
    t[-1] = 1.0
    diff = t[:, None] - t[None, :]
    np.fill_diagonal(diff, 1.0)
    w = 1.0 / np.prod(diff, axis=1)
    D = (w[None, :] / w[:, None]) / diff
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    g, gw = np.polynomial.legendre.leggauss(q + 1)
    g, gw = 0.5 * (g + 1.0), 0.5 * gw
    dg = g[:, None] - t[None, :]
    interp = np.ones((g.size, t.size))
    for j in range(t.size):
        for k in range(t.size):
            if k != j:
                interp[:, j] *= (g - t[k]) / (t[j] - t[k])
    del dg
    return t, D, g, gw, interp


class _Chain:
    """Elements along the line: left map (s = -1/x), x, right map (s = 1/x)."""

    def __init__(self, lam, alpha, beta, phase, X1, w, core, refine, q=Q_DEGREE):
        self.lam, self.alpha, self.beta, self.phase = lam, alpha, beta, phase
        self.k = math.pi / alpha
        self.q = q
        self.t, self.D, self.g, self.gw, self.interp = _radau(q)
        if beta != 0.0:  # ends at zeros of sin(k x + phase)
            xr = (math.ceil((self.k * X1 + phase) / math.pi) * math.pi - phase) / self.k
            xl = (math.floor((-self.k * X1 + phase) / math.pi) * math.pi - phase) / self.k
        else:
            xr, xl = X1, -X1
        w_c = w  # the contact scale: the core spacing applies in |x| < 2 w
        edges = [xl]
        while edges[-1] < xr:
            x = edges[-1]
            ax = abs(x)
            d = min(core * w_c if ax < 2.0 * w_c else np.inf, 0.15 * max(ax, 1.0))
            if beta != 0.0:
                d = min(d, 0.5 * alpha if ax < 3.0 * w_c else alpha)
            d /= refine
            edges.append(min(x + d, xr))
        if xr - edges[-2] < 0.3 * (edges[-1] - edges[-2]) and len(edges) > 2:
            edges.pop(-2)
        n_out = max(4, math.ceil(4 * refine))
        sl = np.linspace(0.0, 1.0 / -xl, n_out + 1)  # left map, s from 0 up to 1/|xl|
        sr = np.linspace(1.0 / xr, 0.0, n_out + 1)  # right map, s from 1/xr down to 0
        kinds, starts, widths = [], [], []
        for kind, nodes in ((0, sl), (1, edges), (2, sr)):
            for a, b in itertools.pairwise(nodes):
                kinds.append(kind), starts.append(a), widths.append(b - a)
        self.kind = np.array(kinds)
        self.start = np.array(starts)
        self.width = np.array(widths)
        E = self.kind.size
        self.E = E
        self.N = E * q  # nodes 0..N
        coord = self.start[:, None] + self.width[:, None] * self.t[None, :]
        self.coord = coord  # (E, q+1)
        self.idx = np.arange(E)[:, None] * q + np.arange(q + 1)[None, :]
        xs = np.empty(self.N + 1)
        xs[self.idx] = np.where(
            self.kind[:, None] == 1,
            coord,
            np.where(
                self.kind[:, None] == 0,
                -1.0 / np.where(coord > 0, coord, np.nan),
                1.0 / np.where(coord > 0, coord, np.nan),
            ),
        )
        xs[0], xs[-1] = -np.inf, np.inf
        self.x = xs
        self.gcoord = self.start[:, None] + self.width[:, None] * self.g[None, :]

    # -- the equations ---------------------------------------------------------------
    def _surface(self, x):
        return x * x + 0.5 * self.beta * np.cos(self.k * x + self.phase)

    def rhs(self, kind, coord, p, c, H):
        """dp/dcoord on elements of one kind (complex-safe)."""
        lam = self.lam
        if kind == 1:
            h = p + self._surface(coord) - c
            return lam * (h - H) / h**3
        s = coord
        b = 0.5 * self.beta
        S = 1.0 + s * s * (p - c)
        D = S * S - b * b * s**4
        G = lam * (S * s * s * D**-1.5 - H * s**4 * (2 * S * S + b * b * s**4) / (2 * D**2.5))
        return G if kind == 0 else -G

    def admissible(self, p, c):
        pe = p[self.idx]
        for kind in (0, 1, 2):
            m = self.kind == kind
            if kind == 1:
                if not np.all(pe[m] + self._surface(self.coord[m]) - c > 0):
                    return False
            else:
                s = self.coord[m]
                S = 1.0 + s * s * (pe[m] - c)
                if not np.all((S > 0) & (S * S - (0.5 * self.beta) ** 2 * s**4 > 0)):
                    return False
        return True

    def residual(self, z, jacobian=True):
        N, q = self.N, self.q
        p, c, H = z[: N + 1], z[N + 1], z[N + 2]
        pe = p[self.idx]  # (E, q+1)
        r = np.empty(N + 3)
        r[0] = p[0]
        r[N + 1] = p[N]
        F = np.empty((self.E, q))
        Fp = np.empty_like(F)
        Fc = np.empty_like(F)
        FH = np.empty_like(F)
        eps = 1e-30
        for kind in (0, 1, 2):
            m = self.kind == kind
            co, pp = self.coord[m][:, 1:], pe[m][:, 1:]
            F[m] = self.rhs(kind, co, pp, c, H).real
            if jacobian:
                Fp[m] = self.rhs(kind, co, pp + 1j * eps, c, H).imag / eps
                Fc[m] = self.rhs(kind, co, pp, c + 1j * eps, H).imag / eps
                FH[m] = self.rhs(kind, co, pp, c, H + 1j * eps).imag / eps
        coll = pe @ self.D[1:].T - self.width[:, None] * F  # (E, q)
        r[1 : N + 1] = coll.ravel()
        wq = self._load_weights()
        r[N + 2] = wq @ p - LOAD
        if not jacobian:
            return r, None
        rows, cols, vals = [np.array([0, N + 1])], [np.array([0, N])], [np.array([1.0, 1.0])]
        R = (self.idx[:, 1:])[:, :, None] * np.ones((1, 1, q + 1), dtype=int)
        C = self.idx[:, None, :] * np.ones((1, q, 1), dtype=int)
        V = np.broadcast_to(self.D[1:], (self.E, q, q + 1)).copy()
        jj = np.arange(q)
        V[:, jj, jj + 1] -= self.width[:, None] * Fp
        rows.append(R.ravel()), cols.append(C.ravel()), vals.append(V.ravel())
        rr = self.idx[:, 1:].ravel()
        rows += [rr, rr]
        cols += [np.full(rr.size, N + 1), np.full(rr.size, N + 2)]
        vals += [(-self.width[:, None] * Fc).ravel(), (-self.width[:, None] * FH).ravel()]
        nz = np.nonzero(wq)[0]
        rows.append(np.full(nz.size, N + 2)), cols.append(nz), vals.append(wq[nz])
        J = sps.coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(N + 3, N + 3),
        ).tocsc()
        return r, J

    def _gauss_dx(self):
        """Weights of dx at the Gauss points, shape (E, q+1)."""
        wx = np.abs(self.width)[:, None] * self.gw[None, :] * np.ones_like(self.gcoord)
        out = self.kind[:, None] != 1
        return np.where(out, wx / np.where(out, self.gcoord, 1.0) ** 2, wx)

    def _load_weights(self):
        if not hasattr(self, "_wq"):
            wdx = self._gauss_dx()  # (E, q+1 gauss)
            per_node = wdx @ self.interp  # (E, q+1 nodes)
            wq = np.zeros(self.N + 1)
            np.add.at(wq, self.idx.ravel(), per_node.ravel())
            self._wq = wq
        return self._wq

    def mu(self, z):
        N = self.N
        p, c, H = z[: N + 1], z[N + 1], z[N + 2]
        pg = p[self.idx] @ self.interp.T  # p at the Gauss points
        lam, b = self.lam, 0.5 * self.beta
        total = 0.0
        for kind in (0, 1, 2):
            m = self.kind == kind
            co, pp = self.gcoord[m], pg[m]
            wts = np.abs(self.width[m])[:, None] * self.gw[None, :]
            if kind == 1:
                h = pp + self._surface(co) - c
                f = lam * (2.0 / (3.0 * h) - H / (2.0 * h * h))
            else:
                S = 1.0 + co * co * (pp - c)
                D = S * S - b * b * co**4
                f = lam * (2.0 / (3.0 * np.sqrt(D)) - H * S * co * co / (2.0 * D**1.5))
            total += float(np.sum(wts * f))
        return 0.75 * total


def _newton(ch: _Chain, z, tol=1e-13, max_iter=30):
    r, J = ch.residual(z)
    rn = np.abs(r).max()
    for _ in range(max_iter):
        lu = splu(J, permc_spec="MMD_AT_PLUS_A")  # little fill despite the dense border
        dz = lu.solve(-r)
        dz += lu.solve(-(r + J @ dz))  # one step of iterative refinement
        if not np.all(np.isfinite(dz)):
            raise RuntimeError("non-finite Newton step")
        t = 1.0
        while True:
            zt = z + t * dz
            if ch.admissible(zt[: ch.N + 1], zt[ch.N + 1]):
                rt = ch.residual(zt, jacobian=False)[0]
                if np.abs(rt).max() <= (1 - 0.1 * t) * rn or np.abs(rt).max() < 1e-13:
                    break
            t *= 0.5
            if t < 1e-6:
                raise RuntimeError("line search failed")
        step = t * max(
            np.abs(dz[: ch.N + 1]).max() / max(np.abs(z[: ch.N + 1]).max(), 1e-300),
            abs(dz[-2]) / max(1.0, abs(z[-2])),
            abs(dz[-1]) / abs(z[-1]),
        )
        z = zt
        r, J = ch.residual(z)
        rn = np.abs(r).max()
        if t == 1.0 and step < tol:
            return z
    raise RuntimeError(f"Newton did not converge (residual {rn:.2e})")


def _rigid_guess(ch: _Chain, lam0):
    C = (math.pi * lam0 * lam0 / 128.0) ** (2.0 / 7.0)
    X = ch.x / math.sqrt(C)
    with np.errstate(invalid="ignore"):
        p = (lam0 * C**-1.5 / 6.0) * (-2.0 * X / (1.0 + X * X) ** 2)
    p[~np.isfinite(ch.x)] = 0.0
    return np.concatenate([p, [-C, 4.0 * C / 3.0]])


def _carry(z, old: _Chain, new: _Chain):
    """Interpolate p (in arctan x) from one chain onto another."""
    p = np.interp(np.arctan(new.x), np.arctan(old.x), z[: old.N + 1])
    return np.concatenate([p, z[old.N + 1 :]])


def _continue(make, z, ch, s_from, s_to, steps0):
    """Natural continuation in a scalar s (make(s) -> chain) from z at s_from to s_to."""
    s, ds = s_from, (s_to - s_from) / steps0
    while s != s_to:
        s_new = (
            s_to
            if abs(s_to - s - ds) < 1e-12 * max(1.0, abs(s_to)) or (s + ds - s_to) * ds > 0
            else s + ds
        )
        ch_new = make(s_new)
        try:
            z_new = _newton(ch_new, _carry(z, ch, ch_new), tol=1e-9)
        except RuntimeError:
            ds *= 0.5
            if abs(ds) < 1e-4 * abs(s_to - s_from):
                raise
            continue
        s, z, ch = s_new, z_new, ch_new
        ds *= 1.5
    return z, ch


def _solve(lam, alpha, beta, phase, X1, w, core, refine, guess=None, q=Q_DEGREE):
    def chain(lam_, beta_):
        return _Chain(lam_, alpha, beta_, phase, X1, w, core, refine, q)

    if guess is not None:
        ch = chain(lam, beta)
        return _newton(ch, _carry(*guess, ch)), ch
    lam0 = max(lam, 5.0)
    ch = chain(lam0, 0.0)
    z = _newton(ch, _rigid_guess(ch, lam0))
    if lam < lam0:
        z, ch = _continue(
            lambda s: chain(math.exp(s), 0.0),
            z,
            ch,
            math.log(lam0),
            math.log(lam),
            max(1, math.ceil(math.log(lam0 / lam) / math.log(2))),
        )
    if beta != 0.0:
        z, ch = _continue(
            lambda b: chain(lam, b), z, ch, 0.0, beta, max(1, math.ceil(abs(beta) / 0.5))
        )
    return _newton(ch, z), ch


def _scalars(z, ch):
    return np.array([z[ch.N + 1], z[ch.N + 2], ch.mu(z)])


def reference(
    lam: float,
    alpha: float,
    beta: float = 0.0,
    phase: float = 0.0,
    *,
    x1_hat: float = 40.0,
    core: float = 0.005,
) -> Reference:
    """(c, h*, mu) and an error estimate (change under 1.5x refinement of every element
    and 1.5x wider mapped junction X1); raises RuntimeError if Newton fails."""
    C = (math.pi * max(lam, 5.0) ** 2 / 128.0) ** (2.0 / 7.0) if lam > 5.0 else 1.0
    w = math.sqrt(max(1.0, C + 0.5 * abs(beta)))  # the contact scale (rigid estimate of c)
    z1, ch1 = _solve(lam, alpha, beta, phase, x1_hat * w, w, core, 1.0)
    q1 = _scalars(z1, ch1)
    z2, ch2 = _solve(lam, alpha, beta, phase, 1.5 * x1_hat * w, w, core, 1.5, guess=(z1, ch1))
    q2 = _scalars(z2, ch2)
    scale = np.array([max(abs(q2[0]), abs(q2[1])), abs(q2[1]), abs(q2[2])])
    err = float((np.abs(q2 - q1) / scale).max())
    return Reference(
        c=float(q2[0]), h_star=float(q2[1]), mu=float(q2[2]), error_estimate=err, unknowns=ch2.N + 3
    )


# python tests/references/collocation.py LAM ALPHA BETA PHASE [--compare]
if __name__ == "__main__":
    import sys
    import time

    t0 = time.perf_counter()
    args = [a for a in sys.argv[1:] if a != "--compare"]
    ref = reference(*map(float, args[:4]))
    print(
        f"c={ref.c!r} h*={ref.h_star!r} mu={ref.mu!r} estimate={ref.error_estimate:.2e} "
        f"unknowns={ref.unknowns} wall_s={time.perf_counter() - t0:.1f}"
    )
    if "--compare" in sys.argv:  # Newton's error and estimate against this reference
        from softlube import numerics as n
        from softlube.numerics.relative_error import relative_errors

        for tol in (1e-6, 1e-8, 1e-10):
            s = n.solve(n.Params(*map(float, args[:4])), tol=tol)
            err = relative_errors((ref.c, ref.h_star, ref.mu), s).max()
            print(
                f"newton tol {tol:g}: error {err:.2e} estimate {s.error_estimate:.2e} "
                f"ratio {err / s.error_estimate:.3f}"
            )
