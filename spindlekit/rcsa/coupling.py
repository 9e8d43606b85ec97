"""Lagrange-multiplier frequency-based substructuring (de Klerk, Rixen and Voormeeren 2008).

The uncoupled substructures have the block-diagonal receptance ``Y``. A cut
connection contributes interface rows to the signed Boolean matrix ``B``
(``B u`` is the gap across the interface, DOF by DOF). The interface forces
``lambda`` close the gaps,

    u = Y (f - B^T lambda),   B u = -Y_j lambda,

where ``Y_j`` is the joint's own receptance (zero for a rigid connection).
Eliminating ``lambda`` gives the coupled receptance

    Y_c = Y - Y B^T (B Y B^T + Y_j)^-1 B Y.

A joint with impedance ``z = k (1 + i eta) + i w c`` has ``Y_j = 1 / z``; its
rows are multiplied by ``z`` so that the interface problem stays regular for
any ``z``, a stiff joint tending to the rigid one and ``z = 0`` (no
connection in that DOF) leaving its multiplier at zero:

    (D B Y B^T + E) lambda = D B Y f,   D = diag(1 rigid | z),  E = diag(0 rigid | 1).

The interface problem is solved one cut at a time, which is block Gaussian
elimination of the same equations: each step couples two substructures (or
two points of one, when the cuts close a loop) with the formula above
restricted to that cut's rows, and keeps only the DOFs that later cuts, the
outputs and the inputs still need. On a chain (spindle, holder, tool) every
step is a 2 x 2 solve per line and per bending plane. Cuts are taken in the
order that keeps the coupled receptances smallest; any order gives the same
result (to round-off), whatever the order of substructures and cuts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numba as nb
import numpy as np

from spindlekit.errors import ParameterError


#: Relative pivot of an interface problem at or below which a line is singular to working precision: the
#: coupled receptance would keep less than about 1e-6 of its digits (round-off grows as 1e-16 / conditioning).
SINGULAR_CONDITIONING = 1e-10


@nb.njit(cache=True, fastmath=True)
def _join_at_point(ya, yb, ia, ib, d, e, keep_a, keep_b, out, conditioning):
    """:func:`_eliminate` for two substructures and a cut of two rows (a point in one plane)."""
    n = ya.shape[0]
    ka = keep_a.shape[0]
    k = ka + keep_b.shape[0]
    a0, a1, b0, b1 = ia[0], ia[1], ib[0], ib[1]
    e0, e1 = e[0], e[1]
    for f in range(n):
        d0, d1 = d[f, 0], d[f, 1]
        m00 = d0 * (ya[f, a0, a0] + yb[f, b0, b0]) + e0
        m01 = d0 * (ya[f, a0, a1] + yb[f, b0, b1])
        m10 = d1 * (ya[f, a1, a0] + yb[f, b1, b0])
        m11 = d1 * (ya[f, a1, a1] + yb[f, b1, b1]) + e1
        z = m00 * m11 - m01 * m10
        conditioning[f] = min(conditioning[f], abs(z) / (abs(m00) * abs(m11) + abs(m01) * abs(m10) + 1e-300))
        scale = 1.0 / (z.real * z.real + z.imag * z.imag)
        inv = complex(z.real * scale, -z.imag * scale)
        # W = M^-1 D
        w00 = m11 * inv * d0
        w01 = -m01 * inv * d1
        w10 = -m10 * inv * d0
        w11 = m00 * inv * d1
        for i in range(k):
            if i < ka:
                u0 = ya[f, keep_a[i], a0]
                u1 = ya[f, keep_a[i], a1]
            else:
                u0 = -yb[f, keep_b[i - ka], b0]
                u1 = -yb[f, keep_b[i - ka], b1]
            x0 = u0 * w00 + u1 * w10
            x1 = u0 * w01 + u1 * w11
            for j in range(k):
                if j < ka:
                    v0 = ya[f, a0, keep_a[j]]
                    v1 = ya[f, a1, keep_a[j]]
                else:
                    v0 = -yb[f, b0, keep_b[j - ka]]
                    v1 = -yb[f, b1, keep_b[j - ka]]
                if i < ka and j < ka:
                    value = ya[f, keep_a[i], keep_a[j]]
                elif i >= ka and j >= ka:
                    value = yb[f, keep_b[i - ka], keep_b[j - ka]]
                else:
                    value = 0.0j
                out[f, i, j] = value - x0 * v0 - x1 * v1


@nb.njit(cache=True, fastmath=True)
def _eliminate(ya, yb, same, ia, ib, d, e, keep_a, keep_b, out, conditioning):
    """One cut: ``out = Y - U M^-1 D V`` over the kept DOFs, line by line.

    ``ya`` and ``yb`` are the receptances of the two sides (``same``: one
    substructure, ``yb`` ignored); ``ia[r]``, ``ib[r]`` the DOFs of row ``r``
    of the cut in each; ``keep_a``, ``keep_b`` the DOFs kept from each (the
    output lists A's kept DOFs first). ``U = Y B^T``, ``V = B Y`` and
    ``M = D B Y B^T + E``. ``conditioning[f]`` is lowered to the smallest
    pivot over the largest entry of ``M``, a measure of how close line ``f``
    is to a singular interface problem (an undamped coupled resonance).
    """
    n = ya.shape[0]
    nr = ia.shape[0]
    ka = keep_a.shape[0]
    kb = keep_b.shape[0]
    k = ka + kb
    m = np.empty((nr, nr), dtype=np.complex128)
    v = np.empty((nr, k), dtype=np.complex128)
    u = np.empty((k, nr), dtype=np.complex128)
    for f in range(n):
        # the interface matrix B Y B^T and the rows of B Y and columns of Y B^T at the kept DOFs
        for r in range(nr):
            for s in range(nr):
                if same:
                    value = ya[f, ia[r], ia[s]] - ya[f, ia[r], ib[s]] - ya[f, ib[r], ia[s]] + ya[f, ib[r], ib[s]]
                else:
                    value = ya[f, ia[r], ia[s]] + yb[f, ib[r], ib[s]]
                m[r, s] = d[f, r] * value
            m[r, r] += e[r]
            for c in range(ka):
                if same:
                    v[r, c] = d[f, r] * (ya[f, ia[r], keep_a[c]] - ya[f, ib[r], keep_a[c]])
                    u[c, r] = ya[f, keep_a[c], ia[r]] - ya[f, keep_a[c], ib[r]]
                else:
                    v[r, c] = d[f, r] * ya[f, ia[r], keep_a[c]]
                    u[c, r] = ya[f, keep_a[c], ia[r]]
            for c in range(kb):
                v[r, ka + c] = -d[f, r] * yb[f, ib[r], keep_b[c]]
                u[ka + c, r] = -yb[f, keep_b[c], ib[r]]
        largest = 1e-300
        for r in range(nr):
            for s in range(nr):
                largest = max(largest, abs(m[r, s]))
        # M^-1 V by Gaussian elimination with partial pivoting
        for c in range(nr):
            p = c
            best = abs(m[c, c].real) + abs(m[c, c].imag)
            for r in range(c + 1, nr):
                size = abs(m[r, c].real) + abs(m[r, c].imag)
                if size > best:
                    best = size
                    p = r
            if p != c:
                for s in range(nr):
                    tmp = m[c, s]
                    m[c, s] = m[p, s]
                    m[p, s] = tmp
                for s in range(k):
                    tmp = v[c, s]
                    v[c, s] = v[p, s]
                    v[p, s] = tmp
            conditioning[f] = min(conditioning[f], abs(m[c, c]) / largest)
            inverse = 1.0 / m[c, c]
            for r in range(c + 1, nr):
                factor = m[r, c] * inverse
                for s in range(c + 1, nr):
                    m[r, s] -= factor * m[c, s]
                for s in range(k):
                    v[r, s] -= factor * v[c, s]
        for c in range(nr - 1, -1, -1):
            inverse = 1.0 / m[c, c]
            for s in range(k):
                tmp = v[c, s]
                for t in range(c + 1, nr):
                    tmp -= m[c, t] * v[t, s]
                v[c, s] = tmp * inverse
        # Y over the kept DOFs (block diagonal for two substructures) minus U (M^-1 D V)
        for i in range(k):
            for j in range(k):
                if i < ka and j < ka:
                    value = ya[f, keep_a[i], keep_a[j]]
                elif i >= ka and j >= ka:
                    value = yb[f, keep_b[i - ka], keep_b[j - ka]]
                else:
                    value = 0.0j
                for r in range(nr):
                    value -= u[i, r] * v[r, j]
                out[f, i, j] = value


@dataclass(frozen=True)
class Constraint:
    """One interface row: DOF ``first`` of one substructure against DOF ``second`` of another.

    Each side is ``(substructure index, DOF index in its receptance)``;
    ``impedance`` is the joint's ``k (1 + i eta) + i w c`` per line, ``None``
    for a rigid connection.

    Examples
    --------
    See :func:`couple`: ``Constraint((0, 0), (1, 0))`` ties DOF 0 of
    substructure 0 to DOF 0 of substructure 1 rigidly; with
    ``impedance=np.full(n_freq, k)`` through a spring ``k``.

    >>> from spindlekit.rcsa import Constraint
    >>> Constraint((0, 0), (1, 0))
    Constraint(first=(0, 0), second=(1, 0), impedance=None)
    """

    first: tuple[int, int]
    second: tuple[int, int]
    impedance: np.ndarray | None = None


class _Cluster:
    """Substructures coupled so far: their receptance over the DOFs still needed."""

    def __init__(self, members: set[int], dofs: list[tuple[int, int]], y: np.ndarray):
        self.members = members
        self.dofs = dofs
        self.index = {dof: k for k, dof in enumerate(dofs)}
        self.y = y


def couple(
    blocks: Sequence[np.ndarray],
    constraints: Sequence[Constraint],
    outputs: Sequence[tuple[int, int]],
    inputs: Sequence[tuple[int, int]],
    conditioning: np.ndarray | None = None,
) -> np.ndarray:
    """Coupled receptances ``(n_freq, n_out, n_in)`` between DOFs of the substructures.

    Parameters
    ----------
    blocks
        Each substructure's receptance ``(n_freq, n_dof, n_dof)`` (same grid).
    constraints
        The interface rows.
    outputs, inputs
        ``(substructure index, DOF index)`` of the responses and loads. An
        output and an input in parts that no constraint joins have zero
        coupled receptance.
    conditioning
        Optional ``(n_freq,)`` array lowered, line by line, to the worst
        relative pivot of the interface problems (about the distance to a
        singular one: an undamped coupled resonance, or a substructure
        receptance so large that the coupling cancels most of its digits).

    Examples
    --------
    A mass ``m1`` on a spring ``k1`` and a free mass ``m2``, rigidly joined:
    ``1 / (k1 - (m1 + m2) w^2)``; joined by a spring ``k_j``: the 2-DOF
    receptance ``1 / (k1 - m1 w^2 + k_j (-m2 w^2) / (k_j - m2 w^2))``:

    >>> import numpy as np
    >>> from spindlekit.rcsa import Constraint, couple
    >>> w = 2 * np.pi * np.array([100.0, 300.0])
    >>> k1, m1, m2, kj = 4e6, 1.0, 0.5, 1e6
    >>> spring_mass = (1 / (k1 - m1 * w**2))[:, None, None]      # (n_freq, 1, 1)
    >>> free_mass = (-1 / (m2 * w**2))[:, None, None]
    >>> rigid = couple([spring_mass, free_mass], [Constraint((0, 0), (1, 0))], [(0, 0)], [(0, 0)])
    >>> bool(np.allclose(rigid[:, 0, 0], 1 / (k1 - (m1 + m2) * w**2), rtol=1e-12))
    True
    >>> joint = Constraint((0, 0), (1, 0), impedance=np.full(2, kj + 0j))
    >>> sprung = couple([spring_mass, free_mass], [joint], [(0, 0)], [(0, 0)])
    >>> bool(np.allclose(sprung[:, 0, 0], 1 / (k1 - m1 * w**2 + kj * (-m2 * w**2) / (kj - m2 * w**2)), rtol=1e-12))
    True
    """
    if not blocks:
        raise ParameterError("couple: no substructures")
    n = blocks[0].shape[0]
    for k, block in enumerate(blocks):
        if block.ndim != 3 or block.shape[0] != n or block.shape[1] != block.shape[2]:
            raise ParameterError(f"couple: substructure {k} has receptances of shape {block.shape}; "
                                 f"expected ({n}, n_dof, n_dof)")
    if conditioning is None:
        conditioning = np.ones(n)
    clusters = {g: _Cluster({g}, [(g, i) for i in range(b.shape[1])], np.ascontiguousarray(b, dtype=np.complex128))
                for g, b in enumerate(blocks)}
    owner = {g: g for g in range(len(blocks))}
    # rows of the same pair of substructures are eliminated together
    pending: dict[tuple[int, int], list[Constraint]] = {}
    for c in constraints:
        pending.setdefault(tuple(sorted((c.first[0], c.second[0]))), []).append(c)
    wanted = set(outputs) | set(inputs)
    while pending:
        def merged_size(key):
            a, b = owner[key[0]], owner[key[1]]
            needed = _needed(pending, key, wanted)
            dofs = clusters[a].dofs + ([] if a == b else clusters[b].dofs)
            return sum(1 for dof in dofs if dof in needed), key

        key = min(pending, key=merged_size)
        rows = pending.pop(key)
        needed = _needed(pending, None, wanted)
        a, b = owner[rows[0].first[0]], owner[rows[0].second[0]]
        ca, cb = clusters[a], clusters[b]
        same = a == b
        keep_a = [dof for dof in ca.dofs if dof in needed]
        keep_b = [] if same else [dof for dof in cb.dofs if dof in needed]
        d = np.ones((n, len(rows)), dtype=complex)
        e = np.zeros(len(rows))
        for r, c in enumerate(rows):
            if c.impedance is not None:
                d[:, r] = c.impedance
                e[r] = 1.0
        first = [c.first if owner[c.first[0]] == a else c.second for c in rows]
        second = [c.second if owner[c.first[0]] == a else c.first for c in rows]
        side_b = ca if same else cb
        ia = np.array([ca.index[dof] for dof in first], dtype=np.int64)
        ib = np.array([side_b.index[dof] for dof in second], dtype=np.int64)
        out = np.empty((n, len(keep_a) + len(keep_b), len(keep_a) + len(keep_b)), dtype=complex)
        kept = (np.array([ca.index[x] for x in keep_a], dtype=np.int64),
                np.array([cb.index[x] for x in keep_b], dtype=np.int64))
        if not same and len(rows) == 2:
            _join_at_point(ca.y, cb.y, ia, ib, d, e, *kept, out, conditioning)
        else:
            _eliminate(ca.y, side_b.y, same, ia, ib, d, e, *kept, out, conditioning)
        joined = _Cluster(ca.members | side_b.members, keep_a + keep_b, out)
        for g in joined.members:
            owner[g] = a
        clusters[a] = joined
        if not same:
            del clusters[b]
    result = np.zeros((n, len(outputs), len(inputs)), dtype=complex)
    for o, out_dof in enumerate(outputs):
        for i, in_dof in enumerate(inputs):
            cluster = clusters[owner[out_dof[0]]]
            if owner[in_dof[0]] == owner[out_dof[0]]:
                result[:, o, i] = cluster.y[:, cluster.index[out_dof], cluster.index[in_dof]]
    return result


def _needed(pending: dict, skip, wanted: set) -> set:
    """DOFs that the cuts still pending (but ``skip``), the outputs or the inputs use."""
    needed = set(wanted)
    for key, rows in pending.items():
        if key != skip:
            for c in rows:
                needed.add(c.first)
                needed.add(c.second)
    return needed
