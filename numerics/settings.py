"""Every budget and tolerance of the full solver, in one frozen record.

The defaults are the values the solver was tuned and tested with (numerics/NOTES.md); a
caller changes one with ``dataclasses.replace(DEFAULT_SETTINGS, name=value)`` and passes it
to :func:`softlube.numerics.solve`. Each field says why it has its value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["DEFAULT_SETTINGS", "SolverSettings"]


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


DEFAULT_SETTINGS = SolverSettings()
