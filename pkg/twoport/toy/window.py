"""The desktop toy: ``python -m twoport.toy`` opens a pygame window; the mouse is the hand.

The physics and the controller are :class:`twoport.toy.Engine`, the same
code :func:`twoport.toy.run` runs headless, in the toy's one interactive
session :class:`twoport.toy.session.Session` (the notebook toy's too); this
module turns the mouse and the keys into the session's input and draws
(pixels exist only here and in :mod:`twoport.toy.panels`).  Each frame
simulates the wall-clock time since the previous frame (the session's real-time rule,
:meth:`twoport.toy.session.Session.due`: about 17 periods of the 1 kHz loop
at 60 fps, more when frames come slower, at most
:data:`~twoport.toy.session.REALTIME_MAX_PERIODS`; beyond it the readout's
meter line says ``SLOWED DOWN``) and then draws the scene and the panels.
A recording (``--record FILE``) logs each frame's simulated time that
differs from ``1/fps`` as a ``("dt", seconds)`` action, so a replay
(``--replay FILE``, :func:`twoport.toy.replay.replay`) is identical.  With
``realtime=False`` (tests, replays, benchmarks) a frame simulates
``1/fps`` s, however long it took to draw.

Keys (the help lines at the bottom list them)
    ``k``/``K`` ``k_c``, ``c``/``C`` ``b_c``, ``p``/``P`` ``K_p``, ``i``/``I`` ``K_i``,
    ``w``/``W`` ``k_w``, ``q``/``Q`` ``b_w``, ``t``/``T`` the period ``T``, ``f``/``F``
    ``F_max``: down / up by 1.25; ``m``/``M`` ``m_c`` down / up by 2 (above 64 kg: a pure
    damper); ``g`` next grip; ``e`` rigid / penalty walls; ``d`` impedance / admittance
    display; ``b`` the bound's coupling ((12) or (21)); ``n`` the window's default coupling
    (the bound's for the impedance display; for the admittance display 1.25 times the
    smallest ``b_c`` the true loop holds for every grip and wall of the default family,
    :func:`twoport.sampled.min_stable_b_c`: the bound's 3950 N s/m makes every motion
    saturate); ``r`` reset; ``1``-``6`` toggle the panels (strip chart, force-penetration,
    inset, map, force arrow, buzz band); ``s`` sound; a click on the map sets the coupling;
    ``Esc`` quits.

Sound (off by default) plays the actuator force, held over each period as
the device feels it, through pygame's mixer, so a 50-170 Hz buzz is heard
as one; without a mixer (no audio device) the key says so and nothing fails.

For tests and benchmarks the loop runs ``max_frames`` frames with scripted
events and ``realtime=False``; set ``SDL_VIDEODRIVER=dummy`` for a
window-less run.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np

from .._optional import require
from . import panels as P
from .coupling_map import MapWorker
from .line import expected_contact_stiffness
from .recording import save_recording
from .scene import PROXY_RADIUS, WALLS, Scenario, clamp_to_room, wall_is_active
from .session import Session, default_coupling
from .sound import Sound

__all__ = [
    "SIZE",
    "SCALE",
    "BACKGROUND",
    "to_pixels",
    "to_metres",
    "default_coupling",
    "run_window",
]

SIZE, SCALE = P.SIZE, P.SCALE
#: Background colour (RGB).
BACKGROUND = P.COLOURS["background"]
_HELP = (
    "mouse: hand | k/K k_c | c/C b_c | m/M m_c | p/P K_p | i/I K_i | w/W k_w | q/Q b_w | "
    "t/T T | f/F F_max | g grip | e walls | d display",
    "b bound's coupling | n default | r reset | 1 strip | 2 F-x | 3 inset | 4 map | 5 arrow | "
    "6 band | s sound | click map: coupling | Esc quit",
)
_DEVICE_PX, _HAND_PX = 7, 9
_UP = 1.25
_SCALED = {
    "k": "k_c",
    "c": "b_c",
    "p": "K_p",
    "i": "K_i",
    "w": "k_w",
    "q": "b_w",
    "t": "T",
    "f": "F_max",
}


def to_pixels(x: float, y: float) -> tuple[int, int]:
    """Window pixel of the point ``(x, y)`` (m; pymunk coordinates, y up)."""
    return int(round(P.SCENE[2] / 2 + SCALE * x)), int(round(P.SCENE[3] / 2 - SCALE * y))


def to_metres(px: float, py: float) -> tuple[float, float]:
    """The point (m) under window pixel ``(px, py)``."""
    return (px - P.SCENE[2] / 2) / SCALE, (P.SCENE[3] / 2 - py) / SCALE


class _Toy(Session):
    """State of the window: the toy's one session (:class:`~twoport.toy.session.Session`), and the
    window's own panels, maps, sound and status line."""

    def __init__(self, scenario, pygame, map_wait=False, hand_speed=0.5, clock=None):
        super().__init__(scenario, hand_speed, clock)
        self.next_dt = None  # a replayed frame's simulated time (the ("dt", s) action)
        self.panels = dict.fromkeys(P.PANELS, True)
        self.hist = P.History()
        self.maps = MapWorker()
        self.maps_small = MapWorker(20, 20)
        self.map_wait, self.map_cache = map_wait, None
        self.inset_cache = None  # the inset's walls, kept while its focus stays
        self.sound = Sound(pygame)
        self.status = ""
        self.last = None  # the last frame's periods (engine records)
        self.running = True

    def coupling_map(self):
        worker = self.maps if self.scenario.display == "impedance" else self.maps_small
        return worker.get(self.scenario, wait=self.map_wait)

    def _try(self, change, *args, **kw):
        """A session change; a refused one sets the status line instead (and changes nothing)."""
        try:
            change(*args, **kw)
        except ValueError as exc:
            self.status = str(exc)
            return False
        self.status = ""
        return True

    def set(self, **kw):
        """Change scenario parameters (validated by Scenario); the motion goes on."""
        return self._try(self.apply, **kw)

    def act(self, action):
        """Apply one action: ``('motion', px, py)``, ``('click', px, py)``, ``('key', ch)``."""
        kind = action[0]
        if kind == "quit" or action == ("key", "escape"):
            self.running = False
        elif kind == "motion":
            px, py = action[1:]
            if px < P.SCENE[2] and py < P.SCENE[3]:  # over a panel the hand stays where it is
                self.target = clamp_to_room(*to_metres(px, py))
        elif kind == "dt":
            self.next_dt = float(action[1])
        elif kind == "click":
            self.click(action[1:])
        elif kind == "key":
            self.key(action[1])

    def click(self, pos):
        if not self.panels["map"]:
            return
        c = P.map_coupling_at(self.coupling_map(), pos)
        if c is None:
            return
        if self.scenario.display == "impedance":
            self.set(k_c=c[0], b_c=c[1])
        else:
            self.set(m_c=c[0], b_c=c[1])

    def key(self, ch):
        s = self.scenario
        low = ch.lower()
        if low in _SCALED and len(ch) == 1:
            name = _SCALED[low]
            if name == "k_c" and s.display != "impedance":
                return
            f = _UP if ch.isupper() else 1 / _UP
            self.set(**{name: getattr(s, name) * f})
        elif ch in ("m", "M") and s.display == "admittance":
            if ch == "m":
                m_c = 64.0 if math.isinf(s.m_c) else s.m_c / 2
            else:
                m_c = math.inf if s.m_c >= 64.0 else s.m_c * 2
            self.set(m_c=m_c)
        elif ch == "g":
            self._try(self.next_grip)
        elif ch == "d":
            self._try(self.set_display, "admittance" if s.display == "impedance" else "impedance")
        elif ch == "e":
            self._try(self.set_environment, "penalty" if s.environment == "rigid" else "rigid")
        elif ch == "b":
            self._try(self.coupling, "bound")
        elif ch == "n":
            self._try(self.coupling, "default")
        elif ch == "r":
            self.reset()
        elif ch in "123456" and len(ch) == 1:
            name = P.PANELS[int(ch) - 1]
            self.panels[name] = not self.panels[name]
        elif ch == "s":
            self.status = self.sound.toggle()

    def frame(self, fps, trace=None, dt=None):
        """Simulate one frame (``dt`` s; default: a replayed ``("dt", s)`` action's, else 1/fps):
        the hand moves toward the mouse; the frame's periods go to the panels (and to ``trace``, a
        list, if given)."""
        if dt is None:
            dt = self.next_dt if self.next_dt is not None else 1.0 / fps
        self.next_dt = None
        out = self.advance(dt)
        if out is None:
            return
        t0, a = out
        T = self.scenario.T
        if trace is not None:
            flat = a.view(np.float64).reshape(len(a), -1)  # the engine's 15 columns
            trace.extend((t0 + k * T,) + tuple(r) for k, r in enumerate(flat.tolist()))
        pen = np.array([self.penetration(xd, yd) for xd, yd in a["x_device"]])
        F = np.hypot(*a["F_device"].T)
        self.hist.add(pen, F, a["energy"], a["contact"] > 0)
        self.last = a
        self.sound.feed(a["F_device"][:, 0], T)


def _inset_geometry(toy, st):
    xp, xd = st["x_proxy"], st["x_device"]
    q = toy.engine.walls.point_query_nearest(xp, 0.03, toy.engine.filter)
    if q is not None and q.distance > -PROXY_RADIUS:
        focus, n = (q.point.x, q.point.y), (-q.gradient.x, -q.gradient.y)
    else:
        focus, n = xd, (1.0, 0.0)
    pos = toy.last["x_device"] if toy.last is not None else np.array([xd])
    along = pos @ np.array(n)
    return focus, n, xp, xd, tuple(pos[np.argmin(along)]), tuple(pos[np.argmax(along)])


def _background(screen, pygame):
    """The scene's still part, the background and the walls, drawn on ``screen`` and kept (a copy
    of the screen, blitted at the start of every frame instead of drawing it again)."""
    screen.fill(BACKGROUND)
    for verts in WALLS.values():
        pygame.draw.polygon(screen, P.COLOURS["wall"], [to_pixels(x, y) for x, y in verts])
    return screen.copy()


def _draw(screen, font, toy, pygame, fps_now, background):
    C = P.COLOURS
    screen.blit(background, (0, 0))
    st = toy.engine.state()
    dev, prx, hand = (to_pixels(*st[k]) for k in ("x_device", "x_proxy", "x_hand"))
    if toy.panels["band"] and toy.last is not None:  # the device's positions over the frame
        pts = [to_pixels(x, y) for x, y in toy.last["x_device"].tolist()]
        if len(pts) >= 2:
            pygame.draw.lines(screen, C["band"], False, pts, 5)
    pygame.draw.line(screen, C["hand"], hand, dev, 2)
    pygame.draw.line(screen, C["force"], dev, prx, 2)
    pygame.draw.circle(screen, C["proxy"], prx, max(2, int(round(PROXY_RADIUS * SCALE))), 3)
    pygame.draw.circle(screen, C["device"], dev, _DEVICE_PX)
    pygame.draw.circle(screen, C["hand"], hand, _HAND_PX, 2)
    r = _HAND_PX + 4
    for ux, uy in ((1, 0), (0, 1)):  # the hand's cross
        end_a, end_b = (hand[0] - ux * r, hand[1] - uy * r), (hand[0] + ux * r, hand[1] + uy * r)
        pygame.draw.line(screen, C["hand"], end_a, end_b, 1)
    F = st["F_device"]
    if toy.panels["arrow"]:  # the actuator's force on the device is -F_d
        P.draw_arrow(screen, pygame, dev, (-F[0], -F[1]))
        P.draw_text(
            screen, font, f"arrow: force on the device, {P.ARROW_PX_PER_N:g} px/N", (10, 4 + 18 * 5)
        )
    _readout(screen, font, toy, st, fps_now)
    if toy.panels["strip"]:
        P.draw_strip(screen, pygame, font, toy.hist, toy.scenario.F_max)
    s = toy.scenario
    if toy.panels["fx"]:
        k_name, k = ("k_c", s.k_c) if s.display == "impedance" else ("K_i", s.K_i)
        k_w = math.inf if s.environment == "rigid" else s.k_w
        k_line = expected_contact_stiffness(k, k_w) if k > 0 else 0.0
        P.draw_fx(screen, pygame, font, toy.hist, k_line, k_name)
    if toy.panels["inset"]:
        geometry = _inset_geometry(toy, st)
        band = toy.panels["band"]
        toy.inset_cache = P.draw_inset(
            screen, pygame, font, *geometry, band=band, cache=toy.inset_cache
        )
    if toy.panels["map"]:
        point = (s.k_c, s.b_c) if s.display == "impedance" else (s.m_c, s.b_c)
        toy.map_cache = P.draw_map(screen, pygame, font, toy.coupling_map(), point, toy.map_cache)
    for i, line in enumerate(_HELP):
        P.draw_text(screen, font, line, (10, SIZE[1] - 38 + 18 * i))


def _readout(screen, font, toy, st, fps_now):
    for i, line in enumerate(readout_lines(toy, st, fps_now)):
        if line:
            P.draw_text(screen, font, line, (10, 4 + 18 * i))


def readout_lines(toy, st, fps_now=None):
    """The readout's lines (the coupling and walls, the grip, the library's verdicts, the meter,
    the status) for the window state ``toy`` and the engine's sample ``st``."""
    s = toy.scenario
    if s.display == "impedance":
        coupling = f"impedance display (8): k_c = {s.k_c:.4g} N/m, b_c = {s.b_c:.4g} N s/m"
        bound = "(12)"
    else:
        mc = "inf (pure damper)" if math.isinf(s.m_c) else f"{s.m_c:.3g} kg"
        coupling = (
            f"admittance display, PI K_p = {s.K_p:.3g} N s/m, K_i = {s.K_i:.3g} N/m (13) "
            f"+ (17): m_c = {mc}, b_c = {s.b_c:.4g} N s/m"
        )
        bound = "(21)"
    walls = (
        "rigid walls"
        if s.environment == "rigid"
        else f"penalty walls k_w = {s.k_w:.3g} N/m, b_w = {s.b_w:.3g} N s/m"
        + (" (active wall: b_w < k_w T/2)" if wall_is_active(s) else "")
    )
    grip = (
        f"grip '{toy.grip}': m_h = {s.m_h:g} kg, b_h = {s.b_h:g} N s/m, k_h = {s.k_h:g} N/m"
        f" | T = {s.T * 1e3:.4g} ms, F_max = {s.F_max:.3g} N"
    )
    lv = toy.verdict
    if isinstance(lv, str):
        lib = lv
    else:
        lib = (
            f"bound {bound}: {'unconditionally stable' if lv.bound else 'NOT uncond. stable'}"
            f" | exact loop, this grip and {'the active wall' if lv.active_wall else 'walls'}: "
            f"{'stable' if lv.exact else 'UNSTABLE'} "
            f"(|z| = {max(lv.contact_radius, lv.free_radius):.5f})"
        )
    E = st["energy"]
    meter = (
        f"energy into the controller {E * 1e3:+8.3f} mJ | |F_d| = "
        f"{math.hypot(*st['F_device']):5.2f} N{' SATURATED' if st['saturated'] else ''} | "
        f"t = {st['t']:6.2f} s"
        + (f" | {fps_now:4.0f} fps" if fps_now is not None else "")
        + (" | SLOWED DOWN (the machine cannot keep up)" if toy.slowed else "")
    )
    return (coupling + " | " + walls, grip, lib, meter, toy.status)


def _action(ev, pygame):
    """The action a pygame event asks for, or None."""
    if ev.type == pygame.QUIT:
        return ("quit",)
    if ev.type == pygame.MOUSEMOTION:
        return ("motion", int(ev.pos[0]), int(ev.pos[1]))
    if ev.type == pygame.MOUSEBUTTONDOWN and getattr(ev, "button", 1) == 1:
        return ("click", int(ev.pos[0]), int(ev.pos[1]))
    if ev.type == pygame.KEYDOWN:
        if ev.key == pygame.K_ESCAPE:
            return ("key", "escape")
        ch = getattr(ev, "unicode", "") or ""
        if not ch:
            name = pygame.key.name(ev.key)
            shift = getattr(ev, "mod", 0) & pygame.KMOD_SHIFT
            ch = name.upper() if shift and len(name) == 1 else name
        return ("key", ch) if ch else None
    return None


def run_window(
    scenario: Scenario | None = None,
    max_frames: int | None = None,
    events=(),
    screenshot=None,
    fps: int = 60,
    realtime: bool = True,
    hand_speed: float = 0.5,
    actions=(),
    record=None,
    trace=None,
    clock=None,
) -> dict:
    """Open the toy's window and run its loop (needs pygame).

    Parameters
    ----------
    scenario : Scenario, optional
        Starting parameters (default: the impedance display with the bound's
        stiffest coupling (12), a firm grip, rigid walls, the hand at the
        box's centre-left).  Its waypoints after the first are not used: the
        mouse is the hand.
    max_frames : int >= 1, optional
        Stop after this many frames (default: run until the window is closed or Esc).
    events : iterable of (frame, pygame.event.Event)
        Events posted at the start of the given frame (tests drive the window with them).
    screenshot : path, optional
        Save the window to this PNG file when the loop ends.
    fps : int in [1, 1000]
        Frames per second asked for.
    realtime : bool
        Simulated time follows ``clock`` (each frame simulates the time since
        the previous one, :meth:`~twoport.toy.session.Session.due`), wait for
        the frame clock and compute the coupling map in the background
        (``False``: each frame simulates ``1/fps`` s, as fast as possible,
        each map computed when asked for; for tests, replays and benchmarks).
    hand_speed : float > 0
        Largest speed (m/s) at which the hand follows the mouse.
    actions : iterable of (frame, kind, *args)
        Actions applied at the start of their frame (a recording's,
        :func:`twoport.toy.replay.replay`).
    record : path, optional
        Write the session to this JSON file at the end (:mod:`twoport.toy.recording`).
    trace : path, optional
        Write every period's engine sample to this CSV file at the end.
    clock : callable, optional
        The wall clock (seconds) of pacing and of simulated time when
        ``realtime`` (default :func:`time.perf_counter`; tests pass a fake
        one).

    Returns
    -------
    dict
        ``frames``, ``seconds`` (wall-clock), ``fps`` (frames per wall-clock second),
        ``sim_time`` (s simulated), ``dropped`` (clock seconds not simulated: the frames that
        hit the cap), ``slowed`` (the mark at the end), ``scenario`` (the final parameters),
        ``state`` (the engine's last sample), ``panels`` (which are on), ``status`` (the last
        message: a refused parameter, the sound), ``readout`` (the readout's lines at the end).
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    # twoport.toy.run runs without pygame; the window does not
    pygame = require("pygame", "the toy's window (twoport.toy.window)", "toy")
    if scenario is None:
        scenario = Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    if max_frames is not None and (
        isinstance(max_frames, bool) or not isinstance(max_frames, int) or max_frames < 1
    ):
        raise ValueError(f"max_frames must be an integer >= 1 or None, got {max_frames!r}")
    if isinstance(fps, bool) or not isinstance(fps, int) or not 1 <= fps <= 1000:
        raise ValueError(f"fps must be an integer in [1, 1000], got {fps!r}")
    if not (isinstance(hand_speed, (int, float)) and 0 < hand_speed < math.inf):
        raise ValueError(f"hand_speed must be in (0, inf) m/s, got {hand_speed!r}")
    for name, path in (("screenshot", screenshot), ("record", record)):
        # checked before the first frame: a run of many frames must not end in a bad path
        if path is not None and not Path(path).resolve().parent.is_dir():
            raise ValueError(f"{name} must be a file in an existing folder, got {str(path)!r}")
    scheduled: dict[int, list] = {}  # frame -> its pygame events
    planned: dict[int, list[tuple]] = {}  # frame -> its actions
    for item in events:
        try:
            frame, ev = item
        except (TypeError, ValueError):
            raise ValueError(
                f"events must be (frame, pygame.event.Event) pairs, got {item!r}"
            ) from None
        scheduled.setdefault(int(frame), []).append(ev)
    for a in actions:
        planned.setdefault(int(a[0]), []).append(tuple(a[1:]))
    if clock is not None and not callable(clock):
        raise ValueError(f"clock must be a callable returning seconds, got {clock!r}")
    clock = time.perf_counter if clock is None else clock
    toy = _Toy(scenario, pygame, map_wait=not realtime, hand_speed=hand_speed, clock=clock)
    periods: list | None = [] if trace is not None else None  # the engine's records
    log: list = []
    try:
        try:
            pygame.display.init()
            pygame.font.init()
            screen = pygame.display.set_mode(SIZE)
        except pygame.error as exc:  # pragma: no cover - depends on the machine
            raise RuntimeError(
                f"no window can be opened here ({exc}); for a window-less run set "
                "SDL_VIDEODRIVER=dummy"
            ) from exc
        pygame.display.set_caption("twoport toy: push the device against the walls (Esc quits)")
        # text rendered once per line and colour (P.CachedFont), the walls once (_background)
        font = P.CachedFont(pygame.font.Font(None, 18))
        background = _background(screen, pygame)
        # Pacing by deadlines, not pygame's Clock.tick: tick waits 1/fps after the previous tick,
        # so every late wake-up of a busy machine's scheduler is lost for good and the rate
        # drifts below fps; a deadline schedule makes up a late frame with a shorter wait.
        deadline = clock()
        stamps: list[float] = []
        frames, t_start = 0, clock()
        if realtime:
            toy.due(t_start)  # the real-time count starts here
        fps_now = float(fps) if realtime else None
        while toy.running and (max_frames is None or frames < max_frames):
            for ev in scheduled.get(frames, ()):
                pygame.event.post(ev)
            todo = list(planned.get(frames, ()))
            todo += [a for a in (_action(ev, pygame) for ev in pygame.event.get()) if a]
            for a in todo:
                log.append((frames,) + a)
                toy.act(a)
            dt = None
            if realtime:
                dt = toy.due()
                if dt != 1.0 / fps:  # logged so that a replay simulates the same time
                    log.append((frames, "dt", dt))
            toy.frame(fps, periods, dt)
            _draw(screen, font, toy, pygame, fps_now, background)
            pygame.display.flip()
            frames += 1
            if realtime:
                deadline += 1.0 / fps
                now = clock()
                if deadline > now:
                    time.sleep(deadline - now)
                elif now - deadline > 0.1:  # far behind (a pause, a slow frame): do not race
                    deadline = now
                stamps = (stamps + [clock()])[-31:]
                if len(stamps) > 1:
                    fps_now = (len(stamps) - 1) / (stamps[-1] - stamps[0])
            else:
                fps_now = None  # not paced: the drawing is the same whatever the machine
        seconds = clock() - t_start
        if screenshot is not None:
            pygame.image.save(screen, os.fspath(screenshot))
        st = toy.engine.state()
        if record is not None:
            final = {k: st[k] for k in ("t", "x_device", "v_device", "x_proxy", "energy")}
            save_recording(record, scenario, fps, hand_speed, frames, log, final)
        if trace is not None:
            _write_trace(trace, periods)
        return {
            "frames": frames,
            "seconds": seconds,
            "fps": frames / seconds if seconds > 0 else math.inf,
            "sim_time": toy.engine.t,
            "dropped": toy.dropped,
            "slowed": toy.slowed,
            "scenario": toy.scenario,
            "state": st,
            "panels": dict(toy.panels),
            "status": toy.status,
            "readout": readout_lines(toy, st),
        }
    finally:
        if toy.sound.ok:
            pygame.mixer.quit()
        pygame.display.quit()
        pygame.font.quit()


_COLUMNS = "t,x_d,y_d,v_x,v_y,x_e,y_e,r_x,r_y,F_x,F_y,Fh_x,Fh_y,energy,contact,saturated"


def _write_trace(path, periods):
    with open(path, "w", encoding="utf-8") as f:
        f.write(_COLUMNS + "\n")
        for row in periods:
            f.write(",".join(repr(float(c)) if i < 14 else str(int(c)) for i, c in enumerate(row)))
            f.write("\n")
