"""The lowest modes of a large damped, gyroscopic, circulatory model: sparse shift-invert Arnoldi.

The quadratic eigenproblem ``(K* + s B + s^2 M) v = 0`` (``K* = K + i D``
complex stiffness, ``B`` viscous plus gyroscopic damping, either of them
non-symmetric) is linearised as ``A y = s E y`` with ``y = (v, s v)``,
``A = [[0, I], [-K*, -B]]``, ``E = diag(I, M)``. Arnoldi iteration (ARPACK
through :func:`scipy.sparse.linalg.eigs`) on the shift-invert operator
``(A - sigma E)^-1 E`` converges first to the eigenvalues nearest the shift
``sigma``. Applying the operator needs only one sparse solve with the
dynamic stiffness at the shift,

    (A - sigma E) y = E x  <=>  y_1 = -Z(sigma)^-1 (M x_2 + (B + sigma M) x_1),  y_2 = x_1 + sigma y_1,

``Z(sigma) = K* + sigma B + sigma^2 M``, factored once (sparse LU): the cost
is linear in the size of a banded model, and nothing of size ``n^2`` is
formed. With ``sigma = 0`` the modes come lowest ``|s|`` first, which for
lightly damped modes is lowest frequency first.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from spindlekit import threads
from spindlekit.fe.banded import bandwidth_ordering, to_lapack_band
from spindlekit.errors import SingularModelError


def factor(matrix: sps.csr_matrix, ordering: tuple[np.ndarray, int, int] | None = None
           ) -> Callable[[np.ndarray], np.ndarray]:
    """A solver ``b -> matrix^-1 b`` from one factorisation: LAPACK's banded LU (``zgbtrf``) in the
    narrowest-band ordering (``ordering``: that of :func:`bandwidth_ordering`, computed if not given), or
    SuperLU when the band is wide (a spindle is a chain: the band is a few DOFs)."""
    n = matrix.shape[0]
    order, kl, ku = bandwidth_ordering(matrix) if ordering is None else ordering
    if kl + ku + 1 > max(16, n // 8):
        try:
            lu = spla.splu(sps.csc_matrix(matrix))
        except RuntimeError as error:  # SuperLU: "Factor is exactly singular"
            raise SingularModelError("the dynamic stiffness at the shift is singular") from error
        return lu.solve
    band = to_lapack_band(matrix[order][:, order], kl, ku)
    lu, pivots, info = sla.lapack.zgbtrf(band, kl, ku)
    if info != 0:
        raise SingularModelError("the dynamic stiffness at the shift is singular")

    def solve(b: np.ndarray) -> np.ndarray:
        x, _ = sla.lapack.zgbtrs(lu, kl, ku, b[order], pivots)
        out = np.empty_like(x)
        out[order] = x
        return out

    return solve


def nearest_eigenpairs(stiffness, damping, mass, count: int, shift: complex = 0.0, tolerance: float = 1e-12,
                       start: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The ``count`` eigenvalues ``s`` nearest ``shift`` of ``(K* + s B + s^2 M) v = 0`` and their state vectors.

    Parameters
    ----------
    stiffness, damping, mass
        ``K*``, ``B``, ``M``: sparse (or dense) ``(n, n)``, complex allowed.
    count
        Eigenvalues wanted (fewer than ``2 n - 1``).
    shift
        The shift ``sigma`` (1/s); the dynamic stiffness there must be regular.
    tolerance
        Relative accuracy of the Ritz values asked of ARPACK.
    start
        Eigenvalues and displacement vectors of a nearby problem (the same
        model at the previous speed of a Campbell diagram): the iteration
        starts from their sum, which cuts the restarts. The result does not
        depend on it beyond the tolerance.

    Returns
    -------
    values, vectors
        ``(count,)`` eigenvalues and ``(n, count)`` displacement parts of the
        unit state vectors ``(v, s v)``, as the dense state-space eigen-solution
        normalises them.
    """
    k = sps.csc_matrix(stiffness, dtype=complex)
    b = sps.csc_matrix(damping, dtype=complex)
    m = sps.csc_matrix(mass, dtype=complex)
    n = k.shape[0]
    sigma = complex(shift)
    solve = factor((k + sigma * b + sigma * sigma * m).tocsr())
    b_shifted = (b + sigma * m).tocsr()
    m_csr = m.tocsr()

    def apply(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x).reshape(-1)
        x1, x2 = x[:n], x[n:]
        y1 = -solve(m_csr @ x2 + b_shifted @ x1)
        return np.concatenate([y1, x1 + sigma * y1])

    operator = spla.LinearOperator((2 * n, 2 * n), matvec=apply, dtype=complex)
    ncv = min(2 * n, max(2 * count + 1, count + 24))
    if start is not None and start[1].shape[0] == n:
        values, vectors = start
        v0 = np.concatenate([vectors.sum(axis=1), (vectors * values[None, :]).sum(axis=1)])
    else:
        v0 = np.ones(2 * n, dtype=complex)  # deterministic start: reproducible results
    v0 = v0 / np.linalg.norm(v0)
    # ARPACK's work is many small BLAS calls (a 2n x ncv product each): threads only pay off on huge models
    with threads.blas(8.0 * 2 * n * ncv):
        theta, vectors = spla.eigs(operator, k=count, which="LM", ncv=ncv, tol=tolerance, v0=v0)
    values = sigma + 1.0 / theta
    vectors = vectors / np.linalg.norm(vectors, axis=0)
    return values, vectors[:n]
