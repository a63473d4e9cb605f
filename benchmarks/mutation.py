"""Mutation score of the fast test suite: plant realistic bugs one at a time and see which
test catches each.

    nice python benchmarks/mutation.py                 # every mutant, a report at the end
    python benchmarks/mutation.py --check              # only: does each mutant's text match?
    python benchmarks/mutation.py --only far_b6 x_hat  # a few mutants by id
    python benchmarks/mutation.py --out results/mutation.json
    nice python benchmarks/mutation.py --set new      # issue 23's mutants only

Each mutant is (id, file, exact old text, new text, test subset, what it models). The old
text must occur exactly once in the file; a mutant whose text no longer matches (the code
moved or changed) is reported as STALE, not run, so the list can be rerun after a merge
and fixed by hand. For every mutant the repository (tracked and untracked, not ignored
files) is copied into a scratch directory named ``softlube`` (never the checkout's own
files), the text is replaced there and pytest runs with that copy first on sys.path:
first the mutant's relevant subset with ``-x``; if that passes, the whole fast suite
(``-x``, without tests/test_packaging.py, which checks the install location and so fails
in any scratch copy), so that "survived" means the fast suite missed it. Each run has a timeout
(``--timeout``, default 900 s); a timeout counts as caught only if no test passed it, and
is reported as TIMEOUT. One mutant at a time: this is slow on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# cheap, discriminating files first (-x stops at the first failure)
CORE = [
    "tests/test_discretisation.py",
    "tests/test_solver.py",
    "tests/test_truncation.py",
    "tests/test_independent_reference.py",
    "tests/test_properties.py",
]
FAR = [
    "tests/test_far_field.py",
    "tests/test_discretisation.py",
    "tests/test_truncation.py",
    "tests/test_solver.py",
]

# (id, file, old, new, subset, what it models)
MUTANTS = [
    # -- far-field series (coefficients, signs, orders) ---------------------------------
    (
        "far_b6",
        "numerics/models/far_field.py",
        "beta * beta / 12.0),",
        "beta * beta / 24.0),",
        FAR,
        "friction tail: beta^2/12 -> beta^2/24 (named survivor 1)",
    ),
    (
        "far_a5",
        "numerics/models/far_field.py",
        "5: -lam * (2 * c - H) / 5.0,",
        "5: -lam * (2 * c - H) / 6.0,",
        FAR,
        "pressure series a5 coefficient",
    ),
    (
        "far_a7_sign",
        "numerics/models/far_field.py",
        "7: -3 * lam * (8 * c * c - 8 * c * H + b2) / 56.0,",
        "7: -3 * lam * (8 * c * c + 8 * c * H + b2) / 56.0,",
        FAR,
        "pressure series a7 sign",
    ),
    (
        "far_a8_drop",
        "numerics/models/far_field.py",
        "8: -lam * lam / 12.0,",
        "8: 0.0 * lam,",
        FAR,
        "pressure series order: a8 dropped",
    ),
    (
        "far_shear_b2",
        "numerics/models/far_field.py",
        "2: -lam / 3.0,",
        "2: -lam / 6.0,",
        FAR,
        "shear tail leading coefficient",
    ),
    (
        "far_osc_sign",
        "numerics/models/far_field.py",
        "- 6 * u**7 * np.cos(arg) / (k * k))",
        "+ 6 * u**7 * np.cos(arg) / (k * k))",
        FAR,
        "oscillatory pressure tail: sign of u^7",
    ),
    (
        "far_pd_mean",
        "numerics/models/far_field.py",
        "- lam * beta * beta / 4.0",
        "- lam * beta * beta / 2.0",
        FAR,
        "pressure-drag tail: mean of the oscillatory product",
    ),
    (
        "far_b9_drop",
        "numerics/models/far_field.py",
        "9: lam * lam * (32 * c / 45.0 - 7 * H / 15.0),",
        "9: 0.0 * lam,",
        FAR,
        "friction tail order: b9 dropped",
    ),
    (
        "far_dadc",
        "numerics/models/far_field.py",
        "5: -2 * lam / 5.0,",
        "5: -2 * lam / 4.0,",
        FAR,
        "far-field Jacobian entry d a5/dc (Newton only)",
    ),
    (
        "far_load_osc",
        "numerics/models/far_field.py",
        "return lam * beta * x**-6 * np.cos(k * x + ph) / (k * k)",
        "return -lam * beta * x**-6 * np.cos(k * x + ph) / (k * k)",
        FAR,
        "oscillatory load tail sign",
    ),
    # -- the model's equations ----------------------------------------------------------
    (
        "model_wall",
        "numerics/models/full_sommerfeld.py",
        "return params.lam * (2.0 / (3.0 * h) - H / (2.0 * h * h))",
        "return params.lam * (2.0 / (3.0 * h) - H / (2.5 * h * h))",
        CORE,
        "wall-form drag integrand",
    ),
    (
        "model_Fh",
        "numerics/models/full_sommerfeld.py",
        "Fh = lam * (3.0 * H - 2.0 * h) * ih3 * ih",
        "Fh = lam * (3.0 * H - 2.1 * h) * ih3 * ih",
        CORE,
        "flux-law derivative dF/dh (Jacobian)",
    ),
    (
        "model_surface",
        "numerics/models/geometry.py",
        "return x * x + 0.5 * params.beta * np.cos(params.k * x + params.phase)",
        "return x * x + 0.5 * params.beta * np.cos(params.k * x - params.phase)",
        CORE,
        "pattern phase sign in the surface (slope left alone)",
    ),
    # -- discretisation -----------------------------------------------------------------
    (
        "hs_mid",
        "numerics/discretisation/interval.py",
        "return 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 8.0",
        "return 0.5 * (p[:-1] + p[1:]) + d * (FL - FR) / 6.0",
        CORE,
        "Hermite midpoint coefficient",
    ),
    (
        "hs_load",
        "numerics/discretisation/interval.py",
        "d * d * (FL - FR) / 12.0",
        "d * d * (FL - FR) / 10.0",
        CORE,
        "Hermite load-integral coefficient",
    ),
    (
        "hs_simpson",
        "numerics/discretisation/interval.py",
        "return d * (fL + 4.0 * fm + fR) / 6.0",
        "return d * (fL + 2.0 * fm + fR) / 4.0",
        CORE,
        "Simpson weights of the array rows and the force integrals, one function (order 4 -> 2)",
    ),
    (
        "forces_mu",
        "numerics/discretisation/forces.py",
        "mu=0.75 * float(drag),",
        "mu=0.8 * float(drag),",
        CORE,
        "mu = (3/4) drag factor",
    ),
    # the compiled loops the full-Sommerfeld Newton step runs (numerics/discretisation/kernels.py)
    (
        "kern_simpson",
        "numerics/discretisation/kernels.py",
        "r[2 * i + 1] = p1 - p0 - di * (FL + 4.0 * Fm + FR) / 6.0",
        "r[2 * i + 1] = p1 - p0 - di * (FL + 2.0 * Fm + FR) / 4.0",
        CORE,
        "compiled collocation weights (order 4 -> 2)",
    ),
    (
        "kern_load",
        "numerics/discretisation/kernels.py",
        "q[i] = di * 0.5 * (p0 + p1) + di * di * (FL - FR) / 12.0",
        "q[i] = di * 0.5 * (p0 + p1) + di * di * (FL - FR) / 10.0",
        CORE,
        "compiled load-integral coefficient",
    ),
    (
        "kern_jac_c",
        "numerics/discretisation/kernels.py",
        "pm_c = di * (-FhL + FhR) / 8.0",
        "pm_c = di * (FhL - FhR) / 8.0",
        CORE,
        "compiled Jacobian: midpoint dp/dc sign (Newton slows, answers unchanged)",
    ),
    (
        "kern_jac_du",
        "numerics/discretisation/kernels.py",
        "du[k + 1] = 1.0 - di * (4.0 * Fm_pj + FhR) / 6.0",
        "du[k + 1] = 1.0 - di * (2.0 * Fm_pj + FhR) / 6.0",
        CORE,
        "compiled Jacobian: superdiagonal weight",
    ),
    # -- estimates, tolerances, domain, meshes ------------------------------------------
    (
        "richardson_15",
        "numerics/solvers/full_hooks.py",
        "richardson_divisor: float = 15.0",
        "richardson_divisor: float = 150.0",
        CORE,
        "Richardson factor 15 -> 150",
    ),
    (
        "sum_drop_trunc",
        "numerics/solvers/strategy.py",
        "err = err_mesh + err_trunc",
        "err = err_mesh",
        CORE,
        "estimate without the truncation part",
    ),
    (
        "kappa_exp",
        "numerics/solvers/strategy.py",
        "return (2880.0 * tol / settings.kappa_nodes) ** 0.2",
        "return (2880.0 * tol / settings.kappa_nodes) ** 0.25",
        CORE,
        "first mesh accuracy from tol",
    ),
    (
        "rigid_start",
        "numerics/reduced/rigid.py",
        "return (lam * C**-1.5 / 6.0) *",
        "return (lam * C**-1.5 / 3.0) *",
        CORE,
        "rigid start pressure amplitude (reduced.rigid.rigid_pressure)",
    ),
    (
        "x_hat",
        "numerics/settings.py",
        "x_hat: float = 30.0",
        "x_hat: float = 10.0",
        CORE + FAR,
        "default truncation x_hat 30 -> 10 (named survivor 3)",
    ),
    (
        "safety",
        "numerics/settings.py",
        "estimate_safety: float = 0.5",
        "estimate_safety: float = 5.0",
        CORE,
        "estimate must be below 5 tol instead of tol/2",
    ),
    (
        "n_pattern",
        "numerics/settings.py",
        "n_pattern: int = 12",
        "n_pattern: int = 4",
        CORE,
        "pattern floor 12 -> 4 nodes per period",
    ),
    (
        "far_spacing",
        "numerics/settings.py",
        "far_spacing: float = 0.15",
        "far_spacing: float = 0.6",
        CORE,
        "far-field spacing cap",
    ),
    (
        "indicator_24",
        "numerics/discretisation/adaptation.py",
        "d4 = 24.0 * np.abs(dd)",
        "d4 = 2.4 * np.abs(dd)",
        CORE,
        "error indicator factor (fourth derivative)",
    ),
    (
        "indicator_order",
        "numerics/discretisation/adaptation.py",
        "for k in range(1, 5):",
        "for k in range(1, 4):",
        CORE,
        "indicator: third instead of fourth divided differences",
    ),
    (
        "even_intervals",
        "numerics/discretisation/adaptation.py",
        "n += n % 2",
        "n += 0",
        ["tests/test_richardson_mesh.py", *CORE],
        "mesh index: odd interval counts allowed (Richardson coarsening)",
    ),
    (
        "trunc_safety",
        "numerics/solvers/truncation.py",
        "safety = 1.0 / (1.0 - w**-ORDER)",
        "safety = 0.1",
        ["tests/test_truncation.py", *CORE],
        "truncation estimate factor",
    ),
    (
        "trunc_widens",
        "numerics/solvers/truncation.py",
        "WIDENS = (1.5, 2.0)",
        "WIDENS = (1.5,)",
        ["tests/test_truncation.py", *CORE],
        "truncation estimate: one comparison domain",
    ),
    # -- asymptotics --------------------------------------------------------------------
    (
        "ahat8_drop",
        "asymptotics/finite_ahat.py",
        "for o in (2, 4, 6, 8)",
        "for o in (2, 4, 6)",
        ["tests/test_asymptotics_finite_ahat.py"],
        "L2 ahat-series: ahat^8 dropped (named survivor 2)",
    ),
    (
        "ahat_switch",
        "asymptotics/finite_ahat.py",
        "if ahat_value < 0.04:",
        "if ahat_value < 0.4:",
        ["tests/test_asymptotics_finite_ahat.py"],
        "series branch used far outside its range",
    ),
    (
        "ahat_r3",
        "asymptotics/finite_ahat.py",
        "r3 = 6 * (3 * S0 * _a**-4 - 2 * _a**-3)",
        "r3 = 6 * (3 * S0 * _a**-4 - 3 * _a**-3)",
        ["tests/test_asymptotics_finite_ahat.py"],
        "cos-part of dP0'/deps",
    ),
    (
        "large_48",
        "asymptotics/large_lambda.py",
        "C0 = (lam**2 * L0 / 48) ** sp.Rational(2, 7)",
        "C0 = (lam**2 * L0 / 24) ** sp.Rational(2, 7)",
        ["tests/test_asymptotics_large_lambda.py"],
        "large-lam law prefactor 1/48",
    ),
    (
        "large_kC",
        "asymptotics/large_lambda.py",
        "kC_beta = sp.simplify(L2 / (14 * L0))",
        "kC_beta = sp.simplify(L2 / (7 * L0))",
        ["tests/test_asymptotics_large_lambda.py"],
        "large-lam beta^2 correction of c",
    ),
    (
        "dry_q",
        "asymptotics/dry_scaling.py",
        "q = sp.Rational(1, 4)",
        "q = sp.Rational(1, 3)",
        ["tests/test_asymptotics_dry_scaling.py"],
        "dry scaling exponent of c",
    ),
    (
        "dry_n",
        "asymptotics/dry_scaling.py",
        "beta_value**0.125 / alpha_value",
        "beta_value**0.25 / alpha_value",
        ["tests/test_asymptotics_dry_scaling.py"],
        "dry patch-count exponent",
    ),
    (
        "small_lam_emax",
        "asymptotics/small_lambda.py",
        "sp.diff(eta + 2 * x * eta**3, eta)",
        "sp.diff(eta + 3 * x * eta**3, eta)",
        ["tests/test_asymptotics_small_lambda.py"],
        "small-lam inlet maximum",
    ),
    (
        "two_scale_panels",
        "asymptotics/two_scale.py",
        "npan = max(n // 16, 8)",
        "npan = max(n // 64, 2)",
        ["tests/test_asymptotics_two_scale.py"],
        "two-scale quadrature resolution",
    ),
]


# -- issue 23: 48 new mutants (none of the list above), each against the default pytest ---------
PHYS = ["tests/test_physical_outputs.py", "tests/test_physical.py"]
KEYS = ["tests/test_sweep_keys.py", "tests/test_sweep.py"]
REDUCED = ["tests/test_reduced_models.py"]
JAC = ["tests/test_jacobians.py", "tests/test_discretisation.py"]
DRY = ["tests/test_dry_precision.py", "tests/test_extreme_inputs.py", "tests/test_dry_contact.py"]
PINS = "tests/test_verification_pins.py::test_check_passes_and_matches_its_pins"
NEW_MUTANTS = [
    # -- units and scales of the SI outputs (numerics/physical.py) ---------------------------
    ("si_depth", "numerics/physical.py", "ell * ell / (2.0 * self.radius),",
     "ell * ell / (1.0 * self.radius),", PHYS, "depth scale ell^2/(2R) -> ell^2/R"),
    ("si_pressure", "numerics/physical.py", "0.75 * self.load / ell, (",
     "1.5 * self.load / ell, (", PHYS, "pressure scale 3L/(4 ell) -> 3L/(2 ell)"),
    ("si_mu", "numerics/physical.py", "scales.half_length / (2.0 * scales.radius)",
     "scales.half_length / (1.0 * scales.radius)", PHYS, "friction coefficient (ell/2R) mu -> (ell/R) mu"),
    ("si_flux", "numerics/physical.py", 'flux_film_thickness=float(d["h_star"]) * scales.depth,',
     'flux_film_thickness=float(d["h_star"]) * 2.0 * scales.depth,', PHYS, "flux film thickness x2"),
    ("si_depth_c", "numerics/physical.py", 'penetration_depth=float(d["c"]) * scales.depth,',
     'penetration_depth=float(d["c"]) * 2.0 * scales.depth,', PHYS, "penetration depth x2"),
    ("si_center_key", "numerics/physical.py", 'central_film_thickness=float(d["h_center"])',
     'central_film_thickness=float(d["h_min"])', PHYS, "central film thickness from the wrong key"),
    ("si_lam", "numerics/physical.py", "32.0 * self.viscosity * self.speed",
     "16.0 * self.viscosity * self.speed", PHYS, "lam = 32 eta v R^2/(L ell^2): 32 -> 16"),
    ("si_beta", "numerics/physical.py", "2.0 * (self.radius / ell) * (2.0 * self.amplitude / ell)",
     "2.0 * (self.radius / ell) * (self.amplitude / ell)", PHYS, "beta from the amplitude b/2 taken as b"),
    ("film_at_linear", "numerics/solution.py", "m = min(6, x.size)", "m = min(2, x.size)", PHYS,
     "h(0) by linear interpolation again"),
    # -- sweep-store keys and records (numerics/sweeps) ----------------------------------------
    ("key_no_phase", "numerics/sweeps/store.py", 'for k in ("lam", "alpha", "beta", "phase")}',
     'for k in ("lam", "alpha", "beta")}', KEYS, "key drops the phase"),
    ("key_no_tol", "numerics/sweeps/store.py", '        "tol": tol,\n', "", KEYS, "key drops tol"),
    ("key_no_settings", "numerics/sweeps/store.py", '"solver_settings": settings_digest(settings),',
     '"solver_settings": "default",', KEYS, "key ignores the solver settings"),
    ("record_size", "numerics/sweeps/store.py", "st.st_size > MAX_RECORD_BYTES",
     "st.st_size > 100", KEYS, "every record read as too large (recomputed)"),
    ("retry_logic", "numerics/sweeps/sweep.py", 'rec["status"] == "ok" or not retry_failed',
     'rec["status"] == "ok" and not retry_failed', KEYS, "failed records retried without asking"),
    ("line_direction", "numerics/sweeps/sweep.py", 'reverse = along == "lam"',
     'reverse = along != "lam"', KEYS, "lines run slow to fast"),
    ("coarsen_last", "numerics/sweeps/point.py", "if k[-1] != sol.x.size - 1:",
     "if k[-1] != sol.x.size - 2:", KEYS, "coarsened start drops the last node (index)"),
    ("constants_key", "asymptotics/constants.py",
     "return f\"{_source_hash()}-{'none' if ahat is None else repr(ahat)}\"",
     'return f"{_source_hash()}"', ["tests/test_constants_cache.py"], "cache key drops ahat"),
    # -- reduced models' estimates and constants -----------------------------------------------
    ("hom_safety", "numerics/models/homogenised.py", "SAFETY = 2.0", "SAFETY = 1.0", REDUCED,
     "homogenised estimate without its factor 2"),
    ("hom_clearance", "numerics/models/homogenised.py", "km = params.k * (b - a)",
     "km = params.k * np.sqrt(b * b - a * a)", REDUCED, "homogenised estimate at sqrt(b^2-a^2) again"),
    ("hom_richardson", "numerics/reduced/homogenised.py", "_scalars(coarse, res.z)) / 15.0",
     "_scalars(coarse, res.z)) / 150.0", REDUCED, "homogenised Richardson factor 15 -> 150"),
    ("rigid_safety", "numerics/reduced/rigid.py", "SAFETY = 2.0", "SAFETY = 4.0", REDUCED,
     "rigid estimate doubled"),
    ("rigid_pattern", "numerics/reduced/rigid.py", "PATTERN_C_EPS2 = 8.0 / 7.0",
     "PATTERN_C_EPS2 = 4.0 / 7.0", REDUCED, "rigid pattern term halved"),
    ("rigid_C1", "numerics/reduced/rigid.py", "C1 = 2.0 * L2 / (7.0 * L0)",
     "C1 = 2.0 * L2 / (5.0 * L0)", REDUCED, "rigid C1 coefficient"),
    ("rigid_ahat_short", "numerics/reduced/rigid.py", "AHAT_SHORT = 0.25", "AHAT_SHORT = 2.5",
     REDUCED, "rigid short-wave pattern term used for long waves"),
    ("dry_mu", "numerics/reduced/dry.py", "MU_PREFACTOR = 0.75 * (", "MU_PREFACTOR = 0.7 * (",
     REDUCED, "dry mu prefactor 3/4 -> 0.7"),
    ("dry_exponent", "numerics/reduced/dry.py", "lam ** (1.0 / 3.0)))", "lam ** (1.0 / 2.0)))",
     REDUCED, "dry estimate lam^(1/3) -> lam^(1/2)"),
    ("auto_margin", "numerics/reduced/auto.py", "MARGIN = 0.5", "MARGIN = 1.0", REDUCED,
     "auto accepts estimate <= tol again"),
    # -- far field, homogenised averages, the Jacobians' small entries ------------------------
    ("far_a9", "numerics/models/far_field.py", "6 * b2 * c - 3 * H * b2) / 36.0",
     "6 * b2 * c - 3 * H * b2) / 30.0", JAC, "pressure series a9 coefficient"),
    ("far_dadh9", "numerics/models/far_field.py", "9: lam * (24 * c * c + 3 * b2) / 36.0}",
     "9: lam * (24 * c * c - 3 * b2) / 36.0}", JAC, "d a9/dh* sign of the b^2 term"),
    ("far_dadh7", "numerics/models/far_field.py", "7: 3 * lam * 8 * c / 56.0,",
     "7: 3 * lam * 8 * c / 28.0,", JAC, "d a7/dh* factor 2"),
    ("hom_A4", "numerics/models/homogenised.py", "A4 = (2 * b**3 + 3 * a * a * b)",
     "A4 = (2 * b**3 + 2 * a * a * b)", JAC, "period average <h^-4> (Jacobian only)"),
    ("hom_dFdH", "numerics/models/homogenised.py", "2 * A3), -lam * A3", "2 * A3), -lam * A2",
     JAC, "homogenised dF/dh* (Jacobian only)"),
    ("kern_load_H", "numerics/discretisation/kernels.py", "l[k + 1] = 0.0 + d2 * (FHL - FHR)",
     "l[k + 1] = 0.0 + d2 * (FHL + FHR)", JAC, "compiled load row dQ/dh* (a small entry)"),
    ("kern_load_c", "numerics/discretisation/kernels.py", "qc[i] = d2 * (-FhL + FhR)",
     "qc[i] = d2 * (FhL + FhR)", JAC, "compiled load row dQ/dc"),
    ("cav_mid_H", "numerics/discretisation/cavitation_rows.py",
     '2: d * (v["FLH"] - v["FRH"]) / 8.0,', '2: d * (v["FLH"] + v["FRH"]) / 8.0,',
     ["tests/test_cavitation_jacobian.py"], "cavitation midpoint dp/dh* (Jacobian)"),
    ("cav_mid_theta", "numerics/discretisation/cavitation_rows.py", '1: d * v["FLt"] / 8.0,',
     '1: d * v["FLt"] / 4.0,', ["tests/test_cavitation_jacobian.py"], "cavitation midpoint dp/dtheta"),
    # -- dry contact and the phase --------------------------------------------------------------
    ("dry_cubic", "numerics/reduced/dry_contact.py", "cubic = w * (3.0 * s * s + w * w) / 12.0",
     "cubic = w * (3.0 * s * s + w * w) / 12.5", DRY, "patch integral's cubic term"),
    ("dry_polish", "numerics/reduced/dry_contact.py", "    for _ in range(2):\n",
     "    for _ in range(0):\n", DRY, "dry contact without the Newton polish (precision)"),
    ("dry_memory", "numerics/reduced/dry_contact.py", "_MAX_EXTREMA = 2_000_000",
     "_MAX_EXTREMA = 20_000_000", DRY, "memory bound 10x looser"),
    ("phase_centre", "numerics/params.py", "        if r > mpmath.pi:\n",
     "        if r > 2 * mpmath.pi:\n", DRY, "phase reduced to [0, 2 pi) not [-pi, pi]"),
    ("alpha_min", "numerics/params.py", "ALPHA_MIN = math.pi / sys.float_info.max",
     "ALPHA_MIN = 0.0", DRY, "denormal alpha accepted"),
    ("rigid_overflow", "numerics/reduced/rigid.py", "    if lam < 1e150:\n", "    if True:\n",
     ["tests/test_extreme_inputs.py"], "rigid gap by lam^2 at every lam (overflows at 1e300)"),
    # -- verification tolerances and expected values ---------------------------------------------
    ("pin_parity_tol", "verification/checks/parity.py", "tol = TOL_A + TOL_B",
     "tol = 10 * (TOL_A + TOL_B)", [f"{PINS}[parity_exact]"], "parity_exact tolerance 10x"),
    ("pin_semi_tol", "verification/checks/friction.py", "tol = 3 * (0.012 + 0.003)",
     "tol = 30 * (0.012 + 0.003)", [f"{PINS}[large_lam_semi_analytic]"], "semi-analytic tolerance 10x"),
    ("pin_order", "verification/checks/mesh_order.py",
     '        expected="4",\n        expected_value=4.0,\n        measured=worst[0],',
     '        expected="4",\n        expected_value=3.8,\n        measured=worst[0],',
     [f"{PINS}[mesh_order_newton]"], "mesh order of newton expected 4 -> 3.8"),
    ("pin_erratum", "verification/checks/claims.py",
     "tol = 10 * Lam  # (P - P0)/Lambda", "tol = 100 * Lam  # (P - P0)/Lambda",
     [f"{PINS}[erratum_H0_factor]"], "erratum_H0_factor tolerance 10x"),
    ("pin_small_lam", "verification/checks/exponents.py", "        expected_value=0.5,\n",
     "        expected_value=0.45,\n", [f"{PINS}[small_lam_exponent]"], "small-lam exponent 1/2 -> 0.45"),
    ("pin_contraction", "verification/checks/alpha_dependence.py", "passed=worst <= 0.5,",
     "passed=worst <= 5.0,", [f"{PINS}[alpha_dependence_small_lam]", "tests/test_verification.py"],
     "contraction pass rule 10x"),
    ("table_bars", "verification/reference_table.py",
     "ok = all(dev[q] <= tol + bars[q] for q in dev)",
     "ok = all(dev[q] <= tol + 10 * bars[q] for q in dev)", ["tests/test_verify_solver.py", "tests/test_verification.py"],
     "reference table error bars 10x"),
    ("solver_prints", "verification/reference_table.py", "if stdout_fails and err is None:",
     "if False and err is None:", ["tests/test_verify_solver.py"], "--json printing never fails"),
    # -- command line, signals, overflow, non-finite results -------------------------------------
    ("refuse_tol", "cli/refusals.py", '_NO_TOL = ("rigid", "dry")', '_NO_TOL = ("rigid",)',
     ["tests/test_cli_refusals.py"], "dry --tol no longer refused"),
    ("probe_dir", "cli/paths.py", "    _probe(base, option, path)\n", "",
     ["tests/test_cli_refusals.py"], "unwritable output directory not probed"),
    ("log_spec", "cli/sweep.py", "vals = np.geomspace(start, stop, num)",
     "vals = np.linspace(start, stop, num)", ["tests/test_cli.py", "tests/test_cli_sweep_physical_figures.py"],
     "start:stop:numlog spaced linearly"),
    ("worker_sigint", "numerics/sweeps/pool.py", "signal.signal(signal.SIGINT, signal.SIG_IGN)",
     "signal.signal(signal.SIGINT, signal.SIG_DFL)", ["tests/test_sweep_signals.py"],
     "pool workers die on Ctrl-C (SIG_DFL: silently; the contract holds, equivalent)"),
    ("worker_sigint_kbd", "numerics/sweeps/pool.py", "signal.signal(signal.SIGINT, signal.SIG_IGN)",
     "signal.signal(signal.SIGINT, signal.default_int_handler)", ["tests/test_sweep_signals.py"],
     "pool workers raise KeyboardInterrupt on Ctrl-C (tracebacks)"),
    ("overflow_guard", "numerics/overflow.py", "except OverflowError as exc:",
     "except ZeroDivisionError as exc:", ["tests/test_extreme_inputs.py"], "overflow reaches the user"),
    ("finite_fields", "numerics/solution.py",
     'FINITE_FIELDS = ("c", "h_star", "mu", "drag", "load", "error_estimate")',
     'FINITE_FIELDS = ("c", "h_star", "load", "error_estimate")', ["tests/test_extreme_inputs.py"],
     "an infinite mu and drag returned"),
]  # fmt: skip
SETS = {"old": MUTANTS, "new": NEW_MUTANTS, "all": MUTANTS + NEW_MUTANTS}


SOURCE = ROOT  # the tree that is copied and mutated (--source)


def _files() -> list[str]:
    out = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard"],
        cwd=SOURCE,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return [f for f in out if (SOURCE / f).is_file()]


def _copy(dest: Path) -> None:
    for f in _files():
        target = dest / f
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(SOURCE / f, target)


def check(mutant) -> int:
    _, path, old, *_ = mutant
    return (SOURCE / path).read_text().count(old)


def _pytest(pkg: Path, args: list[str], timeout: float, env: dict) -> tuple[str, str, float]:
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *args]
    try:
        proc = subprocess.run(
            cmd, cwd=pkg, env=env, capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired:
        return "timeout", "", time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    m = re.search(r"^(FAILED|ERROR) (\S+)", out, re.M)
    if proc.returncode == 0:
        return "passed", "", time.perf_counter() - t0
    return "failed", (m.group(2) if m else f"exit {proc.returncode}"), time.perf_counter() - t0


def run(mutant, timeout: float, cache: Path) -> dict:
    mid, path, old, new, subset, what = mutant
    subset = list(dict.fromkeys(subset))  # each file once, in order
    with tempfile.TemporaryDirectory(prefix="softlube-mutant-") as tmp:
        pkg = Path(tmp) / "softlube"  # a folder named like the package: it is the package
        _copy(pkg)
        src = pkg / path
        src.write_text(src.read_text().replace(old, new, 1))
        env = dict(
            os.environ, PYTHONPATH=tmp, SOFTLUBE_CACHE_DIR=str(cache), PYTHONDONTWRITEBYTECODE="1"
        )
        status, test, wall = _pytest(pkg, subset, timeout, env)
        stage = "subset"
        if status == "passed":
            # test_packaging checks that the installed softlube is the checkout under test,
            # which a scratch copy never is: it would "catch" every mutant
            status, test, w2 = _pytest(pkg, ["--ignore=tests/test_packaging.py"], timeout, env)
            wall += w2
            stage = "fast suite"
    caught = status == "failed"
    return {
        "id": mid,
        "file": path,
        "what": what,
        "result": "caught" if caught else ("TIMEOUT" if status == "timeout" else "SURVIVED"),
        "by": test,
        "stage": stage,
        "wall_s": round(wall, 1),
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="only report whether each text matches")
    ap.add_argument("--only", nargs="*", default=None, help="mutant ids to run")
    ap.add_argument(
        "--set",
        choices=tuple(SETS),
        default="all",
        help="old: the first list; new: issue 23's; all (default)",
    )
    ap.add_argument("--timeout", type=float, default=900.0, help="seconds per pytest run")
    ap.add_argument("--out", type=Path, default=None, help="write the results as JSON here")
    ap.add_argument(
        "--source",
        type=Path,
        default=ROOT,
        help="git checkout to copy and mutate (default: this one), e.g. a snapshot "
        "so that edits made during the run do not leak into it",
    )
    a = ap.parse_args(argv)
    global SOURCE
    SOURCE = a.source.resolve()
    mutants = [m for m in SETS[a.set] if a.only is None or m[0] in a.only]
    stale = [m for m in mutants if check(m) != 1]
    for m in stale:
        print(f"STALE  {m[0]:18s} {m[1]}: old text found {check(m)} times (need exactly 1)")
    if a.check:
        print(f"{len(mutants) - len(stale)} of {len(mutants)} mutants match")
        return 1 if stale else 0
    cache = Path(tempfile.mkdtemp(prefix="softlube-mutation-cache-"))
    results = []
    for m in mutants:
        if m in stale:
            continue
        r = run(m, a.timeout, cache)
        results.append(r)
        print(
            f"{r['result']:8s} {r['id']:18s} {r['wall_s']:7.1f}s  {r['by'] or '-'}  ({r['what']})",
            flush=True,
        )
        if a.out:
            a.out.parent.mkdir(parents=True, exist_ok=True)
            a.out.write_text(
                json.dumps({"results": results, "stale": [m[0] for m in stale]}, indent=1)
            )
    caught = sum(r["result"] == "caught" for r in results)
    print(
        f"\nmutation score: {caught}/{len(results)} caught"
        + (f", {len(stale)} stale (not run)" if stale else "")
    )
    for r in results:
        if r["result"] != "caught":
            print(f"  {r['result']}: {r['id']} ({r['what']})")
    shutil.rmtree(cache, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
