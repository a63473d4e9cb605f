"""Progress bars of the long commands (sweep, figures, verify, bench, ``--speeds``): a tqdm
bar on stderr when stderr is a terminal, and nothing otherwise (under ``--json``, in a pipe,
in CI logs), so that stdout stays exactly the command's output.
"""

from __future__ import annotations

import sys

__all__ = ["NullBar", "bar_enabled", "progress_bar"]


class NullBar:
    """The stand-in when no bar is shown: accepts tqdm's calls and does nothing."""

    total = None

    def update(self, n=1):
        pass

    def set_postfix_str(self, s="", refresh=True):
        pass

    def refresh(self):
        pass

    def write(self, s):
        print(s, file=sys.stderr)

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


def bar_enabled(a=None) -> bool:
    """A bar is shown when stderr is a terminal and the command was given neither --json nor
    --no-progress."""
    if a is not None and (getattr(a, "json", False) or getattr(a, "no_progress", False)):
        return False
    return sys.stderr.isatty()


def progress_bar(desc: str, total: int | None = None, *, enabled: bool = True, unit="it"):
    """A tqdm bar on stderr (``enabled`` and stderr a terminal), else a :class:`NullBar`."""
    if not (enabled and sys.stderr.isatty()):
        return NullBar()
    from tqdm import tqdm

    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True)
