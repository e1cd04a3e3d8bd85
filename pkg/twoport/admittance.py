"""Admittance display with a mass-damper virtual coupling, eqs. (13)-(21).

The display closes a PI velocity loop (13) around the benchmark device and
measures the human force.  The paper does not print the discretisation of
``K_PI``; this module uses the same rectangular rule as the couplings (8)
and (17): ``K_PI(z) = K_p + K_i T/(z - 1)`` (a choice recorded in the book's
errata chapter).  The coupling (Fig. 6) is a mass ``m_c`` (kg) in series with
a damper ``b_c`` (N s/m), eq. (17); ``m_c = inf`` is a pure damper.
"""

from __future__ import annotations

import math

import numpy as np

from . import _validate as v
from .device import Z_dI
from .discrete import ZOH, UnitCircle, integrator, unit_circle
from .immittance import TwoPort, as_matrix
from .llewellyn import abs_minus_re

__all__ = [
    "K_PI",
    "T_track",
    "Z_dA",
    "admittance_display_alt_hybrid",
    "Y_cA",
    "Z_cA",
    "admittance_interface_alt_hybrid",
    "conditions_19_20",
    "bound_21",
    "bound_21_dc_limit",
    "bound_21_nyquist_limit",
    "inner_loop_poles",
]


def _gains(K_p, K_i):
    return v.nonnegative("K_p", K_p, "N s/m"), v.nonnegative("K_i", K_i, "N/m")


def K_PI(z, K_p: float, K_i: float, T: float):
    """PI velocity controller of (13), discretised as ``K_p + K_i T/(z - 1)`` (our choice; see
    module docstring)."""
    K_p, K_i = _gains(K_p, K_i)
    T = v.positive("T", T, "s")
    return K_p + K_i * integrator(z, T)


def _display(z, m, b, T, K_p, K_i, zdi=None):
    """``(Z_dA, T(z))`` of (15) and (14), sharing one evaluation of ``Z_dI``, ``K_PI`` and
    ``ZOH``; ``zdi``: the values of another device's ``Z_dI`` at ``z`` (then ``m, b`` unused)."""
    kz = ZOH(z) * K_PI(z, K_p, K_i, T)
    zda = (Z_dI(z, m, b, T) if zdi is None else zdi) + kz
    if np.any(zda == 0):
        raise ValueError("Z_dA = Z_dI + K_PI ZOH = 0 at some z: a pole of 1/Z_dA and of T(z)")
    with np.errstate(over="ignore", invalid="ignore"):
        t = kz / zda
    return zda, v.finite_result("T(z)", t, "m, b, T, K_p, K_i")


def Z_dA(z, m, b, T, K_p, K_i):
    """Driving-point impedance of the admittance display, eq. (15): ``Z_dI + K_PI ZOH``."""
    return _display(z, m, b, T, K_p, K_i)[0]


def T_track(z, m, b, T, K_p, K_i):
    """Complementary sensitivity (velocity tracking) function, eq. (14): ``ZOH K_PI / (Z_dI + ZOH
    K_PI)``."""
    return _display(z, m, b, T, K_p, K_i)[1]


def admittance_display_alt_hybrid(w, m, b, T, K_p, K_i) -> TwoPort:
    """Alternate hybrid matrix of the admittance display, eq. (16).

    ``[v_h, F_meas] = [[1/Z_dA, -T(z)], [1, 0]] [F_h, -v_com]``.
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    zda, t = _display(z, m, b, T, K_p, K_i)
    return TwoPort(as_matrix(1.0 / zda, -t, 1.0, 0.0), "g", w)


def _coupling_mass_damper(m_c, b_c):
    return v.positive_or_inf("m_c", m_c, "kg"), v.positive("b_c", b_c, "N s/m")


def Y_cA(z, m_c: float, b_c: float, T: float):
    """Coupling admittance, eq. (17): ``1/b_c + 1/(m_c s)`` with ``s = (z - 1)/T``; ``m_c = inf`` is
    a pure damper.

    On the unit circle ``Y_cA = (1/b_c - T/(2 m_c)) - j (T/(2 m_c)) cot(w T/2)``:
    the discretised coupling is passive only if ``m_c > b_c T/2`` (checked
    by :func:`twoport.design.check_admittance`, not here).
    """
    m_c, b_c = _coupling_mass_damper(m_c, b_c)
    T = v.positive("T", T, "s")
    if math.isinf(m_c):
        shape = np.shape(z.w) if isinstance(z, UnitCircle) else np.shape(v.complex_array("z", z))
        return np.full(shape, 1.0 / b_c, dtype=complex)
    return 1.0 / b_c + integrator(z, T) / m_c


def Z_cA(z, m_c: float, b_c: float, T: float):
    """Coupling impedance ``Z_cA = 1/Y_cA`` (after (17))."""
    y = Y_cA(z, m_c, b_c, T)
    if np.any(y == 0):
        raise ValueError("z = 1 - b_c T/m_c is a pole of Z_cA (Y_cA = 0)")
    with np.errstate(over="ignore", invalid="ignore"):
        return v.finite_result("Z_cA", 1.0 / y, "m_c, b_c, T and z")


def admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, m_c, b_c) -> TwoPort:
    """Alternate hybrid matrix of the haptic interface (display + coupling), eq. (18).

    ``[v_h, F_e] = [[1/Z_dA, -T(z)], [1, Z_cA]] [F_h, -v_e]``.
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    zda, t = _display(z, m, b, T, K_p, K_i)
    return TwoPort(as_matrix(1.0 / zda, -t, 1.0, Z_cA(z, m_c, b_c, T)), "g", w)


def conditions_19_20(w, m, b, T, K_p, K_i, m_c, b_c):
    """Left-hand sides of the stability conditions (19) and (20) on the grid ``w``.

    Returns
    -------
    dict
        ``re_Z_cA`` and ``re_Y_dA`` (both >= 0, eq. 19) and
        ``lhs_20 = cos(angle T) + 2 Re(Z_cA) Re(1/Z_dA) / |T|`` (>= 1, eq. 20).
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    zc = Z_cA(z, m_c, b_c, T)
    zda, t = _display(z, m, b, T, K_p, K_i)
    yd = 1.0 / zda
    num, mag = 2.0 * zc.real * yd.real, np.abs(t)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # T(z) = 0 (no path back): (20) holds whenever (19) does, as llewellyn's unilateral case
        ratio = np.where(
            mag > 0, num / np.where(mag > 0, mag, 1.0), np.where(num >= 0, np.inf, -np.inf)
        )
    return {
        "re_Z_cA": zc.real,
        "re_Y_dA": yd.real,
        "lhs_20": np.cos(np.angle(t)) + ratio,
    }


def bound_21(w, m, b, T, K_p, K_i):
    """Right-hand side of (21): ``(1 - cos(angle T(z))) |T(z)| / (2 Re(1/Z_dA))``.

    ``Re(Z_cA)`` must exceed this at every frequency.  ``+inf`` where
    ``Re(1/Z_dA) <= 0``.
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    return _bound_21(*_display(z, m, b, T, K_p, K_i))


def _bound_21(zda, t):
    """(21) from the display's ``Z_dA`` and ``T(z)``."""
    num = abs_minus_re(t)
    den = 2.0 * (1.0 / zda).real
    with np.errstate(divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1.0), np.inf)


def bound_21_dc_limit(b, T, K_p, K_i):
    """Limit of the bound (21) as ``w -> 0``: ``b^2 / (4 (b + K_p - K_i T))`` (N s/m).

    Derived in the book (admittance chapter) from the expansions
    ``T(z) = 1 - j b w/K_i + O(w^2)`` and
    ``Re(1/Z_dA) = (b + K_p - K_i T) w^2/K_i^2 + O(w^4)``; requires
    ``b + K_p - K_i T > 0``.  Without integrator (``K_i = 0``) the limit is 0.  It is positive
    whenever
    ``b > 0``, while ``Re Z_cA -> 0`` for any finite coupling mass: then no
    series mass-damper satisfies (21) near DC.
    """
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    K_p, K_i = _gains(K_p, K_i)
    d = b + K_p - K_i * T
    if K_i == 0:
        # No integrator: T(1) = K_p/(b + K_p) is real and Re(1/Z_dA) -> 1/(b + K_p) > 0,
        # so the bound vanishes at DC.
        if b + K_p <= 0:
            raise ValueError("b + K_p must be > 0 for the DC limit of (21) (Z_dA(1) = 0 otherwise)")
        return 0.0
    if d <= 0:
        raise ValueError(f"b + K_p - K_i T must be > 0 (got {d:.6g} N s/m): Re(1/Z_dA) < 0 near DC")
    return b * b / (4.0 * d)


def bound_21_nyquist_limit(m, b, T, K_p, K_i):
    """Limit of the bound (21) as ``w -> pi/T``: ``2 m max(K_p - K_i T/2, 0) / (b T)`` (N s/m).

    Near the Nyquist frequency (``eps = cos(w T/2) -> 0``) the Tustin device
    impedance grows as ``j (2m/T)/eps``, ``ZOH ~ -j eps`` and
    ``K_PI -> K_p - K_i T/2``, so ``T(z) ~ -eps^2 (K_p - K_i T/2) T/(2m)`` is
    real and negative (180 degrees of phase) while
    ``Re(1/Z_dA) ~ b eps^2 T^2/(4 m^2)``; their ratio is finite.  An artefact
    of the Tustin model's pole at ``z = -1`` (infinite device impedance at
    Nyquist), and often the largest value of the bound.  Requires ``b > 0``.
    """
    m = v.positive("m", m, "kg")
    b = v.positive("b", b, "N s/m")
    T = v.positive("T", T, "s")
    K_p, K_i = _gains(K_p, K_i)
    return 2.0 * m * max(K_p - 0.5 * K_i * T, 0.0) / (b * T)


def inner_loop_poles(m, b, T, K_p, K_i):
    """Poles of ``1/Z_dA`` and ``T(z)``: the closed PI velocity loop.

    With the common denominator ``2 z (z - 1)(z + 1)``, ``Z_dA = N(z) / (2 z (z^2 - 1))`` and
    ``N(z) = 2 z (z - 1) [b (z + 1) + (2 m/T)(z - 1)] + (z + 1)^2 [K_p (z - 1) + K_i T]``,
    a cubic (a quadratic when ``K_i = 0``, after cancelling ``z - 1``); its roots are the poles of
    ``1/Z_dA`` and of ``T(z)``.  The
    two-port (16) is stable only if all lie strictly inside the unit circle.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    K_p, K_i = _gains(K_p, K_i)
    # In the domain (every parameter 0 or in [1e-20, 1e20]) the coefficients are finite and
    # the leading one, 2 b + 4 m/T + K_p, is positive: the companion matrix has finite entries.
    P = np.polynomial.Polynomial
    zz = P([0.0, 1.0])
    if K_i == 0:
        # No integrator: the factor (z - 1) cancels between N(z) and the denominator.
        N = 2 * zz * (b * (zz + 1) + (2 * m / T) * (zz - 1)) + (zz + 1) ** 2 * K_p
    else:
        N = 2 * zz * (zz - 1) * (b * (zz + 1) + (2 * m / T) * (zz - 1)) + (zz + 1) ** 2 * (
            K_p * (zz - 1) + K_i * T
        )
    try:
        roots = N.roots()
    except np.linalg.LinAlgError as e:  # pragma: no cover - eigenvalues that did not converge
        raise ValueError(
            f"the poles of the PI velocity loop could not be computed for m, b, T, K_p, "
            f"K_i = {m}, {b}, {T}, {K_p}, {K_i} ({e})"
        ) from None
    return np.sort_complex(v.finite_result("the inner-loop poles", roots, "m, b, T, K_p, K_i"))
