"""Full discretization of the milling delay equation (Ding, Zhu, Zhang & Ding 2010).

The free structure ``y' = A0 y`` is integrated exactly over each step; the
periodic cutting terms ``A(t) y(t)`` and ``B(t) q(t - tau)`` enter the
variation-of-constants integral with every factor interpolated linearly
between the step's ends (coefficients at the grid points, state and delayed
displacement between samples):

    y_{i+1} = Phi0 y_i + integral_0^h exp(A0 (h - s)) [A(t_i + s) y(t_i + s) + B(t_i + s) q(t_i + s - tau)] ds

With ``Phi1, Phi2, Phi3`` the integrals of ``exp(A0 (h - s))`` times 1,
``s/h`` and ``(s/h)^2`` (one exponential of a 4-block Van Loan matrix, once
per speed), the step is the implicit linear map

    [I - (Phi2 - Phi3) A_i - Phi3 A_{i+1}] y_{i+1}
        = [Phi0 + (Phi1 - Phi2) A_i + (Phi2 - Phi3) (A_{i+1} - A_i)] y_i + (delayed terms alike).

A delay of ``m + delta`` steps (variable pitch) reads the history by linear
interpolation between samples.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from spindlekit.errors import ParameterError
from spindlekit.stability.discretization import PeriodicModel, expm, matmul, propagate, solve


def delay_table(model: PeriodicModel) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Offsets, delay group and the weights of the delayed terms at the step's start and end."""
    offsets, groups, w_start, w_end = [], [], [], []
    for g, group in enumerate(model.groups):
        m = int(math.floor(group.steps + 1e-9))
        delta = max(group.steps - m, 0.0)
        if m < 1:
            raise ParameterError("lobes (method 'fdm'): a regenerative delay is shorter than one time step; "
                                 "increase parameter 'steps'")
        # q(t_i - tau) = (1 - delta) q_{i-m} + delta q_{i-m-1}; q(t_{i+1} - tau) = (1 - delta) q_{i+1-m} + delta q_{i-m}
        for offset, start, end in ((m - 1, 0.0, 1.0 - delta), (m, 1.0 - delta, delta), (m + 1, delta, 0.0)):
            if start > 1e-12 or end > 1e-12:
                offsets.append(offset)
                groups.append(g)
                w_start.append(start)
                w_end.append(end)
    return np.array(offsets), np.array(groups), np.array(w_start), np.array(w_end)


@nb.njit(cache=True)
def _monodromies(a0, phi, h, cutting, damping, damping_factor, offsets, groups, w_start, w_end, history, out, sizes):
    n_items = h.size
    k = cutting.shape[2]
    n_groups = cutting.shape[1]
    two_n = a0.shape[0]
    n = two_n // 2
    d = phi.shape[0]
    n_off = offsets.size
    table = np.empty((k, n_off), dtype=np.int64)
    for i in range(k):
        table[i] = offsets
    phi_t = np.ascontiguousarray(phi.T)
    eye = np.eye(two_n)
    for item in range(n_items):
        step = h[item]
        aug = np.zeros((4 * two_n, 4 * two_n))
        aug[:two_n, :two_n] = a0 * step
        for b in range(3):
            for r in range(two_n):
                aug[b * two_n + r, (b + 1) * two_n + r] = step
        ex = expm(aug)
        phi0 = np.ascontiguousarray(ex[:two_n, :two_n])
        phi1 = ex[:two_n, two_n:2 * two_n]
        phi2 = ex[:two_n, 2 * two_n:3 * two_n] / step
        phi3 = 2.0 * ex[:two_n, 3 * two_n:] / (step * step)
        # weights of the values at the step's start, (s/h) and (s/h)^2 parts, on the velocity rows
        c_start = np.ascontiguousarray((phi1 - phi2)[:, n:])
        c_mid = np.ascontiguousarray((phi2 - phi3)[:, n:])
        c_end = np.ascontiguousarray(phi3[:, n:])
        # periodic coefficient matrices at the grid points (only their velocity rows are non-zero)
        a_rows = np.zeros((k, n, two_n))
        b_rows = np.zeros((k, n_groups, n, d))
        for i in range(k):
            total = np.zeros((d, d))
            for g in range(n_groups):
                total += cutting[item, g, i]
                b_rows[i, g] = -matmul(phi_t, cutting[item, g, i])
            a_rows[i, :, :n] = matmul(matmul(phi_t, total), phi)
            a_rows[i, :, n:] = -matmul(matmul(phi_t, damping[item, i] * damping_factor[item]), phi)
        p = np.empty((k, two_n, two_n))
        e = np.zeros((k, n_off, two_n, d))
        rhs = np.empty((two_n, two_n + n_off * d))
        for i in range(k):
            j = (i + 1) % k
            lhs = eye - matmul(c_mid, a_rows[i]) - matmul(c_end, a_rows[j])
            rhs[:, :two_n] = phi0 + matmul(c_start, a_rows[i]) + matmul(c_mid, a_rows[j] - a_rows[i])
            for jj in range(n_off):
                g = groups[jj]
                u_start = matmul(c_start, b_rows[i, g]) + matmul(c_mid, b_rows[j, g] - b_rows[i, g])
                u_end = matmul(c_mid, b_rows[i, g]) + matmul(c_end, b_rows[j, g])
                rhs[:, two_n + jj * d: two_n + (jj + 1) * d] = w_start[jj] * u_start + w_end[jj] * u_end
            solved = solve(lhs, rhs)
            p[i] = solved[:, :two_n]
            for jj in range(n_off):
                e[i, jj] = solved[:, two_n + jj * d: two_n + (jj + 1) * d]
        sizes[item] = propagate(p, e, table, phi, history, out[item])


def monodromies(model: PeriodicModel, h: np.ndarray, depths: np.ndarray, damping_factor: np.ndarray):
    """Reduced monodromy matrices for items of step ``h`` (s), depth (m) and process damping ``C / V``."""
    offsets, groups, w_start, w_end = delay_table(model)
    history = int(offsets.max())
    cutting, damping = model.cutting_matrices(depths, "point")
    size = model.a0.shape[0] + history * model.phi.shape[0]
    out = np.zeros((h.size, size, size))
    sizes = np.zeros(h.size, dtype=np.int64)
    _monodromies(model.a0, model.phi, np.ascontiguousarray(h, dtype=float), np.ascontiguousarray(cutting),
                 np.ascontiguousarray(damping), np.ascontiguousarray(damping_factor, dtype=float), offsets, groups,
                 w_start, w_end, history, out, sizes)
    return out, sizes
