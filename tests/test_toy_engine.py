"""The toy's engine held to account: the exact energy meter, the four verdicts, the dynamics against
the exact loop.

Oracles independent of the engine's code: the continuous device and grip
integrated by scipy's ODE solver over each held period (the meter's and the
world's reference), the world's energy computed from its state, the control
law of twoport.sampled.controllers.step replayed on the engine's record, and
the exact sampled-data poles of twoport.sampled.
"""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import twoport as tp
from twoport import sampled as sim
from twoport import toy

M_, B_, T_ = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
STIFF = tp.max_stiffness_coupling(M_, B_, T_)
K, BC = STIFF.k_c_max, STIFF.b_c
PRESSING = ["light", "firm", "stiff", "stiff, undamped"]  # 'none' cannot press


# --------------------------------------------------------------------------------------------- the
# meter


def _exact_period(s, x, v, r0, r1, F):
    """The oracle: one held period of the continuous device and grip on one axis, by scipy's ODE
    solver (not the engine's exact hold), from the sampled state ``(x, v)``, the hand moving
    linearly from ``r0`` to ``r1`` and the held force ``F`` (the device feels ``-F``).  Returns
    ``x, v`` at the period's end and what the device's and the grip's dampers dissipated."""
    M, T = s.mass, s.T
    c = (r1 - r0) / T

    def f(t, z):
        xx, vv, _ = z
        g = s.k_h * (r0 + c * t - xx) + s.b_h * (c - vv)
        return [vv, (g - s.b * vv - F) / M, s.b * vv * vv + s.b_h * (c - vv) ** 2]

    scale = max(abs(x), 1e-3)
    sol = solve_ivp(f, (0.0, T), [x, v, 0.0], method="DOP853", rtol=1e-12, atol=1e-14 * scale)
    return sol.y[0, -1], sol.y[1, -1], sol.y[2, -1]


def test_meter_at_rest_under_a_held_force_does_not_move():
    """Issue 24: at rest under a held force the force does no work.  The old meter climbed at
    |F|^2 T/(2 M N) (62.5 mW at F_max with the stiff undamped grip; 6.8 mW for a 6.6 N push at the
    bound with the firm grip); now it moves less than 0.1 mJ in 1 s (here: by rounding), and the
    oracle's displacement of a device at rest is zero."""
    s = toy.Scenario(
        m_h=0.0, b_h=0.0, k_h=toy.GRIPS["stiff, undamped"].k_h, hand=((0.0, 0.0, 0.0),)
    )
    eng = toy.Engine(s)
    F = s.F_max
    xd = 0.01 - F / s.k_h  # the grip's pull k_h (r - x) balances the held force F
    eng.set_state((xd, 0.0), (0.0, 0.0), (0.01, 0.0), F=(F, 0.0))
    n = int(round(1.0 / s.T))
    eng.advance([0.01] * (n + 1), [0.0] * (n + 1), forces=[(F, 0.0)] * n)
    assert abs(eng.energy) < 1e-4
    assert abs(eng.energy) < 1e-12
    x1, v1, _ = _exact_period(s, xd, 0.0, 0.01, 0.01, F)
    assert abs(x1 - xd) < 1e-15 and abs(v1) < 1e-12
    # the closed loop at rest: the scripted 6.6 N push at the bound with the firm grip
    tr = toy.run(toy.push_scenario("impedance", "firm", "rigid", push_force=6.6, hold=2.5))
    assert tr.verdict == "stable"
    i = np.searchsorted(tr.t, tr.t[-1] - 1.0)
    assert abs(tr.energy[-1] - tr.energy[i]) < 1e-4


def test_meter_reads_the_buzz_generation_against_an_exact_hold_oracle():
    """Issue 24: in the sustained Nyquist buzz at 4 k_c,max (force alternating 0 and F_max) the
    meter reads energy generated, within 10 % of what the dampers dissipate along the exact
    trajectory (the oracle: scipy's ODE solver from each sampled state); the engine's next sample
    is the oracle's, and so the meter's work per period is the oracle's."""
    s = toy.push_scenario("impedance", "firm", "rigid", k_c=4 * K, b_c=BC)
    assert s.substeps == toy.Scenario().substeps  # the default
    tr = toy.run(s)
    assert tr.verdict == "saturated"
    k0 = int(np.searchsorted(tr.t, s.t_hold + 1.0))
    k1 = k0 + 300
    F = tr.F_device[k0:k1, 0]
    assert np.all((np.abs(F) < 1e-9) | (np.abs(F - s.F_max) < 1e-9))  # bang-bang
    assert np.any(np.abs(F) < 1e-9) and np.any(np.abs(F - s.F_max) < 1e-9)
    diss, work = 0.0, 0.0
    for k in range(k0, k1):
        x, v = tr.x_device[k, 0], tr.v_device[k, 0]
        x1, v1, d = _exact_period(s, x, v, tr.x_hand[k, 0], tr.x_hand[k + 1, 0], F[k - k0])
        assert x1 == pytest.approx(tr.x_device[k + 1, 0], abs=1e-12)
        assert v1 == pytest.approx(tr.v_device[k + 1, 0], abs=1e-9)
        diss += d
        work += F[k - k0] * (x1 - x)
    generated = tr.energy[k0] - tr.energy[k1]
    assert generated > 0
    assert generated == pytest.approx(-work, rel=1e-6)
    assert generated == pytest.approx(diss, rel=0.10)  # the issue's criterion
    assert generated == pytest.approx(diss, rel=1e-3)  # here 1e-4: the world is exact


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
@pytest.mark.parametrize("grip", list(toy.GRIPS))
def test_the_simulated_world_is_passive(grip, environment):
    """Issue 24: with the controller replaced by a passive force law (a held damper on the sampled
    velocity, then no force), the world's energy M v^2/2 + k_h (x - r)^2/2 never rises beyond
    rounding over 10 s, for every grip and wall, at the shipped substeps; and in every period the
    rise is at most the work the held force supplied (the energy balance of a passive world)."""
    g = toy.GRIPS[grip]
    s = toy.Scenario(
        m_h=g.m_h,
        b_h=g.b_h,
        k_h=g.k_h,
        environment=environment,
        hand=((0.0, 0.0, 0.0),),
        duration=10.0,
    )
    eng = toy.Engine(s)
    eng.set_state((0.004, -0.002), (0.0, 0.0), (0.0, 0.0), v_device=(0.3, 0.2))
    M = s.mass

    def energy():
        return 0.5 * M * (eng.vx**2 + eng.vy**2) + 0.5 * s.k_h * (eng.xd**2 + eng.yd**2)

    E = energy()
    E0 = E
    for k in range(int(round(10.0 / s.T))):
        F = (0.05 * eng.vx, 0.05 * eng.vy) if k < 5000 else (0.0, 0.0)
        x0, y0 = eng.xd, eng.yd
        eng.advance([0.0, 0.0], [0.0, 0.0], forces=[F])
        supplied = -(F[0] * (eng.xd - x0) + F[1] * (eng.yd - y0))
        E1 = energy()
        assert E1 <= E + 1e-15 * E0
        assert E1 - E <= supplied + 1e-15 * E0
        E = E1
    assert E < E0


def test_the_engine_calls_the_one_control_law():
    """Issue 24: the engine's forces are twoport.sampled.controllers.step's, to 1e-12, on a run of
    each display: replayed from the engine's record (the device's samples and the proxy's motion),
    step with the rigid environment in the proxy's frame gives the same commands."""
    from twoport.sampled.controllers import step

    for s in (
        toy.push_scenario("impedance", "firm", "rigid", k_c=K, b_c=BC, hold=0.5),
        toy.push_scenario("admittance", "firm", "rigid", m_c=5.0, hold=0.5),
    ):
        hand = s.hand_at(np.arange(s.n_periods + 1) * s.T)
        eng = toy.Engine(s)
        rec = []
        eng.advance(hand[:, 0].tolist(), hand[:, 1].tolist(), rec)
        a = toy.record_array(rec)
        imp = s.display == "impedance"
        if imp:
            iface = sim.ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c)
        else:
            iface = sim.AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
        rigid = sim.Environment.rigid()
        n = len(a) - 1
        xc = np.zeros((1 if imp else 2, 2))
        F_prev = np.zeros(2)
        for k in range(n):
            x, v, Fh = a["x_device"][k], a["v_device"][k], a["F_hand"][k]
            ve = (a["x_proxy"][k + 1] - a["x_proxy"][k]) / s.T
            # the force sensor F_h(kT^-) = grip - m_h a(kT^-), a under the previous held force
            Fm = Fh - s.m_h * (Fh - s.b * v - F_prev) / s.mass
            if imp:
                xn, u, _ = step(iface, rigid, xc, [x, v - ve, 0.0 * x])
            else:
                xn, u, _ = step(iface, rigid, [xc[0], xc[1] - ve], [x, v - ve, Fm])
                xn[1] = xn[1] + ve
            un = np.hypot(*u)
            u = u * (s.F_max / un if un > s.F_max else 1.0)  # the actuator's limit
            np.testing.assert_allclose(a["F_device"][k], u, rtol=0, atol=1e-12)
            xc = np.asarray(xn)
            F_prev = a["F_device"][k]
        assert np.abs(a["F_device"]).max() > 1.0  # it pushed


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
    got = toy.contact_growth_rate(s, duration=1.0)  # 1 s: the undamped grip's beat averages out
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
