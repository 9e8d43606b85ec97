"""Value types of results: frequency responses, their units, modal models. They import no analysis."""

from spindlekit.results.frf import FRF, Peak, receptance_units
from spindlekit.results.modal import ModalModel
from spindlekit.results.tool_tip import ToolTipModes

__all__ = ["FRF", "ModalModel", "Peak", "ToolTipModes", "receptance_units"]
