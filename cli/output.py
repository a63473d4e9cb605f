"""How the ``softlube`` command line prints and writes: aligned key/value tables, and the
``solve --profile FILE`` writers (CSV or ``.npz``, chosen by the file's extension).

A profile holds, at the solver's nodes x (lengths in units of ell), the pressure p (units
3L/(4 ell)), the film height h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c (units
ell^2/(2R)), the cumulative drag D(x) = int_{-inf}^x [lam/(6h) - h p'/2 - h_top' p] ds
(D(+inf) = drag, mu 2R/ell = (3/4) drag) and the cumulative lift L(x) = int_{-inf}^x p ds
(L(+inf) = 4/3): the arrays of ``Solution.x, .p, .h, .cumulative_drag(), .cumulative_lift()``.
Both cumulative arrays include the left far-field tail and stop at the last node (the right
tail beyond it is not in the file).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ..numerics.files import open_atomic

__all__ = [
    "PROFILE_COLUMNS",
    "PROFILE_FORMATS",
    "check_profile_path",
    "format_table",
    "write_profile",
]

PROFILE_COLUMNS = ("x", "p", "h", "cumulative_drag", "cumulative_lift")
PROFILE_FORMATS = (".csv", ".npz")

UNITS_NOTE = (
    "dimensionless: x in ell, p in 3L/(4 ell), h in ell^2/(2R); cumulative_drag "
    "D(x) (D(+inf) = drag, mu 2R/ell = 3/4 drag), cumulative_lift L(x) = int p "
    "(L(+inf) = 4/3); left far-field tails included, right tails not"
)


def format_table(rows) -> str:
    """``key  value`` lines, keys padded to one width, floats to 10 significant digits."""
    w = max(len(k) for k, _ in rows)
    out = []
    for k, v in rows:
        if isinstance(v, float):
            v = f"{v:.10g}"
        out.append(f"{k:<{w}}  {v}")
    return "\n".join(out)


def check_profile_path(path: str) -> Path:
    """The profile path, if its extension names a format; else ValueError naming --profile."""
    p = Path(path)
    if p.suffix.lower() not in PROFILE_FORMATS:
        raise ValueError(
            f"--profile must end in {' or '.join(PROFILE_FORMATS)} (CSV or numpy "
            f"npz, chosen by extension), got {path!r}"
        )
    return p


def _columns(sol) -> dict[str, np.ndarray]:
    xd, drag = sol.cumulative_drag()
    xl, lift = sol.cumulative_lift()
    if drag is None or lift is None:  # a Solution built without its cumulative arrays
        raise ValueError("--profile: this solution carries no cumulative drag/lift arrays")
    cols = {"x": sol.x, "p": sol.p, "h": sol.h, "cumulative_drag": drag, "cumulative_lift": lift}
    cols = {k: np.asarray(v, dtype=float) for k, v in cols.items()}
    n = cols["x"].size
    if any(v.shape != (n,) for v in cols.values()) or not (
        np.array_equal(xd, sol.x) and np.array_equal(xl, sol.x)
    ):
        raise ValueError("--profile: the solution's arrays are not on one set of nodes")
    return cols


def write_profile(path: Path, sol, *, version: str) -> None:
    """Write ``sol``'s profile to ``path`` (.csv or .npz), atomically (temp file + rename)."""
    cols = _columns(sol)
    meta = {
        "params": sol.params.to_dict(),
        "model": sol.model,
        "method": sol.method,
        "c": float(sol.c),
        "h_star": float(sol.h_star),
        "mu": float(sol.mu),
        "error_estimate": float(sol.error_estimate),
        "version": version,
    }
    path = check_profile_path(str(path))
    try:
        with open_atomic(path, "wb") as f:
            if path.suffix.lower() == ".csv":
                # column names first (np.genfromtxt(names=True), pandas and spreadsheets
                # read them), then comment lines, skipped by np.loadtxt/genfromtxt/pandas
                head = (
                    f"{','.join(PROFILE_COLUMNS)}\n# units: {UNITS_NOTE}\n"
                    f"# softlube {version}: {json.dumps(meta)}\n"
                )
                f.write(head.encode())
                data = np.column_stack([cols[k] for k in PROFILE_COLUMNS])
                np.savetxt(f, data, fmt="%.17g", delimiter=",")
            else:
                scalars = {k: np.asarray(v) for k, v in meta.items() if k != "params"}
                np.savez(
                    f,
                    **cols,
                    **scalars,
                    params=np.asarray(json.dumps(meta["params"])),
                    units=np.asarray(UNITS_NOTE),
                )
    except OSError as exc:
        raise ValueError(f"--profile: cannot write {str(path)!r}: {exc.strerror or exc}") from None


def _finite_or_none(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite_or_none(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite_or_none(x) for x in v]
    return v


def json_line(obj) -> str:
    """One line of strict JSON: non-finite floats (a nan residual, an infinite zone end)
    become null, since strict JSON has no NaN or Infinity."""
    return json.dumps(_finite_or_none(obj), allow_nan=False)
