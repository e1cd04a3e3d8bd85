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
    """True where ``b > K T/2 + |B|`` (Colgate and Schenkel's passivity condition)."""
    b = v.nonnegative("b", b, "N s/m")
    K = v.nonnegative("K", K, "N/m")
    B = v.finite_real("B", B)
    T = v.positive("T", T, "s")
    return b > 0.5 * K * T + abs(B)


def colgate_schenkel_max_stiffness(b: float, T: float, B: float = 0.0) -> float:
    """Supremum of passive wall stiffness, ``K < 2 (b - |B|)/T`` (N/m); 0 when ``|B| >= b``."""
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    B = v.finite_real("B", B)
    return max(0.0, 2.0 * (b - abs(B)) / T)
