"""Lowest modes and Campbell diagram of large FE models: the sparse shift-invert eigensolver against the dense one.

Run: ``PYTHONPATH=.:benchmarks python benchmarks/fe_modes.py``. The reference
spindle meshed finer and finer (``maxmill(element_length=...)``: about 200,
1000 and 2000 elements, up to 7164 DOFs, gyroscopic, hysteretic damping):

- ``fe.modes(6)`` at rest and at 15000 rpm, and a Campbell diagram of the 8
  lowest modes over 16 speeds (0-30000 rpm), by the sparse eigensolver
  (``method="auto"`` picks it above 400 DOFs per system);
- the baseline in the same run, the dense state-space eigen-decomposition
  (``method="dense"``, all modes) on the sizes it can do, and the largest
  relative difference of the eigenvalues both find;
- the peak memory (tracemalloc) of building the model and finding its modes,
  which grows linearly with the size (the dense path needs ``(4n)^2`` complex
  numbers for a system of ``n`` DOFs: 3.3 GB at 7164 DOFs).

Targets (2-core machine): 2000 elements, 6 modes < 1 s; Campbell over 16 speeds < 5 s; memory linear in the size.
"""

from __future__ import annotations

import os
import time
import tracemalloc

import numpy as np

from spindlekit.assemblies import maxmill
from timing import best_of

SIZES = {"200 elements": 0.002, "1000 elements": 0.0004, "2000 elements": 0.0002}
DENSE_UP_TO = 0.002  # element lengths at or above this get the dense baseline too
SPEEDS = np.linspace(0.0, 30000.0, 16)


def machine() -> str:
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return f"{os.cpu_count()} cores, load average {load:.1f} when started"


def peak_memory(element_length: float) -> float:
    tracemalloc.start()
    fe = maxmill(element_length=element_length).fe(speed_rpm=15000.0)
    fe.modes(6)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 1e6


def main() -> None:
    print(f"machine: {machine()}")
    for label, length in SIZES.items():
        asm = maxmill(element_length=length)
        fe = asm.fe()
        spinning = fe.at_speed(15000.0)
        elements = sum(z.size - 1 for _, z in fe.mesh.beam_nodes.values())
        rest = best_of(lambda: fe.at_speed(0.0).modes(6), repeats=3)
        speed = best_of(lambda: fe.at_speed(15000.0).modes(6), repeats=3)
        start = time.perf_counter()
        campbell = fe.campbell(SPEEDS, n_modes=8)
        campbell_time = time.perf_counter() - start
        print(f"\n{label}: {elements} elements, {fe.n_dofs} DOFs")
        print(f"  modes(6) at rest, sparse          {rest:8.3f} s   (target < 1 s at 2000 elements)")
        print(f"  modes(6) at 15000 rpm, sparse     {speed:8.3f} s")
        print(f"  Campbell, 8 modes x 16 speeds     {campbell_time:8.3f} s   (target < 5 s at 2000 elements)")
        print(f"  peak memory, build + modes        {peak_memory(length):8.1f} MB")
        print(f"  first modes at 15000 rpm: {np.round(spinning.modes(4).natural_frequencies, 2)} Hz; "
              f"whirl at 30000 rpm {campbell.whirl[-1][:4]}")
        if length >= DENSE_UP_TO:
            start = time.perf_counter()
            dense = spinning.modes(6, method="dense")
            dense_time = time.perf_counter() - start
            sparse = spinning.modes(6)
            error = np.max(np.abs(sparse.eigenvalues - dense.eigenvalues) / np.abs(dense.eigenvalues))
            print(f"  baseline: dense state-space eig    {dense_time:8.3f} s   ratio {dense_time / speed:6.1f}x; "
                  f"eigenvalues agree to {error:.1e}")


if __name__ == "__main__":
    main()
