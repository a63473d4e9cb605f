"""CLI of issue 10: softlube sweep, softlube solve --physical [--speeds], softlube figures."""

import json

import pytest

from softlube.cli import main
from softlube.cli.sweep import parse_spec

PHYS = [
    "solve",
    "--physical",
    "--radius",
    "0.02",
    "--load",
    "100",
    "--viscosity",
    "1.0",
    "--thickness",
    "5e-5",
    "--shear-modulus",
    "3e5",
    "--poisson",
    "0.3",
]


@pytest.mark.parametrize(
    "spec, values",
    [
        ("0.5", (0.5,)),
        ("0.1,0.2, 0.5", (0.1, 0.2, 0.5)),
        ("0:1:3", (0.0, 0.5, 1.0)),
        ("0.01:100:5log", (0.01, 0.1, 1.0, 10.0, 100.0)),
    ],
)
def test_spec(spec, values):
    assert parse_spec(spec, "--lam") == pytest.approx(values, rel=1e-14)


@pytest.mark.parametrize("spec", ["", "a", "1:2", "1:2:0", "0:1:3log", "1:2:xlog", "nan", "1,inf"])
def test_bad_spec_names_the_option(spec):
    with pytest.raises(ValueError, match=r"^--lam"):
        parse_spec(spec, "--lam")


def test_sweep_cli_resumes(tmp_path, capsys):
    args = [
        "sweep",
        "--lam",
        "0.5,5",
        "--beta",
        "0,1",
        "--out",
        str(tmp_path),
        "--tol",
        "1e-6",
        "--workers",
        "1",
        "--json",
    ]
    assert main(args) == 0
    first = json.loads(capsys.readouterr().out)
    assert (first["points"], first["computed"], first["reused"], first["failed"]) == (4, 4, 0, 0)
    assert {r["status"] for r in first["rows"]} == {"ok"}
    assert main(args) == 0
    again = json.loads(capsys.readouterr().out)
    assert (again["computed"], again["reused"]) == (0, 4)
    assert [r["mu"] for r in again["rows"]] == [r["mu"] for r in first["rows"]]
    assert main(["sweep", "--lam", "abc", "--out", str(tmp_path)]) == 2
    assert "--lam must be" in capsys.readouterr().err


def test_solve_physical_json(capsys):
    assert (
        main(
            [
                *PHYS,
                "--speed",
                "1e-3",
                "--amplitude",
                "2e-7",
                "--wavelength",
                "6e-5",
                "--tol",
                "1e-6",
                "--json",
            ]
        )
        == 0
    )
    d = json.loads(capsys.readouterr().out)
    for k in (
        "lam",
        "alpha",
        "beta",
        "mu",
        "friction_coefficient",
        "friction_force_N_per_m",
        "min_film_thickness_m",
        "central_film_thickness_m",
        "peak_pressure_Pa",
        "contact_half_length_m",
        "warnings",
    ):
        assert k in d
    assert d["friction_coefficient"] == pytest.approx(
        d["mu"] * d["half_length_m"] / (2 * 0.02), rel=1e-14
    )
    assert d["warnings"] == []


def test_solve_physical_errors_and_warnings(capsys):
    assert main([*PHYS, "--speed", "1e-3", "--poisson", "0.5"]) == 2
    assert "poisson must be in [0, 0.5)" in capsys.readouterr().err
    assert main([a for a in PHYS if a not in ("--radius", "0.02")] + ["--speed", "1"]) == 2
    assert "--radius is required" in capsys.readouterr().err
    assert main([*PHYS]) == 2
    assert "--speed or --speeds is required" in capsys.readouterr().err
    assert main([*PHYS, "--speed", "1e-3", "--thickness", "1e-3", "--tol", "1e-5", "--json"]) == 0
    cap = capsys.readouterr()
    assert "Winkler" in cap.err and any("Winkler" in w for w in json.loads(cap.out)["warnings"])


def test_stribeck_curve(capsys, tmp_path):
    assert (
        main(
            [
                *PHYS,
                "--speeds",
                "1e-4:1e-2:3log",
                "--tol",
                "1e-6",
                "--store",
                str(tmp_path),
                "--json",
            ]
        )
        == 0
    )
    d = json.loads(capsys.readouterr().out)
    pts = d["points"]
    assert [p["speed_m_per_s"] for p in pts] == pytest.approx([1e-4, 1e-3, 1e-2], rel=1e-14)
    assert all(p["status"] == "ok" for p in pts)
    # lam is proportional to the speed (lam = 32 eta v R^2/(L ell^2))
    assert pts[2]["lam"] / pts[0]["lam"] == pytest.approx(100.0, rel=1e-13)
    # rerun from the store: the same SI outputs, from the stored scalars (no profile arrays)
    assert (
        main(
            [
                *PHYS,
                "--speeds",
                "1e-4:1e-2:3log",
                "--tol",
                "1e-6",
                "--store",
                str(tmp_path),
                "--json",
            ]
        )
        == 0
    )
    again = json.loads(capsys.readouterr().out)["points"]
    for key in (
        "friction_coefficient",
        "min_film_thickness_m",
        "central_film_thickness_m",
        "peak_pressure_Pa",
        "penetration_depth_m",
    ):
        assert [p[key] for p in again] == pytest.approx([p[key] for p in pts], rel=1e-14), key


def test_figures_cli(tmp_path, capsys):
    pytest.importorskip(
        "matplotlib", reason="matplotlib not installed: pip install 'softlube[plots]'"
    )
    assert main(["figures", "--out", str(tmp_path), "--only", "dry_width", "--quiet"]) == 0
    assert (tmp_path / "dry_width.png").exists() and (tmp_path / "INDEX.md").exists()
    assert "1 figure(s)" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        main(["figures", "--only", "nope"])
    assert exc.value.code == 2
