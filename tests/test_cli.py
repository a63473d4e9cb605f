"""The command-line contract: JSON fields, exit codes 0/2/3/4, one-line errors, defaults,
broken pipes, --version, -v logging, --profile, help texts."""

import argparse
import json
import re
import subprocess
import sys

import numpy as np
import pytest

from softlube import numerics as n
from softlube.cli import app as cli


def run(*args):
    """softlube in a fresh interpreter (`python -m softlube ARGS`): what the process does."""
    return subprocess.run(
        [sys.executable, "-m", "softlube", *args],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def run_main(capsys, *args):
    """The same command through cli.main in this process (what `python -m softlube` calls;
    a subprocess costs ~2-3 s of imports and numba's cache load): exit code, stdout, stderr.
    The process-level behaviour (exit status, pipes, the entry point) has its own tests."""
    capsys.readouterr()
    try:
        code = cli.main(list(args))
    except SystemExit as exc:  # argparse's --version, --help and usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return subprocess.CompletedProcess(args, code, out, err)


def test_solve_json_fields(capsys):
    r = run_main(
        capsys,
        "solve",
        "--lam",
        "2",
        "--alpha",
        "0.3",
        "--beta",
        "0.5",
        "--phase",
        "0.2",
        "--tol",
        "1e-6",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.strip().splitlines()
    assert len(lines) == 1
    d = json.loads(lines[0])
    for key in (
        "lam",
        "alpha",
        "beta",
        "phase",
        "model",
        "method",
        "c",
        "h_star",
        "mu",
        "load",
        "error_estimate",
        "nodes",
        "iterations",
        "wall_s",
    ):
        assert key in d, key
    assert (d["lam"], d["alpha"], d["beta"], d["phase"]) == (2.0, 0.3, 0.5, 0.2)
    assert d["method"] == "newton" and d["model"] == "full"
    assert abs(d["load"] - 4 / 3) < 1e-10 and d["error_estimate"] < 1e-6
    # the CLI reports what the library computes
    s = n.solve(n.Params(2.0, 0.3, 0.5, 0.2), tol=1e-6)
    assert d["mu"] == pytest.approx(s.mu, rel=1e-12)


def test_default_command_solves_the_profile_case(capsys):
    r = run_main(capsys)
    assert r.returncode == 0, r.stderr
    # one row per quantity: name, value, what it is (and its unit)
    rows = {ln.split()[0]: ln.split(None, 2)[1:] for ln in r.stdout.strip().splitlines()}
    assert float(rows["lam"][0]) == 0.5 and float(rows["alpha"][0]) == 0.1
    assert float(rows["beta"][0]) == 1.0 and float(rows["mu"][0]) > 0
    assert "mu 2R/ell" in rows["mu"][1] and "ell^2/(2R)" in rows["c"][1]
    assert "not under the error estimate" in rows["drag_shear"][1]


def test_dry_json(capsys):
    r = run_main(capsys, "dry", "--alpha", "0.1", "--beta", "4", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    for key in ("c", "n_patches", "mean_patch_width", "total_contact_width", "patches"):
        assert key in d
    assert d["n_patches"] == len(d["patches"])


@pytest.mark.parametrize(
    "args, name",
    [
        (["solve", "--lam", "-1"], "lam"),
        (["solve", "--lam", "nan"], "lam"),
        (["solve", "--alpha", "0"], "alpha"),
        (["solve", "--beta", "inf"], "beta"),
        (["solve", "--tol", "1"], "tol"),
        (["solve", "--method", "euler"], "method"),
        (["solve", "--lam", "fast"], "--lam"),
        (["dry", "--alpha", "-0.1"], "alpha"),
        (["constants", "--ahat", "-1"], "ahat"),
    ],
)
def test_bad_input_exit_2_one_line(args, name, capsys):
    # in-process (the same main() the console script calls; each subprocess costs ~2 s of
    # imports); the process-level exit status is checked once below
    try:
        code = cli.main([*args, "--json"])
    except SystemExit as exc:  # argparse's usage errors exit from inside main()
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], err
    assert "Traceback" not in err and out == ""


def test_bad_input_exit_2_from_the_process():
    # one case in a real process (the others run in-process above, through the same main)
    r = run("solve", "--lam", "-1", "--json")
    assert r.returncode == 2
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and "lam" in err[0], r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""


def test_non_convergence_exit_3(monkeypatch, capsys):
    def failing_solve(params, tol, method):
        raise n.ConvergenceError(
            "forced", residual=1e-3, iterations=7, params=params.to_dict(), stage="test stage"
        )

    monkeypatch.setattr(n, "solve", failing_solve)
    code = cli.main(["solve", "--lam", "0.5", "--json"])
    out, err = capsys.readouterr()
    assert code == 3
    assert (
        len(err.strip().splitlines()) == 1 and "residual 1.000e-03" in err and "iterations 7" in err
    )
    d = json.loads(out)
    assert d["converged"] is False and d["stage"] == "test stage" and d["iterations"] == 7


# ----------------------------------------------------------------- issue 7: what users expect


def run_shell(script):
    return subprocess.run(
        ["bash", "-c", f"set -o pipefail; {script}"],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_broken_pipe_reader_gone_before_output():
    # The reader closes its end before softlube writes anything (Python's start-up alone takes
    # longer than the close): every write then fails with EPIPE. Exit status 141 = 128 + SIGPIPE,
    # what a shell reports for any filter stopped by its reader (`yes | head -1` under
    # pipefail), and none of softlube's own codes 0/2/3/4, so a script can tell "the reader
    # stopped early" from success and from a solver failure. No traceback, no "Exception
    # ignored" from the interpreter's final flush: stderr stays empty.
    proc = subprocess.Popen(
        [sys.executable, "-m", "softlube"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    proc.stdout.close()
    err = proc.stderr.read()
    proc.stderr.close()
    code = proc.wait(timeout=600)
    assert err == ""
    assert code == cli.EXIT_BROKEN_PIPE == 141


@pytest.mark.parametrize("args", ["", "--json"])
def test_pipe_into_head_is_quiet(args):
    # the literal `softlube | head -1`: whether softlube's single flush happens before or after
    # head exits is a race (usually before: the output fits the 64 KiB pipe buffer), so the
    # status is 0 or 141; either way quiet, and head got the first line.
    r = run_shell(f"{sys.executable} -m softlube {args} | head -1")
    assert "Traceback" not in r.stderr and "Exception" not in r.stderr, r.stderr
    assert r.returncode in (0, 141), r.stderr
    assert len(r.stdout.splitlines()) == 1 and r.stdout.strip()


def test_version(capsys):
    # in-process; `python -m softlube --version` and the console script in a fresh
    # interpreter are tests/test_packaging.py's
    import softlube

    r = run_main(capsys, "--version")
    assert r.returncode == 0 and r.stderr == ""
    assert r.stdout == f"softlube {softlube.__version__}\n"
    assert re.fullmatch(r"\d+\.\d+\.\d+", softlube.__version__)


def test_default_command_takes_solve_options(capsys):
    r = run("--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert (d["lam"], d["alpha"], d["beta"], d["phase"]) == (0.5, 0.1, 1.0, 0.0)
    # the rest in-process (the same main(); a subprocess costs ~2 s of imports)
    assert cli.main(["solve", "--json"]) == 0
    explicit = json.loads(capsys.readouterr().out)
    assert {k: d[k] for k in ("c", "h_star", "mu")} == {
        k: explicit[k] for k in ("c", "h_star", "mu")
    }
    assert cli.main(["--lam", "2"]) == 0
    rows = {ln.split()[0]: ln.split()[1] for ln in capsys.readouterr().out.strip().splitlines()}
    assert float(rows["lam"]) == 2.0 and float(rows["beta"]) == 1.0


@pytest.mark.parametrize(
    "argv, routed",
    [
        ([], ["solve"]),
        (["--json"], ["solve", "--json"]),
        (["--lam", "2"], ["solve", "--lam", "2"]),
        (["-v", "--json"], ["solve", "-v", "--json"]),
        (["-vv", "dry", "--json"], ["dry", "-vv", "--json"]),
        (["--verbose", "constants"], ["constants", "--verbose"]),
        (["dry", "--beta", "4"], ["dry", "--beta", "4"]),
        (["--version"], ["--version"]),
        (["--help"], ["--help"]),
        (["sovle", "--json"], ["sovle", "--json"]),  # a typo is not silently routed to solve
    ],
)
def test_default_command_routing(argv, routed):
    assert cli._with_default_command(list(argv)) == routed


def test_mistyped_command_lists_the_valid_ones(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["sovle"])
    err = capsys.readouterr().err.strip().splitlines()
    assert exc.value.code == 2 and len(err) == 1
    assert all(c.name in err[0] for c in cli.COMMANDS)


def _log_lines(err):
    return [
        ln for ln in err.splitlines() if re.match(r"\d\d:\d\d:\d\d (INFO|DEBUG) softlube\.", ln)
    ]


def test_verbose_logs_on_stderr_and_leaves_stdout_alone(capsys):
    args = ("--lam", "2", "--tol", "1e-6", "--json")
    quiet, loud = run_main(capsys, *args), run_main(capsys, *args, "-v")
    assert quiet.returncode == loud.returncode == 0, loud.stderr
    assert quiet.stderr == ""  # silent by default
    lines = _log_lines(loud.stderr)
    assert lines and len(lines) == len(loud.stderr.splitlines()), loud.stderr
    assert all(" INFO " in ln for ln in lines)  # -v: INFO, not DEBUG
    assert any(" INFO softlube.numerics." in ln for ln in lines)  # the solver's own stages
    a, b = json.loads(quiet.stdout), json.loads(loud.stdout)
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b


def test_verbosity_levels(capsys):
    # the solver's own records: INFO for stages (start, continuation, refinement), DEBUG for
    # every Newton iteration's residual
    import logging

    for flags, info, debug in (([], False, False), (["-v"], True, False), (["-vv"], True, True)):
        assert cli.main(["--lam", "2", "--tol", "1e-6", *flags]) == 0
        lines = capsys.readouterr().err.splitlines()
        assert all(_log_lines(ln) for ln in lines), lines  # nothing but log records
        assert any(" INFO softlube.numerics." in ln for ln in lines) == info, lines
        assert (
            any(" DEBUG softlube.numerics." in ln and "residual" in ln for ln in lines) == debug
        ), lines
    assert not logging.getLogger("softlube").handlers  # the CLI removes its handler


def _read_profile(path):
    if path.suffix == ".csv":
        d = np.genfromtxt(path, delimiter=",", names=True)
        meta = json.loads(path.with_name(path.name + ".json").read_text())
        return {k: d[k] for k in d.dtype.names}, meta
    z = np.load(path)
    meta = {k: z[k].item() for k in ("model", "method", "c", "h_star", "mu", "version")}
    meta["params"] = json.loads(z["params"].item())
    return {k: z[k] for k in ("x", "p", "h", "cumulative_drag", "cumulative_lift")}, meta


@pytest.mark.parametrize("ext", [".csv", ".npz"])
def test_profile_round_trip_is_lossless(ext, tmp_path, monkeypatch, capsys):
    solved, real_solve = [], n.solve

    def recording_solve(params, tol, method):
        solved.append(real_solve(params, tol=tol, method=method))
        return solved[-1]

    monkeypatch.setattr(n, "solve", recording_solve)
    path = tmp_path / f"profile{ext}"
    assert (
        cli.main(
            [
                "solve",
                "--lam",
                "2",
                "--alpha",
                "0.3",
                "--beta",
                "0.5",
                "--phase",
                "0.2",
                "--tol",
                "1e-6",
                "--profile",
                str(path),
            ]
        )
        == 0
    )
    capsys.readouterr()
    (s,), (cols, meta) = solved, _read_profile(path)
    lib = {
        "x": s.x,
        "p": s.p,
        "h": s.h,
        "cumulative_drag": s.cumulative_drag()[1][:-1],  # the nodes; [-1] is x = +inf
        "cumulative_lift": s.cumulative_lift()[1][:-1],
    }
    assert set(cols) == set(lib)
    for k in lib:  # %.17g and npz both round-trip every double exactly
        np.testing.assert_array_equal(cols[k], lib[k], err_msg=k)
    assert meta["params"] == s.params.to_dict() and meta["model"] == s.model
    assert (meta["c"], meta["h_star"], meta["mu"]) == (s.c, s.h_star, s.mu)


@pytest.mark.parametrize("ext", [".csv", ".npz"])
def test_profile_from_the_command_line(ext, tmp_path, capsys):
    lam, alpha, beta, phase = 2.0, 0.3, 0.5, 0.2
    path = tmp_path / f"profile{ext}"
    r = run_main(
        capsys,
        "solve",
        "--lam",
        "2",
        "--alpha",
        "0.3",
        "--beta",
        "0.5",
        "--phase",
        "0.2",
        "--tol",
        "1e-6",
        "--json",
        "--profile",
        str(path),
    )
    assert r.returncode == 0, r.stderr
    cols, meta = _read_profile(path)
    import softlube

    assert meta["version"] == softlube.__version__ and meta["mu"] == json.loads(r.stdout)["mu"]
    # the library at the same tol, in this process (deterministic: measured bit-identical;
    # 1e-12 as in test_solve_json_fields)
    s = n.solve(n.Params(lam, alpha, beta, phase), tol=1e-6)
    for k, v in (
        ("x", s.x),
        ("p", s.p),
        ("h", s.h),
        ("cumulative_drag", s.cumulative_drag()[1][:-1]),
        ("cumulative_lift", s.cumulative_lift()[1][:-1]),
    ):
        np.testing.assert_allclose(cols[k], v, rtol=1e-12, atol=0, err_msg=k)
    # the file is self-consistent: the film law h = p + x^2 + (beta/2) cos(pi x/alpha + phase) - c
    # with the file's own c (measured 1.1e-15 relative, h >= 0.40 here)
    x, p, h = cols["x"], cols["p"], cols["h"]
    film = p + x**2 + 0.5 * beta * np.cos(np.pi * x / alpha + phase) - meta["c"]
    assert np.max(np.abs(h - film) / h) < 1e-13
    # ... and the right far-field tails close the totals. For x > X, h ~ x^2 and
    # p ~ -lam/(3x^3), so int_X^inf p = -lam/(6X^2) and the cylinder-form drag integrand
    # lam/(6h) - h p'/2 - h_top' p ~ lam/(3x^2) integrates to lam/(3X), both with relative
    # corrections O(1/X^2) = 1.1e-3 at X = 30 (measured 4e-5 for the lift, 1.1e-5 for the drag).
    X = x[-1]
    assert X > 20
    lift_tail, drag_tail = -lam / (6 * X**2), lam / (3 * X)
    assert abs(cols["cumulative_lift"][-1] + lift_tail - 4 / 3) < abs(lift_tail) / X**2
    assert abs(cols["cumulative_drag"][-1] + drag_tail - 4 / 3 * meta["mu"]) < drag_tail / X**2


@pytest.mark.parametrize("name", ["profile.txt", "profile", "profile.csv.gz"])
def test_profile_bad_extension_exit_2(name, tmp_path, capsys):
    assert cli.main(["solve", "--profile", str(tmp_path / name)]) == cli.EXIT_USAGE == 2
    out, err = capsys.readouterr()
    err = err.strip().splitlines()
    assert out == "" and len(err) == 1
    assert "--profile" in err[0] and ".csv" in err[0] and ".npz" in err[0]
    assert not list(tmp_path.iterdir())


def test_profile_unwritable_exit_2(tmp_path, capsys):
    assert cli.main(["--tol", "1e-4", "--profile", str(tmp_path / "missing" / "p.csv")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--profile" in err[0] and "cannot write" in err[0]


def test_non_unique_exit_4(monkeypatch, capsys):
    from softlube.numerics import errors

    class NonUniqueSolutionError(n.ConvergenceError):  # stands in for the coming class
        pass

    monkeypatch.setattr(errors, "NonUniqueSolutionError", NonUniqueSolutionError, raising=False)

    def failing_solve(params, tol, method):
        raise NonUniqueSolutionError(
            "trapped open gap",
            residual=1e-12,
            iterations=3,
            params=params.to_dict(),
            stage="singular branch",
        )

    monkeypatch.setattr(n, "solve", failing_solve)
    code = cli.main(["--json"])
    out, err = capsys.readouterr()
    assert code == cli.EXIT_NONUNIQUE == 4
    assert len(err.strip().splitlines()) == 1 and "no unique steady state" in err
    assert "singular branch" in err and "iterations 3" in err
    d = json.loads(out)
    assert d["error_type"] == "NonUniqueSolutionError" and d["stage"] == "singular branch"


def _subparsers():
    ap = cli._build_parser()
    sub = next(a for a in ap._actions if isinstance(a, argparse._SubParsersAction))
    return ap, sub.choices


def test_every_help_shows_defaults_meaning_and_range():
    ap, subs = _subparsers()
    top = ap.format_help()
    for cmd in cli.COMMANDS:
        assert cmd.name in top
    assert "exit codes" in top and "4 no unique" in top and "mu 2R/ell" in top
    for name, sp in subs.items():
        text = " ".join(sp.format_help().split())  # undo the line wrapping
        for action in sp._actions:
            if not action.option_strings or action.nargs == 0:
                continue
            assert action.help and len(action.help) > 20, (name, action.dest)
            if action.default is not None:
                assert f"(default: {action.default})" in text, (name, action.dest)
    solve = " ".join(subs["solve"].format_help().split())
    for phrase in (
        "lam > 0",
        "alpha > 0",
        "2Rb/ell^2; any finite real",
        "phase); any finite real",
        "in [1e-12, 1e-2]",
        "{newton,bvp,shooting}",
        "mu 2R/ell",
        ".csv",
        ".npz",
        "-vv",
    ):
        assert phrase in solve, phrase
    assert "ahat in [1e-6, 10]" in " ".join(subs["constants"].format_help().split())


def test_a_subcommand_is_one_registration(monkeypatch, capsys):
    def add(ap):
        ap.add_argument("--n", type=int, default=3, help="how many lines to print, n >= 0")

    def handler(a):
        print("x\n" * a.n, end="")
        return 0

    extra = cli.Command("echo", "print n lines", "Prints n lines.", add, handler)
    monkeypatch.setattr(cli, "COMMANDS", (*cli.COMMANDS, extra))
    assert cli.main(["echo", "--n", "2"]) == 0
    assert capsys.readouterr().out == "x\nx\n"
    with pytest.raises(SystemExit):
        cli.main(["echo", "--help"])
    assert "(default: 3)" in capsys.readouterr().out


def test_ctrl_c_is_one_line_exit_130(monkeypatch, capsys):
    def interrupted_solve(params, tol, method):
        raise KeyboardInterrupt

    monkeypatch.setattr(n, "solve", interrupted_solve)
    assert cli.main([]) == cli.EXIT_INTERRUPTED == 130
    out, err = capsys.readouterr()
    assert out == "" and err == "softlube: interrupted\n"


def _strict_json(text):
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_failure_json_is_strict_when_the_residual_is_nan(monkeypatch, capsys):
    # a failure before any residual exists carries residual nan: printed as null
    def failing_solve(params, tol, method):
        raise n.ConvergenceError("forced", params=params.to_dict(), stage="test stage")

    monkeypatch.setattr(n, "solve", failing_solve)
    assert cli.main(["solve", "--json"]) == 3
    d = _strict_json(capsys.readouterr().out)
    assert d["residual"] is None and d["converged"] is False


def test_model_cavitation_and_p_cav(capsys):
    # the smooth cavitating cylinder at large lam (the Swift-Stieber regime): the film is
    # ruptured from the exit point to the right far field, so the zone's end is null in JSON
    r = run_main(
        capsys,
        "solve",
        "--model",
        "cavitation",
        "--lam",
        "100",
        "--beta",
        "0",
        "--tol",
        "1e-6",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    d = _strict_json(r.stdout)
    assert d["model"] == "cavitation" and d["p_cav"] == 0.0
    assert d["cavitated_zones"][-1][1] is None and d["cavitated_zones"][-1][0] > 0
    assert cli.main(["solve", "--model", "cavitation", "--p-cav", "1", "--json"]) == 2
    out, err = capsys.readouterr()
    assert "p_cav" in err and out == ""
