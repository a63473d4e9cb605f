"""Every budget and tolerance of the solvers, in frozen records.

The defaults are the values the solvers were tuned and tested with (numerics/NOTES.md); a
caller changes one with ``dataclasses.replace(DEFAULT_SETTINGS, name=value)`` (the
cavitation model's with ``replace(DEFAULT_SETTINGS, cavitation=replace(
DEFAULT_SETTINGS.cavitation, name=value))``) and passes it to
:func:`softlube.numerics.solve`. Each field says why it has its value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

__all__ = ["DEFAULT_SETTINGS", "CavitationSettings", "SolverSettings"]


@dataclass(frozen=True)
class CavitationSettings:
    """Tuning values specific to the cavitation model's solve (the mass-conserving
    Elrod-Adams rows and their semismooth Newton); the shared ones (start mesh, path
    accuracy, refinement rounds, node limit, x_hat) are the :class:`SolverSettings` fields."""

    # -- start and path ------------------------------------------------------------------
    lam_rigid: float = 100.0
    """Start speed lam0 = max(lam, lam_rigid): the rigid Swift-Stieber film, where the
    coating's deflection is a small perturbation (Lambda = lam/(6|c|^(5/2)) = 0.018 at 100)."""
    path_step_tol: float = 1e-7
    """Newton step tolerance of the start, the pattern mesh and the continuation steps."""
    path_newton_iter: int = 30
    """Newton iterations of a fixed-parameter solve on the path (start, pattern mesh, remesh)."""
    natural_newton_iter: int = 25
    """Newton iterations of a continuation step's corrector before the step is halved."""
    ds_first_beta: float = 0.5
    """First step of the beta leg."""
    ds_first_loglam: float = 1.0 / 32.0
    """First step of the log-lam leg: at lam0 = 100 with the pattern on (lam = 0.5 or 5,
    alpha = 0.1, beta = 1) steps of 1/2 ... 1/16 failed (25 Newton iterations each, ~30 s in
    all, the trough's zone opening near lam = 95) and 1/32 took 7 iterations."""
    max_step: float = 0.5
    """Largest continuation step (in beta and in log lam)."""
    min_step: float = 1e-6
    """A continuation leg whose step falls below this has stalled."""
    path_spacing_floor: float = 1.0 / 8.0
    """The path's meshes keep their spacing >= this fraction of the pattern floor
    2 alpha/n_pattern (patterned scenes). A reformation front moves by about one node per
    Newton iteration; with the indicator's spacing at the front (~3e-5 at lam = 3.8,
    alpha = 0.1, beta = 1) a log-lam step of 1/64 moved it ~15 nodes and took 25
    iterations."""
    iteration_budget: int = 10000
    """Newton iterations of one solve (start, legs, ladder, refinement) before it raises:
    a bound on the time a scene that does not converge takes."""

    # -- smoothing ladder ----------------------------------------------------------------
    eps_path: float = 1e-3
    """Smoothing of the Fischer-Burmeister rows along a patterned path at lam >= lam_rigid
    (zones are born, merge and move there); the target is then solved at eps/3, /9, ...
    and finally exactly (eps = 0)."""
    eps_floor: float = 1e-8
    """The ladder's last smoothed level before eps = 0."""
    eps_factor: float = 3.0
    """eps falls by this factor per level: at lam = 5, alpha = 0.1, beta = 1 (7685 nodes) a
    factor 3 took 139 Newton iterations from 1e-3 to 0 where a factor 10 stalled at 1e-5."""
    eps_restart: float = 1e-3
    """The ladder's start when an exact solve from a carried state fails."""
    ladder_step_tol: float = 1e-6
    """Step tolerance of a smoothed level (only the next level's start: at lam = 0.005,
    beta = 0 a level's steps stay at ~1e-6 with the residual at 7e-15)."""
    ladder_newton_iter: int = 60
    """Newton iterations of one ladder level."""
    exact_newton_iter: int = 40
    """Newton iterations of an exact solve from a carried state before the ladder."""
    unsmooth_step_tol: float = 1e-9
    """Step tolerance of the path's smoothing removal at eps = 0 (the refinement then
    re-solves to min(newton_step_tol, 1e-3 tol))."""

    # -- active set and fronts -----------------------------------------------------------
    outer_max: int = 8
    """Active-set updates of the reformation rows' weights per exact solve."""
    rounding_settle: int = 3
    """Outer iterations in a row whose state solves the rows with its own new weights to
    the residual floor, while those weights still change by more than 1e-12, after which
    the weights count as settled (a node on the indicator's ramp moves its weight 100x the
    rounding of its theta). Measured with the 1e-12 test alone: such runs lasted 1-2
    iterations before it passed on 50 of 51 p_cav = 0 scenes (4 on the other) and 5-16 at
    p_cav < 0 (16: no settling under SkylakeX at (5, 0.1, 0), p_cav = -1e-3); with 1 or 2
    the paths of (1.11, 0.993, 7.83, -1.58) and (5, 0.1, 4) moved to answers 1.7e-6 and
    1.3e-6 off the zone reference (estimates 3.8e-7, 2.9e-7)."""
    front_ratio: float = 1.5
    """A reformation front is moved (and, at the end, refused) when the pressure at the
    first full node after a cavity exceeds this times what the film can build over the
    interval before it, (p_{i+1} - p_cav) > front_ratio d_i F_{i+1}: p is continuous at a
    reformation, so a front inside the interval has ratio <~ 1."""
    front_moves_max: int = 8
    """Front moves per exact solve."""
    front_p_rounding: float = 1e-12
    """Relative p - p_cav below which the target's front moves (from the refinement on),
    the final guard and the reformation-interval integrals take a cavitated node as at
    p_cav: at (0.05, 0.1, 4) p = p_cav + 1.5e-24 hid a front with ratio 1015 (mu 8e-6 off).
    The path's moves keep p - p_cav <= 0: with this tolerance there too (0.05, 0.1, 1)
    stalled in the beta leg at 0.7559."""
    front_switch_p: float = 1e-3
    """A stalled beta step whose state has a full node right after a reformation with
    p - p_cav below this fraction of max |p - p_cav| tries that node cavitated: at
    (0.0120, 0.689, 4.895, 6.079) the stall at beta = 3.36199 had that node at 5e-8."""
    front_switch_step: float = 1e-4
    """The beta step taken with the switched node (and the natural steps' restart): from
    it steps of 1e-6 .. 1e-3 converged in 4-5 iterations where the plain guess did not in 25."""
    mass_defect_limit: float = 1e-3
    """Largest cavity flux defect max |theta h/h* - 1| a returned solution may carry: a
    guard against the plain rows' interior-zone defect (0.54 at (5, 0.1, 1)), which the
    reformation rows remove (1.4e-12 in that zone); not an accuracy claim."""

    zone_step_factor: float = 1.0
    """A returned state is refused (Status.NOT_A_STEADY_STATE) when the zone form of the
    continuous problem on its domain (:mod:`softlube.numerics.crosscheck.zone_residual`)
    asks for a relative Newton step in (c, h*) above zone_step_factor tol + zone_step_floor,
    or its cavities are not the state's. The step is the state's distance from the
    continuous root (it matched the distance from the zone reference to 0.2% on three
    scenes and on a discrete artefact, 8.12e-7), so 1 refuses what contradicts the
    answer's claim of tol; verified answers measured step/tol <= 0.028 on the 27
    converged scenes of the cavitation tests and the issue-2 table
    (``benchmarks/zone_guard.py``)."""
    zone_step_floor: float = 1e-10
    """The zone form's own accuracy in that step: it asked for at most 4.7e-11 at the zone
    reference's roots (three scenes), and rtol 1e-11 -> 1e-12 moved the step by <= 1e-11."""
    zone_rtol: float = 1e-11
    """rtol of the zone form's DOP853 integrations (atol 1e-14 of the pressure scale)."""

    # -- the target's refinement ---------------------------------------------------------
    floor_steps: int = 3
    """Before the refinement the path's spacing floor is lowered in this many exact
    re-solves, the last without a floor: the floor can be far coarser than the inlet
    meniscus (~h*^3/lam; at (0.01, 0.5, 2): 1.0e-2 against 2.7e-4), and the state carried
    straight to the refinement's mesh did not converge."""
    floor_factor: float = 4.0
    """The floor falls by this factor per step."""
    richardson_divisor: float = 1.0
    """2^q - 1 of the Richardson estimate |Q_n - Q_n/2|/(2^q - 1), q = 1: intervals that
    hold a rupture or reformation point lose order (benchmarks/cavitation_order.py: observed
    orders 0.73-1.81 on the tol-1e-6 mesh of (1000, 0.1, 0) split 1, 2, 4, 8 times)."""

    # -- pseudo-arclength in beta (off) ---------------------------------------------------
    arclength_beta: bool = False
    """At a stall of the exact beta leg, continue by pseudo-arclength in beta instead of
    raising. Off: at (1e-3, 0.1, 1) the branch beyond the stall is vertical in beta (t_b ~
    1e-6, beta constant to 1e-9 over 230 steps) and no step converged there, with or without
    remeshing (benchmarks/cavitation_mass.py --arclength)."""
    arc_max_steps: int = 2000
    """Arclength steps per stall (each a corrector of <= 20 Newton iterations)."""
    arc_remesh_every: int = 5
    """Accepted arclength steps between remeshes (0: none)."""

    # -- semismooth Newton ---------------------------------------------------------------
    line_search_decrease: float = 1e-4
    """Sufficient decrease of the semismooth line search: weaker than the smooth model's (a
    generalised Jacobian is only locally a descent direction near the switching points)."""
    line_search_min: float = 1e-8
    """Smallest backtracking factor (deeper cuts than the smooth model's)."""
    line_search_floor: float = 1e-13
    """A trial residual below this is accepted whatever the decrease (rounding level)."""
    residual_floor: float = 1e-14
    """A residual max-norm (relative to max(1, P_s)) at which Newton stops whatever its
    step: lam = 0.05, alpha = 0.1, beta = 4 had residual 9.9e-16 and steps of 1e-8 for 40
    iterations of the refined mesh's exact solve."""
    corner_radius: float = 1e-6
    """A midpoint's Fischer-Burmeister arguments (a, b) are at the corner when |(a, b)| is
    below this and the Newton step moves them further (the corner rule)."""

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if f.type == "bool":
                if not isinstance(v, bool):
                    raise ValueError(f"settings.cavitation.{f.name} must be a bool, got {v!r}")
            elif f.type == "int":
                ok = isinstance(v, int) and not isinstance(v, bool) and v >= 0
                if not ok:
                    raise ValueError(
                        f"settings.cavitation.{f.name} must be an integer >= 0, got {v!r}"
                    )
            elif (
                not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))
                or v < 0
            ):
                raise ValueError(
                    f"settings.cavitation.{f.name} must be a finite number >= 0, got {v!r}"
                )
        if not 0.0 < self.zone_rtol < 1.0:
            raise ValueError(
                f"settings.cavitation.zone_rtol must be in (0, 1), got {self.zone_rtol!r}"
            )


@dataclass(frozen=True)
class SolverSettings:
    """Tuning values of the adaptive Hermite-Simpson + Newton solver and its continuation."""

    # -- domain --------------------------------------------------------------------------
    x_hat: float = 30.0
    """Truncation X = x_hat sqrt(max(1, |c| + |beta|/2)) to start with: at 30 the far-field
    series keep c, h*, mu within 1.8e-11 of x_hat = 60 on the reference panel
    (benchmarks/truncation.py), but not everywhere (5.0e-10 at lam = 20, alpha = 1, beta = 1):
    the truncation estimate (:mod:`softlube.numerics.solvers.truncation`) widens the domain where it must."""

    # -- start and path ------------------------------------------------------------------
    lam_rigid: float = 5.0
    """Lowest start speed lam0: from lam >= 5 the rigid small-deformation film is inside
    Newton's basin."""
    rigid_nodes: int = 801
    """Nodes of the sinh-graded start mesh (adapted right after the first solve)."""
    rigid_grading: float = 5.0
    """sinh grading of the start mesh: x = X sinh(g s)/sinh(g), s uniform in [-1, 1]."""
    kappa_tol_path: float = 1e-5
    """Accuracy (as a tol) of the meshes on the continuation path: coarse enough to be
    cheap, fine enough to resolve the films; the target is refined to the user's tol."""
    kappa_tol_path_retry: float = 1e-3
    """Path accuracy of one last attempt (from the first start speed) when every start
    speed failed for a reason other than a diagnosed continuum of states: on a fold cascade
    the coarser path meshes turn folds the finer ones cannot. lam = 1e-3, alpha = 0.5,
    beta = 2: the path at 1e-5 (and 3e-5) stops at lam = 0.0030 ("no step converges"), at 1e-4
    and 1e-3 it passes ~150 folds and ends at c = 0.8522125010 (tol 1e-8, the two agree to
    3e-12; the dry contact has c = 0.8447); at lam = 0.0031 ... 0.03, where both paths finish,
    their c agree to 1e-10."""
    path_step_tol: float = 1e-6
    """Newton step tolerance on the path (the target is re-solved to full accuracy)."""
    path_newton_iter: int = 25
    """Newton iterations for a fixed-parameter solve on a new mesh."""
    natural_newton_iter: int = 12
    """Newton iterations of a natural-continuation corrector before the step is cut."""
    loglam_max_step: float = math.log(4.0)
    """Largest natural step in log lam (a factor 4 in lam)."""
    natural_cut: float = 0.4
    """Factor applied to a natural step after a failed corrector."""
    natural_grow_iters: int = 5
    """Double the natural step after a corrector that took at most this many iterations."""
    natural_stall_failures: int = 3
    """Failures in a row (with the step below 5% of the remaining leg) that mean a stall:
    switch to pseudo-arclength."""
    max_iterations: int = 60000
    """Newton iterations per path attempt before giving up (lam = 1e-3, alpha = 0.1,
    beta = 1 needs about 10700)."""

    # -- pseudo-arclength ----------------------------------------------------------------
    arc_max_steps: int = 4000
    """Arclength steps per stall (the slow closure of the last exit gap takes hundreds)."""
    arc_p_nodes: int = 50
    """p enters the arclength norm as an RMS over this many nodes."""
    arc_initial_step: float = 0.05
    """First pseudo-arclength step (weighted norm)."""
    arc_max_step: float = 50.0
    """Largest pseudo-arclength step (weighted norm)."""
    arc_min_step: float = 1e-6
    """Below this step with no converging corrector the branch is declared lost."""
    arc_remesh_every: int = 3
    """Remesh on the branch after every k-th accepted arclength step."""
    arc_corrector_tol: float = 1e-7
    """Scaled-step tolerance of the arclength corrector (the target is re-solved): the step
    after one of 1e-7 is ~1e-11 (measured: 1.5e-7 -> 9e-12, 6e-7 -> 1.7e-10); 1e-9 cost 8-10%
    more iterations on the folded branches (lam = 1e-3, alpha = 0.1, beta = 1: 8958 against
    8521)."""
    arc_corrector_iter: int = 15
    """Iterations of one arclength corrector."""
    arc_escape: float = 0.05
    """Leave arclength once this far past the stall (in the continuation parameter)."""
    arc_runaway: float = 0.25
    """Give up once the branch lies beyond the leg's start, away from the target, by more
    than this times the leg's length in s (at least 1 in s): a path that turns back past
    its start has left the branch it was following. No converged path of the default and
    slow test tiers goes beyond its start at all; the two that turn back (lam = 1e-3,
    alpha = 0.5, beta = 2 under OpenBLAS's Haswell kernel, and the beta leg of
    (0.213, 0.410, -5.94, 0.319) from lam0 = 5) are stopped at lam = 76.9 and beta = +2.35
    (the earlier bound, 4 legs + 1 beyond the target, let them reach lam = 2.7e12 and
    beta = +18)."""
    arc_grow_iters: int = 6
    """Grow the arclength step after correctors this short; shrink after twice this."""
    singular_tangent: float = 1e-10
    """A tangent parameter component below this marks a numerically singular Jacobian
    (a continuum of steady states)."""

    # -- Newton --------------------------------------------------------------------------
    newton_step_tol: float = 1e-11
    """Scaled Newton step at convergence (tightened to 1e-3 tol in refinement)."""
    newton_max_iter: int = 40
    """Iterations of one Newton solve."""
    line_search_min: float = 1e-6
    """Smallest backtracking factor before the line search fails."""
    line_search_decrease: float = 0.1
    """Armijo-type sufficient decrease: |r(z + t dz)| <= (1 - 0.1 t)|r(z)|."""
    line_search_floor: float = 1e-14
    """A trial residual below this is accepted whatever the decrease (rounding level)."""

    # -- meshes and refinement -----------------------------------------------------------
    n_pattern: int = 12
    """Nodes per pattern period everywhere the pattern matters (never aliased)."""
    path_n_pattern: int = 6
    """The same floor on the continuation path's meshes (half: 3 per period where the
    pattern is weak): the path only has to stay on the branch, the target is re-solved on
    meshes with the full floor. lam = 1e-3, alpha = 0.1, beta = 1: ~4100 -> ~2950 nodes
    per path mesh, c and mu within 2e-10 of the path with the full floor (estimate 7.5e-10)."""
    weak_pattern: float = 0.01
    """Along the path, where |beta|/2 < 0.01 h the pattern is a weak perturbation: half the
    floor (the final meshes keep the whole floor, see full_solver)."""
    far_spacing: float = 0.15
    """Largest spacing relative to max(|x|, 1)."""
    spacing_growth: float = 0.3
    """Neighbouring spacings differ by at most a factor e^0.3 per cell."""
    kappa_nodes: int = 2000
    """Node count assumed when the first kappa is set from tol: kappa = (2880 tol/n)^(1/5)."""
    max_refinements: int = 8
    """Refinement rounds (each re-solves on an adapted mesh and its coarsening)."""
    max_nodes: int = 400_000
    """Largest mesh, for the path and for refinement alike."""
    estimate_safety: float = 0.5
    """The error estimate must be below this times tol."""

    # -- the solve_bvp cross-check (method="bvp") ----------------------------------------
    bvp_guess_tol: float = 1e-4
    """tol of the Newton solution that gives solve_bvp its mesh and start."""
    bvp_rounds: int = 4
    """Rounds of 10x tighter solve_bvp tolerance until two rounds agree to tol."""
    bvp_max_nodes: int = 300_000
    """solve_bvp's node limit (it cannot reach tol 1e-8 at alpha = 0.02 below this)."""

    # -- the cavitation model ------------------------------------------------------------
    cavitation: CavitationSettings = field(default_factory=CavitationSettings)
    """The cavitation model's own budgets and tolerances."""

    def __post_init__(self):
        for name in (
            "x_hat",
            "lam_rigid",
            "kappa_tol_path",
            "kappa_tol_path_retry",
            "path_step_tol",
            "loglam_max_step",
            "arc_max_step",
            "arc_min_step",
            "arc_corrector_tol",
            "arc_runaway",
            "newton_step_tol",
            "far_spacing",
            "estimate_safety",
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"settings.{name} must be a finite number > 0, got {v!r}")
        for name in (
            "rigid_nodes",
            "max_iterations",
            "arc_max_steps",
            "newton_max_iter",
            "n_pattern",
            "path_n_pattern",
            "max_refinements",
            "max_nodes",
            "kappa_nodes",
            "bvp_rounds",
            "bvp_max_nodes",
        ):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"settings.{name} must be an integer >= 1, got {v!r}")
        if not isinstance(self.cavitation, CavitationSettings):
            raise TypeError(
                f"settings.cavitation must be a CavitationSettings, got {self.cavitation!r}"
            )


DEFAULT_SETTINGS = SolverSettings()
