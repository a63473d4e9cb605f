"""softlube.verification: the records, the shared fits, the quick group (each record passed),
the ``softlube verify`` command and check_solver against the shipped reference table.

Every check runs, passes and has its expected value and tolerance pinned in
tests/test_verification_pins.py (the two slowest behind --runslow)."""

import json
import math
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from softlube.cli import main
from softlube.verification import CheckRecord, checks_of, fit_series, fit_slope, local_slopes
from softlube.verification.reference_table import check_solver, load_table, softlube_solver
from softlube.verification.report import find_fits, table

QUICK = list(checks_of("quick"))


# ----------------------------------------------------------------------------- fits
def test_fit_slope_standard_error_by_hand():
    # log y = 1 + 2 u + r with r = (+e, -2e, +e) at u = (0, 1, 2): slope exactly 2 (r has no trend),
    # se = sqrt(sum r^2 / (n - 2) / sum (u - 1)^2) = sqrt(6 e^2 / 2) = sqrt(3) e
    e = 1e-3
    u = np.array([0.0, 1.0, 2.0])
    y = np.exp(1 + 2 * u + np.array([e, -2 * e, e]))
    f = fit_slope(np.exp(u), y)
    assert f.slope == pytest.approx(2.0, abs=1e-12)
    assert f.stderr == pytest.approx(math.sqrt(3) * e, rel=1e-9)
    assert f.window == (1.0, pytest.approx(math.e**2))


def test_fit_slope_semilog_and_errors():
    k = np.array([1.0, 2.0, 3.0, 4.0])
    f = fit_slope(k, 5 * np.exp(-3 * k), log_x=False)
    assert f.slope == pytest.approx(-3.0, abs=1e-12) and f.prefactor == pytest.approx(5.0)
    with pytest.raises(ValueError, match="positive"):
        fit_slope([1.0, 2.0], [1.0, -1.0])
    with pytest.raises(ValueError, match="at least 2"):
        fit_slope([1.0], [1.0])
    with pytest.raises(ValueError, match="all be equal"):
        fit_slope([2.0, 2.0], [1.0, 3.0])


@given(st.floats(-3, 3), st.floats(0.1, 10), st.floats(1e-3, 1.0))
def test_fit_slope_recovers_any_power_law(s, K, x0):
    x = x0 * np.array([1.0, 2.0, 4.0, 8.0, 16.0])
    f = fit_slope(x, K * x**s)
    assert abs(f.slope - s) < 1e-9 and abs(f.prefactor / K - 1) < 1e-9 and f.stderr < 1e-9
    assert np.allclose(local_slopes(x, K * x**s), s)


def test_fit_series_recovers_coefficients_and_reports_errors():
    x = np.linspace(0.1, 1.0, 7)
    f = fit_series(x, 0.5 + 2 * x ** (1 / 3) - x ** (2 / 3), (0, 1 / 3, 2 / 3))
    assert np.allclose(f.coef, [0.5, 2.0, -1.0], atol=1e-10)
    assert f(0.5) == pytest.approx(0.5 + 2 * 0.5 ** (1 / 3) - 0.5 ** (2 / 3))
    noisy = fit_series(x, 1 + x**2 + 1e-3 * (-1.0) ** np.arange(7), (0, 2))
    assert 0 < noisy.stderr[0] < 1e-2


# ----------------------------------------------------------------------------- records
def test_record_is_frozen_and_json_ready():
    r = CheckRecord(
        "x",
        "claim",
        "2",
        2.0,
        np.float64(2.1),
        0.2,
        "why",
        np.bool_(True),
        evidence={"a": np.arange(3), "b": float("nan")},
    )
    with pytest.raises(AttributeError):
        r.passed = False
    d = json.loads(json.dumps(r.to_dict(), allow_nan=False))
    assert d["passed"] is True and d["evidence"]["a"] == [0, 1, 2]
    assert d["deviation"] == pytest.approx(0.1)
    with pytest.raises(ValueError, match="verdict"):
        CheckRecord("x", "c", "e", None, None, None, "w", True, verdict="maybe")


def test_find_fits_walks_the_evidence():
    f = fit_slope([1.0, 2.0, 4.0], [1.0, 4.0, 16.0]).to_dict()
    fits = find_fits({"a": {"fit": f}, "b": [f, {"x": 1}]})
    assert [p for p, _ in fits] == ["a.fit", "b[0]"]


# ----------------------------------------------------------------------------- quick group
def test_quick_group_is_registered():
    assert {
        "parity_exact",
        "smooth_D0",
        "smooth_L0",
        "large_lam_c_law",
        "dry_scalings",
        "mesh_order_newton",
        "mesh_order_bvp",
        "eps2_D2_small_ahat",
    } <= set(QUICK)
    assert set(QUICK) < set(checks_of("full"))


# every check of the quick and the full group runs (and is pinned) in
# tests/test_verification_pins.py


# ----------------------------------------------------------------------------- command line
def test_verify_only_json(capsys):
    assert main(["verify", "--only", "parity_exact", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in out] == ["parity_exact"] and out[0]["passed"]


def test_verify_unknown_check_is_a_usage_error(capsys):
    assert main(["verify", "--only", "no_such_check"]) == 2
    assert "unknown check" in capsys.readouterr().err


def test_verify_out_writes_report_json_and_figures(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    assert main(["verify", "--only", "dry_n_alpha", "--out", str(tmp_path)]) == 0
    assert "dry_n_alpha" in (tmp_path / "report.md").read_text()
    assert json.loads((tmp_path / "records.json").read_text())[0]["name"] == "dry_n_alpha"
    pngs = list(tmp_path.glob("*.png"))
    assert pngs and pngs[0].read_bytes()[:4] == b"\x89PNG"
    assert "dry_n_alpha" in capsys.readouterr().out


def test_verify_out_without_matplotlib_says_so(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib -> ImportError
    assert main(["verify", "--only", "dry_n_alpha", "--out", str(tmp_path)]) == 2
    assert "matplotlib" in capsys.readouterr().err
    assert main(["verify", "--only", "dry_n_alpha", "--out", str(tmp_path), "--no-figures"]) == 0


def test_table_counts_passes():
    recs = [
        CheckRecord("a", "c", "1", 1.0, 1.0, 0.1, "w", True),
        CheckRecord("b", "c", "1", 1.0, 2.0, 0.1, "w", False),
    ]
    assert table(recs).splitlines()[-1] == "1/2 checks passed"


# ----------------------------------------------------------------------------- check_solver
def test_reference_table_has_enough_agreeing_scenes():
    t = load_table()
    assert t["methods"] == ["newton", "bvp"]
    scenes = t["scenes"]
    assert len(scenes) >= 40
    assert any(s["beta"] == 0 for s in scenes) and any(s["phase"] != 0 for s in scenes)
    assert min(s["lam"] for s in scenes) <= 0.05 and max(s["lam"] for s in scenes) >= 1e3
    for s in scenes:  # the two methods agree within the recorded bar
        assert all(s["newton_vs_bvp"][q] <= s["error_bar"][q] for q in ("c", "h_star", "mu"))


def _first_scenes(n):
    return [s for s in load_table()["scenes"] if s["lam"] >= 0.3][:n]


def test_check_solver_passes_our_solver_on_a_subset(monkeypatch):
    import softlube.verification.reference_table as rt

    table_ = dict(load_table(), scenes=_first_scenes(6))
    monkeypatch.setattr(rt, "load_table", lambda: table_)
    recs = check_solver(softlube_solver, tol=1e-8)
    assert len(recs) == 6 and all(r.passed for r in recs), [r.to_dict() for r in recs]


def test_check_solver_catches_a_wrong_solver(monkeypatch):
    import softlube.verification.reference_table as rt

    table_ = dict(load_table(), scenes=_first_scenes(2))
    monkeypatch.setattr(rt, "load_table", lambda: table_)

    def off_by_1e4(lam, alpha, beta, phase):
        c, h, mu = softlube_solver(lam, alpha, beta, phase, tol=1e-9)
        return c, h, mu * (1 + 1e-4)

    def broken(lam, alpha, beta, phase):
        raise RuntimeError("no")

    assert not any(r.passed for r in check_solver(off_by_1e4, tol=1e-6))
    recs = check_solver(broken, tol=1e-6)
    assert not any(r.passed for r in recs) and "RuntimeError" in recs[0].evidence["error"]
    with pytest.raises(ValueError, match="tol"):
        check_solver(broken, tol=0)


@pytest.mark.parametrize("factor, passes", [(0.5, True), (2.0, False)])
def test_check_solver_allows_tol_plus_the_error_bar_and_no_more(monkeypatch, factor, passes):
    """A scene passes iff every relative deviation is <= tol + the table's error bar (its
    newton-vs-bvp spread): the table's own values with mu moved by factor x (tol + bar)."""
    import softlube.verification.reference_table as rt

    scenes = _first_scenes(3)
    monkeypatch.setattr(rt, "load_table", lambda: dict(load_table(), scenes=scenes))
    tol = 1e-9  # below the bars (~5e-9): the bars decide
    by_key = {(s["lam"], s["alpha"], s["beta"], s["phase"]): s for s in scenes}

    def moved(lam, alpha, beta, phase):
        s = by_key[(lam, alpha, beta, phase)]
        return s["c"], s["h_star"], s["mu"] * (1 + factor * (tol + s["error_bar"]["mu"]))

    assert [r.passed for r in check_solver(moved, tol=tol)] == [passes] * 3


@pytest.mark.slow
def test_check_solver_passes_our_solver_on_the_whole_table():
    recs = check_solver(softlube_solver, tol=1e-8)
    bad = [r.to_dict() for r in recs if not r.passed]
    assert not bad, bad


# ----------------------------------------------------------------------------- invariants
@st.composite
def cheap_box(draw):
    """The part of the box where a solve costs well under a second (as test_properties)."""
    from softlube.numerics import Params

    lam = 10.0 ** draw(st.floats(0.0, 4.0))
    return Params(
        lam,
        draw(st.floats(0.3, 1.0)),
        draw(st.floats(-2.0, 2.0)),
        draw(st.floats(0.0, 2.0 * math.pi, exclude_max=True)),
    )


@settings(deadline=None, max_examples=6)
@given(cheap_box())
def test_mirror_along_a_different_path_agrees(params):
    from softlube.verification.checks.parity import mirror_pair

    m = mirror_pair(params, tol_a=1e-8, tol_b=1e-7)
    assert m["distinct"] or params.beta == 0
    assert m["max_rel_difference"] <= 1.1e-7
    for s in (m["a"], m["b"]):
        assert abs(s.load - 4 / 3) < 1e-10 and np.all(s.h > 0)


def test_fixed_mesh_hooks_keep_the_discretisation():
    """solve_bvp_on_mesh keeps the mesh and solves Newton's discrete equations on it (Lobatto
    IIIA 3-stage = Hermite-Simpson); shoot_at_rtol's error shrinks with rtol."""
    from softlube.numerics import Params, solve
    from softlube.numerics.crosscheck.bvp import solve_bvp_on_mesh
    from softlube.numerics.crosscheck.fixed_mesh import newton_on_mesh
    from softlube.numerics.crosscheck.shooting import shoot_at_rtol
    from softlube.verification.checks.mesh_order import sinh_mesh, subdivide

    params = Params(2.0, 0.1, 0.0)
    start = solve(params, tol=1e-6)
    base = newton_on_mesh(params, sinh_mesh(100), start)
    x = subdivide(base.x, 2)
    b = solve_bvp_on_mesh(params, x, base)
    n = newton_on_mesh(params, x, base)
    assert np.array_equal(b.x, x) and b.work == 200 and b.residual <= 1e-11
    # measured 1.3e-15 on the verification meshes: the same discrete solution
    assert np.max(np.abs(b.scalars - n.scalars) / np.abs(n.scalars)) < 1e-12
    fine = newton_on_mesh(params, sinh_mesh(3200), n)
    e = [np.max(np.abs(shoot_at_rtol(params, r, start=n, X=30.0).scalars - fine.scalars))
         for r in (1e-7, 1e-9)]  # fmt: skip
    assert e[1] < e[0] / 10, e  # measured: 4.6e-7 -> 3.5e-9 relative (mesh_order_shooting)
    with pytest.raises(ValueError, match="increasing"):
        newton_on_mesh(params, x[::-1], base)
    with pytest.raises(ValueError, match="rtol"):
        shoot_at_rtol(params, 1e-20, start=n)


@pytest.mark.parametrize("order, passes", [(2.0, True), (1.2, True), (0.7, False), (0.3, False)])
def test_alpha_dependence_pass_rule_fails_a_sequence_that_does_not_settle(
    monkeypatch, order, passes
):
    """alpha_dependence_small_lam passes iff each scene's last change of mu over a halving
    of alpha is at most half the one before: on synthetic mu = 1 + alpha^order its
    contraction is 2^-order (0.25, 0.44 pass; 0.62, 0.81 fail)."""
    from types import SimpleNamespace

    from softlube.verification.checks import alpha_dependence as ad

    def fake(lam, alpha, beta, tol):
        return SimpleNamespace(mu=1.0 + alpha**order, error_estimate=0.0)

    monkeypatch.setattr(ad, "solution", fake)
    rec = ad.alpha_dependence_small_lam()
    assert rec.measured == pytest.approx(2.0**-order, rel=1e-9)
    assert rec.passed is passes
