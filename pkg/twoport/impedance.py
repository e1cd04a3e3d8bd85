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
    "llewellyn_terms_9",
    "conditions_10_11",
    "bound_12",
    "bound_12_closed_form",
]


def _not_free(k_c, b_c):
    """Reject the coupling that is no coupling: ``k_c = b_c = 0`` leaves the handle a free end."""
    if k_c == 0 and b_c == 0:
        raise ValueError(
            "k_c and b_c cannot both be 0: the coupling would be a free end (Z_cI = 0)"
        )


def Z_cI(z, k_c: float, b_c: float, T: float):
    """Virtual coupling impedance, eq. (8): ``b_c + k_c/s`` with ``s = (z - 1)/T``.

    On the unit circle ``Z_cI = (b_c - k_c T/2) - j (k_c T/2) cot(w T/2)``.

    Parameters
    ----------
    z : complex or array of complex
        Points of the z-plane (on the unit circle for a frequency response).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float >= 0
        Coupling damper (N s/m); ``k_c`` and ``b_c`` not both 0.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        ``Z_cI(z)`` (N s/m), the shape of ``z``.

    Raises
    ------
    ValueError
        If ``k_c``, ``b_c`` or ``T`` is outside its range (the message names it), or
        ``k_c = b_c = 0`` (a free end).

    Examples
    --------
    At a quarter of the sampling rate, ``z = j`` and ``cot(pi/4) = 1``:

    >>> import twoport as tp
    >>> zc = tp.Z_cI(1j, 1000.0, 2.0, 1e-3)
    >>> round(float(zc.real), 9), round(float(zc.imag), 9)
    (1.5, -0.5)
    """
    k_c, b_c, T = v.parameters(k_c=k_c, b_c=b_c, T=T)
    _not_free(k_c, b_c)
    zc = integrator(z, T)  # a new array: scaled in place
    zc *= k_c
    zc += b_c
    return zc


def coupling_conductance(w, k_c: float, b_c: float, T: float):
    """``Re(1/Z_cI)`` on the grid ``w``: the left-hand side of (12).

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float >= 0
        Coupling damper (N s/m); ``k_c`` and ``b_c`` not both 0.
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of float
        The coupling conductance (m/(N s)) at each ``w``.

    Raises
    ------
    ValueError
        If a parameter or ``w`` is outside its range (the message names it), or
        ``k_c = b_c = 0``.

    Examples
    --------
    With ``Z_cI = 1.5 - 0.5j`` at ``w T/2 = pi/4``, ``Re(1/Z_cI) = 1.5/2.5``:

    >>> import math
    >>> import twoport as tp
    >>> round(float(tp.coupling_conductance([math.pi / 2e-3], 1000.0, 2.0, 1e-3)[0]), 9)
    0.6
    """
    T = v.positive("T", T, "s")
    return (1.0 / Z_cI(unit_circle(w, T), k_c, b_c, T)).real


def impedance_interface_hybrid(w, m, b, T, k_c, b_c, sign: str = "corrected") -> TwoPort:
    """Hybrid matrix of the haptic interface (display + coupling), eq. (9).

    ``[F_h, -v_e] = [[Z_dI, ZOH], [h21, 1/Z_cI]] [v_h, F_e]`` with
    ``h21 = -1`` (``sign='corrected'``, the default, derived by cascading (7)
    with the coupling) or ``h21 = +1`` (``sign='printed'``, as printed).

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
    k_c, b_c : float >= 0, not both 0
        Coupling spring (N/m) and damper (N s/m) of (8).
    sign : {'corrected', 'printed'}
        ``h21 = -1`` (derived, the default) or ``+1`` (as printed).

    Returns
    -------
    TwoPort
        The hybrid (``form='h'``) parameters, shape (2, 2, len(w)).

    Raises
    ------
    ValueError
        If a parameter, ``sign`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> import twoport as tp
    >>> H = tp.impedance_interface_hybrid([math.pi / 2e-3], 0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> H.form, H.p.shape
    ('h', (2, 2, 1))
    >>> complex(H.p[1, 0, 0]), round(float(H.p[1, 1, 0].imag), 9)
    ((-1+0j), 0.2)
    """
    v.choice("sign", sign, ("corrected", "printed"))
    T = v.positive("T", T, "s")
    z = unit_circle(w, T)
    h21 = -1.0 if sign == "corrected" else 1.0
    y_c = np.reciprocal(Z_cI(z, k_c, b_c, T))
    return TwoPort(as_matrix(Z_dI(z, m, b, T), ZOH(z), h21, y_c), "h", w)


def llewellyn_terms_9(w, m, b, T, k_c, b_c, sign: str = "corrected"):
    """Llewellyn's three terms (1) of the interface (9), in closed form on the grid ``w``.

    The same quantities as ``llewellyn_terms(impedance_interface_hybrid(w, ...).p)``
    (``Re h11``, ``Re h22`` and ``2 Re h11 Re h22 - |h12 h21| - Re(h12 h21)``),
    in real arithmetic in ``t = tan(w T/2)``, the one transcendental function
    per frequency (as :class:`~twoport.discrete.UnitCircle`): with
    ``K = k_c T/2``, ``a = b_c - K`` and ``c = |ZOH| = 1/sqrt(1 + t^2)``::

        Re h11 = Re Z_dI = b,
        Re h22 = Re(1/Z_cI) = a t^2/(a^2 t^2 + K^2),
        |h12 h21| + Re(h12 h21) = c (1 - c) = c^3 t^2/(1 + c)   (h21 = -1),
                                = c (1 + c)                    (h21 = +1, as printed).

    Why beside the general path: it builds no complex (2, 2, n) matrix (a
    few real arrays instead of a dozen complex ones), several times faster
    and a third of the memory, and ``1 - c`` is written without cancellation
    near DC, where the general path needs :func:`~twoport.llewellyn.abs_plus_re`
    for the same digits.  The general path stays the definition; the tests
    hold the two to the same oracles (mpmath, scikit-rf, each other).

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    m : float > 0
        Device mass (kg; validated, it does not enter: ``Re Z_dI = b``).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    k_c, b_c : float >= 0, not both 0
        Coupling spring (N/m) and damper (N s/m) of (8).
    sign : {'corrected', 'printed'}
        ``h21 = -1`` (derived) or ``+1`` (as printed), as in
        :func:`impedance_interface_hybrid`.

    Returns
    -------
    re11, re22, lhs_minus_rhs : ndarray
        As :func:`~twoport.llewellyn.llewellyn_terms`.

    Raises
    ------
    ValueError
        If a parameter, ``sign`` or ``w`` is outside its range (the message names it), or
        ``k_c = b_c = 0``.

    Examples
    --------
    The closed form equals the general path:

    >>> import numpy as np
    >>> import twoport as tp
    >>> from twoport.llewellyn import llewellyn_terms
    >>> w = np.linspace(100.0, 3000.0, 5)
    >>> fast = tp.llewellyn_terms_9(w, 0.1, 1.0, 1e-3, 9000.0, 10.5)
    >>> slow = llewellyn_terms(tp.impedance_interface_hybrid(w, 0.1, 1.0, 1e-3, 9000.0, 10.5).p)
    >>> all(np.allclose(a, b, rtol=1e-9, atol=0) for a, b in zip(fast, slow))
    True
    """
    v.choice("sign", sign, ("corrected", "printed"))
    _, b, T, k_c, b_c = v.parameters(m=m, b=b, T=T, k_c=k_c, b_c=b_c)
    _not_free(k_c, b_c)
    K = 0.5 * k_c * T
    a = b_c - K
    t2 = v.frequencies(w, T)  # a new array: worked on in place (the time is memory traffic)
    t2 *= 0.5 * T
    np.tan(t2, out=t2)
    t2 *= t2
    re22 = a * t2
    den = a * re22
    den += K * K
    re22 /= den
    c = den  # reused: c = 1/sqrt(1 + t^2)
    np.add(t2, 1.0, out=c)
    np.sqrt(c, out=c)
    np.reciprocal(c, out=c)
    if sign == "corrected":
        rhs = c * c
        rhs *= c
        rhs *= t2
        c += 1.0
        rhs /= c
    else:
        rhs = c + 1.0
        rhs *= c
    diff = np.multiply(re22, 2.0 * b, out=t2)
    diff -= rhs
    return np.full_like(re22, b), re22, diff


def conditions_10_11(w, m, b, T, k_c, b_c):
    """Left-hand sides of the stability conditions (10) and (11) on the grid ``w``.

    Returns
    -------
    dict
        ``re_Z_dI`` and ``re_Y_cI`` (both must be >= 0, eq. 10) and
        ``lhs_11 = cos(angle ZOH) + 2 Re(Z_dI) Re(1/Z_cI) / |ZOH|`` (must be >= 1, eq. 11).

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
    k_c, b_c : float >= 0, not both 0
        Coupling spring (N/m) and damper (N s/m).

    Raises
    ------
    ValueError
        If a parameter or ``w`` is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> import twoport as tp
    >>> c = tp.conditions_10_11([math.pi / 2e-3], 0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> bool(c["re_Z_dI"][0] >= 0 and c["re_Y_cI"][0] >= 0 and c["lhs_11"][0] >= 1)
    True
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
    ndarray of float
        The least coupling conductance (m/(N s)) at each ``w``; ``inf`` where ``b = 0``.

    Raises
    ------
    ValueError
        If a parameter or ``w`` is outside its range (the message names it).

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

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of float
        The bound (m/(N s)) at each ``w``; ``inf`` everywhere when ``b = 0``.

    Raises
    ------
    ValueError
        If ``b``, ``T`` or ``w`` is outside its range (the message names it).

    Examples
    --------
    It equals :func:`bound_12` for the benchmark device:

    >>> import numpy as np
    >>> import twoport as tp
    >>> w = np.linspace(100.0, 3000.0, 5)
    >>> bool(np.allclose(tp.bound_12_closed_form(w, 1.0, 1e-3), tp.bound_12(w, 0.1, 1.0, 1e-3)))
    True
    """
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    x = 0.5 * v.frequencies(w, T) * T
    if b == 0:
        return np.full_like(x, np.inf)
    return 2.0 * np.sin(0.5 * x) ** 2 * np.cos(x) / (2.0 * b)
