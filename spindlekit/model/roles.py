"""Value types that components hand to the model builders when they play a role.

A component describes itself through the hooks of
:class:`~spindlekit.model.component.Component`; where a hook returns more
than a number, it returns one of these:

- :class:`Continuum` (with its :class:`Stretch` rows): a body that the mesher
  cuts into beam elements, with its section along its length;
- :class:`NonlinearForce`: a force law the time-domain simulation evaluates
  at every step (a Hertzian ball contact, a squeeze film);
- :class:`FeedbackChannel`: a sensed displacement fed back as a force
  through a controller (an active magnetic actuator).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from spindlekit.errors import ParameterError, UnsupportedError

if TYPE_CHECKING:  # pragma: no cover
    from spindlekit.model.ports import Port


@dataclass(frozen=True)
class Stretch:
    """A stretch ``[start, end]`` (m from end ``a``) of a continuum whose diameters vary linearly.

    ``outer`` and ``inner`` are the diameters (m) at the start and the end of
    the stretch; equal values make it uniform.

    Examples
    --------
    A holder cone from 70 to 50 mm over 50 mm is 60 mm across half-way:

    >>> from spindlekit.components import BeamSegment
    >>> cone = BeamSegment("nose", 0.05, outer_diameter=(0.07, 0.05), inner_diameter=0.02)
    >>> (stretch,) = cone.continuum().stretches
    >>> stretch.uniform, round(stretch.outer_at(0.025), 6), stretch.inner_at(0.025)
    (False, 0.06, 0.02)
    """

    start: float
    end: float
    outer: tuple[float, float]
    inner: tuple[float, float] = (0.0, 0.0)

    @property
    def length(self) -> float:
        return self.end - self.start

    @property
    def uniform(self) -> bool:
        return self.outer[0] == self.outer[1] and self.inner[0] == self.inner[1]

    def _at(self, pair: tuple[float, float], distance: float) -> float:
        t = 0.0 if self.length <= 0 else min(max((distance - self.start) / self.length, 0.0), 1.0)
        return pair[0] + t * (pair[1] - pair[0])

    def outer_at(self, distance: float) -> float:
        """Outer diameter at ``distance`` from end ``a``, m."""
        return self._at(self.outer, distance)

    def inner_at(self, distance: float) -> float:
        """Inner diameter at ``distance`` from end ``a``, m."""
        return self._at(self.inner, distance)


@dataclass(frozen=True)
class Continuum:
    """What the mesher needs of a body it cuts into beam elements.

    Attributes
    ----------
    length
        Length along z, m; the component's ports ``a`` and ``b`` sit at 0 and
        ``length``.
    elements
        Least number of elements over the length (the mesher adds nodes at
        ports, section steps and overlap ends).
    stretches
        The section along the length, rear to front, covering ``[0, length]``.
    rotating
        Whether it spins with the rotor.

    Examples
    --------
    A stepped shaft is one continuum of two stretches; the mesher puts an
    element boundary at the step and sees the larger diameter there:

    >>> from spindlekit.components import Shaft
    >>> shaft = Shaft("shaft", [(0.1, 0.05), (0.1, 0.03)])
    >>> body = shaft.continuum()
    >>> body.length, body.breakpoints(), body.outer_diameter(0.1)
    (0.2, [0.0, 0.1, 0.2], 0.05)
    """

    length: float
    elements: int
    stretches: tuple[Stretch, ...]
    rotating: bool = True

    def breakpoints(self) -> list[float]:
        """Distances from end ``a`` where the section law changes: element boundaries."""
        return sorted({s.start for s in self.stretches} | {self.length})

    def stretch_at(self, distance: float, side: str = "front") -> Stretch:
        """The stretch holding ``distance``; at a step, the one in front (``side="front"``) or behind."""
        for s in self.stretches if side == "front" else reversed(self.stretches):
            if s.start - 1e-12 <= distance <= s.end + 1e-12:
                if side == "front" and distance >= s.end - 1e-12 and s is not self.stretches[-1]:
                    continue
                if side == "rear" and distance <= s.start + 1e-12 and s is not self.stretches[0]:
                    continue
                return s
        raise ParameterError(f"distance {distance!r} m is outside the continuum of length {self.length!r} m")

    def outer_diameter(self, distance: float) -> float:
        """Largest outer diameter at ``distance`` (either side of a step), m."""
        return max(self.stretch_at(distance, side).outer_at(distance) for side in ("front", "rear"))

    def inner_diameter(self, distance: float) -> float:
        """Smallest bore at ``distance`` (either side of a step), m."""
        return min(self.stretch_at(distance, side).inner_at(distance) for side in ("front", "rear"))

    def max_outer_diameter(self, start: float, end: float) -> float:
        """Largest outer diameter over ``[start, end]``, m."""
        inside = [s for s in self.stretches if s.end > start and s.start < end]
        return max(max(s.outer_at(max(start, s.start)), s.outer_at(min(end, s.end))) for s in inside)

    def min_inner_diameter(self, start: float, end: float) -> float:
        """Smallest bore over ``[start, end]``, m."""
        inside = [s for s in self.stretches if s.end > start and s.start < end]
        return min(min(s.inner_at(max(start, s.start)), s.inner_at(min(end, s.end))) for s in inside)


class NonlinearForce:
    """A force law that the time-domain simulation evaluates at every step.

    It acts at ``port`` on the ``directions`` given (from ``x``, ``y``, ``z``),
    with the reaction on ``housing`` (ground when ``None`` or unconnected).
    The linear part of the component stays in the structure (its FE stamp);
    :meth:`force` returns what acts on ``port`` *beyond* it, so that a small
    motion about rest is exact with a coarse step.

    Subclass it and define :meth:`force`. The compiled kernel and the FMU
    run a law natively only where it offers a form they know
    (:meth:`kernel_form`, :meth:`c_form`); any other law is evaluated in
    Python at every step of a native simulation, and an FMU export refuses it.

    Parameters
    ----------
    owner
        The component's name.
    port
        Where the force acts.
    directions
        The directions of :meth:`force`'s components.
    housing
        The reaction side; ``None`` for ground.

    Examples
    --------
    A hardening cubic spring to ground beyond a linear one in the FE model:
    the law returns only the cubic part, ``-k3 x^3``. It has no C form, so
    an FMU export would refuse it by name:

    >>> import numpy as np
    >>> from spindlekit.components import BeamSegment
    >>> from spindlekit.model import NonlinearForce
    >>> class Cubic(NonlinearForce):
    ...     def __init__(self, owner, port, k3):
    ...         super().__init__(owner, port, ("x", "y"))
    ...         self.k3 = k3
    ...     def force(self, displacement, velocity, time, speed_rpm):
    ...         return -self.k3 * displacement**3
    >>> law = Cubic("stop", BeamSegment("tool", 0.1, 0.012).b, k3=1e15)
    >>> law.force(np.array([1e-5, -2e-5]), np.zeros(2), 0.0, 0.0)    # 1e15 (1e-5)^3 = 1 N
    array([-1.,  8.])
    >>> law.require_c_form("FMU export")
    Traceback (most recent call last):
    ...
    spindlekit.errors.UnsupportedError: FMU export: component 'stop' has a nonlinear time-domain force (Cubic) with no C form; ...
    """

    def __init__(self, owner: str, port: "Port", directions: Sequence[str], housing: "Port | None" = None):
        self.owner = owner
        self.port = port
        self.directions = tuple(directions)
        if not self.directions or any(d not in ("x", "y", "z") for d in self.directions):
            raise ParameterError(f"{owner}: a nonlinear force acts in directions from 'x', 'y', 'z', got {directions!r}")
        self.housing = housing

    def force(self, displacement: np.ndarray, velocity: np.ndarray, time: float, speed_rpm: float) -> np.ndarray:
        """Force on ``port`` beyond the linear stamp, N, one value per direction.

        ``displacement`` and ``velocity`` are those of ``port`` relative to
        ``housing`` (m, m/s), one value per direction.
        """
        raise NotImplementedError(f"{self.owner}: NonlinearForce.force is not defined")

    def kernel_form(self) -> Mapping[str, Any] | None:
        """A form the compiled kernel evaluates natively (``{"law": "hertzian", ...}``), or ``None``."""
        return None

    def c_form(self) -> Mapping[str, Any] | None:
        """A form the FMU's C model evaluates, or ``None`` (the export then refuses the force)."""
        return None

    def require_c_form(self, what: str) -> Mapping[str, Any]:
        """The C form, or an :class:`~spindlekit.errors.UnsupportedError` naming the component and the role."""
        form = self.c_form()
        if form is None:
            raise UnsupportedError(
                f"{what}: component '{self.owner}' has a nonlinear time-domain force ({type(self).__name__}) with no "
                "C form; the FMU cannot evaluate it (simulate it natively with spindlekit.simulate.milling, or "
                "export a linearised component)"
            )
        return form


@dataclass(frozen=True)
class FeedbackChannel:
    """A sensed displacement fed back as a force: ``F(s) = -H(s) X(s)`` in one direction.

    ``controller`` is any object with ``state_space()`` (continuous
    ``A, B, C, D`` with inputs ``(x, x')``), ``discretise(dt)`` and
    ``stiffness(freqs)`` (see :class:`spindlekit.components.Controller`).

    Examples
    --------
    An actuator feeds back one channel per direction it acts in:

    >>> from spindlekit.components import Actuator, PDController
    >>> magnet = Actuator("magnet", PDController(proportional=1e5), directions=("x", "y"))
    >>> [(ch.owner, ch.port.label, ch.direction) for ch in magnet.feedback_channels()]
    [('magnet', 'magnet.a', 'x'), ('magnet', 'magnet.a', 'y')]
    >>> float(magnet.feedback_channels()[0].controller.stiffness(0.0)[0].real)
    100000.0
    """

    owner: str
    port: "Port"
    direction: str
    controller: Any
    housing: "Port | None" = None
    max_force: float | None = None
