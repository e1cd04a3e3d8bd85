"""Discretisation helpers: frequency grids on the unit circle, Tustin and
rectangular substitutions, and the zero-order-hold approximation (5).

Sampled transfer functions are evaluated at ``z = exp(j w T)``.  The
integrators of (8), (13) and (17) have a pole at ``z = 1`` (``w = 0``) and the
Tustin device model (4) has one at ``z = -1`` (``w = pi/T``, the Nyquist
frequency), so every grid here is *open*: it lies strictly inside
``(0, pi/T)``.  Behaviour at the two ends is obtained as a limit (closed
forms in :mod:`twoport.design`), never by evaluating at a pole.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from . import _validate as v

__all__ = [
    "w_grid",
    "z_of_w",
    "UnitCircle",
    "unit_circle",
    "z_minus_1",
    "z_plus_1",
    "tustin",
    "rectangular",
    "integrator",
    "ZOH",
    "zoh_exact",
]


def w_grid(T: float, n: int = 2000, spacing: str = "log", w_min: float | None = None) -> np.ndarray:
    """An open grid of angular frequencies in (0, pi/T), in rad/s.

    Parameters
    ----------
    T : float, 1e-20 <= T <= 1e20
        Sample period (s).
    n : int, 2 <= n <= 10**7
        Number of points.
    spacing : {'log', 'linear'}
        'log': geometric from ``w_min`` (default ``1e-5 pi/T``) to
        ``(1 - 1e-9) pi/T``.  'linear': the midpoints of ``n`` equal cells
        of ``(0, pi/T)``, so both ends are avoided by half a cell.
    w_min : float, 1e-15 pi/T <= w_min < pi/T, optional
        Lowest frequency of the 'log' grid (rad/s).

    Returns
    -------
    ndarray of float
        ``n`` increasing angular frequencies (rad/s) strictly inside ``(0, pi/T)``.

    Raises
    ------
    ValueError
        If ``T``, ``n``, ``spacing`` or ``w_min`` is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> from twoport.discrete import w_grid
    >>> w = w_grid(1e-3, n=4, spacing="linear")
    >>> [round(float(x) * 1e-3 / math.pi, 4) for x in w]
    [0.125, 0.375, 0.625, 0.875]
    """
    T = v.positive("T", T, "s")
    n = v.integer("n", n, 2, v.N_MAX)
    spacing = v.choice("spacing", spacing, ("log", "linear"))
    wn = np.pi / T
    if spacing == "log":
        lo = 1e-5 * wn if w_min is None else v.frequency("w_min", w_min, T)
        return np.geomspace(lo, max(lo, (1.0 - 1e-9) * wn), int(n))
    return (np.arange(int(n)) + 0.5) * (wn / int(n))


def z_of_w(w, T: float) -> np.ndarray:
    """``z = exp(j w T)`` for angular frequencies ``w`` (rad/s) in the open interval (0, pi/T).

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        The points on the unit circle.

    Raises
    ------
    ValueError
        If ``T`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> from twoport.discrete import z_of_w
    >>> bool(abs(z_of_w([math.pi / 2e-3], 1e-3)[0] - 1j) < 1e-15)
    True
    """
    T = v.positive("T", T, "s")
    w = v.frequencies(w, T)
    return np.exp(1j * w * T)


class UnitCircle:
    """Points ``z = exp(j w T)`` of the open band, with ``z - 1``, ``z + 1``, the Tustin ``s`` and
    ``ZOH`` exact.

    Every z-domain function of the library accepts a :class:`UnitCircle` in
    place of an array of ``z``: the primitives (:func:`z_minus_1`,
    :func:`z_plus_1`, :func:`integrator`, :func:`tustin`, :func:`ZOH`) then
    return closed forms in ``t = tan(w T/2)``, the one transcendental
    function evaluated per frequency: ``z = (1 + j t)/(1 - j t)``,
    ``z - 1 = 2 j t/(1 - j t)``, ``z + 1 = 2/(1 - j t)``,
    ``T/(z - 1) = -T/2 - j T/(2 t)``, ``s = j (2/T) t`` and
    ``ZOH = (1 - j t)/(1 + t^2)``.  They are exact to rounding (no
    cancellation near DC or Nyquist); ``z``, ``z - 1``, ``z + 1`` and ``ZOH``
    are computed once, when first needed, ``s`` and the integrator (which
    callers scale in place) at each call.  ``np.asarray`` gives ``z``.

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    T : float > 0
        Sample period (s).

    Raises
    ------
    ValueError
        If ``T`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> from twoport.discrete import UnitCircle
    >>> c = UnitCircle([math.pi / 2e-3], 1e-3)
    >>> len(c), round(float(c.tan_half[0]), 12), bool(abs(c.zoh[0] - (0.5 - 0.5j)) < 1e-15)
    (1, 1.0, True)
    """

    def __init__(self, w, T):
        self.T = v.positive("T", T, "s")
        self.w = v.frequencies(w, self.T)
        self.tan_half = np.tan(0.5 * self.w * self.T)

    @staticmethod
    def _complex(re, im):
        out = np.empty(np.shape(im), dtype=complex)
        out.real = re
        out.imag = im
        return out

    @cached_property
    def _one_minus_jt(self):
        return self._complex(1.0, -self.tan_half)

    @cached_property
    def z(self):
        return self._complex(1.0, self.tan_half) / self._one_minus_jt

    @cached_property
    def zm1(self):
        return self._complex(0.0, 2.0 * self.tan_half) / self._one_minus_jt

    @cached_property
    def zp1(self):
        return 2.0 / self._one_minus_jt

    @cached_property
    def zoh(self):
        t = self.tan_half
        d = 1.0 / (1.0 + t * t)
        return self._complex(d, -t * d)

    def __array__(self, dtype=None, copy=None):
        return self.z if dtype is None else self.z.astype(dtype)

    def __len__(self):
        return len(self.w)


def unit_circle(w, T: float) -> UnitCircle:
    """The :class:`UnitCircle` of angular frequencies ``w`` (rad/s) in the open band (0, pi/T).

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    T : float > 0
        Sample period (s).

    Returns
    -------
    UnitCircle

    Raises
    ------
    ValueError
        If ``T`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    >>> from twoport.discrete import unit_circle
    >>> len(unit_circle([100.0, 200.0], 1e-3))
    2
    """
    return UnitCircle(w, T)


def _same_T(circle, T):
    if abs(circle.T - T) > 1e-12 * T:
        raise ValueError(
            f"T = {T} differs from the sample period {circle.T} of the unit-circle grid"
        )


def _on_circle(z):
    return np.abs(np.abs(z) - 1.0) < 1e-12


def _points(z):
    """``z`` as a complex array: finite, ``|z| <= 1e20``, not empty (or a :class:`UnitCircle`)."""
    return z if isinstance(z, UnitCircle) else v.complex_array("z", z)


def z_minus_1(z):
    """``z - 1``, to full relative precision on the unit circle.

    For ``z = exp(j theta)`` the direct difference loses the real part
    (``cos theta - 1 ~ -theta^2/2``) to rounding near DC; there it is
    computed as ``2 j sin(theta/2) exp(j theta/2)``.  Off the circle it is
    the plain difference.

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.

    Returns
    -------
    ndarray of complex

    Raises
    ------
    ValueError
        If ``z`` is not a finite complex array with ``|z| <= 1e20`` (the message names ``z``).

    Examples
    --------
    Near DC the real part keeps its digits (``cos(1e-9) - 1 = -5e-19``):

    >>> import numpy as np
    >>> from twoport.discrete import z_minus_1
    >>> d = z_minus_1(np.exp(1e-9j))
    >>> float(d.real / -5e-19)
    1.0
    """
    if isinstance(z, UnitCircle):
        return z.zm1
    z = _points(z)
    th = np.angle(z)
    exact = 2j * np.sin(0.5 * th) * np.exp(0.5j * th)
    return np.where(_on_circle(z), exact, z - 1.0)


def z_plus_1(z):
    """``z + 1``, to full relative precision on the unit circle (near Nyquist: ``2 cos(theta/2)
    exp(j theta/2)``).

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.

    Returns
    -------
    ndarray of complex

    Raises
    ------
    ValueError
        If ``z`` is not a finite complex array with ``|z| <= 1e20`` (the message names ``z``).

    Examples
    --------
    >>> from twoport.discrete import z_plus_1
    >>> complex(z_plus_1(0.5 + 0j))
    (1.5+0j)
    """
    if isinstance(z, UnitCircle):
        return z.zp1
    z = _points(z)
    th = np.angle(z)
    exact = 2.0 * np.cos(0.5 * th) * np.exp(0.5j * th)
    return np.where(_on_circle(z), exact, z + 1.0)


def tustin(z, T: float):
    """Tustin (bilinear) substitution ``s = (2/T) (z - 1)/(z + 1)``, used in (4).

    On the unit circle this is ``j (2/T) tan(w T / 2)``; it maps the left
    half-plane onto the unit disc and so preserves passivity.

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``s`` (rad/s) at each ``z``.

    Raises
    ------
    ValueError
        If ``T`` or ``z`` is outside its range (the message names it), ``z = -1`` (the pole),
        or ``T`` differs from a :class:`UnitCircle`'s period.

    Examples
    --------
    >>> from twoport.discrete import tustin
    >>> round(float(tustin(1j, 1e-3).imag), 9)
    2000.0
    """
    T = v.positive("T", T, "s")
    if isinstance(z, UnitCircle):
        _same_T(z, T)
        return z._complex(0.0, (2.0 / T) * z.tan_half)
    z = _points(z)
    if np.any(z == -1):
        raise ValueError("z = -1 (the Nyquist frequency) is a pole of the Tustin substitution")
    th = np.angle(z)
    # On the circle s is exactly imaginary: j (2/T) tan(theta/2), with no rounding in its real part.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        general = z_minus_1(z) / z_plus_1(z)
        s = (2.0 / T) * np.where(_on_circle(z), 1j * np.tan(0.5 * th), general)
    return v.finite_result("the Tustin s", s, "z (too close to -1) and T")


def rectangular(z, T: float):
    """Rectangular (backward-difference numerator) substitution ``s = (z - 1)/T``, used in (8) and
    (17).

    An integrator ``1/s`` becomes ``T/(z - 1)``: the forward-Euler
    accumulator ``x[k+1] = x[k] + T u[k]``.

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``s`` (rad/s) at each ``z``.

    Raises
    ------
    ValueError
        If ``T`` or ``z`` is outside its range (the message names it), or ``T`` differs from a
        :class:`UnitCircle`'s period.

    Examples
    --------
    >>> from twoport.discrete import rectangular
    >>> complex(rectangular(1.5 + 0j, 1e-3))
    (500+0j)
    """
    T = v.positive("T", T, "s")
    if isinstance(z, UnitCircle):
        _same_T(z, T)
    return z_minus_1(z) / T


def integrator(z, T: float):
    """The rectangular-rule integrator ``1/s -> T/(z - 1)`` of (8), (13) and (17).

    On the unit circle ``T/(z - 1) = -T/2 - j (T/2) cot(w T/2)``.

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``T/(z - 1)`` (s) at each ``z``.

    Raises
    ------
    ValueError
        If ``T`` or ``z`` is outside its range (the message names it), ``z = 1`` (the pole),
        or ``T`` differs from a :class:`UnitCircle`'s period.

    Examples
    --------
    >>> from twoport.discrete import integrator
    >>> i = integrator(1j, 1e-3)
    >>> round(float(i.real), 12), round(float(i.imag), 12)
    (-0.0005, -0.0005)
    """
    T = v.positive("T", T, "s")
    if isinstance(z, UnitCircle):
        _same_T(z, T)
        return z._complex(-0.5 * T, (-0.5 * T) / z.tan_half)
    zm1 = z_minus_1(z)
    if np.any(zm1 == 0):
        raise ValueError("z = 1 (w = 0) is a pole of the integrator T/(z - 1)")
    with np.errstate(over="ignore", invalid="ignore"):
        out = T / zm1
    return v.finite_result("the integrator T/(z - 1)", out, "z (too close to 1) and T")


def ZOH(z):
    """The zero-order-hold approximation, eq. (5): ``ZOH(z) = (z + 1)/(2 z)``.

    Unity gain at DC and 90 degrees of phase lag at the Nyquist frequency;
    on the unit circle ``ZOH = cos(w T/2) exp(-j w T/2)``.

    Parameters
    ----------
    z : complex, array of complex or UnitCircle
        Points of the z-plane, finite, ``|z| <= 1e20``.

    Returns
    -------
    ndarray of complex

    Raises
    ------
    ValueError
        If ``z`` is outside its range (the message names it) or ``z = 0`` (the pole).

    Examples
    --------
    >>> from twoport.discrete import ZOH
    >>> bool(abs(ZOH(1j) - (0.5 - 0.5j)) < 1e-15)
    True
    """
    if isinstance(z, UnitCircle):
        return z.zoh
    z = _points(z)
    if np.any(z == 0):
        raise ValueError("z = 0 is a pole of ZOH(z)")
    with np.errstate(over="ignore", invalid="ignore"):
        out = z_plus_1(z) / (2.0 * z)
    return v.finite_result("ZOH(z)", out, "z (too close to 0)")


def zoh_exact(w, T: float):
    """Frequency response of a true zero-order hold, normalised to unity DC gain.

    ``(1 - exp(-j w T)) / (j w T) = sinc(w T / 2 pi) exp(-j w T/2)``: the same
    linear phase as (5) but magnitude ``sin(x)/x`` instead of ``cos(x)``
    (``x = w T/2``).  Valid for any ``w > 0`` (the hold is a continuous-time
    operator, so ``w`` is not limited to the Nyquist band).

    Parameters
    ----------
    w : array of float >= 0, ``w T <= 1e20``
        Angular frequencies (rad/s).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex

    Raises
    ------
    ValueError
        If ``T`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    At the Nyquist frequency the magnitude is ``sin(pi/2)/(pi/2) = 2/pi``:

    >>> import math
    >>> from twoport.discrete import zoh_exact
    >>> round(float(abs(zoh_exact([math.pi / 1e-3], 1e-3)[0]) * math.pi / 2), 12)
    1.0
    """
    T = v.positive("T", T, "s")
    w = v.real_array("w", w)
    if np.any(w < 0) or np.any(w * T > v.MAG_MAX):
        raise ValueError(
            f"w must contain finite angular frequencies >= 0 rad/s with w T <= {v.MAG_MAX:g}"
        )
    return np.sinc(w * T / (2 * np.pi)) * np.exp(-0.5j * w * T)
