"""One interactive toy session, behind the window and the notebook toy.

:class:`Session` holds the :class:`~twoport.toy.Engine`, the parameters
and the hand, and does everything the two front ends have in common: the
library's verdict for the scenario (:func:`~twoport.toy.library_verdict`,
for the wall that is simulated), a change of parameters (validated by
:class:`~twoport.toy.Scenario`, the motion goes on), the grip, the display
(each display keeps its last coupling), the bound's and the default
coupling, a reset, a frame of simulated time (the hand steps toward its
target, the engine advances), the device's penetration, and the run's
verdict on its last second (:func:`~twoport.toy.judge`).  The pygame window
(:mod:`twoport.toy.window`) and the notebook toy
(:class:`twoport.toy.widget.ToySession`) only draw and send input.

The run's length: a session runs as long as frames come.  Its scenario has
one waypoint (where the hand started) and a duration of one period, for
every ``T`` (a valid :class:`~twoport.toy.Scenario`; nothing reads it), and
a change of ``T`` does not rescale the elapsed time (the engine counts the
new periods from the time reached).

Real time (the one rule of both front ends): :meth:`Session.due` reads the
session's clock (``clock``, a callable returning seconds, by default
:func:`time.perf_counter`; a test passes a fake one) and returns the
seconds elapsed since the previous call, which the frame then simulates
(:meth:`Session.realtime_frame`), so simulated time follows the wall clock
whatever the frame rate.  A frame simulates at most
:data:`REALTIME_MAX_PERIODS` periods (0.25 s at the default ``T = 1`` ms: a
machine drawing 4 frames per second still keeps up); clock time beyond it
is dropped, counted in :attr:`Session.dropped`, and :attr:`Session.slowed`
(the "slowed down" mark both front ends show) stays on for
:data:`SLOWED_SPAN` s of clock after the last frame that dropped time.
"""

from __future__ import annotations

import functools
import math
import time
import types
from collections import deque
from dataclasses import replace

import numpy as np

from .engine import Engine, record_array
from .scene import GRIPS, PROXY_RADIUS, Scenario, bound_coupling, hand_step
from .verdict import judge, library_verdict

__all__ = [
    "Session",
    "default_coupling",
    "MAX_FRAME_PERIODS",
    "REALTIME_MAX_PERIODS",
    "SLOWED_SPAN",
]

#: Most sample periods one frame advances (a tiny ``T`` slows the toy instead of freezing it).
MAX_FRAME_PERIODS = 2000
#: Most periods one real-time frame (:meth:`Session.due`) simulates; the clock's time beyond is
#: dropped and the session marked slowed down.
REALTIME_MAX_PERIODS = 250
#: Seconds of clock the "slowed down" mark stays on after the last frame that dropped time.
SLOWED_SPAN = 1.0
_JUDGE_SPAN = 1.0  # s of the run the live verdict looks at


@functools.lru_cache(maxsize=16)
def _true_loop_b_c(m, b, T, K_p, K_i, m_c):
    from ..sampled import min_stable_b_c

    return 1.25 * min_stable_b_c(m, b, T, K_p, K_i, m_c).value


def default_coupling(s: Scenario) -> dict:
    """The toy's default coupling for the display of ``s``: the bound's stiffest coupling of (12)
    for the impedance display; for the admittance display 1.25 times the smallest ``b_c`` the
    true loop holds for every grip and wall of the default family
    (:func:`twoport.sampled.min_stable_b_c`), at the scenario's ``m_c``.

    Parameters
    ----------
    s : Scenario

    Returns
    -------
    dict
        The coupling's fields: ``{'k_c', 'b_c'}`` (impedance display; ``None`` values: the
        bound's design, made when the scenario runs) or ``{'b_c', 'm_c'}`` (admittance
        display).

    Examples
    --------
    >>> from twoport.toy import Scenario
    >>> from twoport.toy.session import default_coupling
    >>> default_coupling(Scenario())
    {'k_c': None, 'b_c': None}
    """
    if s.display == "impedance":
        return bound_coupling("impedance")
    return {"b_c": _true_loop_b_c(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c), "m_c": s.m_c}


def _coupling_of(s):
    if s.display == "impedance":
        return {"k_c": s.k_c, "b_c": s.b_c}
    return {"m_c": s.m_c, "b_c": s.b_c}


class Session:
    """One interactive session of the toy (see the module docstring).

    Parameters
    ----------
    scenario : Scenario
        Starting parameters; the device starts at rest at its first waypoint
        (the others are not used: the front end moves the hand).
    hand_speed : float in (0, inf)
        Largest speed (m/s) at which the hand follows its target.
    clock : callable, optional
        The wall clock of :meth:`due` (no arguments, seconds; default
        :func:`time.perf_counter`).

    Raises
    ------
    ValueError
        ``scenario`` not a Scenario, ``hand_speed`` out of range, ``clock`` not callable.

    Examples
    --------
    Changing the grip updates the library's verdict:

    >>> from twoport.toy import push_scenario
    >>> from twoport.toy.session import Session
    >>> s = Session(push_scenario("impedance", "firm", "rigid"))
    >>> s.set_grip("stiff")
    >>> s.grip, s.scenario.k_h, s.verdict.exact
    ('stiff', 100000.0, True)
    """

    def __init__(self, scenario: Scenario, hand_speed: float = 0.5, clock=None):
        if clock is not None and not callable(clock):
            raise ValueError(f"clock must be a callable returning seconds, got {clock!r}")
        self.clock = time.perf_counter if clock is None else clock
        self.resync()
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
        if not (
            isinstance(hand_speed, (int, float))
            and not isinstance(hand_speed, bool)
            and 0 < hand_speed < math.inf
        ):
            raise ValueError(f"hand_speed must be in (0, inf) m/s, got {hand_speed!r}")
        scenario = replace(scenario, hand=(scenario.hand[0],), duration=scenario.T).designed()
        self.base = scenario
        self.scenario = scenario
        self.hand_speed = float(hand_speed)
        self.grip = next((n for n, g in GRIPS.items() if g == scenario.grip), "custom")
        self.couplings = {"impedance": None, "admittance": None}
        self.couplings[scenario.display] = _coupling_of(scenario)
        self._start(scenario)
        self.update_verdict()

    # -- state ------------------------------------------------------------------------------
    def _start(self, s):
        self.engine = Engine(s)
        self.hand = self.target = s.hand[0][1:]
        self.carry = 0.0
        self.t_still = 0.0  # engine time since which the hand has not moved
        self._recent = deque()  # the last _JUDGE_SPAN s of (t, v, contact, saturated)

    def update_verdict(self):
        """The library's verdict on the scenario, for the wall that is simulated (an active one
        for ``b_w < k_w T/2``): :attr:`verdict`, a :class:`~twoport.toy.LibraryVerdict` or the
        message of a parameter the analysis does not take."""
        try:
            self.verdict = library_verdict(self.scenario)
        except ValueError as exc:  # pragma: no cover - a parameter the analysis does not take
            self.verdict = str(exc)

    def apply(self, **kw):
        """Change parameters (``Scenario`` fields); the motion goes on.

        Raises
        ------
        ValueError
            ``'refused: '`` and the Scenario's reason; nothing changes.
        """
        if "T" in kw:  # the one rule for the run's length (module docstring)
            kw["duration"] = kw["T"]
        try:
            s = replace(self.scenario, **kw).designed()
        except ValueError as exc:
            raise ValueError(f"refused: {exc}") from None
        self.scenario = s
        self.couplings[s.display] = _coupling_of(s)
        self.engine.configure(s)
        self.update_verdict()

    def set_grip(self, name):
        """The grip named ``name`` (one of :data:`~twoport.toy.GRIPS`)."""
        if not isinstance(name, str) or name not in GRIPS:
            raise ValueError(f"grip must be one of {tuple(GRIPS)}, got {name!r}")
        g = GRIPS[name]
        self.apply(m_h=g.m_h, b_h=g.b_h, k_h=g.k_h)
        self.grip = name

    def next_grip(self):
        """The next grip of :data:`~twoport.toy.GRIPS` (after the last, the first)."""
        names = list(GRIPS)
        i = names.index(self.grip) + 1 if self.grip in names else 0
        self.set_grip(names[i % len(names)])

    def set_display(self, display):
        """Switch to ``display`` with the coupling it had last (first time: the bound's for the
        impedance display, :func:`default_coupling` for the admittance display)."""
        if not isinstance(display, str) or display not in ("impedance", "admittance"):
            raise ValueError(f"display must be 'impedance' or 'admittance', got {display!r}")
        s = self.scenario
        if display == s.display:
            return
        c = self.couplings[display] or (
            bound_coupling(display)
            if display == "impedance"
            else default_coupling(replace(s, display=display, b_c=1.0))
        )
        if display == "impedance":
            self.apply(display=display, k_c=c.get("k_c"), b_c=c.get("b_c"))
        else:
            self.apply(display=display, b_c=c.get("b_c"), m_c=c.get("m_c", math.inf))

    def set_environment(self, environment):
        """Rigid or penalty walls."""
        if not isinstance(environment, str) or environment not in ("rigid", "penalty"):
            raise ValueError(f"environment must be 'rigid' or 'penalty', got {environment!r}")
        self.apply(environment=environment)

    def coupling(self, which):
        """The bound's coupling (``'bound'``) or :func:`default_coupling` (``'default'``)."""
        if which == "bound":
            self.apply(**bound_coupling(self.scenario.display))
        elif which == "default":
            self.apply(**default_coupling(self.scenario))
        else:
            raise ValueError(f"which must be 'bound' or 'default', got {which!r}")

    def reset(self):
        """A new engine with the current parameters, at rest at the hand (or where the session
        started, when the hand is over a wall)."""
        x, y = self.hand
        try:
            start = replace(self.scenario, hand=((0.0, x, y),))
        except ValueError:  # the hand is over a wall: start again where the session started
            start = replace(self.scenario, hand=self.base.hand)
        self._start(start)

    # -- time ---------------------------------------------------------------------------------
    def resync(self):
        """Forget the clock's last reading (after a pause): the next :meth:`due` is 0 and starts
        the count again; the mark and the dropped time are cleared."""
        self._clock_last = None
        self._slowed_at = -math.inf
        self.slowed = False
        self.dropped = 0.0

    def due(self, now=None):
        """The seconds of simulated time this frame owes the wall clock: the clock's time since the
        previous call (``now``, or the session's clock when None; the first call gives 0), at most
        what brings the frame to :data:`REALTIME_MAX_PERIODS` periods.  Time beyond the cap is
        added to :attr:`dropped` and turns :attr:`slowed` on for :data:`SLOWED_SPAN` s of clock.
        A clock that goes back gives 0."""
        now = float(self.clock() if now is None else now)
        last, self._clock_last = self._clock_last, now
        if last is None:
            return 0.0
        elapsed = max(now - last, 0.0)
        cap = (REALTIME_MAX_PERIODS - self.carry) * self.scenario.T
        if elapsed > cap:
            self.dropped += elapsed - cap
            self._slowed_at = now
            elapsed = cap
        self.slowed = now - self._slowed_at < SLOWED_SPAN
        return elapsed

    def realtime_frame(self):
        """One frame in real time: :meth:`advance` by :meth:`due` (same return)."""
        return self.advance(self.due())

    def advance(self, dt):
        """Simulate ``dt`` s (the fraction of a period carried to the next call; at most
        :data:`MAX_FRAME_PERIODS` periods): the hand moves toward :attr:`target` at most
        :attr:`hand_speed`, linearly over the periods.  Returns ``(t0, a)``: the time of the
        first period and the engine's records (:func:`~twoport.toy.record_array`), or ``None``
        when no period ran."""
        T = self.scenario.T
        self.carry += dt / T
        n = int(self.carry + 1e-9)
        self.carry -= n
        if n > MAX_FRAME_PERIODS:
            n, self.carry = MAX_FRAME_PERIODS, 0.0
        if n == 0 or self.engine.failed is not None:
            return None
        x0, y0 = self.hand
        xs, ys, (dx, dy) = hand_step(self.hand, self.target, n, T, self.hand_speed)
        rec = []
        t0 = self.engine.t
        done = self.engine.advance(xs, ys, record=rec)
        self.hand = (x0 + dx * done / n, y0 + dy * done / n) if done < n else (x0 + dx, y0 + dy)
        if dx != 0.0 or dy != 0.0:
            self.t_still = self.engine.t
        if not rec:
            return None
        a = record_array(rec)
        t = t0 + T * np.arange(len(a))
        self._recent.append((t, a["v_device"], a["contact"] > 0, a["saturated"] > 0))
        while self._recent and self._recent[0][0][-1] < self.engine.t - _JUDGE_SPAN:
            self._recent.popleft()
        return t0, a

    def penetration(self, x, y):
        """How far (m) the device's disc (the proxy's radius, at ``(x, y)``) is inside a wall."""
        d = self.engine.nearest_wall(x, y, 2 * PROXY_RADIUS)
        return max(PROXY_RADIUS - d, 0.0) if d is not None else 0.0

    def run_verdict(self):
        """What the run does: :func:`~twoport.toy.judge` on the last second since the hand held
        still, ``(verdict, reason)``."""
        failed = self.engine.failed
        if failed is not None or not self._recent:
            return judge(self.scenario, [], np.zeros((0, 2)), [], [], failed)[::2]
        t = np.concatenate([r[0] for r in self._recent])
        vel = np.concatenate([r[1] for r in self._recent])
        contact = np.concatenate([r[2] for r in self._recent])
        sat = np.concatenate([r[3] for r in self._recent])
        # judge reads only the time from which the hand holds still (Scenario.t_hold)
        held = types.SimpleNamespace(t_hold=self.t_still)
        verdict, _, reason = judge(held, t, vel, contact, sat)
        return verdict, reason
