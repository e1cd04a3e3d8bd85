"""The desktop toy: ``python -m twoport.toy`` opens a pygame window; the mouse is the hand.

The physics and the controller are :class:`twoport.toy.Engine`, the same
code :func:`twoport.toy.run` runs headless; this module only moves the
hand, handles the keys and draws (pixels exist only here).  Each frame
simulates ``1/fps`` s of the 1 kHz loop (about 17 periods, a fraction of a
millisecond) and then draws the walls, the device, the proxy and the hand.

Keys (a help line is shown on screen)
    ``k`` / ``K``  coupling spring ``k_c`` down / up (x 1.25; impedance display)
    ``c`` / ``C``  coupling damper ``b_c`` down / up (x 1.25)
    ``m`` / ``M``  coupling mass ``m_c`` down / up (x 2; admittance display; above 64 kg: a pure
    damper)
    ``g``          next grip (:data:`twoport.toy.GRIPS`, a light touch to a stiff grip)
    ``d``          impedance / admittance display
    ``e``          rigid / penalty walls
    ``b``          the library's design coupling for this display (the bound's)
    ``r``          reset (device and proxy to the hand, controller state cleared)
    ``Esc``        quit

The readout shows the parameters, whether the library says the coupling is
unconditionally stable (the bound (12) or (21)), the exact sampled-data
verdict for the current grip and walls, and the energy meter (the
passivity observer at the controller port).

For tests and benchmarks the loop runs for ``max_frames`` frames with
scripted events and ``realtime=False``; set ``SDL_VIDEODRIVER=dummy`` for a
window-less run.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import replace

import numpy as np

from .engine import Engine
from .scene import GRIPS, PROXY_RADIUS, ROOM, WALLS, Scenario
from .verdict import library_verdict

__all__ = ["SIZE", "SCALE", "BACKGROUND", "to_pixels", "to_metres", "run_window", "main"]

#: Window size (pixels).
SIZE = (960, 640)
#: Pixels per metre.
SCALE = 4000.0
#: Background colour (RGB).
BACKGROUND = (250, 250, 250)
_WALL = (165, 165, 175)
_DEVICE = (30, 100, 220)
_PROXY = (240, 140, 20)
_HAND = (20, 150, 60)
_COUPLING = (220, 40, 40)
_TEXT = (20, 20, 20)
_HELP = (
    "mouse: hand | k/K k_c | c/C b_c | m/M m_c | g grip | d display | e walls | b bound's design | "
    "r reset | Esc quit"
)
_DEVICE_PX = 7
_HAND_PX = 9


def to_pixels(x: float, y: float) -> tuple[int, int]:
    """Window pixel of the point ``(x, y)`` (m; pymunk coordinates, y up)."""
    return int(round(SIZE[0] / 2 + SCALE * x)), int(round(SIZE[1] / 2 - SCALE * y))


def to_metres(px: float, py: float) -> tuple[float, float]:
    """The point (m) under window pixel ``(px, py)``."""
    return (px - SIZE[0] / 2) / SCALE, (SIZE[1] / 2 - py) / SCALE


def _clamp_to_room(x, y):
    m = PROXY_RADIUS + 0.001
    x0, x1, y0, y1 = ROOM
    return min(max(x, x0 + m), x1 - m), min(max(y, y0 + m), y1 - m)


class _Toy:
    """State of the window: the scenario played, the engine, the couplings of both displays."""

    def __init__(self, scenario):
        self.base = scenario
        self.couplings = {"impedance": None, "admittance": None}
        self.scenario = scenario
        self.couplings[scenario.display] = self._coupling_of(scenario)
        self.engine = Engine(scenario)
        self.hand = scenario.hand[0][1:]
        self.target = self.hand
        self.carry = 0.0
        self.grip = next((n for n, g in GRIPS.items() if g == scenario.grip), "custom")
        self.verdict = None
        self._update_verdict()

    @staticmethod
    def _coupling_of(s):
        return (
            {"k_c": s.k_c, "b_c": s.b_c}
            if s.display == "impedance"
            else {"m_c": s.m_c, "b_c": s.b_c}
        )

    def _update_verdict(self):
        s = self.scenario
        try:
            self.verdict = library_verdict(replace(s, b_w=max(s.b_w, s.k_w * s.T / 2)))
        except ValueError as exc:  # pragma: no cover - a parameter the analysis does not take
            self.verdict = str(exc)

    def set(self, reset=False, **kw):
        """Change scenario parameters (validated by Scenario); keep the motion unless ``reset``."""
        try:
            s = replace(self.scenario, **kw)
        except ValueError:
            return False
        self.scenario = s
        self.couplings[s.display] = self._coupling_of(s)
        if reset:
            self.reset()
        else:
            self.engine.configure(s)
        self._update_verdict()
        return True

    def reset(self):
        x, y = self.hand
        try:
            start = replace(
                self.scenario, hand=((0.0, x, y),), duration=max(self.scenario.duration, 0.5)
            )
        except ValueError:  # the hand is over a wall: start again where the scenario started
            start = replace(
                self.scenario, hand=(self.base.hand[0],), duration=max(self.scenario.duration, 0.5)
            )
            self.hand = self.target = start.hand[0][1:]
        self.engine = Engine(start)

    def key(self, event, pygame):
        ch = getattr(event, "unicode", "") or ""
        if not ch:
            name = pygame.key.name(event.key) if hasattr(event, "key") else ""
            ch = (
                name.upper()
                if (getattr(event, "mod", 0) & pygame.KMOD_SHIFT) and len(name) == 1
                else name
            )
        s = self.scenario
        if ch in ("k", "K") and s.display == "impedance":
            self.set(k_c=s.k_c * (1.25 if ch == "K" else 0.8))
        elif ch in ("c", "C"):
            self.set(b_c=s.b_c * (1.25 if ch == "C" else 0.8))
        elif ch in ("m", "M") and s.display == "admittance":
            if ch == "m":
                m_c = 64.0 if math.isinf(s.m_c) else s.m_c / 2
            else:
                m_c = math.inf if s.m_c >= 64.0 else s.m_c * 2
            self.set(m_c=m_c)
        elif ch == "g":
            names = list(GRIPS)
            self.grip = (
                names[(names.index(self.grip) + 1) % len(names)] if self.grip in names else names[0]
            )
            g = GRIPS[self.grip]
            self.set(m_h=g.m_h, b_h=g.b_h, k_h=g.k_h)
        elif ch == "d":
            new = "admittance" if s.display == "impedance" else "impedance"
            c = self.couplings[new] or {}
            if new == "impedance":
                self.set(display=new, k_c=c.get("k_c"), b_c=c.get("b_c"))
            else:
                self.set(display=new, b_c=c.get("b_c"), m_c=c.get("m_c", math.inf))
        elif ch == "e":
            self.set(environment="penalty" if s.environment == "rigid" else "rigid")
        elif ch == "b":
            if s.display == "impedance":
                self.set(k_c=None, b_c=None)
            else:
                self.set(b_c=None, m_c=math.inf)
        elif ch == "r":
            self.reset()

    def frame(self, fps, hand_speed):
        """Simulate one frame (1/fps s): the hand moves toward the mouse, at most ``hand_speed``

        m/s.
        """
        T = self.scenario.T
        self.carry += 1.0 / (fps * T)
        n = int(self.carry + 1e-9)
        self.carry -= n
        if n == 0:
            return
        x0, y0 = self.hand
        tx, ty = self.target
        dx, dy = tx - x0, ty - y0
        d = math.hypot(dx, dy)
        lim = hand_speed * n * T
        if d > lim:
            dx, dy = dx * lim / d, dy * lim / d
        x1, y1 = x0 + dx, y0 + dy
        f = np.linspace(0.0, 1.0, n + 1)
        self.engine.advance((x0 + f * dx).tolist(), (y0 + f * dy).tolist())
        self.hand = (x1, y1)


def _draw(screen, font, toy, pygame, fps_now):
    screen.fill(BACKGROUND)
    for verts in WALLS.values():
        pygame.draw.polygon(screen, _WALL, [to_pixels(x, y) for x, y in verts])
    st = toy.engine.state()
    dev = to_pixels(*st["x_device"])
    prx = to_pixels(*st["x_proxy"])
    hand = to_pixels(*st["x_hand"])
    pygame.draw.line(screen, _HAND, hand, dev, 2)
    pygame.draw.line(screen, _COUPLING, dev, prx, 2)
    pygame.draw.circle(screen, _PROXY, prx, max(2, int(round(PROXY_RADIUS * SCALE))), 3)
    pygame.draw.circle(screen, _DEVICE, dev, _DEVICE_PX)
    pygame.draw.circle(screen, _HAND, hand, _HAND_PX, 2)
    pygame.draw.line(
        screen, _HAND, (hand[0] - _HAND_PX - 4, hand[1]), (hand[0] + _HAND_PX + 4, hand[1]), 1
    )
    pygame.draw.line(
        screen, _HAND, (hand[0], hand[1] - _HAND_PX - 4), (hand[0], hand[1] + _HAND_PX + 4), 1
    )
    s = toy.scenario
    if s.display == "impedance":
        coupling = (
            f"impedance display, spring-damper (8): k_c = {s.k_c:.4g} N/m, b_c = {s.b_c:.4g} N s/m"
        )
        bound = "(12)"
    else:
        mc = "inf (pure damper)" if math.isinf(s.m_c) else f"{s.m_c:.3g} kg"
        coupling = (
            f"admittance display, PI (13) + mass-damper (17): m_c = {mc}, b_c = {s.b_c:.4g} N s/m"
        )
        bound = "(21)"
    walls = (
        "rigid walls"
        if s.environment == "rigid"
        else f"penalty walls k_w = {s.k_w:.3g} N/m, b_w = {s.b_w:.3g} N s/m"
    )
    grip = f"grip '{toy.grip}': m_h = {s.m_h:g} kg, b_h = {s.b_h:g} N s/m, k_h = {s.k_h:g} N/m"
    lv = toy.verdict
    if isinstance(lv, str):
        lib = lv
    else:
        lib = (
            f"bound {bound}: "
            f"{'unconditionally stable' if lv.bound else 'NOT unconditionally stable'}"
            " | exact loop, "
            f"this grip and walls: {'stable' if lv.exact else 'UNSTABLE'} "
            f"(|z| = {max(lv.contact_radius, lv.free_radius):.5f})"
        )
    E = st["energy"]
    meter = (
        f"energy into the controller {E * 1e3:+8.3f} mJ | "
        f"|F_d| = {math.hypot(*st['F_device']):5.2f} N"
        f"{' SATURATED' if st['saturated'] else ''} | t = {st['t']:6.2f} s"
        + (f" | {fps_now:4.0f} fps" if fps_now is not None else "")
    )
    for i, line in enumerate((coupling + " | " + walls, grip, lib, meter)):
        screen.blit(font.render(line, True, _TEXT), (10, 4 + 18 * i))
    screen.blit(font.render(_HELP, True, _TEXT), (10, SIZE[1] - 22))
    # the energy meter as a bar: green while the controller has absorbed energy, red once it has
    # generated some
    x0, y0 = SIZE[0] - 210, SIZE[1] - 48
    pygame.draw.rect(screen, (200, 200, 200), (x0, y0, 200, 12), 1)
    frac = max(-1.0, min(1.0, math.copysign(math.log10(1.0 + abs(E) * 1e4) / 3.0, E)))
    w = int(round(100 * abs(frac)))
    col = (40, 170, 60) if E >= 0 else (220, 40, 40)
    pygame.draw.rect(screen, col, (x0 + 100, y0, w, 12) if E >= 0 else (x0 + 100 - w, y0, w, 12))
    pygame.draw.line(screen, _TEXT, (x0 + 100, y0 - 2), (x0 + 100, y0 + 13), 1)


def run_window(
    scenario: Scenario | None = None,
    max_frames: int | None = None,
    events=(),
    screenshot=None,
    fps: int = 60,
    realtime: bool = True,
    hand_speed: float = 0.5,
) -> dict:
    """Open the toy's window and run its loop (needs pygame).

    Parameters
    ----------
    scenario : Scenario, optional
        Starting parameters (default: the impedance display with the bound's
        stiffest coupling (12), a firm grip, rigid walls, the hand at the
        box's centre-left).  Its waypoints after the first are not used: the
        mouse is the hand.
    max_frames : int, optional
        Stop after this many frames (default: run until the window is closed or Esc).
    events : iterable of (frame, pygame.event.Event)
        Events posted at the start of the given frame (tests drive the window with them).
    screenshot : path, optional
        Save the window to this PNG file when the loop ends.
    fps : int
        Frames per second; each frame simulates ``1/fps`` s.
    realtime : bool
        Wait for the frame clock (``False``: run as fast as possible, for tests and benchmarks).
    hand_speed : float
        Largest speed (m/s) at which the hand follows the mouse.

    Returns
    -------
    dict
        ``frames``, ``seconds`` (wall-clock), ``fps`` (frames per wall-clock second),
        ``sim_time`` (s simulated), ``scenario`` (the final parameters), ``state`` (the engine's
        last sample).
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    try:
        import pygame
    except ImportError as exc:  # pragma: no cover
        raise RuntimeError(
            "the desktop toy needs pygame (pip install pygame); twoport.toy.run runs without it"
        ) from exc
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
    scheduled = {}
    for item in events:
        try:
            frame, ev = item
        except (TypeError, ValueError):
            raise ValueError(
                f"events must be (frame, pygame.event.Event) pairs, got {item!r}"
            ) from None
        scheduled.setdefault(int(frame), []).append(ev)
    toy = _Toy(scenario)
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
        font = pygame.font.Font(None, 20)
        clock = pygame.time.Clock()
        frames, t_start = 0, time.perf_counter()
        fps_now = float(fps) if realtime else None
        running = True
        while running and (max_frames is None or frames < max_frames):
            for ev in scheduled.get(frames, ()):
                pygame.event.post(ev)
            for ev in pygame.event.get():
                if ev.type == pygame.QUIT or (
                    ev.type == pygame.KEYDOWN and ev.key == pygame.K_ESCAPE
                ):
                    running = False
                elif ev.type == pygame.MOUSEMOTION:
                    toy.target = _clamp_to_room(*to_metres(*ev.pos))
                elif ev.type == pygame.KEYDOWN:
                    toy.key(ev, pygame)
            toy.frame(fps, hand_speed)
            _draw(screen, font, toy, pygame, fps_now)
            pygame.display.flip()
            frames += 1
            if realtime:
                clock.tick(fps)
                fps_now = clock.get_fps() or float(fps)
            else:
                fps_now = None  # not paced: the drawing is the same whatever the machine
        seconds = time.perf_counter() - t_start
        if screenshot is not None:
            pygame.image.save(screen, os.fspath(screenshot))
        return {
            "frames": frames,
            "seconds": seconds,
            "fps": frames / seconds if seconds > 0 else math.inf,
            "sim_time": toy.engine.t,
            "scenario": toy.scenario,
            "state": toy.engine.state(),
        }
    finally:
        pygame.display.quit()
        pygame.font.quit()


def main(argv=None) -> int:  # pragma: no cover - interactive
    """Entry point of ``python -m twoport.toy``: open the window (needs a display, or

    ``SDL_VIDEODRIVER=dummy``).
    """
    import argparse

    p = argparse.ArgumentParser(
        prog="python -m twoport.toy", description="Push a haptic device against virtual walls."
    )
    p.add_argument("--display", choices=("impedance", "admittance"), default="impedance")
    p.add_argument("--environment", choices=("rigid", "penalty"), default="rigid")
    p.add_argument("--grip", choices=list(GRIPS), default="firm")
    p.add_argument("--frames", type=int, default=None, help="stop after this many frames")
    p.add_argument("--screenshot", default=None, help="save the window to this PNG at the end")
    a = p.parse_args(argv)
    g = GRIPS[a.grip]
    s = Scenario(
        display=a.display,
        environment=a.environment,
        m_h=g.m_h,
        b_h=g.b_h,
        k_h=g.k_h,
        hand=((0.0, -0.02, 0.0),),
        duration=0.5,
    )
    out = run_window(s, max_frames=a.frames, screenshot=a.screenshot)
    print(f"{out['frames']} frames, {out['sim_time']:.2f} s simulated, {out['fps']:.1f} fps")
    return 0
