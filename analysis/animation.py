"""Animation of the grains (coloured by transport mode) and the bed profile over one wave cycle.

GIF through matplotlib's PillowWriter (Pillow is a matplotlib dependency). The cycle is the last
whole wave period of snapshots in the sediment file (or all snapshots if shorter), thinned to at most
``animation_frames`` frames.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
import numpy as np  # noqa: E402

from .figures import MODE_COLOURS  # noqa: E402
from .transport import MODE_NAMES, trailing_periods  # noqa: E402


def last_cycle_indices(times, period, max_frames):
    """Indices of the snapshots in the last period (t_end − T, t_end], at most ``max_frames``."""
    t = np.asarray(times)
    idx = np.flatnonzero(trailing_periods(t, t[-1], 1, period))
    if idx.size < 2:
        idx = np.arange(t.size)
    if idx.size > max_frames:
        idx = idx[np.round(np.linspace(0, idx.size - 1, max_frames)).astype(int)]
    return idx


def write_cycle_gif(frames, L, period, path, title="", fps=6):
    """``frames``: list of dict(t, x, z, mode, x_bins, zb) → GIF at ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 3))
    colours = np.array(MODE_COLOURS)
    f0 = frames[0]
    zmin = min(np.nanmin(f["z"]) for f in frames)
    zmax = max(np.nanmax(f["z"]) for f in frames)
    sc = ax.scatter(f0["x"] / L, f0["z"] * 100, s=1.0, c=colours[f0["mode"]])
    line, = ax.plot(f0["x_bins"] / L, f0["zb"] * 100, "k-", lw=1)
    txt = ax.text(0.01, 0.9, "", transform=ax.transAxes, fontsize=8)
    ax.set_xlim(np.nanmin(f0["x"]) / L, np.nanmax(f0["x"]) / L)
    ax.set_ylim(zmin * 100 - 0.5, zmax * 100 + 0.5)
    ax.set_xlabel("x/L")
    ax.set_ylabel("z [cm]")
    ax.set_title(f"grains and bed over one wave cycle {title}", fontsize=9)
    for m, name in enumerate(MODE_NAMES):
        ax.scatter([], [], c=MODE_COLOURS[m], s=8, label=name)
    ax.legend(fontsize=6, loc="upper right", ncol=4)
    fig.tight_layout()

    def update(k):
        f = frames[k]
        sc.set_offsets(np.column_stack([f["x"] / L, f["z"] * 100]))
        sc.set_color(colours[f["mode"]])
        line.set_data(f["x_bins"] / L, f["zb"] * 100)
        txt.set_text(f"t = {f['t']:.3f} s = {f['t'] / period:.2f} T")
        return sc, line, txt

    anim = FuncAnimation(fig, update, frames=len(frames), blit=False)
    tmp = path.with_name(path.stem + ".part.gif")
    anim.save(tmp, writer=PillowWriter(fps=fps))
    plt.close(fig)
    tmp.replace(path)
    return str(path)
