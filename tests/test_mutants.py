"""Tests that notice (issue 25): each kills a hand-made mutant that the rest of the suite let
live (verified by applying the mutant: see the docstrings).

- ``llewellyn._eta``'s unilateral 0/0 case (``num >= 0`` -> ``num > 0``);
- the encoder's ``round`` -> ``floor`` in the quantised loop (``general.simulate_quantised``);
- the toy verdict's rest speed ``SETTLE_SPEED`` 1e-5 -> 1e-4 m/s (``toy.verdict``);
- the page's sample cap 2,000,000 -> 2,200,000 (``toy.exact_line.MAX_SAMPLES`` and its
  JavaScript twin in book/_static/twoport_toy.js, run in Node.js).

benchmarks/mutants.py keeps these and the other hand-made mutants, ``make mutants`` runs them.
"""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import twoport as tp
from twoport import general as g
from twoport.sampled import Human
from twoport.toy import Scenario, judge
from twoport.toy.exact_line import line_trace

ROOT = Path(__file__).resolve().parents[1]

W = np.geomspace(1.0, 1e3, 7)


def test_unilateral_lossless_two_port_meets_1_with_equality():
    """p12 p21 = 0 and Re p11 Re p22 = 0: condition (1), ``2 Re p11 Re p22 >= |p12 p21| +
    Re(p12 p21)``, holds with equality (0 >= 0), so eta = (2 Re p11 Re p22 - Re(p12 p21)) /
    |p12 p21| is 0/0, read as +inf (stable side), as for every other unilateral two-port
    with (1) met.  The mutant ``num > 0`` makes it -inf."""
    p = tp.as_matrix(1j * W, 0.0, 5.0, np.ones_like(W))  # p11 lossless, p12 = 0: unilateral
    re11, re22, lhs_minus_rhs = tp.llewellyn_terms(p)
    assert np.all(re11 * re22 == 0) and np.all(lhs_minus_rhs == 0)  # the oracle: (1) by hand
    assert np.all(np.isposinf(tp.llewellyn_eta(p)))
    q = tp.as_matrix(-1j * W, 0.0, 5.0, np.ones_like(W))  # the same with p11 = -j w
    assert np.all(np.isposinf(tp.llewellyn_eta(q)))


@pytest.mark.parametrize("x0_counts", [10.7, 10.2, -3.6])
def test_the_encoder_reads_the_nearest_count(x0_counts):
    """The quantised loop's coupling force against a rigid virtual wall is the spring-damper
    (8) on the *measured* position: ``F_k = k_c s_k + b_c d_k/T`` with ``d_k = xm_k - xm_{k-1}``
    and ``s_{k+1} = s_k + d_k`` (``s_0 = x_0``).  So the measured increments follow from the
    forces alone, and the measured positions ``xm_k = round(x_0 q)/q + sum d`` must each be a
    whole count and the nearest one to the true position: ``|xm_k - x_k| <= 1/(2 q)``.  The
    mutant ``floor`` (``xm <= x``, up to one count off) fails it."""
    dev = g.two_mass_device(0.06, 0.5, 0.04, 0.5, 1e4, 0.05)
    T = 1e-3
    best = g.max_stiffness_coupling(dev, T, 0, "backward_difference")
    k_c, b_c, q = 0.5 * best.k_c_max, best.b_c, 1e4
    x0 = x0_counts / q
    t, x, F = g.simulate_quantised(
        dev, T, k_c, b_c, q, Human(0.3, 10.0, 2000.0), delay=0, n_steps=400, x0=x0
    )
    assert F[0] == pytest.approx(k_c * x0, rel=1e-12)  # at rest: the spring alone
    s, xm = x0, [np.round(x0 * q) / q]
    for k in range(1, len(F)):
        d = (F[k] - k_c * s) * T / b_c
        xm.append(xm[-1] + d)
        s += d
    xm = np.array(xm)
    counts = xm * q
    assert np.max(np.abs(counts - np.round(counts))) < 1e-6  # whole counts
    assert np.max(np.abs(xm - x)) <= 0.5 / q * (1 + 1e-6)  # the nearest count
    assert np.ptp(np.round(counts)) >= 3  # the handle crossed several counts: a real test


@pytest.mark.parametrize(("last_rms", "verdict"), [(5e-5, "diverged"), (2e-6, "stable")])
def test_the_verdict_rest_speed_is_1e_5(last_rms, verdict):
    """A device whose speed grows exponentially (rate 3 1/s, nothing bounding it, no contact),
    scaled so that the RMS speed of the verdict's last window is ``last_rms``: above the
    documented rest speed of 1e-5 m/s it still moves and its motion grows ("diverged"); below
    it, it is at rest ("stable").  The mutant 1e-4 calls the first at rest."""
    s = Scenario()
    T = 1e-3
    t = np.arange(0.0, s.t_hold + 2.0, T)
    speed = np.exp(3.0 * t)
    window = t[t >= s.t_hold + 0.1 - 1e-12]
    n = len(window) // 8 * 8  # the verdict's 8 windows after the hand stopped (+0.1 s)
    last = speed[t >= s.t_hold + 0.1 - 1e-12][:n][-(n // 8):]
    speed *= last_rms / math.sqrt(np.mean(last**2))
    vel = np.column_stack([speed, np.zeros_like(speed)])
    z = np.zeros(len(t), dtype=bool)
    got, growth, reason = judge(s, t, vel, z, z)
    assert got == verdict, reason
    if verdict == "diverged":
        assert growth == pytest.approx(3.0, rel=1e-6)


#: One run of the page's engine: a device resting at the wall, the hand still.
LINE = dict(m=0.1, b=1.0, T=1e-3, k_c=100.0, b_c=1.0, m_h=0.0, b_h=1.0, k_h=1.0, wall=0.01,
            hand=[[0.0, 0.0]])
CAP_MESSAGE = "duration must cover at most 2000000 samples, got 2000.001 s = 2000001 samples"


def test_the_sample_cap_is_2_000_000_in_python():
    """The documented cap of the page's engine: 2,000,001 samples are refused (the mutant
    2,200,000 runs them)."""
    with pytest.raises(ValueError, match=CAP_MESSAGE):
        line_trace(**LINE, duration=2_000_001 * LINE["T"])


@pytest.mark.skipif(shutil.which("node") is None, reason="Node.js is not installed")
def test_the_sample_cap_is_2_000_000_in_the_javascript_twin():
    """The twin in book/_static/twoport_toy.js, run in Node.js (``window`` and ``document``
    stubbed): exactly 2,000,000 samples run, 2,000,001 are refused with Python's message."""
    script = f"""
    global.window = {{}};
    global.document = {{readyState: "loading", addEventListener: function () {{}}}};
    require({str(ROOT / "book" / "_static" / "twoport_toy.js")!r});
    var p = {LINE!r};
    for (var n of [2000000, 2000001]) {{
      try {{
        var r = window.twoportToy.simulate(Object.assign({{}}, p, {{duration: n * p.T}}));
        console.log(n + " ran");
      }} catch (e) {{ console.log(n + " " + e.message); }}
    }}
    """.replace("'", '"')
    out = subprocess.run(["node", "-e", script], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "2000000 ran", out.stdout
    assert lines[1].startswith("2000001 " + CAP_MESSAGE), out.stdout


def test_a_loop_pole_on_the_unit_circle_is_not_stable():
    """The admittance display's PI loop against a rigid wall with no hand: its eigenvalues
    (``numpy.abs`` of the returned poles, the oracle) reach the unit circle exactly, |z| = 1,
    a mode that does not decay: not (asymptotically) stable.  The mutant ``r <= 1.0`` calls it
    stable (benchmarks/mutants.py, ``loop-strict-radius``)."""
    from twoport.sampled import AdmittanceInterface, Environment, closed_loop_poles

    iface = AdmittanceInterface(m=0.1, b=1.0, T=1e-3, K_p=50.0, K_i=800.0, m_c=0.02, b_c=40.0)
    p = closed_loop_poles(iface, Human(0.0, 0.0, 0.0), Environment.rigid())
    assert np.max(np.abs(p.poles)) == 1.0 and p.radius == 1.0
    assert not p.stable
