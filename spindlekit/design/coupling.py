"""Point couplings: a frequency-dependent stiffness to ground inserted at some DOFs of a structure.

A device at coupling coordinates ``c`` that pushes back with ``f = -Z(w) u_c``
-- a tuned mass absorber (``Z`` its apparent dynamic stiffness), a feedback
controller (``Z = H``, its dynamic stiffness) -- changes the receptances
between any outputs ``o`` and inputs ``i`` of the structure to

    H'_oi = H_oi - H_oc Z (I + H_cc Z)^-1 H_ci,

exactly (the structure's own receptances ``H`` need not come from the same
model as the device). Written with ``Z`` rather than ``Z^-1`` the formula
holds for a device that is absent at some frequency (``Z = 0``); it is the
Lagrange-multiplier coupling of two substructures with the device's
receptance ``Z^-1``.
"""

from __future__ import annotations

import numpy as np


def couple(h_oi: np.ndarray, h_oc: np.ndarray, h_ci: np.ndarray, h_cc: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Receptances ``(n_freq, n_out, n_in)`` with stiffnesses ``z`` to ground at the coupling coordinates.

    Examples
    --------
    A spring ``k_g`` to ground on a 1-DOF structure ``1 / (k - m w^2)``
    adds to its stiffness:

    >>> import numpy as np
    >>> from spindlekit.design import couple
    >>> w = 2 * np.pi * np.array([100.0, 300.0])
    >>> k, m, kg = 4e6, 1.0, 1e6
    >>> h = (1 / (k - m * w**2))[:, None, None]
    >>> bool(np.allclose(couple(h, h, h, h, np.full((2, 1), kg))[:, 0, 0], 1 / (k + kg - m * w**2), rtol=1e-12))
    True

    Parameters
    ----------
    h_oi, h_oc, h_ci, h_cc
        Receptances of the structure without the devices, ``(n_freq, a, b)``
        between outputs, inputs and the ``n_c`` coupling coordinates.
    z
        Dynamic stiffness of each coupling coordinate, ``(n_freq, n_c)``
        (independent devices), or ``(n_freq, n_c, n_c)`` (a device coupling
        several coordinates), N/m.
    """
    z = np.asarray(z)
    n_c = h_cc.shape[-1]
    if z.ndim == 2:
        h_oc_z = h_oc * z[:, None, :]
        h_cc_z = h_cc * z[:, None, :]
    else:
        h_oc_z = h_oc @ z
        h_cc_z = h_cc @ z
    correction = np.linalg.solve(np.eye(n_c)[None] + h_cc_z, h_ci)
    return h_oi - h_oc_z @ correction


def absorber_stiffness(freqs: np.ndarray, mass: float, stiffness: float, damping: float) -> np.ndarray:
    """Apparent dynamic stiffness of a mass-spring-damper absorber seen at its base, N/m.

    The force the absorber exerts on its base is ``-Z(w) u`` with
    ``Z = -w^2 m (k + i w c) / (k + i w c - w^2 m)``: a mass ``m`` at low
    frequency, a large stiffness near ``sqrt(k / m)``, the spring and damper
    in series with an immovable mass far above it.

    Examples
    --------
    Far below its tuning the absorber is its mass, ``Z = -w^2 m``:

    >>> import numpy as np
    >>> from spindlekit.design import absorber_stiffness
    >>> z = absorber_stiffness(np.array([1.0]), mass=0.1, stiffness=1e7, damping=200.0)
    >>> print(f"{z[0].real / (-(2 * np.pi) ** 2 * 0.1):.4f}")
    1.0000
    """
    w = 2.0 * np.pi * np.asarray(freqs, dtype=float)
    spring = stiffness + 1j * w * damping
    return -w * w * mass * spring / (spring - w * w * mass)
