"""Sweeps: resumable atomic store, kill-and-resume, settings in the key, executors, failures."""

import concurrent.futures as cf
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from softlube import numerics as n
from softlube.numerics.sweeps import point
from softlube.numerics.sweeps import sweep as sw
from softlube.numerics.sweeps.store import SweepStore, verify

# patterned points cost 0.05-0.15 s each at tol 1e-6 (measured), so a 12-point sweep runs ~1 s
KILL_GRID = dict(lam=[0.05, 0.1, 0.2, 0.5, 1.0, 2.0], alpha=[0.1], beta=[1.0, 1.5])


def _files(store):
    return sorted((store / "points").glob("*.json"))


def test_grid_and_lines():
    g = sw.Grid(lam=[0.1, 1.0], alpha=0.1, beta=[0.0, 1.0])
    pts = g.points()
    assert len(pts) == 4 and all(isinstance(p, n.Params) for p in pts)
    lines = sw._lines(pts, "lam")
    assert len(lines) == 2
    for line in lines:  # fast to slow along lam, the other parameters shared
        lams = [pts[i].lam for i in line]
        assert lams == sorted(lams, reverse=True)
        assert len({(pts[i].alpha, pts[i].beta, pts[i].phase) for i in line}) == 1
    blines = sw._lines(pts, "beta")
    assert [[pts[i].beta for i in ln] for ln in blines] == [[0.0, 1.0], [0.0, 1.0]]
    with pytest.raises(ValueError, match=r"^alpha must list"):
        sw.Grid(lam=[1.0], alpha=[])
    with pytest.raises(ValueError, match=r"^lam must be"):
        sw.Grid(lam=[-1.0], alpha=[0.1]).points()
    with pytest.raises(ValueError, match=r"^along must be"):
        sw.sweep(g, along="alpha")
    with pytest.raises(ValueError, match=r"^workers must be"):
        sw.sweep(g, workers=0)
    for bad in (0.0, 1.0, "x", float("nan")):  # refused before any point is attempted
        with pytest.raises(ValueError, match=r"^tol must be a number in \[1e-12, 0.01\]"):
            sw.sweep(g, tol=bad)


def test_store_resume_and_settings_in_the_key(tmp_path):
    grid = dict(lam=[0.5, 5.0], alpha=[0.1], beta=[0.0, 1.0])
    r1 = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    assert (r1.computed, r1.reused, r1.failed) == (4, 0, 0)
    assert len(_files(tmp_path)) == 4
    r2 = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    assert (r2.computed, r2.reused) == (0, 4)
    assert [r["result"]["mu"] for r in r2.records] == [r["result"]["mu"] for r in r1.records]
    # another tol is another key: everything recomputed, nothing overwritten
    r3 = sw.sweep(grid, store=tmp_path, tol=1e-7, workers=1)
    assert (r3.computed, r3.reused) == (4, 0)
    assert len(_files(tmp_path)) == 8
    assert all(r["settings"]["tol"] == 1e-7 for r in r3.records)
    # rows and the table
    rows = sw.load_records(tmp_path)
    assert len(rows) == 8 and {r["tol"] for r in rows} == {1e-6, 1e-7}
    pd = pytest.importorskip("pandas", reason="pandas not installed: DataFrame view untested")
    df = sw.load_dataframe(tmp_path)
    assert isinstance(df, pd.DataFrame) and len(df) == 8 and "mu" in df.columns


def test_continued_line_matches_independent_solves_in_fewer_iterations(tmp_path):
    lams = [0.05, 0.1, 0.2, 0.5, 1.0, 2.0]
    r = sw.sweep(dict(lam=lams, alpha=[0.1], beta=[1.0]), store=tmp_path, tol=1e-7, workers=1)
    by_lam = {rec["params"]["lam"]: rec for rec in r.records}
    # the line runs fast to slow: the first point starts cold, every other from its neighbour
    assert [by_lam[v]["start"] for v in sorted(lams, reverse=True)] == ["cold"] + ["neighbour"] * 5
    assert all(by_lam[v]["result"]["path"]["start"] == "solution" for v in lams[:-1])
    it_sweep = it_indep = 0
    for lam in lams:
        res = by_lam[lam]["result"]
        sol = n.solve(n.Params(lam, 0.1, 1.0), tol=1e-7)
        # both meet tol (estimates < 5e-8); measured differences <= 1.6e-9 in mu and h*
        assert res["mu"] == pytest.approx(sol.mu, rel=1e-7)
        assert abs(res["c"] - sol.c) <= 1e-7 * max(abs(sol.c), sol.h_star)
        assert res["h_star"] == pytest.approx(sol.h_star, rel=1e-7)
        it_sweep += res["iterations"]
        it_indep += sol.iterations
    # measured 147 against 328 Newton iterations over this line
    assert it_sweep < it_indep


def test_corrupt_record_is_recomputed(tmp_path):
    grid = dict(lam=[1.0, 5.0], alpha=[0.1], beta=[1.0])
    sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    f = _files(tmp_path)[0]
    good = json.loads(f.read_text())
    f.write_text(f.read_text()[:50])  # a torn write, as a lying disk could leave
    r = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    assert (r.computed, r.reused) == (1, 1)
    again = json.loads(f.read_text())
    assert verify(again) and again["result"]["mu"] == pytest.approx(good["result"]["mu"], rel=1e-6)
    # a checksum that does not match is corrupt too
    bad = dict(again, result={**again["result"], "mu": 0.0})
    f.write_text(json.dumps(bad))
    assert SweepStore(tmp_path).read(f.stem) is None


def test_dead_writers_temporaries_are_removed_live_ones_kept(tmp_path):
    pts = tmp_path / "points"
    pts.mkdir()
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    stale = pts / f".abc.{int(dead.stdout)}.0123.tmp"  # its writer has exited
    live = pts / f".abc.{os.getpid()}.4567.tmp"  # this process: still writing
    stale.write_text("{")
    live.write_text("{")
    SweepStore(tmp_path)
    assert not stale.exists() and live.exists()
    old = time.time() - 7200  # abandoned for two hours: removed whoever wrote it
    os.utime(live, (old, old))
    SweepStore(tmp_path)
    assert not live.exists()


def test_failed_points_are_recorded(tmp_path, monkeypatch):
    real = point.solve

    def flaky(params, tol, method, **kw):
        if params.lam == 1.0:
            raise n.ConvergenceError(
                "forced failure", residual=1.0, iterations=7, params=params.to_dict(), stage="test"
            )
        return real(params, tol=tol, method=method, **kw)

    monkeypatch.setattr(point, "solve", flaky)
    grid = dict(lam=[0.5, 1.0, 5.0], alpha=[0.1], beta=[1.0])
    r = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    assert (r.computed, r.failed) == (3, 1)
    bad = [rec for rec in r.records if rec["status"] == "failed"]
    assert len(bad) == 1 and bad[0]["params"]["lam"] == 1.0
    assert bad[0]["error"]["type"] == "ConvergenceError"
    assert bad[0]["error"]["diagnostics"]["stage"] == "test"
    assert [rec["status"] for rec in r.records if rec["params"]["lam"] != 1.0] == ["ok", "ok"]
    # kept on rerun, recomputed on request
    assert sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1).computed == 0
    monkeypatch.setattr(point, "solve", real)
    r2 = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1, retry_failed=True)
    assert (r2.computed, r2.failed) == (1, 0)


def test_interrupted_serial_sweep_of_single_points_keeps_finished_ones(tmp_path, monkeypatch):
    # Every point its own line (the box sweep's random sample): a serial run that is
    # interrupted at the third point must already have written the first two.
    real, calls = point.solve, []

    def interrupted(params, tol, method, **kw):
        calls.append(params)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(params, tol=tol, method=method, **kw)

    monkeypatch.setattr(point, "solve", interrupted)
    points = [
        n.Params(lam=lam, alpha=0.1, beta=beta)
        for lam, beta in [(5.0, 0.0), (3.0, 0.5), (2.0, 1.0), (1.0, 1.5), (0.5, 2.0)]
    ]
    assert len(sw._lines(points, "lam")) == len(points)
    with pytest.raises(KeyboardInterrupt):
        sw.sweep(points, store=tmp_path, tol=1e-6, workers=1, continuation=False)
    assert len(calls) == 3
    done = {json.loads(f.read_text())["params"]["lam"] for f in _files(tmp_path)}
    assert done == {calls[0].lam, calls[1].lam}
    monkeypatch.setattr(point, "solve", real)
    r = sw.sweep(points, store=tmp_path, tol=1e-6, workers=1, continuation=False)
    assert (r.reused, r.computed, r.failed) == (2, 3, 0)


@pytest.mark.parametrize(
    "make",
    [lambda: cf.ThreadPoolExecutor(2), lambda: cf.ProcessPoolExecutor(2)],
    ids=["threads", "processes"],
)
def test_executor_pluggability(make):
    grid = dict(lam=[0.5, 5.0], alpha=[0.1], beta=[0.0, 1.0])
    ref = sw.sweep(grid, tol=1e-6, workers=1)
    with make() as ex:
        got = sw.sweep(grid, executor=ex, tol=1e-6)
    assert [r["result"]["mu"] for r in got.records] == [r["result"]["mu"] for r in ref.records]


def test_dask_client_works_unchanged():
    distributed = pytest.importorskip(
        "distributed", reason="dask[distributed] not installed: pip install 'dask[distributed]'"
    )
    grid = dict(lam=[0.5, 5.0], alpha=[0.1], beta=[1.0])
    ref = sw.sweep(grid, tol=1e-6, workers=1)
    with distributed.Client(
        processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None
    ) as client:
        got = sw.sweep(grid, executor=client, tol=1e-6)
    assert [r["result"]["mu"] for r in got.records] == [r["result"]["mu"] for r in ref.records]


_KILL_SCRIPT = textwrap.dedent("""
    import sys
    from softlube.numerics.sweeps.sweep import sweep
    sweep({grid!r}, store=sys.argv[1], tol=1e-6, workers=int(sys.argv[2]), progress=False)
""")


@pytest.mark.parametrize("workers", [1, 2])
def test_sigkill_and_resume(tmp_path, workers):
    store = tmp_path / "store"
    script = tmp_path / "run.py"
    script.write_text(_KILL_SCRIPT.format(grid=KILL_GRID))
    proc = subprocess.Popen(
        [sys.executable, str(script), str(store), str(workers)],
        start_new_session=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 60
    while not (store.exists() and len(_files(store)) >= 3):
        if proc.poll() is not None or time.monotonic() > deadline:
            break
        time.sleep(0.005)
    os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its worker processes, mid-sweep
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, proc.stderr.read().decode()[-2000:]
    before = {f.name for f in _files(store)}
    total = len(sw.Grid(**KILL_GRID).points())
    assert 3 <= len(before) < total  # killed mid-sweep, with results on disk
    for f in _files(store):  # whatever the kill interrupted, each file is whole
        assert verify(json.loads(f.read_text()))
    r = sw.sweep(KILL_GRID, store=store, tol=1e-6, workers=1)
    assert (r.reused, r.computed, r.failed) == (len(before), total - len(before), 0)
    files = _files(store)
    assert len(files) == total  # every point exactly once (one file per key)
    keys = [json.loads(f.read_text())["key"] for f in files]
    assert len(set(keys)) == total and {f.stem for f in files} == set(keys)
    assert all(verify(json.loads(f.read_text())) for f in files)
    assert not list((store / "points").glob(".*.tmp"))  # the dead writer's temporaries cleaned
    assert sw.sweep(KILL_GRID, store=store, tol=1e-6, workers=1).computed == 0


def test_damaged_records_are_recomputed_and_what_blocks_them_is_moved_aside(tmp_path):
    """A directory, a symlink loop, JSON nested beyond the parser's depth or a FIFO at a
    record path, and a file named ``points``: treated as missing, recomputed, stored; the
    obstacle kept beside (``.damaged-*``), never deleted; no traceback."""
    grid = dict(lam=[1.0, 5.0], alpha=[0.1], beta=[0.0])
    sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    good = {f.name: json.loads(f.read_text()) for f in _files(tmp_path)}
    f = _files(tmp_path)[0]
    damages = ["directory", "symlink loop", "deep nesting"] + (["fifo"] * hasattr(os, "mkfifo"))
    for what in damages:
        f.unlink()
        if what == "directory":
            f.mkdir()
        elif what == "symlink loop":
            f.symlink_to(f.name)
        elif what == "deep nesting":
            f.write_text("[" * 100_000 + "]" * 100_000)
        else:
            os.mkfifo(f)
        assert SweepStore(tmp_path).read(f.stem) is None, what
        r = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
        assert (r.computed, r.reused, r.failed) == (1, 1, 0), what
        again = json.loads(f.read_text())
        assert verify(again) and again["result"]["mu"] == pytest.approx(
            good[f.name]["result"]["mu"], rel=1e-6
        ), what
    assert len(list((tmp_path / "points").glob("*.damaged-*"))) == 1  # the directory, kept
    # the records' directory itself replaced by a file
    import shutil

    shutil.rmtree(tmp_path / "points")
    (tmp_path / "points").write_text("not a directory")
    r = sw.sweep(grid, store=tmp_path, tol=1e-6, workers=1)
    assert (r.computed, r.reused, r.failed) == (2, 0, 0)
    assert (tmp_path / "points").is_dir() and len(_files(tmp_path)) == 2
    assert [p.read_text() for p in tmp_path.glob("points.damaged-*")] == ["not a directory"]


def test_a_store_that_cannot_be_a_directory_is_a_value_error(tmp_path):
    a_file = tmp_path / "afile"
    a_file.write_text("x")
    with pytest.raises(ValueError, match=r"^store .* cannot hold a sweep store"):
        sw.sweep(dict(lam=[1.0], alpha=[0.1]), store=a_file / "sub", workers=1)


@pytest.mark.parametrize(
    "grid", [{"lam": "0.5", "alpha": 0.1}, {"lam": ["0.5"], "alpha": 0.1}, "0.5", b"1"]
)
def test_a_string_grid_is_refused_not_iterated_by_character(grid):
    with pytest.raises((ValueError, TypeError), match=r"lam|grid"):
        sw.sweep(grid, workers=1)
