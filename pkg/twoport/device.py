"""The benchmark device of Section III, eqs. (3)-(7).

A one-degree-of-freedom rigid manipulator with mass ``m`` (kg) and viscous
damping ``b`` (N s/m), eq. (3): ``m dv/dt + b v = F_h - F_d``, ``v_d = v_h``.
Its admittance is discretised with Tustin's method (4), the actuator command
passes a zero-order hold approximated by (5), and together they give the
hybrid matrix (7) of the impedance display.
"""

from __future__ import annotations

import numpy as np

from . import _validate as v
from ._optional import require
from .discrete import ZOH, tustin, unit_circle
from .immittance import TwoPort, as_matrix

__all__ = [
    "Y_d_continuous",
    "Y_dI",
    "Z_dI",
    "impedance_display_hybrid",
    "device_tf",
]


def _mbT(m, b, T):
    return v.positive("m", m, "kg"), v.nonnegative("b", b, "N s/m"), v.positive("T", T, "s")


def _reciprocal(den, pole):
    if np.any(den == 0):
        raise ValueError(f"{pole} is a pole of the device admittance")
    with np.errstate(over="ignore", invalid="ignore"):
        return v.finite_result("the device admittance", 1.0 / den, "m, b and the frequency points")


def Y_d_continuous(s, m: float, b: float):
    """Continuous device admittance ``1/(m s + b)`` (Laplace transform of (3)).

    Parameters
    ----------
    s : complex or array of complex, finite, ``|s| <= 1e20``
        Laplace variable (rad/s).
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).

    Returns
    -------
    ndarray of complex
        ``Y_d(s)`` (m/(N s)), the shape of ``s``.

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``s`` is outside its range (the message names it), or ``s`` is the
        pole ``-b/m``.

    Examples
    --------
    >>> import twoport as tp
    >>> y = tp.Y_d_continuous([1j], 0.1, 1.0)[0]
    >>> round(float(y.real), 6), round(float(y.imag), 6)
    (0.990099, -0.09901)
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    return _reciprocal(m * v.complex_array("s", s) + b, "s = -b/m")


def Y_dI(z, m: float, b: float, T: float):
    """Discrete device admittance, eq. (4): ``1/(m s + b)`` with Tustin's ``s = (2/T)(z-1)/(z+1)``.

    Equals ``T (z + 1) / ((2 m + b T) z - (2 m - b T))``.

    Parameters
    ----------
    z : complex or array of complex
        Points of the z-plane.
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``Y_dI(z)`` (m/(N s)), the shape of ``z``.

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``T`` is outside its range (the message names it).
        Also if ``z`` is the pole of the admittance.

    Examples
    --------
    It is the reciprocal of :func:`Z_dI`:

    >>> import twoport as tp
    >>> bool(abs(tp.Y_dI(1j, 0.1, 1.0, 1e-3) * tp.Z_dI(1j, 0.1, 1.0, 1e-3) - 1) < 1e-12)
    True
    """
    m, b, T = _mbT(m, b, T)
    return _reciprocal(m * tustin(z, T) + b, "z with Tustin s = -b/m")


def Z_dI(z, m: float, b: float, T: float):
    """Open-loop device impedance, eq. (6): ``Z_dI = 1/Y_dI = m (2/T)(z-1)/(z+1) + b``.

    On the unit circle ``Z_dI = b + j (2 m / T) tan(w T / 2)``: its real part
    is exactly the physical damping ``b`` at every frequency.

    Parameters
    ----------
    z : complex or array of complex
        Points of the z-plane.
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``Z_dI(z)`` (N s/m), the shape of ``z``.

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``T`` is outside its range (the message names it).

    Examples
    --------
    At ``z = j`` (``w T/2 = pi/4``), ``Z_dI = b + j 2 m/T``:

    >>> import twoport as tp
    >>> complex(tp.Z_dI(1j, 0.1, 1.0, 1e-3))
    (1+200j)
    """
    m, b, T = _mbT(m, b, T)
    s = tustin(z, T)  # a new array: scaled in place
    s *= m
    s += b
    return s


def impedance_display_hybrid(w, m: float, b: float, T: float) -> TwoPort:
    """Hybrid matrix of the impedance display, eq. (7).

    ``[F_h, -v_d] = [[Z_dI, ZOH], [-1, 0]] [v_h, F_d]`` on the grid ``w`` (rad/s).

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).

    Returns
    -------
    TwoPort
        The hybrid (``form='h'``) parameters, shape (2, 2, len(w)).

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``T`` is outside its range (the message names it).
        Also if ``w`` is outside ``(0, pi/T)``.

    Examples
    --------
    >>> import math
    >>> import twoport as tp
    >>> H = tp.impedance_display_hybrid([math.pi / 2e-3], 0.1, 1.0, 1e-3)
    >>> complex(H.p[0, 0, 0]), complex(H.p[1, 0, 0]), complex(H.p[1, 1, 0])
    ((1+200j), (-1+0j), 0j)
    """
    m, b, T = _mbT(m, b, T)
    z = unit_circle(w, T)
    return TwoPort(as_matrix(Z_dI(z, m, b, T), ZOH(z), -1.0, 0.0), "h", w)


def device_tf(m: float, b: float, T: float):
    """The sampled transfer functions of (4)-(6) as python-control objects.

    Returns
    -------
    dict
        ``{'Y_dI', 'Z_dI', 'ZOH'}``, each a ``control.TransferFunction`` with ``dt = T``.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).

    Raises
    ------
    ValueError
        If ``m``, ``b`` or ``T`` is outside its range (the message names it).
    ImportError
        If python-control is not installed (the message names the extra).

    Examples
    --------
    >>> import twoport as tp
    >>> tfs = tp.device_tf(0.1, 1.0, 1e-3)
    >>> sorted(tfs)
    ['Y_dI', 'ZOH', 'Z_dI']
    """
    control = require("control", "twoport.device_tf", "control")  # imported where it is used

    m, b, T = _mbT(m, b, T)
    num = [T, T]
    den = [2 * m + b * T, -(2 * m - b * T)]
    return {
        "Y_dI": control.tf(num, den, dt=T),
        "Z_dI": control.tf(den, num, dt=T),
        "ZOH": control.tf([1.0, 1.0], [2.0, 0.0], dt=T),
    }
