"""Progress bars (tqdm) for the long calls of the command line: :class:`spindlekit.progress.ProgressBar`."""

from __future__ import annotations

from spindlekit.progress import ProgressBar

__all__ = ["ProgressBar"]
