"""Exit 2 before any work for an option that would be ignored or an output that cannot be
written; one line and exit 1 for a write that fails; no traceback anywhere.

"Before any work" is measured, not assumed: the solver and the sweep are replaced by
functions that fail the test if they are called.
"""

import subprocess
import sys

import pytest

from softlube import numerics as n
from softlube.cli import app as cli

SI = [
    "--radius", "0.01", "--load", "2", "--viscosity", "1e-3", "--thickness", "20e-6",
    "--shear-modulus", "10e3", "--poisson", "0.3", "--amplitude", "0.5e-6",
    "--wavelength", "40e-6",
]  # fmt: skip
PHYS = ["solve", "--physical", *SI]


@pytest.fixture
def no_work(monkeypatch):
    """Any solve or sweep fails the test: a refusal must come first."""

    def forbidden(*args, **kwargs):
        raise AssertionError("work started before the refusal")

    monkeypatch.setattr(n, "solve", forbidden)
    from softlube.numerics.sweeps import sweep as sw

    monkeypatch.setattr(sw, "sweep", forbidden)
    monkeypatch.setattr(sw, "_Run", forbidden)


def refused(capsys, *args):
    capsys.readouterr()
    code = cli.main(list(args))
    out, err = capsys.readouterr()
    assert code == 2, (args, code, err)
    assert out == "" and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize(
    "args, says",
    [
        # (the message must name the option; its wording is not pinned)
        ([*PHYS, "--speed", "0.01", "--lam", "5"], "--lam"),
        ([*PHYS, "--speed", "0.01", "--alpha", "0.3"], "--alpha"),
        ([*PHYS, "--speed", "0.01", "--beta", "7"], "--beta"),
        ([*PHYS, "--speeds", "1e-3,1e-2", "--profile", "x.csv"], "--profile"),
        ([*PHYS, "--speeds", "1e-3,1e-2", "--speed", "0.01"], "--speed"),
        ([*PHYS, "--speed", "0.01", "--store", "st"], "--store"),
        (["solve", "--lam", "2", "--radius", "0.01"], "--radius needs --physical"),
        (["solve", "--lam", "2", "--speeds", "1,2"], "--speeds needs --physical"),
        (["solve", "--lam", "20", "--model", "rigid", "--method", "bvp"], "--method applies"),
        (["solve", "--lam", "0.1", "--model", "dry", "--beta", "0", "--tol", "1e-3"], "--tol"),
        (["solve", "--model", "homogenised", "--profile", "x.csv"], "--profile needs"),
        (["solve", "--model", "auto", "--profile", "x.npz"], "auto may choose"),
        (["verify", "--solver-tol", "1e-3"], "--solver-tol applies to --solver only"),
        (["verify", "--solver", "m:f", "--quick"], "--quick selects verification checks"),
        (["verify", "--no-figures"], "--no-figures applies to --out only"),
        (["verify", "--list", "--json"], "--json would be ignored"),
    ],
)
def test_an_option_that_would_be_ignored_is_refused(capsys, no_work, args, says):
    assert says in refused(capsys, *args)


def test_a_spec_that_would_exhaust_memory_is_refused_at_once(capsys, no_work):
    # was: numpy's MemoryError traceback (745 GiB for 1e11 values)
    err = refused(capsys, "sweep", "--lam", "0.05:5:100000000000log", "--out", "unused")
    assert "--lam: start:stop:num lists at most 10000 values" in err


def test_what_is_not_refused_still_runs(capsys):
    """The refusals look at given options only: the defaults, --physical with its own flags,
    and --model auto with --method are used, so they run."""
    assert cli.main(["solve", "--lam", "20", "--beta", "0", "--model", "rigid", "--json"]) == 0
    assert cli.main([*PHYS, "--speed", "0.01", "--tol", "1e-5", "--json"]) == 0
    assert (
        cli.main(["solve", "--lam", "2", "--model", "auto", "--method", "bvp", "--tol", "1e-3"])
        == 0
    )
    capsys.readouterr()


@pytest.mark.parametrize(
    "command",
    [
        ["sweep", "--lam", "1", "--out"],
        ["figures", "--out"],
        ["bench", "--quick", "--out"],
        ["verify", "--only", "parity_exact", "--out"],
        [*PHYS, "--speeds", "1e-3,1e-2", "--store"],
    ],
)
def test_an_output_directory_that_cannot_be_used_is_refused_first(
    capsys, no_work, tmp_path, command
):
    a_file = tmp_path / "afile"
    a_file.write_text("not a directory")
    option = command[-1]
    assert f"{option} must name a directory" in refused(capsys, *command, str(a_file))
    # under a file, on a virtual filesystem: cannot be created
    assert f"{option}: cannot" in refused(capsys, *command, str(a_file / "sub"))
    assert f"{option}: cannot" in refused(capsys, *command, "/proc/softlube-test")


def test_profile_that_cannot_be_written_is_refused_before_the_solve(capsys, no_work, tmp_path):
    # the scene took 4.4 s of solving before it found this out
    err = refused(capsys, "solve", "--lam", "1e-3", "--profile", "/nonexistent/x.csv", "--json")
    assert "--profile: cannot write '/nonexistent/x.csv'" in err
    assert "--profile must name a file" in refused(capsys, "solve", "--profile", str(tmp_path))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/dev/full is Linux's")
def test_stdout_on_a_full_device_is_one_line_and_exit_1():
    with open("/dev/full", "w") as full:
        r = subprocess.run(
            [sys.executable, "-m", "softlube", "dry", "--json"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            timeout=600,
            check=False,
        )
    assert r.returncode == 1, r.stderr
    assert r.stderr.strip().splitlines()[-1] == (
        "softlube: error: cannot write (stdout): No space left on device"
    )
    assert "Traceback" not in r.stderr and "Exception ignored" not in r.stderr
