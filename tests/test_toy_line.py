"""Tests of twoport.toy.line, the push along one line: the bound's couplings, the exact contact
poles, the limits.

Oracles: the closed form (12) of erratum E4's derivation, Jury's test on the exact zero-order-hold
map of a
released device (sympy), the roots of that 2x2 map, and the exact loop of twoport.sampled.
"""

from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

import twoport as tp
from twoport import sampled as sim
from twoport import toy

M_, B_, T_ = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
STIFF = tp.max_stiffness_coupling(M_, B_, T_)


def test_couplings_at_fractions_and_verdicts():
    """k_c = fraction * k_c,max; verdicts cross-checked with the closed form of (12):
    a^2 u(1-u) + K^2 u^3/(1+u) <= 2 b a on u in (0, 1), a = b_c - K, K = k_c T/2."""
    cs = toy.couplings_at_fractions(M_, B_, T_, (0.5, 0.8, 1.0, 2.0, 4.0))
    u = np.linspace(0, 1, 20001)[1:-1]
    for c in cs:
        assert c.k_c == pytest.approx(c.fraction * STIFF.k_c_max, rel=1e-15)
        K = c.k_c * T_ / 2
        a = c.b_c - K
        ok = a > 0 and bool(
            np.all(a * a * u * (1 - u) + K * K * u**3 / (1 + u) <= 2 * B_ * a * (1 + 1e-9))
        )
        assert c.unconditionally_stable == ok, c
    assert [c.unconditionally_stable for c in cs] == [False, True, True, False, False]


def _released(m, b, T, k_c, b_c):
    return sim.closed_loop_poles(
        sim.ImpedanceInterface(m, b, T, k_c, b_c), sim.Human(), sim.Environment.rigid()
    )


def test_released_hand_jury_symbolic_both_conditions():
    """Exact ZOH map of m dv/dt = -b v - F: v+ = a v - g F, a = exp(-bT/m), g = (1-a)/b; F = b_c v +
    k_c delta,
    delta+ = delta + T v.  Jury: a0 < 1 <=> k_c < (b + b_c)/T, and P(-1) > 0 <=> b_c - k_c T/2 <
    b coth(bT/2m)."""
    a, g, bc, kc, T, b = sp.symbols("a g b_c k_c T b", positive=True)
    z = sp.symbols("z")
    P = sp.Poly(sp.Matrix([[a - g * bc, -g * kc], [T, 1]]).charpoly(z).as_expr(), z)
    k_lim = sp.solve(sp.Eq(P.coeff_monomial(1), 1), kc)[0]
    assert sp.simplify(k_lim.subs(g, (1 - a) / b) - (b + bc) / T) == 0
    Pm1 = sp.expand(P.as_expr().subs(z, -1).subs(g, (1 - a) / b))
    # P(-1) > 0  <=>  b_c - k_c T/2 < b (1 + a)/(1 - a) = b coth(bT/2m)
    assert sp.simplify(Pm1 * b / (2 * (1 - a)) - (b * (1 + a) / (1 - a) - bc + kc * T / 2)) == 0
    lim = (B_ + STIFF.b_c) / T_
    assert toy.released_hand_rigid_limit(M_, B_, T_, STIFF.b_c) == pytest.approx(lim, rel=1e-14)
    assert toy.instability_threshold(
        toy.Scenario(k_c=STIFF.k_c_max, b_c=STIFF.b_c, m_h=0, b_h=0, k_h=0),
        0.5 * lim,
        2 * lim,
        rel_tol=1e-9,
        method="poles",
    ) == pytest.approx(lim, rel=1e-7)


def test_whatever_the_mass_fails_for_a_light_damped_device():
    """The chapter's old claim 'k_c < (b + b_c)/T whatever the mass' omits the second condition: at
    m = 0.05 kg,
    b = 20 N s/m, T = 5 ms the bound's stiffest coupling, below (b + b_c)/T, has a pole of radius
    8.07 with no grip
    at all, because b_c - k_c T/2 exceeds b coth(bT/2m)."""
    m, b, T = 0.05, 20.0, 5e-3
    best = tp.max_stiffness_coupling(m, b, T)
    assert best.k_c_max < (b + best.b_c) / T
    r = _released(m, b, T, best.k_c_max, best.b_c).radius
    assert r == pytest.approx(8.07, abs=0.005)
    assert best.b_c - best.k_c_max * T / 2 > b / np.tanh(b * T / (2 * m))
    with pytest.raises(ValueError, match="b_c"):
        toy.released_hand_rigid_limit(m, b, T, best.b_c)


def test_contact_poles_released_closed_form():
    """Released hand (with a hand mass), rigid wall: the exact poles are the roots of the 2x2 map

    derived by hand.
    """
    s = toy.Scenario(k_c=0.9 * STIFF.k_c_max, b_c=STIFF.b_c, m_h=0.05, b_h=0.0, k_h=0.0)
    Mt = s.mass
    a = np.exp(-B_ * T_ / Mt)
    g = (1 - a) / B_
    roots = np.roots([1.0, -(1 + a - g * s.b_c), a - g * s.b_c + g * s.k_c * T_])
    assert toy.contact_poles(s).radius == pytest.approx(np.max(np.abs(roots)), rel=1e-12)


def test_threshold_simulation_and_poles_agree():
    """The firm grip on a rigid wall: the engine's bisection (growth-rate sign of kicked contact
    runs) and the exact
    poles' bisection find the same k_c within 1 %."""
    g = toy.GRIPS["firm"]
    s = toy.Scenario(k_c=STIFF.k_c_max, b_c=STIFF.b_c, m_h=g.m_h, b_h=g.b_h, k_h=g.k_h)
    K = STIFF.k_c_max
    k_exact = toy.instability_threshold(s, K, 3 * K, rel_tol=1e-6, method="poles")
    k_sim = toy.instability_threshold(s, K, 3 * K, rel_tol=5e-3, method="simulation", duration=0.3)
    assert k_sim == pytest.approx(k_exact, rel=0.01)


def test_expected_contact_stiffness():
    assert toy.expected_contact_stiffness(1000.0) == 1000.0
    assert toy.expected_contact_stiffness(1000.0, 1000.0) == pytest.approx(500.0)
    assert toy.expected_contact_stiffness(1000.0, np.inf, 1e-3, 0.1) == pytest.approx(
        1 / (1e-3 - 1e-6 / 1.2)
    )


def test_function_validation():
    s = toy.Scenario()
    with pytest.raises(ValueError, match="fraction"):
        toy.couplings_at_fractions(M_, B_, T_, (-1.0,))
    with pytest.raises(ValueError, match="no coupling"):
        toy.couplings_at_fractions(M_, 0.0, T_)
    with pytest.raises(ValueError, match="k_lo"):
        toy.instability_threshold(s, 2e4, 1e4)
    with pytest.raises(ValueError, match="method"):
        toy.instability_threshold(s, 1e3, 1e4, method="guess")
    with pytest.raises(ValueError, match="display"):
        toy.contact_poles(toy.Scenario(display="admittance"))
    with pytest.raises(ValueError, match="k_c"):
        toy.expected_contact_stiffness(0.0)
    with pytest.raises(ValueError, match="push_force"):
        toy.contact_run(s, push_force=0.0)


def test_exact_environment_is_the_walls_model_in_the_exact_loop():
    """Rigid -> Environment.rigid; penalty (k_w, b_w) -> the trapezoidal wall with
    B_e = b_w - k_w T/2, whose impedance at z equals the toy's rectangular-rule wall
    b_w + k_w T/(z - 1), for a passive wall and for an active one (b_w < k_w T/2) alike: the
    analysis is of the wall that is simulated."""
    rigid = toy.exact_environment(toy.Scenario(environment="rigid"))
    assert rigid.kind == "rigid"
    z = np.exp(1j * np.linspace(0.1, 3.0, 7))
    for b_w in (9.0, 1.0):
        s = toy.Scenario(environment="penalty", k_w=8000.0, b_w=b_w)
        env = toy.exact_environment(s)
        trapezoid = env.B_e + env.K_e * (s.T / 2) * (z + 1) / (z - 1)
        rectangular = s.b_w + s.k_w * s.T / (z - 1)
        np.testing.assert_allclose(trapezoid, rectangular, rtol=1e-12)
        assert toy.wall_is_active(s) is (b_w < 4.0)


def _wall_power_at_nyquist(k_w, b_w, T, n=1000):
    """The average power (W) the penalty wall absorbs from a penetration velocity alternating +-1
    m/s every sample, computed from its difference equation (F = k_w q + b_w v, q += T v):
    negative is an active wall.  By hand: b_w - k_w T/2."""
    q, work = 0.0, 0.0
    for k in range(n):
        v = (-1.0) ** k
        work += (k_w * q + b_w * v) * v * T
        q += T * v
    return work / (n * T)


@pytest.mark.parametrize("k_w, b_w", [(2e4, 20.0), (76.3e3, 20.0), (4e4, 20.0), (8366.0, 4.0)])
def test_wall_is_active_where_its_difference_equation_generates(k_w, b_w):
    """Issue 24: one wall model.  A wall is active exactly where its own difference equation,
    driven at the Nyquist rate, returns energy (the by-hand passivity of b_w + k_w T/(z - 1))."""
    s = toy.Scenario(environment="penalty", k_w=k_w, b_w=b_w)
    power = _wall_power_at_nyquist(k_w, b_w, s.T)
    assert power == pytest.approx(b_w - k_w * s.T / 2, rel=1e-9, abs=1e-9)
    assert toy.wall_is_active(s) is bool(power < 0)


def test_the_issues_active_wall_reads_active_and_unstable_as_simulated():
    """Issue 24: the window's case (the bound's coupling, firm grip, penalty wall k_w = 76.3 kN/m,
    b_w = 20 N s/m) is an active wall; the exact verdict is for that wall, and agrees with the
    engine, where the actuator bangs between its limits (it used to read 'stable (|z| = 0.98634)',
    the verdict of a passive wall put in its place)."""
    s = toy.push_scenario("impedance", "firm", "penalty", k_w=76.3e3, b_w=20.0)
    assert toy.wall_is_active(s)
    lv = toy.library_verdict(s)
    assert lv.active_wall
    passive = toy.library_verdict(replace(s, b_w=s.k_w * s.T / 2))
    assert passive.exact and abs(max(passive.contact_radius, passive.free_radius) - 0.98634) < 1e-5
    tr = toy.run(s)
    assert not tr.stable
    assert lv.exact is False and lv.contact_radius > 1
