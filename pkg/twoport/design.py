"""Design procedures for the virtual couplings (the paper's "explicit design procedure").

Impedance display (Section III.A)
---------------------------------
Write ``x = w T/2``, ``u = cos x`` (``u -> 1`` is ``w -> 0``, ``u -> 0`` is the
Nyquist frequency), ``K = k_c T/2`` and ``a = b_c - K = Re Z_cI``.  On the unit
circle ``Z_cI = a - j K cot x`` and the bound (12) is ``u (1 - u)/(2 b)``, so
(12) is, after multiplying by ``2 b (a^2 + K^2 cot^2 x) > 0``::

    a^2 u (1 - u) + K^2 u^3/(1 + u) <= 2 b a        for all u in (0, 1).   (*)

For fixed ``b_c`` this is a convex quadratic inequality in ``K`` at each ``u``,
so the admissible ``k_c`` form an interval, computed here from the roots of
the quadratics on a dense ``u`` grid with a Brent refinement.  The end
``u = 1`` is the exact limit ``w -> 0``: ``K^2 <= 4 a b``, i.e.
``k_c^2 T^2 <= 16 b (b_c - k_c T/2)``.  ``k_c = 0`` is admissible only for
``b_c <= 8 b``; beyond, the lower end of the interval is positive.

(*) is invariant under ``a -> a/b``, ``K -> K/b``, so the stiffest coupling
is ``k_c = 2 kappa b/T``, ``b_c = (alpha + kappa) b`` for universal numbers.
Maximising ``kappa`` over ``alpha`` gives, in closed form (derived in the
book, checked with sympy in the tests), ``u* = (sqrt(17) - 1)/4``,
``alpha* = 1/(u*(1 - u*))``, ``kappa*^2 = alpha*(1 + u*)/u*^3``.  The bound is
then tight at ``w* = (2/T) arccos(u*)``.  The device mass ``m`` plays no role:
Tustin's rule makes ``Re Z_dI = b`` at every frequency.

Admittance display (Section III.B)
----------------------------------
With ``beta = 1/b_c``, ``tau = T/(2 m_c)`` and ``a = beta - tau``,
``Y_cA = a - j tau cot x`` and (21) reads ``R a^2 - a + R tau^2 cot^2 x <= 0`` with
``R(w)`` the right-hand side of (21), again an interval in ``a`` per frequency.
As ``w -> 0`` the bound tends to ``b^2/(4 (b + K_p - K_i T))`` (for ``K_i > 0``)
while ``Re Z_cA -> 0`` for every finite ``m_c``: with ``b > 0`` and ``K_i > 0``
the series mass-damper of Fig. 6 is infeasible and only ``m_c = inf`` (a pure
damper) remains.  See the book's errata chapter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as v
from .admittance import (
    admittance_interface_alt_hybrid,
    bound_21,
    bound_21_dc_limit,
    bound_21_nyquist_limit,
    inner_loop_poles,
)
from .discrete import w_grid
from .impedance import impedance_interface_hybrid
from .llewellyn import llewellyn_eta, llewellyn_ratio
from .scalar import _refine, verdict_boundary

__all__ = [
    "U_STAR",
    "ALPHA_STAR",
    "KAPPA_STAR",
    "ImpedanceDesign",
    "AdmittanceDesign",
    "CheckResult",
    "design_impedance",
    "max_stiffness_coupling",
    "design_admittance",
    "min_impedance_admittance_coupling",
    "check_impedance",
    "check_admittance",
    "impedance_margin_u",
]

#: Where the stiffest coupling's bound is tight: ``u* = cos(w* T/2) = (sqrt(17) - 1)/4``.
U_STAR = (math.sqrt(17.0) - 1.0) / 4.0
#: ``(b_c - k_c T/2)/b`` of the stiffest coupling.
ALPHA_STAR = 1.0 / (U_STAR * (1.0 - U_STAR))
#: ``(k_c T/2)/b`` of the stiffest coupling.
KAPPA_STAR = math.sqrt(ALPHA_STAR * (1.0 + U_STAR) / U_STAR**3)

_N_GRID = 4001


@dataclass(frozen=True)
class ImpedanceDesign:
    """Admissible spring stiffness for a spring-damper coupling, from (12).

    ``k_c_min <= k_c <= k_c_max`` (N/m) with the given ``b_c`` (N s/m) satisfies
    (12) at every frequency.  ``worst_w`` (rad/s) is where (12) is tight at
    ``k_c_max``; 0 when it is tight only in the limit ``w -> 0``.
    ``feasible`` is False with a ``reason`` when no ``k_c`` works.

    Parameters
    ----------
    feasible : bool
        Whether some ``k_c`` satisfies (12).
    b_c : float >= 0
        The coupling damper the interval is for (N s/m).
    k_c_min, k_c_max : float >= 0
        Ends of the admissible interval (N/m); NaN when infeasible.
    worst_w : float, in [0, pi/T)
        Where (12) is tight at ``k_c_max`` (rad/s); NaN when infeasible.
    reason : str
        Why no ``k_c`` works ('' when feasible).

    Examples
    --------
    >>> import twoport as tp
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> d.feasible, round(d.k_c_max, 1), round(d.b_c, 4)
    (True, 9350.6, 10.5176)
    """

    feasible: bool
    b_c: float
    k_c_min: float = math.nan
    k_c_max: float = math.nan
    worst_w: float = math.nan
    reason: str = ""


@dataclass(frozen=True)
class AdmittanceDesign:
    """Admissible coupling damping for a mass-damper coupling, from (21).

    ``b_c_min <= b_c <= b_c_max`` (N s/m; ``b_c_max`` may be ``inf``) with the
    given ``m_c`` (kg, ``inf`` for a pure damper).  ``worst_w`` (rad/s) is
    where (21) is tight at ``b_c_min``; 0 when only as ``w -> 0``.

    Parameters
    ----------
    feasible : bool
        Whether some ``b_c`` satisfies (21).
    m_c : float > 0 or inf
        The coupling mass the interval is for (kg).
    b_c_min, b_c_max : float > 0, b_c_max may be inf
        Ends of the admissible interval (N s/m); NaN when infeasible.
    worst_w : float, in [0, pi/T]
        Where (21) is tight at ``b_c_min`` (rad/s); NaN when infeasible.
    reason : str
        Why no ``b_c`` works ('' when feasible).

    Examples
    --------
    >>> import math
    >>> import twoport as tp
    >>> d = tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf)
    >>> d.feasible, round(d.b_c_min, 6), d.b_c_max
    (True, 3950.0, inf)
    """

    feasible: bool
    m_c: float
    b_c_min: float = math.nan
    b_c_max: float = math.nan
    worst_w: float = math.nan
    reason: str = ""


@dataclass(frozen=True)
class CheckResult:
    """Llewellyn's test (1) applied to a complete interface on a dense grid.

    ``ratio_min`` is the smallest ``2 Re p11 Re p22 / (|p12 p21| + Re p12 p21)``
    (>= 1 where the second condition of (1) holds); ``worst_w`` (rad/s) is
    where it is smallest, 0 when that is the low-frequency end of the grid.

    Parameters
    ----------
    unconditionally_stable : bool
        Whether both conditions of (1) hold on the grid (and the display's own checks pass).
    eta_min : float
        Smallest Llewellyn ``eta`` on the grid (>= 1 where (1) holds).
    ratio_min : float >= 0
        Smallest ratio of the second condition of (1).
    worst_w : float, in [0, pi/T)
        Where ``ratio_min`` is reached (rad/s).
    reason : str
        Why the interface fails, where it fails for a reason beyond the grid ('' otherwise).

    Examples
    --------
    >>> import twoport as tp
    >>> r = tp.check_impedance(0.1, 1.0, 1e-3, 9000.0, 10.5176)
    >>> r.unconditionally_stable, bool(r.ratio_min >= 1)
    (True, True)
    """

    unconditionally_stable: bool
    eta_min: float
    ratio_min: float
    worst_w: float
    reason: str = ""


# --------------------------------------------------------------------- helpers


def _quadratic_roots(A, B, C):
    """Roots (lo, hi) of ``A K^2 + B K + C`` (A > 0), stable form; NaN where complex."""
    D = B * B - 4.0 * A * C
    with np.errstate(invalid="ignore", divide="ignore"):
        sq = np.sqrt(np.where(D >= 0, D, np.nan))
        q = -0.5 * (B + np.where(B >= 0, 1.0, -1.0) * sq)
        r1 = q / A
        r2 = C / q
    return np.minimum(r1, r2), np.maximum(r1, r2)


def _impedance_quadratic(u, b, b_c):
    """Coefficients of (*) as ``A K^2 + B K + C <= 0``."""
    g = u * (1.0 - u)
    return u / (1.0 + u), 2.0 * b - 2.0 * b_c * g, b_c * b_c * g - 2.0 * b * b_c


def impedance_margin_u(u, b, k_c, b_c, T):
    """``2 b a - a^2 u(1 - u) - K^2 u^3/(1 + u)``: (12) holds at ``u = cos(w T/2)`` iff it is >= 0.

    ``u`` must lie in [0, 1]; ``K = k_c T/2``, ``a = b_c - K``.

    Parameters
    ----------
    u : array of float, in [0, 1]
        ``cos(w T/2)`` (dimensionless).
    b : float >= 0
        Device damping (N s/m).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float >= 0
        Coupling damper (N s/m).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of float
        The margin ((N s/m)^2) at each ``u``; >= 0 where (12) holds.

    Raises
    ------
    ValueError
        If a parameter or ``u`` is outside its range (the message names it).

    Examples
    --------
    The stiffest coupling is tight at ``u = U_STAR`` and has room elsewhere:

    >>> import twoport as tp
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> g = tp.impedance_margin_u([0.5, tp.U_STAR], 1.0, d.k_c_max, d.b_c, 1e-3)
    >>> bool(g[0] > 1), bool(abs(g[1]) < 1e-12)
    (True, True)
    """
    b = v.nonnegative("b", b, "N s/m")
    k_c = v.nonnegative("k_c", k_c, "N/m")
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    T = v.positive("T", T, "s")
    u = v.real_array("u", u)
    if not np.all((u >= 0) & (u <= 1)):
        raise ValueError("u = cos(w T/2) must lie in [0, 1]")
    K = 0.5 * k_c * T
    a = b_c - K
    return 2.0 * b * a - a * a * u * (1.0 - u) - K * K * u**3 / (1.0 + u)


def _w_from_u(u, T):
    return 0.0 if u >= 1.0 else 2.0 * math.acos(u) / T


# ------------------------------------------------------------ impedance design


def _no_spring(b_c):
    """The design for ``b_c = 0`` (any device): condition (10) admits no spring."""
    return ImpedanceDesign(
        False,
        b_c,
        reason="b_c = 0: Re(Z_cI) = b_c - k_c T/2 must be positive (condition (10)), "
        "so no spring is admissible",
    )


def _too_large(b_c, what, near):
    """The design when (12) fails for every ``k_c`` near a frequency: ``b_c`` is too large for
    ``what`` (the device)."""
    return ImpedanceDesign(
        False,
        b_c,
        reason=f"b_c = {b_c:.6g} N s/m is too large for {what}: (12) fails for every k_c "
        f"near {near}",
    )


def design_impedance(m: float, b: float, T: float, b_c: float) -> ImpedanceDesign:
    """The interval of ``k_c`` for which the spring-damper coupling satisfies (12).

    Parameters
    ----------
    m : float > 0
        Device mass (kg).  (It does not enter (12); validated for consistency.)
    b : float >= 0
        Device damping (N s/m).  ``b = 0`` is infeasible (Re Z_dI = 0).
    T : float > 0
        Sample period (s).
    b_c : float >= 0
        Coupling damping (N s/m).

    Returns
    -------
    ImpedanceDesign
        Accurate to about 1e-9 relative (grid of 4001 points in ``u``
        refined by Brent's method; the ``w -> 0`` end is the exact limit).

    Raises
    ------
    ValueError
        If ``m``, ``b``, ``T`` or ``b_c`` is outside its range (the message names it).

    Examples
    --------
    The benchmark device (``m = 0.1`` kg, ``b = 1`` N s/m) at 1 kHz with
    ``b_c = 10`` N s/m; ``b_c > 8 b``, so the interval does not reach ``k_c = 0``:

    >>> import twoport as tp
    >>> d = tp.design_impedance(0.1, 1.0, 1e-3, 10.0)
    >>> d.feasible, round(d.k_c_min), round(d.k_c_max)
    (True, 4445, 9224)
    """
    v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    if b == 0:
        return ImpedanceDesign(
            False,
            b_c,
            reason="b = 0: Re(Z_dI) = b must be positive for unconditional stability "
            "(first observation after (11))",
        )
    if b_c == 0:
        return _no_spring(b_c)
    u = np.linspace(0.0, 1.0, _N_GRID)[1:]

    def roots(uu):
        return _quadratic_roots(*_impedance_quadratic(np.asarray(uu, dtype=float), b, b_c))

    lo, hi = roots(u)
    if np.any(np.isnan(lo)):
        return _too_large(b_c, f"b = {b:.6g} N s/m", f"u = {u[np.argmax(np.isnan(lo))]:.4g}")
    u_hi, K_hi = _refine(lambda x: float(roots(x)[1]), u, hi, "min")
    _, K_lo = _refine(lambda x: float(roots(x)[0]), u, lo, "max")
    K_lo = max(K_lo, 0.0)
    if K_lo > K_hi * (1 + 1e-12):
        return ImpedanceDesign(
            False,
            b_c,
            reason=f"b_c = {b_c:.6g} N s/m is too large for b = {b:.6g} N s/m: the admissible "
            "k_c interval is empty",
        )
    k_c = v.finite_result(
        "the k_c interval", np.array([2.0 * K_lo / T, 2.0 * K_hi / T]), "b, T, b_c"
    )
    return ImpedanceDesign(True, b_c, float(k_c[0]), float(k_c[1]), _w_from_u(u_hi, T))


def max_stiffness_coupling(m: float, b: float, T: float) -> ImpedanceDesign:
    """The spring-damper coupling with the largest ``k_c`` that satisfies (12).

    Closed form: ``k_c = 2 KAPPA_STAR b/T`` (about ``9.35 b/T``),
    ``b_c = (ALPHA_STAR + KAPPA_STAR) b`` (about ``10.52 b``), tight at
    ``w* = (2/T) arccos(U_STAR)`` (about ``0.2148/T`` Hz).  The returned
    ``k_c_min`` is the lower end of the interval at that ``b_c``.

    Parameters
    ----------
    m : float > 0
        Device mass (kg; validated, it does not enter (12)).
    b : float >= 0
        Device damping (N s/m); ``b = 0`` is infeasible.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ImpedanceDesign

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``T`` is outside its range (the message names it).

    Examples
    --------
    >>> import twoport as tp
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> round(d.k_c_max * 1e-3 / 1.0, 4), round(d.b_c / 1.0, 4)
    (9.3506, 10.5176)
    """
    v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    if b == 0:
        return ImpedanceDesign(
            False,
            0.0,
            reason="b = 0: Re(Z_dI) = b must be positive for unconditional stability "
            "(first observation after (11))",
        )
    b_c = (ALPHA_STAR + KAPPA_STAR) * b
    k_c_max = 2.0 * KAPPA_STAR * b / T
    interval = design_impedance(m, b, T, b_c)
    return ImpedanceDesign(True, b_c, interval.k_c_min, k_c_max, 2.0 * math.acos(U_STAR) / T)


# ----------------------------------------------------------- admittance design


def _admittance_checks(m, b, T, K_p, K_i):
    if b == 0:
        return (
            "b = 0: Re(Z_dA) = cos^2(wT/2)(K_p - K_i T) vanishes at the Nyquist frequency, where "
            "Re(1/Z_dA) -> 0 faster than |T(z)| - Re T(z) and the bound (21) is unbounded"
        )
    poles = inner_loop_poles(m, b, T, K_p, K_i)
    r = float(np.max(np.abs(poles)))
    if r >= 1.0:
        return (
            f"the PI velocity loop is unstable (largest pole modulus {r:.6g} >= 1): "
            "the display (16) itself is unstable"
        )
    if b + min(K_p - K_i * T, 0.0) <= 0:
        return (
            f"Re(Z_dA) = b + cos^2(wT/2)(K_p - K_i T) must be positive (condition (19)); "
            f"here b + K_p - K_i T = {b + K_p - K_i * T:.6g} N s/m"
        )
    return ""


def design_admittance(
    m: float, b: float, T: float, K_p: float, K_i: float, m_c: float
) -> AdmittanceDesign:
    """The interval of ``b_c`` for which the mass-damper coupling satisfies (21).

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain of the PI velocity loop (N s/m).
    K_i : float >= 0
        Integral gain of the PI velocity loop (N/m).
    m_c : float > 0 or inf
        Coupling mass (kg); ``inf`` is a pure damper.

    Returns
    -------
    AdmittanceDesign
        Infeasible, with the reason, when the inner loop is unstable, when
        ``Re(1/Z_dA) < 0``, or when the mass-damper cannot meet (21) near
        DC (finite ``m_c`` with ``b > 0`` and ``K_i > 0``).

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    The benchmark's PI loop with a pure damper, and a small coupling mass that fails:

    >>> import math
    >>> import twoport as tp
    >>> d = tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf)
    >>> d.feasible, round(d.b_c_min, 6)
    (True, 3950.0)
    >>> tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 0.0, 0.01).feasible
    False
    """
    m, b, T, K_p, K_i, m_c = v.parameters(m=m, b=b, T=T, K_p=K_p, K_i=K_i, m_c=m_c)
    why = _admittance_checks(m, b, T, K_p, K_i)
    if why:
        return AdmittanceDesign(False, m_c, reason=why)
    R0 = bound_21_dc_limit(b, T, K_p, K_i)
    R_nyq = bound_21_nyquist_limit(m, b, T, K_p, K_i) if b > 0 else None
    w = w_grid(T, _N_GRID, w_min=1e-7 * math.pi / T)
    return _admittance_design(
        lambda ww: bound_21(ww, m, b, T, K_p, K_i),
        w,
        R0,
        R_nyq,
        T,
        K_i,
        b,
        m_c,
        "m, b, T, K_p, K_i",
    )


def _admittance_design(bound, w, R0, R_nyq, T, K_i, b, m_c, names):
    """The engine of :func:`design_admittance` for a display given by its bound (21):
    ``bound(w)`` on the grid ``w``, its limits ``R0`` as ``w -> 0`` and ``R_nyq`` as
    ``w -> pi/T`` (``None``: none), ``b`` the device's static damping (``1/Y(0)``); ``names``
    of the parameters, for the message of a non-finite result.  Shared by the benchmark and
    :func:`twoport.general.design_admittance`."""
    R = bound(w)
    if not np.all(np.isfinite(R)):
        return AdmittanceDesign(
            False, m_c, reason="Re(1/Z_dA) vanishes inside the band: the bound (21) is unbounded"
        )
    logw = np.log(w)

    def Rf(lw):
        return float(bound(np.array([math.exp(lw)]))[0])

    if math.isinf(m_c):
        lw, Rmax = _refine(Rf, logw, R, "max")
        worst = math.exp(lw)
        if R0 >= Rmax * (1.0 - 1e-9):
            Rmax, worst = R0, 0.0
        if R_nyq is not None:
            if R_nyq >= Rmax * (1.0 - 1e-9):
                Rmax, worst = R_nyq, math.pi / T
        if Rmax <= 0:
            return AdmittanceDesign(
                False,
                m_c,
                reason="the bound (21) is zero: any b_c > 0 works, there is no smallest one",
            )
        v.finite_result("b_c_min", Rmax, names)
        return AdmittanceDesign(True, m_c, Rmax, math.inf, worst)
    if K_i > 0 and b > 0:
        return AdmittanceDesign(
            False,
            m_c,
            reason=(
                "a finite coupling mass cannot satisfy (21) near DC: Re(Z_cA) -> 0 as w -> 0 "
                f"while the bound tends to b^2/(4(b + K_p - K_i T)) = {R0:.6g} N s/m > 0; "
                "use m_c = inf (a pure damper) or K_i = 0"
            ),
        )
    tau = T / (2.0 * m_c)

    def a_roots(lw):
        lw = np.atleast_1d(lw)
        ww = np.exp(lw)
        RR = bound(ww)
        c2 = (tau / np.tan(0.5 * ww * T)) ** 2
        disc = 1.0 - 4.0 * RR * RR * c2
        with np.errstate(invalid="ignore", divide="ignore"):
            sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
            hi = np.where(RR > 0, (1.0 + sq) / (2.0 * np.where(RR > 0, RR, 1.0)), np.inf)
            lo = c2 / hi
        return lo, hi

    lo, hi = a_roots(logw)
    if np.any(np.isnan(lo)):
        f = w[np.argmax(np.isnan(lo))] / (2 * math.pi)
        return AdmittanceDesign(
            False,
            m_c,
            reason=f"m_c = {m_c:.6g} kg is too small: (21) fails for every b_c near {f:.6g} Hz",
        )
    lw_hi, a_hi = _refine(lambda x: float(a_roots(x)[1][0]), logw, hi, "min")
    _, a_lo = _refine(lambda x: float(a_roots(x)[0][0]), logw, lo, "max")
    if a_lo > a_hi:
        return AdmittanceDesign(
            False, m_c, reason=f"m_c = {m_c:.6g} kg: the admissible b_c interval is empty"
        )
    b_c_min = 1.0 / (tau + a_hi)
    b_c_max = 1.0 / (tau + a_lo)
    v.finite_result("the b_c interval", np.array([b_c_min, b_c_max]), names + ", m_c")
    worst = 0.0 if lw_hi <= logw[0] else math.exp(lw_hi)
    return AdmittanceDesign(True, m_c, b_c_min, b_c_max, worst)


def min_impedance_admittance_coupling(m, b, T, K_p, K_i, m_c_grid=None) -> AdmittanceDesign:
    """The mass-damper coupling that presents the least damping in free motion.

    In free motion the operator feels ``Z_cA`` at low and middle frequencies
    (``T(z) ~ 1``); its high-frequency value is ``b_c``.  This returns the
    feasible coupling with the smallest ``b_c``: over ``m_c`` in
    ``m_c_grid`` (default: 60 values from ``1e-3 T`` to ``1e4 m`` kg) and
    ``m_c = inf``, then a bisection to the smallest feasible mass (where
    ``b_c_min``, which grows with ``m_c``, is least).  With ``b > 0`` and
    ``K_i > 0`` only ``m_c = inf`` is feasible.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain (N s/m).
    K_i : float >= 0
        Integral gain (N/m).
    m_c_grid : array of float, each in [1e-20, 1e20], optional
        Coupling masses to try (kg); ``inf`` is always tried.

    Returns
    -------
    AdmittanceDesign
        The feasible coupling with the least ``b_c_min``, or the infeasible design at
        ``m_c = inf`` with its reason.

    Raises
    ------
    ValueError
        If a parameter or ``m_c_grid`` is outside its range (the message names it).

    Examples
    --------
    With ``b > 0`` and ``K_i > 0`` the pure damper is the answer:

    >>> import twoport as tp
    >>> d = tp.min_impedance_admittance_coupling(0.1, 1.0, 1e-3, 20.0, 500.0)
    >>> d.m_c, round(d.b_c_min, 6)
    (inf, 3950.0)
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    K_p, K_i = v.nonnegative("K_p", K_p, "N s/m"), v.nonnegative("K_i", K_i, "N/m")
    if m_c_grid is None:
        m_c_grid = np.geomspace(max(T * 1e-3, 1e-9), min(1e4 * m, v.MAG_MAX), 60)
    else:
        m_c_grid = v.real_array("m_c_grid", m_c_grid).reshape(-1)
        if not np.all((m_c_grid >= v.MAG_MIN) & (m_c_grid <= v.MAG_MAX)):
            raise ValueError(
                f"m_c_grid must contain coupling masses in (0, inf) kg "
                f"(domain: [{v.MAG_MIN:g}, {v.MAG_MAX:g}]), got values in "
                f"[{m_c_grid.min():g}, {m_c_grid.max():g}]"
            )
    best = design_admittance(m, b, T, K_p, K_i, math.inf)
    m_c_grid = np.sort(np.asarray(m_c_grid, dtype=float))
    designs = [design_admittance(m, b, T, K_p, K_i, float(m_c)) for m_c in m_c_grid]
    for d in designs:
        if d.feasible and (not best.feasible or d.b_c_min < best.b_c_min):
            best = d
    # b_c_min grows with m_c, so the optimum sits at the smallest feasible mass:
    # bisect between the last infeasible and the first feasible grid mass.
    ok = [d.feasible for d in designs]
    if any(ok) and not ok[0]:
        j = ok.index(True)
        hi, _ = verdict_boundary(
            lambda mc: design_admittance(m, b, T, K_p, K_i, mc).feasible,
            float(m_c_grid[j]),
            float(m_c_grid[j - 1]),
            n=60,
            log=True,
            rtol=1e-10,
            ends_checked=True,
        )
        d = design_admittance(m, b, T, K_p, K_i, hi)
        if d.feasible and d.b_c_min < best.b_c_min:
            best = d
    return best


# ------------------------------------------------------------------- checks


def _check(build, T, n, w=None, refine=True):
    """Llewellyn's test (1) on a log grid from ``1e-7 pi/T`` (or on the grid ``w``), the worst
    point refined by Brent's method (unless ``refine`` is False: measured data, known at its
    own points only).  The one check body of every display and device."""
    if w is None:
        w = w_grid(T, n, w_min=1e-7 * math.pi / T)
    p = build(w).p
    ratio = llewellyn_ratio(p)
    if refine:
        lw, r_min = _refine(
            lambda x: float(llewellyn_ratio(build(np.array([math.exp(x)])).p)[0]),
            np.log(w),
            ratio,
            "min",
        )
    else:
        j = int(np.argmin(ratio))
        lw, r_min = math.log(w[j]), float(ratio[j])
    c1 = bool(np.all(p[0, 0].real >= 0))
    ok = c1 and r_min >= 1.0 - 1e-9
    # Tight only as w -> 0 when the lowest grid point is (to 1e-6) as tight as the minimum;
    # a unilateral interface (p12 p21 = 0, ratio = +inf everywhere) has no worst frequency.
    if math.isinf(r_min):
        dc = r_min > 0
    else:
        dc = ratio[0] - r_min <= 1e-6 * abs(r_min)
    worst = 0.0 if dc else math.exp(lw)
    eta = llewellyn_eta(p)
    return CheckResult(
        ok, float(np.min(eta)), float(r_min), worst, "" if c1 else "Re(p11) < 0 at some frequency"
    )


def _failed(res, reason, ratio_min=None, worst_w=None):
    """``res`` (of :func:`_check`) turned into a failure with ``reason``."""
    return CheckResult(
        False,
        res.eta_min,
        res.ratio_min if ratio_min is None else ratio_min,
        res.worst_w if worst_w is None else worst_w,
        reason,
    )


def _impedance_coupling_reason(k_c, b_c, T):
    """Why the coupling (8) itself fails (1), or ``''``."""
    if b_c - 0.5 * k_c * T <= 0:
        return (
            "Re(Z_cI) = b_c - k_c T/2 <= 0: the coupling's pole z = 1 - k_c T/b_c is not inside "
            "the unit circle"
        )
    return ""


def _admittance_coupling_check(res, why, m_c, b_c, T, K_i, b, R0):
    """The admittance interface's result: ``res`` of :func:`_check`, failed with the display's
    reason ``why`` (:func:`_admittance_checks` or its device counterpart), a non-passive
    coupling, or a finite coupling mass against the bound's DC limit ``R0()`` (``b``: the
    device's static damping)."""
    if why:
        return _failed(res, why)
    if not math.isinf(m_c) and 1.0 / b_c - T / (2.0 * m_c) <= 0:
        return _failed(res, "Re(Y_cA) = 1/b_c - T/(2 m_c) <= 0: the coupling is not passive")
    if not math.isinf(m_c) and K_i > 0 and b > 0:
        # Exact limit: the bound (21) tends to b^2/(4(b + K_p - K_i T)) > 0 while Re Z_cA -> 0,
        # so (20) fails on some band (0, w_0), however far below the grid it lies.
        return _failed(
            res,
            "a finite coupling mass violates (21) as w -> 0 (Re Z_cA -> 0, bound -> "
            f"{R0():.6g} N s/m)",
            min(res.ratio_min, 0.0),
            0.0,
        )
    return res


def check_impedance(m, b, T, k_c, b_c, n: int = _N_GRID) -> CheckResult:
    """Llewellyn's criteria (1) for the impedance interface (9) on a dense log grid from ``1e-7
    pi/T``, refined at the worst point.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    k_c, b_c : float >= 0, not both 0
        Coupling spring (N/m) and damper (N s/m).
    n : int, 2 <= n <= 10**7
        Grid points.

    Returns
    -------
    CheckResult

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    Inside and just beyond the stiffest coupling (12):

    >>> import twoport as tp
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> tp.check_impedance(0.1, 1.0, 1e-3, 0.99 * d.k_c_max, d.b_c).unconditionally_stable
    True
    >>> tp.check_impedance(0.1, 1.0, 1e-3, 1.05 * d.k_c_max, d.b_c).unconditionally_stable
    False
    """
    m, b, T = v.positive("m", m, "kg"), v.nonnegative("b", b, "N s/m"), v.positive("T", T, "s")
    k_c, b_c = v.nonnegative("k_c", k_c, "N/m"), v.nonnegative("b_c", b_c, "N s/m")
    n = v.integer("n", n, 2, v.N_MAX)
    res = _check(lambda w: impedance_interface_hybrid(w, m, b, T, k_c, b_c), T, n)
    if b == 0:
        return _failed(
            res,
            "b = 0: Re(Z_dI) = 0, so the second condition of (1) fails wherever ZOH has phase lag",
        )
    why = _impedance_coupling_reason(k_c, b_c, T)
    return _failed(res, why) if why else res


def check_admittance(m, b, T, K_p, K_i, m_c, b_c, n: int = _N_GRID) -> CheckResult:
    """Llewellyn's criteria (1) for the admittance interface (18), plus the stability of the inner
    loop.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain (N s/m).
    K_i : float >= 0
        Integral gain (N/m).
    m_c : float > 0 or inf
        Coupling mass (kg); ``inf`` is a pure damper.
    b_c : float > 0
        Coupling damper (N s/m).
    n : int, 2 <= n <= 10**7
        Grid points.

    Returns
    -------
    CheckResult

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    Above and below the design's ``b_c_min = 3950`` N s/m:

    >>> import math
    >>> import twoport as tp
    >>> tp.check_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, 4000.0).unconditionally_stable
    True
    >>> tp.check_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, 3000.0).unconditionally_stable
    False
    """
    m, b, T = v.positive("m", m, "kg"), v.nonnegative("b", b, "N s/m"), v.positive("T", T, "s")
    K_p, K_i = v.nonnegative("K_p", K_p, "N s/m"), v.nonnegative("K_i", K_i, "N/m")
    m_c, b_c = v.positive_or_inf("m_c", m_c, "kg"), v.positive("b_c", b_c, "N s/m")
    n = v.integer("n", n, 2, v.N_MAX)
    res = _check(lambda w: admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, m_c, b_c), T, n)
    why = _admittance_checks(m, b, T, K_p, K_i)
    return _admittance_coupling_check(
        res, why, m_c, b_c, T, K_i, b, lambda: bound_21_dc_limit(b, T, K_p, K_i)
    )
