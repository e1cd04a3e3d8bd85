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

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as v
from .admittance import admittance_interface_alt_hybrid
from .design import design_admittance, max_stiffness_coupling
from .discrete import w_grid
from .immittance import TwoPort
from .impedance import impedance_interface_hybrid

__all__ = [
    "ZWidth",
    "z_width",
    "impedance_zwidth",
    "admittance_zwidth",
    "zwidth_db",
    "ZWidthSweep",
    "impedance_zwidth_sweep",
    "admittance_zwidth_sweep",
]


@dataclass(frozen=True)
class ZWidth:
    """Impedances (N s/m, complex, per frequency) presented with a free and a rigid environment.

    Parameters
    ----------
    w : ndarray of float
        Angular frequencies (rad/s).
    Z_free : ndarray of complex
        Driving-point impedance with a free environment, ``Z_e = 0`` (N s/m).
    Z_rigid : ndarray of complex
        Driving-point impedance with a rigid environment, ``Z_e = inf`` (N s/m).

    Examples
    --------
    >>> import numpy as np
    >>> from twoport.zwidth import ZWidth
    >>> zw = ZWidth(np.array([1.0]), np.array([2.0 + 0j]), np.array([8.0 + 0j]))
    >>> float(zw.ratio[0])
    4.0
    """

    w: np.ndarray
    Z_free: np.ndarray
    Z_rigid: np.ndarray

    @property
    def ratio(self):
        """``|Z_rigid| / |Z_free|`` per frequency: the Z-width as a dimensionless span."""
        return np.abs(self.Z_rigid) / np.abs(self.Z_free)


def z_width(tp: TwoPort) -> ZWidth:
    """Free and rigid driving-point impedances of any interface two-port.

    Parameters
    ----------
    tp : TwoPort
        The interface, port 1 at the operator, port 2 at the environment.

    Returns
    -------
    ZWidth

    Raises
    ------
    TypeError
        If ``tp`` is not a :class:`~twoport.immittance.TwoPort`.

    Examples
    --------
    The impedance display alone: free, the operator feels ``Z_dI``:

    >>> import math
    >>> import twoport as tp
    >>> zw = tp.z_width(tp.impedance_display_hybrid([math.pi / 2e-3], 0.1, 1.0, 1e-3))
    >>> bool(abs(zw.Z_free[0] - (1 + 200j)) < 1e-9)
    True
    """
    if not isinstance(tp, TwoPort):
        raise TypeError(f"tp must be a TwoPort, got {type(tp).__name__}")
    return ZWidth(tp.w, tp.input_impedance(Z_L=0.0), tp.input_impedance(Z_L=np.inf))


def impedance_zwidth(w, m, b, T, k_c, b_c) -> ZWidth:
    """Z-width of the impedance display with its spring-damper coupling.

    ``Z_free = Z_dI`` and ``Z_rigid = Z_dI + ZOH Z_cI``.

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

    Returns
    -------
    ZWidth

    Raises
    ------
    ValueError
        If a parameter or ``w`` is outside its range (the message names it).

    Examples
    --------
    At ``z = j``: ``Z_dI = 1 + 200j``, ``ZOH Z_cI = (0.5 - 0.5j)(1.5 - 0.5j) = 0.5 - 1j``:

    >>> import math
    >>> import twoport as tp
    >>> zw = tp.impedance_zwidth([math.pi / 2e-3], 0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> bool(abs(zw.Z_rigid[0] - (1.5 + 199j)) < 1e-9)
    True
    """
    return z_width(impedance_interface_hybrid(w, m, b, T, k_c, b_c))


def admittance_zwidth(w, m, b, T, K_p, K_i, m_c, b_c) -> ZWidth:
    """Z-width of the admittance display with its mass-damper coupling.

    ``Z_free = 1/(1/Z_dA + T/Z_cA)`` and ``Z_rigid = Z_dA``.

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
    K_p : float >= 0
        Proportional gain (N s/m).
    K_i : float >= 0
        Integral gain (N/m).
    m_c : float > 0 or inf
        Coupling mass (kg); ``inf`` is a pure damper.
    b_c : float > 0
        Coupling damper (N s/m).

    Returns
    -------
    ZWidth

    Raises
    ------
    ValueError
        If a parameter or ``w`` is outside its range (the message names it).

    Examples
    --------
    The coupling lowers the free-motion impedance below the rigid edge ``Z_dA``:

    >>> import math
    >>> import twoport as tp
    >>> zw = tp.admittance_zwidth([math.pi / 2e-3], 0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, 4000.0)
    >>> bool(abs(zw.Z_free[0]) < abs(zw.Z_rigid[0]))
    True
    """
    return z_width(admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, m_c, b_c))


def zwidth_db(zw: ZWidth):
    """``20 log10 |Z_rigid/Z_free|`` per frequency (dB).

    Parameters
    ----------
    zw : ZWidth

    Returns
    -------
    ndarray of float
        The span (dB) per frequency.

    Raises
    ------
    TypeError
        If ``zw`` is not a :class:`ZWidth`.

    Examples
    --------
    >>> import numpy as np
    >>> from twoport.zwidth import ZWidth, zwidth_db
    >>> float(zwidth_db(ZWidth(np.array([1.0]), np.array([1.0 + 0j]), np.array([10.0 + 0j])))[0])
    20.0
    """
    if not isinstance(zw, ZWidth):
        raise TypeError(f"zw must be a ZWidth, got {type(zw).__name__}")
    return 20.0 * np.log10(zw.ratio)


@dataclass(frozen=True)
class ZWidthSweep:
    """Designed couplings and their Z-widths as one parameter varies.

    Attributes
    ----------
    param : str
        The varied parameter (a name of the display's parameters).
    values : ndarray
        Its values.
    designs : list
        The coupling designed at each value (:class:`~twoport.design.ImpedanceDesign`
        or :class:`~twoport.design.AdmittanceDesign`).
    zwidths : list
        The :class:`ZWidth` at each value (on ``w_grid(T, n)`` of that value's
        ``T``), or ``None`` where the design is infeasible.

    Examples
    --------
    >>> import twoport as tp
    >>> s = tp.impedance_zwidth_sweep(0.1, 1.0, 1e-3, "b", [0.0, 1.0], n=10)
    >>> s.param, [d.feasible for d in s.designs], s.zwidths[0] is None
    ('b', [False, True], True)
    """

    param: str
    values: np.ndarray
    designs: list
    zwidths: list


def _sweep(base, vary, values, design, zwidth, n, w_min_hz):
    v.choice("vary", vary, tuple(sorted(base)))
    values = v.real_array("values", values).reshape(-1)
    n = v.integer("n", n, 2, v.N_MAX)
    # w_min_hz up front, against every sample period of the sweep (named as given, in Hz).
    for T in values if vary == "T" else [base["T"]]:
        T = v.positive("T", T, "s")
        if w_min_hz is not None:
            v.frequency("w_min_hz", w_min_hz, T, hz=True)
    designs, zws = [], []
    for x in values:
        p = {**base, vary: float(x)}
        d = design(p)
        designs.append(d)
        if not d.feasible:
            zws.append(None)
            continue
        w_min = (
            None
            if w_min_hz is None
            else 2.0 * math.pi * v.frequency("w_min_hz", w_min_hz, p["T"], hz=True)
        )
        zws.append(zwidth(w_grid(p["T"], n, w_min=w_min), p, d))
    return ZWidthSweep(vary, values, designs, zws)


def impedance_zwidth_sweep(m, b, T, vary, values, n=1000, w_min_hz=None) -> ZWidthSweep:
    """Z-width of the impedance display with its stiffest coupling, as ``vary`` ('m', 'b' or 'T')
    takes ``values``.

    The trade-off of the paper's observations after (10)-(11): device damping
    ``b`` buys stiffness (``k_c,max = 2 KAPPA_STAR b/T``), a slower sample
    rate costs it.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    vary : {'b', 'm', 'T'}
        The parameter that takes ``values``.
    values : array of float
        Its values (in its own range, in its unit).
    n : int, 2 <= n <= 10**7
        Grid points of each Z-width (``w_grid(T, n)``).
    w_min_hz : float, in (0, 1/(2 T)), optional
        Lowest frequency of the grids (Hz), checked against every ``T`` of the sweep.

    Returns
    -------
    ZWidthSweep

    Raises
    ------
    ValueError
        If a parameter, ``vary``, ``values``, ``n`` or ``w_min_hz`` is outside its range (the
        message names it).

    Examples
    --------
    Doubling ``b`` doubles the stiffest coupling:

    >>> import twoport as tp
    >>> s = tp.impedance_zwidth_sweep(0.1, 1.0, 1e-3, "b", [1.0, 2.0], n=10)
    >>> round(s.designs[1].k_c_max / s.designs[0].k_c_max, 9)
    2.0
    """
    return _sweep(
        {"m": m, "b": b, "T": T},
        vary,
        values,
        lambda p: max_stiffness_coupling(p["m"], p["b"], p["T"]),
        lambda w, p, d: impedance_zwidth(w, p["m"], p["b"], p["T"], d.k_c_max, d.b_c),
        n,
        w_min_hz,
    )


def admittance_zwidth_sweep(m, b, T, K_p, K_i, vary, values, n=1000, w_min_hz=None) -> ZWidthSweep:
    """Z-width of the admittance display with its least-damping pure damper, as ``vary`` takes
    ``values``.

    ``vary`` is one of 'm', 'b', 'T', 'K_p', 'K_i': the inner-loop gain
    trade-off of the paper's observations after (19)-(20) (the free-motion
    floor ``b_c,min`` against the rigid edge ``Z_dA``).

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain (N s/m).
    K_i : float >= 0
        Integral gain (N/m).
    vary : {'K_i', 'K_p', 'T', 'b', 'm'}
        The parameter that takes ``values``.
    values : array of float
        Its values (in its own range, in its unit).
    n : int, 2 <= n <= 10**7
        Grid points of each Z-width (``w_grid(T, n)``).
    w_min_hz : float, in (0, 1/(2 T)), optional
        Lowest frequency of the grids (Hz), checked against every ``T`` of the sweep.

    Returns
    -------
    ZWidthSweep

    Raises
    ------
    ValueError
        If a parameter, ``vary``, ``values``, ``n`` or ``w_min_hz`` is outside its range (the
        message names it).

    Examples
    --------
    A stiffer velocity loop raises the free-motion floor ``b_c,min``:

    >>> import twoport as tp
    >>> s = tp.admittance_zwidth_sweep(0.1, 1.0, 1e-3, 20.0, 500.0, "K_p", [20.0, 40.0], n=10)
    >>> [round(d.b_c_min, 6) for d in s.designs]
    [3950.0, 7950.0]
    """
    return _sweep(
        {"m": m, "b": b, "T": T, "K_p": K_p, "K_i": K_i},
        vary,
        values,
        lambda p: design_admittance(p["m"], p["b"], p["T"], p["K_p"], p["K_i"], math.inf),
        lambda w, p, d: admittance_zwidth(
            w, p["m"], p["b"], p["T"], p["K_p"], p["K_i"], math.inf, d.b_c_min
        ),
        n,
        w_min_hz,
    )
