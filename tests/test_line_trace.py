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
* Bad parameters raise ValueError naming the parameter.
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


def _trace(k_c, grip, hand, duration, k_w=None, b_c=BC, wall=0.0):
    return line_trace(M_, B_, T_, k_c, b_c, *GRIPS[grip], wall, hand, duration, k_w=k_w)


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
    r = line_trace(M_, B_, T_, K, BC, m_h, b_h, k_h, 0.0, [[0.0, x0]], 0.3)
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
