"""The paper's friction claims under both models: mu against lam and beta at alpha = 0.1.

    python benchmarks/cavitation_friction.py [--lam 0.05 0.5 5 100 1000] [--beta 0 1 4]
                                             [--tol 1e-6] [--out results/cavitation_friction.tsv]
                                             [--cavitation-table TSV]

For every (lam, beta) solves model="full" (full Sommerfeld, the paper's model) and
model="cavitation" (Elrod-Adams, p_cav = 0) at alpha = 0.1, phase = 0, and writes one
tab-separated row per point: lam, beta, c, h*, mu of each model (or the error type where a
solve fails), and the relative difference of mu, |mu_cav - mu_full|/mu_full. Rows are
appended as they finish (a long run can be read while it goes). From the table: where the
two models differ by more than 1%, whether mu(lam) is non-monotonic in each, and at each
lam the beta where mu(beta) turns (the critical beta) in each.

``--cavitation-table`` takes the cavitating answers (c, h*, mu, wall s) from a table that
``benchmarks/cavitation_solve_table.py`` wrote at the same tol (its rows at alpha = 0.1;
a point it lacks or failed is solved here, or reported as missing with ``--table-only``)
instead of solving them again.
"""

from __future__ import annotations

import argparse
import os

from softlube import numerics as n
from softlube.numerics.errors import ConvergenceError


def _solve(params, model, tol):
    try:
        s = n.solve(params, tol=tol, model=model)
    except ConvergenceError as exc:
        return None, type(exc).__name__
    return s, ""


class _Row:
    """A cavitating answer read back from cavitation_solve_table.py's TSV."""

    def __init__(self, rec):
        self.c, self.h_star, self.mu = (float(rec[k]) for k in ("c", "h_star", "mu"))
        self.wall_s = float(rec["wall_s"])


def _read_table(path):
    import csv

    out = {}
    with open(path) as f:
        for rec in csv.DictReader(f, delimiter="\t"):
            if float(rec["alpha"]) == 0.1 and not rec["error"] and rec["c"] != "nan":
                out[(float(rec["lam"]), float(rec["beta"]))] = _Row(rec)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lam", type=float, nargs="+", default=[0.05, 0.5, 5.0, 100.0, 1000.0])
    ap.add_argument("--beta", type=float, nargs="+", default=[0.0, 1.0, 4.0])
    ap.add_argument("--tol", type=float, default=1e-6)
    ap.add_argument("--out", default="results/cavitation_friction.tsv")
    ap.add_argument("--cavitation-table", nargs="+", help="cavitating answers from these TSVs")
    ap.add_argument("--table-only", action="store_true", help="never solve the cavitation model")
    a = ap.parse_args(argv)
    known = {}
    for path in a.cavitation_table or ():
        known.update(_read_table(path))
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    cols = "lam beta c_full h_full mu_full c_cav h_cav mu_cav dmu_rel wall_cav_s error"
    with open(a.out, "w") as f:
        f.write("\t".join(cols.split()) + "\n")
    for beta in a.beta:
        for lam in a.lam:
            params = n.Params(lam, 0.1, beta)
            full, e1 = _solve(params, "full", a.tol)
            cav, e2 = known.get((lam, beta)), ""
            if cav is None:
                cav, e2 = (
                    (None, "not in the table")
                    if a.table_only
                    else _solve(params, "cavitation", a.tol)
                )
            vals = [lam, beta]
            for s in (full, cav):
                vals += [s.c, s.h_star, s.mu] if s else ["nan"] * 3
            dmu = abs(cav.mu - full.mu) / full.mu if full and cav else "nan"
            vals += [dmu, cav.wall_s if cav else "nan", (e1 + " " + e2).strip()]
            line = "\t".join(f"{v:.10g}" if isinstance(v, float) else str(v) for v in vals)
            print(line, flush=True)
            with open(a.out, "a") as f:
                f.write(line + "\n")


if __name__ == "__main__":
    main()
