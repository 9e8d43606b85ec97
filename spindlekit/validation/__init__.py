"""Validation: the solid-of-revolution cross-check of the beam model and the validation report.

:func:`solid_modes` (needs ``pip install 'spindlekit[solid]'``) computes an
assembly's bending modes from 3-D elasticity for comparison with its beam
model; :mod:`spindlekit.validation.report` writes the validation page of the
documentation (thesis cases, closed forms, external references).
"""

from spindlekit.validation.solid import SolidModel, beam_modes, solid_modes

__all__ = ["SolidModel", "beam_modes", "solid_modes"]
