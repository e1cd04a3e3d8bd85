"""Tests of twoport.toy.window, the pygame window, run headless (SDL_VIDEODRIVER=dummy).

The window is driven for a number of frames with posted mouse and key
events; the screenshot must show the walls, the device, the proxy and the
hand where the geometry (twoport.toy.WALLS, to_pixels) puts them.
"""

import math
import os
import subprocess
import sys

os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ["SDL_AUDIODRIVER"] = "dummy"
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

import numpy as np  # noqa: E402
import pygame  # noqa: E402
import pytest  # noqa: E402

import twoport as tp  # noqa: E402
from twoport import toy as ts  # noqa: E402
from twoport.toy import window as tw  # noqa: E402


def _load(path):
    img = pygame.image.load(os.fspath(path))
    return np.transpose(pygame.surfarray.array3d(img), (1, 0, 2))  # rows = y pixels


def _non_background(img, cx, cy, r):
    patch = img[max(0, cy - r) : cy + r + 1, max(0, cx - r) : cx + r + 1].reshape(-1, 3)
    return np.any(np.abs(patch.astype(int) - np.array(tw.BACKGROUND)).sum(axis=1) > 60)


def _colour_near(img, cx, cy, r, colour, tol=40):
    patch = img[max(0, cy - r) : cy + r + 1, max(0, cx - r) : cx + r + 1].reshape(-1, 3).astype(int)
    return np.any(np.abs(patch - np.array(colour)).sum(axis=1) < tol)


def _motion(x, y):
    return pygame.event.Event(
        pygame.MOUSEMOTION, pos=tw.to_pixels(x, y), rel=(0, 0), buttons=(0, 0, 0)
    )


def _key(ch):
    return pygame.event.Event(
        pygame.KEYDOWN,
        key=getattr(pygame, f"K_{ch.lower()}"),
        unicode=ch,
        mod=pygame.KMOD_SHIFT if ch.isupper() else 0,
        scancode=0,
    )


def test_pixels_round_trip():
    for x, y in [(0.0, 0.0), (0.03, -0.02), (-0.1, 0.06)]:
        px, py = tw.to_pixels(x, y)
        assert tw.to_metres(px, py) == pytest.approx((x, y), abs=0.5 / tw.SCALE)


def test_screenshot_shows_walls_device_proxy_and_hand(tmp_path):
    """Move the hand (mouse) to a point in free space, let the device follow, then check the

    screenshot.
    """
    target = (-0.01, 0.02)
    shot = tmp_path / "toy.png"
    out = tw.run_window(
        max_frames=40, events=[(0, _motion(*target))], screenshot=shot, realtime=False
    )
    assert out["frames"] == 40 and shot.exists()
    st = out["state"]
    assert st["x_hand"] == pytest.approx(
        target, abs=1e-9
    )  # the hand reached the mouse (0.5 m/s limit, 0.67 s)
    img = _load(shot)
    assert img.shape[:2] == (tw.SIZE[1], tw.SIZE[0])
    # walls: the centres of the block, the slanted wall and a box wall are wall-coloured
    for name in ("block", "slant", "box_left", "box_bottom"):
        cx, cy = tw.to_pixels(*np.mean(ts.WALLS[name], axis=0))
        assert _colour_near(img, cx, cy, 1, tw._WALL), name
    # free space far from everything is background
    assert not _non_background(img, *tw.to_pixels(0.06, -0.045), 5)
    # device (filled disc), proxy (ring) and hand (ring and cross) at their positions
    dx, dy = tw.to_pixels(*st["x_device"])
    assert _colour_near(img, dx, dy, 2, tw._DEVICE)
    px, py = tw.to_pixels(*st["x_proxy"])
    ring = int(round(ts.PROXY_RADIUS * tw.SCALE))
    assert _colour_near(img, px + ring - 1, py, 2, tw._PROXY)
    hx, hy = tw.to_pixels(*st["x_hand"])
    assert _colour_near(img, hx + tw._HAND_PX + 3, hy, 1, tw._HAND)
    # the readout and the help line
    assert _non_background(img, 100, 12, 8) and _non_background(img, 100, tw.SIZE[1] - 12, 6)


def test_pushing_into_the_block_keeps_the_proxy_out(tmp_path):
    """The mouse pushes the hand into the block: the proxy stops on the face, the device goes a

    little past it.
    """
    face = ts.PUSH_FACE_X
    events = [(0, _motion(face - 0.02, 0.0)), (20, _motion(face + 0.001, 0.0))]
    shot = tmp_path / "push.png"
    out = tw.run_window(max_frames=90, events=events, screenshot=shot, realtime=False)
    st = out["state"]
    assert st["contact"]
    assert st["x_proxy"][0] == pytest.approx(face - ts.PROXY_RADIUS, abs=1e-6)
    assert st["x_device"][0] > st["x_proxy"][0]
    img = _load(shot)
    px, py = tw.to_pixels(*st["x_proxy"])
    assert _colour_near(img, px - int(round(ts.PROXY_RADIUS * tw.SCALE)) + 1, py, 2, tw._PROXY)


def test_keys_change_the_parameters():
    best = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    events = [(0, _key("K")), (1, _key("c")), (2, _key("g")), (3, _key("e"))]
    s = tw.run_window(max_frames=5, events=events, realtime=False)["scenario"]
    assert s.k_c == pytest.approx(1.25 * best.k_c_max) and s.b_c == pytest.approx(0.8 * best.b_c)
    assert s.grip == ts.GRIPS["stiff"]  # firm -> stiff
    assert s.environment == "penalty"
    # b: back to the bound's design; d: the admittance display with its own design (the pure damper
    # of (21))
    s = tw.run_window(
        max_frames=4, events=[(0, _key("K")), (1, _key("b")), (2, _key("d"))], realtime=False
    )["scenario"]
    # (not the bound's 3950 N s/m: 1.25 x the true loop's smallest b_c for every termination)
    assert s.display == "admittance" and math.isinf(s.m_c)
    assert s.b_c == pytest.approx(1.25 * tp.sampled.min_stable_b_c(0.1, 1.0, 1e-3, 20.0, 500.0).value)
    assert s.b_c < 0.05 * tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf).b_c_min
    s = tw.run_window(
        max_frames=4, events=[(0, _key("d")), (1, _key("m")), (2, _key("d"))], realtime=False
    )["scenario"]
    assert s.display == "impedance" and s.k_c == pytest.approx(best.k_c_max)


def test_unstable_setting_buzzes_bounded(tmp_path):
    """Four times the bound's spring, pushed into the block: the actuator saturates, nothing is NaN,

    the window runs.
    """
    best = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    s = ts.Scenario(
        k_c=4 * best.k_c_max,
        b_c=best.b_c,
        hand=((0.0, 0.0, 0.0),),
        duration=0.5,
        m_h=0.05,
        b_h=1.0,
        k_h=100.0,
    )
    out = tw.run_window(
        s, max_frames=120, events=[(0, _motion(ts.PUSH_FACE_X + 0.002, 0.0))], realtime=False
    )
    st = out["state"]
    assert all(
        math.isfinite(v) for v in st["x_device"] + st["x_proxy"] + st["F_device"] + (st["energy"],)
    )
    assert math.hypot(*st["F_device"]) <= s.F_max * (1 + 1e-12)


def test_escape_and_quit_end_the_loop():
    esc = pygame.event.Event(pygame.KEYDOWN, key=pygame.K_ESCAPE, unicode="\x1b", mod=0, scancode=0)
    out = tw.run_window(max_frames=50, events=[(3, esc)], realtime=False)
    assert out["frames"] == 4  # the frame that saw the key is still drawn
    out = tw.run_window(
        max_frames=50, events=[(2, pygame.event.Event(pygame.QUIT))], realtime=False
    )
    assert out["frames"] == 3


def test_validation():
    with pytest.raises(ValueError, match="scenario"):
        tw.run_window({"k_c": 1.0}, max_frames=1)
    with pytest.raises(ValueError, match="max_frames"):
        tw.run_window(max_frames=0)
    with pytest.raises(ValueError, match="fps"):
        tw.run_window(max_frames=1, fps=0)
    with pytest.raises(ValueError, match="events"):
        tw.run_window(max_frames=1, events=[1])


def test_python_m_twoport_toy_opens_the_window(tmp_path):
    shot = tmp_path / "cli.png"
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    r = subprocess.run(
        [sys.executable, "-m", "twoport.toy", "--frames", "5", "--screenshot", str(shot)],
        capture_output=True,
        text=True,
        env=env,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert "5 frames" in r.stdout and shot.exists()
