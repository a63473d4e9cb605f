"""The discretisation: meshes, the discrete rows and Jacobians, linear solves, forces.

mesh
    the nodes, widths, midpoints and the surface g there.
interval
    the Hermite-Simpson interval formula, once: midpoint, Simpson row, Hermite load.
hermite_simpson
    the 4th-order Hermite-Simpson rows of a model, the bordered Jacobian, :class:`System`.
kernels, compile_notice
    the compiled (numba) loops of one Newton step of the full model; the one-line notice
    on stderr before numba compiles them.
bordered
    the O(n) bordered tridiagonal solve.
adaptation
    solution-adapted meshes by equidistribution; moving a solution between meshes.
cavitation_rows
    the Hermite-Simpson rows of the cavitation model (Fischer-Burmeister complementarity).
forces
    drag, its shear and pressure parts, lift, and their cumulative integrals.
"""
