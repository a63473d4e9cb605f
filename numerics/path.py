"""The path a solve took, as data: start, retries, continuation steps, folds, refinement."""

from __future__ import annotations

from dataclasses import asdict, dataclass

__all__ = ["PathStep", "SolvePath"]


@dataclass(frozen=True)
class PathStep:
    """One accepted continuation step: the parameter ("lam" or "beta"), its value after the
    step, the stepper ("natural" or "arclength") and the Newton iterations it took."""

    parameter: str
    value: float
    kind: str
    iterations: int


@dataclass(frozen=True)
class SolvePath:
    """How a solve reached its answer.

    Attributes
    ----------
    start : str
        "rigid" (the rigid small-deformation film at lam0) or "solution" (a given solution
        at other (lam, beta), continued from there).
    start_lam : float
        lam at the start of the path that succeeded (lam0 for a rigid start).
    retries : tuple of (float, str)
        Start speeds lam0 whose paths failed before the one that succeeded, with why.
    steps : tuple of PathStep
        Accepted continuation steps of the successful path, in order.
    folds : tuple of (str, float)
        Turning points passed by arclength: (parameter, value near the fold).
    refinements : int
        Mesh-refinement rounds at the target.
    path_tol : float or None
        The accuracy (as a tol) the path's meshes were built for: max(tol,
        settings.kappa_tol_path), or max(tol, settings.kappa_tol_path_retry) when every
        start failed on the finer path meshes (the target is refined to tol either way).
    """

    start: str
    start_lam: float
    retries: tuple = ()
    steps: tuple = ()
    folds: tuple = ()
    refinements: int = 0
    path_tol: float | None = None

    @property
    def natural_steps(self) -> int:
        return sum(1 for s in self.steps if s.kind == "natural")

    @property
    def arclength_steps(self) -> int:
        return sum(1 for s in self.steps if s.kind == "arclength")

    def to_dict(self) -> dict:
        """JSON-ready: the counts and the lists."""
        d = asdict(self)
        d["steps"] = [asdict(s) for s in self.steps]
        d["retries"] = [list(r) for r in self.retries]
        d["folds"] = [list(f) for f in self.folds]
        d["natural_steps"] = self.natural_steps
        d["arclength_steps"] = self.arclength_steps
        return d
