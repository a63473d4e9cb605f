"""softlube.fit and ``softlube fit``: contact parameters from a measured Stribeck curve.

The Jacobian of the line model is checked against finite differences of tight solves, the
chain rule to the groups against finite differences of the groups, the intervals against a
closed-form nonlinear problem, the whole fit against noise-free data from the model, and
every refusal (identifiability, bad input) happens before any solve.
"""

import json
import math

import numpy as np
import pytest

import softlube
from softlube.cli import main
from softlube.numerics.errors import ConvergenceError
from softlube.numerics.fit import intervals, stribeck
from softlube.numerics.fit.parametrisation import (
    group_jacobian,
    groups,
    identifiability_problem,
    to_value,
    to_variable,
)
from softlube.numerics.fit.stribeck import StribeckModel

SMOOTH = {
    "radius": 0.01,
    "load": 100.0,
    "viscosity": 0.1,
    "thickness": 5e-5,
    "shear_modulus": 1e5,
    "poisson": 0.3,
}
PATTERN = {**SMOOTH, "amplitude": 3.6e-6, "wavelength": 7.2e-4, "phase": 0.3}
FULL_SMOOTH = {**SMOOTH, "amplitude": 0.0, "wavelength": None, "phase": 0.0}


def _speeds(values, lo=-1.0, hi=2.0, n=8):
    return np.logspace(lo, hi, n) / groups(values)["lam_per_speed"]


@pytest.fixture()
def no_solves(monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("a solve was started")

    monkeypatch.setattr(stribeck, "solve", refuse)


# --------------------------------------------------------------------- refusals, no solve
def test_compliance_names_are_refused_naming_the_compliance(no_solves):
    speeds = _speeds(PATTERN)
    with pytest.raises(ValueError, match=r"only through its compliance K = l_s \(1 - 2 nu\)") as e:
        softlube.fit(speeds, np.ones(8), PATTERN, fit=["thickness", "shear_modulus"])
    assert "\n" not in str(e.value)


def test_combinations_the_curve_cannot_separate_are_named(no_solves):
    msg = identifiability_problem(("radius", "load", "viscosity"), FULL_SMOOTH)
    assert "2 independent combinations" in msg and "ell/(2R) ~ R^(-2/3) L^(1/3)" in msg
    assert identifiability_problem(("shear_modulus", "amplitude"), PATTERN) is None
    with pytest.raises(ValueError, match="fit at most 2"):
        softlube.fit(_speeds(SMOOTH), np.ones(8), SMOOTH, fit="radius,load,viscosity")
    with pytest.raises(ValueError, match="smooth cylinder"):
        softlube.fit(_speeds(SMOOTH), np.ones(8), SMOOTH, fit=["phase"])


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"speeds": [1.0, -2.0, 3.0]}, r"speeds must be finite numbers > 0: speeds\[1\]"),
        ({"mu": [1.0, float("nan"), 1.0]}, r"mu must be finite numbers: mu\[1\] = nan"),
        ({"mu": [1.0, 2.0]}, "one value per speed"),
        ({"mu_err": [1.0, 0.0, 1.0]}, r"mu_err must be finite numbers > 0"),
        (
            {"fit": ["shear_modulus", "amplitude", "wavelength", "phase"], "contact": PATTERN},
            "fewer points",
        ),
        (
            {"speeds": [1.0, 2.0], "mu": [0.1, 0.2], "fit": ["shear_modulus", "viscosity"]},
            "one more to estimate the noise",
        ),
        ({"fit": ["stiffness"]}, "unknown name 'stiffness'"),
        ({"fit": ["radius", "radius"]}, "radius is named twice"),
        ({"fit": ["amplitude"]}, "amplitude guess must be > 0"),
        ({"contact": {**SMOOTH, "speed": 1.0}}, "unknown name 'speed' .the speeds are the data's"),
        ({"contact": {k: v for k, v in SMOOTH.items() if k != "radius"}}, "radius is missing"),
        ({"contact": {**SMOOTH, "poisson": 0.7}}, r"poisson must be in \[0, 0.5\)"),
        ({"contact": {**SMOOTH, "amplitude": 1e-6}}, "wavelength must be given"),
        ({"model": "rigid"}, "model must be one of full, cavitation"),
        ({"model": "cavitation"}, "implemented for model full only"),
        ({"speeds": [1.0, 1.0, 2.0]}, "speeds must be distinct"),
    ],
)
def test_bad_input_is_one_line_naming_it(no_solves, kw, match):
    args = {
        "speeds": [1.0, 2.0, 3.0],
        "mu": [0.1, 0.2, 0.3],
        "contact": SMOOTH,
        "fit": ["shear_modulus"],
    }
    args.update(kw)
    with pytest.raises(ValueError, match=match) as e:
        softlube.fit(args.pop("speeds"), args.pop("mu"), args.pop("contact"), **args)
    assert "\n" not in str(e.value)


# ------------------------------------------------------------------------ the chain rule
def test_group_jacobian_is_the_derivative_of_the_groups():
    names = tuple(n for n in PATTERN)
    u0 = np.array([to_variable(n, PATTERN[n]) for n in names])
    G = group_jacobian(names, PATTERN)

    def logs(u):
        g = groups({n: to_value(n, float(x)) for n, x in zip(names, u, strict=True)})
        return np.array(
            [
                math.log(g["s"]),
                math.log(g["lam_per_speed"]),
                math.log(g["alpha"]),
                math.log(g["beta"]),
                g["phase"],
            ]
        )

    for j in range(len(names)):
        e = np.zeros(len(names))
        e[j] = 1e-6
        fd = (logs(u0 + e) - logs(u0 - e)) / 2e-6
        assert np.allclose(fd, G[:, j], rtol=1e-7, atol=1e-8), names[j]


def test_line_jacobian_against_finite_differences_of_tight_solves():
    """d mu_phys/d u at 6 speeds of a patterned line, for five fitted names at once."""
    names = ("viscosity", "shear_modulus", "amplitude", "wavelength", "phase")
    speeds = _speeds(PATTERN, -1.3, 1.7, 6)
    line = StribeckModel(speeds, PATTERN, names, tol=1e-10)
    u0 = np.array([to_variable(n, PATTERN[n]) for n in names])
    J = line.evaluate(u0).jacobian
    for j, name in enumerate(names):
        h = 1e-4
        e = np.zeros(len(names))
        e[j] = h
        d1 = (line.evaluate(u0 + e, False).mu - line.evaluate(u0 - e, False).mu) / (2 * h)
        d2 = (line.evaluate(u0 + e / 2, False).mu - line.evaluate(u0 - e / 2, False).mu) / h
        fd = (4 * d2 - d1) / 3
        # solves at tol 1e-10: ~1e-10 mu / h in each difference
        noise = 4e-10 * np.abs(line.evaluate(u0, False).mu) / h + np.abs(d2 - d1)
        assert np.all(np.abs(fd - J[:, j]) <= 3 * noise + 1e-9 * np.abs(J).max()), name


# ------------------------------------------------------------------------ the intervals
def test_profile_interval_on_a_closed_form_nonlinear_model():
    """One residual r(u) = (e^u - 1)/sigma: chi2 = r^2, u* = 0, the Jacobian interval is
    +- q sigma, the profile one ln(1 -+ q sigma) exactly; sigma = 0.3 is nonlinear enough for
    the Jacobian interval to be refused, sigma = 0.01 is not."""
    q = intervals.quantile(True, 10)
    for sigma, kind in ((0.3, "profile"), (0.01, "jacobian")):

        def chi2(u, s=sigma):
            return float(((math.exp(u[0]) - 1) / s) ** 2)

        cov = intervals.covariance(np.array([[1.0 / sigma]]), 1.0)
        lo, hi, got, ratios = intervals.interval(
            0, np.array([0.0]), cov, q, 1.0, 0.0, chi2, lambda j, v, g: chi2([v])
        )
        assert got == kind, ratios
        exact = (math.log(1 - q * sigma), math.log(1 + q * sigma))
        if kind == "profile":
            # the ends to PROFILE_RTOL in Delta chi2, i.e. ~1% of the distance in u
            assert lo == pytest.approx(exact[0], rel=0.02) and hi == pytest.approx(
                exact[1], rel=0.02
            )
        else:
            assert (lo, hi) == pytest.approx((-q * sigma, q * sigma), rel=1e-12)


# ---------------------------------------------------------------------------- the fit
def test_fit_recovers_noise_free_data_of_the_model():
    names = ("shear_modulus", "viscosity")
    speeds = _speeds(FULL_SMOOTH)
    truth = StribeckModel(speeds, FULL_SMOOTH, names, tol=1e-10)
    mu = truth.evaluate(np.array([to_variable(n, SMOOTH[n]) for n in names]), False).mu
    guess = {**SMOOTH, "shear_modulus": 1.5e5, "viscosity": 0.07}
    r = softlube.fit(speeds, mu, guess, fit=names, mu_err=0.02 * mu)
    for n in names:
        f = r.fitted[n]
        assert f.value == pytest.approx(SMOOTH[n], rel=1e-5), n
        assert f.ci95[0] < SMOOTH[n] < f.ci95[1] and f.interval == "jacobian"
    assert r.chi2 < 1e-6 and r.converged and r.dof == 6
    assert any("strongly correlated" in w for w in r.warnings)
    d = r.to_dict()
    for key in (
        "fitted",
        "chi2",
        "dof",
        "reduced_chi2",
        "correlation",
        "converged",
        "iterations",
        "wall_s",
        "points",
    ):
        assert key in d
    assert set(d["points"][0]) >= {"speed", "mu", "mu_model", "residual"}
    json.dumps(d)  # JSON-ready


def test_a_point_that_fails_is_retried_from_the_other_side_or_reported(monkeypatch):
    real = stribeck.solve
    speeds = _speeds(FULL_SMOOTH, -1.0, 1.0, 5)
    lam_bad = sorted(p * groups(FULL_SMOOTH)["lam_per_speed"] for p in speeds)[1]

    def from_fast_side_fails(p, **kw):
        start = kw.get("start")
        if abs(p.lam / lam_bad - 1) < 1e-9 and (start is None or start.params.lam > p.lam):
            raise ConvergenceError("line search failed (test)", stage="test")
        return real(p, **kw)

    names = ("shear_modulus",)
    u0 = np.array([to_variable("shear_modulus", SMOOTH["shear_modulus"])])
    monkeypatch.setattr(stribeck, "solve", from_fast_side_fails)
    ev = StribeckModel(speeds, FULL_SMOOTH, names, tol=1e-8).evaluate(u0)
    assert not ev.failures and np.all(np.isfinite(ev.mu))  # rescued from the slow side

    def always_fails(p, **kw):
        if abs(p.lam / lam_bad - 1) < 1e-9:
            raise ConvergenceError("line search failed (test)", stage="test")
        return real(p, **kw)

    monkeypatch.setattr(stribeck, "solve", always_fails)
    ev = StribeckModel(speeds, FULL_SMOOTH, names, tol=1e-8).evaluate(u0)
    assert len(ev.failures) == 1 and np.isnan(ev.mu[1]) and np.isnan(ev.jacobian[1]).all()
    assert ev.failures[0][0] == pytest.approx(speeds[1])
    with pytest.raises(ConvergenceError, match="failed point"):
        softlube.fit(speeds, np.ones(5), SMOOTH, fit=names, mu_err=np.ones(5), grid=1)


# ------------------------------------------------------------------------------- CLI
def _files(tmp_path, rows, contact, header="speed,mu,mu_err"):
    data = tmp_path / "data.csv"
    data.write_text(
        header + "\n" + "\n".join(",".join(repr(float(v)) for v in r) for r in rows) + "\n"
    )
    cfile = tmp_path / "contact.json"
    cfile.write_text(json.dumps(contact))
    return str(data), str(cfile)


def test_cli_fit_json_and_plot(tmp_path, capsys):
    speeds = _speeds(FULL_SMOOTH, -1.0, 2.0, 6)
    line = StribeckModel(speeds, FULL_SMOOTH, ("shear_modulus",), tol=1e-9)
    mu = line.evaluate(np.array([to_variable("shear_modulus", 1e5)]), False).mu
    rows = [
        (v, m * (1 + 0.01 * (-1) ** i), 0.01 * m)
        for i, (v, m) in enumerate(zip(speeds, mu, strict=True))
    ]
    data, contact = _files(tmp_path, rows, {**SMOOTH, "shear_modulus": 6e4})
    plot = tmp_path / "fit.png"
    code = main(
        ["fit", data, "--params", contact, "--fit", "shear_modulus", "--json", "--plot", str(plot)]
    )
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and plot.stat().st_size > 10_000
    f = out["fitted"]["shear_modulus"]
    assert f["ci95"][0] < 1e5 < f["ci95"][1] and out["dof"] == 5 and len(out["points"]) == 6


@pytest.mark.parametrize(
    ("header", "argv_extra", "contact", "match"),
    [
        ("speed,friction", [], SMOOTH, "unknown column 'friction'"),
        ("speed", [], SMOOTH, "missing column 'mu'"),
        ("speed,mu,mu_err", ["--fit", "thickness,shear_modulus"], SMOOTH, "compliance K"),
        ("speed,mu,mu_err", ["--plot", "out.gif"], SMOOTH, "--plot must end in .png, .pdf, .svg"),
        ("speed,mu,mu_err", [], {**SMOOTH, "colour": 1}, "unknown name 'colour'"),
    ],
)
def test_cli_fit_bad_input_exit_2(tmp_path, capsys, header, argv_extra, contact, match):
    n = len(header.split(","))
    rows = [tuple([0.1 * (i + 1), 0.01, 0.001][:n]) for i in range(4)]
    data, cfile = _files(tmp_path, rows, contact, header)
    argv = ["fit", data, "--params", cfile, "--fit", "shear_modulus", *argv_extra]
    if argv_extra[:1] == ["--fit"]:
        argv = ["fit", data, "--params", cfile, *argv_extra]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert match in err and "\n" not in err


def test_cli_fit_lists_are_the_library_lists_and_help_loads_no_numerics():
    import subprocess
    import sys

    from softlube.cli import names
    from softlube.numerics.fit import CONTACT_NAMES
    from softlube.numerics.fit.inputs import MODELS

    assert names.FIT_NAMES == CONTACT_NAMES and names.FIT_MODELS == MODELS
    probe = (
        "import sys; from softlube.cli import main\n"
        "try:\n    main(['fit', '--help'])\nexcept SystemExit:\n    pass\n"
        "print([m for m in sys.modules if m.split('.')[0] in ('numpy', 'scipy', 'numba')"
        " or m.startswith('softlube.numerics')], file=sys.stderr)"
    )
    r = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert "--params" in r.stdout and r.stderr.strip().splitlines()[-1] == "[]"


@pytest.mark.slow
def test_fit_goes_on_past_a_jump_of_chi2_to_the_global_minimum():
    """alpha = 0.30, beta = 0.50: the box of guesses reaches a fold of the Stribeck curve
    (two steady states near lam = 0.017 for beta >~ 0.55), and chi2 jumps where it crosses a
    measured speed. From 1.3 x the shear modulus and 0.86 x the amplitude the polish first
    stops at such a jump (chi2 86 against 20 at the truth, benchmarks/fit_coverage.py --truth
    fold, seed 0); going on from the lower Jacobian-interval end reaches the global minimum."""
    truth = {**SMOOTH, "amplitude": 4.5e-6, "wavelength": 3.6e-4, "phase": 0.0}
    names = ("shear_modulus", "amplitude")
    speeds = np.logspace(-3, 2, 30) / groups(truth)["lam_per_speed"]
    line = StribeckModel(speeds, truth, names, tol=1e-9)
    mu_true = line.evaluate(np.array([to_variable(n, truth[n]) for n in names]), False).mu
    rng = np.random.default_rng(0)
    mu = mu_true * (1 + 0.02 * rng.standard_normal(30))
    chi2_truth = float(np.sum(((mu - mu_true) / (0.02 * mu_true)) ** 2))
    guess = {**truth, "shear_modulus": 129854.27, "amplitude": 3.8577719e-06}
    r = softlube.fit(speeds, mu, guess, fit=names, mu_err=0.02 * mu_true)
    assert r.chi2 <= chi2_truth and r.converged, (r.chi2, chi2_truth, r.warnings)
    for n in names:
        lo, hi = r.fitted[n].ci95
        assert lo < truth[n] < hi, n
