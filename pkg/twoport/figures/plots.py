"""Plots that run the paper's design procedures with numbers computed by the library."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import LogLocator, NullFormatter

from ..admittance import Z_cA, bound_21, bound_21_dc_limit, bound_21_nyquist_limit
from ..design import design_admittance, max_stiffness_coupling
from ..discrete import ZOH, w_grid, z_of_w, zoh_exact
from ..impedance import bound_12, coupling_conductance
from ..zwidth import admittance_zwidth, impedance_zwidth, zwidth_db
from .style import C_ADM, C_BOUND, C_IMP, C_MARK, C_SOFT, C_STIFF, hz, plot_figure, styled

__all__ = ["bound12_plot", "bound21_plot", "zwidth_plot", "zoh_comparison_plot"]


@styled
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
    f = hz(w)
    rhs = bound_12(w, m, b, T)
    k_soft = 0.5 * (des.k_c_min + des.k_c_max)
    g_stiff = coupling_conductance(w, des.k_c_max, des.b_c, T)
    g_soft = coupling_conductance(w, k_soft, des.b_c, T)
    w_star = np.array([des.worst_w])
    r_star = float(bound_12(w_star, m, b, T)[0])

    fig = plot_figure(size=(7.0, 5.6))
    ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2.3, 1.0]})
    lab_soft = f"$k_c$ = {k_soft:.4g} N/m (mid-interval), $b_c$ = {des.b_c:.4g} N s/m"
    lab_stiff = f"$k_c$ = {des.k_c_max:.4g} N/m (stiffest), $b_c$ = {des.b_c:.4g} N s/m"
    ax.loglog(
        f,
        g_soft,
        color=C_SOFT,
        lw=1.4,
        label=f"$\\mathrm{{Re}}(1/Z_{{c_I}})$: {lab_soft}",
        gid="conductance_soft",
    )
    ax.loglog(
        f,
        g_stiff,
        color=C_STIFF,
        lw=1.8,
        label=f"$\\mathrm{{Re}}(1/Z_{{c_I}})$: {lab_stiff}",
        gid="conductance_stiff",
    )
    ax.loglog(
        f, rhs, color=C_BOUND, lw=2.0, ls="--", label="right-hand side of (12)", gid="bound_12"
    )
    f_star = hz(des.worst_w)
    ax.plot(
        [f_star],
        [r_star],
        "o",
        color=C_MARK,
        ms=6,
        zorder=5,
        gid="worst_frequency",
        label=f"worst frequency {f_star:.4g} Hz: (12) tight for the stiffest",
    )
    top = 4.0 * max(float(np.max(g_stiff)), float(np.max(rhs)))
    ax.set_ylim(float(rhs[0]) / 3.0, top)
    ax.set_ylabel("conductance (m/(N s))")
    ax.set_title(f"Impedance display, bound (12): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s")
    ax.legend(loc="upper left")
    # lower panel: the ratio of each conductance to the bound (>= 1 where (12) holds)
    ax2.semilogx(f, g_soft / rhs, color=C_SOFT, lw=1.4, gid="ratio_soft")
    ax2.semilogx(f, g_stiff / rhs, color=C_STIFF, lw=1.8, gid="ratio_stiff")
    ax2.axhline(1.0, color=C_BOUND, lw=1.2, ls="--")
    ax2.plot([f_star], [1.0], "o", color=C_MARK, ms=6, zorder=5)
    ax2.set_ylim(0.8, 2.2)
    ax2.set_ylabel("$\\mathrm{Re}(1/Z_{c_I})$ / bound")
    ax2.set_xlabel("frequency (Hz)")
    for a_ in (ax, ax2):
        a_.axvline(f_star, color=C_MARK, lw=0.9, ls=":")
        a_.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    ax2.set_xlim(f[0], 0.5 / T * 1.15)
    ax2.text(
        0.5 / T * 1.04, 2.1, "Nyquist", rotation=90, ha="left", va="top", fontsize=8, color="0.3"
    )
    fig.tight_layout()
    return fig


@styled
def bound21_plot(
    m: float,
    b: float,
    T: float,
    K_p: float,
    K_i: float,
    n: int = 1200,
    m_c_example: float | None = 10.0,
) -> Figure:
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
    f = hz(w)
    rhs = bound_21(w, m, b, T, K_p, K_i)
    re_zc = Z_cA(z_of_w(w, T), math.inf, des.b_c_min, T).real
    re_zc_m = None if m_c_example is None else Z_cA(z_of_w(w, T), m_c_example, des.b_c_min, T).real

    fig = plot_figure(size=(7.0, 5.0))
    ax = fig.add_subplot()
    ax.loglog(
        f,
        re_zc,
        color=C_ADM,
        lw=1.8,
        gid="re_Z_cA",
        label=f"$\\mathrm{{Re}}(Z_{{c_A}})$, pure damper $b_c$ = {des.b_c_min:.4g} N s/m "
        f"($m_c = \\infty$)",
    )
    if re_zc_m is not None:
        ax.loglog(
            f,
            re_zc_m,
            color=C_ADM,
            lw=1.1,
            ls="-.",
            gid="re_Z_cA_finite_mass",
            label=f"same $b_c$ with $m_c$ = {m_c_example:g} kg: below the bound near DC",
        )
    ax.loglog(
        f, rhs, color=C_BOUND, lw=2.0, ls="--", label="right-hand side of (21)", gid="bound_21"
    )
    if dc is not None:
        ax.axhline(dc, color=C_SOFT, lw=1.0, ls=":", gid="dc_limit_line")
        ax.plot(
            [f[0]],
            [dc],
            "s",
            color=C_SOFT,
            ms=6,
            zorder=5,
            clip_on=False,
            gid="dc_limit",
            label=f"DC limit $b^2/(4(b+K_p-K_iT))$ = {dc:.4g} N s/m",
        )
    ax.axhline(nyq, color=C_MARK, lw=1.0, ls=":", gid="nyquist_limit_line")
    ax.plot(
        [0.5 / T],
        [nyq],
        "o",
        color=C_MARK,
        ms=6,
        zorder=5,
        clip_on=False,
        gid="nyquist_limit",
        label=f"Nyquist limit $2m(K_p-K_iT/2)/(bT)$ = {nyq:.4g} N s/m",
    )
    ax.axvline(0.5 / T, color="0.4", lw=0.9, ls="-.")
    lo = min(float(np.min(rhs)), dc if dc is not None else np.inf)
    hi = max(float(np.max(rhs[np.isfinite(rhs)])), nyq, des.b_c_min)
    if re_zc_m is not None:
        hi = max(hi, float(np.max(re_zc_m)))
    ax.set_ylim(lo / 5.0, hi * 5.0)
    ax.set_xlim(f[0], 0.5 / T * 1.15)
    ax.text(
        0.5 / T / 1.04,
        lo / 3.0,
        "Nyquist",
        rotation=90,
        ha="right",
        va="bottom",
        fontsize=8.5,
        color="0.3",
    )
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("damping (N s/m)")
    ax.set_title(
        f"Admittance display, bound (21): $m$ = {m:g} kg, $b$ = {b:g} N s/m, $T$ = {T:g} s,\n"
        f"PI loop $K_p$ = {K_p:g} N s/m, $K_i$ = {K_i:g} N/m",
        fontsize=10.5,
    )
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, fontsize=8.2, frameon=False)
    fig.tight_layout()
    return fig


@styled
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
    f = hz(w)
    zi = impedance_zwidth(w, m, b, T, di.k_c_max, di.b_c)
    za = admittance_zwidth(w, m, b, T, K_p, K_i, math.inf, da.b_c_min)
    # Both displays' impedances diverge at Nyquist (the Tustin device's pole at z = -1):
    # scale the y axis on the band below 0.9 of the Nyquist frequency.
    band = f < 0.45 / T
    curves = [np.abs(zi.Z_free), np.abs(zi.Z_rigid), np.abs(za.Z_free), np.abs(za.Z_rigid)]
    lo = min(float(np.min(c[band])) for c in curves)
    hi = max(float(np.max(c[band])) for c in curves)

    fig = plot_figure(size=(8.0, 4.3))
    axes = fig.subplots(1, 2, sharey=True)
    panels = [
        (
            axes[0],
            zi,
            C_IMP,
            "Impedance display + spring-damper",
            f"$k_c$ = {di.k_c_max:.4g} N/m, $b_c$ = {di.b_c:.4g} N s/m",
        ),
        (
            axes[1],
            za,
            C_ADM,
            "Admittance display + damper",
            f"$b_c$ = {da.b_c_min:.4g} N s/m, $m_c = \\infty$",
        ),
    ]
    for ax, zw, color, title, coupling in panels:
        zf, zr = np.abs(zw.Z_free), np.abs(zw.Z_rigid)
        ax.fill_between(f, np.minimum(zf, zr), np.maximum(zf, zr), color=color, alpha=0.18, lw=0)
        ax.loglog(f, zr, color=color, lw=1.8, gid="Z_rigid")
        ax.loglog(f, zf, color=color, lw=1.4, ls="--", gid="Z_free")
        span = zwidth_db(zw)
        lo_db, hi_db = (f"{x:.3g}".replace("-", "\u2212") for x in (np.min(span), np.max(span)))
        ax.text(
            0.94,
            0.96,
            f"$|Z_{{rigid}}/Z_{{free}}|$ from {lo_db} to {hi_db} dB",
            transform=ax.transAxes,
            fontsize=8.5,
            ha="right",
            va="top",
            bbox={"facecolor": "white", "edgecolor": "0.8", "pad": 2.5},
        )
        ax.set_xlim(f[0], 0.5 / T)
        ax.set_ylim(lo / 3.0, hi * 3.0)
        ax.set_title(f"{title}\n{coupling}", fontsize=9.5)
        ax.set_xlabel("frequency (Hz)")
        ax.yaxis.set_minor_locator(LogLocator(subs=np.arange(2, 10), numticks=100))
        ax.yaxis.set_minor_formatter(NullFormatter())
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Line2D([], [], color="0.25", lw=1.8),
        Line2D([], [], color="0.25", lw=1.4, ls="--"),
        Patch(facecolor="0.25", alpha=0.18),
    ]
    fig.legend(
        handles,
        [
            "$|Z_{rigid}|$: rigid environment",
            "$|Z_{free}|$: free environment",
            "Z-width (between the two)",
        ],
        loc="lower center",
        ncol=3,
        fontsize=8.5,
        frameon=False,
    )
    axes[0].set_ylabel("impedance felt by the operator (N s/m)")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    return fig


@styled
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
    f = hz(w)
    h5 = ZOH(z_of_w(w, T))
    hx = zoh_exact(w, T)

    fig = plot_figure(size=(7.0, 5.0))
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    exact = dict(color=C_BOUND, lw=2.4, alpha=0.35, label="true zero-order hold")
    model = dict(color=C_STIFF, lw=1.6, ls="--")
    ax1.plot(f, np.abs(hx), gid="zoh_exact_magnitude", **exact)
    ax1.plot(f, np.abs(h5), gid="zoh5_magnitude", label="approximation (5), $(z+1)/(2z)$", **model)
    ax1.set_ylabel("magnitude")
    ax1.set_ylim(0.0, 1.05)
    ax1.legend(loc="lower left")
    ax2.plot(f, np.degrees(np.unwrap(np.angle(hx))), gid="zoh_exact_phase", **exact)
    ax2.plot(
        f, np.degrees(np.unwrap(np.angle(h5))), gid="zoh5_phase", label="approximation (5)", **model
    )
    ax2.set_ylabel("phase (degrees)")
    ax2.set_ylim(-95.0, 5.0)
    ax2.set_yticks([-90, -60, -30, 0])
    ax2.set_xlabel("frequency (Hz)")
    ax2.set_xlim(0.0, 0.5 / T)
    ax2.legend(loc="lower left")
    ax1.set_title(f"Zero-order hold, $T$ = {T:g} s (Nyquist {0.5 / T:g} Hz)")
    fig.tight_layout()
    return fig
