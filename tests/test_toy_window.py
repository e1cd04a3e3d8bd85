"""Tests of twoport.toy.window, the pygame window, run headless (SDL_VIDEODRIVER=dummy).

The window is driven for a number of frames with posted mouse and key
events; the screenshot must show the walls, the device, the proxy and the
hand where the geometry (twoport.toy.WALLS, to_pixels) puts them.
"""

import dataclasses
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
from twoport.toy import panels as tpn  # noqa: E402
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
        assert _colour_near(img, cx, cy, 1, tpn.COLOURS["wall"]), name
    # free space far from everything is background
    assert not _non_background(img, *tw.to_pixels(0.06, -0.045), 5)
    # device (filled disc), proxy (ring) and hand (ring and cross) at their positions
    dx, dy = tw.to_pixels(*st["x_device"])
    assert _colour_near(img, dx, dy, 2, tpn.COLOURS["device"])
    px, py = tw.to_pixels(*st["x_proxy"])
    ring = int(round(ts.PROXY_RADIUS * tw.SCALE))
    assert _colour_near(img, px + ring - 1, py, 2, tpn.COLOURS["proxy"])
    hx, hy = tw.to_pixels(*st["x_hand"])
    assert _colour_near(img, hx + tw._HAND_PX + 3, hy, 1, tpn.COLOURS["hand"])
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
    assert _colour_near(
        img, px - int(round(ts.PROXY_RADIUS * tw.SCALE)) + 1, py, 2, tpn.COLOURS["proxy"]
    )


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
    assert s.b_c == pytest.approx(
        1.25 * tp.sampled.min_stable_b_c(0.1, 1.0, 1e-3, 20.0, 500.0).value
    )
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
    # issue 12: the paths are checked before any frame runs (10**6 frames would take hours)
    for name in ("screenshot", "record"):
        with pytest.raises(ValueError, match=name):
            tw.run_window(max_frames=10**6, realtime=False, **{name: "/no/such/folder/x"})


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


# ------------------------------------------------------------------ panels, controls, replay
from twoport.toy.coupling_map import coupling_map  # noqa: E402
from twoport.toy.figure_files import TOUR  # noqa: E402
from twoport.toy.recording import load_recording  # noqa: E402
from twoport.toy.replay import replay  # noqa: E402


def _region(img, name):
    x, y, w, h = tpn.LAYOUT[name]
    return img[y + 1 : y + h - 1, x + 1 : x + w - 1].astype(int)


def _shot(tmp_path, name, **kw):
    path = tmp_path / f"{name}.png"
    out = tw.run_window(realtime=False, screenshot=path, **kw)
    return out, _load(path)


PUSH = [(0, _motion(ts.PUSH_FACE_X - 0.01, 0.0)), (25, _motion(ts.PUSH_FACE_X + 0.0003, 0.0))]


def test_every_panel_is_drawn_and_a_key_hides_it(tmp_path):
    out, on = _shot(tmp_path, "on", max_frames=70, events=PUSH)
    assert all(out["panels"].values())
    keys = [(0, _key(c)) for c in "1234"]
    out, off = _shot(tmp_path, "off", max_frames=70, events=PUSH + keys)
    assert not any(out["panels"][p] for p in ("strip", "fx", "inset", "map"))
    for name in ("strip", "fx", "inset", "map"):
        shown, hidden = _region(on, name), _region(off, name)
        # drawn: more than a few hundred pixels of ink; hidden: background only
        ink = np.abs(shown - np.array(tw.BACKGROUND)).sum(axis=-1) > 60
        assert np.count_nonzero(ink) > 300, name
        assert np.all(np.abs(hidden - np.array(tw.BACKGROUND)).sum(axis=-1) == 0), name


def test_panels_change_with_the_state(tmp_path):
    """Free space against a push into the block: the strip chart, the force-penetration plot and
    the inset differ; raising k_c moves the operating point on the map."""
    _, free = _shot(tmp_path, "free", max_frames=70, events=[(0, _motion(-0.01, 0.02))])
    _, push = _shot(tmp_path, "push", max_frames=70, events=PUSH)
    for name in ("strip", "fx", "inset"):
        assert np.count_nonzero(np.any(_region(free, name) != _region(push, name), axis=-1)) > 200
    # the force-penetration trace (red) exists only with contact
    red = np.array(tpn.COLOURS["force"])
    assert not np.any(np.abs(_region(free, "fx") - red).sum(axis=-1) < 30)
    assert np.count_nonzero(np.abs(_region(push, "fx") - red).sum(axis=-1) < 30) > 20
    # the inset: the device's rim (blue) is drawn inside the wall's grey when pressed
    _, stiffer = _shot(tmp_path, "K", max_frames=70, events=PUSH + [(60, _key("K"))] * 4)
    diff = np.any(_region(push, "map") != _region(stiffer, "map"), axis=-1)
    assert 50 < np.count_nonzero(diff) < 5000  # the operating point moved, the map stayed


def test_map_agrees_with_the_library_verdict():
    """The map's stable cells are where twoport.toy.library_verdict finds the exact loop stable."""
    for s in (
        ts.Scenario(m_h=0.05, b_h=1.0, k_h=100.0),
        ts.Scenario(environment="penalty", k_w=8366.0, b_w=8366.0e-3 / 2, m_h=0, b_h=0, k_h=1e5),
    ):
        cmap = coupling_map(s)
        rng = np.random.default_rng(3)
        for i, j in zip(rng.integers(0, len(cmap.b_c), 12), rng.integers(0, len(cmap.x), 12)):
            lv = ts.library_verdict(
                dataclasses.replace(s, k_c=float(cmap.x[j]), b_c=float(cmap.b_c[i]))
            )
            assert (cmap.rate[i, j] < 0) == lv.exact, (cmap.x[j], cmap.b_c[i])
        # the bound's design point lies on the bound's region's edge, and (12) holds inside it
        k, b = cmap.bound_point
        assert tp.check_impedance(s.m, s.b, s.T, 0.99 * k, b).unconditionally_stable
    s = ts.Scenario(display="admittance", b_c=80.0, m_h=0.3, b_h=10.0, k_h=2000.0)
    cmap = coupling_map(s, 8, 8)
    for i, j in [(0, 7), (4, 7), (7, 7), (5, 2), (2, 5)]:
        lv = ts.library_verdict(
            dataclasses.replace(s, m_c=float(cmap.x[j]), b_c=float(cmap.b_c[i]))
        )
        assert (cmap.rate[i, j] < 0) == lv.exact
    assert cmap.bound_point == (math.inf, pytest.approx(3950.0, rel=1e-6))


def test_a_click_on_the_map_sets_the_coupling():
    s = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    cmap = coupling_map(s)
    ax, ay, aw, ah = tpn._map_axes()
    pos = (ax + aw // 3, ay + ah // 2)
    want = tpn.map_coupling_at(cmap, pos)
    click = pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pos, button=1)
    got = tw.run_window(s, max_frames=3, events=[(1, click)], realtime=False)["scenario"]
    assert (got.k_c, got.b_c) == pytest.approx(want)
    # the click's coupling is drawn where it was clicked (to a pixel)
    assert float(tpn._frac(cmap.x, got.k_c)) * aw + ax == pytest.approx(pos[0], abs=1.0)
    assert ay + ah - float(tpn._frac(cmap.b_c, got.b_c)) * ah == pytest.approx(pos[1], abs=1.0)
    # the admittance map's last column is the pure damper
    sa = ts.Scenario(display="admittance", b_c=80.0)
    ca = coupling_map(sa, 20, 20)
    assert tpn.map_coupling_at(ca, (ax + aw - 2, ay + ah // 2))[0] == math.inf
    assert tpn.map_coupling_at(ca, (ax - 5, ay)) is None


@pytest.mark.parametrize(
    "ch, name", [("p", "K_p"), ("i", "K_i"), ("w", "k_w"), ("q", "b_w"), ("t", "T"), ("f", "F_max")]
)
def test_every_parameter_has_a_key(ch, name):
    s0 = ts.Scenario(display="admittance", b_c=80.0, hand=((0.0, -0.02, 0.0),), duration=0.5)
    up = tw.run_window(s0, max_frames=2, events=[(0, _key(ch.upper()))], realtime=False)
    down = tw.run_window(s0, max_frames=2, events=[(0, _key(ch))], realtime=False)
    assert getattr(up["scenario"], name) == pytest.approx(1.25 * getattr(s0, name))
    assert getattr(down["scenario"], name) == pytest.approx(getattr(s0, name) / 1.25)


def test_the_issues_active_wall_reads_active_with_the_simulated_walls_verdict():
    """Issue 24: 'e', then 'W' six times (k_w = 76.3 kN/m, b_w = 20 N s/m, firm grip): the readout
    says active wall and gives the exact verdict of that wall (it said 'stable (|z| = 0.98634)', the
    verdict of a passive wall put in its place, while the actuator banged between 0 and 10 N)."""
    s0 = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    events = [(0, _key("e"))] + [(0, _key("W"))] * 6
    out = tw.run_window(s0, max_frames=2, events=events, realtime=False)
    s = out["scenario"]
    assert s.environment == "penalty" and s.k_w == pytest.approx(76.29e3, rel=1e-3)
    assert s.b_w == 20.0 and s.b_w < s.k_w * s.T / 2
    walls, _, lib = out["readout"][:3]
    assert "active wall" in walls and "active wall" in lib
    lv = ts.library_verdict(s)
    r = max(lv.contact_radius, lv.free_radius)
    assert r > 1 and "UNSTABLE" in lib and f"|z| = {r:.5f}" in lib


def test_the_window_and_the_notebook_toy_run_one_session():
    """Issue 24: one interactive session behind both front ends.  The same input (a target, the
    same frames of 1/60 s, a change of k_c, T and the grip, a reset) gives the same engine state,
    verdict and run length in the window's state and in the notebook toy's session."""
    from twoport.toy.session import Session

    assert issubclass(tw._Toy, Session)
    s0 = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    win = tw._Toy(s0, pygame, map_wait=True)
    nb = ts.ToySession(s0)
    target = (0.03, 0.0)
    win.target = nb.target = target
    for step in range(90):
        win.frame(60)
        nb.frame(None, 1 / 60)
        if step == 30:
            assert win.set(k_c=1.3 * win.scenario.k_c)
            nb.set_control("k_c", 1.3 * nb.scenario.k_c)
        if step == 50:
            assert win.set(T=1.25e-3)
            nb.set_control("T", 1.25e-3)
        if step == 60:
            win.key("g")
            nb.set_control("grip", "stiff")
    assert win.scenario == nb.scenario and win.grip == nb.grip == "stiff"
    assert win.engine.state() == nb.engine.state()
    assert win.verdict == nb.verdict and win.run_verdict() == nb.run_verdict()
    win.reset()
    nb.reset()
    assert win.engine.state() == nb.engine.state()


def test_a_refused_parameter_keeps_the_scenario():
    """T up with the stiff grip: the substep no longer resolves the grip; the window says so."""
    g = ts.GRIPS["stiff"]
    s0 = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5, m_h=g.m_h, b_h=g.b_h, k_h=g.k_h)
    out = tw.run_window(s0, max_frames=2, events=[(0, _key("T"))] * 20, realtime=False)
    T_max = 8 * math.sqrt(s0.mass / s0.k_h)  # substeps * h with omega_h h = 1
    assert T_max / 1.25 < out["scenario"].T <= T_max  # the steps beyond were refused
    assert out["status"].startswith("refused: k_h must be <=")


def test_replay_is_identical_to_its_recording(tmp_path):
    rec, csv1, png1 = tmp_path / "s.json", tmp_path / "a.csv", tmp_path / "a.png"
    events = PUSH + [(40, _key("K")), (41, _key("g")), (45, _key("e")), (50, _key("5"))]
    tw.run_window(
        max_frames=80, events=events, realtime=False, record=rec, trace=csv1, screenshot=png1
    )
    data = load_recording(rec)
    assert [a[1] for a in data["actions"]] == ["motion", "motion", "key", "key", "key", "key"]
    out = replay(rec, trace=tmp_path / "b.csv", screenshot=tmp_path / "b.png")
    assert out["identical"] and out["frames"] == 80
    assert (tmp_path / "b.csv").read_bytes() == csv1.read_bytes()
    assert (tmp_path / "b.png").read_bytes() == png1.read_bytes()
    rows = csv1.read_text().splitlines()
    assert rows[0].startswith("t,x_d") and len(rows) == 1 + round(80 / 60 / 1e-3)
    # a changed recording is caught
    bad = rec.read_text().replace('"K"', '"k"')
    (tmp_path / "bad.json").write_text(bad)
    assert not replay(tmp_path / "bad.json")["identical"]


def test_the_committed_tour_replays_and_the_cli_writes_csv_and_png(tmp_path):
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    r = subprocess.run(
        [sys.executable, "-m", "twoport.toy", "--replay", str(TOUR), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert "identical to the recording" in r.stdout
    assert (tmp_path / "window_tour.csv").stat().st_size > 10_000
    assert _load(tmp_path / "window_tour.png").shape[:2] == (tw.SIZE[1], tw.SIZE[0])


def test_sound_toggles_under_the_dummy_driver_and_without_a_mixer(monkeypatch):
    out = tw.run_window(max_frames=30, events=PUSH[:1] + [(1, _key("s"))], realtime=False)
    assert out["frames"] == 30

    def broken(*a, **k):
        raise pygame.error("no audio device")

    monkeypatch.setattr(pygame.mixer, "init", broken)
    from twoport.toy.sound import Sound

    snd = Sound(pygame)
    assert snd.toggle() == "no sound: no mixer here" and not snd.on
    snd.feed([1.0, -1.0], 1e-3)  # a no-op, not an error


class _FakeClock:
    """A wall clock the test moves: ``now`` seconds, advanced by ``step`` at every reading."""

    def __init__(self, step=0.0):
        self.now, self.step, self.readings = 100.0, step, []

    def __call__(self):
        self.now += self.step
        self.readings.append(self.now)
        return self.now


def test_simulated_time_follows_the_clock_at_any_frame_rate():
    """Issue 28: N seconds of clock give N seconds of simulated time (to one period), whatever the
    frames' lengths (irregular, between 5 and 100 ms: 10-200 fps), in the one session rule."""
    from twoport.toy.session import Session

    clock = _FakeClock()
    s = Session(ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5), clock=clock)
    s.target = (0.03, 0.0)
    rng = np.random.default_rng(28)
    start = clock()
    assert s.due(start) == 0.0  # the first reading starts the count
    for dt in rng.uniform(0.005, 0.1, 120):
        clock.now += dt
        s.realtime_frame()
        assert not s.slowed
    elapsed = clock.now - start
    assert elapsed > 5.0
    T = s.scenario.T
    assert abs(s.engine.t - elapsed) < T and s.dropped == 0.0


def test_a_frame_longer_than_the_cap_is_capped_and_marked_slowed_down():
    from twoport.toy.session import REALTIME_MAX_PERIODS, SLOWED_SPAN, Session

    clock = _FakeClock()
    s = Session(ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5), clock=clock)
    T = s.scenario.T
    s.due()
    clock.now += 1 / 60
    s.realtime_frame()
    t1 = s.engine.t
    clock.now += 1.0  # a frame of 1 s: more than the cap (250 periods = 0.25 s)
    s.realtime_frame()
    assert round((s.engine.t - t1) / T) == REALTIME_MAX_PERIODS
    assert s.slowed and math.isclose(s.dropped, 1.0 - (s.engine.t - t1), abs_tol=T)
    lines = tw.readout_lines(s_as_toy(s), s.engine.state())
    assert "SLOWED DOWN" in lines[3]
    for _ in range(round(SLOWED_SPAN * 60) + 1):  # regular frames again: the mark goes
        clock.now += 1 / 60
        s.realtime_frame()
    assert not s.slowed and "SLOWED DOWN" not in tw.readout_lines(s_as_toy(s), s.engine.state())[3]
    clock.now -= 5.0  # a clock that goes back simulates nothing
    t2 = s.engine.t
    assert s.due() == 0.0 and s.engine.t == t2


def s_as_toy(s):
    """A Session with the window's status line (all readout_lines reads besides the session)."""
    s.status = ""
    return s


def test_the_window_in_real_time_simulates_the_clock_and_replays_identically(tmp_path):
    """run_window(realtime=True) with a fake clock (60 ms between readings: frames far slower than
    60 fps): the simulated time is the clock's time between the first and the last frame's readings
    (to one period), not frames/fps; the recording logs each frame's time and replays exactly."""
    clock = _FakeClock(step=0.02)
    rec = tmp_path / "rt.json"
    out = tw.run_window(max_frames=40, events=PUSH[:1], clock=clock, record=rec)
    assert out["frames"] == 40 and out["dropped"] == 0.0 and not out["slowed"]
    # the clock is read 3 times a frame (the session's due, the pacing, the fps stamp): 60 ms a
    # frame; the simulated time is the clock's from the start to the last frame's due, to one
    # period, i.e. within one frame (60 ms) of the run's clock seconds, and 3.6x frames / fps
    T = out["scenario"].T
    assert out["seconds"] - 0.06 - T <= out["sim_time"] <= out["seconds"]
    assert out["sim_time"] > 3 * 40 / 60
    back = replay(rec)
    assert back["identical"] and back["sim_time"] == out["sim_time"]


def test_a_clock_that_is_not_callable_is_named():
    from twoport.toy.session import Session

    s0 = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    with pytest.raises(ValueError, match=r"^clock must be a callable returning seconds, got 3$"):
        Session(s0, clock=3)
    with pytest.raises(ValueError, match=r"^clock must be a callable returning seconds"):
        tw.run_window(s0, max_frames=1, clock="now")
