"""Tests of the true sampled-data loop (twoport.sampled; the chapter "The true sampled-data loop").

Oracles, independent of the module's own code paths
---------------------------------------------------
* scipy.signal.cont2discrete (ZOH) and scipy.integrate.solve_ivp for the
  exact discretisation of the continuous plant;
* python-control (``sample_system(..., 'zoh')`` and polynomial algebra) for
  the closed-loop poles of the true loop;
* the library's paper-level transfer functions (``tp.Z_cI``, ``tp.K_PI``,
  ``tp.Y_cA``, ``tp.Z_cA``, ``tp.Z_dI``, ``tp.ZOH``) and hand-written
  environment impedances for the controller difference equations and for the
  poles of the paper's model;
* a brute-force simulation (solve_ivp between samples, the controller
  written out by hand) for the growth of an unstable loop;
* Colgate and Schenkel's passivity condition (``tp.colgate_schenkel_*``)
  for the position-sampled virtual wall.
"""

import dataclasses
import math

import control as ct
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import simpson, solve_ivp
from scipy.signal import cont2discrete

import twoport as tp
from twoport import sampled as sim

M, B, T = 0.1, 1.0, 1e-3
KP, KI = 20.0, 500.0
STIFF = tp.max_stiffness_coupling(M, B, T)  # the stiffest coupling on the boundary of (12)


def _imp(k_c, b_c, **kw):
    return sim.ImpedanceInterface(M, B, T, k_c, b_c, **kw)


def _adm(m_c, b_c, K_i=KI):
    return sim.AdmittanceInterface(M, B, T, KP, K_i, m_c, b_c)


# ------------------------------------------------------------------ plant


@pytest.mark.parametrize(
    "human",
    [sim.Human(), sim.Human(0.3, 5.0, 2e3), sim.Human(0.0, 0.0, 1e5), sim.Human(1.0, 50.0, 0.0)],
)
def test_plant_is_the_exact_zoh_equivalent(human):
    Mt, Bt = M + human.m_h, B + human.b_h
    A = np.array([[0.0, 1.0], [-human.k_h / Mt, -Bt / Mt]])
    Bu = np.array([[0.0], [-1.0 / Mt]])
    Ad, Bd, *_ = cont2discrete((A, Bu, np.eye(2), np.zeros((2, 1))), T, method="zoh")
    p = sim.plant_zoh(M, B, T, human)
    assert_allclose(p["Ad"], Ad, rtol=1e-12, atol=1e-12 * np.abs(Ad).max())
    assert_allclose(p["Bd"], Bd[:, 0], rtol=1e-11, atol=1e-13 * np.abs(Bd).max())
    # and against direct integration of the ODE with the force held at 2 N
    sol = solve_ivp(
        lambda t, y: A @ y + Bu[:, 0] * 2.0, (0, T), [0.01, -0.3], rtol=1e-12, atol=1e-15
    )
    assert_allclose(p["Ad"] @ [0.01, -0.3] + p["Bd"] * 2.0, sol.y[:, -1], rtol=1e-8, atol=1e-12)


def test_force_sensor_output_is_the_operator_force():
    # F_h = -(m_h dv/dt + b_h v + k_h x) with dv/dt from the equation of motion
    h = sim.Human(0.2, 3.0, 500.0)
    p = sim.plant_zoh(M, B, T, h)
    x, vel, F = 0.02, -0.1, 1.5
    Mt = M + h.m_h
    acc = (-(B + h.b_h) * vel - h.k_h * x - F) / Mt
    Fh = -(h.m_h * acc + h.b_h * vel + h.k_h * x)
    assert p["Cy"][2] @ [x, vel] + p["Dy"][2] * F == pytest.approx(Fh, rel=1e-13)
    # and the device equation m dv/dt + b v = F_h - F_d holds
    assert M * acc + B * vel == pytest.approx(Fh - F, rel=1e-13)


# ------------------------------------------------------------------ energy


def test_energy_conserved_without_damping_or_coupling():
    # b = 0, no coupling (free environment: F_d = 0), a mass-spring hand: W must stay constant.
    iface = sim.ImpedanceInterface(M, 0.0, T, 0.0, 1.0)
    r = sim.simulate_loop(
        iface, sim.Human(0.2, 0.0, 3e3), sim.Environment.free(), 10.0, x0=0.01, v0=0.05
    )
    assert np.all(r.F_d == 0)
    assert np.max(np.abs(r.W / r.W[0] - 1.0)) < 1e-9
    assert np.max(np.abs(r.D)) == 0.0
    # it really oscillates over those 10 s (sqrt(3e3/0.3) = 100 rad/s: about 160 periods)
    assert np.sum(np.diff(np.sign(r.x)) != 0) > 300


@pytest.mark.parametrize(
    "b, human",
    [(1.0, sim.Human(0.2, 0.0, 3e3)), (0.0, sim.Human(0.0, 2.0, 1e4)), (2.0, sim.Human())],
)
def test_energy_dissipated_without_coupling(b, human):
    iface = sim.ImpedanceInterface(M, b, T, 0.0, 1.0)
    r = sim.simulate_loop(iface, human, sim.Environment.free(), 2.0, x0=0.01, v0=0.2, substeps=10)
    assert np.all(np.diff(r.W) <= 1e-15 * r.W[0])
    assert r.W[-1] < 0.5 * r.W[0]
    assert_allclose(r.W - r.W[0] + r.D, 0.0, atol=1e-12 * r.W[0])
    # dissipation = (b + b_h) int v^2 dt, against an independent quadrature of the fine trajectory
    fv = r.fine["v"]
    D_quad = (b + human.b_h) * simpson(fv**2, dx=T / 10)
    assert r.D[-1] == pytest.approx(D_quad, rel=1e-8)


@pytest.mark.parametrize(
    "iface, env",
    [
        (_imp(STIFF.k_c_max, STIFF.b_c), sim.Environment.wall(8000.0, 1.0)),
        (_imp(2000.0, 0.5, sensing="position"), sim.Environment.rigid()),
        (_adm(math.inf, 200.0), sim.Environment.mass(0.05)),
        (_adm(0.5, 300.0), sim.Environment.wall(1e4, 2.0)),
    ],
)
def test_energy_balance_with_the_controller(iface, env):
    h = sim.Human(0.1, 4.0, 5e3)
    r = sim.simulate_loop(iface, h, env, 0.5, x0=-0.005, v0=0.1, substeps=2)
    scale = np.max(np.abs(r.W)) + np.max(np.abs(r.E_act))
    # stored + dissipated + absorbed by the actuator = 0 (the actuator term is exact for a held
    # force)
    assert np.max(np.abs(r.W - r.W[0] + r.D + r.E_act)) < 1e-11 * scale
    # the operator's port energy equals minus the change of the hand's own energy and dissipation
    Wh = 0.5 * h.m_h * r.v**2 + 0.5 * h.k_h * r.x**2
    Dh = r.D * h.b_h / (B + h.b_h)
    assert np.max(np.abs(r.E_port + (Wh - Wh[0]) + Dh)) < 1e-11 * scale
    # the held force: F_d on [t_k, t_k+1) and E_act increments F_d[k] (x[k+1] - x[k])
    assert_allclose(np.diff(r.E_act), r.F_d[:-1] * np.diff(r.x), rtol=1e-9, atol=1e-15 * scale)


def test_passivity_observer():
    F = np.array([1.0, -2.0, 0.5])
    vel = np.array([0.1, 0.2, -0.4])
    assert_allclose(
        sim.passivity_observer(F, vel, 0.01), 0.01 * np.array([0.1, 0.1 - 0.4, 0.1 - 0.4 - 0.2])
    )
    # well sampled (the motion is slow compared with 1/T), the observer approaches the exact port
    # energy
    r = sim.simulate_loop(
        _imp(500.0, 2.0), sim.Human(0.5, 2.0, 100.0), sim.Environment.rigid(), 2.0, x0=-0.01
    )
    scale = np.max(np.abs(r.E_port))
    assert scale > 0
    assert np.max(np.abs(r.po - r.E_port)) < 0.02 * scale


# ------------------------------------------------- controller = the paper's transfer functions

W = np.array([3.0, 70.0, 600.0, 2100.0, 3000.0])
Z = np.exp(1j * W * T)


def _Z_wall(z, K, Bw):
    return Bw + K * (T / 2) * (z + 1) / (z - 1)


def _Y_mass(z, me):
    return (T / (2 * me)) * (z + 1) / (z - 1)


@pytest.mark.parametrize(
    "env, expected",
    [
        (sim.Environment.rigid(), lambda zc: zc),
        (sim.Environment.free(), lambda zc: 0 * zc),
        (
            sim.Environment.wall(3e4, 2.0),
            lambda zc: zc * _Z_wall(Z, 3e4, 2.0) / (zc + _Z_wall(Z, 3e4, 2.0)),
        ),
        (sim.Environment.mass(0.02), lambda zc: zc / (1 + zc * _Y_mass(Z, 0.02))),
    ],
)
def test_impedance_controller_is_eq_8_in_series_with_the_environment(env, expected):
    k_c, b_c = 7000.0, 9.0
    got = sim.controller_frequency_response(_imp(k_c, b_c), env, W, signal="v")
    assert_allclose(got, expected(tp.Z_cI(Z, k_c, b_c, T)), rtol=1e-10)


def test_position_sensing_is_colgate_schenkel_wall():
    K, Bv = 1500.0, 0.3
    ss = sim.controller_ss(_imp(K, Bv, sensing="position"), sim.Environment.rigid())
    # F / x = K + B (1 - 1/z)/T (input index 0 = position)
    got = np.array(
        [
            ss["Cc"] @ np.linalg.solve(z * np.eye(2) - ss["Ac"], ss["Bc"][:, 0]) + ss["Dc"][0]
            for z in Z
        ]
    )
    assert_allclose(got, K + Bv * (1 - 1 / Z) / T, rtol=1e-10)


@pytest.mark.parametrize("m_c", [math.inf, 0.4])
@pytest.mark.parametrize(
    "env",
    [
        sim.Environment.free(),
        sim.Environment.wall(2e4, 1.0),
        sim.Environment.mass(0.05),
        sim.Environment.rigid(),
    ],
)
def test_admittance_controller_is_eq_13_and_17(m_c, env):
    b_c = 150.0
    iface = _adm(m_c, b_c)
    kpi = tp.K_PI(Z, KP, KI, T)
    zca = tp.Z_cA(Z, m_c, b_c, T)
    # F_d = K_PI (v_d - v_com): the response to v is K_PI whatever the environment
    assert_allclose(sim.controller_frequency_response(iface, env, W, signal="v"), kpi, rtol=1e-10)
    # v_com = F_meas / (Z_cA + Z_e): (18) says F_e = F_meas - Z_cA v_e, the coupling shunts the node
    got = sim.controller_frequency_response(iface, env, W, signal="F")
    if env.kind == "rigid":
        assert_allclose(got, 0.0, atol=1e-12)
        return
    Ze = {
        "free": lambda: 0.0,
        "wall": lambda: _Z_wall(Z, env.K_e, env.B_e),
        "mass": lambda: 1 / _Y_mass(Z, env.m_e),
    }
    assert_allclose(got, -kpi / (zca + Ze[env.kind]()), rtol=1e-9)


# ---------------------------------------------------------------- poles


def _poly(tf):
    num = np.atleast_1d(np.squeeze(tf.num[0][0]))
    den = np.atleast_1d(np.squeeze(tf.den[0][0]))
    n = max(len(num), len(den))
    return np.pad(num, (n - len(num), 0)), np.pad(den, (n - len(den), 0))


def _control_poles(human, k_c, b_c, delay, env=None):
    """Poles of the true loop from python-control: ZOH equivalent of the plant, controller (8) from
    its polynomials.

    ``env = (num, den)`` of an environment impedance in series with the coupling:
    ``C Z_e/(C + Z_e)``, combined by polynomial arithmetic (no cancellation).
    """
    Mt = M + human.m_h
    G = ct.sample_system(ct.tf([1.0, 0.0], [Mt, B + human.b_h, human.k_h]), T, "zoh")
    gn, gd = _poly(G)
    cn, cd = np.array([b_c, -b_c + k_c * T]), np.array([1.0, -1.0])  # (8): b_c + k_c T/(z - 1)
    if env is not None:
        en, ed = env
        cn, cd = np.polymul(cn, en), np.polyadd(np.polymul(cn, ed), np.polymul(en, cd))
    if delay:
        cd = np.polymul(cd, [1.0, 0.0])
    return np.roots(np.polyadd(np.polymul(gd, cd), np.polymul(gn, cn)))


@pytest.mark.parametrize(
    "human",
    [sim.Human(), sim.Human(0.0039, 0.0, 1e6), sim.Human(0.3, 5.0, 2e3), sim.Human(0.0, 0.0, 1e5)],
)
@pytest.mark.parametrize("delay", [0, 1])
def test_poles_agree_with_python_control(human, delay):
    k_c, b_c = 4000.0, 8.0
    ref = _control_poles(human, k_c, b_c, delay)
    got = sim.closed_loop_poles(_imp(k_c, b_c), human, sim.Environment.rigid(), delay=delay).poles
    # every python-control root is a closed-loop pole (the state space has extra poles at 0 and 1)
    for r in ref:
        assert np.min(np.abs(got - r)) < 1e-7 * max(1.0, abs(r))
    assert np.max(np.abs(ref)) == pytest.approx(np.max(np.abs(got)), rel=1e-9)


def test_poles_with_a_wall_agree_with_python_control():
    h, K_e, B_e = sim.Human(0.0, 0.0, 1e5), 8000.0, 0.0
    k_c, b_c = STIFF.k_c_max, STIFF.b_c
    Ze = (
        np.array([B_e + K_e * T / 2, -B_e + K_e * T / 2]),
        np.array([1.0, -1.0]),
    )  # B_e + K_e (T/2)(z+1)/(z-1)
    ref = _control_poles(h, k_c, b_c, 0, Ze)
    res = sim.closed_loop_poles(_imp(k_c, b_c), h, sim.Environment.wall(K_e, B_e))
    big = ref[np.abs(ref - 1) > 1e-6]
    assert np.max(np.abs(big)) == pytest.approx(res.radius, rel=1e-9)
    assert res.radius > 1.0  # on the boundary of (12), and unstable (erratum E13)


def test_paper_model_poles_solve_the_papers_characteristic_equation():
    # the paper's loop (7) + (8), rigid environment, operator Z_h(z) by Tustin:  1 + ZOH Z_cI /
    # (Z_dI + Z_h) = 0
    h = sim.Human(0.05, 2.0, 3e4)
    k_c, b_c = STIFF.k_c_max, STIFF.b_c
    res = sim.closed_loop_poles(_imp(k_c, b_c), h, sim.Environment.rigid(), model="paper")
    checked = 0
    for z in res.poles:
        if abs(z) < 1e-8 or abs(z - 1) < 1e-8:
            continue
        s = tp.tustin(z, T)
        Zh = h.m_h * s + h.b_h + h.k_h / s
        val = 1 + tp.ZOH(z) * tp.Z_cI(z, k_c, b_c, T) / (tp.Z_dI(z, M, B, T) + Zh)
        assert abs(val) < 1e-9
        checked += 1
    assert checked >= 3


def test_structural_equilibria():
    iface = _imp(5000.0, 8.0)
    # a grounded hand + the coupling's own position estimate: a line of equilibria (eigenvalue
    # exactly 1)
    assert (
        sim.closed_loop_poles(iface, sim.Human(0.1, 1.0, 1e3), sim.Environment.rigid()).n_equilibria
        == 1
    )
    assert (
        sim.closed_loop_poles(
            iface, sim.Human(0.1, 1.0, 1e3), sim.Environment.wall(1e4)
        ).n_equilibria
        == 1
    )
    # no hand spring: the position is a pure output and is left out
    assert (
        sim.closed_loop_poles(iface, sim.Human(0.1, 1.0, 0.0), sim.Environment.rigid()).n_equilibria
        == 0
    )
    assert (
        sim.closed_loop_poles(iface, sim.Human(0.1, 1.0, 1e3), sim.Environment.free()).n_equilibria
        == 0
    )
    # the line of equilibria is real: a settled state keeps a split of the force that depends on the
    # history
    r1 = sim.simulate_loop(iface, sim.Human(0.1, 5.0, 1e3), sim.Environment.rigid(), 3.0, x0=-0.01)
    r2 = sim.simulate_loop(
        iface, sim.Human(0.1, 5.0, 1e3), sim.Environment.rigid(), 3.0, x0=-0.01, v0=0.3
    )
    assert abs(r1.v[-1]) < 1e-9 and abs(r2.v[-1]) < 1e-9
    assert abs(r1.x[-1] - r2.x[-1]) > 1e-6


# ------------------------------------------------------ closed loop = simulation


def _xi0(iface, env, delay, x0, v0, F0):
    names = sim.closed_loop_matrix(iface, sim.Human(), env, delay)[1]
    xi = np.zeros(len(names))
    xi[0], xi[1], xi[2] = x0, v0, F0
    return xi


@pytest.mark.parametrize(
    "iface, env",
    [
        (_imp(STIFF.k_c_max, STIFF.b_c), sim.Environment.wall(8000.0, 0.5)),
        (_imp(6000.0, 9.0), sim.Environment.mass(0.2)),
        (_imp(1800.0, 0.2, sensing="position"), sim.Environment.rigid()),
        (_adm(math.inf, 120.0), sim.Environment.mass(0.03)),
        (_adm(0.5, 300.0), sim.Environment.free()),
        (_adm(0.5, 300.0), sim.Environment.wall(3e4, 1.0)),
    ],
)
@pytest.mark.parametrize("delay", [0, 1])
def test_simulation_equals_repeated_multiplication(iface, env, delay):
    h = sim.Human(
        0.05, 3.0, 2e4
    )  # m_h > 0: the force sensor sees the held force through the hand mass
    Phi, names = sim.closed_loop_matrix(iface, h, env, delay)
    xi = _xi0(iface, env, delay, -0.004, 0.05, 0.7)
    nc = len(names) - (3 + delay)
    if isinstance(iface, sim.ImpedanceInterface) and iface.sensing == "position":
        xi[3 + delay :] = [-0.004, -0.004]
    r = sim.simulate_loop(
        iface,
        h,
        env,
        0.3,
        x0=-0.004,
        v0=0.05,
        delay=delay,
        F_prev0=0.7,
        substeps=4,
        xc0=xi[3 + delay :] if nc else None,
    )
    traj = [xi]
    for _ in range(len(r.t) - 1):
        traj.append(Phi @ traj[-1])
    traj = np.array(traj)
    sc = np.abs(traj).max(axis=0) + 1e-30
    assert_allclose(traj[:, 0] / sc[0], r.x / sc[0], atol=1e-9)
    assert_allclose(traj[:, 1] / sc[1], r.v / sc[1], atol=1e-9)
    assert_allclose(traj[:, 3 + delay :] / sc[3 + delay :], r.xc / sc[3 + delay :], atol=1e-9)
    # the force held on [t_k, t_k+1) is the state F_prev at k+1
    assert_allclose(traj[1:, 2] / sc[2], r.F_d[:-1] / sc[2], atol=1e-9)
    # the fine grid: the samples are every 4th point, the force is constant within a sample
    assert_allclose(r.fine["x"][::4], r.x, rtol=1e-12, atol=1e-15)
    assert np.all(r.fine["F_d"][:-1].reshape(-1, 4) == r.fine["F_d"][:-1].reshape(-1, 4)[:, :1])


_ENERGIES = ("W", "D", "E_act", "E_port", "po")


@pytest.mark.parametrize(
    "iface, human, env, kw",
    [
        (_imp(STIFF.k_c_max, STIFF.b_c), sim.Human(0.05, 3.0, 2e4), sim.Environment.rigid(), {}),
        (_imp(6000.0, 9.0), sim.Human(), sim.Environment.rigid(), {"substeps": 3}),
        (_imp(6000.0, 9.0), sim.Human(0.2, 0.0, 0.0), sim.Environment.wall(8e3, 0.5), {}),
        (_imp(6000.0, 9.0), sim.Human(0.05, 3.0, 2e4), sim.Environment.mass(0.2), {"delay": 1}),
        (_imp(6000.0, 9.0), sim.Human(0.05, 3.0, 2e4), sim.Environment.free(), {"substeps": 2}),
        (
            _imp(1800.0, 0.2, sensing="position"),
            sim.Human(0.1, 1.0, 1e3),
            sim.Environment.rigid(),
            {"delay": 1},
        ),
        (_adm(math.inf, 120.0), sim.Human(0.05, 3.0, 2e4), sim.Environment.mass(0.03), {}),
        (_adm(0.5, 300.0), sim.Human(0.3, 1.0, 0.0), sim.Environment.free(), {"substeps": 4}),
        (
            _adm(0.5, 300.0),
            sim.Human(0.05, 3.0, 2e4),
            sim.Environment.wall(3e4, 1.0),
            {"delay": 1, "substeps": 2},
        ),
        (
            _adm(0.5, 300.0),
            sim.Human(0.05, 3.0, 2e4),
            sim.Environment.rigid(),
            {"xc0": [1e-3, -0.02]},
        ),
        # unstable: a stiff grip near Nyquist, growth by ten decades over the record
        (_imp(467.5, STIFF.b_c), sim.Human(0.0039, 0.0, 1e6), sim.Environment.rigid(), {}),
    ],
)
def test_fast_path_equals_the_per_sample_reference(iface, human, env, kw):
    # simulate_loop propagates Phi^k in blocks; the reference runs the controller's difference
    # equations one sample at a time: every output equal to 1e-11 of its own scale (energies:
    # of the largest energy, since E_port is a rounding-level zero without an operator)
    from twoport.sampled.timeseries import simulate_loop_per_sample

    args = (iface, human, env, 2.0)
    kw = {"x0": -0.004, "v0": 0.05, "F_prev0": 0.7, **kw}
    fast, ref = sim.simulate_loop(*args, **kw), simulate_loop_per_sample(*args, **kw)
    e_scale = max(np.max(np.abs(getattr(ref, k))) for k in _ENERGIES)
    for name in ("t", "x", "v", "F_d", "F_h", "v_e", "xc") + _ENERGIES:
        a, b = getattr(fast, name), getattr(ref, name)
        assert a.shape == b.shape, name
        scale = e_scale if name in _ENERGIES else np.max(np.abs(b), initial=0.0)
        assert np.max(np.abs(a - b), initial=0.0) <= 1e-11 * scale, name
    assert fast.fine.keys() == ref.fine.keys()
    for name in fast.fine:
        a, b = fast.fine[name], ref.fine[name]
        assert a.shape == b.shape
        assert np.max(np.abs(a - b)) <= 1e-11 * np.max(np.abs(b)), name


def test_fast_path_over_ten_seconds_and_one_sample():
    from twoport.sampled.timeseries import simulate_loop_per_sample

    iface, h, env = _imp(6000.0, 9.0), sim.Human(0.1, 5.0, 1e3), sim.Environment.rigid()
    for duration in (T, 2 * T, 10.0):  # n + 1 = 2, 3 and 10001 samples (not a square)
        fast = sim.simulate_loop(iface, h, env, duration, x0=-0.01)
        ref = simulate_loop_per_sample(iface, h, env, duration, x0=-0.01)
        assert fast.x.shape == ref.x.shape == (int(round(duration / T)) + 1,)
        for name in ("x", "v", "F_d", "F_h", "xc", "W", "D", "E_act"):
            a, b = getattr(fast, name), getattr(ref, name)
            assert np.max(np.abs(a - b)) <= 1e-11 * np.max(np.abs(b)), name


def _brute_force(human, k_c, b_c, duration, x0):
    """solve_ivp between samples; the coupling (8) to a rigid point written out by hand."""
    Mt, Bt = M + human.m_h, B + human.b_h
    y, s = np.array([x0, 0.0]), 0.0
    vs = []
    for _ in range(int(round(duration / T))):
        vs.append(y[1])
        F = k_c * s + b_c * y[1]
        s += T * y[1]
        sol = solve_ivp(
            lambda t, q: [q[1], (-Bt * q[1] - human.k_h * q[0] - F) / Mt],
            (0, T),
            y,
            method="DOP853",
            rtol=1e-11,
            atol=1e-14,
        )
        y = sol.y[:, -1]
    vs.append(y[1])
    return np.array(vs)


def test_unstable_growth_brute_force_poles_and_simulation_agree():
    # a stiff grip (resonance near Nyquist) destabilises the coupling through its damping b_c >> b
    h, k_c, b_c = sim.Human(0.0039, 0.0, 1e6), 467.5, STIFF.b_c
    pol = sim.closed_loop_poles(_imp(k_c, b_c), h, sim.Environment.rigid())
    assert not pol.stable and pol.rate > 20
    r = sim.simulate_loop(_imp(k_c, b_c), h, sim.Environment.rigid(), 0.5, x0=-1e-4)
    vb = _brute_force(h, k_c, b_c, 0.5, -1e-4)
    assert_allclose(r.v, vb, rtol=0, atol=1e-6 * np.max(np.abs(vb)))
    assert sim.growth_rate(r.t, r.v) == pytest.approx(pol.rate, rel=0.02)
    assert sim.growth_rate(r.t, vb) == pytest.approx(pol.rate, rel=0.02)


def test_decay_rate_matches_the_poles():
    h, env = sim.Human(0.3, 0.0, 2e3), sim.Environment.rigid()
    iface = _imp(3000.0, 4.0)
    pol = sim.closed_loop_poles(iface, h, env)
    assert pol.stable
    r = sim.simulate_loop(iface, h, env, 4.0, x0=-0.01)
    assert sim.growth_rate(r.t, r.v, fit_from=0.3) == pytest.approx(pol.rate, rel=0.03)


# ------------------------------------------------ the chapter's verdicts


def _sim_rate(iface, wc, duration):
    r = sim.simulate_loop(iface, wc.human, wc.env, duration, x0=-1e-3, v0=1e-3)
    return sim.growth_rate(r.t, r.v)


def test_verdicts_impedance():
    # stable configuration: 90 % of the stiffest coupling of (12); all three tests say stable
    k_c = 0.9 * STIFF.k_c_max
    freq = tp.check_impedance(M, B, T, k_c, STIFF.b_c)
    wc = sim.worst_termination(_imp(k_c, STIFF.b_c))
    assert freq.unconditionally_stable
    assert wc.stable
    assert _sim_rate(_imp(k_c, STIFF.b_c), wc, 8.0) < 0
    # the stiffest coupling of (12) itself: the frequency-domain test says stable, the true loop is
    # not
    k_c = STIFF.k_c_max
    freq = tp.check_impedance(M, B, T, k_c, STIFF.b_c)
    wc = sim.worst_termination(_imp(k_c, STIFF.b_c))
    assert freq.unconditionally_stable
    assert not wc.stable and wc.radius > 1.0001
    assert wc.human.k_h == pytest.approx(1e5) and wc.env.kind == "wall"
    assert _sim_rate(_imp(k_c, STIFF.b_c), wc, 10.0) == pytest.approx(wc.rate, rel=0.05)
    # ... while the paper's own model of the loop is stable for every termination of the family
    assert sim.worst_termination(_imp(k_c, STIFF.b_c), model="paper").stable


def test_verdicts_admittance():
    d = tp.design_admittance(M, B, T, KP, KI, math.inf)
    # on the boundary of (21): every test says stable
    assert tp.check_admittance(M, B, T, KP, KI, math.inf, d.b_c_min).unconditionally_stable
    wc = sim.worst_termination(_adm(math.inf, d.b_c_min))
    assert wc.stable
    # far past the bound (50 N s/m against 3950): the frequency test and the true loop both say
    # unstable
    assert not tp.check_admittance(M, B, T, KP, KI, math.inf, 50.0).unconditionally_stable
    wc = sim.worst_termination(_adm(math.inf, 50.0))
    assert not wc.stable
    assert _sim_rate(_adm(math.inf, 50.0), wc, 1.0) == pytest.approx(wc.rate, rel=0.05)


def test_max_stable_k_c_is_a_limit_of_the_true_loop():
    res = sim.max_stable_k_c(M, B, T, STIFF.b_c)
    assert not res.reason
    k = res.value
    assert (
        0.9 * STIFF.k_c_max < k < STIFF.k_c_max
    )  # the bound is optimistic (chapter: by about 6 %)
    # just above: the termination that sets the limit is unstable; just below: it is stable
    assert not sim.closed_loop_poles(
        _imp(k * 1.001, STIFF.b_c), res.worst.human, res.worst.env
    ).stable
    assert sim.closed_loop_poles(_imp(k * 0.999, STIFF.b_c), res.worst.human, res.worst.env).stable
    assert sim.worst_termination(_imp(k * 0.999, STIFF.b_c)).stable


def test_colgate_schenkel_wall_limit_is_its_passivity_bound():
    # Position-sampled wall, B = 0: passive (hence stable with every passive grip) iff K < 2 b/T.
    K_cs = tp.colgate_schenkel_max_stiffness(B, T)
    assert tp.colgate_schenkel_passive(B, 0.999 * K_cs, 0.0, T)
    wide = sim.TerminationFamily(k_h_max=1e7, m_h_max=10.0)
    assert sim.worst_termination(_imp(0.999 * K_cs, 0.0, sensing="position"), wide).stable
    # just past it a heavy hand (no spring) destabilises the wall: the passivity bound is sharp
    heavy = sim.Human(10.0, 0.0, 0.0)
    assert not sim.closed_loop_poles(
        _imp(1.001 * K_cs, 0.0, sensing="position"), heavy, sim.Environment.rigid()
    ).stable


def test_min_stable_b_c_is_a_limit_of_the_true_loop():
    d = tp.design_admittance(M, B, T, KP, KI, math.inf)
    res = sim.min_stable_b_c(M, B, T, KP, KI)
    assert not res.reason
    assert res.value < d.b_c_min / 10  # the bound (21) is pessimistic for the true loop
    assert not sim.closed_loop_poles(
        _adm(math.inf, res.value * 0.999), res.worst.human, res.worst.env
    ).stable
    assert sim.worst_termination(_adm(math.inf, res.value * 1.001)).stable


def _bisect_limit(make, human, env, stable, unstable, rtol):
    """The old geometric bisection on the verdict of closed_loop_poles: the oracle of the limit."""
    a, c = stable, unstable
    n = 0
    while abs(math.log(c / a)) > rtol:
        mid = math.sqrt(a * c)
        n += 1
        if sim.closed_loop_poles(make(mid), human, env).stable:
            a = mid
        else:
            c = mid
    return a, n


@pytest.mark.parametrize(
    "make, human, env, stable, unstable",
    [
        # the terminations that set the limits (worst_termination beyond them)
        (
            lambda k: _imp(k, STIFF.b_c),
            sim.Human(),
            sim.Environment.wall(0.0, 0.0),
            1.0,
            10 * STIFF.k_c_max,
        ),
        (
            lambda k: _imp(k, 4.0),
            sim.Human(0.3, 2.0, 2e3),
            sim.Environment.wall(1e4, 0.0),
            1e3,
            3e4,
        ),
        (
            lambda k: _imp(k, 0.5, sensing="position"),
            sim.Human(1.0, 0.0, 0.0),
            sim.Environment.rigid(),
            10.0,
            1e4,
        ),
        # the admittance limit is approached from above (stable end > unstable end)
        (
            lambda bc: _adm(math.inf, bc),
            sim.Human(1.0, 50.0, 1e5),
            sim.Environment.free(),
            1e3,
            1e-2,
        ),
    ],
)
def test_per_termination_limit_is_the_bisection_limit_in_fewer_pole_evaluations(
    make, human, env, stable, unstable
):
    # brentq on log(radius) against the geometric bisection it replaced, run here to 1e-13:
    # the same limit to rtol/2 = 5e-7, in fewer evaluations than the bisection to rtol (23)
    from twoport.sampled import search

    calls = []
    f = search._log_radius(make, human, env, 0, "exact")
    real = search._log_radius
    search._log_radius = lambda *a: lambda x: calls.append(x) or f(x)
    try:
        lim = search._per_termination_limit(make, human, env, 0, "exact", stable, unstable, 1e-6)
    finally:
        search._log_radius = real
    root, _ = _bisect_limit(make, human, env, stable, unstable, 1e-13)
    old, n_old = _bisect_limit(make, human, env, stable, unstable, 1e-6)
    assert sim.closed_loop_poles(make(stable), human, env).stable  # a valid bracket
    assert not sim.closed_loop_poles(make(unstable), human, env).stable
    assert abs(lim / root - 1) <= 5e-7
    assert abs(old / root - 1) <= 1e-6
    assert len(calls) < n_old
    # the limit separates the verdicts of the poles
    assert sim.closed_loop_poles(
        make(root * (1 - 1e-6) if stable < unstable else root * (1 + 1e-6)), human, env
    ).stable


# ------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "make",
    [
        lambda: sim.Human(-1.0, 0, 0),
        lambda: sim.Human(0, math.nan, 0),
        lambda: sim.Human(0, 0, math.inf),
        lambda: sim.Environment("sponge"),
        lambda: sim.Environment.wall(-5.0),
        lambda: sim.Environment.mass(0.0),
        lambda: sim.Environment("rigid", K_e=3.0),
        lambda: sim.ImpedanceInterface(0.0, B, T, 1.0, 1.0),
        lambda: sim.ImpedanceInterface(M, B, -T, 1.0, 1.0),
        lambda: sim.ImpedanceInterface(M, B, T, -1.0, 1.0),
        lambda: sim.ImpedanceInterface(M, B, T, 1.0, 0.0),
        lambda: sim.ImpedanceInterface(M, B, T, 1.0, 1.0, sensing="force"),
        lambda: sim.AdmittanceInterface(M, B, T, KP, KI, 0.0, 10.0),
        lambda: sim.AdmittanceInterface(M, B, T, KP, -KI, math.inf, 10.0),
        lambda: sim.AdmittanceInterface(M, B, T, KP, KI, math.inf, 0.0),
        lambda: sim.closed_loop_poles(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), delay=11
        ),
        lambda: sim.closed_loop_poles(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), delay=True
        ),
        lambda: sim.closed_loop_poles(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), model="tustin"
        ),
        lambda: sim.closed_loop_poles(
            _imp(1.0, 1.0, sensing="position"), sim.Human(), sim.Environment.wall(1.0)
        ),
        lambda: sim.closed_loop_poles("iface", sim.Human(), sim.Environment.rigid()),
        lambda: sim.closed_loop_poles(_imp(1.0, 1.0), (0, 0, 0), sim.Environment.rigid()),
        lambda: sim.simulate_loop(_imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), 0.0),
        lambda: sim.simulate_loop(_imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), 1e-5),
        lambda: sim.simulate_loop(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), 0.1, substeps=0
        ),
        lambda: sim.simulate_loop(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), 0.1, x0=math.nan
        ),
        lambda: sim.simulate_loop(
            _imp(1.0, 1.0), sim.Human(), sim.Environment.rigid(), 0.1, xc0=[1.0, 2.0]
        ),
        lambda: sim.TerminationFamily(k_h_max=0.0),
        lambda: sim.TerminationFamily(environments=("vacuum",)),
        lambda: sim.TerminationFamily(n_spring=1),
        lambda: sim.TerminationFamily(m_e_min=2.0, m_e_max=1.0),
        lambda: sim.worst_termination(_imp(1.0, 1.0), family="default"),
        lambda: sim.max_stable_k_c(M, B, T, 0.0),
        lambda: sim.max_stable_k_c(M, B, T, 10.0, k_c_start=100.0, k_c_stop=10.0),
        lambda: sim.min_stable_b_c(M, B, T, KP, KI, m_c=-1.0),
        lambda: sim.growth_rate(np.arange(10.0), np.ones(10)),
        lambda: sim.passivity_observer([1.0, 2.0], [1.0], T),
        lambda: sim.controller_frequency_response(
            _imp(1.0, 1.0), sim.Environment.rigid(), W, signal="x"
        ),
    ],
)
def test_invalid_input_raises_value_error(make):
    with pytest.raises(ValueError):
        make()


def test_device_response_paper_over_exact_is_cos_squared():
    # b = 0, no operator: exact ZOH equivalent T/(m (z - 1)); the paper's Y_dI ZOH = T (z+1)^2/(4 m
    # z (z - 1))
    w = np.array([5.0, 400.0, 1349.8, 2900.0])
    ex = sim.device_response(w, M, 0.0, T)
    pa = sim.device_response(w, M, 0.0, T, model="paper")
    z = np.exp(1j * w * T)
    assert_allclose(ex, T / (M * (z - 1)), rtol=1e-10)
    assert_allclose(pa / ex, np.cos(w * T / 2) ** 2, rtol=1e-10, atol=1e-12)


# ------------------------------------------------ a grid of couplings in one batch

_GRID_CASES = [
    (sim.ImpedanceInterface(0.1, 1.0, 1e-3, 9000.0, 10.0), env)
    for env in (sim.Environment.free(), sim.Environment.rigid(), sim.Environment.wall(2e4, 3.0),
                sim.Environment.mass(0.5))
] + [
    (sim.ImpedanceInterface(0.1, 1.0, 1e-3, 9000.0, 0.0, sensing="position"), env)
    for env in (sim.Environment.free(), sim.Environment.rigid())
] + [
    (sim.AdmittanceInterface(0.1, 1.0, 1e-3, 50.0, 800.0, m_c, 40.0), env)
    for m_c in (0.02, math.inf)
    for env in (sim.Environment.free(), sim.Environment.rigid(), sim.Environment.wall(2e4, 3.0),
                sim.Environment.mass(0.5))
]


@pytest.mark.parametrize("iface, env", _GRID_CASES)
def test_a_grid_of_couplings_is_each_coupling_exactly(iface, env):
    """linear_step and assemble on grid_interface give, entry by entry, the same bits as one
    coupling at a time (the matrices, the closed loop, its scales and reads_x)."""
    from twoport.sampled.controllers import GRID_GAINS, grid_interface, linear_step
    from twoport.sampled.loop import assemble
    from twoport.sampled.plant import loop_plant

    rng = np.random.default_rng(7)
    gains = {k: getattr(iface, k) * rng.uniform(0.0 if k == "k_c" else 0.2, 3.0, 5)
             for k in GRID_GAINS[iface.display]}
    gains = {k: np.append(g, getattr(iface, k)) for k, g in gains.items()}
    grid = grid_interface(iface, **gains)
    plant = loop_plant(iface, 0.2, 4.0, 800.0, "exact")
    batch = linear_step(grid, env)
    Phi, scale, reads_x = assemble(grid, env, plant, 0)
    for i in range(len(next(iter(gains.values())))):
        one = dataclasses.replace(iface, **{k: float(g[i]) for k, g in gains.items()})
        for a, b in zip(batch, linear_step(one, env)):
            np.testing.assert_array_equal(a[i], b)
        P1, s1, r1 = assemble(one, env, plant, 0)
        np.testing.assert_array_equal(Phi[i], P1[0])
        np.testing.assert_array_equal(scale[i], s1[0])
        assert bool(reads_x[i]) == r1


@pytest.mark.parametrize("delay", [0, 1])
@pytest.mark.parametrize("iface", sorted({i for i, _ in _GRID_CASES}, key=repr), ids=repr)
def test_stacked_controllers_are_each_environment_exactly(iface, delay):
    """assemble with stacked controllers (the grid search's batch: several walls and masses, each
    closing several operators) gives, entry by entry, the same bits as one environment and one
    operator batch at a time; and the search's batched grid picks the worst point the loop over
    environments would pick."""
    from twoport.sampled.controllers import linear_step
    from twoport.sampled.loop import assemble
    from twoport.sampled.plant import loop_plant
    from twoport.sampled.search import _family_for, _grid_search

    plant = loop_plant(iface, np.array([0.0, 0.2, 1.0]), np.array([0.0, 4.0, 0.5]),
                       np.array([0.0, 800.0, 9e4]), "exact")
    H = 3
    walls = [sim.Environment.wall(K, B) for K, B in ((0.0, 0.0), (2e4, 3.0), (1e6, 0.0))]
    masses = [sim.Environment.mass(m_e) for m_e in (1e-3, 0.5, 10.0)]
    position = getattr(iface, "sensing", "") == "position"  # free and rigid only
    for envs in [[sim.Environment.rigid()] * 2] if position else (walls, masses):
        steps = [linear_step(iface, env)[:4] for env in envs]
        stacked = tuple(np.repeat(np.stack(mats), H, axis=0) for mats in zip(*steps))
        plants = tuple(np.tile(a, (len(envs),) + (1,) * (a.ndim - 1)) for a in plant[:6])
        Phi, scale, reads_x = assemble(iface, envs[0], plants + plant[6:], delay, stacked)
        for p, env in enumerate(envs):
            P1, s1, r1 = assemble(iface, env, plant, delay)
            np.testing.assert_array_equal(Phi[p * H : (p + 1) * H], P1)
            np.testing.assert_array_equal(scale[p * H : (p + 1) * H], s1)
            assert list(reads_x[p * H : (p + 1) * H]) == [r1] * H

    # the batched grid search against the loop it replaced, written out here
    family = _family_for(iface, sim.TerminationFamily(n_mass=3, n_spring=3, n_damper=2))
    U = family._human_grid()
    h = [family.human(u) for u in U]
    for (z, r, uh, kind, ue), kind_ in zip(_grid_search(iface, family, delay, "exact"),
                                           family.environments):
        top = None
        for u_e in family._env_grid(kind_):
            env = family.env(kind_, u_e)
            poles = [sim.closed_loop_poles(iface, hh, env, delay) for hh in h]
            i = int(np.argmin([c.zeta for c in poles]))
            if top is None or poles[i].zeta < top[0]:
                top = (poles[i].zeta, poles[i].radius, U[i], u_e)
        assert kind == kind_
        assert (z, r) == top[:2]
        np.testing.assert_array_equal(uh, top[2])
        np.testing.assert_array_equal(ue, top[3])


def test_grid_interface_validates_every_value_and_the_shapes():
    from twoport.sampled.controllers import grid_interface

    imp = sim.ImpedanceInterface(0.1, 1.0, 1e-3, 9000.0, 10.0)
    with pytest.raises(ValueError, match="k_c"):
        grid_interface(imp, k_c=[1.0, -2.0], b_c=[1.0, 1.0])
    with pytest.raises(ValueError, match="b_c"):
        grid_interface(imp, k_c=[1.0, 2.0], b_c=[1.0, 0.0])
    with pytest.raises(ValueError, match="one length"):
        grid_interface(imp, k_c=[1.0, 2.0], b_c=[1.0])
    with pytest.raises(ValueError, match="non-empty"):
        grid_interface(imp, k_c=[], b_c=[])
    adm = sim.AdmittanceInterface(0.1, 1.0, 1e-3, 50.0, 800.0, 0.02, 40.0)
    with pytest.raises(ValueError, match="takes b_c"):
        grid_interface(adm, m_c=[1.0])
    assert grid_interface(imp, k_c=[5.0], b_c=[2.0]).k_c.tolist() == [5.0]
    assert imp.k_c == 9000.0  # the original is unchanged
