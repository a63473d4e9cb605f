"""Figures: plot functions on tiny data, the data helpers against independent forms, a run."""

import json
import math

import numpy as np
import pytest

from softlube import numerics as n
from softlube.verification.figures import data as fd
from softlube.verification.figures import large_lambda as fl
from softlube.verification.figures import plots as fp
from softlube.verification.figures import profiles as fpr
from softlube.verification.figures.paper import FIGURES, run_figures, write_index


@pytest.fixture
def mpl():
    return pytest.importorskip(
        "matplotlib", reason="matplotlib not installed: pip install 'softlube[plots]'"
    )


def test_large_lambda_law_matches_the_asymptotics_package():
    # an independent implementation of the same fixed-load law (figure_data has D2, L2 and the
    # combination as arguments; asymptotics.semi_analytic_law has the two forms built in)
    from softlube.asymptotics import semi_analytic_law

    for lam, beta in [(1000.0, 4.0), (100.0, 1.0), (1e4, 10.0)]:
        mu, c = fl.large_lambda_law(lam, beta, 11 * math.pi / 8, 1.5 * math.pi)
        ref = semi_analytic_law(lam, beta)
        assert mu == pytest.approx(ref["mu"], rel=1e-12) and c == pytest.approx(ref["c"], rel=1e-12)
        mu, c = fl.large_lambda_law(lam, beta, 1.5 * math.pi, 1.5 * math.pi, eps_squared=False)
        ref = semi_analytic_law(lam, beta, paper_form=True)
        assert mu == pytest.approx(ref["mu"], rel=1e-12) and c == pytest.approx(ref["c"], rel=1e-12)


def test_derived_law_variant_is_the_asymptotics_constants():
    d2, l2, eps, finite = fl.LAW_VARIANTS[fl.DERIVED]
    assert eps and not finite and d2 == pytest.approx(fd.constant("D2"), rel=1e-14)
    assert l2 == pytest.approx(fd.constant("L2"), rel=1e-14)
    # the finite-ahat law tends to the ahat -> 0 one as alpha -> 0
    a = fl.large_lambda_law(1000.0, 4.0, d2, l2, alpha=1e-6)
    b = fl.large_lambda_law(1000.0, 4.0, d2, l2)
    assert a[0] == pytest.approx(b[0], rel=1e-12) and a[1] == pytest.approx(b[1], rel=1e-12)


def test_film_intervals():
    x = np.linspace(0, 1, 11)
    h = np.array([5, 1, 1, 5, 5, 0.5, 5, 5, 1, 1, 1.0])
    assert fpr.film_intervals(x, h, h_star=0.6) == [(0.1, 0.2), (0.5, 0.5), (0.8, 1.0)]


def test_wall_form_cumulative_drag_carries_the_solvers_drag():
    # momentum balance over the film: the moving-wall traction integrates to the same drag as
    # the cylinder form (the solver's drag, tol 1e-8). Trapezoid on the solver's nodes plus the
    # two far-field tails 2 lam/(3|x|): measured relative defects 2.9e-5 .. 5.1e-5 on these.
    for p in (n.Params(0.5, 0.1, 1.0), n.Params(5.0, 0.3, 2.0, 1.3)):
        s = n.solve(p, tol=1e-8)
        W = fpr.wall_drag_cumulative(s)
        total = W[-1] + 2 * p.lam / (3 * abs(s.x[-1]))
        assert total == pytest.approx(s.drag, rel=2e-4)
        assert np.all(np.diff(W)[(s.h[1:] > s.h_star) & (s.h[:-1] > s.h_star)] > 0)


def _tiny(name, tables, meta):
    return fd.FigureData(name, tables, meta, [])


def _profile_rows(lams, beta=1.0):
    x = np.linspace(-2, 2, 41)
    return [
        dict(
            lam=lam,
            beta=beta,
            x=float(v),
            h=float(1 + v * v),
            p=float(max(0, 1 - v * v)),
            cumulative_drag=float(v),
            cumulative_lift=float(v + 2),
            cumulative_drag_wall=float(v + 2),
        )
        for lam in lams
        for v in x
    ]


def _check(ax, lines_at_least):
    from matplotlib.axes import Axes

    assert isinstance(ax, Axes)
    assert len(ax.get_lines()) >= lines_at_least
    assert ax.get_xlabel()


def test_plot_functions_on_tiny_data(mpl):
    prof = _tiny(
        "profiles",
        {"profiles": _profile_rows([5.0, 0.5])},
        {"alpha": 0.1, "beta": 1.0, "lams": [5.0, 0.5]},
    )
    for q in ("h", "p"):
        _check(fp.plot_profiles(prof, q), 2)
    ax = fp.new_axes()
    assert fp.plot_profiles(prof, "h", ax=ax) is ax  # draws on the given axes
    one = {"profile": _profile_rows([0.05])}
    meta = {
        "lam": 0.05,
        "alpha": 0.1,
        "beta": 1.6,
        "films": [(-0.1, 0.1)],
        "h_star": 0.02,
        "film_definition": "h <= 2 h*",
    }
    _check(fp.plot_film_gap(_tiny("film_gap", one, meta)), 2)
    for which in ("drag", "lift"):
        _check(fp.plot_cumulative(_tiny("cumulative", one, meta), which), 1)
    dry = _tiny(
        "dry_pressure",
        {
            "lubricated": one["profile"],
            "dry": [dict(x=0.0, p=1.0), dict(x=1.0, p=0.0)],
            "smooth_dry": [dict(x=0.0, p=1.0), dict(x=1.0, p=0.0)],
        },
        {"lam": 0.05, "alpha": 0.1, "beta": 4.0},
    )
    _check(fp.plot_dry_pressure(dry), 3)
    lams = [0.1, 1.0, 10.0]
    mu_rows = [
        dict(lam=lam, alpha=a, beta=b, mu=lam**0.6, status="ok")
        for lam in lams
        for a, b in [(0.1, 0.2), (0.2, 0.2), (0.1, 0.0)]
    ]
    mul = _tiny(
        "mu_lambda",
        {"mu": mu_rows},
        {
            "lams": lams,
            "alphas_at_beta_0.2": [0.1, 0.2],
            "betas_at_alpha_0.1": [0.0, 0.2],
            "small_lam_law": {"k'": 0.9},
            "large_lam_law": {"K": 1.3, "exponent": 5 / 7},
        },
    )
    for fam in ("alpha", "beta"):
        _check(fp.plot_mu_lambda(mul, fam), 4)
    bet_rows = [
        dict(lam=lam, beta=b, mu=1 + b - b * b / 4, status="ok")
        for lam in (0.1, 1.0)
        for b in (0.0, 1.0, 2.0, 3.0)
    ]
    small = [
        dict(lam=lam, beta=b, even=b * b, odd=0.1 * b, mu_minus_mu0=b * b + 0.1 * b)
        for lam in (0.1, 1.0)
        for b in (0.01, 0.1)
    ]
    mb = _tiny(
        "mu_beta",
        {"mu": bet_rows, "small_beta": small},
        {
            "lams": [0.1, 1.0],
            "betas": [0.0, 1.0, 2.0, 3.0],
            "critical_beta": {"0.1": (2.0, 2.0), "1.0": (2.0, 2.0)},
            "small_beta": {
                "0.1": {"prefactor_from_smallest_beta": 1.0},
                "1.0": {"prefactor_from_smallest_beta": 1.0},
            },
        },
    )
    _check(fp.plot_mu_beta(mb), 4)
    _check(fp.plot_mu_beta_small(mb), 4)
    big_rows = [
        dict(lam=lam, beta=b, mu=lam**0.7 + b, mu_law=lam**0.7, status="ok")
        for lam in (10.0, 100.0)
        for b in (0.0, 4.0)
    ]
    diff = [{"beta": b, "mu_minus_mu0": b * b, "v": 1.1 * b * b} for b in (1.0, 2.0)]
    big = _tiny(
        "large_lambda",
        {"mu": big_rows, "mu_minus_mu0": diff},
        {
            "alpha": 0.6,
            "lams": [10.0, 100.0],
            "betas": [0.0, 4.0],
            "variants": {"v": {"label": "a law"}},
        },
    )
    _check(fp.plot_large_lambda_mu(big), 4)
    _check(fp.plot_large_lambda_dmu(big), 2)
    dw = _tiny(
        "dry_width",
        {"dry": [dict(beta=b, n_l_f=b**-0.25, law=b**-0.25) for b in (1.0, 10.0)]},
        {"alpha": 0.1, "prefactor": 1.633},
    )
    _check(fp.plot_dry_width(dw), 2)


def test_run_one_figure_writes_png_data_and_index(tmp_path, mpl):
    times = run_figures(tmp_path, only=["dry_width"], workers=1, progress=False)
    assert set(times) == {"dry_width"}
    assert (tmp_path / "dry_width.png").stat().st_size > 10_000
    meta = json.loads((tmp_path / "dry_width.json").read_text())
    assert meta["files"] == ["dry_width.csv", "dry_width.png"] and meta["findings"]
    header = (tmp_path / "dry_width.csv").read_text().splitlines()[0].split(",")
    assert {"beta", "n_l_f", "law", "n_patches"} <= set(header)
    index = (tmp_path / "INDEX.md").read_text()
    assert "dry_width.png" in index and "beta^(+1/4)" in index
    assert "mu_beta.png" not in index  # only what is in the directory
    with pytest.raises(ValueError, match=r"^unknown figure 'nope'"):
        run_figures(tmp_path, only=["nope"])
    # a NAME.json softlube did not write (a user's own profiles.json, a broken one) is not
    # indexed, and does not stop the index (was: KeyError / JSONDecodeError traceback)
    (tmp_path / "profiles.json").write_text('{"my": "own data"}')
    (tmp_path / "mu_beta.json").write_text("{broken")
    (tmp_path / "cumulative.json").mkdir()
    write_index(tmp_path)
    index = (tmp_path / "INDEX.md").read_text()
    assert "dry_width.png" in index and "profiles.png" not in index and "mu_beta" not in index


def test_missing_matplotlib_is_a_clear_error(monkeypatch, tmp_path):
    import builtins

    real = builtins.__import__

    def no_mpl(name, *args, **kw):
        if name.startswith("matplotlib"):
            raise ImportError("No module named 'matplotlib'")
        return real(name, *args, **kw)

    monkeypatch.setattr(builtins, "__import__", no_mpl)
    with pytest.raises(ImportError, match=r"pip install 'softlube\[plots\]'"):
        run_figures(tmp_path, only=["dry_width"])
    assert not (tmp_path / "dry_width.png").exists()


def test_every_figure_is_registered_with_a_description():
    assert set(FIGURES) == {
        "profiles",
        "mu_lambda",
        "mu_beta",
        "film_gap",
        "dry_pressure",
        "cumulative",
        "large_lambda",
        "dry_width",
    }
    for spec in FIGURES.values():
        assert spec.shows and spec.title and callable(spec.compute) and callable(spec.draw)
