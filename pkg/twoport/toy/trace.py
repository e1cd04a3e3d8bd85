"""Headless runs of the engine: ``run(scenario) -> Trace``, and a run started in steady contact

(:func:`contact_run`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import _validate as v
from .engine import Engine, record_array
from .scene import PROXY_RADIUS, PUSH_FACE_X, Scenario
from .verdict import judge

__all__ = ["Trace", "run", "contact_run"]


@dataclass(frozen=True)
class Trace:
    """One toy run, sampled at ``t = k T`` (k = 0..n).

    ``x_device``, ``v_device``, ``x_proxy``, ``x_hand`` (n+1, 2) in m and
    m/s; ``F_device`` (n+1, 2): the actuator force ``F_d[k]`` (N) held on
    ``[kT, (k+1)T)`` after the limit ``F_max`` (the device feels ``-F_d``; the
    last row repeats the last held force); ``F_hand`` (n+1, 2): the grip's
    force on the device at ``kT`` (N); ``energy`` (n+1,): the energy meter
    (J, :mod:`twoport.toy.engine`); ``contact``: the proxy touched a wall in
    period k; ``saturated``: a limiter engaged in period k (``F_max`` or
    :data:`~twoport.toy.V_MAX`).  A run whose state stopped being finite
    ends at the last finite sample.

    ``verdict`` is one of :data:`twoport.toy.VERDICTS` (:func:`twoport.toy.judge`),
    with the fitted ``growth`` (1/s) and the ``reason``.

    Parameters
    ----------
    scenario : Scenario
        The run's scenario.
    t : ndarray of float, shape (n+1,)
        Sample times (s).
    x_device, v_device, x_proxy, x_hand : ndarray of float, shape (n+1, 2)
        Positions (m) and the device's velocity (m/s).
    F_device, F_hand : ndarray of float, shape (n+1, 2)
        Actuator and grip forces (N).
    energy : ndarray of float, shape (n+1,)
        The energy meter (J).
    contact, saturated : ndarray of bool, shape (n+1,)
        Per period.
    verdict : str
        One of :data:`twoport.toy.VERDICTS`.
    growth : float
        Fitted rate (1/s).
    reason : str

    Examples
    --------
    >>> from twoport.toy import push_scenario, run
    >>> tr = run(push_scenario("impedance", "firm", "rigid", hold=0.5))
    >>> tr.stable, tr.x_device.shape == (len(tr.t), 2)
    (True, True)
    """

    scenario: Scenario
    t: np.ndarray
    x_device: np.ndarray
    v_device: np.ndarray
    x_proxy: np.ndarray
    x_hand: np.ndarray
    F_device: np.ndarray
    F_hand: np.ndarray
    energy: np.ndarray
    contact: np.ndarray
    saturated: np.ndarray
    verdict: str = ""
    growth: float = math.nan
    reason: str = ""

    @property
    def stable(self) -> bool:
        """The run settled: it came to rest or decays (verdict 'stable')."""
        return self.verdict == "stable"

    @property
    def diverged(self) -> bool:
        """The motion grows unbounded or the state stopped being finite (verdict 'diverged')."""
        return self.verdict == "diverged"

    @property
    def bounded_by_limiter(self) -> bool:
        """Held by a nonlinearity: at the force limit, or a limit cycle (verdict 'saturated')."""
        return self.verdict == "saturated"

    @property
    def penetration(self) -> np.ndarray:
        """How far (m) the device is beyond the point where the proxy touches the block's face,

        along x.
        """
        return self.x_device[:, 0] - (PUSH_FACE_X - PROXY_RADIUS)

    def energy_generated(self, t0: float | None = None) -> float:
        """Net energy (J) the controller has put into the device since ``t0``.

        ``t0`` in s, by default ``t_hold + 0.1``; the energy is ``-(energy[-1] - energy(t0))``.
        """
        t0 = self.scenario.t_hold + 0.1 if t0 is None else v.finite_real("t0", t0)
        i = int(np.searchsorted(self.t, t0 - 1e-12))
        if i >= len(self.t):
            raise ValueError(
                f"t0 must be within the run (ends at {self.t[-1]:.6g} s), got {t0:.6g}"
            )
        return float(self.energy[i] - self.energy[-1])

    def rendered_stiffness(self, t0: float, t1: float | None = None) -> float:
        """Mean actuator force over the mean device penetration beyond the proxy's touching point,
        on ``[t0, t1]`` (N/m).

        For a push into the block's face along x: the stiffness the hand
        feels, the coupling in series with the wall.
        """
        t1 = self.t[-1] if t1 is None else t1
        sel = (self.t >= t0 - 1e-12) & (self.t <= t1 + 1e-12)
        if not np.any(sel):
            raise ValueError(
                f"the window [{t0:.6g}, {t1:.6g}] s contains no samples "
                f"(run ends at {self.t[-1]:.6g} s)"
            )
        pen = float(np.mean(self.penetration[sel]))
        if pen <= 0:
            raise ValueError(f"the device is not inside the wall on [{t0:.6g}, {t1:.6g}] s")
        return float(np.mean(self.F_device[sel, 0])) / pen


def _trace(s, eng, rec, t0=0.0):
    st = eng.state()
    rec.append(
        st["x_device"]
        + st["v_device"]
        + st["x_proxy"]
        + st["x_hand"]
        + st["F_device"]
        + st["F_hand"]
        + (st["energy"], st["contact"], st["saturated"])
    )
    a = record_array(rec)
    if eng.failed is not None:  # keep the finite samples only
        ok = np.all(np.isfinite(np.array(rec, dtype=float)), axis=1)
        a = a[: int(np.argmin(ok)) if not np.all(ok) else len(a)]
    t = t0 + np.arange(len(a)) * s.T
    contact = a["contact"] != 0
    sat = a["saturated"] != 0
    verdict, growth, reason = judge(s, t, a["v_device"], contact, sat, eng.failed)
    return Trace(
        s,
        t,
        a["x_device"],
        a["v_device"],
        a["x_proxy"],
        a["x_hand"],
        a["F_device"],
        a["F_hand"],
        a["energy"],
        contact,
        sat,
        verdict,
        growth,
        reason,
    )


def run(scenario: Scenario) -> Trace:
    """Run ``scenario`` headless and return its :class:`Trace` (with the verdict).  Deterministic;

    never raises for an unstable setting.

    Parameters
    ----------
    scenario : Scenario

    Returns
    -------
    Trace

    Raises
    ------
    ValueError
        If ``scenario`` is not a :class:`Scenario`.
    ImportError
        If pymunk is not installed (the message names the ``toy`` extra).

    Examples
    --------
    >>> from twoport.toy import push_scenario, run
    >>> run(push_scenario("impedance", "firm", "rigid", hold=0.5)).verdict
    'stable'
    """
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    s = scenario.designed()  # the library's coupling where it says None
    t = np.arange(s.n_periods + 1) * s.T
    hand = s.hand_at(t)
    eng = Engine(s)
    rec: list[tuple] = []
    eng.advance(hand[:, 0].tolist(), hand[:, 1].tolist(), rec)
    return _trace(s, eng, rec)


def contact_run(
    scenario: Scenario, push_force: float = 2.0, kick: float = 1e-3, duration: float = 0.5
) -> Trace:
    """A run that starts in steady contact with the block's face, pressed with ``push_force`` (N),
    kicked by ``kick`` (m/s).

    The impedance display only.  The proxy sits on the face (rigid) or
    ``push_force/k_w`` inside it (penalty), the device ``push_force/k_c``
    beyond the proxy with the coupling's stretch ``s`` holding that force,
    and the hand where the grip's pull ``k_h (r - x)`` balances it; the
    hand holds still.  The device then gets the velocity ``kick``
    along x.  While the contact is not lost, this is the linear loop that
    :func:`twoport.sampled.closed_loop_poles` analyses exactly
    (:func:`twoport.toy.line.contact_poles`).  The trace's scenario is
    ``scenario`` with ``duration`` and one waypoint 2 cm in front of the
    face (where the engine is built; the hand is then moved to hold the
    push); its verdict looks from 0.1 s.

    Parameters
    ----------
    scenario : Scenario
        An impedance-display scenario.
    push_force : float > 0
        Static force of the contact (N).
    kick : float, finite
        Initial velocity along x (m/s).
    duration : float > 0
        Simulated time (s).

    Returns
    -------
    Trace

    Raises
    ------
    ValueError
        If an argument is outside its range or the scenario is not one this run takes (the
        message names it).

    Examples
    --------
    >>> from twoport.toy import contact_run, push_scenario
    >>> contact_run(push_scenario("impedance", "firm", "rigid"), 2.0, 0.01, 0.5).verdict
    'stable'
    """
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    F0 = v.positive("push_force", push_force, "N")
    kick = v.finite_real("kick", kick)
    scenario = scenario.designed()
    if scenario.display != "impedance":
        raise ValueError(
            f"scenario.display must be 'impedance' for a contact run, got {scenario.display!r}"
        )
    if scenario.k_c == 0 or scenario.k_h == 0:
        raise ValueError(
            "k_c and k_h must be > 0 for a steady contact (no spring, no static force)"
        )
    x_touch = PUSH_FACE_X - PROXY_RADIUS
    s = replace(
        scenario, hand=((0.0, x_touch - 0.02, 0.0),), duration=duration
    )  # Engine starts in free space
    xp = x_touch - 1e-7 if s.environment == "rigid" else x_touch + F0 / s.k_w
    assert s.k_c is not None  # scenario.designed() above: the coupling is set
    xd = xp + F0 / s.k_c
    xh = xd + F0 / s.k_h
    eng = Engine(s)
    eng.set_state(
        (xd, 0.0), (xp, 0.0), (xh, 0.0), v_device=(kick, 0.0), s=(F0 / s.k_c, 0.0), F=(F0, 0.0)
    )
    n = s.n_periods
    rec: list[tuple] = []
    eng.advance([xh] * (n + 1), [0.0] * (n + 1), rec)
    return _trace(s, eng, rec)
