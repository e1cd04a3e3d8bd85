"""The paper's figures and the book's design plots (matplotlib + schemdraw).

Figs. 1-6 of Adams & Hannaford (1998) are redrawn as block diagrams and
mechanical schematics (:mod:`schemdraw` on a matplotlib canvas); four plots
show the design procedures of the paper with numbers computed by the
library:

* :func:`fig1_haptic_simulation`: human operator -- haptic interface -- virtual environment;
* :func:`fig2_benchmark_device`: the benchmark device (3), mass ``m`` and damper ``b``;
* :func:`fig3_impedance_interface`: impedance display (7) + coupling (8);
* :func:`fig4_spring_damper_coupling`: spring ``k_c`` in parallel with damper ``b_c``;
* :func:`fig5_admittance_interface`: admittance display (16) + coupling (17);
* :func:`fig6_mass_damper_coupling`: mass ``m_c`` in series with damper ``b_c``;
* :func:`bound12_plot`: the bound (12) and two spring-damper couplings;
* :func:`bound21_plot`: the bound (21), its limits and the pure-damper coupling;
* :func:`zwidth_plot`: free and rigid impedances of both interfaces;
* :func:`zoh_comparison_plot`: the hold model (5) against a true zero-order hold.

Every function returns a :class:`matplotlib.figure.Figure` that is not
registered with pyplot (nothing to close, no double display in Jupyter).
All of them build their figure inside one fixed matplotlib style
(:func:`style`), and :func:`write_all` saves inside it too, without
metadata, so the PNG files are byte-for-byte reproducible.
"""
from __future__ import annotations

import contextlib
import functools
import io
import math
from pathlib import Path

import matplotlib
import matplotlib.style
import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullFormatter

from . import defaults
from .admittance import Z_cA, bound_21, bound_21_dc_limit, bound_21_nyquist_limit
from .design import design_admittance, max_stiffness_coupling
from .discrete import ZOH, w_grid, z_of_w, zoh_exact
from .impedance import bound_12, coupling_conductance
from .zwidth import admittance_zwidth, impedance_zwidth, zwidth_db

__all__ = [
    "DPI",
    "FILENAMES",
    "style",
    "write_if_changed",
    "fig1_haptic_simulation",
    "fig2_benchmark_device",
    "fig3_impedance_interface",
    "fig4_spring_damper_coupling",
    "fig5_admittance_interface",
    "fig6_mass_damper_coupling",
    "bound12_plot",
    "bound21_plot",
    "zwidth_plot",
    "zoh_comparison_plot",
    "write_all",
]

#: Resolution of every figure (dots per inch), on screen and in the PNG files.
DPI = 150

#: File written by :func:`write_all` for each figure function, in order.
FILENAMES = {
    "fig1_haptic_simulation": "fig1_haptic_simulation.png",
    "fig2_benchmark_device": "fig2_benchmark_device.png",
    "fig3_impedance_interface": "fig3_impedance_interface.png",
    "fig4_spring_damper_coupling": "fig4_spring_damper_coupling.png",
    "fig5_admittance_interface": "fig5_admittance_interface.png",
    "fig6_mass_damper_coupling": "fig6_mass_damper_coupling.png",
    "bound12_plot": "bound12.png",
    "bound21_plot": "bound21.png",
    "zwidth_plot": "zwidth.png",
    "zoh_comparison_plot": "zoh_comparison.png",
}

_RC = {
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "mathtext.fontset": "dejavusans",
    "font.size": 10.0,
    "axes.titlesize": 11.0,
    "axes.labelsize": 10.0,
    "legend.fontsize": 8.5,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.6,
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.facecolor": "white",
    "savefig.edgecolor": "white",
    "savefig.transparent": False,
    "savefig.bbox": None,
    "figure.facecolor": "white",
    "svg.hashsalt": "twoport-haptics",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "path.simplify": True,
    "path.simplify_threshold": 0.111111111111,
    "agg.path.chunksize": 0,
    "text.usetex": False,
    "text.hinting": "force_autohint",
    "text.antialiased": True,
    "lines.antialiased": True,
    "patch.antialiased": True,
    "axes.formatter.use_mathtext": True,
    "axes.prop_cycle": matplotlib.cycler(color=["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#7f7f7f"]),
}

# Colours used consistently across the plots.
_C_BOUND = "black"
_C_STIFF = "#1f77b4"
_C_SOFT = "#2ca02c"
_C_MARK = "#d62728"
_C_IMP = "#1f77b4"
_C_ADM = "#d62728"


@contextlib.contextmanager
def style():
    """Context manager: matplotlib's default style plus the fixed settings of these figures.

    DejaVu Sans text and math (shipped with matplotlib, so no system font
    enters), fixed dpi, a fixed SVG hash salt and path simplification, so
    the same figure renders to the same bytes on every run.

    Yields
    ------
    None
        Inside the block, ``matplotlib.rcParams`` hold the figure style;
        they are restored on exit.
    """
    with matplotlib.style.context("default"), matplotlib.rc_context(_RC):
        yield


def _styled(func):
    """Build the figure of ``func`` inside :func:`style` (keeps name and docstring)."""

    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        with style():
            return func(*args, **kwargs)

    return wrapper


# ============================================================ schematic parts

def _schemdraw():
    """Import schemdraw lazily (an optional dependency, like matplotlib)."""
    import schemdraw
    import schemdraw.elements as elm

    return schemdraw, elm


def _damper_class():
    """A dashpot (viscous damper) as a two-terminal schemdraw element, 1 unit long inside its leads."""
    _, elm = _schemdraw()
    from schemdraw.elements.elements import gap
    from schemdraw.segments import Segment

    class Damper(elm.Element2Term):
        """Dashpot: piston rod from the start, cylinder open towards it, rod to the end."""

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            h = 0.26
            # First segment defines the element's length (0..1) so the leads extend properly.
            self.segments.append(Segment([(0, 0), (0.56, 0), gap, (0.85, 0), (1, 0)]))
            self.segments.append(Segment([(0.56, -0.72 * h), (0.56, 0.72 * h)], lw=2.6))
            self.segments.append(Segment([(0.25, h), (0.85, h), (0.85, -h), (0.25, -h)]))

    return Damper


def _spring_class():
    """A coil spring drawn as a zig-zag, 1 unit long inside its leads."""
    _, elm = _schemdraw()
    from schemdraw.segments import Segment

    class Spring(elm.Element2Term):
        """Zig-zag spring with short straight ends."""

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            n, h, e = 8, 0.2, 0.08
            pts = [(0, 0), (e, 0)]
            step = (1 - 2 * e) / n
            for i in range(n):
                pts.append((e + (i + 0.5) * step, h if i % 2 == 0 else -h))
            pts += [(1 - e, 0), (1, 0)]
            self.segments.append(Segment(pts))

    return Spring


class _Sketch:
    """Thin helper over a :class:`schemdraw.Drawing` with absolute coordinates (drawing units)."""

    inches_per_unit = 0.5

    def __init__(self, fontsize=12.0):
        schemdraw, elm = _schemdraw()
        self.elm = elm
        self.d = schemdraw.Drawing(show=False)
        self.d.config(fontsize=fontsize, font="DejaVu Sans", lw=1.6, margin=0.1, unit=3.0)
        self.fontsize = fontsize

    def line(self, p0, p1, **style):
        return self.d.add(self.elm.Line().at(p0).to(p1).style(**style) if style else self.elm.Line().at(p0).to(p1))

    def arrow(self, p0, p1, label=None, loc="top", ofst=None, fontsize=None, lw=None, width=0.18, length=0.3):
        a = self.elm.Arrow(arrowwidth=width, arrowlength=length).at(p0).to(p1)
        if lw is not None:
            a.linewidth(lw)
        if label is not None:
            a.label(label, loc=loc, ofst=ofst, fontsize=fontsize)
        return self.d.add(a)

    def text(self, xy, s, fontsize=None, halign="center", valign="center", color=None, spacing=1.3):
        """Text at ``xy`` (drawing units); lines of a multi-line ``s`` are spaced ``spacing`` x font size."""
        from schemdraw.segments import SegmentText

        fs = fontsize or self.fontsize
        lines = s.split("\n")
        lh = spacing * fs / 72.0 / self.inches_per_unit
        y0 = xy[1] + 0.5 * (len(lines) - 1) * lh
        e = self.elm.Element().at((0, 0)).theta(0)
        for i, line in enumerate(lines):
            e.segments.append(SegmentText((xy[0], y0 - i * lh), line, align=(halign, valign),
                                          fontsize=fs, color=color, rotation_global=False))
        return self.d.add(e)

    def rect(self, x0, y0, x1, y1, ls="-", fill=None, lw=None, zorder=None):
        r = self.elm.Rect(corner1=(x0, y1), corner2=(x1, y0)).at((0, 0)).theta(0)
        if ls != "-":
            r.linestyle(ls)
        if fill is not None:
            r.fill(fill)
        if lw is not None:
            r.linewidth(lw)
        if zorder is not None:
            r.zorder(zorder)
        return self.d.add(r)

    def box(self, x0, y0, x1, y1, s, ls="-", fontsize=None, fill=None, dy=0.0):
        self.rect(x0, y0, x1, y1, ls=ls, fill=fill)
        if s:
            self.text((0.5 * (x0 + x1), 0.5 * (y0 + y1) + dy), s, fontsize=fontsize)

    def terminal(self, xy):
        return self.d.add(self.elm.Dot(open=True, radius=0.09).at(xy).theta(0))

    def dot(self, xy):
        return self.d.add(self.elm.Dot(radius=0.07).at(xy).theta(0))

    def effort(self, x, y_top, y_bot, s, fontsize=None):
        """Effort (force) across a pair of terminals: + at the top, - at the bottom, the name between."""
        g = self.elm.Gap().at((x, y_top)).to((x, y_bot))
        g.label(["+", s, "\u2212"], fontsize=fontsize or self.fontsize, rotate=False)
        return self.d.add(g)

    def element(self, cls, p0, p1, label=None, loc="top", ofst=None, scale=1.0):
        e = cls().at(p0).to(p1)
        if scale != 1.0:
            e.scale(scale)
        if label is not None:
            e.label(label, loc=loc, ofst=ofst)
        return self.d.add(e)

    def ground(self, x0, x1, y, below=True, n=None, h=0.25):
        """A hatched ground (or wall) line from x0 to x1 at height y."""
        self.line((x0, y), (x1, y), lw=2.2)
        n = n or max(2, int(round((x1 - x0) / 0.3)))
        s = -1.0 if below else 1.0
        for i in range(n):
            xa = x0 + (i + 0.5) * (x1 - x0) / n
            self.line((xa, y), (xa - 0.22, y + s * h), lw=1.0)

    def wall(self, x, y0, y1, right=True, h=0.25):
        """A hatched vertical wall at x from y0 to y1; the hatch is on the right if ``right``."""
        self.line((x, y0), (x, y1), lw=2.2)
        n = max(2, int(round((y1 - y0) / 0.3)))
        s = 1.0 if right else -1.0
        for i in range(n):
            ya = y0 + (i + 0.5) * (y1 - y0) / n
            self.line((x, ya), (x + s * h, ya - 0.22), lw=1.0)

    def figure(self, xlim, ylim):
        """Draw on a new Figure whose axes span exactly ``xlim`` x ``ylim`` (equal aspect)."""
        w = (xlim[1] - xlim[0]) * self.inches_per_unit
        h = (ylim[1] - ylim[0]) * self.inches_per_unit
        fig = Figure(figsize=(round(w, 2), round(h, 2)), dpi=DPI)
        ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
        self.d.draw(canvas=ax, show=False)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()
        return fig


def _port_pair(s, x0, x1, y_top, y_bot, effort, flow, flow_into_right, dots=(), effort_x=None):
    """Two wires from x0 to x1 with an effort label between them and a flow arrow on the top wire."""
    s.line((x0, y_top), (x1, y_top))
    s.line((x0, y_bot), (x1, y_bot))
    xm = 0.5 * (x0 + x1) if effort_x is None else effort_x
    s.effort(xm, y_top - 0.12, y_bot + 0.12, effort)
    half = 0.42
    if flow_into_right:
        s.arrow((xm - half, y_top), (xm + half, y_top), flow, loc="top", ofst=0.05)
    else:
        s.arrow((xm + half, y_top), (xm - half, y_top), flow, loc="top", ofst=0.05)
    for xy in dots:
        s.terminal(xy)


# ================================================================== diagrams

@_styled
def fig1_haptic_simulation() -> Figure:
    """Paper Fig. 1: the components of a haptic simulation.

    The human operator (port variables ``F_h``, ``v_h``) and the virtual
    environment (``F_e``, ``-v_e``) terminate the haptic interface, a
    two-port made of the haptic display and, optionally (dashed), a
    virtual coupling network.  Flows are counted into the two-port at both
    ports, as in the paper's network formalism.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = _Sketch()
    yt, yb = 0.7, -0.7
    s.box(0.0, -1.15, 3.0, 1.15, "Human\noperator")
    _port_pair(s, 3.0, 5.6, yt, yb, "$F_h$", "$v_h$", True, dots=[(5.6, yt), (5.6, yb)])
    # the interface two-port
    s.rect(5.6, -1.75, 13.6, 1.75, lw=2.0)
    s.text((9.6, 1.38), "Haptic interface", fontsize=12)
    s.box(6.2, -0.95, 9.0, 0.95, "Haptic\ndisplay")
    s.box(10.2, -0.95, 13.0, 0.95, "Virtual\ncoupling", ls="--")
    for y in (yt, yb):
        s.line((5.6, y), (6.2, y))
        s.line((9.0, y), (10.2, y))
        s.line((13.0, y), (13.6, y))
    s.text((9.6, -1.38), "(coupling optional)", fontsize=9.5)
    _port_pair(s, 13.6, 16.2, yt, yb, "$F_e$", "$-v_e$", False, dots=[(13.6, yt), (13.6, yb)])
    s.box(16.2, -1.15, 19.2, 1.15, "Virtual\nenvironment")
    return s.figure((-0.25, 19.45), (-2.0, 2.0))


@_styled
def fig2_benchmark_device() -> Figure:
    """Paper Fig. 2: the benchmark device of eq. (3).

    A rigid mass ``m`` sliding on the ground with viscous damping ``b``
    (a dashpot to ground), pushed by the human with ``F_h`` at the contact
    point and by the actuator with ``F_d`` (counted against the motion, as
    in ``m dv_d/dt + b v_d = F_h - F_d``); contact and actuation points move
    together, ``v_h = v_d``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = _Sketch()
    x0, x1, y0, y1 = 3.0, 6.6, 0.45, 2.85  # the mass
    s.rect(x0, y0, x1, y1, fill="#e8eef7", lw=2.0)
    s.text((0.5 * (x0 + x1), 0.5 * (y0 + y1) + 0.25), "$m$", fontsize=18)
    # rollers and ground
    for xc in (x0 + 0.75, x1 - 0.75):
        s.d.add(s.elm.Dot(radius=0.2, open=True).at((xc, 0.2)).theta(0))
    s.ground(0.6, 10.4, 0.0)
    # damper b from the mass to a wall on the right
    yd = 0.95
    s.wall(9.6, 0.0, 2.0, right=True)
    s.element(_damper_class(), (x1, yd), (9.6, yd), label="$b$", loc="top", ofst=0.1, scale=1.4)
    # human force at the contact point, actuator force at the actuation point
    yh = 1.65
    s.arrow((0.6, yh), (x0, yh), "$F_h$", loc="top", ofst=0.05, lw=2.2, width=0.25, length=0.38)
    s.text((x0 - 0.3, yh - 0.4), "contact", fontsize=9.5, halign="right")
    ya = 2.5
    s.arrow((9.0, ya), (x1, ya), "$F_d$", loc="top", ofst=0.05, lw=2.2, width=0.25, length=0.38)
    s.text((x1 + 0.3, ya - 0.4), "actuator", fontsize=9.5, halign="left")
    # velocities
    yv = 3.45
    s.arrow((x0, yv), (x0 + 1.1, yv), "$v_h$", loc="top", ofst=0.02)
    s.arrow((x1 - 1.1, yv), (x1, yv), "$v_d$", loc="top", ofst=0.02)
    s.line((x0, y1 + 0.08), (x0, yv + 0.2), ls=":", lw=1.0)
    s.line((x1, y1 + 0.08), (x1, yv + 0.2), ls=":", lw=1.0)
    s.text((0.5 * (x0 + x1), yv + 0.05), "$v_h = v_d$", fontsize=11)
    return s.figure((0.2, 10.8), (-0.6, 4.3))


def _interface_chain(display_lines, coupling_lines, mid_effort, mid_flow, mid_flow_into_right):
    """Human -- display two-port -- coupling two-port -- environment, shared by Figs. 3 and 5."""
    s = _Sketch(fontsize=12)
    yt, yb = 0.7, -0.7
    s.box(0.0, -1.15, 2.8, 1.15, "Human\noperator")
    _port_pair(s, 2.8, 5.2, yt, yb, "$F_h$", "$v_h$", True, dots=[(5.2, yt), (5.2, yb)])
    s.box(5.2, -1.15, 8.6, 1.15, display_lines)
    _port_pair(s, 8.6, 11.0, yt, yb, mid_effort, mid_flow, mid_flow_into_right,
               dots=[(8.6, yt), (8.6, yb), (11.0, yt), (11.0, yb)])
    s.box(11.0, -1.15, 14.4, 1.15, coupling_lines)
    _port_pair(s, 14.4, 16.8, yt, yb, "$F_e$", "$-v_e$", False, dots=[(14.4, yt), (14.4, yb)])
    s.box(16.8, -1.15, 19.6, 1.15, "Virtual\nenvironment")
    s.rect(4.75, -1.7, 14.85, 1.85, ls="--", lw=1.2)
    s.text((9.8, -1.42), "haptic interface", fontsize=10.5)
    return s.figure((-0.25, 19.85), (-1.95, 2.1))


@_styled
def fig3_impedance_interface() -> Figure:
    """Paper Fig. 3: the haptic interface for the impedance display.

    Human operator -- impedance display, the hybrid two-port (7) with port
    variables ``(F_h, v_h)`` and ``(F_d, -v_d)`` -- virtual coupling
    ``Z_cI`` (8) -- virtual environment ``(F_e, -v_e)``; display and
    coupling together (dashed) are the haptic interface (9).

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _interface_chain("Impedance\ndisplay (7)\n$Z_{d_I}(z),\\ ZOH(z)$",
                            "Virtual\ncoupling (8)\n$Z_{c_I}(z)$",
                            "$F_d$", "$v_d$", True)


@_styled
def fig5_admittance_interface() -> Figure:
    """Paper Fig. 5: the haptic interface for the admittance display.

    Human operator -- admittance display, the alternate hybrid two-port (16)
    with port variables ``(F_h, v_h)`` and ``(F_meas, -v_com)`` -- virtual
    coupling ``Z_cA`` (17) -- virtual environment ``(F_e, -v_e)``; together
    the interface (18).

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _interface_chain("Admittance\ndisplay (16)\n$Z_{d_A}(z),\\ T(z)$",
                            "Virtual\ncoupling (17)\n$Z_{c_A}(z)$",
                            "$F_{meas}$", "$v_{com}$", True)


@_styled
def fig4_spring_damper_coupling() -> Figure:
    """Paper Fig. 4: the virtual coupling of the impedance display.

    A spring ``k_c`` in parallel with a damper ``b_c`` between the device
    (velocity ``v_d``, force ``F_d``) and the virtual environment
    (``v_e``, ``F_e``); the discrete impedance is (8).

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = _Sketch()
    xl, xr = 2.4, 8.0
    ytop, ybot = 1.0, -1.0
    # rigid end bars
    s.line((xl, -1.55), (xl, 1.55), lw=3.0)
    s.line((xr, -1.55), (xr, 1.55), lw=3.0)
    s.element(_spring_class(), (xl, ytop), (xr, ytop), label="$k_c$", loc="top", ofst=0.1, scale=1.8)
    s.element(_damper_class(), (xl, ybot), (xr, ybot), label="$b_c$", loc="bottom", ofst=0.1, scale=1.6)
    # port variables: device on the left, environment on the right
    s.arrow((0.2, 0.0), (xl, 0.0), "$F_d$", loc="top", ofst=0.05)
    s.arrow((xr, 0.0), (10.2, 0.0), "$F_e$", loc="top", ofst=0.05)
    s.arrow((xl - 0.9, 2.05), (xl + 0.2, 2.05), "$v_d$", loc="top", ofst=0.02)
    s.arrow((xr - 0.2, 2.05), (xr + 0.9, 2.05), "$v_e$", loc="top", ofst=0.02)
    s.text((xl, -1.95), "device side", fontsize=9.5)
    s.text((xr, -1.95), "environment side", fontsize=9.5)
    return s.figure((-0.1, 10.5), (-2.4, 2.9))


@_styled
def fig6_mass_damper_coupling() -> Figure:
    """Paper Fig. 6: free-body diagram of the virtual coupling of the admittance display.

    The dual of Fig. 4: a mass ``m_c`` in series with a damper ``b_c``.
    The coupling point moves with the commanded velocity, ``v_com = v_e``;
    of the measured force ``F_meas`` the damper-mass branch takes
    ``Z_cA v_e`` (``Z_cA = 1/(1/b_c + 1/(m_c s))``, discretised in (17))
    and the rest, ``F_e``, acts on the virtual environment.

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = _Sketch()
    xn = 4.2  # the coupling point (a massless bar)
    s.line((xn, -1.6), (xn, 1.5), lw=3.0)
    s.arrow((1.2, 0.9), (xn, 0.9), "$F_{meas}$", loc="top", ofst=0.05)
    s.arrow((xn, 0.9), (7.2, 0.9), "$F_e$", loc="top", ofst=0.05)
    s.text((7.35, 0.9), "to the virtual\nenvironment", fontsize=9.5, halign="left")
    s.text((1.05, 0.9), "from the\ndisplay", fontsize=9.5, halign="right")
    # velocity of the coupling point
    s.arrow((xn - 0.55, 2.1), (xn + 0.75, 2.1), None)
    s.text((xn + 0.95, 2.1), "$v_{com} = v_e$", fontsize=12, halign="left")
    s.line((xn, 1.55), (xn, 2.3), ls=":", lw=1.0)
    # damper in series with the free mass
    yb = -0.9
    xm0, xm1 = 8.0, 9.8
    s.element(_damper_class(), (xn, yb), (xm0, yb), label="$b_c$", loc="bottom", ofst=0.1, scale=1.6)
    s.rect(xm0, yb - 0.75, xm1, yb + 0.75, fill="#e8eef7", lw=2.0)
    s.text((0.5 * (xm0 + xm1), yb), "$m_c$", fontsize=15)
    return s.figure((-0.3, 10.3), (-2.1, 2.8))


# ===================================================================== plots

def _hz(w):
    return np.asarray(w, dtype=float) / (2.0 * math.pi)


def _plot_figure(size=(7.0, 4.2)):
    fig = Figure(figsize=size, dpi=DPI)
    return fig


@_styled
def bound12_plot(m: float, b: float, T: float, n: int = 1200) -> Figure:
    """The design procedure of the impedance display: the bound (12) against two couplings.

    Parameters
    ----------
    m : float
        Device mass (kg), > 0.
    b : float
        Device damping (N s/m), > 0 (``b = 0`` admits no coupling).
    T : float
        Sample period (s), > 0.
    n : int
        Number of frequencies (log grid from ``1e-3 pi/T`` to just below ``pi/T``).

    Returns
    -------
    matplotlib.figure.Figure
        The right-hand side of (12) and ``Re(1/Z_cI)`` of the stiffest
        spring-damper (:func:`twoport.max_stiffness_coupling`, touching the
        bound at the marked worst frequency) and of a softer spring with the
        same damper (the midpoint of the admissible ``k_c`` interval), on
        log axes against frequency in Hz; below, each conductance divided
        by the bound (>= 1 wherever (12) holds).

    Raises
    ------
    ValueError
        For parameters out of range, or when no coupling exists (``b = 0``).
    """
    des = max_stiffness_coupling(m, b, T)
    if not des.feasible:
        raise ValueError(f"no spring-damper coupling satisfies (12): {des.reason}")
    w = w_grid(T, n, w_min=1e-3 * math.pi / T)
    f = _hz(w)
    rhs = bound_12(w, m, b, T)
    k_soft = 0.5 * (des.k_c_min + des.k_c_max)
    g_stiff = coupling_conductance(w, des.k_c_max, des.b_c, T)
    g_soft = coupling_conductance(w, k_soft, des.b_c, T)
    w_star = np.array([des.worst_w])
    r_star = float(bound_12(w_star, m, b, T)[0])

    fig = _plot_figure(size=(7.0, 5.6))
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2.3, 1.0]})
    lab_soft = f"$k_c$ = {k_soft:.4g} N/m (mid-interval), $b_c$ = {des.b_c:.4g} N s/m"
    lab_stiff = f"$k_c$ = {des.k_c_max:.4g} N/m (stiffest), $b_c$ = {des.b_c:.4g} N s/m"
    ax.loglog(f, g_soft, color=_C_SOFT, lw=1.4, label=f"$\\mathrm{{Re}}(1/Z_{{c_I}})$: {lab_soft}", gid="conductance_soft")
    ax.loglog(f, g_stiff, color=_C_STIFF, lw=1.8, label=f"$\\mathrm{{Re}}(1/Z_{{c_I}})$: {lab_stiff}", gid="conductance_stiff")
    ax.loglog(f, rhs, color=_C_BOUND, lw=2.0, ls="--", label="right-hand side of (12)", gid="bound_12")
    f_star = _hz(des.worst_w)
    ax.plot([f_star], [r_star], "o", color=_C_MARK, ms=6, zorder=5, gid="worst_frequency",
            label=f"worst frequency {f_star:.4g} Hz: (12) tight for the stiffest")
    top = 4.0 * max(float(np.max(g_stiff)), float(np.max(rhs)))
    ax.set_ylim(float(rhs[0]) / 3.0, top)
    ax.set_ylabel("conductance (m/(N s))")
    ax.set_title(f"Impedance display, bound (12): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s")
    ax.legend(loc="upper left")
    # lower panel: the ratio of each conductance to the bound (>= 1 where (12) holds)
    ax2.semilogx(f, g_soft / rhs, color=_C_SOFT, lw=1.4, gid="ratio_soft")
    ax2.semilogx(f, g_stiff / rhs, color=_C_STIFF, lw=1.8, gid="ratio_stiff")
    ax2.axhline(1.0, color=_C_BOUND, lw=1.2, ls="--")
    ax2.plot([f_star], [1.0], "o", color=_C_MARK, ms=6, zorder=5)
    ax2.set_ylim(0.8, 2.2)
    ax2.set_ylabel("$\\mathrm{Re}(1/Z_{c_I})$ / bound")
    ax2.set_xlabel("frequency (Hz)")
    for a_ in (ax, ax2):
        a_.axvline(f_star, color=_C_MARK, lw=0.9, ls=":")
        a_.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    ax2.set_xlim(f[0], 0.5 / T * 1.15)
    ax2.text(0.5 / T * 1.04, 2.1, "Nyquist", rotation=90, ha="left", va="top", fontsize=8, color="0.3")
    fig.tight_layout()
    return fig


@_styled
def bound21_plot(m: float, b: float, T: float, K_p: float, K_i: float, n: int = 1200,
                 m_c_example: float | None = 10.0) -> Figure:
    """The design procedure of the admittance display: the bound (21) and the pure-damper coupling.

    Parameters
    ----------
    m, b, T : float
        Device mass (kg, > 0), damping (N s/m, > 0) and sample period (s, > 0).
    K_p, K_i : float
        PI velocity-loop gains (N s/m and N/m, >= 0).
    n : int
        Number of frequencies (log grid from ``1e-4 pi/T`` to just below ``pi/T``).
    m_c_example : float or None
        A finite coupling mass (kg) drawn with the same ``b_c`` to show that
        its ``Re(Z_cA)`` falls below the bound near DC (``None``: omit).  It
        should exceed ``b_c T/2``, else ``Re(Z_cA) < 0`` (a non-passive
        coupling) and the curve is off the logarithmic axis.

    Returns
    -------
    matplotlib.figure.Figure
        The right-hand side of (21) against frequency in Hz, its DC limit
        :func:`twoport.bound_21_dc_limit` (when ``K_i > 0``) and Nyquist
        limit :func:`twoport.bound_21_nyquist_limit`, and ``Re(Z_cA)`` of
        the smallest pure damper (``m_c = inf``) from
        :func:`twoport.design_admittance`.

    Raises
    ------
    ValueError
        For parameters out of range, or when no pure-damper coupling exists
        (unstable PI loop, ``b + K_p - K_i T <= 0``, ...).
    """
    des = design_admittance(m, b, T, K_p, K_i, math.inf)
    if not des.feasible:
        raise ValueError(f"no pure-damper coupling satisfies (21): {des.reason}")
    nyq = bound_21_nyquist_limit(m, b, T, K_p, K_i)
    dc = bound_21_dc_limit(b, T, K_p, K_i) if K_i > 0 else None
    w = w_grid(T, n, w_min=1e-4 * math.pi / T)
    f = _hz(w)
    rhs = bound_21(w, m, b, T, K_p, K_i)
    re_zc = Z_cA(z_of_w(w, T), math.inf, des.b_c_min, T).real
    re_zc_m = None if m_c_example is None else Z_cA(z_of_w(w, T), m_c_example, des.b_c_min, T).real

    fig = _plot_figure(size=(7.0, 5.0))
    ax = fig.add_subplot()
    ax.loglog(f, re_zc, color=_C_ADM, lw=1.8, gid="re_Z_cA",
              label=f"$\\mathrm{{Re}}(Z_{{c_A}})$, pure damper $b_c$ = {des.b_c_min:.4g} N s/m ($m_c = \\infty$)")
    if re_zc_m is not None:
        ax.loglog(f, re_zc_m, color=_C_ADM, lw=1.1, ls="-.", gid="re_Z_cA_finite_mass",
                  label=f"same $b_c$ with $m_c$ = {m_c_example:g} kg: below the bound near DC")
    ax.loglog(f, rhs, color=_C_BOUND, lw=2.0, ls="--", label="right-hand side of (21)", gid="bound_21")
    if dc is not None:
        ax.axhline(dc, color=_C_SOFT, lw=1.0, ls=":", gid="dc_limit_line")
        ax.plot([f[0]], [dc], "s", color=_C_SOFT, ms=6, zorder=5, clip_on=False, gid="dc_limit",
                label=f"DC limit $b^2/(4(b+K_p-K_iT))$ = {dc:.4g} N s/m")
    ax.axhline(nyq, color=_C_MARK, lw=1.0, ls=":", gid="nyquist_limit_line")
    ax.plot([0.5 / T], [nyq], "o", color=_C_MARK, ms=6, zorder=5, clip_on=False, gid="nyquist_limit",
            label=f"Nyquist limit $2m(K_p-K_iT/2)/(bT)$ = {nyq:.4g} N s/m")
    ax.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    lo = min(float(np.min(rhs)), dc if dc is not None else np.inf)
    hi = max(float(np.max(rhs[np.isfinite(rhs)])), nyq, des.b_c_min)
    if re_zc_m is not None:
        hi = max(hi, float(np.max(re_zc_m)))
    ax.set_ylim(lo / 5.0, hi * 5.0)
    ax.set_xlim(f[0], 0.5 / T * 1.15)
    ax.text(0.5 / T / 1.04, lo / 3.0, "Nyquist", rotation=90, ha="right", va="bottom", fontsize=8.5, color="0.3")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("damping (N s/m)")
    ax.set_title(f"Admittance display, bound (21): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s,\n"
                 f"PI loop $K_p$ = {K_p:g} N s/m, $K_i$ = {K_i:g} N/m", fontsize=10.5)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8.2, frameon=False)
    fig.tight_layout()
    return fig


@_styled
def zwidth_plot(m: float, b: float, T: float, K_p: float, K_i: float, n: int = 1200) -> Figure:
    """Z-width of both interfaces with their designed couplings.

    Parameters
    ----------
    m, b, T : float
        Device mass (kg, > 0), damping (N s/m, > 0) and sample period (s, > 0).
    K_p, K_i : float
        PI velocity-loop gains of the admittance display (N s/m and N/m, >= 0).
    n : int
        Number of frequencies (log grid from ``1e-4 pi/T`` to just below ``pi/T``).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, ``|Z_free|`` and ``|Z_rigid|`` (the impedance felt by
        the operator with a free and a rigid virtual environment) against
        frequency in Hz, the band between them shaded: left the impedance
        display with the stiffest spring-damper
        (:func:`twoport.max_stiffness_coupling`), right the admittance
        display with the smallest pure damper
        (:func:`twoport.design_admittance` with ``m_c = inf``).

    Raises
    ------
    ValueError
        For parameters out of range or when either design is infeasible.
    """
    di = max_stiffness_coupling(m, b, T)
    if not di.feasible:
        raise ValueError(f"no spring-damper coupling satisfies (12): {di.reason}")
    da = design_admittance(m, b, T, K_p, K_i, math.inf)
    if not da.feasible:
        raise ValueError(f"no pure-damper coupling satisfies (21): {da.reason}")
    w = w_grid(T, n, w_min=1e-4 * math.pi / T)
    f = _hz(w)
    zi = impedance_zwidth(w, m, b, T, di.k_c_max, di.b_c)
    za = admittance_zwidth(w, m, b, T, K_p, K_i, math.inf, da.b_c_min)
    # Both displays' impedances diverge at Nyquist (the Tustin device's pole at z = -1):
    # scale the y axis on the band below 0.9 of the Nyquist frequency.
    band = f < 0.45 / T
    curves = [np.abs(zi.Z_free), np.abs(zi.Z_rigid), np.abs(za.Z_free), np.abs(za.Z_rigid)]
    lo = min(float(np.min(c[band])) for c in curves)
    hi = max(float(np.max(c[band])) for c in curves)

    fig = _plot_figure(size=(8.0, 4.3))
    axes = fig.subplots(1, 2, sharey=True)
    panels = [
        (axes[0], zi, _C_IMP, "Impedance display + spring-damper",
         f"$k_c$ = {di.k_c_max:.4g} N/m, $b_c$ = {di.b_c:.4g} N s/m"),
        (axes[1], za, _C_ADM, "Admittance display + damper",
         f"$b_c$ = {da.b_c_min:.4g} N s/m, $m_c = \\infty$"),
    ]
    for ax, zw, color, title, coupling in panels:
        zf, zr = np.abs(zw.Z_free), np.abs(zw.Z_rigid)
        ax.fill_between(f, np.minimum(zf, zr), np.maximum(zf, zr), color=color, alpha=0.18, lw=0)
        ax.loglog(f, zr, color=color, lw=1.8, gid="Z_rigid")
        ax.loglog(f, zf, color=color, lw=1.4, ls="--", gid="Z_free")
        span = zwidth_db(zw)
        lo_db, hi_db = (f"{x:.3g}".replace("-", "\u2212") for x in (np.min(span), np.max(span)))
        ax.text(0.94, 0.96, f"$|Z_{{rigid}}/Z_{{free}}|$ from {lo_db} to {hi_db} dB",
                transform=ax.transAxes, fontsize=8.5, ha="right", va="top",
                bbox={"facecolor": "white", "edgecolor": "0.8", "pad": 2.5})
        ax.set_xlim(f[0], 0.5 / T)
        ax.set_ylim(lo / 3.0, hi * 3.0)
        ax.set_title(f"{title}\n{coupling}", fontsize=9.5)
        ax.set_xlabel("frequency (Hz)")
        ax.yaxis.set_minor_locator(LogLocator(subs=np.arange(2, 10), numticks=100))
        ax.yaxis.set_minor_formatter(NullFormatter())
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Line2D([], [], color="0.25", lw=1.8), Line2D([], [], color="0.25", lw=1.4, ls="--"),
               Patch(facecolor="0.25", alpha=0.18)]
    fig.legend(handles, ["$|Z_{rigid}|$: rigid environment", "$|Z_{free}|$: free environment",
                         "Z-width (between the two)"], loc="lower center", ncol=3, fontsize=8.5, frameon=False)
    axes[0].set_ylabel("impedance felt by the operator (N s/m)")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    return fig


@_styled
def zoh_comparison_plot(T: float, n: int = 600) -> Figure:
    """The zero-order-hold model (5) against the true hold on ``(0, pi/T)``.

    Parameters
    ----------
    T : float
        Sample period (s), > 0.
    n : int
        Number of frequencies (linear grid, :func:`twoport.w_grid`).

    Returns
    -------
    matplotlib.figure.Figure
        Magnitude (top) and phase (bottom, degrees) against frequency in
        Hz of ``ZOH(z) = (z + 1)/(2 z)`` and of
        :func:`twoport.zoh_exact`: the same linear phase ``-w T/2``, but
        magnitude ``cos(w T/2)`` (0 at Nyquist) instead of
        ``sin(w T/2)/(w T/2)`` (``2/pi`` at Nyquist).

    Raises
    ------
    ValueError
        For ``T`` out of range.
    """
    w = w_grid(T, n, spacing="linear")
    f = _hz(w)
    h5 = ZOH(z_of_w(w, T))
    hx = zoh_exact(w, T)

    fig = _plot_figure(size=(7.0, 5.0))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    ax1.plot(f, np.abs(hx), color=_C_BOUND, lw=2.4, alpha=0.35, label="true zero-order hold", gid="zoh_exact_magnitude")
    ax1.plot(f, np.abs(h5), color=_C_STIFF, lw=1.6, ls="--", label="approximation (5), $(z+1)/(2z)$", gid="zoh5_magnitude")
    ax1.set_ylabel("magnitude")
    ax1.set_ylim(0.0, 1.05)
    ax1.legend(loc="lower left")
    ax2.plot(f, np.degrees(np.unwrap(np.angle(hx))), color=_C_BOUND, lw=2.4, alpha=0.35, gid="zoh_exact_phase",
             label="true zero-order hold")
    ax2.plot(f, np.degrees(np.unwrap(np.angle(h5))), color=_C_STIFF, lw=1.6, ls="--", gid="zoh5_phase",
             label="approximation (5)")
    ax2.set_ylabel("phase (degrees)")
    ax2.set_ylim(-95.0, 5.0)
    ax2.set_yticks([-90, -60, -30, 0])
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_xlim(0.0, 0.5 / T)
    ax2.legend(loc="lower left")
    ax1.set_title(f"Zero-order hold, $T$ = {T:g} s (Nyquist {0.5 / T:g} Hz)")
    fig.tight_layout()
    return fig


# ================================================================ write_all

def write_if_changed(path, data: bytes) -> bool:
    """Write ``data`` to ``path`` unless the file already holds exactly these bytes.

    An unchanged file keeps its modification time: Sphinx re-reads every page
    whose images are newer than its last read, so rewriting identical
    figures would turn a no-change rebuild of the book into a partial one.
    Returns whether the file was written.
    """
    path = Path(path)
    if path.is_file() and path.read_bytes() == data:
        return False
    path.write_bytes(data)
    return True


def _all_figures():
    """(file name, figure builder) for every figure, with the parameters of :mod:`twoport.defaults`."""
    imp = defaults.IMPEDANCE
    adm = defaults.ADMITTANCE
    return [
        (FILENAMES["fig1_haptic_simulation"], fig1_haptic_simulation),
        (FILENAMES["fig2_benchmark_device"], fig2_benchmark_device),
        (FILENAMES["fig3_impedance_interface"], fig3_impedance_interface),
        (FILENAMES["fig4_spring_damper_coupling"], fig4_spring_damper_coupling),
        (FILENAMES["fig5_admittance_interface"], fig5_admittance_interface),
        (FILENAMES["fig6_mass_damper_coupling"], fig6_mass_damper_coupling),
        (FILENAMES["bound12_plot"], lambda: bound12_plot(imp["m"], imp["b"], imp["T"])),
        (FILENAMES["bound21_plot"], lambda: bound21_plot(adm["m"], adm["b"], adm["T"], adm["K_p"], adm["K_i"])),
        (FILENAMES["zwidth_plot"], lambda: zwidth_plot(adm["m"], adm["b"], adm["T"], adm["K_p"], adm["K_i"])),
        (FILENAMES["zoh_comparison_plot"], lambda: zoh_comparison_plot(imp["T"])),
    ]


def write_all(out_dir) -> list[Path]:
    """Render every figure with the default parameters and save it as PNG in ``out_dir``.

    Parameters
    ----------
    out_dir : str or path-like
        Directory to write into (created if missing).

    Returns
    -------
    list of pathlib.Path
        The ten files, in the order of :data:`FILENAMES`.

    Notes
    -----
    A file whose bytes would not change is left untouched
    (:func:`write_if_changed`).  The output is deterministic: same library,
    same bytes.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, build in _all_figures():
        with style():
            fig = build()
            buffer = io.BytesIO()
            fig.savefig(buffer, format="png", dpi=DPI, metadata={"Software": None})
        fig.clf()
        path = out / name
        write_if_changed(path, buffer.getvalue())
        paths.append(path)
    return paths
