"""Plots and animations of the 2-D toy's traces (matplotlib), for the book.

:func:`push_animation` writes a side-by-side animation of scripted pushes
(an animated GIF: it embeds in a static page, no kernel and no network);
:func:`plot_traces` draws penetration, actuator force and the energy meter
against time.  Metres are drawn as millimetres; the geometry is
:data:`twoport.toy.WALLS`.
"""

from __future__ import annotations

import io
from typing import TYPE_CHECKING, cast

import numpy as np

from .. import _validate as v
from .._optional import require
from .scene import PROXY_RADIUS, PUSH_FACE_X, WALLS
from .trace import Trace

if TYPE_CHECKING:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

require("matplotlib", "twoport.toy.plots", "figures")  # one ImportError naming the extra

__all__ = ["draw_scene", "push_animation", "plot_traces"]

MM = 1e3
_WALL, _DEVICE, _PROXY, _HAND, _COUPLING = "0.45", "C0", "C1", "C2", "C3"


def _check_traces(traces, labels):
    traces = list(traces)
    if not traces or not all(isinstance(t, Trace) for t in traces):
        raise ValueError("traces must be a non-empty sequence of twoport.toy.Trace")
    labels = [str(x) for x in labels] if labels is not None else [t.verdict for t in traces]
    if len(labels) != len(traces):
        raise ValueError(f"labels must have one entry per trace ({len(traces)}), got {len(labels)}")
    return traces, labels


def draw_scene(ax, trace: Trace, k: int, xlim=(-12.0, 4.0), ylim=(-5.0, 5.0)):
    """Draw sample ``k`` of ``trace`` on ``ax``: walls, proxy (ring), device (dot), hand (cross), in
    mm from the block's face.

    Returns the artists that change from frame to frame (for animation).
    """
    from matplotlib.patches import Circle, Polygon

    x0 = PUSH_FACE_X
    for verts in WALLS.values():
        ax.add_patch(
            Polygon([((x - x0) * MM, y * MM) for x, y in verts], closed=True, color=_WALL, zorder=1)
        )
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_aspect("equal")
    ax.set_xlabel("x from the block's face (mm)")
    (coupling,) = ax.plot([], [], color=_COUPLING, lw=1.5, zorder=3)
    (grip,) = ax.plot([], [], color=_HAND, lw=1.0, zorder=3)
    proxy = Circle((0, 0), PROXY_RADIUS * MM, fill=False, lw=2.0, color=_PROXY, zorder=4)
    ax.add_patch(proxy)
    (device,) = ax.plot([], [], "o", color=_DEVICE, ms=7, zorder=5)
    (hand,) = ax.plot([], [], "+", color=_HAND, ms=14, mew=2, zorder=5)
    arts = {"coupling": coupling, "grip": grip, "proxy": proxy, "device": device, "hand": hand}
    _update_scene(arts, trace, k)
    return arts


def _update_scene(arts, tr, k):
    x0 = PUSH_FACE_X
    xd, yd = (tr.x_device[k, 0] - x0) * MM, tr.x_device[k, 1] * MM
    xp, yp = (tr.x_proxy[k, 0] - x0) * MM, tr.x_proxy[k, 1] * MM
    xh, yh = (tr.x_hand[k, 0] - x0) * MM, tr.x_hand[k, 1] * MM
    arts["coupling"].set_data([xd, xp], [yd, yp])
    arts["grip"].set_data([xh, xd], [yh, yd])
    arts["proxy"].center = (xp, yp)
    arts["device"].set_data([xd], [yd])
    arts["hand"].set_data([xh], [yh])


def push_animation(
    traces,
    path,
    labels=None,
    t0: float = 0.3,
    t1: float = 1.3,
    frame_dt: float = 0.01,
    fps: int = 20,
    dpi: int = 60,
    xlim=(-7.5, 1.0),
    ylim=(-2.5, 2.5),
):
    """Write an animated GIF of ``traces`` side by side: the scene above, the penetration below with
    a moving cursor.

    Frames every ``frame_dt`` s of simulated time from ``t0`` to ``t1``,
    played at ``fps`` frames per second; the scene shows ``xlim``, ``ylim``
    (mm from the block's face).  Returns the path.  An existing file with
    the same bytes is left untouched (modification time included), so that
    re-running the chapter does not make Sphinx re-read its page.
    """
    import matplotlib.pyplot as plt
    from PIL import Image

    from ..figures.output import write_if_changed

    traces, labels = _check_traces(traces, labels)
    fps = v.integer("fps", fps, 1)
    dpi = v.integer("dpi", dpi, 1)
    T = traces[0].scenario.T
    ks = np.arange(int(round(t0 / T)), int(round(t1 / T)) + 1, max(1, int(round(frame_dt / T))))
    if ks[-1] >= min(len(t.t) for t in traces):
        raise ValueError(
            "t1 must be within every trace (the shortest ends at "
            f"{min(t.t[-1] for t in traces):.6g} s)"
        )
    n = len(traces)
    fig, axes = plt.subplots(
        2,
        n,
        figsize=(4.2 * n, 4.6),
        gridspec_kw={"height_ratios": [1.5, 1.0]},
        squeeze=False,
        dpi=dpi,
    )
    scenes, cursors = [], []
    for j, (tr, lab) in enumerate(zip(traces, labels)):
        scenes.append(draw_scene(axes[0, j], tr, ks[0], xlim, ylim))
        axes[0, j].set_title(lab, fontsize=9)
        ax = axes[1, j]
        sel = slice(ks[0], ks[-1] + 1)
        ax.plot(tr.t[sel], tr.penetration[sel] * MM, color=_DEVICE, lw=0.8)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xlim(tr.t[ks[0]], tr.t[ks[-1]])
        ax.set_ylim(-2.0, 1.0)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("penetration (mm)")
        ax.grid(alpha=0.3)
        cursors.append(ax.axvline(tr.t[ks[0]], color="k", lw=1.0))
    fig.tight_layout()
    # Blitting: the axes, walls and curves are drawn once; each frame restores that
    # background and draws only the moving artists (ten times faster than redrawing
    # the whole figure per frame, which is what matplotlib's FuncAnimation does).
    moving = [(axes[0, j], a) for j, sc in enumerate(scenes) for a in sc.values()]
    moving += [(axes[1, j], c) for j, c in enumerate(cursors)]
    for _, artist in moving:
        artist.set_animated(True)
    # the blitting and buffer calls are the Agg canvas's (every raster backend derives from it;
    # the stubs type fig.canvas as the base class, which has neither)
    canvas = cast("FigureCanvasAgg", fig.canvas)
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    frames = []
    try:
        for k in ks:
            canvas.restore_region(background)
            for tr, sc, cur in zip(traces, scenes, cursors):
                _update_scene(sc, tr, k)
                cur.set_xdata([tr.t[k], tr.t[k]])
            for ax, artist in moving:
                ax.draw_artist(artist)
            frames.append(
                Image.frombuffer(
                    "RGBA",
                    canvas.get_width_height(),
                    bytes(canvas.buffer_rgba()),
                    "raw",
                    "RGBA",
                    0,
                    1,
                )
            )
    finally:
        plt.close(fig)
    buffer = io.BytesIO()
    # As matplotlib's PillowWriter saves: every frame, `duration` ms each, looping.
    frames[0].save(
        buffer,
        format="GIF",
        save_all=True,
        append_images=frames[1:],
        duration=int(1000 / fps),
        loop=0,
    )
    write_if_changed(path, buffer.getvalue())
    return path


def plot_traces(traces, labels=None, t0: float = 0.0, t1: float | None = None):
    """Penetration (mm), actuator force ``F_d`` along x (N) and the energy meter (mJ) of ``traces``
    against time.

    One column per trace; returns the figure.
    """
    import matplotlib.pyplot as plt

    traces, labels = _check_traces(traces, labels)
    n = len(traces)
    fig, axes = plt.subplots(3, n, figsize=(4.2 * n, 6.5), sharex="col", squeeze=False)
    for j, (tr, lab) in enumerate(zip(traces, labels)):
        te = tr.t[-1] if t1 is None else t1
        sel = (tr.t >= t0) & (tr.t <= te)
        a = axes[:, j]
        a[0].plot(tr.t[sel], tr.penetration[sel] * MM, color=_DEVICE, lw=0.8, label="device")
        a[0].plot(
            tr.t[sel],
            (tr.x_proxy[sel, 0] - (PUSH_FACE_X - PROXY_RADIUS)) * MM,
            "--",
            color=_PROXY,
            lw=0.8,
            label="proxy",
        )
        a[0].axhline(0.0, color="k", lw=0.8)
        a[0].set_ylim(-2.0, 1.0)
        a[0].set_title(lab, fontsize=9)
        a[1].plot(tr.t[sel], tr.F_device[sel, 0], color=_COUPLING, lw=0.8)
        F_max = tr.scenario.F_max
        for y in (-F_max, F_max):
            a[1].axhline(y, color="0.5", lw=0.8, ls=":")
        a[2].plot(tr.t[sel], tr.energy[sel] * 1e3, color="C4", lw=1.0)
        a[2].axhline(0.0, color="k", lw=0.8)
        a[2].set_xlabel("t (s)")
        for ax in a:
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("penetration (mm)")
    axes[0, 0].legend(fontsize=8, loc="lower right")
    axes[1, 0].set_ylabel("$F_d$ along x (N)")
    axes[2, 0].set_ylabel("energy meter (mJ)")
    fig.tight_layout()
    return fig
