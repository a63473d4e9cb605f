"""The table of every derived constant (what `softlube constants --json` prints).

Each entry: {'exact': str(sympy expr) or None, 'value': float, 'description': str,
'accuracy': float or None}. 'accuracy' is None for exact constants; for numeric ones it is an
estimate of the absolute error.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.metadata
import json
import os
import stat
import sys
import tempfile
from pathlib import Path

import sympy as sp

_LARGE_LAM_DESCRIPTIONS = {
    "c_large_lam_prefactor": "|c| ~ K lam^(4/7), K = (L0/48)^(2/7)",
    "c_large_lam_exponent": "exponent of lam in |c|",
    "mu_large_lam_prefactor": "mu 2R/ell ~ K lam^(5/7), K = (D0/8)(48/L0)^(1/7)",
    "mu_large_lam_exponent": "exponent of lam in mu 2R/ell",
    "c_large_lam_beta2_relative": "|c| = |c|_0 (1 + k beta^2/|c|_0^2): k = L2/(14 L0)",
    "mu_large_lam_beta2_relative": ("mu = mu_0 (1 + k beta^2/|c|_0^2): k = D2/(4D0) - L2/(28L0)"),
    "mu_large_lam_beta2_prefactor": "(mu - mu0) 2R/ell ~ K beta^2 lam^(-3/7)",
    "mu_large_lam_beta2_exponent": "exponent of lam in (mu - mu0)",
    "Lambda0_prefactor": "Lambda = K lam^(-3/7) on the smooth large-lam branch",
    "c_large_lam_Lambda2_relative": "|c| = |c|_0 (1 + k Lambda0^2): k = (2/7) Llam2/L0",
    "mu_large_lam_Lambda2_relative": ("mu = mu_0 (1 + k Lambda0^2): k = Dlam2/D0 - Llam2/(7L0)"),
}

_DRY_DESCRIPTIONS = {
    "dry_C_prefactor": "dry, beta >> 1, alpha -> 0: c + beta/2 = K beta^(1/4)",
    "dry_C_exponent": "exponent of beta in c + beta/2",
    "dry_C_correction": "next term: c + beta/2 = K beta^(1/4) + K1 beta^(-1/2)",
    "dry_n_prefactor": "number of patches n = K alpha^-1 beta^(1/8)",
    "dry_width_prefactor": "mean full patch width l_f = K alpha beta^(-3/8)",
    "dry_total_width_prefactor": "total contact width n l_f = K beta^(-1/4)",
}


def _entry(expr, description, accuracy=None, value=None):
    if expr is None:
        return {
            "exact": None,
            "value": float(value),
            "description": description,
            "accuracy": accuracy,
        }
    return {
        "exact": str(expr),
        "value": float(sp.N(expr, 30)) if value is None else float(value),
        "description": description,
        "accuracy": accuracy,
    }


@functools.cache
def _base_table() -> dict:
    from . import dry_scaling, finite_ahat, large_lambda, small_deformation, small_lambda, two_scale

    D = small_deformation.drag_coefficients()
    L = small_deformation.lift_coefficients()
    t = {}
    t["Hstar0"] = _entry(
        small_deformation.flux_height(0), "smooth rigid flux height H*_0 (fixed-gap)"
    )
    t["D0"] = _entry(D[0], "smooth drag coefficient, D = int[1/H + H P'/2] dX at Lambda -> 0")
    t["L0"] = _entry(L[0], "smooth lift coefficient, int P_1 dX (L = Lambda L0 + ...)")
    t["Dlam2"] = _entry(
        D[2],
        "Lambda^2 coefficient of the smooth drag coefficient; "
        "Lambda = lam/(6|c|^{5/2}) (fixed-load variables)",
    )
    t["Llam2"] = _entry(L[2], "Lambda^2 coefficient of the smooth lift coefficient, int P_3 dX")
    t["Hstar_lam2"] = _entry(
        small_deformation.flux_height(2), "Lambda^2 term of the smooth flux height"
    )
    for key, which, p, desc in (
        ("D2", "D", 2, "eps^2 drag coefficient, ahat -> 0 (eps = beta/(2|c|)); paper fit 3pi/2"),
        ("L2", "L", 2, "eps^2 lift coefficient, ahat -> 0; paper fit 3pi/2"),
        ("D4", "D", 4, "eps^4 drag coefficient, ahat -> 0"),
        ("L4", "L", 4, "eps^4 lift coefficient, ahat -> 0"),
        ("Hstar_eps2", "Hstar", 2, "eps^2 term of the flux height, ahat -> 0"),
    ):
        t[key] = _entry(two_scale.coefficient(which, p), desc)
    t["L2_ahat2_coefficient"] = _entry(
        finite_ahat.lift_eps2_ahat_series_coefficient(2),
        "c2 in L2(ahat) = L2 + c2 ahat^2 + c4 ahat^4 + ... (+ exponentially small)",
    )
    t["L2_ahat4_coefficient"] = _entry(
        finite_ahat.lift_eps2_ahat_series_coefficient(4), "c4 in the same expansion"
    )
    t["D1_decay_rate"] = _entry(sp.pi, "D1, L1 ~ poly(k) exp(-k), k = pi/ahat: rate pi in 1/ahat")
    for laws, descriptions in (
        (large_lambda.laws(), _LARGE_LAM_DESCRIPTIONS),
        (dry_scaling.laws(), _DRY_DESCRIPTIONS),
    ):
        for key, v in laws.items():
            t[key] = _entry(v, descriptions[key])
    t["small_lam_hstar_prefactor"] = _entry(
        small_lambda.hstar_prefactor(), "smooth, lam -> 0: h* ~ K lam^(1/2) (leading order)"
    )
    t["small_lam_mu_prefactor"] = _entry(
        small_lambda.mu_prefactor(), "smooth, lam -> 0: mu 2R/ell ~ K lam^(1/2) (leading order)"
    )
    t["small_lam_gap_prefactor"] = _entry(
        small_lambda.gap_prefactor(), "smooth, lam -> 0: 1 - c ~ K lam^(1/2) (leading order)"
    )
    return t


# ---------------------------------------------------------------------------- disk cache
# A cache file is an envelope {"schema", "version", "key", "sha256", "table"}; it is served
# only if every field matches what this code would write (sha256 of the canonical JSON of
# the table). Anything else (edited, truncated, another version's file, a bare table, a
# directory or FIFO at its path) is rebuilt and overwritten, never served. The checksum
# detects corruption, not forgery: it is not keyed, so a table rewritten on purpose with a
# matching checksum is served. A key would not change that: a secret kept beside the cache
# is readable by whoever can write the cache, and there is no place out of that user's
# reach (whoever can write the cache directory can change what softlube reads).
CACHE_SCHEMA = "softlube.constants_table/1"
# ahat of the finite-pattern entries: the quadrature of L2_ahat changes by < 1e-13 under
# refinement up to ahat = 40 and returns nan from ahat ~ 50 (its window |X| <= 60 then holds
# about one period); the closed forms of D1, L1, D2_ahat raise (mpmath ZeroDivisionError) at
# ahat = 1e-100; below 1e-6 nothing is left to resolve (D1, L1 underflow to 0 below ahat ~
# 0.005, D2_ahat and L2_ahat are within O(ahat^2) < 1e-11 of their ahat -> 0 limits)
AHAT_RANGE = (1e-6, 10.0)
CACHE_ENV = "SOFTLUBE_CACHE_DIR"
FIRST_RUN_SECONDS = 10  # measured 5.4-7.7 s wall for `softlube constants` on a shared 2-core box
_ENTRY_FIELDS = {"exact", "value", "description", "accuracy"}


def cache_dir() -> Path | None:
    """Directory of the on-disk cache, or None if disabled.

    ``$SOFTLUBE_CACHE_DIR`` if set ('' disables the cache); else the user cache directory
    for "softlube" from platformdirs (on Linux ``$XDG_CACHE_HOME/softlube``, by default
    ``~/.cache/softlube``).
    """
    env = os.environ.get(CACHE_ENV)
    if env is not None:
        return Path(env) if env else None
    try:
        import platformdirs
    except ImportError:  # a declared dependency; this only covers --no-deps installs
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        return Path(base) / "softlube"
    return Path(platformdirs.user_cache_dir("softlube", appauthor=False))


def _source_hash() -> str:
    h = hashlib.sha256()
    for f in sorted(Path(__file__).parent.glob("*.py")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()[:16]


def _version() -> str | None:
    try:
        return importlib.metadata.version("softlube")
    except importlib.metadata.PackageNotFoundError:
        return None


def _cache_key(ahat: float | None) -> str:
    return f"{_source_hash()}-{'none' if ahat is None else repr(ahat)}"


def cache_path(ahat: float | None = None) -> Path | None:
    """The cache file for ``constants_table(ahat)`` (None if the cache is disabled)."""
    cdir = cache_dir()
    return None if cdir is None else cdir / f"constants-{_cache_key(ahat)}.json"


def _table_sha256(table: dict) -> str:
    canonical = json.dumps(table, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(canonical.encode()).hexdigest()


def _envelope(table: dict, ahat: float | None) -> dict:
    return {
        "schema": CACHE_SCHEMA,
        "version": _version(),
        "key": _cache_key(ahat),
        "sha256": _table_sha256(table),
        "table": table,
    }


def _read_cache(path: Path, ahat: float | None) -> tuple[dict | None, str]:
    """(table, "") if ``path`` holds exactly what this code writes for ahat, else
    (None, why not)."""
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a directory, a FIFO (would block)
            return None, "not a regular file"
        env = json.loads(path.read_text())
    except FileNotFoundError:
        return None, ""
    except (OSError, ValueError, RecursionError) as exc:  # a symlink loop, deep nesting
        return None, f"unreadable ({type(exc).__name__})"
    if not isinstance(env, dict) or env.get("schema") != CACHE_SCHEMA:
        return None, "not a softlube cache envelope"
    if env.get("key") != _cache_key(ahat) or env.get("version") != _version():
        return None, "written by another version"
    table = env.get("table")
    if not (
        isinstance(table, dict)
        and table
        and all(isinstance(e, dict) and set(e) == _ENTRY_FIELDS for e in table.values())
    ):
        return None, "table malformed"
    try:
        ok = _table_sha256(table) == env.get("sha256")
    except ValueError:  # NaN/inf smuggled in
        ok = False
    return (table, "") if ok else (None, "checksum mismatch (edited or corrupted)")


def _write_cache(path: Path, table: dict, ahat: float | None) -> None:
    """Write the envelope atomically: a new temporary file (O_EXCL, random name: a planted
    file or symlink is never followed) renamed over ``path``; a cache that cannot be written
    (read-only, full, not a directory) is skipped."""
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "w") as fh:
            fh.write(json.dumps(_envelope(table, ahat)))
        os.replace(tmp, path)
    except OSError:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _announce(path: Path | None, why: str) -> None:
    """One line on stderr before the slow first derivation (the only slow part)."""
    if _base_table.cache_info().currsize:
        return
    what = f"softlube: deriving the asymptotic constants (~{FIRST_RUN_SECONDS} s"
    if path is None:
        line = f"{what}; disk cache disabled by {CACHE_ENV}='')"
    elif why:
        line = f"{what}): cache file {path} is invalid ({why}), rebuilding it"
    else:
        line = f"{what}, first run); caching them in {path.parent}"
    print(line, file=sys.stderr, flush=True)


def constants_table(ahat: float | None = None) -> dict[str, dict]:
    """Every derived constant; with ahat, also D1, L1, D2_ahat, L2_ahat at that ahat.

    Finite-ahat entries: 'exact' is the closed form in the symbol ahat (phase-0 cosine pattern),
    'value' its value at the given ahat; L2_ahat is numeric ('exact' None), its 'accuracy' is
    the change under grid refinement (or the series remainder).

    Results are cached on disk (see :func:`cache_dir`; keyed by the source of this package and
    ahat, written atomically, checksummed against corruption: a torn, truncated or hand-edited
    file is rebuilt, never served; the checksum is not a signature, see the notes above
    CACHE_SCHEMA). The first call derives everything (about ten seconds) and says so in one
    line on stderr. ``ahat`` must lie in AHAT_RANGE = [1e-6, 10] (ValueError otherwise).
    """
    if ahat is not None:
        lo, hi = AHAT_RANGE
        try:
            ok = not isinstance(ahat, (bool, str)) and lo <= float(ahat) <= hi
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ValueError(f"ahat must be a number in [{lo:g}, {hi:g}], got {ahat!r}")
        ahat = float(ahat)
    path = cache_path(ahat)
    why = ""
    if path is not None:
        table, why = _read_cache(path, ahat)
        if table is not None:
            return table
    _announce(path, why)
    table = _compute_table(ahat)
    if path is not None:
        _write_cache(path, table, ahat)
    return table


def _compute_table(ahat: float | None) -> dict[str, dict]:
    table = {k: dict(v) for k, v in _base_table().items()}
    if ahat is None:
        return table
    from . import finite_ahat as fa

    def closed(expr):
        return sp.simplify(expr.subs(fa.k, sp.pi / fa.ahat))

    L2v, L2err = fa.lift_eps2(ahat)
    table["D1"] = _entry(
        closed(fa.drag_eps1_exact()),
        f"O(eps) drag coefficient at ahat={ahat}",
        value=fa.drag_eps1(ahat),
    )
    table["L1"] = _entry(
        closed(fa.lift_eps1_exact()),
        f"O(eps) lift coefficient at ahat={ahat}",
        value=fa.lift_eps1(ahat),
    )
    table["D2_ahat"] = _entry(
        closed(fa.drag_eps2_exact()),
        f"eps^2 drag coefficient at ahat={ahat}",
        value=fa.drag_eps2(ahat),
    )
    table["L2_ahat"] = _entry(
        None,
        f"eps^2 lift coefficient at ahat={ahat} (quadrature, or the "
        "ahat^2 series below ahat = 0.04)",
        accuracy=L2err,
        value=L2v,
    )
    return table
