"""Bearing seats: a bearing acting over its width, and a bonded ring held outside, against independent references."""

from __future__ import annotations

import math

import numpy as np
import pytest
import skfem
from scipy.integrate import trapezoid
from skfem.models.elasticity import lame_parameters, linear_elasticity

from spindlekit import Assembly
from spindlekit.components import (STEEL, BeamSegment, Bearing, Clamp, RigidDisk, ring_radial_stiffness,
                                   ring_shear_tilt_stiffness, seat_foundation)
from spindlekit.errors import ParameterError, UnsupportedError


def annulus_stiffness(a: float, b: float, youngs_modulus: float, poisson_ratio: float, shear: bool = False) -> float:
    """Force per unit length on a rigid core bonded in an annulus held at ``b``, by plane FE (quadratic quads).

    ``shear=False``: the core moved sideways (plane strain). ``shear=True``: the antiplane problem, the core's
    surface moved axially by ``cos(phi)`` (the section's tilt), the result the moment per unit length over a^2.
    """
    nr, nt = 12, 96
    radii, angles = np.linspace(a, b, nr + 1), np.linspace(0.0, 2 * np.pi, nt, endpoint=False)
    r, t = np.meshgrid(radii, angles, indexing="ij")
    points = np.vstack([(r * np.cos(t)).ravel(), (r * np.sin(t)).ravel()])
    quads = [[i * nt + j, (i + 1) * nt + j, (i + 1) * nt + (j + 1) % nt, i * nt + (j + 1) % nt]
             for i in range(nr) for j in range(nt)]
    mesh = skfem.MeshQuad(points, np.array(quads).T)
    lam, mu = lame_parameters(youngs_modulus, poisson_ratio)
    if shear:
        basis = skfem.Basis(mesh, skfem.ElementQuad2(), intorder=5)
        k = skfem.asm(skfem.BilinearForm(lambda u, v, w: mu * skfem.helpers.dot(u.grad, v.grad)), basis)
        inner = basis.get_dofs(lambda x: np.hypot(x[0], x[1]) < a * 1.001).flatten()
        outer = basis.get_dofs(lambda x: np.hypot(x[0], x[1]) > b * 0.999).flatten()
        x = np.zeros(k.shape[0])
        x[inner] = basis.doflocs[0, inner] / a  # u_z = cos(phi) on the core's surface
        u = skfem.solve(*skfem.condense(k, np.zeros_like(x), x=x, D=np.concatenate([inner, outer])))
        reaction = k @ u
        return float(np.sum(reaction[inner] * basis.doflocs[0, inner])) / a  # moment per unit length / (a * 1)
    basis = skfem.Basis(mesh, skfem.ElementVector(skfem.ElementQuad2()), intorder=5)
    k = skfem.asm(linear_elasticity(lam, mu), basis)
    inner = basis.get_dofs(lambda x: np.hypot(x[0], x[1]) < a * 1.001)
    outer = basis.get_dofs(lambda x: np.hypot(x[0], x[1]) > b * 0.999)
    x = np.zeros(k.shape[0])
    ux = inner.all("u^1")
    x[ux] = 1.0
    u = skfem.solve(*skfem.condense(k, np.zeros_like(x), x=x, D=np.concatenate([inner.flatten(), outer.flatten()])))
    return float((k @ u)[ux].sum())


@pytest.mark.parametrize("poisson_ratio, ratio", [(0.2, 1.5), (0.3, 2.08), (0.45, 3.0)])
def test_ring_radial_stiffness_is_the_plane_strain_annulus(poisson_ratio, ratio):
    material = STEEL.replace(poisson_ratio=poisson_ratio)
    a = 0.01
    fe = annulus_stiffness(a, ratio * a, material.youngs_modulus, poisson_ratio)
    assert ring_radial_stiffness(2 * a, 2 * ratio * a, material) == pytest.approx(fe, rel=2e-3)


def test_ring_shear_tilt_stiffness_is_the_antiplane_annulus():
    a, b, width = 0.0125, 0.026, 0.015
    # moment per unit length for a unit tilt: the traction G dW/dr integrated against a cos(phi) on the core
    per_length = annulus_stiffness(a, b, STEEL.youngs_modulus, STEEL.poisson_ratio, shear=True) * a * a
    assert ring_shear_tilt_stiffness(2 * a, 2 * b, width, STEEL) == pytest.approx(per_length * width, rel=2e-3)


def test_seat_foundation_resists_translation_with_k_and_tilt_with_k_w2_over_12():
    w = 0.016
    shape = seat_foundation(w)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    tilt = np.array([-w / 2, 1.0, w / 2, 1.0])  # u = (z - w/2) theta about the seat's centre, theta = 1
    assert translation @ shape @ translation == pytest.approx(1.0, rel=1e-12)
    assert tilt @ shape @ tilt == pytest.approx(w**2 / 12.0, rel=1e-12)
    assert translation @ shape @ tilt == pytest.approx(0.0, abs=1e-15)
    # a cubic deflection: the energy is (1/w) int u^2 dz, by quadrature
    z = np.linspace(0.0, w, 2001)
    u = 3.0 + 40.0 * z - 9e3 * z**2 + 2e5 * z**3
    du = 40.0 - 1.8e4 * z + 6e5 * z**2
    q = np.array([u[0], du[0], u[-1], du[-1]])
    assert q @ shape @ q == pytest.approx(trapezoid(u**2, z) / w, rel=1e-6)


def rigid_shaft(bearing: Bearing, length: float = 0.1, centre: float = 0.03):
    """A short, nearly rigid shaft with a disk, on one wide bearing: its bounce and rocking frequencies."""
    asm = Assembly("rig")
    shaft = asm.add(BeamSegment("shaft", length, 0.03, 0.0, STEEL.replace(youngs_modulus=2.1e15), elements=20))
    for own, station in zip(bearing.shaft_ports, bearing.seat_ports(shaft, centre)):
        asm.connect(own, station)
    return asm, shaft


def test_a_wide_bearing_holds_a_rigid_shaft_as_a_supported_seat_does():
    k, w, tilt = 2e8, 0.02, 3e3
    asm, shaft = rigid_shaft(Bearing("b", k, width=w, tilt_stiffness=tilt))
    fe = asm.fe()
    # rigid body on the seat: K = [[k, 0], [0, k w^2/12 + k_tilt]] about the seat centre
    m = shaft.mass
    centre, length = 0.03, shaft.length
    offset = length / 2 - centre
    j_centre = m * (length**2 / 12 + offset**2) + m * (0.03**2 / 16)  # diametral inertia incl. the section's
    mass = np.array([[m, m * offset], [m * offset, j_centre]])
    stiffness = np.diag([k, k * w**2 / 12 + tilt])
    import scipy.linalg as sla

    expected = np.sqrt(sla.eigh(stiffness, mass, eigvals_only=True)) / (2 * np.pi)
    assert fe.natural_frequencies(4)[::2] == pytest.approx(expected, rel=1e-4)


def test_seat_ports_lay_the_seat_out_and_refuse_what_does_not_fit():
    asm = Assembly("s")
    shaft = asm.add(BeamSegment("shaft", 0.2, 0.03, elements=10))
    b = Bearing("b", 1e8, width=0.02)
    ports = b.seat_ports(shaft, 0.01)
    assert ports[0] is shaft.a  # the seat reaches the end
    for own, station in zip(b.shaft_ports, ports):
        asm.connect(own, station)
    assert asm.layout()[b.shaft_front] - asm.layout()[b.shaft_rear] == pytest.approx(0.02)
    with pytest.raises(ParameterError, match="does not fit"):
        b.seat_ports(shaft, 0.195)
    with pytest.raises(ParameterError, match="width"):
        Bearing("nonlinear", 1e8, width=0.01, radial_clearance=1e-6)
    # a wide seat acts against ground only
    housing = asm.add(RigidDisk("housing", 1.0, 1e-3, 1e-3))
    asm.connect(b.housing, housing.a)
    asm.connect(asm.add(Clamp("c")).a, shaft.b)
    with pytest.raises(UnsupportedError, match="against ground"):
        asm.fe()


def test_a_wide_bearing_survives_replace_and_keeps_its_rings():
    b = Bearing.solid_ring("lower", 0.028, 0.058, 0.016)
    stiffer = b.replace(kxx=2 * b.stiffness)
    assert stiffer.width == b.width and stiffer.ring_geometry() == b.ring_geometry()
    assert stiffer.stiffness == pytest.approx(2 * b.stiffness)
    assert sorted(stiffer.ports) == ["housing", "shaft_front", "shaft_rear"]


def test_a_clamped_ring_is_the_limit_of_a_stiffer_and_stiffer_seat():
    # the seat of a bonded ring stiffened without bound holds the shaft as two clamps at its edges do
    def cantilever(support) -> float:
        asm = Assembly("c")
        shaft = asm.add(BeamSegment("shaft", 0.15, 0.025, elements=30))
        support(asm, shaft)
        return asm.fe().natural_frequencies(2)[0]

    def clamps(asm, shaft):
        for i, z in enumerate((0.0, 0.016)):
            asm.connect(asm.add(Clamp(f"edge{i}", ("x", "y", "rx", "ry"))).a, shaft.a if z == 0.0 else shaft.station(z))

    def seat(scale):
        def mount(asm, shaft):
            ring = Bearing.solid_ring("ring", 0.025, 0.052, 0.016, STEEL.replace(youngs_modulus=2.1e11 * scale))
            for own, station in zip(ring.shaft_ports, ring.seat_ports(shaft, 0.008)):
                asm.connect(own, station)
        return mount

    clamped = cantilever(clamps)
    values = [cantilever(seat(s)) for s in (1.0, 10.0, 1000.0)]
    assert values[0] < values[1] < values[2] < clamped * (1 + 1e-9)
    assert values[2] == pytest.approx(clamped, rel=2e-3)
    assert math.isfinite(values[0])
