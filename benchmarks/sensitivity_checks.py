"""The exact sensitivities against their independent checks, with numbers, in one run.

    nice -n 10 python benchmarks/sensitivity_checks.py [--out FILE.json]

1. Finite differences of tight adaptive solves (tol 1e-11; central differences at h and h/2,
   Richardson-combined; h = 1e-3 max(1, |theta|), 1e-4 alpha for alpha) against
   ``Solution.sensitivities()`` of a tol-1e-9 solve, at four scenes across the box: the
   relative difference and the two error estimates (the sensitivity's and the differences').
2. The asymptotic laws' derivatives (exponents and corrections from softlube.asymptotics):
   large lam, d ln mu/d ln lam and d ln|c|/d ln lam against 5/7 and 4/7 with the Lambda^2
   correction, the remainder's decay rate per decade (12/7 expected); small lam, d ln mu/d ln
   lam, d ln h*/d ln lam and d ln(1 - c)/d ln lam against 1/2.
3. Parity: d mu/d beta at beta = 0 against the odd part (mu(b) - mu(-b))/(2b) of tight solves
   (Richardson in b), and at large lam against the closed form (1/(2C)) (D1/D0 - L1/(7 L0)).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math

import numpy as np

from softlube import numerics as n
from softlube.asymptotics import finite_ahat, large_lambda_laws
from softlube.numerics.solvers.sensitivities import THETAS

SCENES = (
    n.Params(0.5, 0.3, 1.0, 0.4),
    n.Params(5.0, 0.1, 2.0, 1.1),
    n.Params(0.05, 0.1, 1.0, 0.0),
    n.Params(100.0, 0.6, 4.0, 0.7),
)


def _fd(params, theta, tol=1e-11):
    h = {"alpha": 1e-4 * params.alpha, "lam": 1e-3 * params.lam}.get(
        theta, 1e-3 * max(1.0, abs(getattr(params, theta)))
    )

    def q(p):
        s = n.solve(p, tol=tol)
        return np.array([s.c, s.h_star, s.mu])

    def central(s):
        v = getattr(params, theta)
        return (
            q(dataclasses.replace(params, **{theta: v + s}))
            - q(dataclasses.replace(params, **{theta: v - s}))
        ) / (2 * s)

    d1, d2 = central(h), central(h / 2)
    return (4 * d2 - d1) / 3, np.abs(d2 - d1) + 2 * tol * np.abs(q(params)) / h


def finite_differences():
    rows = []
    for p in SCENES:
        S = n.solve(p, tol=1e-9).sensitivities()
        for theta in THETAS:
            fd, fd_err = _fd(p, theta)
            for i, qn in enumerate(("c", "h_star", "mu")):
                v = S.value(qn, theta)
                rows.append(
                    {
                        "params": p.to_dict(),
                        "q": qn,
                        "theta": theta,
                        "exact": v,
                        "fd": float(fd[i]),
                        "rel_diff": abs(v - fd[i]) / abs(v),
                        "estimate_rel": S.error(qn, theta) / abs(v),
                        "fd_error_rel": float(fd_err[i]) / abs(v),
                    }
                )
    return rows


def large_lam():
    L = {k: float(v) for k, v in large_lambda_laws().items()}
    e_mu, e_c = L["mu_large_lam_exponent"], L["c_large_lam_exponent"]
    km, kc, lp = (
        L[k]
        for k in (
            "mu_large_lam_Lambda2_relative",
            "c_large_lam_Lambda2_relative",
            "Lambda0_prefactor",
        )
    )
    e_lam0 = 1 - 2.5 * e_c  # Lambda0 = lam/(6 C0^(5/2)) ~ lam^(1 - 5/2 * 4/7)
    rows = []
    for lam in (1e2, 1e3, 1e4, 1e5):
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10)
        S = s.sensitivities()
        L0sq = (lp * lam**e_lam0) ** 2
        rows.append(
            {
                "lam": lam,
                "dlnmu_dlnlam": lam * S.value("mu", "lam") / s.mu,
                "law_mu": e_mu + 2 * e_lam0 * km * L0sq / (1 + km * L0sq),
                "dlnc_dlnlam": lam * S.value("c", "lam") / s.c,
                "law_c": e_c + 2 * e_lam0 * kc * L0sq / (1 + kc * L0sq),
                "estimate_rel": lam * S.error("mu", "lam") / s.mu,
            }
        )
    for a, b in itertools.pairwise(rows):
        for k in ("mu", "c"):
            ra = abs(a[f"dln{k}_dlnlam"] - a[f"law_{k}"])
            rb = abs(b[f"dln{k}_dlnlam"] - b[f"law_{k}"])
            b[f"remainder_rate_{k}"] = math.log10(ra / rb)
    return {"exponents": {"mu": e_mu, "c": e_c, "Lambda0": e_lam0}, "rows": rows}


def small_lam():
    rows = []
    for lam in (1e-3, 1e-4, 1e-5):
        s = n.solve(n.Params(lam, 0.1, 0.0), tol=1e-8)
        S = s.sensitivities()
        rows.append(
            {
                "lam": lam,
                "dlnmu_dlnlam": lam * S.value("mu", "lam") / s.mu,
                "dlnhstar_dlnlam": lam * S.value("h_star", "lam") / s.h_star,
                "dln1mc_dlnlam": -lam * S.value("c", "lam") / (1 - s.c),
            }
        )
    return rows


def parity():
    lam, alpha = 2.0, 0.3
    S = n.solve(n.Params(lam, alpha, 0.0), tol=1e-10).sensitivities()

    def odd(b):
        a = n.solve(n.Params(lam, alpha, b), tol=1e-11).mu
        m = n.solve(n.Params(lam, alpha, -b), tol=1e-11).mu
        return (a - m) / (2 * b)

    o1, o2 = odd(0.02), odd(0.01)
    out = {
        "moderate": {
            "lam": lam,
            "alpha": alpha,
            "dmu_dbeta": S.value("mu", "beta"),
            "estimate": S.error("mu", "beta"),
            "odd_part_limit": (4 * o2 - o1) / 3,
        }
    }
    D0, L0 = 2 * math.pi, 3 * math.pi / 8
    rows = []
    for lam in (1e5, 1e6):
        for ahat in (0.2, 0.3):
            C = -n.solve(n.Params(lam, 0.1, 0.0), tol=1e-10).c
            a = ahat * math.sqrt(C)
            s = n.solve(n.Params(lam, a, 0.0), tol=1e-10)
            C = -s.c
            ah = a / math.sqrt(C)
            pred = (finite_ahat.drag_eps1(ah) / D0 - finite_ahat.lift_eps1(ah) / (7 * L0)) / (2 * C)
            Sb = s.sensitivities()
            rows.append(
                {
                    "lam": lam,
                    "ahat": ah,
                    "dmu_dbeta_over_mu": Sb.value("mu", "beta") / s.mu,
                    "closed_form": pred,
                    "ratio": Sb.value("mu", "beta") / s.mu / pred,
                    "Lambda": lam / (6 * C**2.5),
                }
            )
    out["large_lam_closed_form"] = rows
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None)
    a = ap.parse_args(argv)
    fd = finite_differences()
    trusted = [r for r in fd if r["estimate_rel"] + r["fd_error_rel"] <= 1e-7]
    print(
        f"1. finite differences: {len(fd)} derivatives at {len(SCENES)} scenes; max relative "
        f"difference {max(r['rel_diff'] for r in fd):.2e}; where estimate + difference error "
        f"<= 1e-7 ({len(trusted)}): max {max(r['rel_diff'] for r in trusted):.2e}; "
        f"|diff| > 3 (estimate + difference error) in "
        f"{sum(r['rel_diff'] > 3 * (r['estimate_rel'] + r['fd_error_rel']) for r in fd)}"
    )
    for r in fd:
        print(
            f"   {r['params']} d{r['q']}/d{r['theta']} = {r['exact']:+.10e} fd {r['fd']:+.10e} "
            f"rel {r['rel_diff']:.1e} (estimate {r['estimate_rel']:.1e}, fd {r['fd_error_rel']:.1e})"
        )
    big = large_lam()
    print(f"2. large lam (exponents from asymptotics: {big['exponents']}):")
    for r in big["rows"]:
        print(
            f"   lam {r['lam']:g}: dln mu/dln lam {r['dlnmu_dlnlam']:.8f} (law {r['law_mu']:.8f}), "
            f"dln|c|/dln lam {r['dlnc_dlnlam']:.8f} (law {r['law_c']:.8f}); remainder decay per "
            f"decade mu {r.get('remainder_rate_mu', float('nan')):.3f}, c "
            f"{r.get('remainder_rate_c', float('nan')):.3f} (12/7 = {12 / 7:.3f})"
        )
    small = small_lam()
    print("   small lam (law 1/2):")
    for r in small:
        print(
            f"   lam {r['lam']:g}: dln mu/dln lam {r['dlnmu_dlnlam']:.5f}, dln h*/dln lam "
            f"{r['dlnhstar_dlnlam']:.5f}, dln(1-c)/dln lam {r['dln1mc_dlnlam']:.5f}"
        )
    par = parity()
    m = par["moderate"]
    print(
        f"3. parity at lam {m['lam']}, alpha {m['alpha']}: dmu/dbeta(0) = {m['dmu_dbeta']:.10e} "
        f"+- {m['estimate']:.1e}; odd part (Richardson in b) {m['odd_part_limit']:.10e}"
    )
    for r in par["large_lam_closed_form"]:
        print(
            f"   lam {r['lam']:g}, ahat {r['ahat']:.4f}: (dmu/dbeta)/mu = {r['dmu_dbeta_over_mu']:.6e}, "
            f"closed form {r['closed_form']:.6e}, ratio {r['ratio']:.6f} (Lambda {r['Lambda']:.2e})"
        )
    if a.out:
        with open(a.out, "w") as f:
            json.dump(
                {"finite_differences": fd, "large_lam": big, "small_lam": small, "parity": par},
                f,
                indent=1,
            )


if __name__ == "__main__":
    main()
