"""Active control: an actuator applying a control force at a port, and its controllers.

A :class:`Controller` is a linear single-input law from the displacement
``x`` sensed at the actuator's port to the force it applies there,

    F(s) = -H(s) X(s),

``H`` being the controller's dynamic stiffness (N/m). It is given as a
continuous state-space system with inputs ``(x, x')`` and output ``F``:

    z' = A z + B [x, x'],    F = C z + D [x, x'],

so that the frequency domain uses ``H(s) = -(C (sI - A)^-1 B + D) [1, s]^T``
(:meth:`Controller.stiffness`, for closed-loop receptances) and the time
domain its exact zero-order-hold discretisation (:meth:`Controller.discretise`).
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np
import scipy.linalg as sla

from spindlekit import checks
from spindlekit.model.component import Component
from spindlekit.model.roles import FeedbackChannel


class Controller:
    """A linear feedback law from the sensed displacement (and velocity) to the control force.

    Subclasses define :meth:`state_space`.

    Examples
    --------
    A law of one's own: a pure spring ``F = -k x`` (no states; ``D = [-k, 0]``),
    whose dynamic stiffness is ``k`` at every frequency, as that of a PD
    controller without derivative gain:

    >>> import numpy as np
    >>> from spindlekit.components import Controller, PDController
    >>> class Spring(Controller):
    ...     def __init__(self, k):
    ...         self.k = k
    ...     def state_space(self):
    ...         return np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), np.array([[-self.k, 0.0]])
    >>> Spring(5e6).stiffness([0.0, 800.0]).real
    array([5000000., 5000000.])
    >>> bool(np.allclose(Spring(5e6).stiffness(800.0), PDController(proportional=5e6).stiffness(800.0)))
    True
    """

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Continuous ``(A, B, C, D)``: ``A`` (n, n), ``B`` (n, 2), ``C`` (1, n), ``D`` (1, 2); inputs ``(x, x')``."""
        raise NotImplementedError

    def stiffness(self, freqs: np.ndarray | float) -> np.ndarray:
        """Dynamic stiffness ``H(i 2 pi f)`` of the law ``F = -H X``, N/m, at frequencies in Hz."""
        s = 2j * np.pi * np.atleast_1d(np.asarray(freqs, dtype=float))
        a, b, c, d = self.state_space()
        g = np.broadcast_to(d.astype(complex), (s.size,) + d.shape).copy()
        if a.size:
            # one batched solve of (s I - A) X = B over all lines
            resolvent = s[:, None, None] * np.eye(a.shape[0]) - a
            g += c @ np.linalg.solve(resolvent, np.broadcast_to(b, (s.size,) + b.shape))
        return -(g[:, 0, 0] + g[:, 0, 1] * s)

    def c_form(self) -> dict | None:
        """The law in the form the FMU's C model runs (``None``: it has none; the export refuses it)."""
        return None

    def discretise(self, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Zero-order-hold discretisation for a step ``dt`` s: ``z_{n+1} = Ad z_n + Bd u_n``, ``F_n = C z_n + D u_n``."""
        a, b, c, d = self.state_space()
        n = a.shape[0]
        if n == 0:
            return a, b, c, d
        block = np.zeros((n + 2, n + 2))
        block[:n, :n] = a
        block[:n, n:] = b
        e = sla.expm(block * dt)
        return e[:n, :n], e[:n, n:], c, d


class PDController(Controller):
    """Proportional-derivative control: ``F = -(k_p x + k_d x')``.

    Parameters
    ----------
    proportional
        ``k_p``, N/m (a positive value adds stiffness).
    derivative
        ``k_d``, N s/m (a positive value adds damping).
    derivative_cutoff_hz
        Corner frequency of a first-order low-pass on the velocity, Hz, as a
        real derivative path has; ``None`` for the ideal PD law. With it,
        ``H(s) = k_p + k_d s w_c / (s + w_c)``.

    Examples
    --------
    The ideal law's dynamic stiffness is ``k_p + i w k_d``:

    >>> import numpy as np
    >>> from spindlekit.components import PDController
    >>> law = PDController(proportional=2e6, derivative=3000.0)
    >>> h = law.stiffness(1000.0)[0]
    >>> print(f"{h.real:.4g} N/m, {h.imag / (2 * np.pi * 1000.0):.4g} N s/m")
    2e+06 N/m, 3000 N s/m
    """

    def __init__(self, proportional: float = 0.0, derivative: float = 0.0, derivative_cutoff_hz: float | None = None):
        owner = "PDController"
        self.proportional = checks.finite(owner, "proportional", proportional)
        self.derivative = checks.finite(owner, "derivative", derivative)
        self.derivative_cutoff_hz = (None if derivative_cutoff_hz is None
                                     else checks.positive(owner, "derivative_cutoff_hz", derivative_cutoff_hz))

    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        kp, kd = self.proportional, self.derivative
        if self.derivative_cutoff_hz is None:
            return np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((1, 0)), np.array([[-kp, -kd]])
        wc = 2.0 * math.pi * self.derivative_cutoff_hz
        return np.array([[-wc]]), np.array([[0.0, wc]]), np.array([[-kd]]), np.array([[-kp, 0.0]])

    def c_form(self) -> dict:
        return {"law": "pd", "proportional": self.proportional, "derivative": self.derivative,
                "derivative_cutoff_hz": self.derivative_cutoff_hz or 0.0}

    def __repr__(self) -> str:
        cut = "" if self.derivative_cutoff_hz is None else f", derivative_cutoff_hz={self.derivative_cutoff_hz:g}"
        return f"PDController(proportional={self.proportional:g}, derivative={self.derivative:g}{cut})"


class Actuator(Component):
    """A force actuator (e.g. electromagnetic, thesis sec. 5.3) between a port and its housing.

    In every direction it senses the displacement of ``a`` relative to
    ``housing`` (ground when unconnected) and applies the controller's force
    on ``a``, the reaction on ``housing``. It adds no passive stiffness or
    mass to the structure.

    Parameters
    ----------
    name
        Component name.
    controller
        The feedback law, one independent copy per direction.
    directions
        Directions it acts in, from ``"x"``, ``"y"``, ``"z"``.
    max_force
        Force limit of the actuator, N (``None``: unlimited).

    Ports
    -----
    a : where the force acts and the displacement is sensed; must be connected
    housing : the stationary side; ground when left unconnected

    Examples
    --------
    Proportional control at the tip of a clamped tool adds ``k_p`` to its
    static stiffness (the FE model leaves the actuator out; the closed loop
    adds it):

    >>> import spindlekit as sk
    >>> from spindlekit.components import Actuator, BeamSegment, Clamp, PDController
    >>> from spindlekit.design import closed_loop_frf
    >>> asm = sk.Assembly("tool")
    >>> tool = BeamSegment("tool", 0.1, 0.012, elements=10)
    >>> collet = asm.connect(Clamp("collet").a, tool.a)
    >>> asm.tool_tip = tool.b
    >>> passive = asm.fe().static_stiffness(tool.b)
    >>> magnet = asm.connect(Actuator("magnet", PDController(proportional=1e5)).a, tool.b)
    >>> h = closed_loop_frf(asm, [0.0])                    # x and y at the tool tip, at 0 Hz
    >>> print(f"{1 / h.values[0, 0, 0].real - passive:.1f} N/m")
    100000.0 N/m
    """

    kind = "Actuator"
    symbol = "actuator"

    def __init__(self, name: str, controller: Controller, directions: Sequence[str] = ("x", "y"),
                 max_force: float | None = None):
        super().__init__(name)
        o = self.owner
        self.controller = checks.instance(o, "controller", controller, Controller, "a Controller (e.g. PDController)")
        self.directions = checks.directions(o, "directions", directions, ("x", "y", "z"))
        self.max_force = None if max_force is None else checks.positive(o, "max_force", max_force)
        self.a = self._port("a", required=True)
        self.housing = self._port("housing")

    def parameters(self) -> dict[str, Any]:
        return {"name": self.name, "controller": self.controller, "directions": self.directions,
                "max_force": self.max_force}

    def feedback_channels(self) -> list[FeedbackChannel]:
        return [FeedbackChannel(self.name, self.a, d, self.controller, self.housing, self.max_force)
                for d in self.directions]
