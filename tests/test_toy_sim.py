"""Tests of the toy's engine and verdicts run headless (twoport.toy.run(scenario) -> Trace).

Oracles, independent of the toy's code: closed forms (exponential decay of a
released device, the zero of the library's Z_cI, static force balance, the
walls' geometry), the closed form of the bound (12) (erratum E9), and the exact
sampled-data analysis of twoport.sampled (closed-loop poles from the matrix
exponential), which the toy's scripted pushes are set beside in a pinned
verdict table.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

import twoport as tp
from twoport import sampled as sim
from twoport import toy as ts

M_, B_, T_ = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
KP, KI = tp.defaults.ADMITTANCE["K_p"], tp.defaults.ADMITTANCE["K_i"]
STIFF = tp.max_stiffness_coupling(M_, B_, T_)
K, BC = STIFF.k_c_max, STIFF.b_c
# : the worst termination of the family at the stiffest coupling (sampled.worst_termination): a
# stiff undamped
#: grip and a lossless trapezoidal wall of about the coupling's stiffness (b_w = k_w T/2 is B_e = 0)
KW_WORST = 8366.0


def _bound_12_closed_form(k_c, b_c):
    """E9: (12) <=> a^2 u(1-u) + K^2 u^3/(1+u) <= 2 b a on (0, 1), a = b_c - K, K = k_c T/2."""
    u = np.linspace(0, 1, 20001)[1:-1]
    Kh = k_c * T_ / 2
    a = b_c - Kh
    return bool(
        a > 0 and np.all(a * a * u * (1 - u) + Kh * Kh * u**3 / (1 + u) <= 2 * B_ * a * (1 + 1e-9))
    )


# ----------------------------------------------------------------------------- the verdict table
# (display, coupling, grip, environment, wall, bound (12)/(21), exact loop, toy).  The toy is stable
# exactly where the exact analysis is (the toy is that loop, plus the unilateral wall and the
# limiters); an unstable loop either grows with nothing to stop it ('diverged', E13's slow growth)
# or is held in a limit cycle by the force limit or the unilateral contact ('saturated').  Where the
# toy differs from the bound, the comment above the row says so.
AT_K = dict(k_c=1.0 * K, b_c=BC)  # the stiffest coupling of (12) (max_stiffness_coupling)
#: The lossless trapezoidal wall of the worst termination (b_w = k_w T/2 is B_e = 0).
LOSSLESS = dict(k_w=KW_WORST, b_w=KW_WORST * T_ / 2)
TABLE = [
    ("impedance", AT_K, "light", "rigid", {}, True, True, "stable"),
    ("impedance", AT_K, "firm", "rigid", {}, True, True, "stable"),
    # E13: inside the bound, unstable for a stiff undamped grip on a lossless wall
    ("impedance", AT_K, "stiff, undamped", "penalty", LOSSLESS, True, False, "diverged"),
    ("impedance", dict(k_c=1.5 * K, b_c=BC), "light", "rigid", {}, False, False, "saturated"),
    ("impedance", dict(k_c=1.5 * K, b_c=BC), "firm", "rigid", {}, False, True, "stable"),
    ("impedance", dict(k_c=2.0 * K, b_c=BC), "light", "rigid", {}, False, False, "saturated"),
    ("impedance", dict(k_c=2.0 * K, b_c=BC), "stiff", "rigid", {}, False, True, "stable"),
    # below k_c,min
    ("impedance", dict(k_c=0.5 * K, b_c=BC), "light", "rigid", {}, False, True, "stable"),
    # Re Z_cI < 0
    ("impedance", dict(k_c=4.0 * K, b_c=BC), "light", "rigid", {}, False, False, "saturated"),
    # the pure damper of (21), 3950 N s/m
    ("admittance", dict(), "stiff", "penalty", {}, True, True, "stable"),
    ("admittance", dict(), "stiff, undamped", "penalty", {}, True, True, "stable"),
    # (21) is pessimistic
    ("admittance", dict(b_c=80.0), "firm", "penalty", {}, False, True, "stable"),
    # unstable in free space only (the free loop's radius 1.029, contact 0.965): the push stays in
    # contact and rests (the pymunk-substepped grip of earlier versions fed it a limit cycle)
    ("admittance", dict(b_c=40.0), "stiff, undamped", "penalty", {}, False, False, "stable"),
    # E6: (21) infeasible
    ("admittance", dict(b_c=200.0, m_c=0.5), "firm", "penalty", {}, False, True, "stable"),
    ("admittance", dict(b_c=10.0), "firm", "rigid", {}, False, False, "saturated"),
]


def _row_id(row):
    d, c, g, e = row[:4]
    c = ", ".join(f"{k}={v:.4g}" for k, v in c.items()) or "design"
    return f"{d}-{c}-{g}-{e}"


@pytest.mark.parametrize("row", TABLE, ids=[_row_id(r) for r in TABLE])
def test_verdict_table(row):
    display, coupling, grip, environment, wall, bound, exact, toy_verdict = row
    s = ts.push_scenario(display, grip, environment, **coupling, **wall)
    lv = ts.library_verdict(s)
    # the bound's verdict, for the impedance display also from the closed form of (12)
    assert lv.bound is bound
    if display == "impedance":
        assert _bound_12_closed_form(s.k_c, s.b_c) is bound
    else:
        assert (
            tp.check_admittance(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c).unconditionally_stable
            is bound
        )
    # the exact analysis, restated here from twoport.sampled: contact with this wall, and free space
    iface = (
        sim.ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c)
        if display == "impedance"
        else sim.AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
    )
    env = (
        sim.Environment.rigid()
        if environment == "rigid"
        else sim.Environment.wall(s.k_w, s.b_w - s.k_w * s.T / 2)
    )
    human = ts.GRIPS[grip]
    radii = [
        sim.closed_loop_poles(iface, human, env).radius,
        sim.closed_loop_poles(iface, human, sim.Environment.free()).radius,
    ]
    if display == "impedance":
        radii.append(
            abs(1 - s.k_c * s.T / s.b_c)
        )  # the massless proxy's mode in free space: the zero of (8)
    assert (max(radii) < 1) is exact is lv.exact
    # the toy
    tr = ts.run(s)
    assert tr.verdict == toy_verdict, tr.reason
    if exact or toy_verdict != "stable":
        assert tr.stable is exact  # the toy agrees with the exact analysis
    else:  # unstable in free space only, and the run never leaves the wall
        assert lv.contact_radius < 1 < lv.free_radius
        assert np.all(tr.contact[tr.t > s.t_hold])
    assert np.all(np.isfinite(tr.x_device)) and np.all(np.isfinite(tr.energy))
    if toy_verdict != "stable":
        # after the hand has stopped the controller generates energy (the meter falls), or the
        # actuator buzzes
        # at its limit (the run-away of Re Z_cI < 0 is driven through the saturated actuator)
        assert tr.energy_generated() > 0 or np.any(tr.saturated[tr.t > s.t_hold])
    else:
        assert not np.any(tr.saturated[tr.t > s.t_hold])


def test_disagreements_with_the_bound_are_the_pinned_ones():
    """The rows where the toy and the bound disagree: one inside the bound that diverges (E13), six
    outside it that settle for their grip (the bound is a worst case over every passive grip and
    wall, (21) pessimistic; one of them unstable in free space only, where the push never goes)."""
    inside_unstable = [r for r in TABLE if r[5] and r[7] != "stable"]
    outside_stable = [r for r in TABLE if not r[5] and r[7] == "stable"]
    assert [(r[0], r[2]) for r in inside_unstable] == [("impedance", "stiff, undamped")]
    assert len(outside_stable) == 6


def test_inside_the_bound_but_unstable_grows_at_the_exact_rate():
    """E13 in the toy: the stiff undamped grip on a lossless wall at k_c,max; the toy's envelope
    grows at the rate of
    the exact poles (the engine against the closed-loop matrix), and the worst termination of
    the family is
    unstable too (so the bound (12) is not a guarantee for the true loop)."""
    s = ts.push_scenario(
        "impedance",
        "stiff, undamped",
        "penalty",
        k_c=K,
        b_c=BC,
        k_w=KW_WORST,
        b_w=KW_WORST * T_ / 2,
    )
    tr = ts.run(s)
    lv = ts.library_verdict(s, worst=True)
    assert lv.bound and not lv.exact and not lv.worst.stable
    assert lv.exact_rate > 0.3
    assert tr.growth == pytest.approx(lv.exact_rate, rel=0.1)


@pytest.mark.parametrize("grip", ["light", "firm"])
def test_settling_rate_matches_the_exact_poles(grip):
    """Inside the bound the scripted push rings down at the rate of the slowest exact pole (contact
    or free-space
    mode, whichever is slower in the run: for these grips the contact one)."""
    s = ts.push_scenario("impedance", grip, "rigid", k_c=K, b_c=BC, hold=0.8)
    tr = ts.run(s)
    iface = sim.ImpedanceInterface(M_, B_, T_, K, BC)
    r = sim.closed_loop_poles(iface, ts.GRIPS[grip], sim.Environment.rigid()).radius
    assert tr.growth == pytest.approx(math.log(r) / T_, rel=0.02)


# ---------------------------------------------------------------------------------------------
# physics


def _free_engine(**kw):
    s = ts.Scenario(hand=((0.0, -0.05, 0.0),), duration=0.5, **kw)
    return s, ts.Engine(s)


def test_released_device_decays_exponentially():
    """No grip, free space: v(t) = v0 exp(-b t/M), exactly (the engine's exact hold)."""
    s, eng = _free_engine(m_h=0.0, b_h=0.0, k_h=0.0)
    eng.vx, eng.vy = 0.2, 0.1
    rec = []
    n = 300
    eng.advance([-0.05] * (n + 1), [0.0] * (n + 1), rec)
    a = ts.record_array(rec)
    v = a["v_device"]
    t = np.arange(n) * T_
    np.testing.assert_allclose(v[:, 0], 0.2 * np.exp(-B_ * t / M_), rtol=1e-9)
    np.testing.assert_allclose(v[:, 1], 0.1 * np.exp(-B_ * t / M_), rtol=1e-9)
    assert np.all(a["F_device"] == pytest.approx(0.0, abs=1e-12))  # the proxy follows: no force


def test_free_proxy_follows_the_zero_of_Z_cI():
    """In free space the massless proxy makes the force vanish, so the stretch obeys Z_cI(z) s = 0:
    s[k] = s[0] z0^k with z0 = 1 - k_c T/b_c, the zero of (8) (checked on tp.Z_cI)."""
    k_c = 0.6 * K
    s, eng = _free_engine(k_c=k_c, b_c=BC, m_h=0.0, b_h=0.0, k_h=0.0)
    z0 = 1 - k_c * T_ / BC
    assert abs(tp.Z_cI(np.array([z0 + 0j]), k_c, BC, T_)[0]) < 1e-9 * BC
    eng.sx, eng.sy = 1e-3, -5e-4
    out = []
    for k in range(20):
        out.append((eng.sx, eng.sy))
        eng.advance([-0.05, -0.05], [0.0, 0.0])
    np.testing.assert_allclose(
        np.array(out), np.array([1e-3, -5e-4]) * z0 ** np.arange(20)[:, None], rtol=1e-9, atol=1e-18
    )


def test_grip_spring_oscillates_at_its_natural_frequency():
    """Device + undamped grip, no device damping, free space: x crosses the hand at 2 sqrt(k_h/M)/(2

    pi) per second.
    """
    s, eng = _free_engine(b=0.0, k_c=K, b_c=BC, m_h=0.0, b_h=0.0, k_h=300.0)
    eng.vx, eng.vy = 0.1, 0.0
    rec = []
    n = 2000
    eng.advance([-0.05] * (n + 1), [0.0] * (n + 1), rec)
    x = ts.record_array(rec)["x_device"][:, 0] + 0.05
    crossings = np.count_nonzero(np.diff(np.sign(x[1:])) != 0)
    assert abs(crossings - 2 * n * T_ * math.sqrt(300.0 / M_) / (2 * math.pi)) <= 2


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
def test_static_push_force_balance(environment):
    """At rest the actuator force balances the grip's push (to rounding: the device is integrated
    exactly), the proxy sits on
    (rigid) or F/k_w inside (penalty) the face, and the device is F/k_c beyond the proxy (to
    O(T^2))."""
    s = ts.push_scenario("impedance", "firm", environment, k_c=K, b_c=BC)
    tr = ts.run(s)
    F = tr.F_device[-1, 0]
    assert tr.stable
    assert F == pytest.approx(s.k_h * (tr.x_hand[-1, 0] - tr.x_device[-1, 0]), rel=1e-12)
    assert F == pytest.approx(2.0, rel=0.01)
    assert abs(tr.F_device[-1, 1]) < 1e-9
    x_touch = ts.PUSH_FACE_X - ts.PROXY_RADIUS
    q = tr.x_proxy[-1, 0] - x_touch
    if environment == "rigid":
        assert -2e-7 < q < 0  # stopped just in front of the face
    else:
        assert q == pytest.approx(F / s.k_w, rel=1e-6)
    assert tr.x_device[-1, 0] - tr.x_proxy[-1, 0] == pytest.approx(F / K, rel=0.01)


def test_admittance_static_push_renders_K_i():
    """Admittance display at rest against a rigid wall: the PI integrator holds the force, I =
    F/K_i, so the device
    sits F/K_i beyond the proxy; the actuator force equals the grip's push (to rounding)."""
    s = ts.push_scenario("admittance", "stiff", "rigid")
    tr = ts.run(s)
    F = tr.F_device[-1, 0]
    assert tr.stable
    assert F == pytest.approx(s.k_h * (tr.x_hand[-1, 0] - tr.x_device[-1, 0]), rel=1e-9)
    # I is the rectangular rule's sum of sampled velocities: it differs from the true displacement
    # by O(T^2 dF/M)
    assert tr.x_device[-1, 0] - tr.x_proxy[-1, 0] == pytest.approx(F / KI, rel=1e-4)


def _wall_normal_slant():
    """A point on the slanted wall's lower-right face and its outward unit normal, from the

    vertices.
    """
    (x0, y0), (x1, y1) = ts.WALLS["slant"][1], ts.WALLS["slant"][2]
    tx, ty = x1 - x0, y1 - y0
    return np.array([x0, y0]), np.array([ty, -tx]) / math.hypot(tx, ty)


def test_rigid_slanted_wall_frictionless_contact():
    """Pushing the hand obliquely into the slanted wall: the proxy never enters it, it slides along
    the face, and at
    rest the actuator force is along the wall's normal (frictionless); normal derived from the
    wall's vertices."""
    p0, n = _wall_normal_slant()
    tangent = np.array([-n[1], n[0]])
    start = np.array([-0.04, 0.0])
    gap = (start - p0) @ n - ts.PROXY_RADIUS
    assert gap > 0.01
    end = (
        start - (gap + 0.002) * n + 0.01 * tangent
    )  # 2 mm past the contact, and 1 cm along the face
    s = ts.Scenario(
        k_c=K,
        b_c=BC,
        m_h=0.3,
        b_h=10.0,
        k_h=2000.0,
        hand=((0.0, *start), (0.5, *end)),
        duration=1.5,
    )
    tr = ts.run(s)
    d = (tr.x_proxy - p0) @ n  # distance of the proxy's centre from the face's line
    assert np.all(d > ts.PROXY_RADIUS - 1e-9)
    assert d[-1] == pytest.approx(ts.PROXY_RADIUS, abs=1e-6)
    assert tr.stable and tr.contact[-1]
    F = tr.F_device[-1]
    assert np.linalg.norm(F) > 1.0
    # the proxy is pushed into the wall by +F_d, i.e. along -n, and nothing along the face
    assert F @ n / np.linalg.norm(F) == pytest.approx(-1.0, abs=1e-6)
    # it slid: the proxy ends 1 cm along the face from where it would have stopped pushing straight
    # in
    assert (tr.x_proxy[-1] - start) @ tangent == pytest.approx(0.01, abs=2e-4)


def test_box_corner_holds_the_proxy():
    """Pushed into the box's corner the rigid proxy stays inside both walls."""
    s = ts.Scenario(k_c=K, b_c=BC, hand=((0.0, 0.08, -0.04), (0.3, 0.105, -0.065)), duration=1.0)
    tr = ts.run(s)
    r = ts.PROXY_RADIUS
    assert np.all(tr.x_proxy[:, 0] <= 0.10 - r + 1e-12) and np.all(
        tr.x_proxy[:, 1] >= -0.06 + r - 1e-12
    )
    assert tr.x_proxy[-1, 0] == pytest.approx(0.10 - r, abs=1e-6)
    assert tr.x_proxy[-1, 1] == pytest.approx(-0.06 + r, abs=1e-6)


def test_rigid_wall_never_pulls():
    tr = ts.run(ts.push_scenario("impedance", "light", "rigid", k_c=2 * K, b_c=BC, hold=0.5))
    assert np.all(tr.F_device[:, 0] >= -1e-9)
    assert np.all(tr.x_proxy[:, 0] < ts.PUSH_FACE_X - ts.PROXY_RADIUS)


# ---------------------------------------------------------------------------------------------
# robustness


@pytest.mark.parametrize(
    "display, coupling, environment",
    [
        ("impedance", dict(k_c=6 * K, b_c=BC), "rigid"),
        ("impedance", dict(k_c=6 * K, b_c=BC), "penalty"),
        (
            "admittance",
            dict(b_c=100.0, m_c=0.02),
            "rigid",
        ),  # the coupling mass's pole 1 - b_c T/m_c = -4
    ],
)
def test_unstable_runs_are_bounded_and_finite(display, coupling, environment):
    """A run-away coupling (Re Z_cI < 0, or the mass-damper's own pole outside the unit circle)
    never raises and
    never produces NaN: the actuator saturates."""
    s = ts.push_scenario(display, "light", environment, hold=0.5, **coupling)
    if display == "admittance":
        assert abs(1 - s.b_c * s.T / s.m_c) > 1
    tr = ts.run(s)
    for name in ("x_device", "v_device", "x_proxy", "F_device", "F_hand", "energy"):
        assert np.all(np.isfinite(getattr(tr, name))), name
    assert np.all(np.hypot(tr.F_device[:, 0], tr.F_device[:, 1]) <= s.F_max * (1 + 1e-12))
    assert tr.verdict == "saturated" and np.any(tr.saturated)


def test_deterministic():
    s = ts.push_scenario("impedance", "light", "rigid", k_c=2 * K, b_c=BC, hold=0.5)
    a, b = ts.run(s), ts.run(s)
    for name in (
        "t",
        "x_device",
        "v_device",
        "x_proxy",
        "x_hand",
        "F_device",
        "F_hand",
        "energy",
        "contact",
        "saturated",
    ):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.verdict, a.growth) == (b.verdict, b.growth)


def test_grips_are_the_simulation_chapters_plus_a_stiff_undamped_one():
    assert list(ts.GRIPS) == ["none", "light", "firm", "stiff", "stiff, undamped"]
    for name, g in sim.GRIPS.items():
        assert ts.GRIPS[name] == g
    # the undamped one is the worst grip sampled.worst_termination finds at the stiffest coupling
    # (E13)
    w = sim.worst_termination(sim.ImpedanceInterface(M_, B_, T_, K, BC))
    g = ts.GRIPS["stiff, undamped"]
    assert (g.m_h, g.b_h, g.k_h) == pytest.approx((w.human.m_h, w.human.b_h, w.human.k_h), abs=1e-6)
    assert (
        w.env.kind == "wall" and w.env.K_e == pytest.approx(KW_WORST, rel=1e-3) and w.env.B_e < 1e-6
    )


def test_scenario_is_plain_data_and_defaults_come_from_the_library():
    """Issue 24: the constructor designs nothing (None stays None); the coupling that runs is the
    library's, filled in by designed() (which the engine, the runs and the verdicts call)."""
    s = ts.Scenario()
    assert (s.k_c, s.b_c) == (None, None) and not s.is_designed
    assert (s.designed().k_c, s.designed().b_c) == (STIFF.k_c_max, STIFF.b_c)
    assert ts.Engine(s).scenario == s.designed()
    assert ts.run(replace(s, duration=0.01)).scenario == replace(s, duration=0.01).designed()
    a = ts.Scenario(display="admittance")
    assert a.b_c is None
    assert a.designed().b_c == pytest.approx(
        tp.bound_21_nyquist_limit(M_, B_, T_, KP, KI), rel=1e-3
    )  # E7: 3950 N s/m
    for sc in (s, s.designed()):
        d = sc.to_dict()
        assert ts.Scenario(**d) == sc
        assert all(v is None or isinstance(v, (int, float, str, tuple)) for v in d.values())
    with pytest.raises(ValueError, match="k_c and b_c must be given together"):
        ts.Scenario(k_c=1000.0)


def test_engine_configure_keeps_the_motion():
    s, eng = _free_engine(m_h=0.0, b_h=0.0, k_h=0.0)
    eng.vx, eng.vy = 0.1, 0.0
    eng.advance([-0.05] * 11, [0.0] * 11)
    v = eng.vx
    eng.configure(replace(s.designed(), k_c=2 * K))
    assert eng.vx == v and eng.scenario.k_c == 2 * K
    eng.sx = 1e-3
    eng.configure(replace(s, display="admittance", b_c=100.0))
    assert eng.sx == 0.0  # the display changed: the controller starts afresh


@pytest.mark.parametrize(
    "kw, name",
    [
        ({"display": "hybrid"}, "display"),
        ({"m": 0.0}, "m"),
        ({"b": -1.0}, "b"),
        ({"T": 0.0}, "T"),
        ({"k_c": -1.0, "b_c": 10.0}, "k_c"),
        ({"k_c": 1000.0, "b_c": 0.0}, "b_c"),
        ({"k_c": 1000.0}, "k_c and b_c"),
        ({"display": "admittance", "b_c": -3.0}, "b_c"),
        ({"m_c": 0.0}, "m_c"),
        ({"K_p": -1.0}, "K_p"),
        ({"K_i": float("nan")}, "K_i"),
        ({"m_h": -0.1}, "m_h"),
        ({"b_h": float("inf")}, "b_h"),
        ({"k_h": -5.0}, "k_h"),
        ({"environment": "sticky"}, "environment"),
        ({"k_w": 0.0}, "k_w"),
        ({"b_w": -1.0}, "b_w"),
        ({"substeps": 0}, "substeps"),
        ({"substeps": 2.5}, "substeps"),
        ({"F_max": 0.0}, "F_max"),
        ({"duration": 0.0}, "duration"),
        ({"duration": 0.5005}, "duration"),
        ({"hand": ()}, "hand"),
        ({"hand": ((0.0, 0.0),)}, "hand"),
        ({"hand": ((0.1, 0.0, 0.0),)}, "hand"),
        ({"hand": ((0.0, 0.0, 0.0), (0.0, 0.01, 0.0))}, "hand"),
        ({"hand": ((0.0, 0.05, 0.0),)}, "hand"),  # inside the block
        ({"hand": ((0.0, 0.5, 0.0),)}, "hand"),  # outside the box
        ({"hand": ((0.0, 0.0, 0.0), (1.5, 0.01, 0.0))}, "duration"),  # not before the last waypoint
        ({"duration": 1e308}, "duration"),
        ({"b": 1e308}, "b must"),
        ({"substeps": 10**6}, "substeps"),
        ({"k_h": 1e9}, "k_h"),
    ],
)
def test_scenario_validation(kw, name):
    with pytest.raises(ValueError, match=name):
        ts.Scenario(**kw)


def test_function_validation():
    with pytest.raises(ValueError, match="scenario"):
        ts.run({"k_c": 1.0})
    with pytest.raises(ValueError, match="grip"):
        ts.push_scenario(grip="none")
    with pytest.raises(ValueError, match="push_force"):
        ts.push_scenario(push_force=-1.0)
    with pytest.raises(ValueError, match="hold"):
        ts.push_scenario(hold=-0.1)
    with pytest.raises(ValueError, match="gap"):
        ts.push_scenario(gap=0.2)
    with pytest.raises(ValueError, match="k_h"):
        ts.contact_stiffness(ts.Scenario(k_h=0.0))
    tr = ts.run(ts.push_scenario(hold=0.5))
    with pytest.raises(ValueError, match="t0"):
        tr.energy_generated(10.0)


def test_the_scenarios_wall_check_is_pymunks_query_in_plain_geometry():
    """Issue 24: a Scenario is plain data, built without pymunk; its check that the hand starts
    clear of the walls (plain geometry) equals pymunk's own nearest-point query (the oracle) on
    20,000 seeded random points: overlap with the proxy's disc, and the signed distance."""
    import pymunk

    from twoport.toy import scene

    space, flt = scene._walls_space(), pymunk.ShapeFilter()
    rng = np.random.default_rng(24)
    for x, y in rng.uniform([-0.13, -0.09], [0.13, 0.09], (20000, 2)):
        hit = space.point_query_nearest((x, y), ts.PROXY_RADIUS, flt) is not None
        assert scene._overlaps_wall(x, y, ts.PROXY_RADIUS) is hit
        d = space.point_query_nearest((x, y), 1.0, flt).distance
        assert min(scene._wall_distance(x, y, w) for w in ts.WALLS.values()) == pytest.approx(
            d, abs=1e-12
        )


def test_a_scenario_is_built_without_pymunk():
    import subprocess
    import sys

    code = (
        "import sys, twoport.toy as t; t.Scenario(); t.push_scenario('impedance', 'firm'); "
        "print('pymunk' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
