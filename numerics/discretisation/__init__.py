"""The discretisation: meshes, the discrete rows and Jacobians, linear solves, forces.

mesh
    the nodes, widths, midpoints and the surface g there.
interval
    the Hermite-Simpson interval formula, once: midpoint, Simpson row, Hermite load.
hermite_simpson
    the 4th-order Hermite-Simpson rows of a model, the bordered Jacobian, :class:`System`.
kernels
    the compiled (numba) loops of one Newton step of the full model.
compile_notice
    one line on stderr before numba compiles those loops (the first solve after an install).
bordered
    the O(n) bordered tridiagonal solve.
adaptation
    solution-adapted meshes by equidistribution; moving a solution between meshes.
cavitation_rows
    the Hermite-Simpson rows of the cavitation model (Fischer-Burmeister complementarity).
cavitation_fronts, cavitation_forces, cavitation_meshes
    its reformation fronts, zones and mass defects; its forces (split at the fronts); its
    adapted meshes and the transfer of a state between meshes.
forces
    drag, its shear and pressure parts, lift, and their cumulative integrals.
parameter_partials, force_partials
    the rows' exact partials in (lam, alpha, beta, phase); the drag and lift quadratures
    linearised in the state and the parameters (the sensitivities).
"""
