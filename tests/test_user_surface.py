"""What a user touches: profile files that load with no options (pandas, numpy), SI profiles
under --physical, ``--plot`` with ``--format``/``--dpi``, ``Solution.plot`` and
``SweepResult.plot``, progress bars that stay off stdout, the numba compile notice."""

import json

import numpy as np
import pytest

from softlube import numerics as n
from softlube import physical
from softlube.cli import app as cli
from softlube.cli import progress

GEL = dict(
    radius=10e-3,
    load=2.0,
    viscosity=1e-3,
    speed=1e-2,
    thickness=20e-6,
    shear_modulus=10e3,
    poisson=0.3,
    amplitude=0.5e-6,
    wavelength=40e-6,
)
GEL_FLAGS = [
    "--physical",
    "--radius",
    "0.01",
    "--load",
    "2",
    "--viscosity",
    "1e-3",
    "--speed",
    "0.01",
    "--thickness",
    "20e-6",
    "--shear-modulus",
    "10e3",
    "--poisson",
    "0.3",
    "--amplitude",
    "0.5e-6",
    "--wavelength",
    "40e-6",
]


@pytest.fixture(scope="module")
def sol():
    return n.solve(n.Params(2.0, 0.3, 0.5, 0.2), tol=1e-6)


@pytest.fixture
def mpl():
    return pytest.importorskip("matplotlib", reason="pip install 'softlube[plots]'")


def _main(capsys, *args):
    capsys.readouterr()
    try:
        code = cli.main(list(args))
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def test_profile_csv_loads_with_no_options(tmp_path, capsys, sol):
    pd = pytest.importorskip("pandas")
    path = tmp_path / "out.csv"
    code, _, err = _main(
        capsys,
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
    )
    assert code == 0, err
    df = pd.read_csv(path)  # no options
    assert list(df.columns) == ["x", "p", "h", "cumulative_drag", "cumulative_lift"]
    assert len(df) == sol.x.size and df.dtypes.map(lambda t: t.kind).eq("f").all()
    a = np.genfromtxt(path, names=True, delimiter=",")
    np.testing.assert_array_equal(a["x"], df["x"].to_numpy())
    np.testing.assert_array_equal(df["p"].to_numpy(), sol.p)  # %.17g: every double exactly
    meta = json.loads(path.with_name("out.csv.json").read_text())
    assert meta["mu"] == sol.mu and set(meta["columns"]) == set(df.columns)
    # the totals (both far-field tails) are the solver's: cumulative_drag()[1][-1], the load
    assert meta["totals"]["cumulative_drag"] == sol.cumulative_drag()[1][-1]
    assert meta["totals"]["cumulative_lift"] == sol.load


def test_physical_profile_is_in_si_units(tmp_path, capsys):
    pd = pytest.importorskip("pandas")
    path = tmp_path / "gel.csv"
    code, out, err = _main(capsys, "solve", *GEL_FLAGS, "--tol", "1e-6", "--profile", str(path))
    assert code == 0, err
    df = pd.read_csv(path)
    assert list(df.columns) == [
        "x_m",
        "p_Pa",
        "h_m",
        "cumulative_friction_N_per_m",
        "cumulative_load_N_per_m",
    ]
    contact = physical.Contact(**GEL)
    s, si = physical.solve_physical(contact, tol=1e-6)
    sc = contact.scales()
    np.testing.assert_allclose(df["x_m"], s.x * sc.half_length, rtol=1e-14)
    np.testing.assert_allclose(df["h_m"], s.h * sc.depth, rtol=1e-14)
    assert df["p_Pa"].max() == pytest.approx(si.peak_pressure, rel=1e-12)
    meta = json.loads(path.with_name("gel.csv.json").read_text())
    # the totals carry the SI load and the friction force (cylinder form: to the cylinder-wall
    # miss, measured 3e-7 relative here)
    assert meta["totals"]["cumulative_load_N_per_m"] == pytest.approx(GEL["load"], rel=1e-12)
    assert meta["totals"]["cumulative_friction_N_per_m"] == pytest.approx(
        si.friction_force, rel=1e-5
    )
    # the table gives the physical friction coefficient beside the rescaled mu
    rows = {ln.split()[0]: ln.split()[1] for ln in out.splitlines()}
    assert float(rows["friction_coefficient"]) == pytest.approx(si.friction_coefficient, rel=1e-9)
    assert float(rows["mu"]) == pytest.approx(s.mu, rel=1e-9)


@pytest.mark.parametrize("fmt, magic", [("png", b"\x89PNG"), ("pdf", b"%PDF"), ("svg", b"<?xml")])
def test_solve_plot_in_every_format(fmt, magic, tmp_path, capsys, mpl):
    path = tmp_path / f"sol.{fmt}"
    code, _, err = _main(capsys, "--tol", "1e-4", "--plot", str(path), "--dpi", "60")
    assert code == 0, err
    assert path.read_bytes()[: len(magic)] == magic


@pytest.mark.parametrize(
    "args, flag",
    [
        (["--plot", "x.txt"], "--plot"),
        (["--plot", "x.png", "--format", "pdf"], "--format"),
        (["--format", "svg"], "--format"),
        (["--dpi", "300"], "--dpi"),
        (["--plot", "x.png", "--dpi", "5"], "--dpi"),
    ],
)
def test_figure_flags_exit_2_naming_the_flag(args, flag, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = _main(capsys, "--tol", "1e-4", *args)
    assert code == 2 and out == "" and flag in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())  # refused before solving


def test_solution_plot_returns_the_axes(sol, mpl):
    import matplotlib

    matplotlib.use("Agg")
    axes = sol.plot()
    assert len(axes) == 3 and axes[0].figure is axes[2].figure
    lo, hi = axes[0].get_xlim()
    assert -5 < lo < -1 and 1 < hi < 5 and sol.x[-1] > 20  # the contact, not all of [-X, X]
    ax = sol.plot(axes[1], what="pressure")
    assert ax is axes[1]
    with pytest.raises(ValueError, match="ax must hold 2 Axes"):
        sol.plot(axes[0], what=("film", "pressure"))
    with pytest.raises(ValueError, match="what must list panels"):
        sol.plot(what=("film", "nope"))
    contact = physical.Contact(**GEL)
    si_axes = sol.plot(scales=contact.scales(), what=("film", "forces"))
    assert si_axes[0].get_ylabel() == "film thickness h"
    assert "m" in si_axes[0].yaxis.get_major_formatter()(1e-6)  # EngFormatter: "1 µm"
    matplotlib.pyplot.close("all")


def test_sweep_plot(tmp_path, mpl):
    import matplotlib

    matplotlib.use("Agg")
    from softlube import sweep

    res = sweep({"lam": (0.5, 5.0), "alpha": (0.1,), "beta": (0.0, 1.0)}, tol=1e-4, workers=1)
    ax = res.plot()
    assert ax.get_xscale() == "log" and len(ax.get_lines()) == 2
    assert ax.get_xlabel() == r"speed $\lambda$"
    ax = res.plot(x="beta")
    assert ax.get_xscale() == "linear" and len(ax.get_lines()) == 2
    matplotlib.pyplot.close("all")


def test_sweep_cli_json_has_no_bar_and_plots(tmp_path, capsys, mpl):
    plot = tmp_path / "mu.svg"
    code, out, err = _main(
        capsys,
        "sweep",
        "--lam",
        "0.5,5",
        "--beta",
        "0",
        "--tol",
        "1e-4",
        "--workers",
        "1",
        "--out",
        str(tmp_path / "s"),
        "--json",
        "--plot",
        str(plot),
    )
    assert code == 0, err
    assert json.loads(out)["points"] == 2 and "\r" not in err and "it/s" not in err
    assert plot.read_bytes().startswith(b"<?xml")


def test_no_bar_without_a_terminal(monkeypatch):
    monkeypatch.setattr("sys.stderr.isatty", lambda: False, raising=False)
    assert isinstance(progress.progress_bar("x", 3), progress.NullBar)


def test_compile_notice_once_before_the_first_compile(capsys):
    numba = pytest.importorskip("numba")
    from softlube.numerics.discretisation import compile_notice

    compile_notice.install(__name__)

    @numba.njit(cache=False)
    def twice(v):
        return 2.0 * v

    @numba.njit(cache=False)
    def thrice(v):
        return 3.0 * v

    capsys.readouterr()
    assert twice(1.0) == 2.0 and thrice(1.0) == 3.0 and twice(2) == 4
    err = capsys.readouterr().err
    assert err.count("compiling the solver's loops") == 1, err
