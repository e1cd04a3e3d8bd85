"""The toy in a running notebook: a canvas widget where the mouse is the hand, the kernel's engine
steps the physics.

Where the pygame window of ``python -m twoport.toy`` cannot open (Binder,
Colab, a remote JupyterLab), :func:`notebook_toy` shows the toy inside the
notebook as an `anywidget <https://anywidget.dev>`_ widget.  The split is
the window's: Python owns every number, the browser only draws and
listens.

* :class:`ToySession` (plain Python, no widget library) holds the
  :class:`~twoport.toy.Engine`, the one pymunk loop, and answers messages:
  each message in gives one state dict out.  The tests drive it, and the
  widget's handler, with synthetic messages (no browser).
* The front end (``data/widget.js``, an ES module shipped in the package:
  nothing is fetched from a CDN) draws the scene (walls, device, proxy,
  hand, the coupling and the grip), a zoomed contact inset, the force arrow
  to scale, the readouts and a strip chart, and sends the pointer and the
  controls.

Messages from the browser (``model.send``), one reply each (``send``)
    ``{"type": "frame", "pointer": [px, py] or None, "dt": s}``
        one animation frame: ``pointer`` is the mouse in scene pixels
        (:func:`to_metres`, ``None``: off the scene, the hand keeps its
        target), ``dt`` the frame's wall-clock time in ``[0, 0.25]`` s.  The
        hand moves toward the pointer at most ``hand_speed`` m/s, linearly
        over the frame's periods, and the engine advances ``dt/T`` periods
        (the fraction carried to the next frame, as the window does; at most
        :data:`MAX_FRAME_PERIODS` per frame, so a tiny ``T`` slows the toy
        instead of freezing the kernel).
    ``{"type": "set", "name": NAME, "value": VALUE}``
        a control: ``NAME`` one of :data:`CONTROLS` (numbers, or their text
        as typed: ``"inf"`` is a pure damper's ``m_c``), or ``"grip"`` (a
        name of :data:`~twoport.toy.GRIPS`), ``"display"``, ``"environment"``;
        validated by :class:`~twoport.toy.Scenario`.  The motion goes on.
    ``{"type": "coupling", "which": "bound" | "default"}``
        the bound's coupling ((12) or (21)) or the window's default
        (:func:`twoport.toy.window.default_coupling`).
    ``{"type": "reset"}``, ``{"type": "hello"}``
        a new engine at the hand's position; the state without advancing.

A refused message changes nothing and the reply's ``error`` names the
parameter and says why (never a traceback).  Every reply is plain JSON
(infinities as the strings ``"inf"``/``"-inf"``, a NaN as ``"nan"``).

The verdict readout is twofold, as in the window: what the library says
of the coupling for this grip and these walls
(:func:`~twoport.toy.library_verdict`: the bound, the exact loop), and what
the run does (:func:`~twoport.toy.judge` on the last second, once the hand
has held still: stable, saturated, diverged, or undetermined while it
moves).

anywidget is imported when :func:`notebook_toy` is called
(``pip install 'twoport[notebook]'``); this module itself imports neither
anywidget nor ipywidgets, so ``import twoport.toy`` does not.
"""

from __future__ import annotations

import math
import types
from collections import deque
from dataclasses import replace
from importlib import resources

import numpy as np

from .._optional import require
from .engine import Engine
from .scene import GRIPS, PROXY_RADIUS, WALLS, Scenario, bound_coupling, clamp_to_room, hand_step
from .verdict import judge, library_verdict

__all__ = ["CONTROLS", "MAX_FRAME_PERIODS", "to_metres", "ToySession", "notebook_toy"]

#: The numeric controls of a ``{"type": "set"}`` message (the Scenario's fields).
CONTROLS = ("k_c", "b_c", "m_c", "K_p", "K_i", "k_w", "b_w", "T", "F_max")
#: Most sample periods one frame message advances.
MAX_FRAME_PERIODS = 2000

# The front end's geometry (pixels), sent to it once as the ``view`` trait: the scene is the box
# (0.24 m x 0.16 m, walls included) at 2500 px/m, the inset 40 times closer.
_SCENE = (600, 400)
_SCALE = 2500.0  # px/m of the scene
_INSET_SCALE = 100000.0  # px/m of the contact inset (2 mm across its 200 px)
_ARROW_PX_PER_N = 6.0  # the force arrow
_STRIP_FRAMES = 240  # frames the strip chart keeps (4 s at 60 fps)
_MAX_DT = 0.25  # s: the longest frame a message may ask for
_JUDGE_SPAN = 1.0  # s of the run the live verdict looks at
_TRAIL_POINTS = 64  # device positions per frame sent for the trail (every k-th period)
_SET_NAMES = CONTROLS + ("grip", "display", "environment")


def to_metres(px: float, py: float) -> tuple[float, float]:
    """The point (m; pymunk coordinates, y up) under scene pixel ``(px, py)`` (y down).

    The scene's centre is the origin and a pixel is ``1/2500`` m; the front
    end draws with the inverse, ``px = 300 + 2500 x``, ``py = 200 - 2500 y``.
    """
    return (px - _SCENE[0] / 2) / _SCALE, (_SCENE[1] / 2 - py) / _SCALE


def _plain(x):
    """``x`` as plain JSON: tuples as lists, numpy scalars as floats, non-finite floats as text
    (the comm's JSON takes no NaN or Infinity)."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else ("nan" if math.isnan(x) else ("inf" if x > 0 else "-inf"))
    if isinstance(x, np.integer):
        return int(x)
    return x


def _number(name, value):
    """A control's value as a float: a number, or its text as typed (``"inf"``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    try:
        return float(value)
    except ValueError:
        raise ValueError(f"{name} must be a number, got {value!r}") from None


class ToySession:
    """The Python side of the notebook toy: the engine and the controls, driven by messages.

    :meth:`handle` takes one message (the protocol is in the docstring of
    :mod:`twoport.toy.widget`) and returns the reply; nothing else changes
    the state, so a list of messages replays a session exactly.

    Parameters
    ----------
    scenario : Scenario, optional
        Starting parameters (default: the window's, the impedance display
        with the bound's stiffest coupling (12), a firm grip, rigid walls,
        the hand at ``(0, -0.02)`` m).  The waypoints after the first are not
        used: the mouse is the hand.
    hand_speed : float > 0
        Largest speed (m/s) at which the hand follows the pointer.
    """

    def __init__(self, scenario: Scenario | None = None, hand_speed: float = 0.5):
        if scenario is None:
            scenario = Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
        if not (
            isinstance(hand_speed, (int, float))
            and not isinstance(hand_speed, bool)
            and 0 < hand_speed < math.inf
        ):
            raise ValueError(f"hand_speed must be in (0, inf) m/s, got {hand_speed!r}")
        # the session runs as long as frames come: one waypoint, and a duration of one period
        # (a valid Scenario for every T; judge and the library's verdict do not read it)
        scenario = replace(scenario, hand=(scenario.hand[0],), duration=scenario.T)
        self.base = scenario
        self.scenario = scenario
        self.hand_speed = float(hand_speed)
        self.grip = next((n for n, g in GRIPS.items() if g == scenario.grip), "custom")
        self._start(scenario)
        self._update_verdict()

    # -- state ------------------------------------------------------------------------------
    def _start(self, s):
        self.engine = Engine(s)
        self.hand = self.target = s.hand[0][1:]
        self.carry = 0.0
        self.t_still = 0.0  # engine time since which the hand has not moved
        self._recent = deque()  # the last _JUDGE_SPAN s of (t, v_x, v_y, contact, saturated)
        self._frame = None  # the last frame's strip envelopes and trail

    def _update_verdict(self):
        s = self.scenario
        try:
            # the wall that is simulated (an active one for b_w < k_w T/2)
            self.verdict = library_verdict(s)
        except ValueError as exc:  # pragma: no cover - a parameter the analysis does not take
            self.verdict = str(exc)

    def _penetration(self, xd, yd):
        """How far (m) the device's disc (the proxy's radius, at the device) is inside a wall."""
        d = self.engine.nearest_wall(xd, yd, 2 * PROXY_RADIUS)  # the window's query, in C
        return max(PROXY_RADIUS - d, 0.0) if d is not None else 0.0

    # -- messages -----------------------------------------------------------------------------
    def handle(self, content) -> dict:
        """Answer one message from the front end: the reply, a plain dict (never an exception for a
        bad message: its ``error`` says what was refused)."""
        error = None
        try:
            if not isinstance(content, dict):
                raise ValueError(f"a message must be a JSON object, got {type(content).__name__}")
            kind = content.get("type")
            if kind == "frame":
                self.frame(content.get("pointer"), content.get("dt", 1 / 60))
            elif kind == "set":
                self.set_control(content.get("name"), content.get("value"))
            elif kind == "coupling":
                self.coupling(content.get("which"))
            elif kind == "reset":
                self.reset()
            elif kind != "hello":
                raise ValueError(
                    f"message type must be one of 'frame', 'set', 'coupling', 'reset', 'hello', "
                    f"got {kind!r}"
                )
        except ValueError as exc:
            error = str(exc)
        return self.reply(error)

    def frame(self, pointer, dt):
        """Move the hand toward ``pointer`` (scene px, or None) and simulate ``dt`` s."""
        dt = _number("dt", dt)
        if not 0.0 <= dt <= _MAX_DT:
            raise ValueError(f"dt must be in [0, {_MAX_DT}] s, got {dt!r}")
        if pointer is not None:
            try:
                px, py = (float(c) for c in pointer)
            except (TypeError, ValueError):
                raise ValueError(f"pointer must be [px, py] or null, got {pointer!r}") from None
            if not (math.isfinite(px) and math.isfinite(py)):
                raise ValueError(f"pointer must be finite pixels, got {pointer!r}")
            if 0 <= px <= _SCENE[0] and 0 <= py <= _SCENE[1]:
                self.target = clamp_to_room(*to_metres(px, py))
        T = self.scenario.T
        self.carry += dt / T
        n = int(self.carry + 1e-9)
        self.carry -= n
        if n > MAX_FRAME_PERIODS:
            n, self.carry = MAX_FRAME_PERIODS, 0.0
        self._frame = None
        if n == 0 or self.engine.failed is not None:
            return
        x0, y0 = self.hand
        xs, ys, (dx, dy) = hand_step(self.hand, self.target, n, T, self.hand_speed)
        rec = []
        t0 = self.engine.t
        done = self.engine.advance(xs, ys, record=rec)
        self.hand = (x0 + dx * done / n, y0 + dy * done / n) if done < n else (x0 + dx, y0 + dy)
        if dx != 0.0 or dy != 0.0:
            self.t_still = self.engine.t
        if not rec:
            return
        a = np.array(rec, dtype=float)
        pen = np.array([self._penetration(xd, yd) for xd, yd in a[:, 0:2]])
        F = np.hypot(a[:, 8], a[:, 9])
        t = t0 + T * np.arange(len(a))
        self._recent.append((t, a[:, 2:4], a[:, 13] > 0, a[:, 14] > 0))
        while self._recent and self._recent[0][0][-1] < self.engine.t - _JUDGE_SPAN:
            self._recent.popleft()
        step = max(1, -(-len(a) // _TRAIL_POINTS))
        self._frame = {
            "periods": len(a),
            "penetration": [pen.min(), pen.max()],
            "force": [F.min(), F.max()],
            "energy": [a[:, 12].min(), a[:, 12].max()],
            "trail": a[::step, 0:2].tolist() + [list(self.engine.state()["x_device"])],
        }

    def set_control(self, name, value):
        """Set the control ``name`` (:data:`CONTROLS`, ``'grip'``, ``'display'``,
        ``'environment'``) to ``value``; a refused value raises ValueError and changes nothing."""
        s = self.scenario
        if name not in _SET_NAMES:
            raise ValueError(f"name must be one of {_SET_NAMES}, got {name!r}")
        if name == "grip":
            if value not in GRIPS:
                raise ValueError(f"grip must be one of {tuple(GRIPS)}, got {value!r}")
            g = GRIPS[value]
            self._apply(m_h=g.m_h, b_h=g.b_h, k_h=g.k_h)
            self.grip = value
        elif name == "display":
            if value not in ("impedance", "admittance"):
                raise ValueError(f"display must be 'impedance' or 'admittance', got {value!r}")
            if value != s.display:
                if value == "impedance":
                    self._apply(display=value, k_c=None, b_c=None)
                else:
                    from .window import default_coupling

                    self._apply(
                        display=value, **default_coupling(replace(s, display=value, b_c=1.0))
                    )
        elif name == "environment":
            if value not in ("rigid", "penalty"):
                raise ValueError(f"environment must be 'rigid' or 'penalty', got {value!r}")
            self._apply(environment=value)
        else:
            x = _number(name, value)
            if name == "k_c" and s.display != "impedance":
                raise ValueError(
                    "k_c is the impedance display's coupling spring (8); "
                    "the admittance display has none"
                )
            if name == "m_c" and s.display != "admittance":
                raise ValueError(
                    "m_c is the admittance display's coupling mass (17); "
                    "the impedance display has none"
                )
            self._apply(**({name: x, "duration": x} if name == "T" else {name: x}))

    def coupling(self, which):
        """The bound's coupling (``'bound'``) or the window's default (``'default'``)."""
        s = self.scenario
        if which == "bound":
            self._apply(**bound_coupling(s.display))
        elif which == "default":
            from .window import default_coupling

            self._apply(**default_coupling(s))
        else:
            raise ValueError(f"which must be 'bound' or 'default', got {which!r}")

    def _apply(self, **kw):
        try:
            s = replace(self.scenario, **kw)
        except ValueError as exc:
            raise ValueError(f"refused: {exc}") from None
        self.scenario = s
        self.engine.configure(s)
        self._update_verdict()

    def reset(self):
        """A new engine with the current parameters, at rest at the hand (or where it started)."""
        x, y = self.hand
        try:
            start = replace(self.scenario, hand=((0.0, x, y),))
        except ValueError:  # the hand is over a wall: start again where the session started
            start = replace(self.scenario, hand=self.base.hand)
        self._start(start)

    # -- what goes back -----------------------------------------------------------------------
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

    def params(self) -> dict:
        """The current parameters (the controls' values)."""
        s = self.scenario
        out = {k: getattr(s, k) for k in CONTROLS}
        out.update(
            display=s.display,
            environment=s.environment,
            grip=self.grip,
            m_h=s.m_h,
            b_h=s.b_h,
            k_h=s.k_h,
        )
        return out

    def reply(self, error=None) -> dict:
        """The state the front end draws: the engine's sample, the last frame, the verdicts."""
        st = self.engine.state()
        xd, yd = st["x_device"]
        q = self.engine.walls.point_query_nearest(st["x_proxy"], 0.03, self.engine.filter)
        lv = self.verdict
        if isinstance(lv, str):
            library = {"error": lv}
        else:
            library = {
                "bound": lv.bound,
                "exact": lv.exact,
                "radius": max(lv.contact_radius, lv.free_radius),
                "active_wall": lv.active_wall,
            }
        verdict, reason = self.run_verdict()
        out = {
            "type": "state",
            **st,  # every field of Engine.state()
            "target": self.target,
            "penetration": self._penetration(xd, yd),
            "force": math.hypot(*st["F_device"]),
            "failed": self.engine.failed,
            "wall": (
                {"point": (q.point.x, q.point.y), "normal": (-q.gradient.x, -q.gradient.y)}
                if q is not None and q.distance > -PROXY_RADIUS
                else None
            ),
            "frame": self._frame,
            "verdict": verdict,
            "verdict_reason": reason,
            "library": library,
            "params": self.params(),
            "error": error,
        }
        return _plain(out)


def _view() -> dict:
    """The front end's fixed geometry: scene and inset sizes and scales, walls (m), grips."""
    return {
        "scene": list(_SCENE),
        "scale": _SCALE,
        "inset_scale": _INSET_SCALE,
        "arrow_px_per_n": _ARROW_PX_PER_N,
        "strip_frames": _STRIP_FRAMES,
        "proxy_radius": PROXY_RADIUS,
        "walls": [[list(p) for p in poly] for poly in WALLS.values()],
        "grips": list(GRIPS),
        "controls": list(CONTROLS),
    }


def esm_source() -> str:
    """The front end, an ES module (``export default {render}``), from the package's data."""
    return resources.files(__package__).joinpath("data", "widget.js").read_text(encoding="utf-8")


_WIDGET_CLASS = None


def _widget_class():
    """The anywidget class, built on first use (anywidget is imported only then)."""
    global _WIDGET_CLASS
    if _WIDGET_CLASS is None:
        anywidget = require("anywidget", "twoport.toy.notebook_toy", "notebook")
        traitlets = require("traitlets", "twoport.toy.notebook_toy", "notebook")

        class NotebookToy(anywidget.AnyWidget):
            """The toy's canvas in a notebook; :attr:`session` is its :class:`ToySession`."""

            _esm = esm_source()
            view = traitlets.Dict().tag(sync=True)

            def __init__(self, session, **kwargs):
                super().__init__(view=_view(), **kwargs)
                self.session = session
                self.on_msg(self._on_msg)

            def _on_msg(self, widget, content, buffers):
                """One message from the front end: the session's reply, sent back and returned."""
                reply = self.session.handle(content)
                self.send(reply)
                return reply

        _WIDGET_CLASS = NotebookToy
    return _WIDGET_CLASS


def notebook_toy(scenario: Scenario | None = None, hand_speed: float = 0.5):
    """The toy inside a running notebook: a canvas where the mouse is the hand (needs anywidget).

    Parameters
    ----------
    scenario : Scenario, optional
        Starting parameters (default: the window's, see :class:`ToySession`).
    hand_speed : float > 0
        Largest speed (m/s) at which the hand follows the pointer.

    Returns
    -------
    widget
        An anywidget widget (show it as a cell's last value); its ``session``
        is the :class:`ToySession` that steps the kernel's engine.

    Raises
    ------
    ImportError
        Without anywidget: ``pip install 'twoport[notebook]'``.
    """
    session = ToySession(scenario, hand_speed)
    return _widget_class()(session)
