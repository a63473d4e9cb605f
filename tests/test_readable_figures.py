"""Figures a reader can read: the paper figures' defects stay fixed (nothing clipped, every
curve told apart, plain tick labels, no curve under a legend) and the verification figures
carry words, LaTeX symbols, the expected value and verdicts without contradiction."""

import numpy as np
import pytest

from softlube.verification import fit_plots
from softlube.verification.figures import data as fd
from softlube.verification.figures import paper
from softlube.verification.figures import plots as fp
from softlube.verification.records import CheckRecord

pytest.importorskip("matplotlib", reason="pip install 'softlube[plots]'")


def _record(**kw):
    base = dict(
        name="large_lam_c_law",
        claim="smooth, lam -> inf: |c| = (pi/128)^(2/7) lam^(4/7)",
        expected="exponent 4/7",
        expected_value=4 / 7,
        measured=0.5714,
        tolerance=1e-3,
        why="3 standard errors",
        passed=True,
    )
    return CheckRecord(**{**base, **kw})


def _tick_texts(axis):
    axis.figure.canvas.draw()
    return [t.get_text() for t in axis.get_ticklabels(which="both") if t.get_text()]


def test_verdicts_read_without_contradiction():
    assert fit_plots.status_text(_record()) == "pass"
    assert fit_plots.status_text(_record(passed=False)) == "FAIL"
    refuted = _record(name="erratum_D2", verdict="refuted")
    assert fit_plots.status_text(refuted) == "printed statement refuted: check passed"
    claim = _record(name="claim1_alpha_independence", verdict="confirmed", passed=False)
    assert fit_plots.status_text(claim) == "claim confirmed: check FAILED"


@pytest.mark.parametrize(
    "ascii_, expected",
    [
        ("mu / lam^(1/2)", r"$\mu\ /\ \lambda^{1/2}$"),
        ("relative error of h_star", "relative error of $h^*$"),
        ("intervals N", "intervals $N$"),
        ("k = pi/ahat", r"$k\ =\ \pi/\hat\alpha$"),
        ("Hermite-Simpson converges at 4th order", "Hermite-Simpson converges at 4th order"),
    ],
)
def test_ascii_labels_become_mathtext(ascii_, expected):
    assert fit_plots.mathtext(ascii_) == expected


def test_unparsable_math_stays_ascii():
    assert fit_plots.mathtext("x^{") == "x^{"


def _slope_fit(slope, x=(1.0, 10.0, 100.0)):
    x = np.asarray(x)
    return {
        "slope": slope,
        "stderr": 1e-3,
        "intercept": 0.0,
        "log_x": True,
        "log_y": True,
        "x": list(x),
        "y": list(x**slope),
        "x_label": "lam",
        "y_label": "|c|",
    }


def test_expected_value_is_drawn_beside_the_fit():
    rec = _record(measured=0.5714)
    fit = _slope_fit(0.5714)
    assert fit_plots.expected_overlay(rec, fit) == {"kind": "slope", "slope": 4 / 7}
    fig = fit_plots.fit_figure(fit, rec, "fit", [("fit", fit)])
    ax = fig.axes[0]
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels[0] == "full numerics" and labels[1].startswith("fit: slope 0.5714")
    assert labels[2].startswith("expected: exponent $4/7$")
    assert r"$\lambda$" in ax.get_xlabel() and r"\lambda" in ax.get_title(loc="left")
    # an order of convergence measured as minus the slope of error against N
    order = _record(name="mesh_order_newton", expected_value=4.0, measured=4.05)
    falling = _slope_fit(-4.05)
    assert fit_plots.expected_overlay(order, falling, -1.0) == {"kind": "slope", "slope": -4.0}
    assert fit_plots._slope_sign(order, [("f", falling)]) == -1.0
    # a series whose constant term is the measured limit: the expected limit as a line
    series = {
        "coef": [6.2832, -2.1636],
        "exponents": [0.0, 2.0],
        "stderr": [1e-6, 1e-3],
        "x": [0.01, 0.1, 0.2],
        "y": [6.28, 6.26, 6.19],
        "x_label": "Lambda",
    }
    smooth = _record(name="smooth_D0", expected="2 pi", expected_value=2 * np.pi, measured=6.2832)
    assert fit_plots.expected_overlay(smooth, series) == {"kind": "limit", "value": 2 * np.pi}
    fig = fit_plots.fit_figure(series, smooth, "blind_fit", [("blind_fit", series)])
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend[1] == r"fit: $6.2832 - 2.1636\,\Lambda^{2}$"
    assert legend[2] == r"expected: $2\ \pi$ = 6.28319"


def _profile_data(hmax_of_lam5=5.5):
    x = np.linspace(-2, 2, 81)
    rows = [
        dict(
            lam=lam, beta=1.0, x=float(v), p=float(max(0, 1 - v * v)), h=float(scale * (1 + v * v))
        )
        for lam, scale in ((5.0, hmax_of_lam5 / 5), (0.5, 0.5))
        for v in x
    ]
    return fd.FigureData(
        "profiles", {"profiles": rows}, {"alpha": 0.1, "beta": 1.0, "lams": [5.0, 0.5]}
    )


def test_profiles_show_every_curve_whole():
    ax = fp.plot_profiles(_profile_data(5.5), "h")
    assert ax.get_ylim()[1] >= 5.5  # the lam = 5 curve is not clipped (was: ylim 4)


def test_mu_lambda_alpha_curves_are_told_apart():
    lams = [0.1, 1.0, 10.0]
    rows = [
        dict(lam=lam, alpha=a, beta=0.2, mu=lam**0.6 * (1 + 0.01 * a), status="ok")
        for lam in lams
        for a in (0.05, 0.1, 0.4)
    ]
    meta = {
        "lams": lams,
        "alphas_at_beta_0.2": [0.05, 0.1, 0.4],
        "betas_at_alpha_0.1": [0.0],
        "small_lam_law": {"k'": 0.9},
        "large_lam_law": {"K": 1.3, "exponent": 5 / 7},
    }
    ax = fp.plot_mu_lambda(fd.FigureData("mu_lambda", {"mu": rows}, meta), "alpha")
    lines = ax.get_lines()[:3]
    assert len({(ln.get_marker(), ln.get_linestyle()) for ln in lines}) == 3
    (inset,) = ax.child_axes  # the relative differences the eye cannot see on the log axes
    assert len(inset.get_lines()) >= 2 and "%" in inset.get_title()


def test_log_ticks_are_plain_numbers():
    b = np.geomspace(0.5, 1000, 30)
    rows = [dict(beta=float(v), n_l_f=1.63 * v**-0.25, law=1.63 * v**-0.25) for v in b]
    ax = fp.plot_dry_width(
        fd.FigureData("dry_width", {"dry": rows}, {"alpha": 0.1, "prefactor": 1.633})
    )
    texts = _tick_texts(ax.yaxis) + _tick_texts(ax.xaxis)
    assert "2" in texts and "1000" in texts
    assert not [t for t in texts if "times" in t or "10^" in t], texts


def test_cumulative_keeps_h_out_of_the_legends_axes():
    x = np.linspace(-2, 2, 81)
    rows = [
        dict(
            x=float(v),
            h=1 + v * v,
            cumulative_drag=float(v),
            cumulative_lift=float(v + 2),
            cumulative_drag_wall=float(v + 1),
        )
        for v in x
    ]
    meta = {"lam": 0.05, "alpha": 0.1, "beta": 4.0}
    fig = paper.FIGURES["cumulative"].draw(fd.FigureData("cumulative", {"profile": rows}, meta))
    with_legend = [a for a in fig.axes if a.get_legend() is not None]
    strips = [a for a in fig.axes if a.get_legend() is None]
    assert len(with_legend) == 2 and len(strips) == 2
    for a in with_legend:  # the legends' axes hold only the cumulative forces
        assert all("film" not in ln.get_label() for ln in a.get_lines())
        assert "cumulative" in a.get_ylabel()
    assert all("film" in a.get_ylabel() for a in strips)


def test_report_writes_figures_in_the_asked_format(tmp_path):
    from softlube.verification.report import table, write_report

    rec = _record(evidence={"fit": _slope_fit(0.5714)}, verdict=None)
    info = write_report([rec], tmp_path, fmt="svg", dpi=80)
    assert info["figures"] == 1
    (svg,) = tmp_path.glob("*.svg")
    assert (
        svg.read_bytes().startswith(b"<?xml") and svg.name in (tmp_path / "report.md").read_text()
    )
    refuted = _record(name="erratum_D2", verdict="refuted")
    assert "printed statement refuted: check passed" in table([refuted], markdown=True)


def test_figures_cli_format_and_dpi(tmp_path, capsys):
    from softlube.cli.app import main

    assert (
        main(
            [
                "figures",
                "--out",
                str(tmp_path),
                "--only",
                "dry_width",
                "--quiet",
                "--format",
                "pdf",
                "--dpi",
                "72",
            ]
        )
        == 0
    )
    assert (tmp_path / "dry_width.pdf").read_bytes().startswith(b"%PDF")
    assert "`dry_width.pdf`" in (tmp_path / "INDEX.md").read_text()
    assert main(["figures", "--out", str(tmp_path), "--only", "dry_width", "--dpi", "1"]) == 2
