"""Tests of twoport.toy, the pymunk toy (device + hand in pymunk, the coupling (8) at period T).

Every expected value is derived independently of the toy's code: the
invariant of pymunk's semi-implicit Euler (sympy), Jury's test on the exact
zero-order-hold map of a released device (sympy), static force balance, the
closed form of (12) in u = cos(w T/2) (erratum E9), the zero of the library's Z_cI, and the exact
(matrix exponential) discretisation against pymunk's fine substeps.
"""
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

import twoport as tp
from twoport import toy

M_, B_, T_ = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
STIFF = tp.max_stiffness_coupling(M_, B_, T_)


def _cfg(fraction=1.0, **kw):
    params = dict(m=M_, b=B_, T=T_)
    params.update(kw)
    return toy.ToyConfig(k_c=fraction * STIFF.k_c_max, b_c=STIFF.b_c, **params)


# ------------------------------------------------------------------ pymunk physics

def test_symplectic_euler_invariant_symbolic():
    """x' = x + h v, v' = v - h w^2 x' (pymunk: positions first, then the spring impulse) keeps
    Q = v^2 + w^2 x^2 + h w^2 x v exactly -- derived here with sympy, used below."""
    x, v, h, w = sp.symbols("x v h w", real=True)
    x1 = x + h * v
    v1 = v - h * w**2 * x1
    Q = lambda a, c: c**2 + w**2 * a**2 + h * w**2 * a * c  # noqa: E731
    assert sp.expand(Q(x1, v1) - Q(x, v)) == 0


def test_free_device_and_hand_spring_conserve_energy():
    """No control force (free space), no damping: device + grip spring is a lossless oscillator.

    pymunk integrates it with semi-implicit Euler, so the energy E = M v^2/2 + k_h x^2/2 is not
    constant: it oscillates within |E/E0 - 1| <= (w h/2)/(1 - w h/2) (w = sqrt(k_h/M), h the substep;
    from |x v| <= (w x^2 + v^2/w)/2 and the invariant above, starting at x = 0).  Here w h ~ 1.4e-3.
    The modified energy Q M/2 = E + (h k_h/2) x v is conserved to rounding: no secular drift.
    """
    cfg = _cfg(environment="none", b=0.0, b_h=0.0, k_h=300.0, hand_speed=0.0, v0=0.1, duration=2.0)
    r = toy.simulate_push(cfg)
    assert np.all(r.F_coupling == 0.0)
    M, k = cfg.m + cfg.m_h, cfg.k_h
    h = cfg.T / cfg.substeps
    wh = np.sqrt(k / M) * h
    x = r.x_device - r.x_hand
    E = 0.5 * M * r.v_device**2 + 0.5 * k * x**2
    Q = E + 0.5 * h * k * x * r.v_device
    assert np.max(np.abs(Q / Q[0] - 1.0)) < 1e-10
    dev = np.max(np.abs(E / E[0] - 1.0))
    assert dev <= (wh / 2) / (1 - wh / 2) * (1 + 1e-9)
    assert dev > 0.5 * wh / 2  # the bound is attained: the deviation is the integrator's, not noise
    # the device really oscillates: x crosses zero about 2 * duration * w/(2 pi) times
    crossings = np.count_nonzero(np.diff(np.sign(x[1:])) != 0)
    expected = 2 * cfg.duration * np.sqrt(k / M) / (2 * np.pi)
    assert abs(crossings - expected) <= 2


def test_released_device_decays_with_its_damping():
    """No grip, no coupling force: v(t) = v0 exp(-b t/m), with pymunk's explicit substep damping
    (1 - b h/m)^N per period, i.e. exp(-b t/m) to O(h)."""
    cfg = _cfg(environment="none", k_h=0.0, b_h=0.0, hand_speed=0.0, v0=0.2, duration=0.3)
    r = toy.simulate_push(cfg)
    h = cfg.T / cfg.substeps
    np.testing.assert_allclose(r.v_device, 0.2 * (1 - cfg.b * h / cfg.m) ** (cfg.substeps * np.arange(len(r.t))),
                               rtol=1e-12)
    np.testing.assert_allclose(r.v_device, 0.2 * np.exp(-cfg.b * r.t / cfg.m), rtol=2e-3)


# --------------------------------------------------------------------- the coupling (8)

def test_free_proxy_follows_the_zero_of_Z_cI():
    """In free space the massless proxy makes F_c = 0, so the stretch obeys Z_cI(z) delta = 0:
    delta[k] = delta[0] z0^k with z0 = 1 - k_c T/b_c, the zero of (8) (checked on tp.Z_cI)."""
    cfg = _cfg(0.6, environment="none", proxy0=-2e-3, hand_speed=0.0, duration=0.02)
    z0 = 1 - cfg.k_c * cfg.T / cfg.b_c
    assert abs(tp.Z_cI(np.array([z0 + 0j]), cfg.k_c, cfg.b_c, cfg.T)[0]) < 1e-9 * cfg.b_c
    r = toy.simulate_push(cfg)
    k = np.arange(len(r.t))
    np.testing.assert_allclose(r.delta, 2e-3 * z0**k, rtol=1e-9, atol=1e-18)


def test_couplings_at_fractions_and_verdicts():
    """k_c = fraction * (the library's k_c,max); verdicts cross-checked with the closed form of (12) (erratum E9):
    a^2 u(1-u) + K^2 u^3/(1+u) <= 2 b a on u in (0, 1), a = b_c - K, K = k_c T/2."""
    cs = toy.couplings_at_fractions(M_, B_, T_, (0.5, 0.8, 1.0, 2.0, 4.0))
    u = np.linspace(0, 1, 20001)[1:-1]
    for c in cs:
        assert c.k_c == pytest.approx(c.fraction * STIFF.k_c_max, rel=1e-15)
        assert c.b_c == STIFF.b_c
        K = c.k_c * T_ / 2
        a = c.b_c - K
        ok = a > 0 and bool(np.all(a * a * u * (1 - u) + K * K * u**3 / (1 + u) <= 2 * B_ * a * (1 + 1e-9)))
        assert c.unconditionally_stable == ok, c
    assert [c.unconditionally_stable for c in cs] == [False, True, True, False, False]
    # with b_c below 8 b the interval starts at 0 and half the upper end is admissible
    half = toy.couplings_at_fractions(M_, B_, T_, (0.5,), b_c=5.0)[0]
    assert half.unconditionally_stable and half.k_c_bound == pytest.approx(tp.design_impedance(M_, B_, T_, 5.0).k_c_max)


# --------------------------------------------------------------------- contact

def _contact_start(r):
    return r.t[np.argmax(r.contact)]


@pytest.mark.parametrize("fraction", [0.8, 1.0])
def test_inside_bound_rigid_contact_settles(fraction):
    """Inside the bound (check_impedance: stable) the push into a rigid wall rings down and settles."""
    cfg = _cfg(fraction)
    assert tp.check_impedance(cfg.m, cfg.b, cfg.T, cfg.k_c, cfg.b_c).unconditionally_stable
    r = toy.simulate_push(cfg)
    assert not r.diverged
    t0 = _contact_start(r)
    assert 0.15 < t0 < 0.25  # the rest point reaches the wall at 0.2 s; the device lags a little
    early = r.amplitude(t0, t0 + 0.05, "F_coupling")
    late = r.amplitude(0.9, None, "F_coupling")
    assert early > 1.0  # a real impact transient (N)
    assert late < 1e-6 * early
    assert np.all(r.contact[r.t > 0.5])  # contact is never lost after the transient
    # bilateral (linear) contact: decaying, at the rate of the exact sampled-data poles
    g = toy.contact_growth_rate(cfg)
    g_exact = np.log(np.abs(toy.contact_loop_poles(cfg)[0])) / cfg.T
    assert g < 0
    assert g == pytest.approx(g_exact, rel=0.03)


@pytest.mark.parametrize("fraction", [2.0, 4.0])
def test_far_outside_bound_grows(fraction):
    """Far outside the bound (check_impedance: not stable) the contact oscillation grows:
    it grows until contact is lost (chatter, the controller generating energy) or diverges."""
    cfg = _cfg(fraction, max_excursion=0.05)
    assert not tp.check_impedance(cfg.m, cfg.b, cfg.T, cfg.k_c, cfg.b_c).unconditionally_stable
    r = toy.simulate_push(cfg)
    t0 = _contact_start(r)
    if fraction == 4.0:
        # Re Z_cI = b_c - k_c T/2 < 0: the coupling's own pole 1 - k_c T/b_c is outside the unit circle
        assert cfg.b_c - cfg.k_c * cfg.T / 2 < 0
        assert r.diverged and r.t[-1] < t0 + 0.1
        return
    assert not r.diverged
    first = r.amplitude(t0, t0 + 0.05)
    last = r.amplitude(r.t[-1] - 0.1)
    assert last > 1.2 * first
    assert r.E_port[-1] < -10 * np.max(r.E_port[r.t < t0 + 0.05])  # net energy out of the controller
    assert 0.1 < np.mean(r.contact[r.t > 0.8]) < 0.9  # bouncing on and off the wall
    # bilateral contact grows at the exact poles' rate (pymunk against the matrix exponential)
    g = toy.contact_growth_rate(cfg, duration=0.2)
    g_exact = np.log(np.abs(toy.contact_loop_poles(cfg)[0])) / cfg.T
    assert g > 0 and g == pytest.approx(g_exact, rel=0.05)


def test_released_hand_limit_jury_symbolic():
    """Independent derivation of the toy's limit with a released hand and a rigid wall.

    Exact ZOH map of m dv/dt = -b v - F:  v+ = a v - g F, a = exp(-bT/m), g = (1-a)/b;
    F = b_c v + k_c delta, delta+ = delta + T v.  Jury: a0 < 1 <=> k_c < (b + b_c)/T.
    """
    a, g, bc, kc, T, b = sp.symbols("a g b_c k_c T b", positive=True)
    A = sp.Matrix([[a - g * bc, -g * kc], [T, 1]])
    z = sp.symbols("z")
    p = sp.Poly(A.charpoly(z).as_expr(), z)
    a0 = p.coeff_monomial(1)
    k_lim = sp.solve(sp.Eq(a0, 1), kc)[0]
    assert sp.simplify(k_lim.subs(g, (1 - a) / b) - (b + bc) / T) == 0
    lim = (B_ + STIFF.b_c) / T_
    assert toy.released_hand_rigid_limit(M_, B_, T_, STIFF.b_c) == pytest.approx(lim, rel=1e-14)
    assert toy.released_hand_rigid_limit(0.7, B_, T_, STIFF.b_c) == pytest.approx(lim, rel=1e-14)  # any mass


def test_released_hand_threshold_by_bisection():
    """pymunk bisection (growth-rate sign) and exact-pole bisection both find (b + b_c)/T."""
    cfg = _cfg(1.0, k_h=0.0, b_h=0.0)
    lim = (B_ + STIFF.b_c) / T_
    k_poles = toy.instability_threshold(cfg, 0.5 * lim, 2 * lim, rel_tol=1e-9, method="poles")
    assert k_poles == pytest.approx(lim, rel=1e-7)
    k_sim = toy.instability_threshold(cfg, 0.5 * lim, 2 * lim, rel_tol=2e-3, method="simulation")
    assert k_sim == pytest.approx(lim, rel=5e-3)
    # the bound (12) sits below this limit: conservative for this termination
    assert STIFF.k_c_max < 0.85 * lim


def test_stiff_undamped_grip_against_lossy_wall_poles_and_pymunk_agree():
    """A termination the bound does not cover in the true loop: an undamped stiff grip pressing the device
    into a barely lossy penalty wall (both passive: b_w > k_w T/2).  The exact poles and pymunk agree on a
    weakly growing oscillation at the bound's own k_c,max although check_impedance passes it."""
    cfg = _cfg(1.0, k_h=5e5, b_h=0.0, environment="penalty", k_w=2.5e4, b_w=1.1 * 2.5e4 * T_ / 2)
    assert cfg.b_w > cfg.k_w * cfg.T / 2
    assert tp.check_impedance(cfg.m, cfg.b, cfg.T, cfg.k_c, cfg.b_c).unconditionally_stable
    g_exact = np.log(np.abs(toy.contact_loop_poles(cfg)[0])) / cfg.T
    g_sim = toy.contact_growth_rate(cfg, duration=2.0)
    assert g_exact > 0.3
    assert g_sim == pytest.approx(g_exact, rel=0.05)
    # a little hand damping removes it
    damped = replace(cfg, b_h=0.3)
    assert np.abs(toy.contact_loop_poles(damped)[0]) < 1


def test_contact_loop_poles_rigid_released_closed_form():
    """Released hand, rigid wall: contact_loop_poles equals the roots of the 2x2 map derived by hand."""
    cfg = _cfg(0.9, k_h=0.0, b_h=0.0, m_h=0.05)
    Mt = cfg.m + cfg.m_h
    a = np.exp(-cfg.b * cfg.T / Mt)
    g = (1 - a) / cfg.b
    roots = np.roots([1.0, -(1 + a - g * cfg.b_c), a - g * cfg.b_c + g * cfg.k_c * cfg.T])
    got = toy.contact_loop_poles(cfg)
    np.testing.assert_allclose(np.sort_complex(got), np.sort_complex(roots), rtol=1e-12)


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
def test_static_stiffness_force_push(environment):
    """A constant force F0 (no grip): at rest the coupling force balances F0 exactly and the device sinks
    F0 (1/k_c + 1/k_w) into the wall -- k_c in series with the wall."""
    F0 = 2.0
    cfg = _cfg(0.8, environment=environment, k_h=0.0, b_h=0.0, hand_force=F0, hand_speed=0.0, x0=0.009,
               duration=1.5)
    r = toy.simulate_push(cfg)
    assert r.amplitude(1.3) < 1e-9  # settled (m)
    assert r.F_coupling[-1] == pytest.approx(F0, rel=1e-6)
    k_series = 1.0 / (1.0 / cfg.k_c + (1.0 / cfg.k_w if environment == "penalty" else 0.0))
    assert r.rendered_stiffness(1.3) == pytest.approx(k_series, rel=1e-4)
    kw = cfg.k_w if environment == "penalty" else np.inf
    assert toy.expected_contact_stiffness(cfg.k_c, kw) == pytest.approx(k_series, rel=1e-14)


@pytest.mark.parametrize("environment", ["rigid", "penalty"])
def test_static_stiffness_grip_push(environment):
    """The default push through the grip spring.  At rest the pymunk spring's force k_h (r - x_d) equals the
    coupling force.  The stiffness is k_c in series with the wall within 1 %; the remaining difference is the
    rectangular rule's overshoot T^2 dF/(12 M) of sum T v[k] while the grip force ramps up (derived in
    expected_contact_stiffness's docstring; the toy's delta array shows it), which accounts for it to 1e-4."""
    cfg = _cfg(1.0, environment=environment)
    r = toy.simulate_push(cfg)
    F = r.F_coupling[-1]
    assert F == pytest.approx(cfg.k_h * (r.x_hand[-1] - r.x_device[-1]), rel=1e-5)
    inv_w = 1.0 / cfg.k_w if environment == "penalty" else 0.0
    k_series = 1.0 / (1.0 / cfg.k_c + inv_w)
    k = r.rendered_stiffness(0.8)
    assert k == pytest.approx(k_series, rel=1e-2)
    Mt = cfg.m + cfg.m_h
    assert k == pytest.approx(1.0 / (1.0 / cfg.k_c + inv_w - cfg.T**2 / (12 * Mt)), rel=1e-4)
    drift = (r.x_proxy[-1] + r.delta[-1]) - r.x_device[-1]  # controller's integral minus true position
    assert drift == pytest.approx(cfg.T**2 * F / (12 * Mt), rel=2e-2)
    kw = cfg.k_w if environment == "penalty" else np.inf
    assert toy.expected_contact_stiffness(cfg.k_c, kw, cfg.T, Mt) == pytest.approx(k, rel=1e-4)


def test_port_energy_is_work_of_the_held_force():
    """E_port[k] = sum_j F_c[j] (x_d[j+1] - x_d[j]) (the hold makes it exact): a cumulative sum check."""
    r = toy.simulate_push(_cfg(1.0, duration=0.4))
    np.testing.assert_allclose(r.E_port[1:], np.cumsum(r.F_coupling[:-1] * np.diff(r.x_device)), rtol=1e-12, atol=1e-18)


def test_unilateral_rigid_wall_never_pulls_and_proxy_never_enters():
    r = toy.simulate_push(_cfg(2.0))
    assert np.all(r.F_coupling >= 0)
    assert np.all(r.x_proxy <= r.config.wall_x + 1e-15)
    assert np.all(r.F_coupling[~r.contact] == 0)


# --------------------------------------------------------------------- determinism, validation

def test_deterministic():
    a = toy.simulate_push(_cfg(2.0, duration=0.5))
    b = toy.simulate_push(_cfg(2.0, duration=0.5))
    for name in ("t", "x_device", "v_device", "x_proxy", "x_hand", "F_coupling", "E_port", "delta", "contact"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.diverged == b.diverged


def test_defaults_follow_x0():
    """hand_x0 and proxy0 default to x0, also after dataclasses.replace; m, b, T default to tp.defaults."""
    cfg = toy.ToyConfig(k_c=1000.0, b_c=10.0)
    assert (cfg.m, cfg.b, cfg.T) == (M_, B_, T_)
    moved = replace(cfg, x0=0.004)
    assert moved.hand_start == 0.004 and moved.proxy_start == 0.004
    r = toy.simulate_push(replace(moved, duration=0.01))
    assert r.x_device[0] == 0.004 and r.x_proxy[0] == 0.004 and r.x_hand[0] == 0.004


def test_build_space_scene():
    cfg = _cfg(1.0)
    sc = toy.build_space(cfg)
    assert sc.device.mass == pytest.approx(cfg.m + cfg.m_h)
    assert sc.grip is not None and sc.grip.stiffness == cfg.k_h and sc.grip.damping == cfg.b_h
    assert all(s.sensor for s in sc.space.shapes)
    assert toy.build_space(_cfg(1.0, k_h=0.0, b_h=0.0)).grip is None


@pytest.mark.parametrize("kw, name", [
    ({"k_c": -1.0}, "k_c"),
    ({"b_c": 0.0}, "b_c"),
    ({"m": 0.0}, "m"),
    ({"b": -1.0}, "b"),
    ({"T": 0.0}, "T"),
    ({"environment": "sticky"}, "environment"),
    ({"k_w": 0.0}, "k_w"),
    ({"b_w": -1.0}, "b_w"),
    ({"m_h": -0.1}, "m_h"),
    ({"k_h": -1.0}, "k_h"),
    ({"b_h": float("nan")}, "b_h"),
    ({"hand_speed": float("inf")}, "hand_speed"),
    ({"hand_travel": -0.01}, "hand_travel"),
    ({"substeps": 0}, "substeps"),
    ({"substeps": 2.5}, "substeps"),
    ({"duration": 0.0}, "duration"),
    ({"duration": 0.0105}, "duration"),
    ({"proxy0": 0.02}, "proxy0"),
    ({"grip_length": 0.01}, "grip_length"),
    ({"bilateral": "yes"}, "bilateral"),
    ({"max_excursion": 0.0}, "max_excursion"),
])
def test_config_validation(kw, name):
    base = dict(k_c=1000.0, b_c=10.0)
    base.update(kw)
    with pytest.raises(ValueError, match=name):
        toy.ToyConfig(**base)


def test_function_validation():
    cfg = _cfg(1.0)
    with pytest.raises(ValueError, match="cfg"):
        toy.simulate_push({"k_c": 1.0})
    with pytest.raises(ValueError, match="fraction"):
        toy.couplings_at_fractions(M_, B_, T_, (-1.0,))
    with pytest.raises(ValueError, match="no coupling"):
        toy.couplings_at_fractions(M_, 0.0, T_)
    with pytest.raises(ValueError, match="k_lo"):
        toy.instability_threshold(cfg, 2e4, 1e4)
    with pytest.raises(ValueError, match="method"):
        toy.instability_threshold(cfg, 1e3, 1e4, method="guess")
    with pytest.raises(ValueError, match="k_hi"):
        toy.instability_threshold(cfg, 1e3, 2e3, method="poles")
    with pytest.raises(ValueError, match="environment"):
        toy.contact_config(_cfg(1.0, environment="none"))
    with pytest.raises(ValueError, match="environment"):
        toy.contact_loop_poles(_cfg(1.0, environment="none"))
    with pytest.raises(ValueError, match="push_force"):
        toy.contact_config(cfg, push_force=0.0)
    with pytest.raises(ValueError, match="b_c"):
        toy.released_hand_rigid_limit(M_, B_, T_, 1e3)
    with pytest.raises(ValueError, match="k_c"):
        toy.expected_contact_stiffness(0.0)
    r = toy.simulate_push(replace(cfg, duration=0.05))
    with pytest.raises(ValueError, match="window"):
        r.amplitude(1.0, 2.0)
    with pytest.raises(ValueError, match="not inside"):
        r.rendered_stiffness(0.0, 0.05)
