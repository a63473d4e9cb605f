# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Small deformation of a smooth cylinder: the $\Lambda$ series
#
# **Convention (stated once).** $\lambda>0$: the coating (bottom wall) slides towards $+x$ under a
# fixed cylinder. The fixed-load problem is
# $p' = \lambda (h-h^*)/h^3$, $h = p + x^2 + (\beta/2)\cos(\pi x/\alpha) - c$, $\int p\,dx = 4/3$.
#
# **Fixed-gap variables.** With $C = |c|$ ($c<0$ at large $\lambda$):
# $h = C H$, $x = C^{1/2} X$, $p = \dfrac{\lambda}{6 C^{3/2}} P$, so that
# $$ P' = 6\,\frac{H - H^*}{H^3}, \qquad H = 1 + X^2 + \epsilon\cos(\pi X/\hat\alpha) + \Lambda P,$$
# $$ \Lambda = \frac{\lambda}{6 C^{5/2}}, \quad \epsilon = \frac{\beta}{2C},
# \quad \hat\alpha = \frac{\alpha}{C^{1/2}} .$$
# (Dimensionally $\Lambda = \eta v K (2R)^{1/2}|c|^{-5/2}$, the paper's definition.)
#
# Forces: drag coefficient $\mathfrak D = \int [1/H + H P'/2]\,dX = \int [4/H - 3H^*/H^2]\,dX$,
# lift coefficient $\mathfrak L = \Lambda^{-1}\int P\,dX$.
# Expanding $P = \sum \Lambda^n P_n$, $H^* = \sum\Lambda^n H^*_n$, every $P_n$ is rational in $X$
# (the arctan part of each antiderivative is $\propto \int P_n'\,dX = 0$).

# %%
import sympy as sp

from softlube.asymptotics import small_deformation as sd
from softlube.asymptotics._rational import X

for n in range(3):
    print(f"P_{n} =", sp.factor(sd.pressure(n)), f"   H*_{n} =", sd.flux_height(n))

# %% [markdown]
# $P_0 = -2X/(1+X^2)^2$ is positive on the inlet side $X<0$ for this sliding direction
# (docs/design.md section 1: $+2X/(1+X^2)^2$ is the opposite direction). The $O(\Lambda)$ problem is
# $\partial_X(H_0^3 P_1' + 3H_0^2 P_0 P_0' - 6 P_0) = 0$ (the paper's eq. (lubrication_eta_1)
# writes $3H_0P_0P_0'$, which is not the linearisation of $H^3P'$; the correct factor is
# $3H_0^2 P_0 P_0'$).

# %%
H0 = 1 + X**2
P0, P1 = sd.pressure(0), sd.pressure(1)
print(
    "O(Lambda) residual with 3 H0^2 P0 P0':",
    sp.simplify(sp.diff(H0**3 * sp.diff(P1, X) + 3 * H0**2 * P0 * sp.diff(P0, X) - 6 * P0, X)),
)

D = sd.drag_coefficients()
L = sd.lift_coefficients()
print("drag: D0 =", D[0], " D_Lambda1 =", D[1], " Dlam2 =", D[2], "=", float(D[2]))
print("lift: L0 =", L[0], " L_Lambda1 =", L[1], " Llam2 =", L[2], "=", float(L[2]))

# %% [markdown]
# So $\mathfrak D = 2\pi - \tfrac{441\pi}{640}\Lambda^2 + O(\Lambda^4)$ and
# $\mathfrak L = \tfrac{3\pi}{8} - \tfrac{2283\pi}{2048}\Lambda^2 + O(\Lambda^4)$; both are even in
# $\Lambda$ because $P_n$ has parity $(-1)^{n+1}$. The tests check these against a numerical
# solution of the nonlinear fixed-gap problem.
