"""The asymptotic-constants disk cache: where it lives, what it writes, and that a file it did
not write (a bare table, an edited value, a truncated file, another version's file) is rebuilt,
never served; the slow first derivation says so on stderr."""

import functools
import json
import math
import os
import subprocess
import sys

import pytest

from softlube.asymptotics import constants as k

TWO_PI = 2 * math.pi  # D0 = 2 pi, the smooth drag coefficient (Happel & Brenner)


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", str(tmp_path))
    return tmp_path


@pytest.fixture(scope="module")
def fresh_table():
    """The table as derived (in this process, no disk cache involved)."""
    old = os.environ.get("SOFTLUBE_CACHE_DIR")
    os.environ["SOFTLUBE_CACHE_DIR"] = ""
    try:
        return k.constants_table()
    finally:
        if old is None:
            del os.environ["SOFTLUBE_CACHE_DIR"]
        else:
            os.environ["SOFTLUBE_CACHE_DIR"] = old


@pytest.fixture
def cold(monkeypatch):
    """A cheap stand-in for the slow SymPy derivation, cold (not yet memoised)."""
    calls = []

    @functools.cache
    def base_table():
        calls.append(1)
        return {
            "D0": {"exact": "2*pi", "value": TWO_PI, "description": "stand-in", "accuracy": None}
        }

    monkeypatch.setattr(k, "_base_table", base_table)
    return calls


def test_location(tmp_path, monkeypatch):
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", str(tmp_path / "here"))
    assert k.cache_dir() == tmp_path / "here"
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", "")
    assert k.cache_dir() is None and k.cache_path() is None
    monkeypatch.delenv("SOFTLUBE_CACHE_DIR")
    if sys.platform.startswith("linux"):  # platformdirs follows the XDG spec on Linux only
        monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
        assert k.cache_dir() == tmp_path / "xdg" / "softlube"


def test_written_envelope_is_served(cache, fresh_table, monkeypatch):
    t = k.constants_table()
    assert t == fresh_table
    env = json.loads(k.cache_path().read_text())
    assert set(env) == {"schema", "version", "key", "sha256", "table"} and env["table"] == t

    def no_derivation(ahat):
        raise AssertionError("derived again instead of reading the cache")

    monkeypatch.setattr(k, "_compute_table", no_derivation)
    assert k.constants_table() == t


def _invalid_files(good):
    env = json.loads(good)
    edited = json.loads(good)
    edited["table"]["D0"]["value"] = 3.0  # edited by hand, checksum left stale
    other = json.loads(good)
    other["key"] = "0123456789abcdef-none"  # another version's source
    return {
        "bare table {D0: 3.0}": json.dumps({"D0": 3.0}),
        "edited value, stale checksum": json.dumps(edited),
        "truncated": good[: len(good) // 2],
        "another version": json.dumps(other),
        "checksum of another table": json.dumps({**env, "sha256": "0" * 64}),
        "not JSON at all": "\x00\x01",
        "empty": "",
    }


def test_invalid_files_are_rebuilt_never_served(cache, fresh_table):
    k.constants_table()
    path = k.cache_path()
    good = path.read_text()
    for what, text in _invalid_files(good).items():
        path.write_text(text)
        t = k.constants_table()
        assert t == fresh_table, what
        assert t["D0"]["value"] == TWO_PI, what
        assert json.loads(path.read_text()) == json.loads(good), what  # rewritten


def test_first_derivation_says_so_on_stderr(cache, cold, capsys):
    k.constants_table()
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "deriving the asymptotic constants" in err[0]
    assert str(cache) in err[0] and cold == [1]
    k.constants_table()  # served from disk: no message, no derivation
    assert capsys.readouterr().err == "" and cold == [1]


def test_rebuild_names_the_reason(cache, cold, capsys):
    path = k.cache_path()
    path.write_text(json.dumps({"D0": 3.0}))
    assert k.constants_table()["D0"]["value"] == TWO_PI
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and str(path) in err[0] and "rebuilding" in err[0]


def test_disabled_cache_says_so(monkeypatch, cold, capsys):
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", "")
    k.constants_table()
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "disabled" in err[0]


@pytest.mark.slow  # two fresh derivations in subprocesses: ~15 s
def test_command_line_first_run_and_bare_table(tmp_path):
    env = {key: v for key, v in os.environ.items() if key != "SOFTLUBE_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path)

    def run(*args):
        return subprocess.run(
            [sys.executable, "-m", "softlube", "constants", *args],
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
            check=False,
        )

    first = run("--json")
    assert first.returncode == 0
    err = first.stderr.splitlines()
    assert len(err) == 1 and "first run" in err[0] and str(tmp_path / "softlube") in err[0]
    (path,) = (tmp_path / "softlube").glob("constants-*.json")
    assert run("--json").stderr == ""  # second run: from the cache, silent
    path.write_text(json.dumps({"D0": 3.0}))  # what the issue saw printed as the table
    again = run("--json")
    assert again.returncode == 0 and "rebuilding" in again.stderr
    assert json.loads(again.stdout) == json.loads(first.stdout)
    assert json.loads(again.stdout)["D0"]["value"] == TWO_PI


def test_what_is_at_the_cache_path_never_crashes_a_read(cache, fresh_table):
    """A directory, a symlink loop, JSON nested beyond the parser's depth, a FIFO (which a
    plain read would block on) at the cache path: rebuilt (served from the derivation), no
    traceback."""
    k.constants_table()
    path = k.cache_path()
    for what in ("directory", "symlink loop", "deep nesting", "fifo"):
        path.unlink()
        if what == "directory":
            path.mkdir()
        elif what == "symlink loop":
            path.symlink_to(path.name)
        elif what == "deep nesting":
            path.write_text("[" * 100_000 + "]" * 100_000)
        elif hasattr(os, "mkfifo"):
            os.mkfifo(path)
        else:
            continue
        assert k._read_cache(path, None)[0] is None, what
        assert k.constants_table() == fresh_table, what
        if path.is_dir() and not path.is_symlink():
            path.rmdir()
        path.unlink(missing_ok=True)
        path.write_text("{}")


def test_an_unwritable_cache_is_skipped(tmp_path, monkeypatch, fresh_table):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    monkeypatch.setenv("SOFTLUBE_CACHE_DIR", str(blocker / "cache"))  # cannot be created
    assert k.constants_table() == fresh_table
    assert blocker.read_text() == "x"


def test_the_checksum_detects_corruption_not_forgery(cache, fresh_table):
    """What the promise is: a file rewritten with a matching checksum is served (the checksum
    is not keyed; README and the module say so). This pins the documented behaviour."""
    k.constants_table()
    path = k.cache_path()
    env = json.loads(path.read_text())
    env["table"]["D0"]["value"] = 3.0
    env["sha256"] = k._table_sha256(env["table"])  # re-checksummed on purpose
    path.write_text(json.dumps(env))
    assert k.constants_table()["D0"]["value"] == 3.0


def test_the_cache_writer_never_follows_a_planted_symlink(cache, fresh_table):
    """The temporary name is new and random (O_EXCL): a symlink planted at the name an older
    writer used (constants-KEY.tmpPID) or anywhere else is never written through."""
    victim = cache / "victim"
    victim.write_text("precious")
    path = k.cache_path()
    (cache / f"{path.stem}.tmp{os.getpid()}").symlink_to(victim)
    k._write_cache(path, fresh_table, None)
    assert victim.read_text() == "precious"
    assert json.loads(path.read_text())["table"] == fresh_table


def test_each_ahat_has_its_own_cache_file(cache, monkeypatch):
    """The key holds ahat: a table cached for one ahat is never served for another."""
    calls = []

    def compute(ahat):
        calls.append(ahat)
        return {
            "D1": {"exact": None, "value": float(ahat or 0), "description": "x", "accuracy": None}
        }

    monkeypatch.setattr(k, "_compute_table", compute)
    assert k.cache_path(0.3) != k.cache_path(0.5) != k.cache_path(None)
    assert k.constants_table(0.3)["D1"]["value"] == 0.3
    assert k.constants_table(0.5)["D1"]["value"] == 0.5
    assert k.constants_table(0.3)["D1"]["value"] == 0.3 and calls == [0.3, 0.5]
