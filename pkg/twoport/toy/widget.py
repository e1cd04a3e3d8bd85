"""The toy in a running notebook: a canvas widget where the mouse is the hand, the kernel's engine
steps the physics.

Where the pygame window of ``python -m twoport.toy`` cannot open (Binder,
Colab, a remote JupyterLab), :func:`notebook_toy` shows the toy inside the
notebook as an `anywidget <https://anywidget.dev>`_ widget.  The split is
the window's: Python owns every number, the browser only draws and
listens.

* :class:`ToySession` (plain Python, no widget library) is the toy's one
  interactive session (:class:`twoport.toy.session.Session`, the window's
  too) and answers messages:
  each message in gives one state dict out.  The tests drive it, and the
  widget's handler, with synthetic messages (no browser).
* The front end (``data/widget.js``, an ES module shipped in the package:
  nothing is fetched from a CDN) draws the scene (walls, device, proxy,
  hand, the coupling and the grip), a zoomed contact inset, the force arrow
  to scale, the readouts and a strip chart, and sends the pointer and the
  controls.

Real time: the front end draws at the display's rate from batches
    The front end does not wait for a reply per frame (a round trip to the
    kernel takes about 150 ms in JupyterLab).  Every ``1/30`` s, with at
    most 4 messages in flight, it sends a ``path`` message: the pointer's
    timestamped samples since the previous one and ``until``, the time of
    the send, on the front end's clock (``performance.now()``).  The kernel
    simulates the clock's time since the previous ``path`` message (the
    session's one real-time rule, :meth:`twoport.toy.session.Session.due`:
    at most :data:`~twoport.toy.session.REALTIME_MAX_PERIODS` periods, the
    time beyond dropped and the reply's ``slowed`` on), the hand's target
    taking each sample at its own time, and replies with every period of
    that span (``batch``: the front-end time of its first period ``t0``,
    ``T``, and per period the device, proxy and hand positions and the
    force).  The front end plays the periods out at the display's rate,
    each shown at its own time plus a latency ``L``: the device drawn at
    wall time ``t`` is the simulated device of pointer time ``t - L``.
    ``L`` is measured and shown in the readout: over the last 2 s, the
    largest age of the newest period when a batch arrives (the time since
    the previous batch's last period), plus one frame (17 ms), so that the
    drawing never runs out of periods.  That is one round trip plus the
    send interval (33 ms) plus a frame: about 200 ms with JupyterLab's
    150 ms round trips, 60-80 ms on a kernel that answers at once.

Messages from the browser (``model.send``), one reply each (``send``)
    ``{"type": "path", "path": [[t, px, py], ...], "until": t}``
        a span of real time (above): ``t`` in seconds on the front end's
        clock, increasing, the samples' ``t <= until``; ``px, py`` scene
        pixels as for ``frame`` (a sample off the scene leaves the target).
        The first ``path`` message, and the first after ``resync``, starts
        the count and simulates nothing.  The reply's ``batch`` (None when no
        period ran) holds ``t0``, ``T``, ``n`` and the flat lists
        ``x_device``, ``x_proxy``, ``x_hand``, ``F_device``
        (``[x_0, y_0, x_1, y_1, ...]``, one pair per period) and
        ``saturated`` (0/1 per period).
    ``{"type": "resync"}``
        forget the front end's clock (after a pause).
    ``{"type": "frame", "pointer": [px, py] or None, "dt": s}``
        one frame of ``dt`` s (tests, scripted sessions): ``pointer`` is the mouse in scene pixels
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
        (:func:`twoport.toy.session.default_coupling`).
    ``{"type": "reset"}``, ``{"type": "hello"}``
        a new engine at the hand's position; the state without advancing.

Every reply says which message type it answers (``reply_to``).  A refused
message changes nothing and the reply's ``error`` names the parameter and
says why (never a traceback).  Every reply is plain JSON (infinities as
the strings ``"inf"``/``"-inf"``, a NaN as ``"nan"``).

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
import re
from importlib import resources

import numpy as np

from .._optional import require
from .chipmunk import checked_pymunk
from .scene import GRIPS, PROXY_RADIUS, WALLS, Scenario, clamp_to_room
from .session import MAX_FRAME_PERIODS, Session

__all__ = ["CONTROLS", "MAX_FRAME_PERIODS", "to_metres", "ToySession", "notebook_toy"]

#: The numeric controls of a ``{"type": "set"}`` message (the Scenario's fields).
CONTROLS = ("k_c", "b_c", "m_c", "K_p", "K_i", "k_w", "b_w", "T", "F_max")

# The front end's geometry (pixels), sent to it once as the ``view`` trait: the scene is the box
# (0.24 m x 0.16 m, walls included) at 2500 px/m, the inset 40 times closer.
_SCENE = (600, 400)
_SCALE = 2500.0  # px/m of the scene
_INSET_SCALE = 100000.0  # px/m of the contact inset (2 mm across its 200 px)
_ARROW_PX_PER_N = 6.0  # the force arrow
_STRIP_FRAMES = 240  # frames the strip chart keeps (4 s at 60 fps)
_MAX_DT = 0.25  # s: the longest frame a message may ask for
_MAX_PATH = 1000  # pointer samples a path message may carry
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


def _short(value, n=60):
    """``repr(value)``, cut to ``n`` characters (a message may carry anything)."""
    r = repr(value)
    return r if len(r) <= n else r[: n - 3] + "..."


#: A number as typed: decimal digits (ASCII only), an optional point and exponent, or inf.
_NUMBER_TEXT = re.compile(
    r"[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf|infinity|nan)"
)


def _number(name, value, finite=False):
    """A control's value as a float: a number within a double's range, or its text as typed
    (ASCII decimal digits, ``"inf"``), as the command line takes it.

    Raises ValueError naming ``name`` for anything else: a bool, a list, a string that is not a
    number (``"1_0"``, other scripts' digits), an integer beyond a double (``10**400``), and
    (``finite``) an infinity or NaN; a NaN otherwise goes on to the Scenario's range check.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ValueError(f"{name} must be a number, got {_short(value)}")
    if isinstance(value, str):
        if len(value) > 100 or not _NUMBER_TEXT.fullmatch(value.strip().lower()):
            raise ValueError(f"{name} must be a number, got {_short(value)}")
        value = value.strip()
    try:
        x = float(value)
    except (OverflowError, ValueError):
        raise ValueError(
            f"{name} must be a number within a double's range (|x| < 1.8e308), got {_short(value)}"
        ) from None
    if finite and not math.isfinite(x):
        raise ValueError(f"{name} must be a finite number, got {_short(value)}")
    return x


class ToySession(Session):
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
        super().__init__(scenario, hand_speed)

    def _start(self, s):
        super()._start(s)
        self._frame = None  # the last frame's strip envelopes and trail
        self._batch = None  # the last path message's periods

    # -- messages -----------------------------------------------------------------------------
    def handle(self, content) -> dict:
        """Answer one message from the front end: the reply, a plain dict (never an exception for a
        bad message: its ``error`` says what was refused)."""
        error, kind = None, None
        try:
            if not isinstance(content, dict):
                raise ValueError(f"a message must be a JSON object, got {type(content).__name__}")
            kind = content.get("type")
            if not isinstance(kind, str):
                raise ValueError(
                    f"message type must be one of 'frame', 'path', 'resync', 'set', 'coupling', "
                    "'reset', 'hello', "
                    f"got {_short(kind)}"
                )
            if kind == "frame":
                self.frame(content.get("pointer"), content.get("dt", 1 / 60))
            elif kind == "path":
                self.path(content.get("path", []), content.get("until"))
            elif kind == "resync":
                self.resync()
            elif kind == "set":
                self.set_control(content.get("name"), content.get("value"))
            elif kind == "coupling":
                which = content.get("which")
                if not isinstance(which, str) or which not in ("bound", "default"):
                    raise ValueError(f"which must be 'bound' or 'default', got {_short(which)}")
                self.coupling(which)
            elif kind == "reset":
                self.reset()
            elif kind != "hello":
                raise ValueError(
                    f"message type must be one of 'frame', 'path', 'resync', 'set', 'coupling', "
                    "'reset', 'hello', "
                    f"got {_short(kind)}"
                )
        except ValueError as exc:
            error = str(exc)
        out = self.reply(error)
        out["reply_to"] = kind if isinstance(kind, str) and len(kind) <= 20 else None
        return out

    def _aim(self, px, py):
        if 0 <= px <= _SCENE[0] and 0 <= py <= _SCENE[1]:
            self.target = clamp_to_room(*to_metres(px, py))

    def frame(self, pointer, dt):
        """Move the hand toward ``pointer`` (scene px, or None) and simulate ``dt`` s."""
        dt = _number("dt", dt)
        if not 0.0 <= dt <= _MAX_DT:
            raise ValueError(f"dt must be in [0, {_MAX_DT}] s, got {dt!r}")
        if pointer is not None:
            if not isinstance(pointer, (list, tuple)) or len(pointer) != 2:
                raise ValueError(f"pointer must be [px, py] or null, got {pointer!r}")
            try:
                px, py = (_number("pointer", c, finite=True) for c in pointer)
            except ValueError:
                raise ValueError(f"pointer must be finite pixels, got {_short(pointer)}") from None
            self._aim(px, py)
        self._frame = self._batch = None
        out = self.advance(dt)
        if out is not None:
            self._summarise(out[1])

    def path(self, path, until):
        """Simulate the front end's clock time up to ``until`` (s) since the previous call (the
        session's real-time rule, :meth:`~twoport.toy.session.Session.due`), the hand's target
        taking each pointer sample ``[t, px, py]`` of ``path`` at its time; the periods go to the
        reply's ``batch`` (module docstring)."""
        until = _number("until", until, finite=True)
        if not isinstance(path, (list, tuple)) or len(path) > _MAX_PATH:
            raise ValueError(
                f"path must be a list of at most {_MAX_PATH} [t, px, py] samples, got "
                f"{_short(path)}"
            )
        samples = []
        for item in path:
            try:
                if not isinstance(item, (list, tuple)) or len(item) != 3:
                    raise ValueError
                t, px, py = (_number("path", c, finite=True) for c in item)
            except ValueError:
                raise ValueError(
                    f"path must hold [t, px, py] samples of finite numbers, got {_short(item)}"
                ) from None
            if samples and t < samples[-1][0]:
                raise ValueError(f"path's times must increase, got {t!r} after {samples[-1][0]!r}")
            if t > until:
                raise ValueError(f"path's times must be <= until = {until!r}, got {t!r}")
            samples.append((t, px, py))
        if self._clock_last is not None and until < self._clock_last:
            raise ValueError(f"until must not go back: {until!r} < {self._clock_last!r}")
        self._frame = self._batch = None
        span = self.due(until)
        cursor, parts = until - span, []  # the span simulated ends at until
        for t, px, py in samples:
            if t > cursor:
                out = self.advance(t - cursor)
                if out is not None:
                    parts.append(out[1])
                cursor = t
            self._aim(px, py)
        out = self.advance(until - cursor) if until > cursor else None
        if out is not None:
            parts.append(out[1])
        if not parts:
            return
        a = np.concatenate(parts)
        self._summarise(a)
        T = self.scenario.T
        self._batch = {
            "t0": until - self.carry * T - len(a) * T,
            "T": T,
            "n": len(a),
            **{k: a[k].ravel().tolist() for k in ("x_device", "x_proxy", "x_hand", "F_device")},
            "saturated": a["saturated"].astype(int).tolist(),
        }

    def _summarise(self, a):
        """The strip's envelopes and the trail of the periods ``a`` (engine records)."""
        pen = np.array([self.penetration(xd, yd) for xd, yd in a["x_device"]])
        F = np.hypot(*a["F_device"].T)
        step = max(1, -(-len(a) // _TRAIL_POINTS))
        self._frame = {
            "periods": len(a),
            "penetration": [pen.min(), pen.max()],
            "force": [F.min(), F.max()],
            "energy": [a["energy"].min(), a["energy"].max()],
            "trail": a["x_device"][::step].tolist() + [list(self.engine.state()["x_device"])],
        }

    def set_control(self, name, value):
        """Set the control ``name`` (:data:`CONTROLS`, ``'grip'``, ``'display'``,
        ``'environment'``) to ``value``; a refused value raises ValueError and changes nothing."""
        s = self.scenario
        if not isinstance(name, str) or name not in _SET_NAMES:
            raise ValueError(f"name must be one of {_SET_NAMES}, got {_short(name)}")
        if name == "grip":
            self.set_grip(value)
        elif name == "display":
            self.set_display(value)
        elif name == "environment":
            self.set_environment(value)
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
            self.apply(**{name: x})

    # -- what goes back -----------------------------------------------------------------------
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
            "penetration": self.penetration(xd, yd),
            "force": math.hypot(*st["F_device"]),
            "failed": self.engine.failed,
            "wall": (
                {"point": (q.point.x, q.point.y), "normal": (-q.gradient.x, -q.gradient.y)}
                if q is not None and q.distance > -PROXY_RADIUS
                else None
            ),
            "frame": self._frame,
            "batch": self._batch,
            "slowed": self.slowed,
            "dropped": self.dropped,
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
        Without anywidget or pymunk: ``pip install 'twoport[notebook]'``.
    """
    checked_pymunk("twoport.toy.notebook_toy", "notebook")  # the engine behind the canvas
    session = ToySession(scenario, hand_speed)
    return _widget_class()(session)
