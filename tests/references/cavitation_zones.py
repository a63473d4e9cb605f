"""A third, independent route to the steady cavitating (Elrod-Adams) solution: shooting
through its zones (tests only; numpy, scipy and the equations, no softlube solver code).

The problem, in the toolkit's scaling (coating sliding toward +x, p_cav = 0)::

    lam h theta - h^3 p' = lam h*   (one flux everywhere),
    h = p + g(x),   g(x) = s(x) - c,   s(x) = x^2 + (beta/2) cos(pi x/alpha + phase),
    full film: theta = 1, p >= 0;   cavity: p = 0, theta <= 1;
    p(-inf) = 0 (flooded inlet),   int p dx = 4/3.

Consequences used here (each derived from the conditions above):

* in a full film p' = lam (h - h*)/h^3; in a cavity p = 0, theta = h*/g, so g >= h* there;
* rupture (film -> cavity, going in +x) at r: p = 0 and p'(r-) = 0 (p >= 0 on the left
  needs p' <= 0, theta = h*/g <= 1 on the right needs g(r) >= h*, and the film's flux
  gives p' = lam (g - h*)/g^3): the Swift-Stieber condition g(r) = h*;
* reformation (cavity -> film) at f: p = 0, theta jumps to 1, flux continuity is
  automatic with the one h*; there p'(f+) = lam (g(f) - h*)/g(f)^3 >= 0;
* the exit cavity reaches +inf (the full-film far field p ~ -lam/(3x^3) < 0 is not
  allowed), so the last rupture r_1 is the largest root of g = h*.

So for given (c, h*) the zones follow by marching in -x: from a rupture r (p = p' = 0)
integrate the film equation backward until p returns to 0 at a reformation f; the cavity
to its left ends at the largest root r' < f of g = h* (an up-crossing, where the next film
zone ruptures); and so on, until a film zone reaches the inlet. The inlet zone is matched
at x_m = the leftmost root of g = h* (the inlet meniscus, where h ~ h* .. 1.5 h*): backward
from its rupture point (stable where h < 1.5 h*, d(p')/dp = lam (3h* - 2h)/h^4 > 0) and
forward from x_L = -L (stable where h > 1.5 h*), starting at the far-field value

    p(x_L) = int_{-inf}^{x_L} lam (g - h*)/g^3 dt - lam^2/(12 L^8) + ...,

the quadrature done over the true, patterned g (Gauss-Legendre panels of half a pattern
period out to |t| = S, the period-averaged series beyond), the last term the first
correction for p in h = g + p (p ~ lam/(3|t|^3); :func:`left_tail` carries it to
O(lam^2 L^-10) and the p^2 term: measured 1e-11 relative at L = 20, 5e-9 at L = 10). The two unknowns (c, h*) solve

    p_backward(x_m) - p_forward(x_m) = 0,   int p dx - 4/3 = 0

by Newton with a finite-difference Jacobian (each residual: one DOP853 integration per
zone, tolerances rtol = 1e-13, atol = 1e-15, reformation points as solve_ivp events).
Drag as the toolkit's cavitation model reports it (wall form; in a cavity the Couette
shear acts on the liquid fraction theta):

    D = lam int [2 theta/(3h) - h*/(2h^2)] dx   (= lam h*/(6 g^2) in a cavity),
    mu = 3 D/4,

film zones integrated with the pressure, cavities and tails by Gauss-Legendre panels.

Its error estimate (:func:`reference`) is the largest relative change of (c, h*, mu) when
the tolerances are loosened 10x, the far point L is moved 1.5x out, the quadrature panels
are halved, and the match point moves 0.2 into the inlet: the method has no mesh, so these
are its only knobs.

Reliability: the only unstable legs would be backward integration through the inlet
meniscus and forward through the contact; the two-sided match avoids both
(:func:`amplification` measures every leg). It needs a starting guess near the answer
(Newton in two unknowns; :func:`continuation` in beta supplies one) and it follows one
branch: the march is deterministic in (c, h*), so the zones are whatever that root has.

Measured (``nice -n 10 python tests/references/cavitation_zones.py LAM ALPHA BETA C0 H0
[BETA_FROM STEPS]``, load 1-2.4 on 2 cores; values in the table, estimate = max relative
change over the variants):

| lam, alpha, beta | c | h* | mu | est | cavities | s |
|---|---|---|---|---|---|---|
| 5, 0.1, 0 | -0.541228147534 | 1.291047495 | 2.65412892133 | 2.7e-13 | (0.865921, inf) | 1.2 |
| 100, 0.1, 0 | -15.3030387336 | 18.8970677088 | 13.0491990644 | 5.2e-14 | (1.895792, inf) | 2.3 |
| 0.5, 0.1, 0 | 0.641862709813 | 0.270456499749 | 0.744298152607 | 6.3e-14 | (0.955154, inf) | 2.9 |
| 0.05, 0.1, 0 | 0.912231166902 | 0.0704404704554 | 0.219622599695 | 2.7e-14 | (0.991298, inf) | 7.0 |
| 0.001, 0.1, 0 | 0.990207320985 | 0.00891514067683 | 0.0295662196077 | 3.1e-13 | (0.999561, inf) | 43 |
| 5, 0.1, 1 | -0.724907131233 | 1.22634506784 | 2.70926983413 | 9.2e-13 | (0.746444, 0.802961), (0.924951, inf) | 9-12 |
| 5, 0.1, 4 | -1.88087397666 | 0.854398823162 | 2.73521423338 | 7.3e-13 | (0.721837, 0.843588), (0.912053, inf) | 95 (beta path 1 -> 4) |
| 0.5, 0.1, 1 | 0.371680311324 | 0.165258088393 | 0.859659463678 | 2.5e-12 | (0.927602, inf) | 62 (beta path 0 -> 1) |
| 0.05, 0.1, 1 | 0.665235587725 | 0.0267864938478 | 0.29078144242 | 2.3e-13 | (0.937772, inf) | 496 (beta path 0 -> 1, 16 steps) |

Smooth rows against the cavitation model's table (numerics/NOTES.md, tol 1e-6): c, h*, mu
agree to 1.9e-10 .. 2.8e-8 (lam = 1e4: 4.7e-9, 3.9e-9, 2.4e-9), within Newton's estimates.
Large lam against the exact Swift-Stieber limit with its O(Lambda0) correction: remainders
1.26e-4, 1.29e-7, 1.29e-10 at lam = 1e2, 1e3, 1e4 (the predicted lam^-3). (5, 0.1, 1): the
model (main at 3f2a364, tol 1e-6, 19 s) is 2.8e-7, 1.9e-7, 1.3e-7 off in c, h*, mu (its
estimate 4.1e-7); the relaxation as it then was (graded far nodes, p_0 = 0; c = -0.7431 ..
-0.7475) was 2.5-3.1% off: its graded inlet rows alone reproduce that
(tests/cavitation_relaxation_inlet.py); on its present nodes it converges at first order to
this reference (tests/test_cavitation_relaxation.py). Leg amplification
(largest growth of a perturbation of p along any integrated leg): 1.0-1.02 at lam = 5,
1.9 at (0.5, 0.1, 1), 9.7 at (0.05, 0.1, 1), 12 at (0.001, 0.1, 0); one-sided backward
shooting through the whole inlet would have faced 1.2, 3.0, 12.5 and 21: the meniscus
instability is mild at every lam measured, so the method is not limited by it there (the
cost grows at small lam: stiffer film ODE, 43 s at lam = 1e-3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from softlube.numerics.errors import ConvergenceError

LOAD = 4.0 / 3.0


@dataclass(frozen=True)
class Scene:
    """(lam, alpha, beta, phase) of h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c."""

    lam: float
    alpha: float
    beta: float
    phase: float = 0.0

    def __post_init__(self):
        for name in ("lam", "alpha", "beta", "phase"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ValueError(f"{name} must be a finite number, got {v!r}")
        if self.lam <= 0.0:
            raise ValueError(f"lam must be > 0, got {self.lam!r}")
        if self.alpha <= 0.0:
            raise ValueError(f"alpha must be > 0, got {self.alpha!r}")

    @property
    def k(self) -> float:
        return math.pi / self.alpha

    @property
    def b(self) -> float:
        return 0.5 * self.beta


@dataclass(frozen=True)
class Settings:
    """Knobs of the reference: ODE tolerances, the far point L = x_far w
    (w = sqrt(max(1, |c| + |beta|/2))), the quadrature's outer end S = s_far w, the
    quadrature panel (half a pattern period, at most ``panel_max``) and its nodes, the
    match point's shift from the leftmost root of g = h* (the answer must not depend on it),
    Newton."""

    rtol: float = 1e-13
    atol: float = 1e-15
    x_far: float = 20.0
    s_far: float = 600.0
    panel_max: float = 0.5
    panel_split: int = 1
    nodes: int = 16
    match_shift: float = 0.0
    newton_tol: float = 1e-12
    max_iterations: int = 40


@dataclass(frozen=True)
class ZoneSolution:
    """A converged zone solution: c, h*, mu, the cavities (x0, x1) and film zones."""

    scene: Scene
    c: float
    h_star: float
    mu: float
    drag: float
    load: float
    cavities: tuple
    films: tuple
    match_point: float
    residual: tuple
    iterations: int
    settings: Settings = field(default_factory=Settings)


@dataclass(frozen=True)
class Reference:
    """The best solution and its error estimate (max relative change over the variants,
    per quantity and overall)."""

    solution: ZoneSolution
    error_c: float
    error_h_star: float
    error_mu: float
    variants: tuple

    @property
    def error_estimate(self) -> float:
        return max(self.error_c, self.error_h_star, self.error_mu)


# ---------------------------------------------------------------------------- surface
def gap(x, c: float, sc: Scene):
    """g(x) = x^2 + (beta/2) cos(k x + phase) - c (the film height where p = 0)."""
    x = np.asarray(x, dtype=float)
    return x * x + sc.b * np.cos(sc.k * x + sc.phase) - c


def gap_roots(c: float, h_star: float, sc: Scene) -> tuple[list[float], list[int]]:
    """All roots of g(x) = h* (sorted) and the sign of g' there (+1 up-crossing).

    g - h* > 0 for x^2 > c + h* + |beta|/2; that interval is sampled at 1/64 of a pattern
    period and every sign change refined by brentq (a pair of roots closer than the
    sampling, i.e. a near-tangency, can be missed: it is a degenerate zone either way)."""
    R2 = c + h_star + abs(sc.b)
    if R2 <= 0.0:
        return [], []
    R = math.sqrt(R2) + 1e-9
    step = min(2.0 * sc.alpha / 64.0, R / 64.0) if sc.beta != 0.0 else R / 256.0
    n = max(math.ceil(2.0 * R / step), 16)
    x = np.linspace(-R, R, n + 1)
    f = gap(x, c, sc) - h_star
    roots, dirs = [], []
    fun = lambda t: float(gap(t, c, sc)) - h_star  # noqa: E731
    for i in np.nonzero(np.sign(f[:-1]) != np.sign(f[1:]))[0]:
        if f[i] == 0.0:
            t = x[i]
        else:
            t = brentq(fun, x[i], x[i + 1], xtol=1e-15, rtol=1e-15, maxiter=200)
        roots.append(float(t))
        dirs.append(1 if f[i + 1] > f[i] else -1)
    # a root exactly on a sample is found twice (both neighbouring cells)
    out_r, out_d = [], []
    for t, d in zip(roots, dirs, strict=False):
        if out_r and abs(t - out_r[-1]) < 1e-13:
            continue
        out_r.append(t)
        out_d.append(d)
    return out_r, out_d


# ---------------------------------------------------------------------------- quadrature
def _panels(a: float, b: float, width: float, nodes: int):
    """Gauss-Legendre nodes and weights on [a, b] split into equal panels <= width."""
    m = max(math.ceil((b - a) / width), 1)
    t, w = np.polynomial.legendre.leggauss(nodes)
    edges = np.linspace(a, b, m + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[:-1] + edges[1:])
    x = (mid[:, None] + half[:, None] * t[None, :]).ravel()
    wt = (half[:, None] * w[None, :]).ravel()
    return x, wt


def _panel_width(sc: Scene, st: Settings) -> float:
    base = min(sc.alpha, st.panel_max) if sc.beta != 0.0 else st.panel_max
    return base / st.panel_split


def left_tail(X: float, c: float, h_star: float, sc: Scene, st: Settings, S: float) -> dict:
    """Integrals over (-inf, X), X = -L < 0, of the inlet film: p(X), int p dt and the
    wall-form drag, with p(t) small: h = g + p, linearised in p about p = 0 with
    p ~ lam/(3|t|^3) in the correction terms.

    Quadrature over (-S, X) on the true (patterned) g; beyond -S the period-averaged
    series of 1/g, 1/g^2, 1/g^3 (terms to t^-8; the oscillatory remainder is
    O(lam beta/(k S^5))), all closed form."""
    lam, b2 = sc.lam, sc.b * sc.b
    L = -X
    x, w = _panels(-S, X, _panel_width(sc, st), st.nodes)
    g = gap(x, c, sc)
    F0 = lam * (g - h_star) / g**3
    D0 = lam * (2.0 / (3.0 * g) - h_star / (2.0 * g * g))
    p_q = float(np.dot(w, F0))
    W_q = float(np.dot(w, (X - x) * F0))
    D_q = float(np.dot(w, D0))
    # beyond -S: mean F0 = lam [t^-4 + (2c - h*) t^-6 + (3c^2 + 3b^2/2 - 3 c h*) t^-8]
    fco = {4: 1.0, 6: 2.0 * c - h_star, 8: 3.0 * c * c + 1.5 * b2 - 3.0 * c * h_star}
    # mean 2/(3g) - h*/(2g^2) = (2/3)(t^-2 + c t^-4 + (c^2 + b^2/2) t^-6)
    #                          - (h*/2)(t^-4 + 2c t^-6)
    dco = {
        2: 2.0 / 3.0,
        4: 2.0 * c / 3.0 - 0.5 * h_star,
        6: 2.0 * (c * c + 0.5 * b2) / 3.0 - c * h_star,
    }
    p_t = lam * sum(a * S ** (1 - m) / (m - 1) for m, a in fco.items())
    W_t = lam * sum(
        a * (S ** (2 - m) / (m - 2) - L * S ** (1 - m) / (m - 1)) for m, a in fco.items()
    )
    D_t = lam * sum(a * S ** (1 - m) / (m - 1) for m, a in dco.items())
    # corrections for p in h = g + p (p small), with p ~ lam [|t|^-3/3 + (2c - h*)|t|^-5/5]
    # and the expansions F_h = lam [-2 t^-6 - (6c - 3h*) t^-8], F_hh = 6 lam t^-8,
    # D_h = lam [-(2/3) t^-4 + (h* - 4c/3) t^-6], D_hh = (4/3) lam t^-6:
    # F_h p + F_hh p^2/2 = lam^2 [-(2/3) s^-9 - (7/5)(2c - h*) s^-11] + lam^3 s^-14/3,
    # D_h p + D_hh p^2/2 = lam^2 [-(2/9) s^-7 + (7h*/15 - 32c/45) s^-9] + 2 lam^3 s^-12/27
    a1, a2 = 2.0 * c - h_star, 7.0 * h_star / 15.0 - 32.0 * c / 45.0
    l2, l3 = lam * lam, lam**3
    p_c = -l2 * (1.0 / (12.0 * L**8) + 7.0 * a1 / (50.0 * L**10)) + l3 / (39.0 * L**13)
    W_c = -l2 * (1.0 / (84.0 * L**7) + 7.0 * a1 / (450.0 * L**9)) + l3 / (468.0 * L**12)
    D_c = l2 * (-1.0 / (27.0 * L**6) + a2 / (8.0 * L**8)) + 2.0 * l3 / (297.0 * L**11)
    return {"p": p_q + p_t + p_c, "load": W_q + W_t + W_c, "drag": D_q + D_t + D_c}


def cavity_drag(x0: float, x1: float, c: float, h_star: float, sc: Scene, st: Settings) -> float:
    """lam h*/6 int_{x0}^{x1} dx/g^2 (the wall drag of a cavity, theta = h*/g), by panels."""
    if x1 <= x0:
        return 0.0
    # panels <= half a pattern period and <= sqrt(g/G)/4, G = 1 + |beta| k^2/4 >= |g''|/2
    # (1/g^2 has its complex poles about sqrt(2 g/|g''|) away where g is small: next to
    # a rupture point, or over a pattern trough that nearly touches h*)
    width = _panel_width(sc, st)
    G = 1.0 + abs(sc.b) * sc.k**2 / 2.0
    edges = [x0]
    while edges[-1] < x1:
        ge = max(float(gap(edges[-1], c, sc)), h_star)
        edges.append(min(x1, edges[-1] + min(width, 0.25 * math.sqrt(ge / G) / st.panel_split)))
    t, wq = np.polynomial.legendre.leggauss(st.nodes)
    e = np.array(edges)
    half, mid = 0.5 * np.diff(e), 0.5 * (e[:-1] + e[1:])
    x = (mid[:, None] + half[:, None] * t[None, :]).ravel()
    w = (half[:, None] * wq[None, :]).ravel()
    g = gap(x, c, sc)
    return sc.lam * h_star / 6.0 * float(np.dot(w, 1.0 / (g * g)))


def right_cavity_drag(x0: float, c: float, h_star: float, sc: Scene, st: Settings, S: float):
    """lam h*/6 int_{x0}^{inf} dx/g^2: panels to S, the averaged series beyond."""
    tail = S**-3 / 3.0 + 2.0 * c * S**-5 / 5.0 + 3.0 * (c * c + 0.5 * sc.b**2) * S**-7 / 7.0
    return cavity_drag(x0, S, c, h_star, sc, st) + sc.lam * h_star / 6.0 * tail


# ---------------------------------------------------------------------------- film ODE
class _Invalid(Exception):
    """(c, h*) gives no admissible zone structure (or h reaches 0): not a residual."""


def _rhs(sc: Scene, c: float, h_star: float):
    lam, b, k, ph = sc.lam, sc.b, sc.k, sc.phase

    def f(x, y):
        p = y[0]
        h = p + x * x + b * math.cos(k * x + ph) - c
        ih = 1.0 / h
        return [lam * (h - h_star) * ih * ih * ih, p, lam * ih * (2.0 / 3.0 - 0.5 * h_star * ih)]

    def thin(x, y):  # h -> 0: the trial (c, h*) is far off
        return y[0] + x * x + b * math.cos(k * x + ph) - c - 1e-3 * h_star

    thin.terminal = True
    return f, thin


def _integrate(sc, c, h_star, st, x0, x1, y0, reform: bool, dense=False):
    f, thin = _rhs(sc, c, h_star)
    events = [thin]
    if reform:

        def zero(x, y):
            return y[0]

        zero.terminal = True
        zero.direction = -1.0
        events.append(zero)
    sol = solve_ivp(
        f,
        (x0, x1),
        y0,
        method="DOP853",
        rtol=st.rtol,
        atol=st.atol,
        events=events,
        dense_output=dense,
    )
    if sol.status < 0:
        raise _Invalid(f"ODE failed: {sol.message}")
    if sol.t_events[0].size:
        raise _Invalid("film height reached 0")
    hit = reform and sol.t_events[1].size > 0
    if hit:
        xe, ye = float(sol.t_events[1][0]), sol.y_events[1][0]
    else:
        xe, ye = float(sol.t[-1]), sol.y[:, -1]
    return xe, np.array(ye, dtype=float), hit, sol


@dataclass
class _March:
    match_point: float
    p_back: float
    p_fwd: float
    load: float
    drag: float
    cavities: list
    films: list
    segments: list  # (x_from, x_to, OdeSolution) when dense


def march(c: float, h_star: float, sc: Scene, st: Settings, dense: bool = False) -> _March:
    """The zones of (c, h*) and the two residual pieces (see the module docstring)."""
    if not (h_star > 0.0):
        raise _Invalid("h* <= 0")
    roots, dirs = gap_roots(c, h_star, sc)
    if len(roots) < 2 or dirs[-1] != 1 or dirs[0] != -1:
        raise _Invalid("g = h* has no contact (needs a down- and an up-crossing)")
    xm = roots[0] + st.match_shift
    w = math.sqrt(max(1.0, abs(c) + abs(sc.b)))
    L, S = st.x_far * w, st.s_far * w
    r = roots[-1]
    cavities = [(r, math.inf)]
    films = []
    segments = []
    drag = right_cavity_drag(r, c, h_star, sc, st, S)
    load = 0.0
    while True:
        xe, ye, hit, sol = _integrate(sc, c, h_star, st, r, xm, [0.0, 0.0, 0.0], True, dense)
        load -= ye[1]
        drag -= ye[2]
        if dense:
            segments.append((xe, r, sol.sol))
        if not hit:
            films.append((-math.inf, r))
            p_back = float(ye[0])
            break
        f = xe
        films.append((f, r))
        below = [(t, d) for t, d in zip(roots, dirs, strict=False) if t < f - 1e-14]
        if not below or below[-1][1] != 1:
            raise _Invalid(f"reformation at {f:.6g} with no rupture point to its left")
        r = below[-1][0]
        cavities.append((r, f))
        drag += cavity_drag(r, f, c, h_star, sc, st)
    tail = left_tail(-L, c, h_star, sc, st, S)
    xe, ye, _, sol = _integrate(sc, c, h_star, st, -L, xm, [tail["p"], 0.0, 0.0], False, dense)
    if dense:
        segments.append((-L, xm, sol.sol))
    load += tail["load"] + ye[1]
    drag += tail["drag"] + ye[2]
    return _March(
        match_point=xm,
        p_back=p_back,
        p_fwd=float(ye[0]),
        load=load,
        drag=drag,
        cavities=sorted(cavities),
        films=sorted(films),
        segments=segments,
    )


def residual(c: float, h_star: float, sc: Scene, st: Settings) -> np.ndarray:
    m = march(c, h_star, sc, st)
    return np.array([m.p_back - m.p_fwd, m.load - LOAD])


def solve_zones(sc: Scene, c0: float, h0: float, st: Settings = Settings()) -> ZoneSolution:
    """Newton on (c, h*) from the guess (c0, h0); finite-difference Jacobian, backtracking
    on |R| (also when a trial point has no admissible zone structure).

    Raises ConvergenceError when it does not converge to ``st.newton_tol``."""
    z = np.array([c0, h0], dtype=float)
    try:
        R = residual(*z, sc, st)
    except _Invalid as e:
        raise ConvergenceError(
            f"zone reference: the starting guess (c, h*) = ({c0}, {h0}) is not admissible: {e}",
            params=sc.__dict__,
            stage="zone reference start",
        ) from None
    for it in range(1, st.max_iterations + 1):
        J = np.empty((2, 2))
        for j in range(2):
            dz = np.zeros(2)
            dz[j] = 1e-7 * max(1.0, abs(z[j]))
            try:
                J[:, j] = (residual(*(z + dz), sc, st) - residual(*(z - dz), sc, st)) / (2 * dz[j])
            except _Invalid:  # one side has no admissible zones: a one-sided difference
                try:
                    J[:, j] = (residual(*(z + dz), sc, st) - R) / dz[j]
                except _Invalid:
                    try:
                        J[:, j] = (R - residual(*(z - dz), sc, st)) / dz[j]
                    except _Invalid as e:
                        raise ConvergenceError(
                            f"zone reference: no admissible zones next to {tuple(z)}: {e}",
                            residual=float(np.abs(R).max()),
                            iterations=it,
                            params=sc.__dict__,
                            stage="zone reference Jacobian",
                        ) from None
        step = np.linalg.solve(J, -R)
        t = 1.0
        while True:
            try:
                Rn = residual(*(z + t * step), sc, st)
                if np.linalg.norm(Rn) < np.linalg.norm(R) or t < 1e-3 or np.linalg.norm(R) < 1e-13:
                    break
            except _Invalid:
                pass
            t *= 0.5
            if t < 1e-4:
                raise ConvergenceError(
                    "zone reference: line search failed",
                    residual=float(np.abs(R).max()),
                    iterations=it,
                    params=sc.__dict__,
                    stage="zone reference Newton",
                )
        z = z + t * step
        R = Rn
        size = float(np.abs(t * step).max() / max(1.0, abs(z[0]), z[1]))
        if size < st.newton_tol and t == 1.0:
            m = march(*z, sc, st)
            return ZoneSolution(
                scene=sc,
                c=float(z[0]),
                h_star=float(z[1]),
                mu=0.75 * m.drag,
                drag=m.drag,
                load=m.load,
                cavities=tuple(m.cavities),
                films=tuple(m.films),
                match_point=m.match_point,
                residual=tuple(float(v) for v in R),
                iterations=it,
                settings=st,
            )
    raise ConvergenceError(
        "zone reference: Newton did not converge",
        residual=float(np.abs(R).max()),
        iterations=st.max_iterations,
        params=sc.__dict__,
        stage="zone reference Newton",
    )


VARIANTS = {
    "rtol x10": {"rtol": 1e-12, "atol": 1e-14},
    "L x1.5": {"x_far": 30.0},
    "panels /2": {"panel_split": 2, "s_far": 1200.0},
    "match point -0.2": {"match_shift": -0.2},
}


def reference(sc: Scene, c0: float, h0: float, st: Settings = Settings()) -> Reference:
    """:func:`solve_zones` plus its error estimate: the largest relative change of c
    (relative to max(|c|, h*)), h* and mu over the variants of :data:`VARIANTS`, each
    started from the base answer."""
    base = solve_zones(sc, c0, h0, st)
    errs = {"c": 0.0, "h": 0.0, "mu": 0.0}
    out = []
    for name, kw in VARIANTS.items():
        v = solve_zones(sc, base.c, base.h_star, replace(st, **kw))
        out.append((name, v))
        errs["c"] = max(errs["c"], abs(v.c - base.c) / max(abs(base.c), base.h_star))
        errs["h"] = max(errs["h"], abs(v.h_star - base.h_star) / base.h_star)
        errs["mu"] = max(errs["mu"], abs(v.mu - base.mu) / base.mu)
    return Reference(base, errs["c"], errs["h"], errs["mu"], tuple(out))


def profile(sol: ZoneSolution, x) -> tuple[np.ndarray, np.ndarray]:
    """p(x) and theta(x) of a solution on the points x (dense ODE output in films,
    p = 0 and theta = h*/g in cavities; the far inlet beyond -L by the leading tail)."""
    sc, st = sol.scene, sol.settings
    m = march(sol.c, sol.h_star, sc, st, dense=True)
    x = np.asarray(x, dtype=float)
    p = np.zeros_like(x)
    theta = np.ones_like(x)
    g = gap(x, sol.c, sc)
    for x0, x1 in m.cavities:
        sel = (x >= x0) & (x <= x1)
        theta[sel] = sol.h_star / g[sel]
    done = np.zeros(x.size, dtype=bool)
    for a, b, s in m.segments:
        sel = (x >= a) & (x <= b) & ~done
        if sel.any():
            p[sel] = s(x[sel])[0]
            done |= sel
    far = x < min(a for a, _, _ in m.segments)
    p[far] = sc.lam / (3.0 * np.abs(x[far]) ** 3)
    return p, theta


def continuation(
    sc: Scene,
    c0: float,
    h0: float,
    beta_from: float = 0.0,
    steps: int = 4,
    st: Settings = Settings(),
) -> ZoneSolution:
    """:func:`solve_zones` at (lam, alpha, beta_from) from the guess (c0, h0), then in
    ``steps`` equal steps of beta to sc.beta, each started from the secant predictor of
    the last two answers (the way to a guess for scenes without one)."""
    betas = np.linspace(beta_from, sc.beta, steps + 1)
    done: list[ZoneSolution] = []
    for bt in betas:
        if len(done) >= 2:
            a, b = done[-2], done[-1]
            s = (bt - b.scene.beta) / (b.scene.beta - a.scene.beta)
            c0, h0 = b.c + s * (b.c - a.c), b.h_star + s * (b.h_star - a.h_star)
        elif done:
            c0, h0 = done[-1].c, done[-1].h_star
        done.append(solve_zones(replace(sc, beta=float(bt)), c0, h0, st))
    return done[-1]


def amplification(sol: ZoneSolution, n: int = 200001) -> dict:
    """Largest growth of a perturbation of p along each integrated leg: forward from -L
    to x_m, max over y < x of exp(int_y^x a), a = d(p')/dp = lam (3h* - 2h)/h^4;
    backward along every film zone (down to x_m for the inlet zone), max over x < y of
    exp(-int_x^y a); and, for comparison, what one-sided backward shooting from the inlet
    zone's rupture point to -L would face. Large values mean an ill-conditioned leg."""
    sc, st = sol.scene, sol.settings
    w = math.sqrt(max(1.0, abs(sol.c) + abs(sc.b)))
    L = st.x_far * w
    xm = sol.match_point
    out = {}
    legs = [("forward inlet", -L, xm, +1)]
    legs += [(f"backward film ({a:.4g}, {b:.4g})", max(a, xm), b, -1) for a, b in sol.films]
    for name, a, b, direction in legs:
        x = np.linspace(a, b, n)
        p, _ = profile(sol, x)
        h = p + gap(x, sol.c, sc)
        rate = sc.lam * (3.0 * sol.h_star - 2.0 * h) / h**4  # d(p')/dp
        seg = 0.5 * (rate[1:] + rate[:-1]) * np.diff(x)
        if direction > 0:  # forward: log growth from y to x > y is C(x) - C(y)
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            out[name] = float(np.exp((cum - np.minimum.accumulate(cum)).max()))
        else:  # backward: from y to x < y, C(x) - C(y) with C(x) = int_x^b (-rate)
            cum = np.concatenate([np.cumsum((-seg)[::-1])[::-1], [0.0]])
            run_min = np.minimum.accumulate(cum[::-1])[::-1]
            out[name] = float(np.exp((cum - run_min).max()))
    # what one-sided backward shooting through the whole inlet (r to -L) would face
    r = min(b for a, b in sol.films if not math.isfinite(a))
    x = np.linspace(-L, r, n)
    p, _ = profile(sol, x)
    h = p + gap(x, sol.c, sc)
    seg = sc.lam * (2.0 * h - 3.0 * sol.h_star) / h**4
    seg = 0.5 * (seg[1:] + seg[:-1]) * np.diff(x)
    cum = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    run_min = np.minimum.accumulate(cum[::-1])[::-1]
    out["one-sided backward inlet (not used)"] = float(np.exp((cum - run_min).max()))
    return out


def values_line(ref: Reference) -> str:
    """One line of results: the scene, c, h*, mu, the estimates, the cavities."""
    s, sc = ref.solution, ref.solution.scene
    zones = ";".join(f"({a:.6f},{b:.6f})" for a, b in s.cavities)
    return (
        f"lam={sc.lam:g} alpha={sc.alpha:g} beta={sc.beta:g} phase={sc.phase:g} "
        f"c={s.c:.12g} h_star={s.h_star:.12g} mu={s.mu:.12g} "
        f"est_c={ref.error_c:.1e} est_h_star={ref.error_h_star:.1e} est_mu={ref.error_mu:.1e} "
        f"cavities={zones}"
    )


if __name__ == "__main__":
    # python tests/references/cavitation_zones.py LAM ALPHA BETA C0 H0 [BETA_FROM STEPS]
    import sys
    import time

    lam, alpha, beta, c0, h0 = (float(a) for a in sys.argv[1:6])
    t0 = time.perf_counter()
    sc = Scene(lam, alpha, beta)
    if len(sys.argv) > 6:
        guess = continuation(sc, c0, h0, float(sys.argv[6]), int(sys.argv[7]))
        c0, h0 = guess.c, guess.h_star
    ref = reference(sc, c0, h0)
    s = ref.solution
    print(values_line(ref))
    print(
        f"  load {s.load:.15g}; residual {s.residual}; iterations {s.iterations}; "
        f"match point {s.match_point:.6f}; {time.perf_counter() - t0:.1f} s"
    )
    for name, v in ref.variants:
        print(f"  {name}: c={v.c:.12g} h*={v.h_star:.12g} mu={v.mu:.12g}")
    print("  amplification", amplification(s, 20001))
