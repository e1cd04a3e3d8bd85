"""The notebook toy's Python side (twoport.toy.widget), without a browser.

Synthetic front-end messages drive :class:`twoport.toy.ToySession` and the
anywidget's own handler; what they send back is compared, float for float,
with an :class:`twoport.toy.Engine` driven independently along the same hand
path.  The front end's ES module is checked as a file (it exists, exports
``render``, fetches nothing); tests/test_browser_toy_widget.py runs it.
"""

import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest

pytest.importorskip("pymunk")

import twoport as tp  # noqa: E402
from twoport import toy  # noqa: E402
from twoport.toy import widget as W  # noqa: E402

T = 1e-3
SCALE = 2500.0  # px/m, the documented mapping: x = (px - 300)/2500, y = (200 - py)/2500


def _metres(px, py):
    return (px - 300) / SCALE, (200 - py) / SCALE


def _independent(session, pointers, dt):
    """A fresh Engine driven along the hand path the messages ask for (documented rule: the hand
    moves linearly from where it is to the pointer over the frame's ``dt/T`` periods)."""
    eng = toy.Engine(session.base)
    x, y = session.base.hand[0][1:]
    n = round(dt / T)
    f = np.linspace(0.0, 1.0, n + 1)
    for px, py in pointers:
        tx, ty = _metres(px, py)
        dx, dy = tx - x, ty - y
        assert math.hypot(dx, dy) <= 0.5 * n * T  # within the hand's speed: no clamp
        assert eng.advance((x + f * dx).tolist(), (y + f * dy).tolist()) == n
        x, y = x + dx, y + dy
    return eng


@pytest.fixture
def widget():
    """A notebook toy widget, closed after the test (ipywidgets keeps every open widget, and with
    it the session's pymunk space, until the interpreter ends)."""
    pytest.importorskip("anywidget")
    w = toy.notebook_toy()
    yield w
    w.close()


def _same_state(reply, eng):
    st = eng.state()
    for k in ("t", "x_device", "v_device", "x_proxy", "x_hand", "F_device", "energy", "contact"):
        want = list(st[k]) if isinstance(st[k], tuple) else st[k]
        assert reply[k] == want, k


# a push from (-0.02, 0) toward the block's face (x = 0.03), 4 px (1.6 mm) per 20 ms frame, to
# x = 0.028: the hand ends 2 mm past where the device's disc touches the face (x = 0.026)
PUSH = [(250 + 4 * k, 200) for k in range(1, 31)]


def test_synthetic_pointer_messages_move_the_hand_and_the_reply_is_the_engines_state():
    s = toy.ToySession()
    for p in PUSH:
        reply = s.handle({"type": "frame", "pointer": list(p), "dt": 0.02})
        assert reply["error"] is None
        assert reply["frame"]["periods"] == 20
    eng = _independent(s, PUSH, 0.02)
    _same_state(reply, eng)
    assert reply["t"] == pytest.approx(len(PUSH) * 0.02, abs=1e-12)
    # the push reached the block: the proxy stops at its face, the device is pressed in
    assert reply["contact"] and reply["x_proxy"][0] == pytest.approx(0.03 - 0.004, abs=1e-6)
    assert reply["penetration"] > 0 and reply["force"] > 0
    assert reply["x_hand"] == list(_metres(*PUSH[-1]))


def test_the_widget_handler_sends_what_it_returns_and_it_is_the_engines_state(widget, monkeypatch):
    w = widget
    sent = []
    monkeypatch.setattr(w, "send", lambda content, buffers=None: sent.append(content))
    for p in PUSH[:30]:
        reply = w._on_msg(w, {"type": "frame", "pointer": list(p), "dt": 0.02}, [])
        assert sent[-1] is reply
    assert len(sent) == 30
    _same_state(sent[-1], _independent(w.session, PUSH[:30], 0.02))
    # the reply is plain JSON (the comm takes no NaN or Infinity), and survives the trip
    assert json.loads(json.dumps(sent[-1], allow_nan=False)) == sent[-1]


def test_the_handler_is_registered_for_the_front_ends_messages(widget):
    w = widget
    sent = []
    w.send = lambda content, buffers=None: sent.append(content)
    # what ipywidgets calls for a custom message from the front end
    w._handle_custom_msg({"type": "frame", "pointer": [260, 200], "dt": 0.02}, [])
    assert len(sent) == 1 and sent[0]["t"] == pytest.approx(0.02, abs=1e-12)
    assert w.view["scene"] == [600, 400] and w.view["scale"] == SCALE


def test_a_frame_advances_dt_over_T_periods_carrying_the_fraction():
    s = toy.ToySession()
    periods = [
        s.handle({"type": "frame", "pointer": None, "dt": 1 / 60})["frame"]["periods"]
        for _ in range(60)
    ]
    assert set(periods) == {16, 17} and sum(periods) == 1000  # 1 s of frames: 1000 periods
    assert s.engine.k == 1000
    assert s.handle({"type": "frame", "dt": 0.0})["frame"] is None  # no time, no period
    assert s.engine.k == 1000
    assert s.handle({"type": "set", "name": "T", "value": 0.5e-3})["error"] is None
    assert s.handle({"type": "frame", "dt": 0.02})["frame"]["periods"] == 40


def test_a_tiny_period_slows_the_toy_instead_of_freezing_the_kernel():
    s = toy.ToySession()
    s.handle({"type": "set", "name": "T", "value": 1e-6})
    reply = s.handle({"type": "frame", "dt": 0.25})
    assert reply["frame"]["periods"] == W.MAX_FRAME_PERIODS
    assert s.carry == 0.0  # the rest is dropped, not carried into the next frame


def test_the_hand_follows_the_pointer_at_most_hand_speed():
    s = toy.ToySession(hand_speed=0.5)
    x0, y0 = s.hand
    reply = s.handle({"type": "frame", "pointer": [500, 80], "dt": 0.02})  # far away
    moved = math.hypot(reply["x_hand"][0] - x0, reply["x_hand"][1] - y0)
    assert moved == pytest.approx(0.5 * 0.02, rel=1e-12)
    assert reply["target"] == pytest.approx(list(_metres(500, 80)), abs=1e-15)
    # off the scene (the inset, the strip chart) or no pointer: the target stays
    for p in ([700, 100], [100, 500], None):
        assert s.handle({"type": "frame", "pointer": p, "dt": 0.0})["target"] == reply["target"]


def test_the_pointer_is_kept_inside_the_box():
    s = toy.ToySession()
    reply = s.handle({"type": "frame", "pointer": [0, 0], "dt": 0.0})  # the box's corner wall
    x0, x1, y0, y1 = toy.ROOM
    tx, ty = reply["target"]
    assert x0 + toy.PROXY_RADIUS < tx < 0 and 0 < ty < y1 - toy.PROXY_RADIUS


def test_controls_change_the_coupling_and_keep_the_motion():
    s = toy.ToySession()
    for p in PUSH:
        s.handle({"type": "frame", "pointer": list(p), "dt": 0.02})
    before = s.engine.state()
    reply = s.handle({"type": "set", "name": "k_c", "value": "5000"})  # as typed
    assert reply["error"] is None
    assert s.scenario.k_c == 5000.0 and s.engine.scenario.k_c == 5000.0
    assert reply["params"]["k_c"] == 5000.0
    assert s.engine.state() == before  # the device keeps its state
    s.handle({"type": "set", "name": "b_c", "value": 20})
    s.handle({"type": "set", "name": "F_max", "value": 20.0})
    s.handle({"type": "set", "name": "environment", "value": "penalty"})
    s.handle({"type": "set", "name": "k_w", "value": 5e4})
    s.handle({"type": "set", "name": "grip", "value": "light"})
    s.handle({"type": "set", "name": "T", "value": 2e-3})
    got = s.engine.scenario
    g = toy.GRIPS["light"]
    assert (got.b_c, got.F_max, got.environment, got.k_w, got.T) == (
        20.0,
        20.0,
        "penalty",
        5e4,
        2e-3,
    )
    assert (got.m_h, got.b_h, got.k_h) == (g.m_h, g.b_h, g.k_h)
    assert s.handle({"type": "hello"})["params"]["grip"] == "light"
    # the library's verdict follows the coupling: far outside the bound, neither holds
    s.handle({"type": "set", "name": "T", "value": 1e-3})
    best = tp.max_stiffness_coupling(s.scenario.m, s.scenario.b, 1e-3)
    reply = s.handle({"type": "set", "name": "k_c", "value": 4 * best.k_c_max})
    assert reply["library"]["bound"] is False and reply["library"]["exact"] is False
    reply = s.handle({"type": "coupling", "which": "bound"})
    assert (s.scenario.k_c, s.scenario.b_c) == (best.k_c_max, best.b_c)
    assert reply["library"]["bound"] is True


def test_switching_to_the_admittance_display_takes_the_windows_default_coupling():
    from twoport.toy.window import default_coupling

    s = toy.ToySession()
    reply = s.handle({"type": "set", "name": "display", "value": "admittance"})
    assert reply["error"] is None and s.scenario.display == "admittance"
    want = default_coupling(replace(s.scenario, b_c=1.0))
    assert s.scenario.b_c == want["b_c"] and reply["params"]["m_c"] == "inf"
    assert reply["library"]["exact"] is True  # a coupling the true loop holds (not the bound's)
    assert s.handle({"type": "set", "name": "m_c", "value": "0.5"})["params"]["m_c"] == 0.5
    s.handle({"type": "coupling", "which": "bound"})
    assert math.isinf(s.scenario.m_c) and s.scenario.b_c == pytest.approx(3950, rel=0.01)
    s.handle({"type": "set", "name": "display", "value": "impedance"})
    assert s.scenario.k_c == tp.max_stiffness_coupling(s.scenario.m, s.scenario.b, T).k_c_max


@pytest.mark.parametrize(
    "msg, error",
    [
        ({"type": "set", "name": "k_c", "value": "stiff"}, r"^k_c must be a number, got 'stiff'$"),
        ({"type": "set", "name": "k_c", "value": True}, r"^k_c must be a number, got True$"),
        ({"type": "set", "name": "k_c", "value": None}, r"^k_c must be a number, got None$"),
        ({"type": "set", "name": "k_c", "value": -1}, r"^refused: k_c must be in \[0, inf\)"),
        ({"type": "set", "name": "b_c", "value": 0}, r"^refused: b_c must be in "),
        ({"type": "set", "name": "T", "value": "nan"}, r"^refused: T must be in "),
        ({"type": "set", "name": "F_max", "value": "-inf"}, r"^refused: F_max must be in "),
        ({"type": "set", "name": "k_w", "value": 0}, r"^refused: k_w must be in "),
        ({"type": "set", "name": "m_c", "value": 1.0}, r"^m_c is the admittance display's"),
        ({"type": "set", "name": "grip", "value": "iron"}, r"^grip must be one of \('none', "),
        ({"type": "set", "name": "display", "value": "haptic"}, r"^display must be "),
        ({"type": "set", "name": "environment", "value": "soft"}, r"^environment must be "),
        ({"type": "set", "name": "mass", "value": 1}, r"^name must be one of \('k_c', "),
        ({"type": "coupling", "which": "best"}, r"^which must be 'bound' or 'default'"),
        ({"type": "frame", "pointer": [1, 2], "dt": -0.01}, r"^dt must be in \[0, 0.25\] s"),
        ({"type": "frame", "pointer": [1, 2], "dt": 1.0}, r"^dt must be in \[0, 0.25\] s"),
        ({"type": "frame", "pointer": "here", "dt": 0.01}, r"^pointer must be \[px, py\] or null"),
        ({"type": "frame", "pointer": [1, "nan"], "dt": 0.01}, r"^pointer must be finite pixels"),
        ({"type": "jump"}, r"^message type must be one of 'frame', "),
        (["frame"], r"^a message must be a JSON object, got list$"),
        # issue 25: numbers beyond a double, lists where a name belongs, strings where a number
        # belongs are named errors (they raised OverflowError and TypeError, or were accepted)
        ({"type": "frame", "pointer": [1, 2], "dt": 10**400}, r"^dt must be a number within a "),
        ({"type": "frame", "pointer": [10**400, 2], "dt": 0.01}, r"^pointer must be finite "),
        ({"type": "frame", "pointer": "12", "dt": 0.01}, r"^pointer must be \[px, py\] or null"),
        ({"type": "frame", "pointer": [1, 2, 3], "dt": 0.01}, r"^pointer must be \[px, py\] or "),
        ({"type": "set", "name": "k_c", "value": 10**400}, r"^k_c must be a number within a "),
        ({"type": "set", "name": "k_c", "value": "1_0"}, r"^k_c must be a number, got '1_0'$"),
        ({"type": "set", "name": "k_c", "value": "\u0661\u0660"}, r"^k_c must be a number, got "),
        ({"type": "set", "name": "k_c", "value": [1.0]}, r"^k_c must be a number, got \[1.0\]$"),
        ({"type": "set", "name": "grip", "value": ["firm"]}, r"^grip must be one of \('none', "),
        ({"type": "set", "name": "display", "value": ["x"]}, r"^display must be "),
        ({"type": "set", "name": "environment", "value": {}}, r"^environment must be "),
        ({"type": "set", "name": ["k_c"], "value": 1}, r"^name must be one of \('k_c', "),
        ({"type": "coupling", "which": ["bound"]}, r"^which must be 'bound' or 'default'"),
        ({"type": ["frame"]}, r"^message type must be one of 'frame', "),
    ],
)
def test_a_refused_message_names_the_parameter_and_changes_nothing(msg, error):
    s = toy.ToySession()
    s.handle({"type": "frame", "pointer": [260, 200], "dt": 0.02})
    scenario, state, target = s.scenario, s.engine.state(), s.target
    reply = s.handle(msg)  # no exception: the reply says it
    assert re.search(error, reply["error"]), reply["error"]
    assert "Traceback" not in reply["error"]
    assert s.scenario is scenario and s.engine.state() == state and s.target == target
    assert s.handle({"type": "hello"})["error"] is None  # the next reply is clean again


def test_changing_T_mid_run_keeps_the_elapsed_time():
    """Issue 25: 3 s into a run, T = 1 ms -> 1.2 ms: the elapsed time stays 3 s (it became 3.0 x
    1/1.2 = 2.5 s, or 0.833 s by another path) and then grows by the new periods."""
    s = toy.ToySession()
    for _ in range(12):
        s.handle({"type": "frame", "pointer": [260, 200], "dt": 0.25})
    assert s.engine.t == pytest.approx(3.0, abs=1e-9)
    reply = s.handle({"type": "set", "name": "T", "value": 1.2e-3})
    assert reply["error"] is None and s.scenario.T == 1.2e-3
    assert reply["t"] == pytest.approx(3.0, abs=1e-9)
    s.handle({"type": "frame", "pointer": [260, 200], "dt": 0.12})  # 100 periods of 1.2 ms
    assert s.engine.t == pytest.approx(3.12, abs=1e-9)
    assert s.scenario.duration == s.scenario.T  # the session's one rule for the run's length


def test_the_session_is_the_windows():
    """One interactive session: the notebook toy and the window are the same class underneath."""
    from twoport.toy.session import Session

    assert issubclass(toy.ToySession, Session)
    assert "frame" in vars(toy.ToySession) and "advance" not in vars(toy.ToySession)


def test_the_admittance_display_has_no_k_c_to_set():
    s = toy.ToySession(
        replace(toy.Scenario(hand=((0.0, -0.02, 0.0),)), display="admittance", b_c=100.0)
    )
    assert re.match(
        r"^k_c is the impedance display's",
        s.handle({"type": "set", "name": "k_c", "value": 1.0})["error"],
    )


def test_reset_starts_a_new_engine_at_the_hand():
    s = toy.ToySession()
    for p in PUSH[:10]:  # the hand in free space
        s.handle({"type": "frame", "pointer": list(p), "dt": 0.02})
    s.handle({"type": "set", "name": "k_c", "value": 3000})
    hand = s.hand
    reply = s.handle({"type": "reset"})
    fresh = toy.Engine(replace(s.scenario, hand=((0.0,) + tuple(hand),)))
    _same_state(reply, fresh)
    assert reply["t"] == 0.0 and reply["energy"] == 0.0 and reply["frame"] is None
    assert reply["params"]["k_c"] == 3000.0  # the parameters stay
    assert reply["verdict"] == "undetermined"


def test_reset_with_the_hand_inside_a_wall_starts_where_the_session_started():
    s = toy.ToySession()
    for p in PUSH:  # the hand ends 2 mm from the face: the device's disc cannot start there
        s.handle({"type": "frame", "pointer": list(p), "dt": 0.02})
    reply = s.handle({"type": "reset"})
    assert reply["x_device"] == [-0.02, 0.0] and reply["x_hand"] == [-0.02, 0.0]


def test_the_live_verdict_waits_for_the_hand_and_then_judges_the_last_second():
    s = toy.ToySession()
    for p in PUSH:  # into the block, then hold the pointer still
        reply = s.handle({"type": "frame", "pointer": list(p), "dt": 0.02})
    assert reply["verdict"] == "undetermined"  # the hand is moving
    for _ in range(20):
        reply = s.handle({"type": "frame", "pointer": None, "dt": 0.02})
    assert reply["verdict"] == "stable", reply["verdict_reason"]  # the bound's coupling rests
    assert reply["contact"] and reply["penetration"] > 0
    # the saturated limit cycle: 4 k_c,max with the light grip, pressed on the face
    s.handle({"type": "set", "name": "grip", "value": "light"})
    s.handle({"type": "set", "name": "k_c", "value": 4 * s.scenario.k_c})
    for _ in range(80):
        reply = s.handle({"type": "frame", "pointer": None, "dt": 0.02})
    assert reply["verdict"] == "saturated", reply["verdict_reason"]
    assert "limit cycle" in reply["verdict_reason"]
    assert s.engine.energy < 0  # the meter shows the energy the controller generates


def test_a_state_that_stops_being_finite_is_diverged_and_the_reply_stays_json():
    s = toy.ToySession()
    s.handle({"type": "frame", "pointer": [260, 200], "dt": 0.02})
    x, y = s.engine.state()["x_hand"]
    s.engine.advance([x, math.nan], [y, math.nan])  # a NaN hand: the engine stops
    assert s.engine.failed is not None
    reply = s.handle({"type": "frame", "pointer": [262, 200], "dt": 0.02})
    assert reply["verdict"] == "diverged" and reply["failed"] == s.engine.failed
    assert reply["frame"] is None  # the engine no longer moves
    json.dumps(reply, allow_nan=False)


def test_bad_arguments_are_refused_with_their_names():
    with pytest.raises(ValueError, match=r"^scenario must be a Scenario, got dict$"):
        toy.ToySession({"k_c": 1})
    for bad in (0, -1.0, math.inf, True, "fast"):
        with pytest.raises(ValueError, match=r"^hand_speed must be in \(0, inf\) m/s"):
            toy.ToySession(hand_speed=bad)


def test_the_front_end_is_an_es_module_with_render_that_fetches_nothing():
    src = W.esm_source()
    assert src.rstrip().endswith("export default { render };")
    assert re.search(r"^function render\(\{ model, el \}\)", src, re.MULTILINE)
    assert not re.search(r"^\s*import\b|\bimport\(|\bfetch\(|XMLHttpRequest", src, re.MULTILINE)
    assert not re.search(r"https?://", src)
    # every message type it sends is one the session answers
    sent = set(re.findall(r'type: "(\w+)"', src))
    assert sent == {"path", "resync", "set", "coupling", "reset", "hello"}
    for kind in sent:
        assert f"'{kind}'" in toy.ToySession().handle({"type": "?"})["error"]
    pytest.importorskip("anywidget")
    w = toy.notebook_toy()
    assert w._esm == src
    w.close()


# ------------------------------------------------------------------ real time: path messages
def _path_session():
    s = toy.ToySession()
    first = s.handle({"type": "path", "path": [], "until": 100.0})  # starts the count
    assert first["batch"] is None and first["t"] == 0.0 and first["reply_to"] == "path"
    return s


def test_path_messages_simulate_the_front_ends_clock_and_batch_every_period():
    """Issue 28: path messages every 20 ms of the front end's clock, each with one pointer sample
    at the span's start, equal (float for float, every period of the batch) an Engine driven
    independently along the documented hand path; the batches tile the clock (t0 + n T is the next
    t0) and N s of clock are N s simulated to one period."""
    s = _path_session()
    eng = toy.Engine(s.base)
    x, y = s.base.hand[0][1:]
    f = np.linspace(0.0, 1.0, 21)
    ends = []
    for k, (px, py) in enumerate(PUSH, start=1):
        t_prev, until = 100.0 + 0.02 * (k - 1), 100.0 + 0.02 * k
        reply = s.handle({"type": "path", "path": [[t_prev, px, py]], "until": until})
        json.dumps(reply, allow_nan=False)  # plain JSON
        tx, ty = _metres(px, py)
        rec = []
        assert eng.advance((x + f * (tx - x)).tolist(), (y + f * (ty - y)).tolist(), rec) == 20
        x, y = x + (tx - x), y + (ty - y)  # where the session's hand ends (to the last bit)
        a = toy.record_array(rec)
        b = reply["batch"]
        assert b["n"] == 20 and b["T"] == T and not reply["slowed"]
        for name in ("x_device", "x_proxy", "x_hand", "F_device"):
            assert b[name] == a[name].ravel().tolist(), name
        assert b["saturated"] == a["saturated"].astype(int).tolist()
        assert b["t0"] == pytest.approx(t_prev, abs=1e-9)
        ends.append((b["t0"], b["t0"] + b["n"] * b["T"]))
        _same_state(reply, eng)
    for (_, end), (start, _) in zip(ends, ends[1:]):
        assert start == pytest.approx(end, abs=1e-9)
    assert abs(s.engine.t - 0.02 * len(PUSH)) < T


def test_a_pointer_sample_moves_the_target_at_its_own_time():
    """The hand holds still until the sample's time (to one period) and then moves at most
    hand_speed: the pointer's time is kept inside a batch, not rounded to the message."""
    s = _path_session()
    start = s.hand
    reply = s.handle({"type": "path", "path": [[100.0123, 320, 200]], "until": 100.05})
    b = reply["batch"]
    hand = np.array(b["x_hand"]).reshape(-1, 2)
    t = b["t0"] + T * np.arange(b["n"])
    moved = np.flatnonzero(np.hypot(*(hand - start).T) > 1e-12)
    assert b["n"] == 50 and abs(t[moved[0]] - 100.0123) <= T + 1e-9
    assert np.all(np.hypot(*np.diff(hand, axis=0).T) <= 0.5 * T * (1 + 1e-9))


def test_a_path_span_beyond_the_cap_is_capped_and_marked_slowed_down():
    from twoport.toy.session import REALTIME_MAX_PERIODS

    s = _path_session()
    s.handle({"type": "path", "path": [], "until": 100.02})
    reply = s.handle({"type": "path", "path": [[100.5, 320, 200]], "until": 101.02})  # 1 s
    assert reply["batch"]["n"] == REALTIME_MAX_PERIODS and reply["slowed"]
    assert reply["dropped"] == pytest.approx(1.0 - REALTIME_MAX_PERIODS * T, abs=T)
    assert reply["batch"]["t0"] == pytest.approx(101.02 - REALTIME_MAX_PERIODS * T, abs=1e-9)
    assert s.target == pytest.approx(_metres(320, 200))  # the dropped time's sample still aims
    for k in range(1, 32):  # 1 s of regular messages: the mark goes
        reply = s.handle({"type": "path", "path": [], "until": 101.02 + k / 30})
    assert not reply["slowed"]
    # a resync (after a pause) starts the count again: 10 s later nothing is dropped
    assert s.handle({"type": "resync"})["error"] is None
    t = s.engine.t
    assert s.handle({"type": "path", "path": [], "until": 112.0})["batch"] is None
    assert s.engine.t == t
    reply = s.handle({"type": "path", "path": [], "until": 112.03})
    assert reply["batch"]["n"] == 30 and reply["dropped"] == 0.0 and not reply["slowed"]


@pytest.mark.parametrize(
    "msg, error",
    [
        ({"type": "path", "path": [], "until": "soon"}, r"^until must be a number, got 'soon'$"),
        ({"type": "path", "path": [], "until": "inf"}, r"^until must be a finite number"),
        ({"type": "path", "path": "here", "until": 100.1}, r"^path must be a list of at most"),
        ({"type": "path", "path": [[100.01, 1]], "until": 100.1}, r"^path must hold \[t, px, py\]"),
        ({"type": "path", "path": [[100.0, "nan", 1]], "until": 100.1}, r"^path must hold "),
        (
            {"type": "path", "path": [[100.05, 1, 1], [100.01, 1, 1]], "until": 100.1},
            r"^path's times must increase",
        ),
        ({"type": "path", "path": [[100.2, 1, 1]], "until": 100.1}, r"^path's times must be <= "),
        ({"type": "path", "path": [], "until": 99.0}, r"^until must not go back"),
        ({"type": "path", "path": [[100.01, 1, 1]] * 1001, "until": 100.1}, r"^path must be a "),
    ],
)
def test_a_refused_path_message_names_what_and_changes_nothing(msg, error):
    s = _path_session()
    s.handle({"type": "path", "path": [[100.0, 260, 200]], "until": 100.02})
    scenario, state, target, carry = s.scenario, s.engine.state(), s.target, s.carry
    reply = s.handle(msg)
    assert re.search(error, reply["error"]), reply["error"]
    assert s.scenario is scenario and s.engine.state() == state and s.target == target
    assert s.carry == carry and s._clock_last == 100.02
