"""``softlube.physical``: the same module as :mod:`softlube.numerics.physical` (SI units <->
lam, alpha, beta), importable under the short name (``import softlube.physical``)."""

import sys

from .numerics import physical as _physical

sys.modules[__name__] = _physical
