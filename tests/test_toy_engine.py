"""The toy's engine held to account: the exact energy meter, the four verdicts, the dynamics against
the exact loop.

Oracles independent of the engine's code: a numpy replica of pymunk's
semi-implicit substep for a free device (positions with the old velocity,
then the per-substep damping factor exp(-b h/M), then the force's kick a h),
a brute-force meter from pymunk's own reported grip impulse, and the exact
sampled-data poles of twoport.sampled.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

import twoport as tp
from twoport import sampled as sim
from twoport import toy

M_, B_, T_ = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
STIFF = tp.max_stiffness_coupling(M_, B_, T_)
K, BC = STIFF.k_c_max, STIFF.b_c
PRESSING = ["light", "firm", "stiff", "stiff, undamped"]  # 'none' cannot press


# --------------------------------------------------------------------------------------------- the
# meter


def test_meter_free_device_bang_bang_at_nyquist():
    """A free device driven at +-F_max, switching every period (the Nyquist rate): the energy the
    meter says the
    actuator supplied equals the damping losses plus the kinetic energy gained, to 1e-6 J (here to
    rounding).
    The losses and the velocities come from a numpy replica of pymunk's substep; F dx (the old
    meter) is off by
    F^2 T^2/(2 M N) per period."""
    s = toy.Scenario(m_h=0.0, b_h=0.0, k_h=0.0, hand=((0.0, -0.05, 0.0),), duration=0.5)
    eng = toy.Engine(s)
    n = 400
    F = [(s.F_max * (-1) ** k, 0.5 * s.F_max * (-1) ** (k // 3)) for k in range(n)]
    rec = []
    eng.advance([-0.05] * (n + 1), [0.0] * (n + 1), rec, forces=F)
    M, N = s.mass, s.substeps
    h = s.T / N
    d = math.exp(-s.b * h / M)
    v = np.zeros(2)
    loss = 0.0
    for k in range(n):
        np.testing.assert_allclose(rec[k][2:4], v, rtol=1e-9, atol=1e-15)
        a = -np.array(F[k]) / M
        for _ in range(N):
            loss += 0.5 * M * (v @ v) * (1 - d * d)
            v = d * v + a * h
    np.testing.assert_allclose(tuple(eng.device.velocity), v, rtol=1e-9)
    supplied = -eng.energy
    assert supplied == pytest.approx(loss + 0.5 * M * (v @ v), abs=1e-6)
    assert abs(supplied - loss - 0.5 * M * (v @ v)) < 1e-12
    x = np.array([r[0:2] for r in rec] + [tuple(eng.device.position)])
    old = sum(np.dot(F[k], x[k + 1] - x[k]) for k in range(n))
    bias = n * sum(f * f for f in F[0]) * s.T**2 / (2 * M * N)
    assert old - eng.energy == pytest.approx(
        bias, rel=0.01
    )  # what F dx missed (to the damping's O(b h/M) share)
    assert bias > 1e-3


def test_meter_with_a_damped_grip_matches_pymunks_own_impulses():
    """With a grip, the meter's closed form (the grip damper's impulses undone along the hand-device
    line) equals
    the actuator's work computed substep by substep from the velocity pymunk reports and the grip
    impulse it
    reports (DampedSpring.impulse = spring + damper impulse), in a saturated limit cycle."""
    s = toy.push_scenario("impedance", "light", "rigid", k_c=4 * K, b_c=BC, hold=1.0)
    eng = toy.Engine(s)
    hand = s.hand_at(np.arange(s.n_periods + 1) * s.T)
    k0 = int(round(1.0 / s.T))
    eng.advance(hand[: k0 + 1, 0].tolist(), hand[: k0 + 1, 1].tolist())
    M, h = s.mass, s.T / s.substeps
    work = [0.0]
    cstep = eng._cstep

    def step(space, dt):
        cstep(space, dt)
        v1, p, q, g = eng.device.velocity, eng.device.position, eng.hand.position, eng.space.gravity
        dx, dy = p.x - q.x, p.y - q.y
        L = math.hypot(dx, dy)
        j_damp = eng.grip.impulse + s.k_h * L * dt  # reported impulse minus the spring's -k_h L dt
        u = (v1.x - g.x * dt - dx / L * j_damp / M, v1.y - g.y * dt - dy / L * j_damp / M)
        f = (g.x * M, g.y * M)  # the held force on the device
        work[0] += f[0] * dt * (u[0] + g.x * dt / 2) + f[1] * dt * (u[1] + g.y * dt / 2)

    E0 = eng.energy
    eng._cstep = step
    for k in range(k0, k0 + 300):
        eng.advance([hand[k, 0], hand[k + 1, 0]], [hand[k, 1], hand[k + 1, 1]])
    eng._cstep = cstep
    assert eng.energy - E0 == pytest.approx(-work[0], rel=1e-9, abs=1e-12)
    assert h > 0 and eng.saturated is not None


def test_saturated_limit_cycle_shows_energy_generated():
    """Outside the bound (2 k_c,max, light grip) the contact chatters in a limit cycle the actuator
    must power
    against the dampers: once it is steady the meter falls (energy generated > 0)."""
    s = toy.push_scenario("impedance", "light", "rigid", k_c=2 * K, b_c=BC, hold=3.0)
    tr = toy.run(s)
    assert tr.verdict == "saturated"
    assert tr.energy_generated(s.t_hold + 1.0) > 1e-3


# --------------------------------------------------------------------------------------------- four
# verdicts


def test_verdicts_are_four():
    assert toy.VERDICTS == ("stable", "saturated", "diverged", "undetermined")


def test_resting_push_near_the_force_limit_is_stable():
    """Issue 17: pushed with 9.9 N (below F_max = 10 N) the device comes to rest; it used to be
    called diverged
    because the limiter engaged during the transient."""
    tr = toy.run(toy.push_scenario("impedance", "firm", "rigid", push_force=9.9))
    assert tr.verdict == "stable", tr.reason
    assert np.hypot(*tr.v_device[-1]) < 1e-9


def test_resting_at_the_force_limit_is_saturated():
    """Pushed with 12 N against a 10 N actuator: the device rests with the force at its limit (it
    gives way until
    the grip's pull is 10 N): bounded, not stable, not diverged."""
    tr = toy.run(toy.push_scenario("impedance", "firm", "rigid", push_force=12.0))
    assert tr.verdict == "saturated", tr.reason
    assert "force limit" in tr.reason
    assert np.hypot(*tr.F_device[-1]) == pytest.approx(10.0, rel=1e-12)


def test_growing_motion_is_diverged():
    s = toy.push_scenario(
        "impedance", "stiff, undamped", "penalty", k_c=K, b_c=BC, k_w=8366.0, b_w=8366.0 * T_ / 2
    )
    tr = toy.run(s)
    assert tr.verdict == "diverged" and tr.growth > 0.3


def test_too_short_is_undetermined():
    tr = toy.run(toy.Scenario(T=0.1, duration=1.0, k_c=10.0, b_c=5.0))
    assert tr.verdict == "undetermined" and "too short" in tr.reason
    assert math.isnan(tr.growth)


def test_non_finite_state_stops_the_run_and_is_never_stable():
    """A state that overflows stops the engine; the trace ends at the last finite sample and says

    so.
    """
    s = toy.Scenario(m_h=0.0, b_h=0.0, k_h=0.0, hand=((0.0, -0.05, 0.0),), duration=0.5)
    eng = toy.Engine(s)
    done = eng.advance([-0.05] * 11, [0.0] * 11, forces=[(1e308, 0.0)] * 3 + [(math.inf, 0.0)] * 7)
    assert done < 10 and eng.failed is not None and "finite" in eng.failed
    assert eng.advance([-0.05] * 3, [0.0] * 3) == 0  # stopped for good
    verdict, growth, reason = toy.judge(
        s, np.arange(3) * s.T, np.zeros((3, 2)), np.zeros(3, bool), np.zeros(3, bool), eng.failed
    )
    assert verdict == "diverged" and reason == eng.failed


def test_issue_cases_never_stable():
    """The issue's NaN cases are never called stable.

    k_h = 1e9 is refused up front (the substep cannot resolve it); b_c = 1e308 is outside
    the library's domain and refused up front, naming b_c; b_c at the top of the domain
    (1e20 N s/m) runs finite and is a bounded limit cycle, not 'stable'.
    """
    hand = ((0, 0, 0), (0.1, 0.02, 0))
    with pytest.raises(ValueError, match="k_h"):
        toy.Scenario(k_h=1e9, hand=hand, duration=1.0)
    with pytest.raises(ValueError, match=r"b_c .*domain"):
        toy.Scenario(k_c=K, b_c=1e308, hand=hand, duration=1.0)
    tr = toy.run(toy.Scenario(k_c=K, b_c=1e20, hand=hand, duration=1.0))
    assert tr.verdict == "saturated"
    assert np.all(np.isfinite(tr.x_device))


# --------------------------------------------------------------------------------------------- the
# dynamics pinned


def _contact(grip, environment, **kw):
    g = toy.GRIPS[grip]
    return toy.Scenario(
        k_c=K, b_c=BC, m_h=g.m_h, b_h=g.b_h, k_h=g.k_h, environment=environment, **kw
    )


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
@pytest.mark.parametrize("grip", PRESSING)
def test_contact_rate_matches_the_exact_poles(grip, environment):
    """A kicked steady contact decays (or grows) at the rate of the exact loop's slowest pole,
    within 5 %.  With
    the grip's damping halved the exact rate moves by more than 15 %, so an engine that halved it
    would fail."""
    s = _contact(grip, environment)
    exact = toy.contact_poles(s).rate
    got = toy.contact_growth_rate(s)
    assert got == pytest.approx(exact, rel=0.05)
    if s.b_h > 0:
        halved = toy.contact_poles(replace(s, b_h=s.b_h / 2)).rate
        assert abs(halved / got - 1) > 0.15


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
@pytest.mark.parametrize("grip", PRESSING)
def test_rendered_stiffness_is_k_c_with_its_T2_term(grip, environment):
    """The scripted push at rest renders k_c in series with the wall, with the rectangular rule's
    T^2/(12 M), to 1 %
    (here to 0.1 %); without the T^2 term the rigid wall's excess is 0.8 %."""
    s = toy.push_scenario("impedance", grip, environment, k_c=K, b_c=BC, hold=1.0)
    tr = toy.run(s)
    assert tr.stable
    k_w = s.k_w if environment == "penalty" else math.inf
    k = tr.rendered_stiffness(s.t_hold + 0.8)
    assert k == pytest.approx(toy.expected_contact_stiffness(K, k_w, s.T, s.mass), rel=1e-3)


def test_contact_poles_are_sampleds():
    s = _contact("firm", "penalty")
    p = toy.contact_poles(s)
    q = sim.closed_loop_poles(
        sim.ImpedanceInterface(M_, B_, T_, K, BC),
        s.grip,
        sim.Environment.wall(s.k_w, s.b_w - s.k_w * T_ / 2),
    )
    assert p.radius == q.radius and p.rate == q.rate
