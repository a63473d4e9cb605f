"""The result store of a sweep: one JSON file per point, written atomically.

Layout: ``DIR/points/<key>.json``, where ``key`` is the SHA-256 of the canonical JSON of
everything that changes the answer: the parameters (lam, alpha, beta, phase, as exact float
reprs) and the settings (model, method, tol, softlube version). A record is

    {"key", "params", "settings", "status": "ok" | "failed", "result" (Solution.to_dict()
     or null), "error" (type, message, diagnostics, or null), "start" ("neighbour" | "cold"),
     "checksum"}

with ``checksum`` the SHA-256 of the canonical JSON of the other fields. Writing goes to a
new temporary file in the same directory (O_EXCL, a random name), flushed and fsynced, then
``os.replace``d over the final name (atomic on POSIX and Windows), and the directory is
fsynced: a reader sees either no file or a whole one, whatever kills the writer and when.

What is served. A record is served only if it is a regular file of at most MAX_RECORD_BYTES
whose JSON parses, whose checksum matches and whose key is its name. Anything else at a
record path (a torn or truncated write, a hand edit, a directory, a symlink loop, a FIFO,
JSON nested too deeply to parse) is treated as missing and recomputed; an obstacle that
would stop the new record from being written (a directory at its path, a file named
``points``) is moved aside to ``NAME.damaged-<random>``, never deleted. The checksum detects
corruption, not forgery: it is not keyed, so a file rewritten on purpose with a matching
checksum is served. No key would change that here: a secret stored beside the records can be
read by whoever can write them, and softlube has no place out of that user's reach.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import stat
import time
import uuid
from pathlib import Path

__all__ = ["SweepStore", "key_settings", "point_key", "seal", "settings_digest", "verify"]

_TMP_SUFFIX = ".tmp"
_STALE_S = 3600.0  # a temporary this old is abandoned whoever wrote it
MAX_RECORD_BYTES = 1 << 20  # records are a few kB (a failed point's traceback is cut at 4 kB)


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True)


def point_key(params: dict, settings: dict) -> str:
    """SHA-256 hex key of (params, settings); floats enter by their exact repr."""
    p = {k: float(params[k]) for k in ("lam", "alpha", "beta", "phase")}
    return hashlib.sha256(_canonical({"params": p, "settings": settings}).encode()).hexdigest()


def settings_digest(settings) -> str:
    """SHA-256 (16 hex digits) of the solver settings' field values: part of the key."""
    body = json.dumps(dataclasses.asdict(settings), sort_keys=True, default=repr)
    return hashlib.sha256(body.encode()).hexdigest()[:16]


def key_settings(model, method, tol, settings) -> dict:
    """Everything besides the parameters that changes a point's answer: part of its key."""
    from ... import __version__

    return {
        "model": model,
        "method": method,
        "tol": tol,
        "version": __version__,
        "solver_settings": settings_digest(settings),
    }


def seal(record: dict) -> dict:
    """The record with its checksum field set."""
    body = {k: v for k, v in record.items() if k != "checksum"}
    return {**body, "checksum": hashlib.sha256(_canonical(body).encode()).hexdigest()}


def verify(record) -> bool:
    """True if ``record`` is a dict whose checksum matches its other fields."""
    if not isinstance(record, dict) or "checksum" not in record:
        return False
    return seal(record)["checksum"] == record["checksum"]


def _move_aside(path: Path) -> None:
    """Rename ``path`` to ``path.damaged-<random>`` (kept for inspection, never deleted)."""
    with contextlib.suppress(FileNotFoundError):
        os.replace(path, path.with_name(f"{path.name}.damaged-{uuid.uuid4().hex[:12]}"))


def _pid_alive(pid: int) -> bool:
    if os.name == "nt":  # os.kill(pid, 0) would terminate the process there
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class SweepStore:
    """A directory of sealed point records (see the module docstring)."""

    def __init__(self, root):
        self.root = Path(root)
        self.points = self.root / "points"
        if not self.points.is_dir() and (self.points.exists() or self.points.is_symlink()):
            _move_aside(self.points)  # a file, a dangling link or a loop named "points"
        try:
            self.points.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ValueError(
                f"store {str(self.root)!r} cannot hold a sweep store: {exc.strerror or exc}"
            ) from None
        self._clean_stale_temporaries()

    def path(self, key: str) -> Path:
        return self.points / f"{key}.json"

    def write(self, record: dict) -> Path:
        """Seal and write ``record`` atomically (temp file, fsync, os.replace, fsync dir)."""
        record = seal(record)
        final = self.path(record["key"])
        if final.is_dir() and not final.is_symlink():  # os.replace cannot replace a directory
            _move_aside(final)
        tmp = self.points / f".{record['key']}.{os.getpid()}.{uuid.uuid4().hex}{_TMP_SUFFIX}"
        data = (_canonical(record) + "\n").encode()
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, final)
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise
        self._fsync_dir()
        return final

    def read(self, key: str) -> dict | None:
        """The verified record for ``key``, or None (absent, unreadable, not a regular file,
        too large, corrupt: see the module docstring)."""
        path = self.path(key)
        try:
            st = os.stat(path)  # follows a symlink; a loop is an OSError
            if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_RECORD_BYTES:
                return None
            record = json.loads(path.read_text())
        except (OSError, ValueError, RecursionError):  # UnicodeDecodeError is a ValueError
            return None
        return record if verify(record) and record.get("key") == key else None

    def records(self) -> list[dict]:
        """Every verified record in the store (corrupt or partial files are skipped)."""
        out = []
        for f in sorted(self.points.glob("*.json")):
            rec = self.read(f.stem)
            if rec is not None:
                out.append(rec)
        return out

    def _fsync_dir(self):
        try:
            fd = os.open(self.points, os.O_RDONLY)
        except OSError:  # e.g. Windows: directories cannot be opened
            return
        try:
            os.fsync(fd)
        except OSError:
            pass
        finally:
            os.close(fd)

    def _clean_stale_temporaries(self):
        """Remove temporaries left by writers that no longer run (killed mid-write): their
        process is gone, or (where that cannot be asked) they are over an hour old."""
        now = time.time()
        for f in self.points.glob(f".*{_TMP_SUFFIX}"):
            parts = f.name.split(".")
            try:
                pid = int(parts[2])
                old = now - f.stat().st_mtime > _STALE_S
            except (IndexError, ValueError, FileNotFoundError):
                continue
            if old or not _pid_alive(pid):
                with contextlib.suppress(FileNotFoundError):
                    f.unlink()
