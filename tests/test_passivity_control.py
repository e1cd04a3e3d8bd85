"""Hannaford and Ryu's passivity observer and controller on the true sampled-data loop (issue 29).

Oracles: the port energy by a fine numerical integration (scipy's DOP853)
of the continuous device under the recorded held force; the growth rate of
the recorded velocity; the loop without the controller (bit for bit).
"""

import numpy as np
import pytest

import twoport as tp
from twoport import sampled as sim

m, b, T = (tp.defaults.IMPEDANCE[k] for k in ("m", "b", "T"))
D = tp.max_stiffness_coupling(m, b, T)
#: The book's walls: the rigid wall, the toy's penalty wall (k_w = 2e4 N/m, b_w = 20 N s/m,
#: i.e. a trapezoidal wall with B_e = b_w - k_w T/2) and a soft undamped spring wall.
WALLS = {
    "rigid": sim.Environment.rigid(),
    "penalty": sim.Environment.wall(2e4, 20.0 - 2e4 * T / 2),
    "soft": sim.Environment.wall(5e3),
}
X0, V0 = -1e-3, 0.01  # the hand pushes the handle 1 mm into the wall, and it moves


def iface_at(f):
    return sim.ImpedanceInterface(m, b, T, f * D.k_c_max, D.b_c)


def run(f, grip, wall, on=True, duration=1.0, alpha_max=None):
    with np.errstate(all="ignore"):
        return sim.simulate_passivity_control(
            iface_at(f),
            sim.GRIPS[grip],
            WALLS[wall],
            duration,
            x0=X0,
            v0=V0,
            passivity_control=on,
            alpha_max=alpha_max,
        )


CAP = m / T  # the bounded controller: half the 2 m/T at which a sampled damper alone fails


def rate(r):
    return sim.growth_rate(r.sim.t, r.sim.v)


def fine_port_energy(iface, human, r):
    """int F_d v dt of the continuous device under the recorded held force, by DOP853 over each
    period (rtol 1e-13), from the recorded initial state."""
    from scipy.integrate import solve_ivp

    M, B = iface.m + human.m_h, iface.b + human.b_h

    def rhs(t, s, u):
        x, v, _ = s
        return [v, (-B * v - human.k_h * x - u) / M, u * v]

    s = np.array([r.sim.x[0], r.sim.v[0], 0.0])
    out = [s.copy()]
    for u in r.sim.F_d[:-1]:
        sol = solve_ivp(rhs, (0.0, T), s, args=(u,), method="DOP853", rtol=1e-13, atol=1e-22)
        s = sol.y[:, -1]
        out.append(s.copy())
    return np.array(out)


@pytest.mark.parametrize("f, grip, wall", [(2, "light", "rigid"), (4, "stiff", "penalty")])
def test_observer_is_the_exact_port_energy(f, grip, wall):
    r = run(f, grip, wall, duration=0.2)
    assert r.acted.any()  # the controller acts on this run: its force is in the recorded F_d
    ref = fine_port_energy(iface_at(f), sim.GRIPS[grip], r)
    scale = np.abs(ref[:, 2]).max()
    assert scale > 0
    np.testing.assert_allclose(r.sim.x, ref[:, 0], rtol=0, atol=1e-9 * np.abs(ref[:, 0]).max())
    np.testing.assert_allclose(r.E_obs, ref[:, 2], rtol=0, atol=1e-9 * scale)
    # the observer is the simulation's own actuator energy, and port_energy of its arrays
    np.testing.assert_allclose(r.E_obs, r.sim.E_act, rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(
        sim.port_energy(r.sim.F_d, r.sim.x), ref[:, 2], rtol=0, atol=1e-9 * scale
    )


def test_dissipated_energy_is_the_dampers_exact_work():
    r = run(2, "light", "rigid", duration=0.3)
    # the damper's force alpha v[k] held over period k: its work is alpha v (x[k+1] - x[k])
    diss = r.alpha[:-1] * r.sim.v[:-1] * np.diff(r.sim.x)
    np.testing.assert_allclose(r.E_pc[1:], np.cumsum(diss), rtol=1e-12, atol=1e-18)
    assert r.E_pc[-1] > 0


CASES = [
    (f, g, w)
    for f in (1, 2, 4)
    for g in sim.GRIPS
    for w in WALLS
    # at 4 x k_c,max the coupling against the soft undamped wall is unstable on its own
    # (no device, no hand: see test_soft_wall_at_4x_is_unstable_inside_the_controller)
    if not (f == 4 and w == "soft")
]


@pytest.mark.parametrize("f, grip, wall", CASES)
def test_observed_energy_never_negative_with_the_controller(f, grip, wall):
    r = run(f, grip, wall)
    scale = np.abs(r.W).max()
    assert scale > 0
    assert r.W.min() >= -1e-12 * scale
    assert rate(r) < 0 or f > 1 or grip == "none"
    # where it acts, the controller's damper is what sets W to zero
    assert np.all(r.alpha[r.acted] > 0)
    assert np.all(np.abs(r.W[r.acted]) <= 1e-12 * scale)


def test_soft_wall_at_4x_is_unstable_inside_the_controller():
    # the coupling's own difference equations against the wall, with the device held still
    ss = sim.controller_ss(iface_at(4), WALLS["soft"])
    assert np.abs(np.linalg.eigvals(ss["Ac"])).max() > 1.5
    ss = sim.controller_ss(iface_at(2), WALLS["soft"])
    assert np.abs(np.linalg.eigvals(ss["Ac"])).max() <= 1 + 1e-12


STABILISED = [(f, g, w) for f in (2, 4) for g in ("light", "firm") for w in ("rigid", "penalty")]


@pytest.mark.parametrize("f, grip, wall", [c for c in CASES if c[1] != "none"])
def test_bounded_controller_decays_everywhere(f, grip, wall):
    r = run(f, grip, wall, duration=4.0, alpha_max=CAP)
    assert np.all(r.alpha <= CAP)
    v = np.abs(r.sim.v).reshape(-1)[:4000].reshape(8, 500).max(axis=1)
    assert v[-1] < 0.1 * V0 and v[-1] <= v[2]  # decays: no growth after the first second
    assert r.E_pc[-1] > 0 or not r.acted.any()


@pytest.mark.parametrize(
    "f, grip, wall",
    [
        (2, "light", "rigid"),
        (2, "light", "penalty"),
        (4, "light", "penalty"),
        (4, "light", "rigid"),
        (4, "firm", "rigid"),
    ],
)
def test_bounded_controller_stabilises_what_the_fixed_coupling_does_not(f, grip, wall):
    assert sim.closed_loop_poles(iface_at(f), sim.GRIPS[grip], WALLS[wall]).radius > 1
    r0, r = (
        run(f, grip, wall, on=False, duration=4.0),
        run(f, grip, wall, duration=4.0, alpha_max=CAP),
    )
    assert rate(r0) > 0.1
    assert rate(r) < -0.1
    assert np.abs(r.sim.x).max() < 2e-3


@pytest.mark.parametrize("f, grip", [(2, "light"), (4, "light"), (4, "firm")])
def test_unbounded_controller_fails_against_the_rigid_wall(f, grip):
    # the known weakness of the damper sized by v[n]^2 T: in the buzz the displacement of the
    # coming period can have the sign opposite to v[n]; a huge alpha (v[n] small) then pushes
    # energy in, and the exact port energy falls far below zero
    r = run(f, grip, "rigid", duration=6.0)
    assert not np.all(np.abs(r.sim.v[-500:]) < V0)
    bad = np.isfinite(r.E_obs)
    assert r.E_obs[bad].min() < -1.0 or not bad.all()


@pytest.mark.parametrize("f, grip, wall", [(1, "firm", "rigid"), (1, "stiff", "penalty")])
def test_controller_never_acts_while_observer_nonnegative(f, grip, wall):
    r0, r = run(f, grip, wall, on=False), run(f, grip, wall, on=True)
    assert r0.W.min() >= 0 and r0.W.max() > 0  # the observer never goes negative without it
    assert not r.acted.any()
    plain = sim.timeseries.simulate_loop_per_sample(
        iface_at(f), sim.GRIPS[grip], WALLS[wall], 1.0, X0, V0
    )
    for name in ("x", "v", "F_d", "F_h", "v_e", "W", "D", "E_act", "E_port", "po", "xc"):
        assert np.array_equal(getattr(r.sim, name), getattr(plain, name)), name
        assert np.array_equal(getattr(r0.sim, name), getattr(plain, name)), name
    assert np.array_equal(r.E_obs, r0.E_obs) and np.array_equal(r.W, r0.W)


def test_observer_without_controller_goes_negative_where_loop_diverges():
    r0 = run(2, "light", "rigid", on=False)
    assert not r0.acted.any() and np.all(r0.alpha == 0) and np.all(r0.E_pc == 0)
    assert r0.W.min() < 0 and r0.E_obs.min() < 0


def admittance(b_c):
    A = tp.defaults.ADMITTANCE
    return sim.AdmittanceInterface(m, b, T, A["K_p"], A["K_i"], m_c=float("inf"), b_c=b_c)


def test_admittance_form_watches_a_passive_port():
    # the admittance form sits at the coupling's port (F_h in, v_e out); the coupling (17) is
    # passive, so its observer stays non-negative even where the loop diverges (the energy is
    # generated in the PI loop and the device, behind the port): it never acts there
    iface, human, env = admittance(5.0), sim.GRIPS["light"], sim.Environment.wall(1e5)
    assert sim.closed_loop_poles(iface, human, env).radius > 1
    with np.errstate(all="ignore"):
        r0 = sim.simulate_passivity_control(
            iface, human, env, 0.5, x0=X0, v0=V0, passivity_control=False
        )
        r = sim.simulate_passivity_control(iface, human, env, 0.5, x0=X0, v0=V0)
    assert np.abs(r.sim.v[-100:]).max() > 1e3  # diverged
    # the observer is Hannaford and Ryu's sum over F_h and the commanded velocity v_e
    np.testing.assert_allclose(
        r0.W, sim.passivity_observer(r0.sim.F_h, r0.sim.v_e, T), rtol=1e-12, atol=1e-18
    )
    assert r.W.min() >= 0 and not r.acted.any()
    assert np.array_equal(r.sim.x, r0.sim.x)


def test_bad_arguments():
    with pytest.raises(ValueError, match="passivity_control"):
        sim.simulate_passivity_control(
            iface_at(1), sim.Human(), WALLS["rigid"], 0.1, passivity_control=1
        )
    with pytest.raises(ValueError, match="alpha_max"):
        sim.simulate_passivity_control(iface_at(1), sim.Human(), WALLS["rigid"], 0.1, alpha_max=-1)
    with pytest.raises(ValueError, match="iface"):
        sim.simulate_passivity_control("x", sim.Human(), WALLS["rigid"], 0.1)
    with pytest.raises(ValueError, match="duration"):
        sim.simulate_passivity_control(iface_at(1), sim.Human(), WALLS["rigid"], -1.0)
    with pytest.raises(ValueError, match="F_d and x"):
        sim.port_energy([1.0, 2.0], [0.0])
    np.testing.assert_array_equal(sim.port_energy([2.0, 1.0, 0.0], [0.0, 0.5, 0.25]), [0, 1, 0.75])


def test_quantised_meter():
    q = 1e-6
    r = run(2, "light", "penalty", duration=0.5)
    with np.errstate(all="ignore"):
        rq = sim.simulate_passivity_control(
            iface_at(2), sim.GRIPS["light"], WALLS["penalty"], 0.5, x0=X0, v0=V0, resolution=q
        )
    # the observer sums the held force times the quantised displacement; E_true stays exact
    xq = q * np.round(rq.sim.x / q)
    np.testing.assert_allclose(rq.E_obs, sim.port_energy(rq.sim.F_d, xq), rtol=0, atol=1e-12)
    np.testing.assert_allclose(rq.E_true, rq.sim.E_act, rtol=0, atol=1e-15)
    assert np.array_equal(r.E_true, r.E_obs)
    with pytest.raises(ValueError, match="resolution"):
        sim.simulate_passivity_control(iface_at(1), sim.Human(), WALLS["rigid"], 0.1, resolution=-1)


def test_sampled_damper_alone_limit_is_2m_over_T():
    # the bound alpha_max = m/T is half of the damper at which a held damper alone puts the
    # free handle's sampled velocity pole at -1: alpha* = b (1 + a)/(1 - a), a = exp(-b T/m)
    a = np.exp(-b * T / m)
    alpha_star = b * (1 + a) / (1 - a)
    assert alpha_star == pytest.approx(2 * m / T, rel=1e-4)
    for factor, stable in ((0.995, True), (1.005, False)):
        iface = sim.ImpedanceInterface(m, b, T, 1e-6, factor * alpha_star)
        radius = sim.closed_loop_poles(iface, sim.Human(), WALLS["rigid"]).radius
        assert (radius < 1) == stable
