"""Output paths are checked before any work starts: a run never computes for minutes and then
finds that it cannot write its result.

:func:`check_outputs` looks at the parsed options that name outputs (``--out`` and
``--store``: directories; ``--profile`` and ``--plot``: files) and raises ValueError naming
the option when the path cannot be written: a directory option naming an existing
non-directory, a parent that is not a directory, a read-only or virtual filesystem, no
permission. Writability is probed the only reliable way, by creating (and removing) a new
file with a random name (O_EXCL) in the directory that will hold the output, or in its
nearest existing ancestor when the directory is yet to be created. Nothing else is created.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["DIRECTORY_OPTIONS", "FILE_OPTIONS", "check_outputs", "writable_dir", "writable_file"]

#: argparse dest -> option, for options naming an output directory / an output file
DIRECTORY_OPTIONS = {"out": "--out", "store": "--store"}
FILE_OPTIONS = {"profile": "--profile", "plot": "--plot"}


def _probe(directory: Path, option: str, path) -> None:
    """ValueError unless a new file can be created in the existing ``directory``."""
    try:
        fd, name = tempfile.mkstemp(prefix=".softlube-probe-", dir=directory)
    except OSError as exc:
        raise ValueError(
            f"{option}: cannot write to {str(path)!r} ({exc.strerror or exc} in {str(directory)!r})"
        ) from None
    os.close(fd)
    with contextlib.suppress(OSError):
        os.unlink(name)


def _nearest_existing(path: Path) -> Path:
    p = path.absolute()
    while not p.exists() and p != p.parent:
        p = p.parent
    return p


def writable_dir(path, option: str) -> Path:
    """``path`` as a Path if it is (or can be created as) a writable directory."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise ValueError(f"{option} must name a directory, got {str(path)!r} (an existing file)")
    base = p if p.is_dir() else _nearest_existing(p)
    if not base.is_dir():
        raise ValueError(
            f"{option}: cannot create {str(path)!r} ({str(base)!r} is not a directory)"
        )
    _probe(base, option, path)
    return p


def writable_file(path, option: str) -> Path:
    """``path`` as a Path if a file can be written there (its directory exists and is
    writable, and the path is not a directory)."""
    p = Path(path)
    if p.is_dir():
        raise ValueError(f"{option} must name a file, got {str(path)!r} (a directory)")
    parent = p.absolute().parent
    if not parent.is_dir():
        raise ValueError(
            f"{option}: cannot write {str(path)!r} (its directory {str(parent)!r} does not exist)"
        )
    _probe(parent, option, path)
    return p


def check_outputs(args) -> None:
    """Check every output option set in the parsed ``args`` (module docstring)."""
    for dest, option in DIRECTORY_OPTIONS.items():
        value = getattr(args, dest, None)
        if isinstance(value, (str, os.PathLike)):
            writable_dir(value, option)
    for dest, option in FILE_OPTIONS.items():
        value = getattr(args, dest, None)
        if isinstance(value, (str, os.PathLike)):
            writable_file(value, option)
