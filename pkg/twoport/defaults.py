"""Documented default parameters for the benchmark (the paper prints none).

Every function of the library takes its parameters explicitly; these
dictionaries exist so that the book, the CLI examples, the figures and the
toy all use the same numbers, stated once, in SI units.

``IMPEDANCE``
    A light desktop impedance display, in the class of a PHANToM-style
    device: effective mass ``m = 0.1`` kg, viscous damping ``b = 1.0``
    N s/m, servo rate 1 kHz (``T = 1e-3`` s).
``ADMITTANCE``
    The same device closed in a PI velocity loop: ``K_p = 20`` N s/m (a
    velocity bandwidth ``K_p/m = 200`` rad/s, about 32 Hz) and
    ``K_i = 500`` N/m (integral corner ``K_i/K_p = 25`` rad/s).  These
    satisfy the requirements found in this book: the inner loop is stable
    and ``b + K_p - K_i T > 0``.
"""

from __future__ import annotations

__all__ = ["IMPEDANCE", "ADMITTANCE", "UNITS"]

#: Benchmark device for the impedance display (kg, N s/m, s).
IMPEDANCE = {"m": 0.1, "b": 1.0, "T": 1e-3}

#: The same device under a PI velocity loop (adds N s/m, N/m).
ADMITTANCE = {"m": 0.1, "b": 1.0, "T": 1e-3, "K_p": 20.0, "K_i": 500.0}

#: Units of every parameter name used in the library.
UNITS = {
    "m": "kg",
    "b": "N s/m",
    "T": "s",
    "k_c": "N/m",
    "b_c": "N s/m",
    "m_c": "kg",
    "K_p": "N s/m",
    "K_i": "N/m",
    "w": "rad/s",
}
