"""`softlube verify --solver module:function` runs the user's code: whatever that code does on
a scene is that scene's record, and the run goes on (one FAIL record per scene for a solver
that exits, returns junk or prints under --json), never an empty "all passed".

The solvers below answer from the shipped table itself (the exact answer), so a record that
fails does so for what the solver did, not for its accuracy.
"""

import json
import sys
import textwrap

import pytest

from softlube.cli import app as cli
from softlube.verification.reference_table import check_solver, load_table

SCENES = {(s["lam"], s["alpha"], s["beta"], s["phase"]): s for s in load_table()["scenes"]}


def exact(lam, alpha, beta, phase):
    s = SCENES[(lam, alpha, beta, phase)]
    return s["c"], s["h_star"], s["mu"]


def _exit(*a):
    sys.exit(0)


JUNK = {
    "sys.exit(0)": (_exit, "the solver called sys.exit(0)"),
    "None": (lambda *a: None, "expected (c, h_star, mu), got NoneType"),
    "complex": (lambda *a: (1j, 2.0, 3.0), "c must be a real number, got complex"),
    "strings": (lambda *a: ("1", "2", "3"), "c must be a real number, got str"),
    "dict": (lambda *a: {"c": 1, "h_star": 2, "mu": 3}, "expected (c, h_star, mu), got dict"),
    "nan": (lambda *a: (float("nan"),) * 3, "c must be finite"),
    "bools": (lambda *a: (True, 1.0, 1.0), "c must be a real number, got bool"),
    "two values": (lambda *a: (1.0, 2.0), "got 2 values"),
}


def test_the_exact_answer_passes_every_scene():
    recs = check_solver(exact, 1e-9)
    assert len(recs) == len(SCENES) and all(r.passed for r in recs)


@pytest.mark.parametrize("name", list(JUNK))
def test_a_solver_that_exits_or_returns_junk_fails_every_scene_and_the_run_goes_on(name):
    fn, says = JUNK[name]
    recs = check_solver(fn, 1e-6)
    assert len(recs) == len(SCENES)  # every scene was run, none passed
    assert not any(r.passed for r in recs)
    assert all(says in r.evidence["error"] for r in recs), recs[0].evidence


def test_a_solver_that_fails_on_some_scenes_fails_only_those():
    def half(lam, alpha, beta, phase):
        if lam < 1:
            raise RuntimeError("not this one")
        return exact(lam, alpha, beta, phase)

    recs = check_solver(half, 1e-9)
    assert [r.passed for r in recs] == [s["lam"] >= 1 for s in load_table()["scenes"]]


def test_what_a_solver_prints_is_captured_and_fails_under_json(capfd):
    def chatty(*a):
        print("python-level")
        import os

        os.write(1, b"fd-level\n")
        return exact(*a)

    recs = check_solver(chatty, 1e-9)
    assert all(r.passed for r in recs)  # a table on stdout: printing is allowed, moved aside
    out, err = capfd.readouterr()
    assert out == "" and "python-level" in err and "fd-level" in err
    assert recs[0].evidence["stdout"] == "python-level\nfd-level\n"
    strict = check_solver(chatty, 1e-9, stdout_fails=True)
    assert not any(r.passed for r in strict)
    assert "printed to stdout" in strict[0].evidence["error"]
    capfd.readouterr()


def test_verify_solver_json_stays_one_json_document(tmp_path, monkeypatch, capfd):
    (tmp_path / "user_solver.py").write_text(
        textwrap.dedent("""
        import sys
        from softlube.verification.reference_table import load_table
        T = {(s["lam"], s["alpha"], s["beta"], s["phase"]): s for s in load_table()["scenes"]}
        def chatty(lam, alpha, beta, phase):
            print("debug output")
            s = T[(lam, alpha, beta, phase)]
            return s["c"], s["h_star"], s["mu"]
        def exits(*a):
            sys.exit(0)
        """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    assert cli.main(["verify", "--solver", "user_solver:exits"]) == 1  # was: exit 0, no output
    out, err = capfd.readouterr()
    assert f"0/{len(SCENES)} checks passed" in out and "sys.exit(0)" in err
    assert cli.main(["verify", "--solver", "user_solver:chatty", "--json"]) == 1
    out, _ = capfd.readouterr()
    recs = json.loads(out)  # one document: the solver's prints went to stderr
    assert len(recs) == len(SCENES) and not any(r["passed"] for r in recs)
    assert cli.main(["verify", "--solver", "user_solver:chatty"]) == 0
    capfd.readouterr()
