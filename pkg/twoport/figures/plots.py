"""Plots that run the paper's design procedures with numbers computed by the library."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullFormatter

from ..admittance import Z_cA, bound_21, bound_21_dc_limit, bound_21_nyquist_limit
from ..design import design_admittance, design_impedance, max_stiffness_coupling
from ..discrete import ZOH, w_grid, z_of_w, zoh_exact
from ..impedance import bound_12, coupling_conductance
from ..zwidth import admittance_zwidth, impedance_zwidth, zwidth_db
from .style import (
    C_ADM,
    C_BOUND,
    C_IMP,
    C_MARK,
    C_SOFT,
    C_STIFF,
    TICK_PX,
    hz,
    legend_above,
    plot_figure,
    pt,
    styled,
)

__all__ = ["bound12_plot", "bound21_plot", "zwidth_plot", "zoh_comparison_plot"]


# Two more colours, for the couplings the two design plots add to the designed one.
C_ALT = "#ff7f0e"
C_BAD = "#9467bd"


def _nyquist_mark(ax, T, y, va="top", ha="left", factor=1.03):
    """The Nyquist frequency ``1/(2T)``: a dash-dotted vertical line, labelled along it."""
    ax.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    ax.text(
        0.5 / T * factor,
        y,
        "Nyquist",
        rotation=90,
        ha=ha,
        va=va,
        fontsize=pt(TICK_PX),
        color="0.3",
    )


@styled
def bound12_plot(m: float, b: float, T: float, n: int = 1200) -> Figure:
    """The design procedure of the impedance display: the bound (12) against four couplings.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float > 0
        Device damping (N s/m) (``b = 0`` admits no coupling).
    T : float > 0
        Sample period (s).
    n : int >= 2
        Number of frequencies (log grid from ``1e-3 pi/T`` to just below ``pi/T``).

    Returns
    -------
    matplotlib.figure.Figure
        Top: the right-hand side of (12) and ``Re(1/Z_cI)`` on log axes against
        frequency in Hz for four spring-damper couplings: the stiffest
        (:func:`twoport.max_stiffness_coupling`, touching the bound at the
        marked worst frequency), a softer spring with the same damper (the
        midpoint of the admissible ``k_c`` interval), the stiffest spring
        allowed with ``b_c = 4b`` (:func:`twoport.design_impedance`, tight only
        as the frequency goes to 0) and a spring 20 % stiffer than the
        stiffest with its damper (violates (12)).  Bottom: each conductance
        divided by the bound, >= 1 wherever (12) holds; this shows the touch
        at the worst frequency and the violation, which the log axes cannot.

    Raises
    ------
    ValueError
        For parameters out of range, or when no coupling exists (``b = 0``).

    Examples
    --------
    >>> from twoport.figures import bound12_plot
    >>> len(bound12_plot(0.1, 1.0, 1e-3, n=50).axes)
    2
    """
    des = max_stiffness_coupling(m, b, T)
    if not des.feasible:
        raise ValueError(f"no spring-damper coupling satisfies (12): {des.reason}")
    d4 = design_impedance(m, b, T, 4.0 * b)
    w = w_grid(T, n, w_min=1e-3 * math.pi / T)
    f = hz(w)
    rhs = bound_12(w, m, b, T)
    k_soft = 0.5 * (des.k_c_min + des.k_c_max)
    # (label, k_c, b_c, line style, gid suffix), drawn in this order
    couplings = [
        (
            f"stiffest: $k_c$ = {des.k_c_max:.0f} N/m, $b_c$ = {des.b_c:.4g} N s/m",
            des.k_c_max,
            des.b_c,
            dict(color=C_STIFF, lw=2.4),
            "stiff",
        ),
        (
            f"mid-interval: $k_c$ = {k_soft:.0f} N/m, same $b_c$",
            k_soft,
            des.b_c,
            dict(color=C_SOFT, lw=1.6),
            "soft",
        ),
        (
            f"$b_c = 4b$ = {d4.b_c:.4g} N s/m, its largest $k_c$ = {d4.k_c_max:.0f} N/m",
            d4.k_c_max,
            d4.b_c,
            dict(color=C_ALT, lw=1.8, ls="--"),
            "b_c_4b",
        ),
        (
            f"$1.2 \\times$ stiffest: $k_c$ = {1.2 * des.k_c_max:.0f} N/m, same $b_c$: "
            "violates (12)",
            1.2 * des.k_c_max,
            des.b_c,
            dict(color=C_BAD, lw=1.6, ls="-."),
            "too_stiff",
        ),
    ]
    f_star = hz(des.worst_w)
    r_star = float(bound_12(np.array([des.worst_w]), m, b, T)[0])

    fig = plot_figure(height_px=760)
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.4, 1.0]})
    ratios = []
    for label, k_c, b_c, line, key in couplings:
        g = coupling_conductance(w, k_c, b_c, T)
        ax.loglog(f, g, label=label, gid=f"conductance_{key}", **line)
        ratios.append((g / rhs, line, key))
    ax.loglog(
        f,
        rhs,
        color=C_BOUND,
        lw=2.2,
        ls=":",
        label="the bound: right-hand side of (12)",
        gid="bound_12",
    )
    ax.plot(
        [f_star],
        [r_star],
        "o",
        color=C_MARK,
        ms=7,
        zorder=5,
        gid="worst_frequency",
        label=f"worst frequency {f_star:.4g} Hz: the stiffest touches the bound",
    )
    top = 4.0 * max(
        float(np.max(rhs)), float(np.max(coupling_conductance(w, d4.k_c_max, d4.b_c, T)))
    )
    ax.set_ylim(float(rhs[0]) / 3.0, top)
    ax.set_ylabel("$\\mathrm{Re}(1/Z_{c_I})$ (m/(N s))")
    # lower panel: the ratio of each conductance to the bound (>= 1 where (12) holds)
    for ratio, line, key in ratios:
        ax2.semilogx(f, ratio, gid=f"ratio_{key}", **line)
    ax2.axhline(1.0, color=C_BOUND, lw=2.2, ls=":")
    ax2.plot([f_star], [1.0], "o", color=C_MARK, ms=7, zorder=5)
    ax2.set_ylim(0.5, 2.5)
    ax2.set_ylabel("conductance / bound")
    ax2.set_xlabel("frequency (Hz)")
    for a_ in (ax, ax2):
        a_.axvline(f_star, color=C_MARK, lw=0.9, ls=":")
    _nyquist_mark(ax, T, top / 1.5)
    ax2.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    ax2.set_xlim(f[0], 0.5 / T * 1.25)
    handles, labels = ax.get_legend_handles_labels()
    order = [4, 0, 1, 2, 3, 5]  # the bound first, the marker last
    legend_above(
        fig,
        [handles[i] for i in order],
        [labels[i] for i in order],
        title=f"Bound (12): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s",
    )
    return fig


@styled
def _limit(ax, x, y, marker, color, gid, label):
    """A limit of a bound: a dotted line at ``y`` and a labelled marker at ``(x, y)`` on it."""
    ax.axhline(y, color=color, lw=1.0, ls=":", gid=f"{gid}_line")
    ax.plot([x], [y], marker, color=color, ms=7, zorder=5, clip_on=False, gid=gid, label=label)


def bound21_plot(
    m: float,
    b: float,
    T: float,
    K_p: float,
    K_i: float,
    n: int = 1200,
    m_c_example: float | Sequence[float] | None = (10.0, 100.0, 1000.0),
) -> Figure:
    """The design procedure of the admittance display: the bound (21) and the pure-damper coupling.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float > 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p, K_i : float >= 0
        PI velocity-loop gains (N s/m and N/m).
    n : int >= 2
        Number of frequencies (log grid from ``1e-6 pi/T`` to just below ``pi/T``:
        low enough that each finite mass's violation of (21) is on the plot).
    m_c_example : float > 0, sequence of float > 0, or None
        Finite coupling masses (kg) drawn with the same ``b_c`` to show that
        their ``Re(Z_cA)`` falls below the bound near DC (``None``: omit).
        Each should exceed ``b_c T/2``, else ``Re(Z_cA) < 0`` (a non-passive
        coupling) and the curve is off the logarithmic axis.

    Returns
    -------
    matplotlib.figure.Figure
        The right-hand side of (21) against frequency in Hz, its DC limit
        :func:`twoport.bound_21_dc_limit` (when ``K_i > 0``) and Nyquist
        limit :func:`twoport.bound_21_nyquist_limit`, ``Re(Z_cA)`` of
        the smallest pure damper (``m_c = inf``) from
        :func:`twoport.design_admittance`, and of each finite mass with
        that damper.

    Raises
    ------
    ValueError
        For parameters out of range, or when no pure-damper coupling exists
        (unstable PI loop, ``b + K_p - K_i T <= 0``, ...).

    Examples
    --------
    >>> from twoport.figures import bound21_plot
    >>> len(bound21_plot(0.1, 1.0, 1e-3, 20.0, 500.0, n=50).axes)
    1
    """
    des = design_admittance(m, b, T, K_p, K_i, math.inf)
    if not des.feasible:
        raise ValueError(f"no pure-damper coupling satisfies (21): {des.reason}")
    nyq = bound_21_nyquist_limit(m, b, T, K_p, K_i)
    dc = bound_21_dc_limit(b, T, K_p, K_i) if K_i > 0 else None
    w = w_grid(T, n, w_min=1e-6 * math.pi / T)
    f = hz(w)
    z = z_of_w(w, T)
    rhs = bound_21(w, m, b, T, K_p, K_i)
    re_zc = Z_cA(z, math.inf, des.b_c_min, T).real
    masses: tuple[float, ...] = (
        () if m_c_example is None else tuple(float(m) for m in np.atleast_1d(m_c_example))
    )
    finite = [(m_c, Z_cA(z, m_c, des.b_c_min, T).real) for m_c in masses]

    fig = plot_figure(height_px=640)
    ax = fig.add_subplot()
    ax.loglog(
        f, rhs, color=C_BOUND, lw=2.4, label="the bound: right-hand side of (21)", gid="bound_21"
    )
    if dc is not None:
        dc_label = f"DC limit (21a) $b^2/(4(b+K_p-K_iT))$ = {dc:.4g} N s/m"
        _limit(ax, f[0], dc, "s", C_SOFT, "dc_limit", dc_label)
    nyq_label = f"Nyquist limit (21b) $2m(K_p-K_iT/2)/(bT)$ = {nyq:.4g} N s/m"
    _limit(ax, 0.5 / T, nyq, "o", C_MARK, "nyquist_limit", nyq_label)
    ax.loglog(
        f,
        re_zc,
        color=C_ADM,
        lw=2.4,
        ls="--",
        gid="re_Z_cA",
        label=f"pure damper $m_c = \\infty$, $b_c$ = {des.b_c_min:.4g} N s/m",
    )
    for (m_c, re_m), color in zip(finite, ("#1f77b4", "#2ca02c", "#ff7f0e", "#7f7f7f")):
        ax.loglog(
            f,
            re_m,
            color=color,
            lw=1.6,
            gid=f"re_Z_cA_m_c_{m_c:g}",
            label=f"$m_c$ = {m_c:g} kg, same $b_c$: below the bound near DC",
        )
    ax.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    lo = min(float(np.min(rhs)), dc if dc is not None else np.inf)
    hi = max(float(np.max(rhs[np.isfinite(rhs)])), nyq, des.b_c_min)
    ax.set_ylim(lo / 10.0, hi * 5.0)
    ax.set_xlim(f[0], 0.5 / T * 1.25)
    _nyquist_mark(ax, T, lo / 6.0, va="bottom")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("$\\mathrm{Re}(Z_{c_A})$ (N s/m)")
    handles, labels = ax.get_legend_handles_labels()
    legend_above(
        fig,
        handles,
        labels,
        title=f"Bound (21): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s,\n"
        f"PI loop $K_p$ = {K_p:g} N s/m, $K_i$ = {K_i:g} N/m",
    )
    return fig


@styled
def zwidth_plot(m: float, b: float, T: float, K_p: float, K_i: float, n: int = 1200) -> Figure:
    """Z-width of both interfaces with their designed couplings.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float > 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p, K_i : float >= 0
        PI velocity-loop gains of the admittance display (N s/m and N/m).
    n : int >= 2
        Number of frequencies (log grid from ``1e-4 pi/T`` to just below ``pi/T``).

    Returns
    -------
    matplotlib.figure.Figure
        Two panels, one above the other on the same axes, ``|Z_free|`` and
        ``|Z_rigid|`` (the impedance felt by the operator with a free and a
        rigid virtual environment) against frequency in Hz, the band between
        them shaded: top the impedance display with the stiffest
        spring-damper (:func:`twoport.max_stiffness_coupling`), bottom the
        admittance display with the smallest pure damper
        (:func:`twoport.design_admittance` with ``m_c = inf``).

    Raises
    ------
    ValueError
        For parameters out of range or when either design is infeasible.

    Examples
    --------
    >>> from twoport.figures import zwidth_plot
    >>> len(zwidth_plot(0.1, 1.0, 1e-3, 20.0, 500.0, n=50).axes)
    2
    """
    di = max_stiffness_coupling(m, b, T)
    if not di.feasible:
        raise ValueError(f"no spring-damper coupling satisfies (12): {di.reason}")
    da = design_admittance(m, b, T, K_p, K_i, math.inf)
    if not da.feasible:
        raise ValueError(f"no pure-damper coupling satisfies (21): {da.reason}")
    w = w_grid(T, n, w_min=1e-4 * math.pi / T)
    f = hz(w)
    zi = impedance_zwidth(w, m, b, T, di.k_c_max, di.b_c)
    za = admittance_zwidth(w, m, b, T, K_p, K_i, math.inf, da.b_c_min)
    # Both displays' impedances diverge at Nyquist (the Tustin device's pole at z = -1):
    # scale the y axis on the band below 0.9 of the Nyquist frequency.
    band = f < 0.45 / T
    curves = [np.abs(zi.Z_free), np.abs(zi.Z_rigid), np.abs(za.Z_free), np.abs(za.Z_rigid)]
    lo = min(float(np.min(c[band])) for c in curves)
    hi = max(float(np.max(c[band])) for c in curves)

    fig = plot_figure(height_px=800)
    axes = fig.subplots(2, 1, sharex=True, sharey=True)
    panels = [
        (
            axes[0],
            zi,
            C_IMP,
            "Impedance display + spring-damper: "
            f"$k_c$ = {di.k_c_max:.4g} N/m, $b_c$ = {di.b_c:.4g} N s/m",
        ),
        (
            axes[1],
            za,
            C_ADM,
            f"Admittance display + damper: $b_c$ = {da.b_c_min:.4g} N s/m, $m_c = \\infty$",
        ),
    ]
    for ax, zw, color, title in panels:
        zf, zr = np.abs(zw.Z_free), np.abs(zw.Z_rigid)
        ax.fill_between(f, np.minimum(zf, zr), np.maximum(zf, zr), color=color, alpha=0.18, lw=0)
        ax.loglog(f, zr, color=color, lw=2.2, gid="Z_rigid")
        ax.loglog(f, zf, color=color, lw=1.8, ls="--", gid="Z_free")
        span = zwidth_db(zw)
        lo_db, hi_db = (f"{x:.3g}".replace("-", "\u2212") for x in (np.min(span), np.max(span)))
        ax.text(
            0.03,
            0.95,
            f"$|Z_{{rigid}}/Z_{{free}}|$ from {lo_db} to {hi_db} dB",
            transform=ax.transAxes,
            ha="left",
            va="top",
            bbox={"facecolor": "white", "edgecolor": "0.8", "pad": 3.0},
        )
        ax.set_xlim(f[0], 0.5 / T)
        ax.set_ylim(lo / 3.0, hi * 30.0)
        ax.set_title(title, loc="left")
        ax.set_ylabel("$|Z|$ felt (N s/m)")
        ax.yaxis.set_minor_locator(LogLocator(subs=[float(k) for k in range(2, 10)], numticks=100))
        ax.yaxis.set_minor_formatter(NullFormatter())
    axes[1].set_xlabel("frequency (Hz)")
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Line2D([], [], color="0.25", lw=2.2),
        Line2D([], [], color="0.25", lw=1.8, ls="--"),
        Patch(facecolor="0.25", alpha=0.18),
    ]
    legend_above(
        fig,
        handles,
        [
            "$|Z_{rigid}|$: rigid virtual environment",
            "$|Z_{free}|$: free virtual environment",
            "Z-width: the band between the two",
        ],
        title="Impedance felt by the operator",
    )
    return fig


@styled
def zoh_comparison_plot(T: float, n: int = 600) -> Figure:
    """The zero-order-hold model (5) against the true hold on ``(0, pi/T)``.

    Parameters
    ----------
    T : float > 0
        Sample period (s).
    n : int >= 2
        Number of frequencies (linear grid, :func:`twoport.w_grid`).

    Returns
    -------
    matplotlib.figure.Figure
        Magnitude (top) and phase (bottom, degrees) against frequency in
        Hz of ``ZOH(z) = (z + 1)/(2 z)`` and of
        :func:`twoport.zoh_exact`: the same linear phase ``-w T/2``, but
        magnitude ``cos(w T/2)`` (0 at Nyquist) instead of
        ``sin(w T/2)/(w T/2)`` (``2/pi`` at Nyquist, marked).

    Raises
    ------
    ValueError
        For ``T`` out of range.

    Examples
    --------
    >>> from twoport.figures import zoh_comparison_plot
    >>> len(zoh_comparison_plot(1e-3, n=50).axes)
    2
    """
    w = w_grid(T, n, spacing="linear")
    f = hz(w)
    h5 = ZOH(z_of_w(w, T))
    hx = zoh_exact(w, T)

    fig = plot_figure(height_px=600)
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    exact = dict(color=C_BOUND, lw=3.0, alpha=0.35)
    model = dict(color=C_STIFF, lw=2.0, ls="--")
    ax1.plot(f, np.abs(hx), gid="zoh_exact_magnitude", label="true hold, $\\sin x/x$", **exact)
    ax1.plot(
        f,
        np.abs(h5),
        gid="zoh5_magnitude",
        label="approximation (5), $(z+1)/(2z)$: $\\cos x$",
        **model,
    )
    ax1.plot(
        [0.5 / T], [2.0 / math.pi], "o", color=C_BOUND, ms=6, clip_on=False, gid="zoh_exact_nyquist"
    )
    ax1.annotate(
        "$2/\\pi$ at Nyquist",
        (0.5 / T, 2.0 / math.pi),
        xytext=(-8, -10),
        textcoords="offset points",
        ha="right",
        va="top",
    )
    ax1.set_ylabel("magnitude")
    ax1.set_ylim(0.0, 1.05)
    ax1.legend(loc="lower left")
    ax2.plot(f, np.degrees(np.unwrap(np.angle(hx))), gid="zoh_exact_phase", **exact)
    ax2.plot(f, np.degrees(np.unwrap(np.angle(h5))), gid="zoh5_phase", **model)
    ax2.set_ylabel("phase (degrees)")
    ax2.set_ylim(-95.0, 5.0)
    ax2.set_yticks([-90, -60, -30, 0])
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_xlim(0.0, 0.5 / T)
    ax2.text(
        0.03,
        0.08,
        "the same phase for both: $-x = -\\omega T/2$",
        transform=ax2.transAxes,
        ha="left",
        va="bottom",
    )
    fig.suptitle(f"Zero-order hold, $T$ = {T:g} s (Nyquist {0.5 / T:g} Hz), $x = \\omega T/2$")
    return fig
