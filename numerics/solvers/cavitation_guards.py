"""The guards a converged cavitation state passes before it is returned as a Solution
(:meth:`~softlube.numerics.solvers.cavitation.CavitationHooks.solution`); a state that
fails one is refused with a ConvergenceError of its own status, never returned:

- **mass** (Status.MASS_DEFECT): every cavitated zone conserves mass, max |theta h/h* - 1|
  <= ``cavitation.mass_defect_limit``;
- **fronts** (Status.REFORMATION_JUMP): p is continuous at every reformation front, the
  front ratio R <= ``cavitation.front_ratio``;
- **steady state** (Status.NOT_A_STEADY_STATE): the zone form of the continuous problem
  (:mod:`softlube.numerics.crosscheck.zone_residual`), integrated at the state's (c, h*) on
  its domain, asks for a relative Newton step in (c, h*) of at most
  ``zone_step_factor`` tol + ``zone_step_floor``, and its cavities are the state's (each
  rupture and reformation point within one node of the state's bracket of it).

The first two read the discrete state; the third is independent of the discretisation:
it is what tells a discrete state that satisfies every row, conserves mass and passes
Richardson, but is not a steady state of the equations, from a steady state.
"""

from __future__ import annotations

import numpy as np

from ..crosscheck.zone_residual import ZoneResidual, state_brackets, zone_residual
from ..discretisation.cavitation_fronts import front_ratios, mass_defects
from ..discretisation.cavitation_rows import unpack
from ..errors import ConvergenceError, Status
from ..params import Params
from ..settings import CavitationSettings

__all__ = ["discrete_guards", "zone_guard"]


def discrete_guards(path, m, z, params: Params, zones) -> None:
    """Refuse a state whose zones do not conserve mass or whose fronts jump (module
    docstring); ``path`` the attempt's CavitationContext (settings, p_cav, iterations)."""
    cav = path.cav
    p, th, H, _, c = unpack(z)
    defects = mass_defects(m.x, p + m.g - c, th, H[0], zones)
    if defects and max(defects) > cav.mass_defect_limit:
        k = int(np.argmax(defects))
        raise ConvergenceError(
            f"the cavitated zone ({zones[k][0]:.4g}, {zones[k][1]:.4g}) does not conserve mass: "
            f"max |theta h/h* - 1| = {defects[k]:.2g} > {cav.mass_defect_limit:g} (the scheme's "
            "interior-zone defect on patterned scenes)",
            residual=defects[k],
            iterations=path.iterations,
            params=params.to_dict(),
            stage="cavitation mass conservation",
            status=Status.MASS_DEFECT,
        )
    ends, R, _ = front_ratios(m, z, params, path.p_cav, cav.front_p_rounding)
    if R.size and not R.max() <= cav.front_ratio:
        k = int(np.argmax(R))
        raise ConvergenceError(
            f"the pressure after the reformation at x = {m.x[ends[k] + 1]:.6g} is {R[k]:.3g} "
            f"times what the film builds over the interval before it (> {cav.front_ratio:g}: "
            "p is continuous at a reformation; a discrete state whose cavity runs past its front)",
            residual=float(R[k]),
            iterations=path.iterations,
            params=params.to_dict(),
            stage="cavitation reformation",
            status=Status.REFORMATION_JUMP,
        )


def zone_guard(
    params: Params,
    x: np.ndarray,
    theta: np.ndarray,
    c: float,
    h_star: float,
    p_cav: float,
    right_full: bool,
    tol: float,
    cav: CavitationSettings,
    iterations: int = 0,
) -> ZoneResidual:
    """The zone form at the state (nodes ``x``, liquid fraction ``theta``, (c, h*); the film
    full beyond the right end or not, ``right_full``) and its verdict (module docstring):
    returns the :class:`ZoneResidual` of an accepted state, raises ConvergenceError
    (Status.NOT_A_STEADY_STATE; residual the step) for a refused one."""
    cavitated = theta < 1.0 - 1e-9
    brackets = state_brackets(x, cavitated, not right_full)
    ends = (float(x[0]), float(x[-1]))
    check = zone_residual(params, c, h_star, p_cav, brackets, ends, cav.zone_rtol)
    limit = cav.zone_step_factor * tol + cav.zone_step_floor
    if check.step <= limit and not check.structure:
        return check
    found = "none" if check.form is None else _cavities(check.form.cavities)
    state = (
        "["
        + ", ".join(f"({r[0]:.6g}..{r[1]:.6g}, {f[0]:.6g}..{f[1]:.6g})" for r, f in brackets)
        + "]"
    )
    why = check.structure or f"the zone form asks for a relative step {check.step:.3g}"
    raise ConvergenceError(
        f"the converged state is not a steady state of the continuous problem: {why} "
        f"(step {check.step:.3g}, limit {limit:.3g} = {cav.zone_step_factor:g} tol "
        f"+ {cav.zone_step_floor:g}, tol {tol:g}; cavities of the zone form {found}, "
        f"of the state (rupture and reformation brackets) {state})",
        residual=check.step,
        iterations=iterations,
        params=params.to_dict(),
        stage="cavitation zone form",
        status=Status.NOT_A_STEADY_STATE,
    )


def _cavities(pairs) -> str:
    """The cavities as text: [(x_rupture, x_reformation), ...]."""
    return "[" + ", ".join(f"({a:.6g}, {b:.6g})" for a, b in pairs) + "]"
