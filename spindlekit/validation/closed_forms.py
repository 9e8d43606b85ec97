"""Closed-form natural frequencies of uniform beams: the references the solid and beam models are checked against.

Euler-Bernoulli: ``f_n = (beta_n L)^2 / (2 pi L^2) sqrt(EI / (rho A))`` with
the classical roots of ``cos(bL) cosh(bL) = -1`` (cantilever) and
``cos(bL) cosh(bL) = 1`` (free-free).

Timoshenko (shear deformation and rotary inertia, Timoshenko 1921): the
harmonic equations for the deflection ``w`` and section rotation ``psi``,
written for the state ``s = (w, psi, M, V)``,

    w' = psi + V / (kappa G A),   psi' = M / (E I),
    M' = -V - rho I w^2 psi,      V' = -rho A w^2 w,

are integrated exactly over the length (``s(L) = expm(A L) s(0)``); the
end conditions leave a 2 x 2 determinant whose roots in ``w`` are the
natural frequencies.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from spindlekit import checks
from spindlekit.errors import ParameterError

#: Roots beta_n L of the Euler-Bernoulli frequency equations.
EULER_ROOTS = {
    "cantilever": (1.8751040687, 4.6940911330, 7.8547574382, 10.9955407349),
    "free-free": (4.7300407449, 7.8532046241, 10.9956078380, 14.1371654913),
}
#: Which of (w, psi, M, V) each end condition holds at zero.
_HELD = {"clamped": (0, 1), "free": (2, 3)}
_ENDS = {"cantilever": ("clamped", "free"), "free-free": ("free", "free")}


def euler_bernoulli_frequencies(kind: str, length: float, youngs_modulus: float, density: float,
                                area: float, second_moment: float, n: int = 2) -> np.ndarray:
    """The ``n`` lowest Euler-Bernoulli natural frequencies of a uniform beam, Hz.

    Examples
    --------
    >>> d = 0.02
    >>> f = euler_bernoulli_frequencies("cantilever", 0.2, 2.1e11, 7850.0, math.pi * d**2 / 4, math.pi * d**4 / 64, 1)
    >>> round(float(f[0]), 2)
    361.79
    """
    if kind not in EULER_ROOTS:
        raise ParameterError(f"euler_bernoulli_frequencies: parameter 'kind' must be one of {sorted(EULER_ROOTS)}")
    n = checks.integer_at_least("euler_bernoulli_frequencies", "n", n, 1)
    if n > len(EULER_ROOTS[kind]):
        raise ParameterError(f"euler_bernoulli_frequencies: at most {len(EULER_ROOTS[kind])} modes are tabulated")
    scale = math.sqrt(youngs_modulus * second_moment / (density * area)) / (2.0 * math.pi * length**2)
    return np.array(EULER_ROOTS[kind][:n]) ** 2 * scale


def timoshenko_frequencies(kind: str, length: float, youngs_modulus: float, shear_modulus: float, density: float,
                           area: float, second_moment: float, shear_coefficient: float, n: int = 2) -> np.ndarray:
    """The ``n`` lowest Timoshenko natural frequencies of a uniform beam, Hz (``kind``: cantilever, free-free).

    Roots of the end-condition determinant, bracketed on a scan that starts
    below the Euler-Bernoulli fundamental (Timoshenko frequencies are lower).

    Examples
    --------
    A stubby steel cantilever, 40 mm long and 20 mm thick (Cowper's
    coefficient 0.886): shear lowers its fundamental by about 11 %:

    >>> d, L = 0.02, 0.04
    >>> a, i = math.pi * d**2 / 4, math.pi * d**4 / 64
    >>> t = timoshenko_frequencies("cantilever", L, 2.1e11, 2.1e11 / 2.6, 7850.0, a, i, 0.886, 1)[0]
    >>> e = euler_bernoulli_frequencies("cantilever", L, 2.1e11, 7850.0, a, i, 1)[0]
    >>> round(float(t / e), 3)
    0.885
    """
    if kind not in _ENDS:
        raise ParameterError(f"timoshenko_frequencies: parameter 'kind' must be one of {sorted(_ENDS)}")
    n = checks.integer_at_least("timoshenko_frequencies", "n", n, 1)
    ei, kga = youngs_modulus * second_moment, shear_coefficient * shear_modulus * area
    ra, ri = density * area, density * second_moment
    start, end = _ENDS[kind]

    def determinant(w: float) -> float:
        a = np.array([[0.0, 1.0, 0.0, 1.0 / kga],
                      [0.0, 0.0, 1.0 / ei, 0.0],
                      [0.0, -ri * w * w, 0.0, -1.0],
                      [-ra * w * w, 0.0, 0.0, 0.0]])
        t = sla.expm(a * length)
        free = [k for k in range(4) if k not in _HELD[start]]  # the unknowns at z = 0
        return float(np.linalg.det(t[np.ix_(_HELD[end], free)]))

    euler = euler_bernoulli_frequencies("cantilever" if kind == "cantilever" else "free-free", length,
                                        youngs_modulus, density, area, second_moment, 1)[0]
    w, step, roots = 0.05 * 2.0 * math.pi * euler, 0.01 * 2.0 * math.pi * euler, []
    previous = determinant(w)
    while len(roots) < n:
        current = determinant(w + step)
        if np.sign(current) != np.sign(previous):
            roots.append(brentq(determinant, w, w + step, xtol=1e-12 * w, rtol=1e-13))
        w, previous = w + step, current
        if w > 1e3 * 2.0 * math.pi * euler:
            raise ParameterError("timoshenko_frequencies: no roots found below 1000 times the Euler fundamental")
    return np.array(roots) / (2.0 * math.pi)
