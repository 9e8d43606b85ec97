"""Ports: the named connection points of a component."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # pragma: no cover
    from spindlekit.model.component import Component


class Port:
    """A named connection point of a component.

    A port belongs to one component and sits at a fixed ``offset`` along z
    from the component's origin. Its position in an assembly is not stored
    on the port (components may be shared by several assemblies): it is
    read from the assembly's :class:`~spindlekit.model.layout.Layout`,
    ``assembly.layout()[port]``.

    Parameters
    ----------
    component
        The component that owns the port.
    name
        Port name, unique within the component (``a``, ``b``, ``shaft``...).
    offset
        Axial position of the port relative to the component's origin, m.
    required
        Whether the assembly must connect the port (a bearing's shaft side
        must be; a beam end may stay free).

    Examples
    --------
    >>> from spindlekit.components import BeamSegment
    >>> tool = BeamSegment("tool", 0.1, 0.012)
    >>> tool.b, tool.b.label, tool.b.offset
    (<Port tool.b>, 'tool.b', 0.1)
    >>> tool.station(0.04).offset                # a station port, 40 mm from end a
    0.04
    """

    __slots__ = ("component", "name", "offset", "required")

    def __init__(self, component: "Component", name: str, offset: float = 0.0, required: bool = False):
        self.component = component
        self.name = name
        self.offset = float(offset)
        self.required = required

    @property
    def label(self) -> str:
        """``"component.port"``."""
        return f"{self.component.name}.{self.name}"

    def __repr__(self) -> str:
        return f"<Port {self.label}>"
