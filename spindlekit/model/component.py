"""The component protocol: what a component can tell the model builders.

Every model builder (the FE assembler and mesher, the receptance-coupling
partitioner, the time-domain lowering, the FMU export, the geometry plot)
asks a component what it does through the hooks below and never looks at
its class. A component defined outside the library takes part in every
model by overriding the hooks of the roles it plays; the defaults say
"this component does not play that role".

==========================  ============================================  ==========================
role                        hook                                          built-in examples
==========================  ============================================  ==========================
FE matrices                 :meth:`stamp`, :meth:`internal_dofs`          all structural components
speed dependence            :attr:`speed_dependent` (``stamp`` reads      bearings with ``speeds_rpm``
                            ``builder.speed_rpm``)
meshed continuum            :meth:`continuum`                             ``BeamSegment``, ``Shaft``
support                     :meth:`grounds`                               ``Clamp``, ``Bearing``
constraint                  :meth:`constraints`                           ``Clamp``
joint of a connection       :attr:`fit_length`, :meth:`joint_impedance`   ``JointSpring``
mass (RCSA check)           :attr:`carries_mass`                          beams, disks, absorbers
closed-form receptance      :meth:`closed_form`                           ``BeamSegment``, ``Shaft``
own (measured) receptance   :attr:`measured`, :meth:`own_receptance`,     ``MeasuredReceptance``
                            :meth:`own_lines`
reduction masters           :meth:`reduction_masters`                     ``Bearing``
nonlinear time-domain force :meth:`nonlinear_forces`                      Hertzian ``Bearing``
feedback                    :meth:`feedback_channels`                     ``Actuator``
geometry plot               :attr:`symbol`                                all
==========================  ============================================  ==========================

The C form for the FMU is part of the objects the time-domain hooks return
(:meth:`NonlinearForce.c_form <spindlekit.model.roles.NonlinearForce.c_form>`,
a controller's ``c_form()``); where there is none, the export refuses with
an error that names the component and the role.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Collection, Sequence

from spindlekit import checks
from spindlekit.errors import ParameterError
from spindlekit.model.ports import Port

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from spindlekit.model.layout import Layout
    from spindlekit.model.roles import Continuum, FeedbackChannel, NonlinearForce


class Component:
    """Base class of every component: a name, parameters, ports and the role hooks.

    Subclasses validate their parameters at construction, create their ports
    with :meth:`_port`, and override the hooks of the roles they play.
    :meth:`parameters` returns the constructor arguments, so that
    :meth:`replace` can rebuild a component with some of them changed (the
    basis of parameter sweeps and assembly variants).

    Parameters
    ----------
    name
        Component name, unique within an assembly; no ``.`` (it separates
        component and port in ``"component.port"``).

    Examples
    --------
    A component of one's own, a steady rest (a radial spring to ground): it
    plays two roles, FE matrices and support, and works wherever the
    built-in ones do. On a clamped tool the springs add up:

    >>> import numpy as np
    >>> import spindlekit as sk
    >>> from spindlekit.components import BeamSegment, Clamp
    >>> class Steady(sk.Component):
    ...     def __init__(self, name, stiffness):
    ...         super().__init__(name)
    ...         self.stiffness = stiffness
    ...         self.a = self._port("a", required=True)
    ...     def parameters(self):
    ...         return {"name": self.name, "stiffness": self.stiffness}
    ...     def grounds(self, connected):
    ...         return True
    ...     def stamp(self, builder):
    ...         builder.spring(self.a, None, ["x", "y"], stiffness=np.full(2, self.stiffness))
    >>> asm = sk.Assembly("tool on a steady")
    >>> tool = BeamSegment("tool", 0.1, 0.012, elements=10)
    >>> collet = asm.connect(Clamp("collet").a, tool.a)
    >>> alone = asm.fe().static_stiffness(tool.b)
    >>> rest = asm.connect(Steady("rest", 2e5).a, tool.b)
    >>> print(f"{asm.fe().static_stiffness(tool.b) - alone:.1f} N/m")
    200000.0 N/m
    >>> Steady("rest", 2e5).replace(stiffness=3e5)
    Steady('rest', stiffness=300000.0)
    """

    #: How messages name the kind of component; by default the class name.
    kind = "Component"
    #: What the geometry plot draws: ``"support"``, ``"spring"``, ``"mass"``,
    #: ``"actuator"``, ``"constraint"``, ``"measured"``, ``"process"`` or ``None``
    #: (a continuum is drawn from its section).
    symbol: str | None = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if "kind" not in cls.__dict__:
            cls.kind = cls.__name__

    def __init__(self, name: str):
        self.name = checks.name(self.kind, name)
        self.ports: dict[str, Port] = {}

    @property
    def owner(self) -> str:
        """How error messages refer to this component."""
        return f"{self.kind} '{self.name}'"

    def _port(self, name: str, offset: float = 0.0, required: bool = False) -> Port:
        port = Port(self, name, offset, required)
        self.ports[name] = port
        return port

    # parameters -------------------------------------------------------------
    def parameters(self) -> dict[str, Any]:
        """Constructor arguments of this component."""
        raise NotImplementedError(f"{self.owner}: parameters() is not defined, so it cannot be copied or varied")

    def replace(self, **changes: Any) -> "Component":
        """A new component of the same type with some parameters changed."""
        unknown = set(changes) - set(self.parameters())
        if unknown:
            raise ParameterError(f"{self.owner}: unknown parameter(s) {sorted(unknown)}")
        return type(self)(**{**self.parameters(), **changes})

    # FE ----------------------------------------------------------------------
    #: Whether :meth:`stamp` depends on ``builder.speed_rpm`` (the FE model
    #: then re-stamps the component at every speed it is evaluated at).
    speed_dependent = False

    def internal_dofs(self) -> tuple[str, ...]:
        """Directions of DOFs the component adds of its own (an absorber's mass)."""
        return ()

    def stamp(self, builder) -> None:
        """Add this component's contribution to the FE matrices (see :class:`spindlekit.fe.builder.MatrixBuilder`)."""

    def continuum(self) -> "Continuum | None":
        """The body the mesher cuts into beam elements, or ``None`` for a lumped component.

        A continuum has ports ``a`` (at 0) and ``b`` (at its length) and
        stamps its elements on the nodes ``builder.beam_mesh(self)`` gives.
        """
        return None

    # supports and constraints --------------------------------------------------
    def grounds(self, connected: Collection[Port]) -> bool:
        """Whether the component ties the structure to ground, given the ports the assembly connects."""
        return False

    def constraints(self) -> Sequence[tuple[Port, str]]:
        """``(port, direction)`` DOFs held exactly at zero (a clamp): they get no DOF at all."""
        return ()

    # joints -------------------------------------------------------------------
    #: Length of the fit over which the joint acts when it joins an overlap, m (0: a point joint).
    fit_length = 0.0

    def joint_impedance(self, omega: "np.ndarray") -> "tuple[np.ndarray, np.ndarray] | None":
        """As a point joint: complex dynamic stiffness in translation and rotation at ``omega`` (rad/s).

        Receptance coupling uses it to couple across a cut joint; ``None``
        means the component cannot be used as a point joint there.
        """
        return None

    # receptance coupling -------------------------------------------------------
    #: Whether the component has mass or inertia (a substructure of springs only cannot be coupled).
    carries_mass = False

    def closed_form(self, start: float, end: float) -> "list[tuple[float, Any]] | None":
        """The stretch ``[start, end]`` (m from end ``a``) of a continuum as uniform pieces in closed form.

        A list of ``(length, BeamSection)`` rear to front
        (:class:`spindlekit.rcsa.closed_form.BeamSection`), or ``None`` when
        no closed form represents the component exactly as its FE stamp does
        (receptance coupling then uses its FE model).
        """
        return None

    #: Whether the component brings its own receptances (:meth:`own_receptance`) rather than a model.
    measured = False

    def own_receptance(self, freqs: "np.ndarray") -> "tuple[np.ndarray, np.ndarray] | None":
        """Receptances known without a model (measured), at the component's single port.

        ``(x, y)``: the ``(n, 2, 2)`` receptances ``[[h, l], [n, p]]`` of the
        two bending planes on the lines ``freqs`` (Hz), for a component whose
        :attr:`measured` is true; ``None`` when the component is modelled
        instead. Connections to such a component are always cut in receptance
        coupling.
        """
        return None

    def own_lines(self) -> "np.ndarray | None":
        """The frequency lines (Hz) :meth:`own_receptance` is known on without interpolation (a measurement's
        lines), which receptance coupling uses when it is given none; ``None`` for a modelled component or
        receptances known at any line."""
        return None

    # time domain -----------------------------------------------------------------
    def reduction_masters(self) -> Sequence[tuple[Port, str]]:
        """``(port, direction)`` DOFs a reduced model keeps exactly (where a support acts)."""
        return ()

    def nonlinear_forces(self, layout: "Layout", speed_rpm: float) -> Sequence["NonlinearForce"]:
        """Force laws the time-domain simulation evaluates at every step, at a spindle speed (rpm).

        See :class:`~spindlekit.model.roles.NonlinearForce`; ``layout`` tells
        where things are (``layout.shaft_diameter(port)``, say).
        """
        return ()

    def feedback_channels(self) -> Sequence["FeedbackChannel"]:
        """Displacements fed back as forces through controllers (see :class:`~spindlekit.model.roles.FeedbackChannel`)."""
        return ()

    def __repr__(self) -> str:
        try:
            args = ", ".join(f"{k}={v!r}" for k, v in self.parameters().items() if k != "name")
        except NotImplementedError:
            args = "..."
        return f"{type(self).__name__}({self.name!r}, {args})"
