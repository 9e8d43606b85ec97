"""Triangulating the profile of a solid of revolution in the (r, z) half-plane; no CAD needed.

The profile is cut into axial slabs at every section change and station
(``z``-lines, spaced at most ``size`` apart). On each ``z``-line the radial
nodes are those of the material intervals on both sides of it, spaced at most
``size`` apart with at least ``radial_elements`` elements across each
interval; between two neighbouring lines every interval is a strip (a
trapezoid for a taper) triangulated by zipping its two rows of nodes. The
mesh is conforming by construction: a ``z``-line's nodes are shared by the
strips on both sides of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spindlekit.errors import ParameterError, UnsupportedError
from spindlekit.validation.profile import RADIUS_TOLERANCE, Region, intervals


@dataclass(frozen=True)
class ProfileMesh:
    """A triangulated profile (made by :func:`mesh_profile`).

    Attributes
    ----------
    points
        Node coordinates ``(2, n)``: radius r and axial position z, m.
    triangles
        Vertex indices ``(3, m)``, counter-clockwise in (r, z).
    region
        Index into ``regions`` of the region each triangle belongs to.
    regions
        The profile's regions.
    z_lines
        The axial positions of the node rows, ascending.
    """

    points: np.ndarray
    triangles: np.ndarray
    region: np.ndarray
    regions: tuple[Region, ...]
    z_lines: np.ndarray


def _z_lines(regions: list[Region], stations: list[float], size: float) -> np.ndarray:
    breaks = sorted({round(z, 12) for g in regions for z in (g.z0, g.z1)} | {round(z, 12) for z in stations})
    z_min, z_max = min(g.z0 for g in regions), max(g.z1 for g in regions)
    breaks = [z for z in breaks if z_min - 1e-12 <= z <= z_max + 1e-12]
    lines = [breaks[0]]
    for a, b in zip(breaks[:-1], breaks[1:]):
        if b - a <= 1e-9:
            continue
        n = max(1, math.ceil((b - a) / size - 1e-9))
        lines.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(lines)


def _radial_nodes(lo: float, hi: float, size: float, radial_elements: int) -> np.ndarray:
    n = max(radial_elements, math.ceil((hi - lo) / size - 1e-9))
    return np.linspace(lo, hi, n + 1)


def _merge(values: list[float]) -> list[float]:
    out: list[float] = []
    for v in sorted(values):
        if not out or v - out[-1] > RADIUS_TOLERANCE:
            out.append(v)
    return out


def mesh_profile(regions: list[Region], stations: list[float], size: float, radial_elements: int = 2) -> ProfileMesh:
    """Triangulate the profile made of ``regions``, with node rows at every z of ``stations``.

    Parameters
    ----------
    regions
        The profile (:func:`spindlekit.validation.profile.regions_of`).
    stations
        Axial positions (m) that must be node rows (where supports and masses act).
    size
        Largest element edge along z and along r, m.
    radial_elements
        Least number of elements across each material interval.

    Returns
    -------
    ProfileMesh
        The conforming triangulation.

    Examples
    --------
    A solid bar 100 mm long, 20 mm thick, 5 mm elements, a node row at 42 mm:

    >>> from spindlekit.components import STEEL
    >>> from spindlekit.validation.profile import Region
    >>> mesh = mesh_profile([Region("bar", 0.0, 0.1, (0.01, 0.01), (0.0, 0.0), STEEL)], [0.042], 0.005)
    >>> mesh.z_lines.size, bool(np.any(np.isclose(mesh.z_lines, 0.042))), mesh.triangles.shape[0]
    (22, True, 3)
    """
    if not (isinstance(size, (int, float)) and math.isfinite(size) and size > 0):
        raise ParameterError(f"solid mesh: parameter 'size' must be a positive length in m, got {size!r}")
    z = _z_lines(regions, stations, float(size))
    slabs = list(zip(z[:-1], z[1:]))
    # the intervals of each slab at both of its ends
    slab_intervals = [(intervals(regions, a, b, a), intervals(regions, a, b, b)) for a, b in slabs]
    node_r: list[list[float]] = []
    for i in range(z.size):
        wanted: list[float] = []
        if i > 0:
            for lo, hi in slab_intervals[i - 1][1]:
                wanted.extend(_radial_nodes(lo, hi, size, radial_elements))
        if i < len(slabs):
            for lo, hi in slab_intervals[i][0]:
                wanted.extend(_radial_nodes(lo, hi, size, radial_elements))
        node_r.append(_merge(wanted))
    offsets = np.cumsum([0] + [len(r) for r in node_r])
    points = np.concatenate([np.vstack([np.array(r), np.full(len(r), zi)]) for r, zi in zip(node_r, z)], axis=1)

    def row(i: int, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
        r = np.array(node_r[i])
        keep = np.nonzero((r >= lo - RADIUS_TOLERANCE) & (r <= hi + RADIUS_TOLERANCE))[0]
        return offsets[i] + keep, r[keep]

    triangles = []
    for s, ((a, b), (low_side, high_side)) in enumerate(zip(slabs, slab_intervals)):
        if len(low_side) != len(high_side):
            raise UnsupportedError(
                f"solid mesh: between z = {a:.6g} m and {b:.6g} m two parts meet or separate inside a taper; "
                "put a section change where they do"
            )
        for (lo0, hi0), (lo1, hi1) in zip(low_side, high_side):
            bottom, rb = row(s, lo0, hi0)
            top, rt = row(s + 1, lo1, hi1)
            sb, st = (rb - lo0) / max(hi0 - lo0, 1e-300), (rt - lo1) / max(hi1 - lo1, 1e-300)
            i = j = 0
            while i < bottom.size - 1 or j < top.size - 1:
                if j == top.size - 1 or (i < bottom.size - 1 and sb[i + 1] < st[j + 1]):
                    triangles.append((bottom[i], bottom[i + 1], top[j]))
                    i += 1
                else:
                    triangles.append((bottom[i], top[j + 1], top[j]))
                    j += 1
    t = np.array(triangles, dtype=np.int64).T
    centroid = points[:, t].mean(axis=1)
    region = np.full(t.shape[1], -1, dtype=np.int64)
    for k, g in enumerate(regions):
        inside = np.array([region[e] < 0 and g.contains(r, zc) for e, (r, zc) in enumerate(centroid.T)])
        region[inside] = k
    if np.any(region < 0):
        raise UnsupportedError("solid mesh: some triangles lie in no part of the profile (a gap between parts)")
    return ProfileMesh(points, t, region, tuple(regions), z)
