"""Evidence that a full-Sommerfeld steady state is not isolated (a continuum of states).

At a converged point z of the discrete fixed-parameter problem r(z) = 0 (the bordered
Hermite-Simpson system of :mod:`softlube.numerics.discretisation.hermite_simpson`) this measures

* the two smallest singular values of J = dr/dz (the largest of J^-1 by ARPACK on the sparse
  LU of J and J^T) and the largest one;
* the null direction v (right singular vector of the smallest): the state is moved along it
  by the largest step t (doubling from 1e-8) for which the residual stays below
  ``max(10 |r(z)|, residual_tol)``, and the changes of c and mu there are reported;
* where v changes the film h = p + g - c the most (the trapped gap) and h there.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps
from scipy.sparse.linalg import LinearOperator, splu, svds

from ..discretisation.forces import forces
from ..discretisation.hermite_simpson import System, unpack

__all__ = ["non_unique_evidence"]


def _sparse(J) -> sps.csc_matrix:
    n = J.b.size
    core = sps.diags([J.dl, J.dd, J.du], [-1, 0, 1], shape=(n, n), format="lil")
    A = sps.bmat([[core, J.b[:, None]], [J.l[None, :], np.array([[J.d]])]], format="csc")
    return A


def non_unique_evidence(system: System, z: np.ndarray, residual_tol: float = 1e-10) -> dict:
    """Singular values, the null direction's effect on c and mu, and the trapped gap."""
    r, J = system.residual(z)
    A = _sparse(J)
    try:
        lu = splu(A)
        lut = splu(A.T.tocsc())
        inv = LinearOperator(A.shape, matvec=lu.solve, rmatvec=lut.solve, dtype=float)
        u, s, _ = svds(inv, k=2, tol=1e-10, random_state=0)
    except (RuntimeError, ValueError, np.linalg.LinAlgError) as exc:  # exactly singular
        return {"sigma_min": [0.0], "note": f"LU failed: {exc}"}
    order = np.argsort(s)[::-1]
    sigma_min = [float(1.0 / s[i]) for i in order]
    v = u[:, order[0]]
    sigma_max = float(svds(A, k=1, return_singular_vectors=False, random_state=0)[0])
    r0 = float(np.abs(r).max())
    bound = max(10.0 * r0, residual_tol)
    mu0 = forces(system.mesh, z, system.params, system.model).mu
    best = None
    t = 1e-8 * max(1.0, float(np.abs(unpack(z)[0]).max())) / max(float(np.abs(v).max()), 1e-300)
    for _ in range(60):
        zt = z + t * v
        if not system.admissible(zt):
            break
        rt = float(np.abs(system.residual(zt, jacobian=False)[0]).max())
        if not rt <= bound:
            break
        best = (t, rt, zt)
        t *= 2.0
    p, _, _ = unpack(z)
    dh = v[0:-1:2] - v[-1]
    i = int(np.argmax(np.abs(dh)))
    h = system.model.film(p, system.mesh.g, z[-1])
    ev = {
        "sigma_min": sigma_min,
        "sigma_max": sigma_max,
        "residual": r0,
        "gap_x": float(system.mesh.x[i]),
        "gap_h": float(h[i]),
        "nodes": int(p.size),
    }
    if best is not None:
        t, rt, zt = best
        ev.update(
            step=float(t),
            residual_moved=rt,
            dc=float(zt[-1] - z[-1]),
            dmu=float(forces(system.mesh, zt, system.params, system.model).mu - mu0),
        )
    return ev
