"""The registry of checks: name -> (group, function), and the runner.

A check is a function of no arguments returning a :class:`~softlube.verification.records.CheckRecord`. Groups:
``quick`` (the whole group runs in well under a minute on 2 cores) and ``full`` (everything;
the full group includes the quick one). The check modules register themselves on import;
:func:`checks` imports them.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable

from .records import CheckRecord

__all__ = ["GROUPS", "check", "checks_of", "run", "run_one"]

GROUPS = ("quick", "full")
_REGISTRY: dict[str, tuple[str, Callable[[], CheckRecord]]] = {}
# the order of the report: the measuring checks, then the paper's claims built on them
_MODULE_ORDER = (
    "parity",
    "limits",
    "exponents",
    "dry_scalings",
    "mesh_order",
    "agreement",
    "alpha_dependence",
    "friction",
    "claims",
)


def check(name: str, group: str = "full"):
    """Decorator: register ``fn`` under ``name`` in ``group`` ('quick' or 'full')."""
    if group not in GROUPS:
        raise ValueError(f"group must be one of {GROUPS}, got {group!r}")

    def deco(fn):
        if name in _REGISTRY and _REGISTRY[name][1].__qualname__ != fn.__qualname__:
            raise ValueError(f"check {name!r} registered twice")
        _REGISTRY[name] = (group, fn)
        fn.check_name = name
        return fn

    return deco


def checks_of(group: str = "full") -> dict[str, Callable[[], CheckRecord]]:
    """The checks of ``group`` in registration order ('full' includes 'quick')."""
    if group not in GROUPS:
        raise ValueError(f"group must be one of {GROUPS}, got {group!r}")
    # importing the check modules registers their checks (in this order)
    from .checks import (  # noqa: F401
        agreement,
        alpha_dependence,
        claims,
        dry_scalings,
        exponents,
        friction,
        limits,
        mesh_order,
        parity,
    )

    def rank(item):
        return _MODULE_ORDER.index(item[1][1].__module__.rpartition(".")[2])

    ordered = sorted(_REGISTRY.items(), key=rank)  # stable: registration order within a module
    return {k: fn for k, (g, fn) in ordered if group == "full" or g == "quick"}


def run_one(name: str, fn: Callable[[], CheckRecord]) -> CheckRecord:
    """Run one check; an exception becomes a failed record naming it (never a pass)."""
    t0 = time.perf_counter()
    try:
        rec = fn()
    except Exception as exc:  # a crash is a failed check, with the evidence
        rec = CheckRecord(
            name=name,
            claim=(fn.__doc__ or "").strip().split("\n")[0],
            expected="the check runs",
            expected_value=None,
            measured=None,
            tolerance=None,
            why="the check raised",
            passed=False,
            evidence={
                "error": f"{type(exc).__name__}: {exc}",
                "traceback": traceback.format_exc(limit=4),
            },
        )
    wall = time.perf_counter() - t0
    return CheckRecord(**{**{f: getattr(rec, f) for f in rec.__dataclass_fields__}, "wall_s": wall})


def run(
    group: str = "full",
    only: list[str] | None = None,
    progress: Callable[[str], None] | None = None,
    done: Callable[[int, int, CheckRecord], None] | None = None,
) -> list[CheckRecord]:
    """Run the checks of ``group`` (or just the names in ``only``); return the records.

    ``progress(message)`` is called before and after each check; ``done(i, n, record)``
    after the i-th of n checks (e.g. to advance a progress bar)."""
    table = checks_of("full" if only else group)
    if only:
        unknown = [n for n in only if n not in table]
        if unknown:
            raise ValueError(f"unknown check(s) {unknown}; known: {sorted(table)}")
        table = {n: table[n] for n in only}
    out = []
    for i, (name, fn) in enumerate(table.items(), 1):
        if progress:
            progress(f"[{i}/{len(table)}] {name} ...")
        rec = run_one(name, fn)
        if progress:
            progress(
                f"[{i}/{len(table)}] {name}: {'pass' if rec.passed else 'FAIL'} "
                f"({rec.wall_s:.1f} s)"
            )
        if done:
            done(i, len(table), rec)
        out.append(rec)
    return out
