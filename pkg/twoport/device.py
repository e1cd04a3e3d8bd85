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

    ``s`` : complex array, finite, ``|s| <= 1e20``; ``m`` : float, 1e-20 <= m <= 1e20 (kg);
    ``b`` : float, 0 or 1e-20 <= b <= 1e20 (N s/m).
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    return _reciprocal(m * v.complex_array("s", s) + b, "s = -b/m")


def Y_dI(z, m: float, b: float, T: float):
    """Discrete device admittance, eq. (4): ``1/(m s + b)`` with Tustin's ``s = (2/T)(z-1)/(z+1)``.

    Equals ``T (z + 1) / ((2 m + b T) z - (2 m - b T))``.
    """
    m, b, T = _mbT(m, b, T)
    return _reciprocal(m * tustin(z, T) + b, "z with Tustin s = -b/m")


def Z_dI(z, m: float, b: float, T: float):
    """Open-loop device impedance, eq. (6): ``Z_dI = 1/Y_dI = m (2/T)(z-1)/(z+1) + b``.

    On the unit circle ``Z_dI = b + j (2 m / T) tan(w T / 2)``: its real part
    is exactly the physical damping ``b`` at every frequency.
    """
    m, b, T = _mbT(m, b, T)
    s = tustin(z, T)  # a new array: scaled in place
    s *= m
    s += b
    return s


def impedance_display_hybrid(w, m: float, b: float, T: float) -> TwoPort:
    """Hybrid matrix of the impedance display, eq. (7).

    ``[F_h, -v_d] = [[Z_dI, ZOH], [-1, 0]] [v_h, F_d]`` on the grid ``w`` (rad/s).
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
