"""The classical passivity condition of Colgate and Schenkel, for comparison.

Colgate and Schenkel (1997) showed that a sampled-data virtual wall
``K + B (1 - z^-1)/T`` (spring ``K`` N/m, damper ``B`` N s/m, backward-difference
velocity), rendered through a zero-order hold on a device with physical
damping ``b`` N s/m, is passive if and only if::

    b > K T / 2 + |B|

The paper's two-port framework asks a different question (stability with
*every* passive operator and environment, through a coupling); this module
lets the book compare the two.
"""

from __future__ import annotations

from . import _validate as v

__all__ = ["colgate_schenkel_passive", "colgate_schenkel_max_stiffness"]


def colgate_schenkel_passive(b: float, K: float, B: float, T: float) -> bool:
    """True where ``b > K T/2 + |B|`` (Colgate and Schenkel's passivity condition).

    Parameters
    ----------
    b : float >= 0
        Device damping (N s/m).
    K : float >= 0
        Wall stiffness (N/m).
    B : float, finite
        Wall damping (N s/m); its magnitude enters.
    T : float > 0
        Sample period (s).

    Returns
    -------
    bool
        Whether the sampled wall is passive.

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    >>> import twoport.passivity as ps
    >>> ps.colgate_schenkel_passive(1.0, 1000.0, 0.0, 1e-3)
    True
    >>> ps.colgate_schenkel_passive(1.0, 2000.0, 0.0, 1e-3)
    False
    """
    b = v.nonnegative("b", b, "N s/m")
    K = v.nonnegative("K", K, "N/m")
    B = v.finite_real("B", B)
    T = v.positive("T", T, "s")
    return b > 0.5 * K * T + abs(B)


def colgate_schenkel_max_stiffness(b: float, T: float, B: float = 0.0) -> float:
    """Supremum of passive wall stiffness, ``K < 2 (b - |B|)/T`` (N/m); 0 when ``|B| >= b``.

    Parameters
    ----------
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    B : float, finite
        Wall damping (N s/m), default 0.

    Returns
    -------
    float
        The supremum of ``K`` (N/m).

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    >>> import twoport.passivity as ps
    >>> ps.colgate_schenkel_max_stiffness(1.0, 1e-3)
    2000.0
    >>> ps.colgate_schenkel_max_stiffness(1.0, 1e-3, B=0.5)
    1000.0
    """
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    B = v.finite_real("B", B)
    return max(0.0, 2.0 * (b - abs(B)) / T)
