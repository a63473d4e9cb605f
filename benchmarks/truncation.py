"""Far-field truncation study: how much c, h*, mu move when the domain half-width
X = x_hat sqrt(max(1, |c| + |beta|/2)) changes, against x_hat = 60, at tol 1e-10.

    python benchmarks/truncation.py

Prints, for each reference problem of the test panel, the largest relative change over
(c, h*, mu) for x_hat = 15, 20, 30 (the solver's default) and the node counts.
"""

from softlube.numerics.reference_problems import PANEL
from softlube.numerics.settings import SolverSettings
from softlube.numerics.solvers.full_hooks import solve_newton


def main():
    for name, params in PANEL.items():
        ref = solve_newton(params, tol=1e-10, settings=SolverSettings(x_hat=60.0))
        out = []
        for x_hat in (15.0, 20.0, 30.0):
            s = solve_newton(params, tol=1e-10, settings=SolverSettings(x_hat=x_hat))
            e = max(
                abs(s.c - ref.c) / max(abs(ref.c), ref.h_star),
                abs(s.h_star - ref.h_star) / ref.h_star,
                abs(s.mu - ref.mu) / ref.mu,
            )
            out.append(f"x_hat {x_hat:g}: {e:.1e} ({s.nodes} nodes)")
        print(f"{name:12s} " + "  ".join(out) + f"  [x_hat 60 estimate {ref.error_estimate:.1e}]")


if __name__ == "__main__":
    main()
