"""`softlube sweep --workers 2` under signals, for real (a subprocess in its own session):

- Ctrl-C (SIGINT to the whole process group, as a terminal sends it): exit 130 within 5 s,
  one line on stderr (no worker traceback), no live child;
- SIGTERM to the sweep: exit 143 within 5 s, one line, no live child;
- SIGKILL of the sweep (nothing of it runs): its workers exit by themselves within 10 s;
- in every case the finished points are kept, each file whole, and a rerun reuses them.

Linux only (children are found through /proc). Each run is stopped as soon as its first
point is stored, while both workers compute: ~3-5 s of wall time per case.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import softlube
from softlube.numerics.discretisation.compile_notice import NOTICE
from softlube.numerics.sweeps.store import verify

pytestmark = pytest.mark.skipif(
    not Path("/proc/self/stat").exists(), reason="children are found through /proc (Linux)"
)

# points of 0.2-2 s each (small lam, a pattern): both workers are busy when the signal comes
GRID = ["--lam", "0.001:0.01:6log", "--alpha", "0.1", "--beta", "1,2,3,4"]


def _stat(pid):
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None


def children(pid):
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            st = _stat(d)
            if st is not None and int(st[1]) == pid:
                out.append(int(d))
    return out


def alive(pid):
    st = _stat(pid)
    return st is not None and st[0] != "Z"


def start(store):
    proc = subprocess.Popen(
        [sys.executable, "-m", "softlube", "sweep", *GRID, "--workers", "2", "--out", str(store),
         "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        # as from a terminal: a shell's background job (`pytest &`, nohup) ignores SIGINT,
        # and the sweep would inherit that (Python leaves an ignored SIGINT ignored)
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    deadline = time.monotonic() + 120
    kids = []
    while time.monotonic() < deadline and proc.poll() is None:
        kids = children(proc.pid)
        if len(kids) == 2 and list((store / "points").glob("*.json")):
            return proc, kids
        time.sleep(0.05)
    proc.kill()
    pytest.fail(f"the sweep did not start two workers and store a point: {proc.communicate()}")


def finished_points_are_kept(store):
    """Each stored file is whole, no temporary is left, and a rerun of the stored points
    reuses every one of them (same key: the command's defaults are sweep()'s)."""
    kept = [json.loads(f.read_text()) for f in (store / "points").glob("*.json")]
    assert kept and all(verify(rec) for rec in kept)
    assert not list((store / "points").glob(".*.tmp"))
    points = [softlube.Params(**rec["params"]) for rec in kept]
    r = softlube.sweep(points, store=store, workers=1, progress=False)
    assert (r.reused, r.computed) == (len(kept), 0)


@pytest.mark.parametrize(
    "sig, group, code, line",
    [
        (signal.SIGINT, True, 130, "softlube: interrupted"),
        (signal.SIGTERM, False, 143, "softlube: terminated"),
    ],
    ids=["ctrl-c", "sigterm"],
)
def test_interrupted_sweep_exits_at_once_with_one_line_and_no_child(
    tmp_path, sig, group, code, line
):
    store = tmp_path / "store"
    proc, kids = start(store)
    t0 = time.monotonic()
    (os.killpg if group else os.kill)(proc.pid, sig)
    try:
        _, err = proc.communicate(timeout=5.0)  # EOF on the pipes: no child holds them either
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        pytest.fail(f"no exit within 5 s of {sig.name}")
    assert time.monotonic() - t0 < 5.0
    assert proc.returncode == code, err.decode()
    # one line (besides numba's one-time compile notice, printed where no cache exists yet)
    lines = [m for m in err.decode().strip().splitlines() if m != NOTICE]
    assert lines == [line]
    assert not [k for k in kids if alive(k)]
    finished_points_are_kept(store)


def test_workers_exit_when_the_sweep_is_killed(tmp_path):
    store = tmp_path / "store"
    proc, kids = start(store)
    os.kill(proc.pid, signal.SIGKILL)  # the sweep only: no handler of it runs
    proc.wait()
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and any(alive(k) for k in kids):
        time.sleep(0.1)
    left = [k for k in kids if alive(k)]
    for k in left:
        os.kill(k, signal.SIGKILL)
    assert not left, "workers outlived the killed sweep by 10 s"
    finished_points_are_kept(store)


def test_pool_workers_ignore_sigint():
    """Ctrl-C reaches the whole process group; a worker between tasks that took it would
    print its own KeyboardInterrupt traceback (a worker inside a task returns it to the
    sweep instead, which is why the tests above cannot see the difference)."""
    from softlube.numerics.sweeps.pool import make_executor, stop_pool

    pool, owned = make_executor(None, 2, 2)
    try:
        got = [pool.submit(signal.getsignal, signal.SIGINT).result(timeout=60) for _ in range(4)]
    finally:
        stop_pool(pool)
    assert owned and got == [signal.SIG_IGN] * 4
