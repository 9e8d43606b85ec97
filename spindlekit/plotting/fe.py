"""Figures: FRFs, mode shapes, Campbell diagrams."""

from __future__ import annotations

from typing import TYPE_CHECKING, Sequence

import numpy as np

from spindlekit import checks
from spindlekit.errors import UnsupportedError

if TYPE_CHECKING:  # pragma: no cover
    from spindlekit.fe.model import Campbell, FEModel
    from spindlekit.results.frf import FRF


def _axes(ax, n: int = 1, figsize=(7, 4.5)):
    import matplotlib.pyplot as plt

    if ax is not None:
        return ax
    fig, axes = plt.subplots(n, 1, figsize=figsize, sharex=True, squeeze=False)
    return list(axes[:, 0]) if n > 1 else axes[0, 0]


#: The kinds of FRF figure :func:`plot_frf` draws.
FRF_KINDS = ("magnitude", "real-imag", "bode", "nyquist")

def plot_frf(frf: "FRF", kind: str = "magnitude", ax=None, **style):
    """Plot one FRF pair: ``magnitude`` (log), ``real-imag``, ``bode`` or ``nyquist``."""
    checks.choice("FRF.plot", "kind", kind, FRF_KINDS)
    h = frf if frf.is_pair else frf.pair(0, 0)
    label = style.pop("label", h.label or f"{h.output} / {h.input}")
    if kind == "magnitude":
        ax = _axes(ax)
        ax.semilogy(h.freqs, np.abs(h.values), label=label, **style)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"|H| ({h.units})")
        ax.grid(True, which="both", alpha=0.3)
        return ax
    if kind == "real-imag":
        axes = _axes(ax, 2, (7, 6)) if ax is None else ax
        axes[0].plot(h.freqs, h.values.real, label=label, **style)
        axes[1].plot(h.freqs, h.values.imag, label=label, **style)
        axes[0].set_ylabel(f"Re H ({h.units})")
        axes[1].set_ylabel(f"Im H ({h.units})")
        axes[1].set_xlabel("frequency (Hz)")
        for a in axes:
            a.grid(True, alpha=0.3)
        return axes
    if kind == "bode":
        axes = _axes(ax, 2, (7, 6)) if ax is None else ax
        axes[0].semilogy(h.freqs, np.abs(h.values), label=label, **style)
        axes[1].plot(h.freqs, np.degrees(np.angle(h.values)), label=label, **style)
        axes[0].set_ylabel(f"|H| ({h.units})")
        axes[1].set_ylabel("phase (deg)")
        axes[1].set_xlabel("frequency (Hz)")
        for a in axes:
            a.grid(True, alpha=0.3)
        return axes
    ax = _axes(ax, 1, (5, 5))  # nyquist
    ax.plot(h.values.real, h.values.imag, label=label, **style)
    ax.set_xlabel(f"Re H ({h.units})")
    ax.set_ylabel(f"Im H ({h.units})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    return ax


def plot_mode_shapes(fe: "FEModel", n: int = 6, ax=None):
    """Deflected shapes (x-z plane translations) of the ``n`` lowest modes along the axis."""
    if fe.mesh is None:
        raise UnsupportedError("plot_mode_shapes: parameter 'fe' has no mesh; mode shapes need a model built from an "
                               "assembly")
    modes = fe.modes(n)
    ax = _axes(ax, 1, (8, 4.5))
    z = fe.mesh.node_z
    x_dofs = fe.mesh.node_dof[:, 0]
    y_dofs = fe.mesh.node_dof[:, 1]
    for r in range(len(modes)):
        if modes.whirl[r] == "y":  # at rest the y modes repeat the x ones
            continue
        shape = modes.shapes[:, r]
        u = shape[x_dofs] if np.abs(shape[x_dofs]).max() >= np.abs(shape[y_dofs]).max() else shape[y_dofs]
        # rotate the complex shape so that its largest entry is real
        k = int(np.argmax(np.abs(u)))
        u = (u * np.exp(-1j * np.angle(u[k]))).real
        u = u / np.abs(u).max()
        ax.plot(z * 1e3, u, marker=".", label=f"{modes.natural_frequencies[r]:.0f} Hz ({modes.whirl[r]})")
    ax.set_xlabel("z (mm)")
    ax.set_ylabel("normalised deflection")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.legend(fontsize=8)
    ax.grid(True, alpha=0.3)
    return ax


def plot_campbell(campbell: "Campbell", ax=None, orders: Sequence[float] = (1.0,)):
    """Campbell diagram: natural frequencies against speed, forward solid, backward dashed."""
    ax = _axes(ax)
    speeds = campbell.speeds_rpm
    for k in range(campbell.frequencies.shape[1]):
        whirl = [w[k] if k < len(w) else "" for w in campbell.whirl]
        style = "--" if whirl.count("backward") > len(whirl) / 2 else "-"
        ax.plot(speeds, campbell.frequencies[:, k], style, label=f"mode {k + 1} ({whirl[-1]})")
    for order in orders:
        ax.plot(speeds, order * speeds / 60.0, "k:", lw=1, label=f"{order:g}x speed")
    ax.set_xlabel("spindle speed (rpm)")
    ax.set_ylabel("natural frequency (Hz)")
    ax.legend(fontsize=7, ncol=3, loc="upper left", bbox_to_anchor=(0.0, -0.15))
    ax.grid(True, alpha=0.3)
    return ax
