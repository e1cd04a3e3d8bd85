"""Impedance display with a spring-damper virtual coupling, eqs. (8)-(12).

The coupling (Fig. 4) is a spring ``k_c`` (N/m) in parallel with a damper
``b_c`` (N s/m), discretised with the rectangular rule (8).  Cascading it
with the display (7) gives the interface hybrid matrix (9).

Erratum (see the book's errata chapter): (9) as printed has ``+1`` in the
lower-left entry.  The cascade of (7) with the coupling gives ``-1``, the
same entry as in (7) (the paper itself says only the lower-right entry
changes), and only ``-1`` turns Llewellyn's (1) into (11).  This module uses
``-1``; ``sign='printed'`` reproduces the printed matrix for comparison.
"""

from __future__ import annotations

import numpy as np

from . import _validate as v
from .device import Z_dI
from .discrete import ZOH, integrator, unit_circle
from .immittance import TwoPort, as_matrix
from .llewellyn import abs_minus_re

__all__ = [
    "Z_cI",
    "coupling_conductance",
    "impedance_interface_hybrid",
    "conditions_10_11",
    "bound_12",
    "bound_12_closed_form",
]


def Z_cI(z, k_c: float, b_c: float, T: float):
    """Virtual coupling impedance, eq. (8): ``b_c + k_c/s`` with ``s = (z - 1)/T``.

    On the unit circle ``Z_cI = (b_c - k_c T/2) - j (k_c T/2) cot(w T/2)``.
    """
    k_c = v.nonnegative("k_c", k_c, "N/m")
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    T = v.positive("T", T, "s")
    if k_c == 0 and b_c == 0:
        raise ValueError(
            "k_c and b_c cannot both be 0: the coupling would be a free end (Z_cI = 0)"
        )
    zc = integrator(z, T)  # a new array: scaled in place
    zc *= k_c
    zc += b_c
    return zc


def coupling_conductance(w, k_c: float, b_c: float, T: float):
    """``Re(1/Z_cI)`` on the grid ``w``: the left-hand side of (12)."""
    T = v.positive("T", T, "s")
    return (1.0 / Z_cI(unit_circle(w, T), k_c, b_c, T)).real


def impedance_interface_hybrid(w, m, b, T, k_c, b_c, sign: str = "corrected") -> TwoPort:
    """Hybrid matrix of the haptic interface (display + coupling), eq. (9).

    ``[F_h, -v_e] = [[Z_dI, ZOH], [h21, 1/Z_cI]] [v_h, F_e]`` with
    ``h21 = -1`` (``sign='corrected'``, the default, derived by cascading (7)
    with the coupling) or ``h21 = +1`` (``sign='printed'``, as printed).
    """
    v.choice("sign", sign, ("corrected", "printed"))
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    h21 = -1.0 if sign == "corrected" else 1.0
    y_c = np.reciprocal(Z_cI(z, k_c, b_c, T))
    return TwoPort(as_matrix(Z_dI(z, m, b, T), ZOH(z), h21, y_c), "h", w)


def conditions_10_11(w, m, b, T, k_c, b_c):
    """Left-hand sides of the stability conditions (10) and (11) on the grid ``w``.

    Returns
    -------
    dict
        ``re_Z_dI`` and ``re_Y_cI`` (both must be >= 0, eq. 10) and
        ``lhs_11 = cos(angle ZOH) + 2 Re(Z_dI) Re(1/Z_cI) / |ZOH|`` (must be >= 1, eq. 11).
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    zd = Z_dI(z, m, b, T)
    yc = 1.0 / Z_cI(z, k_c, b_c, T)
    h = ZOH(z)
    return {
        "re_Z_dI": zd.real,
        "re_Y_cI": yc.real,
        "lhs_11": np.cos(np.angle(h)) + 2.0 * zd.real * yc.real / np.abs(h),
    }


def bound_12(w, m, b, T):
    """Right-hand side of (12): ``(1 - cos(angle ZOH)) |ZOH| / (2 Re Z_dI)``.

    The coupling conductance ``Re(1/Z_cI)`` must exceed this at every
    frequency.  ``+inf`` where ``Re Z_dI = 0`` (``b = 0``): unconditional
    stability is then impossible.

    Examples
    --------
    At a quarter of the sampling rate (``w T/2 = pi/4``) the bound is
    ``(1 - cos(pi/4)) cos(pi/4)/(2 b)``:

    >>> import math
    >>> import twoport as tp
    >>> T = 1e-3
    >>> r = tp.bound_12([math.pi / (2 * T)], 0.1, 1.0, T)[0]
    >>> round(float(r), 12) == round((1 - math.cos(math.pi / 4)) * math.cos(math.pi / 4) / 2, 12)
    True
    """
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    num = abs_minus_re(ZOH(z))
    den = 2.0 * Z_dI(z, m, b, T).real
    with np.errstate(divide="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1.0), np.inf)


def bound_12_closed_form(w, b, T):
    """Closed form of (12) for the benchmark device: ``(1 - cos(w T/2)) cos(w T/2) / (2 b)``.

    Independent of the mass ``m``, because ``Re Z_dI = b`` exactly under Tustin's rule.
    """
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    x = 0.5 * v.frequencies(w, T) * T
    if b == 0:
        return np.full_like(x, np.inf)
    return 2.0 * np.sin(0.5 * x) ** 2 * np.cos(x) / (2.0 * b)
