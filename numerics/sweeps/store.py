"""The result store of a sweep: one JSON file per point, written atomically.

Layout: ``DIR/points/<key>.json``, where ``key`` is the SHA-256 of the canonical JSON of
everything that changes the answer: the parameters (lam, alpha, beta, phase, as exact float
reprs) and the settings (model, method, tol, softlube version). A record is

    {"key", "params", "settings", "status": "ok" | "failed", "result" (Solution.to_dict()
     or null), "error" (type, message, diagnostics, or null), "start" ("neighbour" | "cold"),
     "checksum"}

with ``checksum`` the SHA-256 of the canonical JSON of the other fields. Writing goes to a
temporary file in the same directory, flushed and fsynced, then ``os.replace``d over the final
name (atomic on POSIX and Windows), and the directory is fsynced: a reader sees either no file
or a whole one, whatever kills the writer and when. A record whose JSON or checksum does not
verify (e.g. a disk that lied about fsync) is treated as missing and recomputed.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import time
import uuid
from pathlib import Path

__all__ = ["SweepStore", "point_key", "seal", "verify"]

_TMP_SUFFIX = ".tmp"
_STALE_S = 3600.0  # a temporary this old is abandoned whoever wrote it


def _canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True)


def point_key(params: dict, settings: dict) -> str:
    """SHA-256 hex key of (params, settings); floats enter by their exact repr."""
    p = {k: float(params[k]) for k in ("lam", "alpha", "beta", "phase")}
    return hashlib.sha256(_canonical({"params": p, "settings": settings}).encode()).hexdigest()


def seal(record: dict) -> dict:
    """The record with its checksum field set."""
    body = {k: v for k, v in record.items() if k != "checksum"}
    return {**body, "checksum": hashlib.sha256(_canonical(body).encode()).hexdigest()}


def verify(record) -> bool:
    """True if ``record`` is a dict whose checksum matches its other fields."""
    if not isinstance(record, dict) or "checksum" not in record:
        return False
    return seal(record)["checksum"] == record["checksum"]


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
        self.points.mkdir(parents=True, exist_ok=True)
        self._clean_stale_temporaries()

    def path(self, key: str) -> Path:
        return self.points / f"{key}.json"

    def write(self, record: dict) -> Path:
        """Seal and write ``record`` atomically (temp file, fsync, os.replace, fsync dir)."""
        record = seal(record)
        final = self.path(record["key"])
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
        """The verified record for ``key``, or None (absent, unreadable or corrupt)."""
        try:
            record = json.loads(self.path(key).read_text())
        except (FileNotFoundError, ValueError, UnicodeDecodeError):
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
