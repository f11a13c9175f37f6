"""Reference implementation, kept only as the tests' independent oracle.

The sparse functionals with analytic Jacobians (:mod:`~paramopt.reference.functionals`),
the sparse linear start (:mod:`~paramopt.reference.linear_start`), the sparse
Gauss–Newton (:mod:`~paramopt.reference.gauss_newton`) and a whole solve built
from them (:func:`~paramopt.reference.sparse_solve.solve_reference`).  Nothing in the
production path imports this package; the solver is :mod:`paramopt.solver`.
"""
