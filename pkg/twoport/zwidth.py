"""Z-width (Section II.D and IV): the range of impedance an interface presents.

The operator at port 1 feels the driving-point impedance of the interface
terminated by the environment.  Its two extremes are a free environment
(``Z_e = 0``) and a rigid one (``Z_e = inf``):

* impedance display + spring-damper (9): ``Z_free = Z_dI``,
  ``Z_rigid = Z_dI + ZOH Z_cI`` (the coupling caps the stiffness);
* admittance display + mass-damper (18): ``Z_free = 1/(1/Z_dA + T/Z_cA)``
  (the coupling sets a floor on free-motion impedance), ``Z_rigid = Z_dA``.

These two terminations delimit the Z-width of Colgate and Brown [12]: the
range from the softest to the stiffest environment the interface can
present.  The edges are not ordered in magnitude at every frequency: near
the resonance of the coupling spring with the device mass the rigid edge of
the impedance display can have a *smaller* magnitude than the free one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .admittance import admittance_interface_alt_hybrid
from .immittance import TwoPort
from .impedance import impedance_interface_hybrid

__all__ = ["ZWidth", "z_width", "impedance_zwidth", "admittance_zwidth", "zwidth_db"]


@dataclass(frozen=True)
class ZWidth:
    """Impedances (N s/m, complex, per frequency) presented with a free and a rigid environment."""

    w: np.ndarray
    Z_free: np.ndarray
    Z_rigid: np.ndarray

    @property
    def ratio(self):
        """``|Z_rigid| / |Z_free|`` per frequency: the Z-width as a dimensionless span."""
        return np.abs(self.Z_rigid) / np.abs(self.Z_free)


def z_width(tp: TwoPort) -> ZWidth:
    """Free and rigid driving-point impedances of any interface two-port."""
    return ZWidth(tp.w, tp.input_impedance(Z_L=0.0), tp.input_impedance(Z_L=np.inf))


def impedance_zwidth(w, m, b, T, k_c, b_c) -> ZWidth:
    """Z-width of the impedance display with its spring-damper coupling."""
    return z_width(impedance_interface_hybrid(w, m, b, T, k_c, b_c))


def admittance_zwidth(w, m, b, T, K_p, K_i, m_c, b_c) -> ZWidth:
    """Z-width of the admittance display with its mass-damper coupling."""
    return z_width(admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, m_c, b_c))


def zwidth_db(zw: ZWidth):
    """``20 log10 |Z_rigid/Z_free|`` per frequency (dB)."""
    return 20.0 * np.log10(zw.ratio)
