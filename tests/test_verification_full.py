"""The full verification group (slow: run with --runslow): each record passed."""

import json

import pytest

from softlube.verification import VERDICTS, checks_of

FULL_ONLY = [n for n in checks_of("full") if n not in checks_of("quick")]


@pytest.mark.slow
@pytest.mark.parametrize("name", FULL_ONLY)
def test_full_check_passes(name):
    rec = checks_of("full")[name]()
    assert rec.passed, f"{name}: measured {rec.measured}, tolerance {rec.tolerance} ({rec.why})"
    if name.startswith(("claim", "erratum")):
        assert rec.verdict in VERDICTS
    json.dumps(rec.to_dict(), allow_nan=False)
