"""line_trace, the engine of the in-page toy, against the library's true loop.

* In contact it is the loop of :func:`twoport.sampled.closed_loop_poles`:
  the growth (past the bound) and decay (inside) rates of a push, measured
  on the trace, match ``log(radius)/T`` of the poles within 3 %, for the
  rigid and the spring wall and several grips.
* The rendered stiffness (slope of force against penetration in a slow
  push) is the coupling in series with the wall, with the rectangular-rule
  correction ``1/k = 1/k_c + 1/k_w - T^2/(12 M)``.
* Free space: no force, and the device follows the hand (a hand at rest
  holds it at rest; a moving one drags it along, lagging by the damper).
* One period agrees with :func:`twoport.sampled.simulate_loop` (the library's
  own simulation, scipy's expm) when the hand is still.
* The control law is the library's (linear_step's rows): the docstring's equations, written
  out in the test with scipy's expm, give the same trace to 1e-12.
* The actuator limit: a fast push past the bound keeps |F| <= F_max (the window's 10 N by
  default) at every sample, and saturates.
* Half-sample durations round half to even; the sample cap is 2,000,000 periods.
* Bad parameters raise ValueError naming the parameter, beyond the library's band too
  (k_c = 1e25, T = 1e-25, a wall at 1e300, k_h = 1e306); a trace that would leave the doubles
  (no force limit) is a named error, never NaN.
* A mode on the unit circle (z = -1 on b_c = k_c T/2 against a spring wall) is marginal in
  stability_map: exactly 0.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from twoport import max_stiffness_coupling
from twoport import sampled as sim
from twoport.toy import line_trace, stability_map

M_, B_, T_ = 0.1, 1.0, 1e-3
BEST = max_stiffness_coupling(M_, B_, T_)
K, BC = BEST.k_c_max, BEST.b_c
GRIPS = {name: (h.m_h, h.b_h, h.k_h) for name, h in sim.GRIPS.items()}
GRIPS["stiff undamped"] = (0.0, 0.0, sim.GRIPS["stiff"].k_h)


def _trace(k_c, grip, hand, duration, k_w=None, b_c=BC, wall=0.0, F_max=math.inf):
    """The linear loop (no actuator limit) unless ``F_max`` is given."""
    return line_trace(
        M_, B_, T_, k_c, b_c, *GRIPS[grip], wall, hand, duration, k_w=k_w, F_max=F_max
    )


def _poles_rate(k_c, grip, k_w=None, b_c=BC):
    env = sim.Environment.rigid() if k_w is None else sim.Environment.wall(k_w)
    return sim.closed_loop_poles(
        sim.ImpedanceInterface(M_, B_, T_, k_c, b_c), sim.Human(*GRIPS[grip]), env
    ).rate


def _measured_rate(r, t0, t1):
    """Slope of log |second difference of x| through its local maxima on [t0, t1].

    The second difference removes the equilibrium (a line of them: the static force can split
    between grip and coupling in many ways) and the ramp of a hand moving at constant speed.
    """
    x, t = r["x_device"], r["t"]
    d, tt = np.abs(np.diff(x, 2)), t[1:-1]
    sel = (tt >= t0) & (tt <= t1) & (d > 1e-13)
    d, tt = d[sel], tt[sel]
    peaks = np.where((d[1:-1] >= d[:-2]) & (d[1:-1] >= d[2:]))[0] + 1
    assert len(peaks) >= 10, f"only {len(peaks)} peaks in [{t0}, {t1}]"
    return float(np.polyfit(tt[peaks], np.log(d[peaks]), 1)[0])


def _contact_window(r):
    F, t = r["force"], r["t"]
    on = np.flatnonzero(F != 0)
    assert len(on), "never touched the wall"
    t_on = t[on[0]]
    off = np.flatnonzero((F == 0) & (t > t_on))
    return t_on, (t[off[0]] if len(off) else t[-1])


# past the bound (k_c > k_c_max) and unstable for the exact loop: the push grows until it bounces
GROWING = [
    ("stiff undamped", 2.0, None),
    ("stiff undamped", 1.5, None),
    ("stiff undamped", 1.6, 1e4),
    ("stiff undamped", 2.0, 1e4),
]


@pytest.mark.parametrize("grip, f, k_w", GROWING)
def test_growth_rate_past_the_bound_matches_the_closed_loop_poles(grip, f, k_w):
    rate = _poles_rate(f * K, grip, k_w)
    assert rate > 5.0, rate
    depth = 2e-3 if GRIPS[grip][2] > 1e4 else 0.02
    r = _trace(f * K, grip, [[0.0, -1e-4], [1.0, depth], [9.0, depth]], 1.0, k_w)
    t_on, t_off = _contact_window(r)
    assert t_off - t_on > 5.0 / rate, "contact too short to measure"
    measured = _measured_rate(r, t_on + 0.01, t_off - 0.005)
    assert measured == pytest.approx(rate, rel=0.03)


# inside the bound: decays (and 1.2 k_c_max, past the bound, still decays for the exact loop)
DECAYING = [
    ("light", 0.5, None),
    ("firm", 0.5, None),
    ("stiff", 1.0, None),
    ("stiff undamped", 0.5, None),
    ("stiff undamped", 1.2, None),
    ("firm", 0.5, 1e4),
]


@pytest.mark.parametrize("grip, f, k_w", DECAYING)
def test_decay_rate_inside_matches_the_closed_loop_poles(grip, f, k_w):
    rate = _poles_rate(f * K, grip, k_w)
    assert rate < -1.0, rate
    depth = 1e-3 if GRIPS[grip][2] > 1e4 else 0.02
    r = _trace(
        f * K, grip, [[0.0, -2e-4], [0.2, depth], [9.0, depth]], 0.2 + min(12.0 / -rate, 3.0), k_w
    )
    t_on, t_off = _contact_window(r)
    assert t_off == r["t"][-1], "lost contact"
    assert _measured_rate(r, 0.22, t_off) == pytest.approx(rate, rel=0.03)


@pytest.mark.parametrize(
    "k_c, k_w, grip",
    [
        (5000.0, None, "stiff"),
        (5000.0, None, "firm"),
        (9000.0, None, "light"),
        (5000.0, 2e4, "stiff"),
        (5000.0, 5e3, "firm"),
    ],
)
def test_rendered_stiffness_is_the_coupling_in_series_with_the_wall(k_c, k_w, grip):
    m_h, _, k_h = GRIPS[grip]
    depth = 10.0 / k_h + 10.0 / k_c
    r = _trace(k_c, grip, [[0.0, -1e-3], [4.0, depth]], 4.0, k_w, b_c=10.0)
    x, F, t = r["x_device"], r["force"], r["t"]
    sel = (F > 0) & (t > 1.5)
    slope = np.polyfit(x[sel], F[sel], 1)[0]
    series = 1.0 / (1.0 / k_c + (0.0 if k_w is None else 1.0 / k_w))
    assert slope == pytest.approx(series, rel=6e-3)  # the coupling (and wall) stiffness
    corrected = 1.0 / (1.0 / series - T_ * T_ / (12.0 * (M_ + m_h)))
    assert slope == pytest.approx(corrected, rel=2e-4)  # ... to the rectangular rule's T^2 term


def test_free_space_the_device_follows_the_hand():
    hand = [[0.0, 0.0], [1.0, 0.1], [1.5, 0.1], [2.0, -0.02]]
    r = _trace(K, "firm", hand, 4.0, wall=None)
    assert np.all(r["force"] == 0)
    np.testing.assert_array_equal(
        r["x_hand"], np.interp(r["t"], [h[0] for h in hand], [h[1] for h in hand])
    )
    np.testing.assert_array_equal(r["x_proxy"][0], r["x_device"][0])
    t, x = r["t"], r["x_device"]
    # dragged at V = 0.1 m/s: the grip spring pulls the device damper along, lagging b V / k_h
    lag = np.interp(0.9, t, r["x_hand"]) - np.interp(0.9, t, x)
    assert lag == pytest.approx(B_ * 0.1 / GRIPS["firm"][2], rel=1e-3)
    assert x[-1] == pytest.approx(-0.02, abs=1e-9)  # at rest with the hand at the end
    # the proxy is the coupling's estimate of the device (sum of T v): a rectangular-rule error away
    assert abs(r["x_proxy"][-1] - x[-1]) < 1e-3


def test_a_rigid_wall_stops_the_proxy_and_never_pushes_outside():
    r = _trace(0.5 * K, "firm", [[0.0, -0.01], [0.5, 0.01], [1.0, -0.01]], 1.2)
    assert np.all(r["x_proxy"] <= 0.0)
    assert np.max(r["x_device"]) > 1e-4
    outside = r["x_proxy"] < 0
    assert np.all(r["force"][outside] == 0)


def test_still_hand_equals_the_librarys_simulate_loop():
    """Still anchor, rigid wall, in contact from the start: simulate_loop agrees."""
    m_h, b_h, k_h = GRIPS["stiff"]
    x0 = 1e-3  # device at the anchor, 1 mm inside the wall
    r = line_trace(M_, B_, T_, K, BC, m_h, b_h, k_h, 0.0, [[0.0, x0]], 0.3, F_max=math.inf)
    iface = sim.ImpedanceInterface(M_, B_, T_, K, BC)
    ref = sim.simulate_loop(
        iface, sim.Human(m_h, b_h, k_h), sim.Environment.rigid(), 0.3, x0=0.0, xc0=[x0]
    )
    np.testing.assert_allclose(r["x_device"] - x0, ref.x, rtol=0, atol=1e-12 * x0)
    np.testing.assert_allclose(r["force"], ref.F_d, rtol=0, atol=1e-9 * np.max(np.abs(ref.F_d)))


@pytest.mark.parametrize(
    "grip, k_w", [("firm", None), ("stiff undamped", None), ("light", 1e4), ("none", None)]
)
def test_stability_map_equals_closed_loop_poles(grip, k_w):
    k_c = np.array([1000.0, 9350.0, 20000.0, 40000.0])
    b_c = np.array([1.0, 10.5, 30.0])
    rate = stability_map(M_, B_, T_, k_c, b_c, *GRIPS[grip], k_w=k_w)
    assert rate.shape == (3, 4)
    for i, bc in enumerate(b_c):
        for j, kc in enumerate(k_c):
            assert rate[i, j] == pytest.approx(_poles_rate(kc, grip, k_w, bc), rel=1e-9, abs=1e-9)


GOOD = dict(
    m=M_,
    b=B_,
    T=T_,
    k_c=K,
    b_c=BC,
    m_h=0.3,
    b_h=10.0,
    k_h=2000.0,
    wall=0.0,
    hand=[[0.0, -0.01], [0.5, 0.01]],
    duration=0.5,
)


@pytest.mark.parametrize(
    "name, value",
    [
        ("m", 0.0),
        ("m", -1.0),
        ("b", -1.0),
        ("T", 0.0),
        ("T", math.nan),
        ("k_c", -1.0),
        ("b_c", 0.0),
        ("m_h", -0.1),
        ("b_h", math.inf),
        ("k_h", "stiff"),
        ("wall", math.inf),
        ("wall", "left"),
        ("hand", []),
        ("hand", [[0.0, 1.0], [0.0, 2.0]]),
        ("hand", [[0.0, math.nan]]),
        ("hand", [1.0, 2.0]),
        ("hand", "up"),
        ("duration", 0.0),
        ("duration", 1e-5),
        ("duration", 1e6),
        ("k_w", 0.0),
        ("k_w", -5.0),
    ],
)
def test_bad_parameters_name_themselves(name, value):
    with pytest.raises(ValueError, match=name):
        line_trace(**{**GOOD, name: value})


def test_k_w_needs_a_wall():
    with pytest.raises(ValueError, match="k_w"):
        line_trace(**{**GOOD, "wall": None, "k_w": 1e4})


def test_inf_k_w_is_the_rigid_wall():
    a = line_trace(**GOOD)
    b = line_trace(**{**GOOD, "k_w": math.inf})
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def _direct(m, b, T, k_c, b_c, m_h, b_h, k_h, wall, hand, duration, k_w=None, F_max=10.0):
    """The module docstring's equations written out here, independently of the library's control
    law: the coupling (8) against the rigid or the trapezoidal spring wall, term by term, the
    plant integrated by scipy's expm (an independent exponential)."""
    from scipy.linalg import expm

    M = m + m_h
    Ac = np.array([[0.0, 1.0, 0.0], [-k_h / M, -(b + b_h) / M, -1.0 / M], [0.0, 0.0, 0.0]])
    E = expm(Ac * T)
    n = int(round(duration / T))
    t = np.arange(n + 1) * T
    a = np.interp(t, [h[0] for h in hand], [h[1] for h in hand])
    x, vel, xh, q = a[0], 0.0, a[0], 0.0
    out = {k: np.empty(n + 1) for k in ("x_device", "force", "x_proxy")}
    for k in range(n + 1):
        u, p = 0.0, xh
        if wall is not None:
            q = max(q, 0.0)
            if q > 0.0 or xh > wall:
                s = xh - wall - q
                if k_w is None:
                    ve = 0.0
                else:
                    ve = (k_c * s - k_w * q + b_c * vel) / (b_c + 0.5 * k_w * T)
                u = min(max(k_c * s + b_c * (vel - ve), -F_max), F_max)
                p = wall + q
                q = q + T * ve
        out["x_device"][k], out["force"][k], out["x_proxy"][k] = x, u, p
        if k == n:
            break
        r = (a[k + 1] - a[k]) / T
        e, w = E[:2, :2] @ [x - a[k], vel - r] + E[:2, 2] * (u + b * r)
        xh = xh + T * vel
        x, vel = e + a[k + 1], w + r
    return out


@pytest.mark.parametrize(
    "k_c, grip, k_w, F_max",
    [
        (0.5 * K, "firm", None, 10.0),
        (K, "stiff", None, math.inf),
        (1.2 * K, "stiff undamped", None, math.inf),
        (K, "light", 1e4, 10.0),
        (0.5 * K, "firm", 2e3, math.inf),
    ],
)
def test_the_control_law_is_the_librarys_and_the_docstrings(k_c, grip, k_w, F_max):
    """line_trace runs the rows of sampled.controllers.linear_step; the equations of its docstring,
    written out here, give the same trace to 1e-12 of its largest value."""
    hand = [[0.0, -2e-3], [0.2, 3e-3], [0.6, 3e-3], [0.9, -2e-3]]
    r = _trace(k_c, grip, hand, 1.0, k_w=k_w, F_max=F_max)
    ref = _direct(M_, B_, T_, k_c, BC, *GRIPS[grip], 0.0, hand, 1.0, k_w=k_w, F_max=F_max)
    assert np.max(np.abs(r["force"])) > 1.0  # in contact, pushing
    for key, want in ref.items():
        err = np.max(np.abs(r[key] - want)) / np.max(np.abs(want))
        assert err <= 1e-12, f"{key}: {err:.3g}"


FAST = [[0.0, -0.01], [0.05, 0.02], [2.0, 0.02]]  # 0.6 m/s into the wall, then held 2 cm deep


@pytest.mark.parametrize("k_w", [None, 1e4])
@pytest.mark.parametrize("f, grip", [(1.0, "firm"), (4.0, "stiff undamped"), (2.0, "light")])
def test_a_fast_push_keeps_the_force_within_F_max(f, grip, k_w):
    limited = _trace(f * K, grip, FAST, 2.0, k_w=k_w, F_max=10.0)
    assert np.all(np.abs(limited["force"]) <= 10.0)
    assert np.sum(np.abs(limited["force"]) == 10.0) > 10  # it did saturate, not merely stay low
    assert np.max(np.abs(limited["x_device"])) < 0.05  # the device stays by the wall
    unlimited = _trace(f * K, grip, FAST, 0.3, k_w=k_w)  # the same push, no limit: far beyond it
    assert np.max(np.abs(unlimited["force"])) > 15.0


def test_the_default_force_limit_is_the_windows():
    from twoport.toy import Scenario

    a = line_trace(**{**GOOD, "k_c": 4 * K, "hand": FAST, "duration": 1.0})
    assert np.max(np.abs(a["force"])) == Scenario().F_max == 10.0
    b = line_trace(**{**GOOD, "k_c": 4 * K, "hand": FAST, "duration": 1.0, "F_max": 10.0})
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


@pytest.mark.parametrize(
    "duration, T, periods",
    [(0.0025, 1e-3, 2), (2.5 * 2**-10, 2**-10, 2), (3.5 * 2**-10, 2**-10, 4), (13.5e-3, 1e-3, 14)],
)
def test_half_sample_durations_round_half_to_even(duration, T, periods):
    """duration/T = k + 1/2 exactly: Python's round (half to even), which the page's twin copies."""
    assert duration / T % 1.0 == 0.5
    r = line_trace(**{**GOOD, "T": T, "duration": duration})
    assert len(r["t"]) == periods + 1


def test_half_a_period_is_no_period():
    with pytest.raises(ValueError, match="duration must cover at least one sample period"):
        line_trace(**{**GOOD, "T": 2**-10, "duration": 0.5 * 2**-10})


@pytest.mark.parametrize(
    "name, value",
    [
        ("k_c", 1e25),
        ("T", 1e-25),
        ("wall", 1e300),
        ("k_h", 1e306),
        ("k_c", 1e300),
        ("b_c", 1e300),
        ("k_h", 1e300),
        ("F_max", 0.0),
        ("F_max", -1.0),
        ("F_max", math.nan),
        ("F_max", "10"),
        ("k_w", 1e21),
        ("hand", [[0.0, "1"]]),
        ("hand", [[0.0, True]]),
        ("hand", [[0.0, 1.0, 2.0]]),
    ],
)
def test_values_beyond_the_librarys_domain_are_refused_by_name(name, value):
    with pytest.raises(ValueError, match=name):
        line_trace(**{**GOOD, name: value})


def test_a_trace_that_leaves_the_doubles_is_a_named_error():
    from twoport.toy.exact_line import NOT_FINITE

    with pytest.raises(ValueError, match="F_max") as e:
        _trace(1e20, "stiff undamped", [[0.0, -1e-3], [0.1, 1e-3]], 1.0, b_c=1.0)
    assert str(e.value) == NOT_FINITE
    # the same push with the actuator's limit: finite
    r = _trace(1e20, "stiff undamped", [[0.0, -1e-3], [0.1, 1e-3]], 1.0, b_c=1.0, F_max=10.0)
    assert np.all(np.isfinite(r["x_device"])) and np.max(np.abs(r["force"])) == 10.0


def test_the_sample_cap_is_two_million():
    ok = line_trace(**{**GOOD, "duration": 2000.0})
    assert len(ok["t"]) == 2_000_001
    with pytest.raises(ValueError, match="at most 2000000 samples"):
        line_trace(**{**GOOD, "duration": 2000.001})


def test_a_mode_on_the_unit_circle_is_marginal():
    """Against a spring wall, the line b_c = k_c T/2 puts a mode at z = -1 (the trapezoidal wall's
    v_e equation degenerates): the map says 0 there, where the poles sit on the unit circle, and
    the poles' own rate elsewhere."""
    k_c = np.array([4000.0, 10000.0, 20000.0])
    b_c = k_c * T_ / 2
    rate = stability_map(M_, B_, T_, k_c, b_c, *GRIPS["firm"], k_w=1e4)
    for j, (kc, bc) in enumerate(zip(k_c, b_c)):
        poles = sim.closed_loop_poles(
            sim.ImpedanceInterface(M_, B_, T_, kc, bc),
            sim.Human(*GRIPS["firm"]),
            sim.Environment.wall(1e4),
        ).poles
        assert np.min(np.abs(poles + 1.0)) < 1e-9  # the oracle: an eigenvalue at z = -1
        assert rate[j, j] == 0.0
        off = stability_map(M_, B_, T_, [kc], [1.3 * bc], *GRIPS["firm"], k_w=1e4)[0, 0]
        assert off != 0.0 and off == pytest.approx(_poles_rate(kc, "firm", 1e4, 1.3 * bc), rel=1e-9)


def test_past_the_bound_a_gentle_press_buzzes_and_a_hard_one_gives_way():
    """The page's claims past the bound, stiff undamped grip: pressed 0.5 mm in, the unstable loop
    buzzes, the device bouncing on the wall (the force hops between 0, out of contact, and +F_max,
    and stays within F_max); pressed 5 mm in (the grip's force far above
    F_max), the saturated actuator holds F_max and the hand takes the device to its own depth,
    less F_max/k_h (the static balance of the grip spring)."""
    k_h = GRIPS["stiff undamped"][2]
    gentle = _trace(2.5 * K, "stiff undamped", [[0.0, -0.03], [0.05, 5e-4]], 2.0, F_max=10.0)
    tail = gentle["force"][-500:]
    assert np.sum(tail == 10.0) > 100 and np.sum(tail == 0.0) > 100
    assert np.max(np.abs(tail)) == 10.0
    hard = _trace(2.5 * K, "stiff undamped", [[0.0, -0.03], [0.05, 5e-3]], 2.0, F_max=10.0)
    assert np.all(hard["force"][-500:] == 10.0)
    assert hard["x_device"][-1] == pytest.approx(5e-3 - 10.0 / k_h, rel=1e-6)
