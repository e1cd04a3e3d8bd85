"""Terminations of the sampled-data loop: the passive operator grip and the passive discrete
environment."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .. import _validate as check

__all__ = ["Human", "GRIPS", "Environment"]

#: The environment kinds (see :class:`Environment`).
ENV_KINDS = ("free", "rigid", "wall", "mass")


@dataclass(frozen=True)
class Human:
    """A passive operator grip: hand mass ``m_h`` (kg) on the handle, damper ``b_h`` (N s/m) and
    spring ``k_h`` (N/m) to a fixed hand anchor.

    All three are >= 0 and finite; ``Human()`` is no contact.

    Parameters
    ----------
    m_h : float >= 0
        Hand mass on the handle (kg).
    b_h : float >= 0
        Damper from the handle to the hand anchor (N s/m).
    k_h : float >= 0
        Spring from the handle to the hand anchor (N/m).

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    >>> from twoport.sampled import GRIPS, Human
    >>> Human().label()
    'no contact'
    >>> GRIPS["firm"].label()
    'm_h=0.3 kg, b_h=10 N s/m, k_h=2e+03 N/m'
    """

    m_h: float = 0.0
    b_h: float = 0.0
    k_h: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "m_h", check.nonnegative("m_h", self.m_h, "kg"))
        object.__setattr__(self, "b_h", check.nonnegative("b_h", self.b_h, "N s/m"))
        object.__setattr__(self, "k_h", check.nonnegative("k_h", self.k_h, "N/m"))

    def label(self) -> str:
        """A short description, 3 significant digits; values below 1e-4 kg, 1e-3 N s/m, 0.1 N/m
        print as 0."""
        m_h, b_h, k_h = _tiny(self.m_h, 1e-4), _tiny(self.b_h, 1e-3), _tiny(self.k_h, 0.1)
        if m_h == 0 and b_h == 0 and k_h == 0:
            return "no contact"
        return f"m_h={m_h:.3g} kg, b_h={b_h:.3g} N s/m, k_h={k_h:.3g} N/m"


def _tiny(x, eps):
    return 0.0 if abs(x) < eps else x


#: Named grips from no contact to a stiff grip (all inside :data:`DEFAULT_FAMILY`).
GRIPS = {
    "none": Human(),
    "light": Human(0.05, 1.0, 100.0),
    "firm": Human(0.3, 10.0, 2000.0),
    "stiff": Human(1.0, 50.0, 1e5),
}


@dataclass(frozen=True)
class Environment:
    """A passive discrete virtual environment.

    ``kind`` is ``'free'`` (``F_e = 0``), ``'rigid'`` (``v_e = 0``),
    ``'wall'`` (spring ``K_e`` N/m and damper ``B_e`` N s/m to ground,
    trapezoidal rule, an impedance-type environment) or ``'mass'`` (a
    virtual mass ``m_e`` kg, trapezoidal rule, an admittance-type
    environment).  Use the constructors :meth:`free`, :meth:`rigid`,
    :meth:`wall`, :meth:`mass`.

    Parameters
    ----------
    kind : {'free', 'rigid', 'wall', 'mass'}
        The environment.
    K_e : float >= 0
        Wall spring (N/m); only for ``kind='wall'``.
    B_e : float >= 0
        Wall damper (N s/m); only for ``kind='wall'``.
    m_e : float > 0 (``kind='mass'``), else inf
        Virtual mass (kg); only for ``kind='mass'``.

    Raises
    ------
    ValueError
        If ``kind`` is not one of the four, a parameter is outside its range, or given for
        another kind (the message names it).

    Examples
    --------
    >>> from twoport.sampled import Environment
    >>> Environment.wall(1000.0, 2.0).label()
    'wall K_e=1e+03 N/m, B_e=2 N s/m'
    >>> Environment.rigid().kind
    'rigid'
    """

    kind: str
    K_e: float = 0.0
    B_e: float = 0.0
    m_e: float = math.inf

    def __post_init__(self):
        if self.kind not in ENV_KINDS:
            raise ValueError(f"environment kind must be one of {ENV_KINDS}, got {self.kind!r}")
        object.__setattr__(self, "K_e", check.nonnegative("K_e", self.K_e, "N/m"))
        object.__setattr__(self, "B_e", check.nonnegative("B_e", self.B_e, "N s/m"))
        if self.kind == "mass":
            object.__setattr__(self, "m_e", check.positive("m_e", self.m_e, "kg"))
        else:
            object.__setattr__(self, "m_e", check.positive_or_inf("m_e", self.m_e, "kg"))
        if self.kind != "wall" and (self.K_e != 0 or self.B_e != 0):
            raise ValueError(f"K_e and B_e apply only to kind='wall', got kind={self.kind!r}")
        if self.kind != "mass" and not math.isinf(self.m_e):
            raise ValueError(f"m_e applies only to kind='mass', got kind={self.kind!r}")

    @classmethod
    def free(cls):
        """Free space: the environment exerts no force."""
        return cls("free")

    @classmethod
    def rigid(cls):
        """A rigid constraint: the environment side of the coupling does not move."""
        return cls("rigid")

    @classmethod
    def wall(cls, K_e: float, B_e: float = 0.0):
        """A virtual wall, ``Z_e = B_e + K_e (T/2)(z + 1)/(z - 1)`` (passive for all ``K_e, B_e >=
        0``)."""
        return cls("wall", K_e=K_e, B_e=B_e)

    @classmethod
    def mass(cls, m_e: float):
        """A virtual mass (admittance-type environment), ``Y_e = (T/(2 m_e))(z + 1)/(z - 1)``."""
        return cls("mass", m_e=m_e)

    def label(self) -> str:
        """A short description, 3 significant digits; values below 0.1 N/m and 1e-3 N s/m print as
        0."""
        if self.kind == "wall":
            return f"wall K_e={_tiny(self.K_e, 0.1):.3g} N/m, B_e={_tiny(self.B_e, 1e-3):.3g} N s/m"
        if self.kind == "mass":
            return f"virtual mass m_e={self.m_e:.3g} kg"
        return self.kind
