"""The solid-of-revolution cross-check: its cost and accuracy against the mesh size, beside the beam model.

Run: ``python benchmarks/solid.py`` (needs scikit-fem). For the reference
spindle (``maxmill()``) and the thesis drill spindle with its rings meshed,
prints per element size the number of triangles and DOFs, the time of
``solid_modes`` (mesh, assembly, eigen-solution), the first three bending
frequencies and their change from the finest mesh; and the time of the beam
model's modes measured in the same run (the baseline) with the ratio.

Target on the 2-core reference machine: the default size (4 mm) within 2 % of
the finest mesh (0.5 % for the reference spindle) in under 3 s of CPU, so that
the cross-check fits in CI.
"""

from __future__ import annotations

import numpy as np

from spindlekit.assemblies import drill_spindle, maxmill
from spindlekit.validation import SolidModel, beam_modes
from timing import best_times

SIZES = (0.008, 0.004, 0.002, 0.001)


def study(label: str, asm, rings: str) -> None:
    beam_wall, _ = best_times(lambda: beam_modes(asm, 6), 3)
    rows = []
    for size in SIZES:
        model = SolidModel(asm, size, rings=rings)
        wall, cpu = best_times(lambda: SolidModel(asm, size, rings=rings).frequencies(6), 1)
        rows.append((size, model.n_triangles, wall, cpu, model.frequencies(6)[::2]))
    finest = rows[-1][4]
    print(f"{label}: beam model {beam_wall * 1e3:.1f} ms, frequencies {np.round(beam_modes(asm, 6)[::2], 1)} Hz")
    print(f"  {'size mm':>8} {'triangles':>9} {'wall s':>7} {'cpu s':>7} {'ratio to beam':>13}  frequencies Hz "
          "(change from the finest mesh)")
    for size, triangles, wall, cpu, freqs in rows:
        change = ", ".join(f"{f:.1f} ({100 * (f / g - 1):+.3f} %)" for f, g in zip(freqs, finest))
        print(f"  {size * 1e3:8.1f} {triangles:9d} {wall:7.2f} {cpu:7.2f} {wall / beam_wall:13.0f}  {change}")


if __name__ == "__main__":
    study("maxmill()", maxmill(), "springs")
    study("drill_spindle(True, variant='thesis', bearings='rings'), rings meshed",
          drill_spindle(True, variant="thesis", bearings="rings"), "solid")
