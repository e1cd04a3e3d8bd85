"""twoport.general: general devices, the design (12) on the unit circle, delay and encoder.

Three kinds of evidence.  (i) The benchmark device, given as a transfer
function and as a state space, reproduces the closed forms of
twoport.design to 1e-9 relative.  (ii) For a two-mass device with a
transmission resonance, the designs are checked against a brute-force scan
of (12) written here from the physics (the impedance of the two masses
and the cable, not the library's transfer function), on a dense grid.
(iii) Just outside the bound a passive operator and environment built by
conjugate matching destabilise the paper's model of the loop, whose
characteristic polynomial is written in this file; just inside, the
constructed terminations cannot.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

import twoport as tp
from twoport import general as g
from twoport.sampled import (
    AdmittanceInterface,
    Environment,
    Human,
    ImpedanceInterface,
    closed_loop_poles,
)

T0 = 1e-3
TWO_MASS = dict(m_1=0.06, b_1=0.5, m_2=0.04, b_2=0.5, k_t=1e4, b_t=0.05)
SENSING = [(0, "ideal"), (1, "ideal"), (0, "backward_difference"), (1, "backward_difference")]
REL = 1e-9


def rel(a, b):
    return abs(a - b) / abs(b)


def benchmark_forms(m, b):
    return [
        g.benchmark_device(m, b),
        g.admittance_ss([[-b / m]], [1 / m], [1.0], 0.0),
        g.as_device({"admittance": {"num": [2.0], "den": [2 * m, 2 * b]}}),
    ]


# ------------------------------------------------- (i) the benchmark's closed forms

CASES = [(0.1, 1.0, 1e-3), (2.0, 0.05, 1e-4), (1e-3, 30.0, 5e-3)]


@pytest.mark.parametrize("m,b,T", CASES)
def test_bound_12_equals_the_closed_form(m, b, T):
    w = tp.w_grid(T, 500)
    for dev in benchmark_forms(m, b):
        r = g.bound_12(dev, w, T)
        assert np.max(np.abs(r / tp.bound_12_closed_form(w, b, T) - 1)) < REL
        assert np.max(np.abs(g.re_Z_dI(dev, w, T) / b - 1)) < REL


@pytest.mark.parametrize("m,b,T", CASES)
def test_design_impedance_equals_the_benchmark(m, b, T):
    for dev in benchmark_forms(m, b):
        for b_c in np.array([0.3, 2.0, 8.0, 10.5, 12.0]) * b:
            d, ref = g.design_impedance(dev, T, b_c), tp.design_impedance(m, b, T, b_c)
            assert d.feasible == ref.feasible
            if ref.feasible:
                assert rel(d.k_c_max, ref.k_c_max) < REL
                assert abs(d.k_c_min - ref.k_c_min) <= REL * ref.k_c_max
                assert abs(d.worst_w - ref.worst_w) <= 1e-6 * math.pi / T


@pytest.mark.parametrize("m,b,T", CASES)
def test_max_stiffness_coupling_equals_the_closed_form(m, b, T):
    ref = tp.max_stiffness_coupling(m, b, T)
    for dev in benchmark_forms(m, b):
        d = g.max_stiffness_coupling(dev, T)
        assert d.feasible
        assert rel(d.k_c_max, ref.k_c_max) < REL
        assert rel(d.b_c, ref.b_c) < REL
        assert rel(d.k_c_min, ref.k_c_min) < REL
        assert rel(d.worst_w, ref.worst_w) < 1e-9


def test_check_impedance_equals_the_benchmark():
    m, b, T = 0.1, 1.0, 1e-3
    s = tp.max_stiffness_coupling(m, b, T)
    for k_c in (0.5 * s.k_c_max, s.k_c_max * (1 - 1e-6), 1.01 * s.k_c_max):
        ref = tp.check_impedance(m, b, T, k_c, s.b_c)
        for dev in benchmark_forms(m, b):
            r = g.check_impedance(dev, T, k_c, s.b_c)
            assert r.unconditionally_stable == ref.unconditionally_stable
            assert rel(r.ratio_min, ref.ratio_min) < 1e-9
            assert rel(r.eta_min, ref.eta_min) < 1e-9


def test_zero_damping_is_infeasible_with_a_reason():
    d = g.design_impedance(g.benchmark_device(0.1, 0.0), T0, 5.0)
    assert not d.feasible and "Re(Z_dI)" in d.reason
    assert not g.max_stiffness_coupling(g.benchmark_device(0.1, 0.0), T0).feasible
    d = g.design_impedance(g.benchmark_device(0.1, 1.0), T0, 0.0)
    assert not d.feasible and "b_c = 0" in d.reason


def test_exact_zoh_device_equals_the_sampled_package():
    m, b, T = 0.1, 1.0, 1e-3
    w = tp.w_grid(T, 200)
    for dev in benchmark_forms(m, b):
        y = g.Y_zoh(dev, w, T)
        assert np.max(np.abs(y / tp.sampled.device_response(w, m, b, T) - 1)) < 1e-12


def test_true_loop_equals_the_sampled_package_for_the_benchmark():
    m, b, T = 0.1, 1.0, 1e-3
    s = tp.max_stiffness_coupling(m, b, T)
    iface = ImpedanceInterface(m, b, T, s.k_c_max, s.b_c)
    dev = g.benchmark_device(m, b)
    envs = [Environment.rigid(), Environment.free(), Environment.wall(1e4), Environment.mass(0.1)]
    for human in (Human(), Human(0.3, 10.0, 2000.0), Human(0.0, 0.0, 1e5)):
        for env in envs:
            for delay in (0, 1):
                a = closed_loop_poles(iface, human, env, delay=delay).radius
                r = g.closed_loop_poles(dev, T, s.k_c_max, s.b_c, human, env, delay).radius
                assert abs(a - r) < 1e-12


def _zeta_away_from_0(poles):
    """The smallest damping ratio of the poles, those at z = 1 and near z = 0 aside (a pole that
    is 0 up to rounding has a damping ratio set by the rounding: anywhere in [0.99, 1])."""
    p = poles[(np.abs(poles - 1) > 1e-10) & (np.abs(poles) > 1e-9)]
    s = np.log(p)
    return float(np.min(-s.real / np.abs(s))) if len(p) else 1.0


def _same_poles(a, b, tol):
    """Every pole of ``a`` within ``tol`` of one of ``b`` and back (the two state bases differ)."""
    d = np.abs(a[:, None] - b[None, :])
    return d.min(axis=1).max() <= tol and d.min(axis=0).max() <= tol


@pytest.mark.parametrize("model", ["exact", "paper"])
def test_device_path_equals_the_m_b_path_to_1e_12(model):
    # the one loop of twoport.sampled: the benchmark as a general device (its state space, the
    # exact hold of plant.exact_zoh) against the mass-damper's own closed-form plant
    m, b, T = 0.1, 1.0, 1e-3
    s = tp.max_stiffness_coupling(m, b, T)
    humans = (Human(), Human(0.3, 10.0, 2000.0), Human(0.0, 0.0, 1e5), Human(1.0, 50.0, 0.0))
    envs = [Environment.rigid(), Environment.free(), Environment.wall(1e4, 3.0)]
    envs.append(Environment.mass(0.1))
    for dev in benchmark_forms(m, b)[:2]:
        pairs = []
        for velocity in ("ideal", "backward_difference"):
            pairs.append(
                (
                    ImpedanceInterface(m, b, T, s.k_c_max, s.b_c, velocity=velocity),
                    ImpedanceInterface(
                        None, None, T, s.k_c_max, s.b_c, velocity=velocity, device=dev
                    ),
                )
            )
            for m_c in (math.inf, 0.05):
                pairs.append(
                    (
                        AdmittanceInterface(m, b, T, 20.0, 500.0, m_c, 40.0, velocity),
                        AdmittanceInterface(None, None, T, 20.0, 500.0, m_c, 40.0, velocity, dev),
                    )
                )
        for a_if, d_if in pairs:
            assert d_if.m == pytest.approx(m, rel=1e-15) and d_if.b == pytest.approx(b, rel=1e-14)
            for human in humans:
                for env in envs:
                    for delay in (0, 1, 2):
                        a = closed_loop_poles(a_if, human, env, delay, model)
                        r = closed_loop_poles(d_if, human, env, delay, model)
                        assert abs(a.radius - r.radius) < 1e-12
                        assert abs(_zeta_away_from_0(a.poles) - _zeta_away_from_0(r.poles)) < 1e-12
                        if min(a.zeta, r.zeta) < 0.99:
                            assert abs(a.zeta - r.zeta) < 1e-12
                        assert a.n_equilibria == r.n_equilibria and a.stable == r.stable
                        assert _same_poles(a.poles, r.poles, 1e-12)


def _zoh_tf(A, B, C, T):
    """``(num, den)`` of the exact ZOH of ``(A, B, C)`` in z, from scipy.signal (the oracle)."""
    from scipy.signal import cont2discrete, ss2tf

    Ad, Bd, Cd, Dd, _ = cont2discrete((A, B, C, np.zeros((1, 1))), T, method="zoh")
    num, den = ss2tf(Ad, Bd, Cd, Dd)
    return np.trim_zeros(num[0], "f"), den


def _two_mass_physics(p, m_h=0.0, b_h=0.0, k_h=0.0):
    """Position and velocity of mass 1 per force pushing it, from the equations of motion written
    here (the hand's mass, damper and spring on mass 1), states ``[x_1, v_1, v_2, d]``."""
    m1, b1 = p["m_1"] + m_h, p["b_1"] + b_h
    m2, b2, kt, bt = p["m_2"], p["b_2"], p["k_t"], p["b_t"]
    A = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k_h / m1, -(b1 + bt) / m1, bt / m1, -kt / m1],
            [0.0, bt / m2, -(b2 + bt) / m2, kt / m2],
            [0.0, 1.0, -1.0, 0.0],
        ]
    )
    B = np.array([[0.0], [1.0 / m1], [0.0], [0.0]])
    return A, B


def _radius_of(char):
    """Largest root modulus of a characteristic polynomial, roots at z = 1 (equilibria) aside."""
    r = np.roots(char)
    r = r[np.abs(r - 1.0) > 1e-6]
    return float(np.max(np.abs(r)))


@pytest.mark.parametrize("delay", [0, 1, 2, 3])
@pytest.mark.parametrize("velocity", ["ideal", "backward_difference"])
@pytest.mark.parametrize("human", [(0.0, 0.0, 0.0), (0.3, 10.0, 2000.0)])
def test_device_loop_equals_the_characteristic_polynomial_of_the_physics(delay, velocity, human):
    # the impedance display of the two-mass device, rigid environment: the loop is
    # 1 + z^-delay P(z) F_v(z) Z_c(z) = 0 with P the exact ZOH (scipy) of the physics above,
    # Z_c = b_c + k_c T/(z - 1) of (8) and F_v = 1 or (z - 1)/(T z) on the position
    dev = g.two_mass_device(**TWO_MASS)
    A, B = _two_mass_physics(TWO_MASS, *human)
    out = np.array([[0.0, 1.0, 0.0, 0.0]] if velocity == "ideal" else [[1.0, 0.0, 0.0, 0.0]])
    num, den = _zoh_tf(A, B, out, T0)
    best = g.max_stiffness_coupling(dev, T0, delay, velocity)
    for k_c in (0.5 * best.k_c_max, 1.3 * best.k_c_max):
        b_c = best.b_c
        zc_num, zc_den = np.array([b_c, k_c * T0 - b_c]), np.array([1.0, -1.0])
        fv_num, fv_den = (
            (np.array([1.0]), np.array([1.0]))
            if velocity == "ideal"
            else (np.array([1.0, -1.0]), np.array([T0, 0.0]))
        )
        lag = np.concatenate([[1.0], np.zeros(delay)])
        char = np.polyadd(
            np.polymul(np.polymul(np.polymul(den, zc_den), fv_den), lag),
            np.polymul(np.polymul(num, zc_num), fv_num),
        )
        r = g.closed_loop_poles(
            dev, T0, k_c, b_c, Human(*human), Environment.rigid(), delay, velocity
        )
        assert r.radius == pytest.approx(_radius_of(char), rel=1e-9, abs=1e-9)


@pytest.mark.parametrize("delay", [0, 1])
def test_admittance_display_of_a_device_equals_the_physics(delay):
    # the PI loop (13) on the two-mass device's velocity, rigid environment, no hand: the
    # commanded velocity is 0, so the loop is 1 + z^-delay P_v(z) K_PI(z) = 0
    K_p, K_i = 20.0, 500.0
    A, B = _two_mass_physics(TWO_MASS)
    num, den = _zoh_tf(A, B, np.array([[0.0, 1.0, 0.0, 0.0]]), T0)
    pi_num, pi_den = np.array([K_p, K_i * T0 - K_p]), np.array([1.0, -1.0])
    lag = np.concatenate([[1.0], np.zeros(delay)])
    char = np.polyadd(np.polymul(np.polymul(den, pi_den), lag), np.polymul(num, pi_num))
    dev = g.two_mass_device(**TWO_MASS)
    iface = AdmittanceInterface(None, None, T0, K_p, K_i, math.inf, 10.0, device=dev)
    r = closed_loop_poles(iface, Human(), Environment.rigid(), delay)
    assert r.radius == pytest.approx(_radius_of(char), rel=1e-9)


def test_device_stability_limit_is_the_one_search():
    m, b, T = 0.1, 1.0, 1e-3
    s = tp.max_stiffness_coupling(m, b, T)
    family = tp.sampled.TerminationFamily(n_mass=3, n_spring=4, n_damper=2, refine=False)
    a = tp.sampled.max_stable_k_c(m, b, T, s.b_c, family=family, rtol=1e-7)
    r = tp.sampled.max_stable_k_c(
        None, None, T, s.b_c, family=family, rtol=1e-7, device=g.benchmark_device(m, b)
    )
    assert isinstance(r, tp.sampled.StableRange) and not r.reason and not a.reason
    assert r.value == pytest.approx(a.value, rel=1e-6)
    # just inside and just outside the limit, its worst termination is stable and unstable
    dev = g.benchmark_device(m, b)
    for f, stable in ((1 - 1e-5, True), (1 + 1e-5, False)):
        p = g.closed_loop_poles(dev, T, r.value * f, s.b_c, r.worst.human, r.worst.env)
        assert p.stable is stable
    # the general call is that search's value, on a finite set of terminations
    humans, envs = g.termination_grid()
    few = (humans[::9], envs[::3])
    k = g.max_stable_k_c(dev, T, s.b_c, terminations=few)
    ref = tp.sampled.max_stable_k_c(
        None, None, T, s.b_c, family=tp.sampled.TerminationSet(*few), device=dev
    )
    assert k == ref.value


def test_admittance_stability_limit_of_a_device_is_the_m_b_one():
    m, b, T = 0.1, 1.0, 1e-3
    family = tp.sampled.TerminationFamily(n_mass=2, n_spring=3, n_damper=2, refine=False)
    a = tp.sampled.min_stable_b_c(m, b, T, 20.0, 500.0, family=family, rtol=1e-7)
    r = tp.sampled.min_stable_b_c(
        None, None, T, 20.0, 500.0, family=family, rtol=1e-7, device=g.benchmark_device(m, b)
    )
    assert not a.reason and not r.reason
    assert r.value == pytest.approx(a.value, rel=1e-6)
    iface = AdmittanceInterface(
        None, None, T, 20.0, 500.0, math.inf, 1.0, device=g.benchmark_device(m, b)
    )
    for f, stable in ((1 + 1e-5, True), (1 - 1e-5, False)):
        p = closed_loop_poles(replace(iface, b_c=r.value * f), r.worst.human, r.worst.env)
        assert p.stable is stable


def test_worst_termination_of_a_set_is_the_least_damped_of_its_members():
    dev = g.two_mass_device(**TWO_MASS)
    best = g.max_stiffness_coupling(dev, T0)
    humans, envs = g.termination_grid()
    humans, envs = humans[::5], envs[::2]
    iface = g.device_interface(dev, T0, best.k_c_max, best.b_c)
    w = tp.sampled.worst_termination(iface, tp.sampled.TerminationSet(humans, envs))
    each = [(closed_loop_poles(iface, h, e).zeta, h, e) for e in envs for h in humans]
    z, h, e = min(each, key=lambda t: t[0])
    assert w.zeta == pytest.approx(z, abs=1e-12) and (w.human, w.env) == (h, e)
    r, h2, e2 = g.worst_radius(dev, T0, best.k_c_max, best.b_c, terminations=(humans, envs))
    assert (r, h2, e2) == (w.radius, w.human, w.env)


def test_device_interface_refusals_name_the_problem():
    dev = g.benchmark_device(0.1, 1.0)
    with pytest.raises(ValueError, match="either m and b or a device"):
        ImpedanceInterface(0.2, 1.0, T0, 1.0, 1.0, device=dev)
    with pytest.raises(ValueError, match="feedthrough"):
        ImpedanceInterface(None, None, T0, 1.0, 1.0, device=g.admittance_tf([1, 1], [1, 2]))
    with pytest.raises(ValueError, match="measured data"):
        f = np.geomspace(1, 1e3, 50)
        frd = g.admittance_frd(f, g.Y_continuous(dev, 2j * np.pi * f))
        ImpedanceInterface(None, None, T0, 1.0, 1.0, device=frd)
    with pytest.raises(ValueError, match="velocity"):
        ImpedanceInterface(0.1, 1.0, T0, 1.0, 1.0, velocity="forward")
    with pytest.raises(ValueError, match="sensing='position'"):
        ImpedanceInterface(0.1, 1.0, T0, 1.0, 1.0, "position", "backward_difference")
    with pytest.raises(ValueError, match="simulate_loop"):
        tp.sampled.simulate_loop(
            ImpedanceInterface(None, None, T0, 1.0, 1.0, device=dev),
            Human(),
            Environment.rigid(),
            0.01,
        )


# ------------------------------------------------------- (ii) the two-mass device


def Z_two_mass(s, m_1, b_1, m_2, b_2, k_t, b_t):
    """Driving-point impedance from the physics: mass 1 plus (cable in series with mass 2)."""
    cable = b_t + k_t / s
    mass2 = m_2 * s + b_2
    return m_1 * s + b_1 + cable * mass2 / (cable + mass2)


def brute_margin(w, T, k_c, b_c, delay=0, velocity="ideal", p=TWO_MASS):
    """Re(1/Z_cI) - RHS of (12) on the grid, from first principles."""
    z = np.exp(1j * w * T)
    Z_d = Z_two_mass((2 / T) * (z - 1) / (z + 1), **p)
    G = (z + 1) / (2 * z) * z ** (-delay)
    if velocity == "backward_difference":
        G = G * (z + 1) / (2 * z)
    Y_c = 1.0 / (b_c + k_c * T / (z - 1))
    return Y_c.real - (np.abs(G) - G.real) / (2 * Z_d.real)


W_DENSE = np.unique(
    np.concatenate([np.linspace(1e-4, 1 - 1e-7, 200001) * math.pi / T0, tp.w_grid(T0, 20000)])
)


def test_two_mass_device_matches_the_physics():
    dev = g.two_mass_device(**TWO_MASS)
    w = tp.w_grid(T0, 300)
    Z = Z_two_mass(1j * g.warped_frequency(w, T0), **TWO_MASS)
    assert np.max(np.abs(g.Z_dI(dev, w, T0) / Z - 1)) < 1e-10
    A, B, C, D = g.state_space(dev)
    num = np.poly(A - B @ C) - np.poly(A)
    tf = g.admittance_tf(num[1:], np.poly(A))
    assert np.max(np.abs(g.Z_dI(tf, w, T0) / Z - 1)) < 1e-9


@pytest.mark.parametrize("delay,velocity", SENSING)
def test_two_mass_designs_lie_on_the_bound(delay, velocity):
    dev = g.two_mass_device(**TWO_MASS)
    best = g.max_stiffness_coupling(dev, T0, delay, velocity)
    assert best.feasible
    designs = [best] + [
        g.design_impedance(dev, T0, f * best.b_c, delay, velocity) for f in (0.5, 1.5)
    ]
    for d in designs:
        if not d.feasible:
            continue
        inside = brute_margin(W_DENSE, T0, d.k_c_max * (1 - 1e-7), d.b_c, delay, velocity)
        outside = brute_margin(W_DENSE, T0, d.k_c_max * (1 + 1e-4), d.b_c, delay, velocity)
        assert inside.min() >= -1e-12 * np.abs(inside).max()
        assert outside.min() < 0
        if d.k_c_min > 0:
            assert (
                brute_margin(W_DENSE, T0, d.k_c_min * (1 - 1e-4), d.b_c, delay, velocity).min() < 0
            )
    # the stiffest: no other b_c admits a stiffer spring (a scan of b_c)
    for f in (0.9, 0.99, 1.01, 1.1):
        other = g.design_impedance(dev, T0, f * best.b_c, delay, velocity)
        assert not other.feasible or other.k_c_max <= best.k_c_max * (1 + 1e-9)


def test_delay_and_encoder_lower_the_stiffest_coupling_of_the_benchmark():
    dev = g.benchmark_device(0.1, 1.0)
    k = {s: g.max_stiffness_coupling(dev, T0, *s).k_c_max for s in SENSING}
    assert k[(1, "ideal")] < k[(0, "backward_difference")] < k[(0, "ideal")]
    assert k[(1, "backward_difference")] < k[(1, "ideal")]


# --------------------------------- (iii) destabilising passive terminations, paper's model

P = np.polynomial.polynomial


def tustin_poly(coeffs_desc, T, N):
    """sum c_i s^(deg-i) times (z + 1)^N with s = (2/T)(z - 1)/(z + 1), ascending in z."""
    deg = len(coeffs_desc) - 1
    out = np.zeros(N + 1)
    for i, c in enumerate(coeffs_desc):
        k = deg - i
        term = P.polymul(P.polypow([-2 / T, 2 / T], k), P.polypow([1.0, 1.0], N - k))
        out[: len(term)] += c * term
    return out


def msd_poly(m, b, k, T):
    """Tustin impedance of m s + b + k/s as (N, D) ascending in z (only the elements present)."""
    D = [1.0]
    if m:
        D = P.polymul(D, [1.0, 1.0])
    if k:
        D = P.polymul(D, [-1.0, 1.0])
    N = P.polymul([b], D)
    if m:
        N = P.polyadd(N, P.polymul([-2 * m / T, 2 * m / T], [-1.0, 1.0] if k else [1.0]))
    if k:
        N = P.polyadd(N, P.polymul([k * T / 2, k * T / 2], [1.0, 1.0] if m else [1.0]))
    return N, D


def paper_loop_radius(num, den, T, k_c, b_c, human, env, delay, velocity):
    """Largest closed-loop pole of (Z_h + Z_dI)(Z_c + Z_e) + G Z_c Z_e = 0 (paper's model),
    hidden modes on the circle at z = +-1 (common roots with the denominators) removed."""
    N = len(den) - 1
    NUM, DEN = tustin_poly(num, T, N), tustin_poly(den, T, N)  # Y_dI = NUM/DEN
    Nh, Dh = msd_poly(*human, T)
    Ne, De = msd_poly(*env, T)
    Nc, Dc = [k_c * T - b_c, b_c], [-1.0, 1.0]
    k = 2 if velocity == "backward_difference" else 1
    Ng = P.polypow([1.0, 1.0], k)
    Dg = P.polymul([2.0**k], P.polypow([0.0, 1.0], k + delay))
    A = P.polyadd(P.polymul(Nh, NUM), P.polymul(DEN, Dh))
    E = P.polyadd(P.polymul(Nc, De), P.polymul(Ne, Dc))
    Pz = P.polyadd(
        P.polymul(Dg, P.polymul(A, E)),
        P.polymul(Ng, P.polymul(Nc, P.polymul(Ne, P.polymul(NUM, Dh)))),
    )
    M = P.polymul(P.polymul(NUM, Dh), P.polymul(P.polymul(Dc, De), Dg))
    roots = list(P.polyroots(Pz))
    for r in P.polyroots(M):
        if abs(abs(r) - 1) < 1e-9:
            j = int(np.argmin([abs(x - r) for x in roots]))
            if abs(roots[j] - r) < 1e-5:
                roots.pop(j)
    return max(abs(x) for x in roots)


def conjugate_match(dev_p, T, k_c, b_c, delay, velocity):
    """At the frequency where (1) fails most: lossless environment minimising Re Z_in, operator
    -Z_in (a root on the circle) with its damping lowered by 1 %.  Returns (human, env) as (m, b, k)
    or None if Re Z_in >= 0 there."""
    dev = g.two_mass_device(**dev_p)
    w = tp.w_grid(T, 20000)
    tpv = g.interface_hybrid(dev, w, T, k_c, b_c, delay, velocity)
    ratio = tp.llewellyn_ratio(tpv.p)
    i = int(np.argmin(ratio))
    w0 = w[i]
    p = tpv.p[:, :, i]
    # Re Z_in = Re p11 - Re(p12 p21/(p22 + j beta)), minimised over beta (lossless Y_e = j beta)
    betas = np.concatenate([-np.geomspace(1e-6, 1e3, 4000)[::-1], np.geomspace(1e-6, 1e3, 4000)])
    Zin = p[0, 0] - p[0, 1] * p[1, 0] / (p[1, 1] + 1j * betas)
    j = int(np.argmin(Zin.real))
    if Zin.real[j] >= 0:
        return None, ratio[i]
    beta, Zi = betas[j], Zin[j]
    tx = math.tan(w0 * T / 2) * 2 / T  # Tustin: s = j tx
    Z_e = 1 / (1j * beta)
    env = (Z_e.imag / tx, 0.0, 0.0) if Z_e.imag > 0 else (0.0, 0.0, -Z_e.imag * tx)
    Zh = -Zi
    hm = (
        (Zh.imag / tx, 0.99 * Zh.real, 0.0) if Zh.imag > 0 else (0.0, 0.99 * Zh.real, -Zh.imag * tx)
    )
    return (hm, env), ratio[i]


@pytest.mark.parametrize("delay,velocity", SENSING)
def test_passive_terminations_destabilise_just_outside_the_bound(delay, velocity):
    dev = g.two_mass_device(**TWO_MASS)
    A, B, C, D = g.state_space(dev)
    den = np.poly(A)
    num = (np.poly(A - B @ C) - den)[1:]
    best = g.max_stiffness_coupling(dev, T0, delay, velocity)
    for factor, unstable in ((1.02, True), (0.98, False)):
        k_c = best.k_c_max * factor
        terms, ratio = conjugate_match(TWO_MASS, T0, k_c, best.b_c, delay, velocity)
        if not unstable:
            assert terms is None and ratio >= 1
            for human, env in [
                ((0.3, 10.0, 2000.0), (0.0, 0.0, 1e4)),
                ((0.0, 1.0, 1e5), (0.1, 0.0, 0.0)),
            ]:
                r = paper_loop_radius(num, den, T0, k_c, best.b_c, human, env, delay, velocity)
                assert r <= 1 + 1e-9
            continue
        assert terms is not None and ratio < 1
        human, env = terms
        r = paper_loop_radius(num, den, T0, k_c, best.b_c, human, env, delay, velocity)
        assert r > 1 + 1e-7, (r, human, env)


# ------------------------------------------------------ the admittance display (21)

ADM_CASES = [
    (0.1, 1.0, 1e-3, 20.0, 500.0),
    (0.1, 1.0, 1e-3, 5.0, 0.0),
    (2.0, 0.5, 1e-4, 100.0, 1e4),
]


@pytest.mark.parametrize("m,b,T,K_p,K_i", ADM_CASES)
def test_admittance_design_equals_the_benchmark(m, b, T, K_p, K_i):
    for dev in benchmark_forms(m, b):
        assert np.allclose(
            np.sort_complex(g.inner_loop_poles(dev, T, K_p, K_i)),
            np.sort_complex(tp.inner_loop_poles(m, b, T, K_p, K_i)),
            rtol=0,
            atol=1e-12,
        )
        for m_c in (math.inf, 0.05, 0.5):
            a, r = (
                tp.design_admittance(m, b, T, K_p, K_i, m_c),
                g.design_admittance(dev, T, K_p, K_i, m_c),
            )
            assert a.feasible == r.feasible and a.reason == r.reason
            if a.feasible:
                assert rel(r.b_c_min, a.b_c_min) < REL
                assert r.b_c_max == a.b_c_max or rel(r.b_c_max, a.b_c_max) < REL
            for b_c in (1.0, 30.0):
                c, d = (
                    tp.check_admittance(m, b, T, K_p, K_i, m_c, b_c),
                    g.check_admittance(dev, T, K_p, K_i, m_c, b_c),
                )
                assert c.unconditionally_stable == d.unconditionally_stable
                assert c.reason == d.reason and rel(d.eta_min, c.eta_min) < REL


def test_admittance_design_of_the_two_mass_device_is_the_physics():
    # (21) from first principles: Z_dA = Z_dI + K_PI ZOH with the physical two-mass impedance
    K_p, K_i = 20.0, 500.0
    dev = g.two_mass_device(**TWO_MASS)
    d = g.design_admittance(dev, T0, K_p, K_i, math.inf)
    assert d.feasible
    # on the unit circle in x = w T/2, without forming z + 1 (which rounds away the tiny real
    # parts near Nyquist): s = (2j/T) tan x, (z + 1)/(2 z) = cos x e^{-jx},
    # T/(z - 1) = T e^{-jx}/(2j sin x)
    x = 0.5 * W_DENSE * T0
    Z_d = Z_two_mass(2j / T0 * np.tan(x), **TWO_MASS)
    kz = np.cos(x) * np.exp(-1j * x) * (K_p + K_i * T0 * np.exp(-1j * x) / (2j * np.sin(x)))
    t = kz / (Z_d + kz)
    bound = (np.abs(t) - t.real) / (2 * (1 / (Z_d + kz)).real)
    assert np.all((1 / (Z_d + kz)).real > 0)
    # high-frequency limit: the handle feels m_1 and b_1 + b_t (the paper's Nyquist limit)
    nyq = 2 * TWO_MASS["m_1"] * (K_p - K_i * T0 / 2) / ((TWO_MASS["b_1"] + TWO_MASS["b_t"]) * T0)
    assert d.b_c_min == pytest.approx(max(bound.max(), nyq), rel=1e-6)
    assert d.b_c_min >= bound.max() * (1 - 1e-9)
    # and the interface it designs passes Llewellyn's test, just below it fails
    assert g.check_admittance(dev, T0, K_p, K_i, math.inf, 1.001 * d.b_c_min).unconditionally_stable
    assert not g.check_admittance(
        dev, T0, K_p, K_i, math.inf, 0.99 * d.b_c_min
    ).unconditionally_stable


def test_admittance_design_refuses_what_it_cannot_do():
    dev = g.two_mass_device(**TWO_MASS)
    f = np.geomspace(1, 1e3, 50)
    frd = g.admittance_frd(f, g.Y_continuous(dev, 2j * np.pi * f))
    assert "measured data" in g.design_admittance(frd, T0, 20.0, 500.0, math.inf).reason
    undamped = g.two_mass_device(**{**TWO_MASS, "b_1": 0.0, "b_t": 0.0})
    assert "high frequency" in g.design_admittance(undamped, T0, 20.0, 500.0, math.inf).reason
    assert "unstable" in g.design_admittance(dev, T0, 20.0, 1e5, math.inf).reason


@pytest.mark.parametrize("K_i", [0.0, 500.0, 1e5])
def test_inner_loop_poles_of_a_device_are_the_paper_models_loop(K_i):
    # two constructions: the polynomial of inner_loop_poles, and the sampled loop's state space
    # in the paper's model (Tustin device, hold (5)) with the PI loop against a rigid coupling
    dev = g.two_mass_device(**TWO_MASS)
    r = np.max(np.abs(g.inner_loop_poles(dev, T0, 20.0, K_i)))
    iface = AdmittanceInterface(None, None, T0, 20.0, K_i, math.inf, 10.0, device=dev)
    p = closed_loop_poles(iface, Human(), Environment.rigid(), model="paper")
    assert p.radius == pytest.approx(r, rel=1e-9)


# ------------------------------------------------------------------- the quantiser


def test_quantiser_is_an_input_not_a_change_of_the_loop():
    dev = g.two_mass_device(**TWO_MASS)
    best = g.max_stiffness_coupling(dev, T0, 1, "backward_difference")
    k_c = 0.8 * best.k_c_max
    human = Human(0.3, 10.0, 2000.0)
    Phi, E, names = g.closed_loop_matrix(
        dev, T0, k_c, best.b_c, human, Environment.rigid(), 1, "backward_difference"
    )
    assert g.closed_loop_poles(
        dev, T0, k_c, best.b_c, human, Environment.rigid(), 1, "backward_difference"
    ).stable
    t, x_lin, _ = g.simulate_quantised(dev, T0, k_c, best.b_c, 1e15, human, delay=1, n_steps=3000)
    t, x_q, F_q = g.simulate_quantised(dev, T0, k_c, best.b_c, 1e5, human, delay=1, n_steps=3000)
    # superposition: the deviation is the loop's response to an error of at most 1/(2 * 1e5) m
    ix = names.index("x")
    h, l1 = E.copy(), 0.0
    for _ in range(20000):
        l1 += abs(h[ix])
        h = Phi @ h
    assert np.max(np.abs(x_q - x_lin)) <= l1 * 0.5e-5 * (1 + 1e-9)
    assert np.all(np.isfinite(F_q))
    assert g.quantisation_force_bound(1e5, T0, k_c, best.b_c) == pytest.approx(
        (k_c + best.b_c / T0) / 1e5
    )


# ------------------------------------------------------------ measured data, inputs


def test_measured_data_round_trip_and_design(tmp_path):
    dev = g.two_mass_device(**TWO_MASS)
    f = np.geomspace(0.01, 5e4, 6000)
    A, B, C, D = g.state_space(dev)
    Y = g.Y_continuous(dev, 2j * np.pi * f)
    path = g.write_frd_csv(tmp_path / "d.csv", f, Y, header="test")
    frd = g.read_frd_csv(path)
    assert np.array_equal(frd.f_hz, f) and np.array_equal(frd.Y, Y)
    a, b = g.max_stiffness_coupling(frd, T0), g.max_stiffness_coupling(dev, T0)
    assert rel(a.k_c_max, b.k_c_max) < 2e-3 and rel(a.b_c, b.b_c) < 2e-2
    with pytest.raises(ValueError, match="measured band"):
        g.Z_dI(frd, [1e-6], T0)


def test_python_control_objects_are_accepted():
    control = pytest.importorskip("control")
    m, b = 0.1, 1.0
    ref = tp.max_stiffness_coupling(m, b, T0)
    for sys in (control.tf([1.0], [m, b]), control.ss([[-b / m]], [[1 / m]], [[1.0]], [[0.0]])):
        assert rel(g.max_stiffness_coupling(sys, T0).k_c_max, ref.k_c_max) < REL
    with pytest.raises(ValueError, match="continuous-time"):
        g.as_device(control.tf([1.0], [m, b], 0.001))


@pytest.mark.parametrize(
    "spec,field",
    [
        ({"admittance": {"num": [1.0]}}, "admittance.den"),
        ({"admittance": {"num": [1.0, 2.0, 3.0], "den": [1.0, 1.0]}}, "proper"),
        ({"admittance": {"num": [1.0], "den": ["a"]}}, "den"),
        ({"state_space": {"A": [[0, 1]], "B": [1], "C": [1]}}, "A must be a square"),
        ({"frd": {"f_hz": [2.0, 1.0], "re": [1, 1], "im": [0, 0]}}, "f_hz"),
        ({"bogus": 1}, "exactly one of"),
        ({"admittance": {"num": [0.0], "den": [1.0, 1.0]}}, "num"),
    ],
)
def test_bad_device_specs_name_the_field(spec, field):
    with pytest.raises(ValueError, match=field):
        g.as_device(spec)


def test_bad_sensing_arguments():
    dev = g.benchmark_device(0.1, 1.0)
    with pytest.raises(ValueError, match="delay"):
        g.design_impedance(dev, T0, 1.0, delay=-1)
    with pytest.raises(ValueError, match="velocity"):
        g.design_impedance(dev, T0, 1.0, velocity="forward")


def test_shipped_measurement_is_what_its_script_writes(tmp_path):
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "book" / "data"
    spec = importlib.util.spec_from_file_location("make_two_mass", root / "make_two_mass.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = mod.write(tmp_path / "two_mass.csv")
    assert out.read_bytes() == (root / "two_mass.csv").read_bytes()
    dev = g.read_frd_csv(root / "two_mass.csv")
    ref = g.max_stiffness_coupling(g.two_mass_device(**mod.PARAMS), T0)
    assert rel(g.max_stiffness_coupling(dev, T0).k_c_max, ref.k_c_max) < 1e-2
