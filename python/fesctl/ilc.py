"""Iterative learning control with variable pass length (Seel/Schauer/Raisch 2013).

``analyze`` is the convergence analysis of ``fesctl ilc analyze`` (Theorem 1 (5), Bild 6) as a
dict with the command line's keys; ``Learner`` is the run-time learner of law (1); the lifted
matrix P (3) and the learning matrices of §4 are here for one's own designs.
"""

from ._fesctl.ilc import (  # noqa: F401
    Learner,
    analyze,
    convergence_gamma,
    diagonal_learning_matrix,
    inversion_learning_matrix,
    lifted_matrix,
    relative_degree,
)

__all__ = [
    "Learner",
    "analyze",
    "convergence_gamma",
    "diagonal_learning_matrix",
    "inversion_learning_matrix",
    "lifted_matrix",
    "relative_degree",
]
