"""Verdicts on a toy run: what the run did (:func:`judge`), and what the library says of its
coupling (:func:`library_verdict`).

:func:`judge` reads a run after the hand has stopped and gives one of four
verdicts:

* ``'stable'``: the device comes to rest, or its motion decays, with no
  limiter engaged at the end;
* ``'saturated'``: bounded by a nonlinearity: resting with the actuator at
  its force limit ``F_max``, or a limit cycle held by the force limit, the
  proxy's speed limit or a contact that is lost and found again (chatter);
* ``'diverged'``: the motion grows with nothing to bound it, or the state
  stopped being finite;
* ``'undetermined'``: too little of the run after the hand stopped to tell.

The growth rate is :func:`twoport.sampled.growth_rate` (the one fit of the
package) of the device's speed over eight windows from ``t_hold + 0.1 s``.
:func:`library_verdict` sets beside it the bound (12) or (21) and the exact
sampled-data loop of :mod:`twoport.sampled` for the scenario's own grip and
wall.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..sampled.timeseries import growth_rate
from .scene import Scenario, exact_environment, wall_is_active

__all__ = ["VERDICTS", "SETTLE_SPEED", "judge", "LibraryVerdict", "library_verdict"]

#: The four verdicts of :func:`judge`.
VERDICTS = ("stable", "saturated", "diverged", "undetermined")
#: m/s: below this RMS speed (last window) the device is at rest.
SETTLE_SPEED = 1e-5
_N_WINDOWS = 8
_MIN_PER_WINDOW = 4
_SETTLE_DELAY = 0.1  # s after the hand stops before the verdict looks


def judge(s: Scenario, t, vel, contact, saturated, failed=None):
    """The verdict on a run: ``(verdict, growth, reason)``; see the module docstring.

    ``t`` (n,), ``vel`` (n, 2), ``contact`` and ``saturated`` (n,) are the
    run's samples; ``failed`` the engine's reason for stopping (a non-finite
    state) or None.  ``growth`` (1/s) is the fitted rate of the device's
    speed over the later half of the windows (``nan`` when undetermined,
    ``-inf`` when the device is exactly at rest).

    Parameters
    ----------
    s : Scenario
        The run's scenario (its ``T``, the hand's last waypoint).
    t : array of float, shape (n,)
        Sample times (s).
    vel : array of float, shape (n, 2)
        Device velocity (m/s).
    contact, saturated : array of bool, shape (n,)
        Whether the proxy touched a wall, a limiter engaged, per sample.
    failed : str or None
        The engine's reason for stopping.

    Returns
    -------
    verdict : str
        One of :data:`VERDICTS`.
    growth : float
        The fitted rate (1/s).
    reason : str

    Examples
    --------
    A device that never moves has come to rest:

    >>> import numpy as np
    >>> from twoport.toy import Scenario, judge
    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> z = np.zeros(len(t), dtype=bool)
    >>> judge(Scenario(), t, np.zeros((len(t), 2)), z, z)[:2]
    ('stable', -inf)
    """
    if failed is not None:
        return "diverged", math.nan, failed
    t = np.asarray(t, dtype=float)
    t_a = s.t_hold + _SETTLE_DELAY
    sel = t >= t_a - 1e-12
    n = int(np.count_nonzero(sel))
    if n < _N_WINDOWS * _MIN_PER_WINDOW:
        return (
            "undetermined",
            math.nan,
            (
                f"too short to tell: {n} samples after the hand stopped (+{_SETTLE_DELAY:g} s), "
                f"the verdict needs "
                f"{_N_WINDOWS * _MIN_PER_WINDOW} ({_N_WINDOWS} windows of {_MIN_PER_WINDOW})"
            ),
        )
    w = n // _N_WINDOWS
    speed = np.hypot(vel[sel, 0], vel[sel, 1])[: w * _N_WINDOWS]
    tt = t[sel][: w * _N_WINDOWS]
    rms = np.sqrt(np.mean(speed.reshape(_N_WINDOWS, w) ** 2, axis=1))
    half = slice(_N_WINDOWS // 2, None)
    if np.all(rms[half] > 0):
        growth = growth_rate(tt, speed, n_windows=_N_WINDOWS, fit_from=0.5)
    else:
        growth = -math.inf
    sat = np.asarray(saturated, dtype=bool)[sel][: w * _N_WINDOWS].reshape(_N_WINDOWS, w)
    c = np.asarray(contact, dtype=bool)[sel]
    chatter = bool(np.any(c[:-1] & ~c[1:])) if n > 1 else False
    late_sat = bool(np.any(sat[half]))
    at_rest = rms[-1] <= SETTLE_SPEED
    if at_rest:
        if np.any(sat[-1]):
            return (
                "saturated",
                growth,
                (
                    f"the device rests (RMS speed {rms[-1]:.3g} m/s) with the actuator at its "
                    f"force limit F_max"
                ),
            )
        return (
            "stable",
            growth,
            f"the device has come to rest (RMS speed {rms[-1]:.3g} m/s in the last window)",
        )
    if late_sat or chatter:
        what = (
            "a limiter (actuator force F_max or proxy speed)"
            if late_sat
            else "the unilateral contact (chatter)"
        )
        return (
            "saturated",
            growth,
            (f"a limit cycle: the device keeps moving (RMS {rms[-1]:.3g} m/s), bounded by {what}"),
        )
    if growth > 0:
        return (
            "diverged",
            growth,
            (
                f"the device still moves (RMS {rms[-1]:.3g} m/s) and its motion grows "
                f"({growth:.3g} 1/s) with nothing to bound it"
            ),
        )
    return "stable", growth, f"the device's motion decays ({growth:.3g} 1/s)"


@dataclass(frozen=True)
class LibraryVerdict:
    """What the library says about a scenario's coupling.

    ``bound``: :func:`twoport.check_impedance` / :func:`twoport.check_admittance`
    (the paper's bound (12) / (21): unconditionally stable?), with its
    ``bound_reason``.  ``exact``: the exact sampled-data loop of
    :mod:`twoport.sampled` for this grip, stable both in steady contact with
    this environment (``contact_radius``, :func:`twoport.sampled.closed_loop_poles`)
    and in free space (``free_radius``; a unilateral wall lets the device
    leave it).  For the impedance display the toy's free space also has the
    massless proxy's own mode, the zero ``z = 1 - k_c T/b_c`` of (8), which
    ``free_radius`` includes.  ``exact_rate = log(max radius)/T`` (1/s).
    ``worst``: :func:`twoport.sampled.worst_termination` over the default
    family of passive terminations (``None`` unless asked for).
    ``active_wall``: the penalty wall has ``b_w < k_w T/2``
    (:func:`twoport.toy.wall_is_active`); the exact verdict is then for that
    active wall, as the engine simulates it.

    Parameters
    ----------
    bound : bool
    bound_reason : str
    exact : bool
    contact_radius, free_radius : float >= 0
    exact_rate : float
        1/s.
    worst : WorstCase or None
    active_wall : bool

    Examples
    --------
    See :func:`library_verdict`.
    """

    bound: bool
    bound_reason: str
    exact: bool
    contact_radius: float
    free_radius: float
    exact_rate: float
    worst: object = field(default=None)
    active_wall: bool = False


def library_verdict(s: Scenario, worst: bool = False) -> LibraryVerdict:
    """The bound's and the exact sampled-data analysis's verdicts for the coupling, grip and
    environment of ``s``.

    The toy's penalty wall ``(k_w, b_w)`` is the trapezoidal wall of
    :mod:`twoport.sampled` with ``K_e = k_w``, ``B_e = b_w - k_w T/2``
    (:func:`twoport.toy.penalty_wall`), analysed as simulated: for
    ``b_w < k_w T/2`` an active wall (``active_wall``).  ``worst=True`` adds the worst
    termination of the default family (a search, about 0.1-1 s).

    Parameters
    ----------
    s : Scenario
    worst : bool
        Also search the default family's worst termination.

    Returns
    -------
    LibraryVerdict

    Raises
    ------
    ValueError
        If ``s`` is not a :class:`Scenario`.

    Examples
    --------
    The firm grip on the rigid wall with the stiffest coupling: the bound and the exact loop
    agree:

    >>> from twoport.toy import library_verdict, push_scenario
    >>> lv = library_verdict(push_scenario("impedance", "firm", "rigid"))
    >>> lv.bound, lv.exact, lv.active_wall, round(lv.contact_radius, 4)
    (True, True, False, 0.9849)
    """
    from .. import sampled as sim
    from ..design import check_admittance, check_impedance

    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    s = s.designed()
    iface: sim.ImpedanceInterface | sim.AdmittanceInterface
    assert s.b_c is not None  # designed(): the coupling is set (k_c for the impedance display)
    if s.display == "impedance":
        assert s.k_c is not None
        chk = check_impedance(s.m, s.b, s.T, s.k_c, s.b_c)
        iface = sim.ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c)
    else:
        chk = check_admittance(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
        iface = sim.AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
    env = exact_environment(s)
    human = s.grip
    r_contact = float(sim.closed_loop_poles(iface, human, env).radius)
    r_free = float(sim.closed_loop_poles(iface, human, sim.Environment.free()).radius)
    if s.display == "impedance":
        assert s.k_c is not None
        r_free = max(r_free, abs(1.0 - s.k_c * s.T / s.b_c))
    r = max(r_contact, r_free)
    rate = math.log(r) / s.T if r > 0 else -math.inf
    wc = sim.worst_termination(iface) if worst else None
    return LibraryVerdict(
        bool(chk.unconditionally_stable),
        chk.reason,
        bool(r < 1.0),
        r_contact,
        r_free,
        rate,
        wc,
        wall_is_active(s),
    )
