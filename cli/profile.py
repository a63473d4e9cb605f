"""``softlube solve --profile FILE``: the solution's profile as a CSV (with a JSON sidecar) or
an ``.npz``, chosen by the file's extension.

A profile holds, at the solver's nodes, the columns

    x                  position, in ell (the smooth dry contact's half-length)
    p                  pressure, in 3L/(4 ell)
    h                  film thickness h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c,
                       in ell^2/(2R)
    cumulative_drag    D(x) = int_{-inf}^x [lam/(6h) - h p'/2 - h_top' p] ds, the rescaled drag
                       on the cylinder (mu 2R/ell = (3/4) D(+inf))
    cumulative_lift    L(x) = int_{-inf}^x p ds (L(+inf) = 4/3)

or, under ``--physical``, the same in SI units: ``x_m``, ``p_Pa``, ``h_m``,
``cumulative_friction_N_per_m`` (F(x) = (3L/4)(ell/2R) D(x)) and ``cumulative_load_N_per_m``
((3L/4) L(x)). The cumulative columns include the left far-field tail and stop at the last
node; their totals (both tails included: ``Solution.cumulative_drag()[1][-1]``) are in the
metadata under "totals".

FILE.csv is plain CSV: one header line of column names, then one row per node, so that
``pandas.read_csv(FILE)`` and ``numpy.genfromtxt(FILE, names=True, delimiter=",")`` read it
with no options; its metadata (parameters, model, results, the meaning and unit of each
column, the totals, the version) go to the sidecar FILE.csv.json. FILE.npz holds the columns
as arrays, the scalars ``model, method, c, h_star, mu, error_estimate, version, units``,
``params`` (JSON) and the whole metadata as JSON in ``metadata``. Both are written atomically.
"""

from __future__ import annotations

import json
from pathlib import Path

__all__ = ["PROFILE_FORMATS", "check_profile_path", "profile_columns", "write_profile"]

PROFILE_FORMATS = (".csv", ".npz")

#: column -> meaning and unit, dimensionless and SI
COLUMNS = {
    "x": "position x, in ell = (3LRK/2)^(1/3)",
    "p": "pressure p, in 3L/(4 ell)",
    "h": "film thickness h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c, in ell^2/(2R)",
    "cumulative_drag": "drag on the cylinder from -inf to x, D(x); mu 2R/ell = (3/4) D(+inf)",
    "cumulative_lift": "lift from -inf to x, L(x) = int p ds; L(+inf) = 4/3",
    "theta": "liquid fraction theta (the cavitation model; 1 in a full film)",
}
SI_COLUMNS = {
    "x_m": "position x [m]",
    "p_Pa": "pressure p [Pa]",
    "h_m": "film thickness h [m]",
    "cumulative_friction_N_per_m": "friction force on the cylinder from -inf to x "
    "[N/m], (3L/4)(ell/2R) D(x)",
    "cumulative_load_N_per_m": "load carried from -inf to x [N/m], (3L/4) L(x)",
    "theta": "liquid fraction theta (the cavitation model; 1 in a full film)",
}


def check_profile_path(path: str) -> Path:
    """The profile path, if its extension names a format; else ValueError naming --profile."""
    p = Path(path)
    if p.suffix.lower() not in PROFILE_FORMATS:
        raise ValueError(
            f"--profile must end in {' or '.join(PROFILE_FORMATS)} (CSV or numpy "
            f"npz, chosen by extension), got {path!r}"
        )
    return p


def profile_columns(sol, scales=None) -> tuple[dict, dict]:
    """({column: array at the nodes}, {"cumulative_...": total with both tails}) of ``sol``,
    dimensionless or (``scales``: a ``physical.Scales``) in SI units."""
    import numpy as np

    _, drag = sol.cumulative_drag()
    _, lift = sol.cumulative_lift()
    if drag is None or lift is None:  # a reduced model: no profile of the forces
        raise ValueError(
            f"--profile: model {sol.model!r} gives no cumulative drag and lift profile; "
            "use --model full"
        )
    x, p, h = (np.asarray(v, dtype=float) for v in (sol.x, sol.p, sol.h))
    drag, lift = np.asarray(drag, dtype=float), np.asarray(lift, dtype=float)
    if not x.shape == p.shape == h.shape == (drag.size - 1,) == (lift.size - 1,):
        raise ValueError("--profile: the solution's arrays are not on one set of nodes")
    if scales is None:
        values = (x, p, h, drag, lift)
        names = tuple(k for k in COLUMNS if k != "theta")
    else:
        force = 0.75 * scales.load
        values = (
            x * scales.half_length,
            p * scales.pressure,
            h * scales.depth,
            drag * force * scales.half_length / (2.0 * scales.radius),
            lift * force,
        )
        names = tuple(k for k in SI_COLUMNS if k != "theta")
    cols = {k: v for k, v in zip(names, values, strict=True)}
    totals = {k: float(cols[k][-1]) for k in names[3:]}
    cols = {k: (v if k not in totals else v[:-1]) for k, v in cols.items()}
    if getattr(sol, "theta", None) is not None:  # the cavitation model's liquid fraction
        cols["theta"] = np.asarray(sol.theta, dtype=float)
    return cols, totals


def _metadata(sol, version, columns, totals, extra) -> dict:
    return {
        "params": sol.params.to_dict(),
        "model": sol.model,
        "method": sol.method,
        "c": float(sol.c),
        "h_star": float(sol.h_star),
        "mu": float(sol.mu),
        "drag": float(sol.drag),
        "load": float(sol.load),
        "error_estimate": float(sol.error_estimate),
        **({"p_cav": float(sol.p_cav)} if hasattr(sol, "p_cav") else {}),
        "version": version,
        "columns": columns,
        "totals": totals,
        "totals_note": "the cumulative columns stop at the last node; the totals add the "
        "far-field tail beyond it",
        **extra,
    }


def _atomic(path: Path, write) -> None:
    """``write(f)`` into a new random temporary (O_EXCL), renamed over ``path``."""
    from ..numerics.files import open_atomic

    try:
        with open_atomic(path, "wb") as f:
            write(f)
    except OSError as exc:
        raise ValueError(f"--profile: cannot write {str(path)!r}: {exc.strerror or exc}") from None


def write_profile(path, sol, *, version: str, scales=None, extra: dict | None = None) -> list:
    """Write ``sol``'s profile to ``path`` (.csv + .csv.json sidecar, or .npz); dimensionless,
    or SI at ``scales``. ``extra``: more metadata (e.g. the contact). Returns the paths."""
    import numpy as np

    path = check_profile_path(str(path))
    cols, totals = profile_columns(sol, scales)
    meanings = {k: (COLUMNS if scales is None else SI_COLUMNS)[k] for k in cols}
    meta = _metadata(sol, version, meanings, totals, extra or {})
    if path.suffix.lower() == ".csv":
        data = np.column_stack(list(cols.values()))

        def write_csv(f):
            f.write((",".join(cols) + "\n").encode())
            np.savetxt(f, data, fmt="%.17g", delimiter=",")

        sidecar = path.with_name(path.name + ".json")
        _atomic(path, write_csv)
        _atomic(sidecar, lambda f: f.write((json.dumps(meta, indent=1) + "\n").encode()))
        return [path, sidecar]
    units = "; ".join(f"{k}: {v}" for k, v in meanings.items())
    scalars = {
        k: np.asarray(meta[k])
        for k in ("model", "method", "c", "h_star", "mu", "error_estimate", "p_cav")
        if k in meta
    }
    _atomic(
        path,
        lambda f: np.savez(
            f,
            **cols,
            **scalars,
            version=np.asarray(version),
            units=np.asarray(units),
            params=np.asarray(json.dumps(meta["params"])),
            metadata=np.asarray(json.dumps(meta)),
        ),
    )
    return [path]
