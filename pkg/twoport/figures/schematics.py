"""The paper's Figs. 1-6 redrawn as block diagrams and mechanical schematics (schemdraw on a
matplotlib canvas)."""

from __future__ import annotations

from matplotlib.figure import Figure

from .._optional import require
from .style import COLUMN_PX, DPI, TEXT_PX, TICK_PX, pt, styled

__all__ = [
    "fig1_haptic_simulation",
    "fig2_benchmark_device",
    "fig3_impedance_interface",
    "fig4_spring_damper_coupling",
    "fig5_admittance_interface",
    "fig6_mass_damper_coupling",
]


def _schemdraw():
    """Import schemdraw lazily (an optional dependency, like matplotlib)."""
    return (
        require("schemdraw", "twoport.figures", "figures"),
        require("schemdraw.elements", "twoport.figures", "figures"),
    )


def _damper_class():
    """A dashpot (viscous damper): a two-terminal schemdraw element, 1 unit long between leads."""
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
    """Thin helper over a :class:`schemdraw.Drawing` with absolute coordinates (drawing units).

    The drawing spans ``xlim`` x ``ylim`` and is scaled to the column's width
    (:data:`COLUMN_PX`), so that one drawing unit is ``COLUMN_PX / (xlim span)`` pixels; text
    sizes are given in pixels (``size``), as a reader sees them, and do not scale with the
    drawing: a layout must leave each label its room at that size.
    """

    def __init__(self, xlim, ylim, size=TEXT_PX):
        schemdraw, elm = _schemdraw()
        self.elm = elm
        self.xlim, self.ylim = xlim, ylim
        self.px_per_unit = COLUMN_PX / (xlim[1] - xlim[0])
        self.size = size
        self.d = schemdraw.Drawing(show=False)
        self.d.config(fontsize=pt(size), font="DejaVu Sans", lw=1.8, margin=0.1, unit=3.0)

    def line(self, p0, p1, **style):
        return self.d.add(
            self.elm.Line().at(p0).to(p1).style(**style) if style else self.elm.Line().at(p0).to(p1)
        )

    def arrow(
        self,
        p0,
        p1,
        label=None,
        loc="top",
        ofst=None,
        size=None,
        lw=None,
        width=0.18,
        length=0.3,
    ):
        a = self.elm.Arrow(arrowwidth=width, arrowlength=length).at(p0).to(p1)
        if lw is not None:
            a.linewidth(lw)
        if label is not None:
            a.label(label, loc=loc, ofst=ofst, fontsize=pt(size or self.size))
        return self.d.add(a)

    def text(self, xy, s, size=None, halign="center", valign="center", color=None, spacing=1.25):
        """Text of ``size`` pixels at ``xy`` (drawing units); lines of a multi-line ``s`` are
        spaced ``spacing`` x the size."""
        from schemdraw.segments import SegmentText

        size = size or self.size
        fs = pt(size)
        lines = s.split("\n")
        lh = spacing * size / self.px_per_unit
        y0 = xy[1] + 0.5 * (len(lines) - 1) * lh
        e = self.elm.Element().at((0, 0)).theta(0)
        for i, line in enumerate(lines):
            e.segments.append(
                SegmentText(
                    (xy[0], y0 - i * lh),
                    line,
                    align=(halign, valign),
                    fontsize=fs,
                    color=color,
                    rotation_global=False,
                )
            )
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

    def box(self, x0, y0, x1, y1, s, ls="-", size=None, fill=None, dy=0.0):
        self.rect(x0, y0, x1, y1, ls=ls, fill=fill)
        if s:
            self.text((0.5 * (x0 + x1), 0.5 * (y0 + y1) + dy), s, size=size)

    def terminal(self, xy):
        return self.d.add(self.elm.Dot(open=True, radius=self.dot_radius).at(xy).theta(0))

    def dot(self, xy):
        return self.d.add(self.elm.Dot(radius=0.07).at(xy).theta(0))

    def effort(self, x, y_top, y_bot, s, size=None):
        """Effort (force) across a pair of terminals: + at the top, - at the bottom, the name
        between."""
        g = self.elm.Gap().at((x, y_top)).to((x, y_bot))
        g.label(["+", s, "\u2212"], fontsize=pt(size or self.size), rotate=False)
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

    @property
    def dot_radius(self):
        """Radius of a terminal (drawing units): 4 pixels."""
        return 4.0 / self.px_per_unit

    def figure(self):
        """Draw on a new Figure whose axes span exactly ``xlim`` x ``ylim`` (equal aspect),
        :data:`COLUMN_PX` pixels wide."""
        (x0, x1), (y0, y1) = self.xlim, self.ylim
        h = round((y1 - y0) * self.px_per_unit / DPI, 2)
        fig = Figure(figsize=(COLUMN_PX / DPI, h), dpi=DPI)
        ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
        self.d.draw(canvas=ax, show=False)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_axis_off()
        return fig


def _port_pair(s, x0, x1, y_top, y_bot, effort, flow, flow_into_right, dots=(), effort_x=None):
    """Two wires from x0 to x1, an effort label between them and a flow arrow on the top wire."""
    s.line((x0, y_top), (x1, y_top))
    s.line((x0, y_bot), (x1, y_bot))
    xm = 0.5 * (x0 + x1) if effort_x is None else effort_x
    s.effort(xm, y_top - 0.12, y_bot + 0.12, effort)
    half = 18.0 / s.px_per_unit  # a 36 px arrow; its head 10 x 14 px
    head = dict(width=10.0 / s.px_per_unit, length=14.0 / s.px_per_unit)
    if flow_into_right:
        s.arrow((xm - half, y_top), (xm + half, y_top), flow, loc="top", ofst=0.05, **head)
    else:
        s.arrow((xm + half, y_top), (xm - half, y_top), flow, loc="top", ofst=0.05, **head)
    for xy in dots:
        s.terminal(xy)


# ================================================================== diagrams


@styled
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
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig1_haptic_simulation
    >>> fig = fig1_haptic_simulation()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    # 20 drawing units over the column: 33 px a unit, room for 16 px labels in every box
    s = _Sketch((-0.1, 19.9), (-2.75, 2.75))
    yt, yb = 1.15, -1.15
    s.box(0.0, -1.6, 2.5, 1.6, "Human\noperator")
    _port_pair(s, 2.5, 4.6, yt, yb, "$F_h$", "$v_h$", True, dots=[(4.6, yt), (4.6, yb)])
    # the interface two-port
    s.rect(4.6, -2.6, 14.0, 2.6, lw=2.2)
    s.text((9.3, 2.05), "Haptic interface", size=TEXT_PX + 1.0)
    s.box(5.1, -1.5, 8.1, 1.5, "Haptic\ndisplay")
    s.box(10.5, -1.5, 13.5, 1.5, "Virtual\ncoupling", ls="--")
    for y in (yt, yb):
        s.line((4.6, y), (5.1, y))
        s.line((8.1, y), (10.5, y))
        s.line((13.5, y), (14.0, y))
    s.text((9.3, -2.05), "(coupling optional)", size=TICK_PX)
    _port_pair(s, 14.0, 16.1, yt, yb, "$F_e$", "$-v_e$", False, dots=[(14.0, yt), (14.0, yb)])
    s.box(16.1, -1.6, 19.8, 1.6, "Virtual\nenvironment")
    return s.figure()


@styled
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
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig2_benchmark_device
    >>> fig = fig2_benchmark_device()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    s = _Sketch((0.2, 10.8), (-0.6, 4.3), size=20.0)
    x0, x1, y0, y1 = 3.0, 6.6, 0.45, 2.85  # the mass
    s.rect(x0, y0, x1, y1, fill="#e8eef7", lw=2.0)
    s.text((0.5 * (x0 + x1), 0.5 * (y0 + y1) + 0.25), "$m$", size=30.0)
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
    s.text((x0 - 0.3, yh - 0.4), "contact", size=TEXT_PX, halign="right")
    ya = 2.5
    s.arrow((9.0, ya), (x1, ya), "$F_d$", loc="top", ofst=0.05, lw=2.2, width=0.25, length=0.38)
    s.text((x1 + 0.3, ya - 0.4), "actuator", size=TEXT_PX, halign="left")
    # velocities
    yv = 3.45
    s.arrow((x0, yv), (x0 + 1.1, yv), "$v_h$", loc="top", ofst=0.02)
    s.arrow((x1 - 1.1, yv), (x1, yv), "$v_d$", loc="top", ofst=0.02)
    s.line((x0, y1 + 0.08), (x0, yv + 0.2), ls=":", lw=1.0)
    s.line((x1, y1 + 0.08), (x1, yv + 0.2), ls=":", lw=1.0)
    s.text((0.5 * (x0 + x1), yv + 0.05), "$v_h = v_d$", size=18.0)
    return s.figure()


def _interface_chain(display_lines, coupling_lines, mid_effort, mid_flow, mid_flow_into_right):
    """Human -- display two-port -- coupling two-port -- environment, shared by Figs. 3 and 5."""
    # the layout of Fig. 1 (33 px a unit): each box is wider than its longest 16 px line
    s = _Sketch((-0.1, 19.9), (-2.65, 2.5))
    yt, yb = 1.15, -1.15
    s.box(0.0, -1.6, 2.5, 1.6, "Human\noperator")
    _port_pair(s, 2.5, 4.6, yt, yb, "$F_h$", "$v_h$", True, dots=[(4.6, yt), (4.6, yb)])
    s.box(4.6, -1.6, 8.5, 1.6, display_lines)
    _port_pair(
        s,
        8.5,
        10.5,
        yt,
        yb,
        mid_effort,
        mid_flow,
        mid_flow_into_right,
        dots=[(8.5, yt), (8.5, yb), (10.5, yt), (10.5, yb)],
    )
    s.box(10.5, -1.6, 14.0, 1.6, coupling_lines)
    _port_pair(s, 14.0, 16.1, yt, yb, "$F_e$", "$-v_e$", False, dots=[(14.0, yt), (14.0, yb)])
    s.box(16.1, -1.6, 19.8, 1.6, "Virtual\nenvironment")
    s.rect(4.15, -2.5, 14.45, 2.25, ls="--", lw=1.4)
    s.text((9.3, -2.05), "haptic interface", size=TEXT_PX)
    return s.figure()


@styled
def fig3_impedance_interface() -> Figure:
    """Paper Fig. 3: the haptic interface for the impedance display.

    Human operator -- impedance display, the hybrid two-port (7) with port
    variables ``(F_h, v_h)`` and ``(F_d, -v_d)`` -- virtual coupling
    ``Z_cI`` (8) -- virtual environment ``(F_e, -v_e)``; display and
    coupling together (dashed) are the haptic interface (9).

    Returns
    -------
    matplotlib.figure.Figure
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig3_impedance_interface
    >>> fig = fig3_impedance_interface()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    return _interface_chain(
        "Impedance\ndisplay (7)\n$Z_{d_I}(z),\\ ZOH(z)$",
        "Virtual\ncoupling (8)\n$Z_{c_I}(z)$",
        "$F_d$",
        "$v_d$",
        True,
    )


@styled
def fig5_admittance_interface() -> Figure:
    """Paper Fig. 5: the haptic interface for the admittance display.

    Human operator -- admittance display, the alternate hybrid two-port (16)
    with port variables ``(F_h, v_h)`` and ``(F_meas, -v_com)`` -- virtual
    coupling ``Z_cA`` (17) -- virtual environment ``(F_e, -v_e)``; together
    the interface (18).

    Returns
    -------
    matplotlib.figure.Figure
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig5_admittance_interface
    >>> fig = fig5_admittance_interface()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    return _interface_chain(
        "Admittance\ndisplay (16)\n$Z_{d_A}(z),\\ T(z)$",
        "Virtual\ncoupling (17)\n$Z_{c_A}(z)$",
        "$F_{meas}$",
        "$v_{com}$",
        True,
    )


@styled
def fig4_spring_damper_coupling() -> Figure:
    """Paper Fig. 4: the virtual coupling of the impedance display.

    A spring ``k_c`` in parallel with a damper ``b_c`` between the device
    (velocity ``v_d``, force ``F_d``) and the virtual environment
    (``v_e``, ``F_e``); the discrete impedance is (8).

    Returns
    -------
    matplotlib.figure.Figure
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig4_spring_damper_coupling
    >>> fig = fig4_spring_damper_coupling()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    s = _Sketch((-0.1, 10.5), (-2.4, 2.9), size=20.0)
    xl, xr = 2.4, 8.0
    ytop, ybot = 1.0, -1.0
    # rigid end bars
    s.line((xl, -1.55), (xl, 1.55), lw=3.0)
    s.line((xr, -1.55), (xr, 1.55), lw=3.0)
    s.element(
        _spring_class(), (xl, ytop), (xr, ytop), label="$k_c$", loc="top", ofst=0.1, scale=1.8
    )
    s.element(
        _damper_class(), (xl, ybot), (xr, ybot), label="$b_c$", loc="bottom", ofst=0.1, scale=1.6
    )
    # port variables: device on the left, environment on the right
    s.arrow((0.2, 0.0), (xl, 0.0), "$F_d$", loc="top", ofst=0.05)
    s.arrow((xr, 0.0), (10.2, 0.0), "$F_e$", loc="top", ofst=0.05)
    s.arrow((xl - 0.9, 2.05), (xl + 0.2, 2.05), "$v_d$", loc="top", ofst=0.02)
    s.arrow((xr - 0.2, 2.05), (xr + 0.9, 2.05), "$v_e$", loc="top", ofst=0.02)
    s.text((xl, -1.95), "device side", size=TEXT_PX)
    s.text((xr, -1.95), "environment side", size=TEXT_PX)
    return s.figure()


@styled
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
        :data:`~twoport.figures.COLUMN_PX` pixels wide at most.

    Examples
    --------
    >>> from twoport.figures import COLUMN_PX, fig6_mass_damper_coupling
    >>> fig = fig6_mass_damper_coupling()
    >>> bool(fig.get_figwidth() * fig.dpi <= COLUMN_PX)
    True
    """
    s = _Sketch((-0.3, 10.3), (-2.1, 2.8), size=20.0)
    xn = 4.2  # the coupling point (a massless bar)
    s.line((xn, -1.6), (xn, 1.5), lw=3.0)
    s.arrow((1.2, 0.9), (xn, 0.9), "$F_{meas}$", loc="top", ofst=0.05)
    s.arrow((xn, 0.9), (7.2, 0.9), "$F_e$", loc="top", ofst=0.05)
    s.text((7.35, 0.9), "to the virtual\nenvironment", size=TEXT_PX, halign="left")
    s.text((1.05, 0.9), "from the\ndisplay", size=TEXT_PX, halign="right")
    # velocity of the coupling point
    s.arrow((xn - 0.55, 2.1), (xn + 0.75, 2.1), None)
    s.text((xn + 0.95, 2.1), "$v_{com} = v_e$", size=20.0, halign="left")
    s.line((xn, 1.55), (xn, 2.3), ls=":", lw=1.0)
    # damper in series with the free mass
    yb = -0.9
    xm0, xm1 = 8.0, 9.8
    s.element(
        _damper_class(), (xn, yb), (xm0, yb), label="$b_c$", loc="bottom", ofst=0.1, scale=1.6
    )
    s.rect(xm0, yb - 0.75, xm1, yb + 0.75, fill="#e8eef7", lw=2.0)
    s.text((0.5 * (xm0 + xm1), yb), "$m_c$", size=26.0)
    return s.figure()
