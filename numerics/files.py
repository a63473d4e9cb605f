"""Atomic file writes that never follow a planted file or symlink.

:func:`open_atomic` writes into a new temporary file in the target's directory, created with
O_EXCL under a random name (``tempfile.mkstemp``: nobody can plant a symlink at a name that
is not known in advance, and an existing file is never opened), then renames it over the
target (``os.replace``: atomic on POSIX and Windows; a symlink at the target is replaced,
not followed). A reader sees the old file or the whole new one; on any error the temporary
is removed and the target is untouched. (``asymptotics`` cannot import numerics: its cache
writer does the same with its own few lines.)
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["open_atomic"]


@contextlib.contextmanager
def open_atomic(path, mode: str = "w", *, fsync: bool = False, **kwargs):
    """``with open_atomic(path) as f: f.write(...)``: ``path`` is replaced when the block ends
    without an error (``mode`` "w" or "wb"; ``fsync=True`` flushes to the disk first)."""
    if mode not in ("w", "wb"):
        raise ValueError(f"mode must be 'w' or 'wb', got {mode!r}")
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            if fsync:
                fh.flush()
                os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
