"""The atlas figure: the true loop's stable region beside the bound's, on the coupling plane."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.artist import Artist
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..atlas import Atlas
from ..design import design_admittance, design_impedance, max_stiffness_coupling
from ..passivity import colgate_schenkel_max_stiffness
from .style import C_BOUND, C_MARK, legend_above, plot_figure, styled

__all__ = ["ATLAS_FILE", "ATLAS_PNG", "atlas_slice", "atlas_plot"]

#: The stored atlas (in figures/, beside its figure) that ``write_all`` draws when it finds it.
ATLAS_FILE = "atlas_impedance.npz"
#: Its figure.
ATLAS_PNG = "atlas_impedance.png"

_C_TRUE = "#1f77b4"  # the true loop's stable region and its boundary
_C_TRUE_FILL = "#cfe2f3"
_C_UNSTABLE_FILL = "#f7dcdc"
_C_CS = "#ff7f0e"


def atlas_slice(atlas: Atlas, index: dict | None = None) -> dict:
    """The coupling plane of ``atlas`` at one point of its other axes.

    ``index`` maps a swept axis name to the position of its value (default 0
    for every axis).  Returns ``{'params': {axis: value}, 'x', 'y', field:
    2-d array (len(x), len(y)) ...}`` where ``x`` is the first coupling axis
    (``k_c`` or ``m_c``) and ``y`` is ``b_c``.

    Parameters
    ----------
    atlas : Atlas
        From :func:`twoport.atlas.run_atlas` or :func:`twoport.atlas.load_atlas`.
    index : dict {axis name: int in [0, len(values))}, optional
        Position on each swept axis; default 0 on every axis.

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        If ``index`` names an axis that is not swept or a position outside its range (the
        message names it).
    """
    spec = atlas.spec
    index = {} if index is None else dict(index)
    plane = spec.names[-2:]
    unknown = set(index) - set(spec.names[:-2])
    if unknown:
        raise ValueError(
            f"index names axes {sorted(unknown)}; the swept axes are {spec.names[:-2]}"
        )
    sel, params = [], {}
    for name, values in spec.axes[:-2]:
        i = index.get(name, 0)
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)) or not 0 <= i < len(values):
            raise ValueError(
                f"index[{name!r}] must be an integer in [0, {len(values) - 1}], got {i!r}"
            )
        sel.append(int(i))
        params[name] = values[i]
    out = {
        "params": params,
        "x": np.array(spec.values(plane[0])),
        "y": np.array(spec.values(plane[1])),
    }
    for f, a in atlas.data.items():
        out[f] = a[tuple(sel)]
    return out


def _impedance_bound(m, b, T, b_c_hi, n):
    """(b_c, k_c_min, k_c_max) of (12) on (0, b_c_hi]; NaN where no k_c is admissible."""
    b_cs = np.linspace(b_c_hi / n, b_c_hi, n)
    lo, hi = np.full(n, np.nan), np.full(n, np.nan)
    for i, bc in enumerate(b_cs):
        d = design_impedance(m, b, T, bc)
        if d.feasible:
            lo[i], hi[i] = d.k_c_min, d.k_c_max
    return b_cs, lo, hi


@styled
def atlas_plot(atlas: Atlas, index: dict | None = None, n: int = 300) -> Figure:
    """The true loop's region of stable couplings (from an atlas) beside the bound's.

    Parameters
    ----------
    atlas : Atlas
        From :func:`twoport.atlas.run_atlas` or :func:`twoport.atlas.load_atlas`.
    index : dict, optional
        Position on each swept axis (:func:`atlas_slice`); default the first value.
    n : int >= 2
        Points of the bound's boundary curve.

    Returns
    -------
    matplotlib.figure.Figure
        Impedance display: the plane (``b_c``, ``k_c``); shaded blue where
        the least stable termination found is stable (``radius < 1``, the
        contour interpolated between the atlas's cells), red where it is
        not; the region where the bound (12) holds (``k_c_min <= k_c <=
        k_c_max`` of :func:`twoport.design_impedance`), its stiffest
        coupling, and Colgate and Schenkel's passivity line ``k_c = 2 (b -
        b_c)/T`` (:func:`twoport.colgate_schenkel_max_stiffness`; a wall
        rendered from the sampled *position*, passive below the line).
        Admittance display: the plane (``m_c``, ``b_c``) with the bound
        (21)'s interval of :func:`twoport.design_admittance` for each ``m_c``.
        The column's width (:data:`twoport.figures.COLUMN_PX`), legend above the axes.
    """
    s = atlas_slice(atlas, index)
    p, x, y = s["params"], s["x"], s["y"]
    if len(x) < 2 or len(y) < 2:
        raise ValueError("the atlas's coupling plane needs at least 2 values on each axis")
    imp = atlas.spec.display == "impedance"
    fig = plot_figure(height_px=720)
    ax = fig.add_subplot()
    # the true loop: cells on (x, y); drawn with b_c horizontal for the impedance display
    radius = s["radius"]
    if imp:
        X, Y, R = y, x / 1e3, radius  # R[i, j] at (k_c[i], b_c[j]): rows are the vertical axis
    else:
        X, Y, R = x, y, radius.T
    finite = np.isfinite(X).all()
    if not finite:
        raise ValueError("the atlas's m_c axis holds inf (a pure damper): it cannot be plotted")
    ax.contourf(X, Y, R, levels=[0.0, 1.0, np.inf], colors=[_C_TRUE_FILL, _C_UNSTABLE_FILL])
    cs = ax.contour(X, Y, R, levels=[1.0], colors=[_C_TRUE], linewidths=2.0)
    cs.set_gid("true_boundary")
    handles: list[Artist] = [
        Patch(
            facecolor=_C_TRUE_FILL,
            edgecolor=_C_TRUE,
            label="true loop stable for every termination found",
        ),
        Patch(facecolor=_C_UNSTABLE_FILL, label="true loop unstable for some termination"),
    ]
    if imp:
        m, b, T = p["m"], p["b"], p["T"]
        b_cs, lo, hi = _impedance_bound(m, b, T, float(y[-1]), n)
        ok = np.isfinite(hi)
        # one closed outline: the upper edge out, the lower edge back (closing where the
        # admissible interval shrinks to nothing, near b_c = 11.09 b)
        edge_x = np.concatenate([[0.0], b_cs[ok], b_cs[ok][::-1], [0.0]])
        edge_y = np.concatenate([[0.0], hi[ok], lo[ok][::-1], [0.0]]) / 1e3
        ax.fill(edge_x, edge_y, facecolor="none", edgecolor=C_BOUND, hatch="///", lw=1.8)
        ax.plot(b_cs, hi / 1e3, color=C_BOUND, lw=0.0, gid="bound_k_c_max")
        ax.plot(b_cs, lo / 1e3, color=C_BOUND, lw=0.0, gid="bound_k_c_min")
        best = max_stiffness_coupling(m, b, T)
        ax.plot([best.b_c], [best.k_c_max / 1e3], "o", color=C_MARK, ms=6, zorder=5, gid="stiffest")
        B = np.linspace(0.0, min(b, float(y[-1])), 50)
        K = np.array([colgate_schenkel_max_stiffness(b, T, bb) for bb in B])
        ax.plot(B, K / 1e3, color=_C_CS, lw=2.0, ls="--", gid="colgate_schenkel")
        handles += [
            Patch(
                facecolor="none",
                edgecolor=C_BOUND,
                hatch="///",
                label="bound (12) holds (the paper's model)",
            ),
            Line2D([], [], color=C_MARK, marker="o", ls="none", label="stiffest coupling of (12)"),
            Line2D(
                [],
                [],
                color=_C_CS,
                lw=2.0,
                ls="--",
                label="Colgate-Schenkel: position wall passive below",
            ),
        ]
        ax.set_xlabel("coupling damping $b_c$ (N s/m)")
        ax.set_ylabel("coupling stiffness $k_c$ (kN/m)")
        ax.set_xlim(0.0, float(y[-1]))
        ax.set_ylim(0.0, float(x[-1]) / 1e3)
        head = f"$m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T * 1e3:g} ms"
    else:
        m, b, T, K_p, K_i = (p[k] for k in ("m", "b", "T", "K_p", "K_i"))
        m_cs = (
            np.geomspace(float(x[0]), float(x[-1]), n)
            if x[0] > 0
            else np.linspace(float(x[0]), float(x[-1]), n)
        )
        lo, hi = np.full(n, np.nan), np.full(n, np.nan)
        for i, mc in enumerate(m_cs):
            d = design_admittance(m, b, T, K_p, K_i, mc)
            if d.feasible:
                lo[i], hi[i] = d.b_c_min, min(d.b_c_max, float(y[-1]))
        if np.isfinite(lo).any():
            ax.fill_between(
                m_cs, lo, hi, facecolor="none", edgecolor=C_BOUND, hatch="///", linewidth=0.0
            )
            ax.plot(m_cs, lo, color=C_BOUND, lw=1.8, gid="bound_b_c_min")
            handles.append(
                Patch(
                    facecolor="none",
                    edgecolor=C_BOUND,
                    hatch="///",
                    label="bound (21) holds (the paper's model)",
                )
            )
        else:
            handles.append(
                Line2D([], [], color="none", label="bound (21): no finite m_c admissible here")
            )
        ax.set_xlabel("coupling mass $m_c$ (kg)")
        ax.set_ylabel("coupling damping $b_c$ (N s/m)")
        head = (
            f"$m$ = {m:g} kg, $b$ = {b:g}, $K_p$ = {K_p:g}, $K_i$ = {K_i:g}, $T$ = {T * 1e3:g} ms"
        )
    extra = ""
    if p.get("delay"):
        extra = f", delay {p['delay']}"
    legend_above(fig, handles, [h.get_label() for h in handles], title=head + extra)
    if not math.isfinite(float(np.nanmax(radius))):
        raise ValueError("the atlas holds a non-finite radius")
    return fig
