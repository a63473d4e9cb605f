"""One line on stderr before numba compiles softlube's loops (the first solve after an
install, or after the kernels' source changed: ~10 s once; later runs load the compiled code
from numba's on-disk cache and print nothing).

numba announces each compilation through its event API (``numba.core.event``, event
"numba:compile", triggered only on a cache miss); :func:`install` registers a listener that
prints the notice at the first compilation of a function of
:mod:`softlube.numerics.discretisation.kernels` in this process, and is silent afterwards.
"""

from __future__ import annotations

import sys

from numba.core import event

__all__ = ["NOTICE", "install"]

NOTICE = (
    "softlube: compiling the solver's loops with numba (once after installing; "
    "about 10 s, then cached on disk)"
)


class _Notice(event.Listener):
    def __init__(self, module: str):
        self.module = module
        self.done = False

    def on_start(self, ev):
        dispatcher = (ev.data or {}).get("dispatcher")
        func = getattr(dispatcher, "py_func", None)
        if self.done or getattr(func, "__module__", None) != self.module:
            return
        self.done = True  # (unregistering here would edit the list numba is iterating)
        print(NOTICE, file=sys.stderr, flush=True)

    def on_end(self, ev):
        pass


def install(module: str) -> None:
    """Print :data:`NOTICE` before the first compilation of a numba function of ``module``."""
    event.register("numba:compile", _Notice(module))
