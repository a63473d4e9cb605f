"""The zone form of the cavitation problem, evaluated at a given (c, h*): is a discrete state
a steady state of the continuous problem?

Written from the equations of :mod:`softlube.numerics.models.cavitation` alone (scipy's
DOP853 on the film equation, the far-field series of :mod:`~softlube.numerics.models.
far_field`; no discretisation code). With s(x) = x^2 + (beta/2) cos(pi x/alpha + phase)
and g = s - c::

    film:    p' = lam (h - h*)/h^3,  h = p + g,  p >= p_cav,    theta = 1,
    cavity:  p = p_cav,  theta = h*/(g + p_cav) <= 1           (Couette flux, theta h = h*),
    rupture r (film -> cavity in +x):  p = p_cav, p' = 0, so g(r) + p_cav = h*,
    reformation f (cavity -> film):    p = p_cav, p'(f+) >= 0,
    p(x_L) = T(x_L),  p(x_R) = max(T(x_R), p_cav),  int p dx + tails = 4/3,

on the state's truncated domain [x_L, x_R] with the model's far-field series T beyond it
(so the zone form and the state differ by the discretisation alone). For given (c, h*) the
zones follow by marching in -x (:func:`march`): at the right end the full film integrated
back from (x_R, T(x_R)) where T(x_R) >= p_cav, else the exit cavity from the largest
up-crossing of g + p_cav = h* to its reformation T(x_r) = p_cav beyond x_R (x_r = inf at
p_cav = 0); each film zone integrated back from its rupture point until p returns to p_cav
(a reformation; the cavity to its left starts at the largest up-crossing of g + p_cav = h*
below it) or, for the inlet zone, to the match point x_m (the leftmost down-crossing of
g = h*), where it meets the inlet film integrated forward from (x_L, T(x_L)). Two residuals
remain::

    R_match = p_backward(x_m) - p_forward(x_m),     R_load = int p dx - 4/3,

and the Newton step in (c, h*) they ask for (:func:`zone_residual`, forward differences) is
the state's distance from the continuous root with those zones, relative to max(|c|, h*)
for c and to h* for h* (the measure of the error estimates). The march's cavities are
compared with the state's: a state whose (c, h*) is close to a root whose zones are not the
state's (a front moved by the discretisation) is not a steady state either.

Integration direction: perturbations of p grow at rate lam (3h* - 2h)/h^4 in +x, so the
film zones are integrated backward (stable where h < 1.5 h*, the thin films) and the inlet
forward (stable where h > 1.5 h*); the two meet in the inlet meniscus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..models.far_field import load_tail, pressure_tail
from ..params import Params

__all__ = ["NoZones", "ZoneForm", "ZoneResidual", "march", "state_brackets", "zone_residual"]

LOAD = 4.0 / 3.0


class NoZones(ValueError):
    """(c, h*) has no admissible zone structure (the film closes, or a cavity has no
    rupture point to its left)."""


@dataclass(frozen=True)
class ZoneForm:
    """The zone form at (c, h*): the residuals ``match`` and ``load``, the cavities
    ((x_rupture, x_reformation), inf for an exit cavity that does not reform)."""

    match: float
    load: float
    cavities: tuple


@dataclass(frozen=True)
class ZoneResidual:
    """The zone form at a state's (c, h*): ``step`` the relative Newton step in (c, h*) to
    the continuous root (inf where there are no admissible zones), ``form`` the residuals and
    the continuous problem's cavities there, ``structure`` empty when those cavities are the
    state's (each end inside the state's bracket), else what differs; ``marches`` the
    integrations spent."""

    step: float
    form: ZoneForm | None
    structure: str
    marches: int


def _surface(params: Params):
    """s(x) as a scalar function (the film ODE's right-hand side calls it per step)."""
    half_beta, k, phase = 0.5 * params.beta, params.k, params.phase
    if half_beta == 0.0:
        return lambda x: x * x
    return lambda x: x * x + half_beta * math.cos(k * x + phase)


def _integrate(params, c, h_star, x0, x1, p0, p_cav, rtol, reform: bool):
    """The film p' = lam (h - h*)/h^3 from (x0, p0) to x1 with int p dx; stops where p falls
    to p_cav (``reform``). (x_end, p_end, int_x0^x_end p dx, stopped there)."""
    lam, s = params.lam, _surface(params)

    def rhs(x, y):
        h = y[0] + s(x) - c
        return [lam * (h - h_star) / (h * h * h), y[0]]

    def closed(x, y):  # the film closes: (c, h*) is far from a state
        return y[0] + s(x) - c - 1e-3 * h_star

    closed.terminal = True
    events = [closed]
    if reform:

        def at_p_cav(x, y):
            return y[0] - p_cav

        at_p_cav.terminal = True
        at_p_cav.direction = -1.0
        events.append(at_p_cav)
    atol = 1e-14 * max(1.0, abs(p0))
    sol = solve_ivp(rhs, (x0, x1), [p0, 0.0], method="DOP853", rtol=rtol, atol=atol, events=events)
    if sol.status < 0:
        raise NoZones(f"the film ODE failed: {sol.message}")
    if sol.t_events[0].size:
        raise NoZones(f"the film closes near x = {sol.t_events[0][0]:.6g}")
    if reform and sol.t_events[1].size:
        y = sol.y_events[1][0]
        return float(sol.t_events[1][0]), float(y[0]), float(y[1]), True
    return float(sol.t[-1]), float(sol.y[0, -1]), float(sol.y[1, -1]), False


def crossings(c: float, level: float, params: Params) -> list:
    """Roots of s(x) - c = level and the sign of the slope there (+1: g rises through the
    level), sampled at 1/64 of a pattern period (a near-tangent pair closer than that is a
    degenerate zone either way); beyond x^2 = c + level + |beta|/2 there are none."""
    s = _surface(params)
    reach = math.sqrt(max(c + level + 0.5 * abs(params.beta), 0.0)) + 1e-9
    step = reach / 256.0 if params.beta == 0.0 else min(2.0 * params.alpha, reach) / 64.0
    x = np.linspace(-reach, reach, max(math.ceil(2.0 * reach / step), 16) + 1)
    v = np.array([s(t) - c - level for t in x])
    out = []
    for i in np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:])):
        t = x[i] if v[i] == 0.0 else brentq(lambda t: s(t) - c - level, x[i], x[i + 1], xtol=1e-15)
        if not out or abs(t - out[-1][0]) > 1e-13:
            out.append((float(t), 1 if v[i + 1] > v[i] else -1))
    return out


def _reformation_beyond(x_r: float, c: float, h_star: float, params: Params, p_cav: float):
    """x > x_r with T(x) = p_cav (T rises to 0 like -lam/(3x^3); inf at p_cav = 0)."""
    if p_cav == 0.0:
        return math.inf
    hi = 2.0 * x_r
    while pressure_tail(hi, c, h_star, params)[0] < p_cav:
        hi *= 2.0
    return brentq(lambda t: pressure_tail(t, c, h_star, params)[0] - p_cav, x_r, hi, xtol=1e-13)


def march(
    c: float, h_star: float, params: Params, p_cav: float, ends: tuple, rtol: float = 1e-11
) -> ZoneForm:
    """The zone form at (c, h*) on the domain ``ends`` = (x_L, x_R) (module docstring).
    Raises :class:`NoZones` when (c, h*) has no admissible zones."""
    if not h_star > 0.0:
        raise NoZones("h* <= 0")
    x_left, x_right = ends
    ups = [t for t, d in crossings(c, h_star - p_cav, params) if d > 0]
    downs = [t for t, d in crossings(c, h_star, params) if d < 0]
    if not ups or not downs:
        raise NoZones("g = h* has no contact (no down- and up-crossing)")
    x_m = downs[0]
    cavities = []
    T_right = float(pressure_tail(x_right, c, h_star, params)[0])
    if T_right >= p_cav:  # the full film back from the right end
        x0, p0 = x_right, T_right
        load = float(load_tail(None, x_right, c, h_star, params)[0])
    else:  # the exit cavity from the last rupture point past the right end
        x0, p0 = ups[-1], p_cav
        x_r = _reformation_beyond(x_right, c, h_star, params, p_cav)
        cavities.append((x0, x_r))
        load = 0.0
        if math.isfinite(x_r):
            load = p_cav * (x_r - x0) + float(load_tail(None, x_r, c, h_star, params)[0])
    while True:
        xe, pe, w, hit = _integrate(params, c, h_star, x0, x_m, p0, p_cav, rtol, True)
        load -= w  # integrated backward
        if not hit:
            break
        left = [t for t in ups if t < xe - 1e-14]
        if not left or left[-1] <= x_m:
            raise NoZones(f"a reformation at {xe:.6g} with no rupture point to its left")
        cavities.append((left[-1], xe))
        load += p_cav * (xe - left[-1])
        x0, p0 = left[-1], p_cav
    T_left = float(pressure_tail(x_left, c, h_star, params)[0])
    _, p_fwd, w, _ = _integrate(params, c, h_star, x_left, x_m, T_left, p_cav, rtol, False)
    load += w + float(load_tail(x_left, None, c, h_star, params)[0])
    return ZoneForm(pe - p_fwd, load - LOAD, tuple(sorted(cavities)))


def _relative_step(c, h_star, form, params, p_cav, ends, rtol):
    """The Newton step in (c, h*) of the residuals (forward differences; the backward one
    where the forward one has no zones), relative; and the marches spent."""
    R = np.array([form.match, form.load])
    J = np.empty((2, 2))
    z = np.array([c, h_star])
    scale = (max(abs(c), h_star), h_star)
    spent = 0
    for j in range(2):
        dz = np.zeros(2)
        dz[j] = 1e-6 * scale[j]
        for sign in (1.0, -1.0):
            spent += 1
            try:
                fj = march(*(z + sign * dz), params, p_cav, ends, rtol)
            except NoZones:
                continue
            J[:, j] = sign * (np.array([fj.match, fj.load]) - R) / dz[j]
            break
        else:
            raise NoZones("no admissible zones next to the state")
    try:
        d = np.linalg.solve(J, -R)
    except np.linalg.LinAlgError:
        return math.inf, spent
    return float(max(abs(d[0]) / scale[0], abs(d[1]) / scale[1])), spent


def _compare(cavities: tuple, brackets: tuple, x_right: float) -> str:
    """'' when each continuous cavity lies in the state's bracket of its ends, else what
    differs. ``brackets``: per state cavity ((r_lo, r_hi), (f_lo, f_hi)), f_hi = inf for a
    cavity open at the right end x_right."""
    if len(cavities) != len(brackets):
        return f"{len(cavities)} cavities in the zone form, {len(brackets)} in the state"
    for (r, f), ((r_lo, r_hi), (f_lo, f_hi)) in zip(cavities, brackets, strict=True):
        if not r_lo <= r <= r_hi:
            return f"rupture at {r:.6g} in the zone form, in [{r_lo:.6g}, {r_hi:.6g}] in the state"
        open_end = math.isinf(f_hi) and f >= x_right
        if not (open_end or f_lo <= f <= f_hi):
            return (
                f"reformation at {f:.6g} in the zone form, in [{f_lo:.6g}, {f_hi:.6g}] in the state"
            )
    return ""


def state_brackets(x: np.ndarray, cavitated: np.ndarray, right_open: bool, slack: int = 1):
    """Per run of cavitated nodes i..j of a discrete state: the bracket of its rupture
    [x_(i-1-slack), x_(i+slack)] and of its reformation [x_(j-slack), x_(j+1+slack)] ((x_j,
    inf) when the run reaches the right end and the film stays ruptured beyond it)."""
    n = x.size
    out = []
    i = 0
    while i < n:
        if not cavitated[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and cavitated[j + 1]:
            j += 1
        r = (x[max(i - 1 - slack, 0)], x[min(i + slack, n - 1)])
        if j == n - 1 and right_open:
            f = (x[max(j - slack, 0)], math.inf)
        else:
            f = (x[max(j - slack, 0)], x[min(j + 1 + slack, n - 1)])
        out.append((tuple(map(float, r)), tuple(map(float, f))))
        i = j + 1
    return tuple(out)


def zone_residual(
    params: Params,
    c: float,
    h_star: float,
    p_cav: float,
    brackets: tuple,
    ends: tuple,
    rtol: float = 1e-11,
) -> ZoneResidual:
    """The zone form at the state's (c, h*) on its domain ``ends`` = (x_L, x_R), with its
    cavities' brackets (:func:`state_brackets`): the relative Newton step to the continuous
    root and whether the zones agree (module docstring)."""
    try:
        form = march(c, h_star, params, p_cav, ends, rtol)
    except NoZones as exc:
        return ZoneResidual(math.inf, None, f"no admissible zones: {exc}", 1)
    structure = _compare(form.cavities, brackets, ends[1])
    try:
        step, spent = _relative_step(c, h_star, form, params, p_cav, ends, rtol)
    except NoZones as exc:
        return ZoneResidual(math.inf, form, structure or str(exc), 5)
    return ZoneResidual(step, form, structure, 1 + spent)
