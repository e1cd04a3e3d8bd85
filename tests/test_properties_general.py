"""Property tests of the robustness contract over :mod:`twoport.general` (issue 25).

The contract of tests/test_properties.py (a clear ValueError/TypeError naming a parameter, or a
finite answer; an infeasible design with its reason; no internal exception, no RuntimeWarning)
for devices drawn at random: transfer functions and state spaces with their poles in the left
half plane (built from the poles, so stable by construction), the same models through
python-control, frequency-response data sampled from them, and models with a pole drawn anywhere
(then the oracle is ``numpy.roots`` / ``numpy.linalg.eigvals``: a device with a pole in the open
right half plane is never given a design or called stable).  The budget is
tests/_hypothesis_profiles.py's (``make hypothesis``: 6,000 examples per property).
"""

from __future__ import annotations

import math

import _hypothesis_profiles
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from test_properties import ANY, IN, MOSTLY, MOSTLY0, _contract

from twoport import general as g

PROFILE = _hypothesis_profiles.PROFILE

#: A pole's magnitude (rad/s) and a coefficient's, log-uniform over the band a device can have.
MAG = st.floats(-2.0, 5.0).map(lambda e: 10.0**e)
GAIN = st.floats(-4.0, 4.0).map(lambda e: 10.0**e)
#: A sample period (s), log-uniform over 10 us .. 0.1 s.
PERIOD = st.floats(-5.0, -1.0).map(lambda e: 10.0**e)
DELAY = st.sampled_from([0, 1, 2])
VELOCITY = st.sampled_from(list(g.VELOCITY))
#: T for the general design: mostly a real sample period, sometimes any value (a named error).
#: Not the whole band of twoport._validate yet: at T = 1e-20 the check of a device of relative
#: degree 3 names an internal value (test_known_violation_at_a_tiny_period below).
SOME_T = st.one_of(PERIOD, PERIOD, PERIOD, ANY)


@st.composite
def stable_poles(draw, n_max=4):
    """1..n_max poles in the open left half plane (complex ones in conjugate pairs), sometimes
    with one pole at s = 0 (a free mass)."""
    poles, n = [], draw(st.integers(1, n_max))
    while len(poles) < n:
        r, damping = draw(MAG), draw(st.floats(0.01, 1.0))
        if draw(st.booleans()) and len(poles) + 2 <= n:
            wd = r * math.sqrt(1 - damping**2)
            poles += [complex(-damping * r, wd), complex(-damping * r, -wd)]
        else:
            poles.append(complex(-r, 0))
    if draw(st.booleans()):
        poles[-1] = 0j
    return poles


@st.composite
def stable_tf(draw):
    """(num, den) of a strictly proper admittance with stable poles and real zeros."""
    poles = draw(stable_poles())
    den = np.real(np.poly(poles))
    n_zeros = draw(st.integers(0, len(poles) - 1))
    zeros = [-draw(MAG) * draw(st.sampled_from([1, -1])) for _ in range(n_zeros)]
    num = draw(GAIN) * np.real(np.poly(zeros)) if zeros else np.array([draw(GAIN)])
    return num.tolist(), den.tolist()


@st.composite
def stable_ss(draw):
    """(A, B, C) with A = V diag(poles) V^-1 (a random, well-conditioned basis V): the
    eigenvalues are the stable poles drawn."""
    poles = draw(stable_poles(3))
    n = len(poles)
    blocks, i = np.zeros((n, n)), 0
    while i < n:  # the real block-diagonal form of the poles
        p = poles[i]
        if p.imag and i + 1 < n:
            blocks[i:i + 2, i:i + 2] = [[p.real, p.imag], [-p.imag, p.real]]
            i += 2
        else:
            blocks[i, i] = p.real
            i += 1
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    V = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    assume(np.linalg.cond(V) < 1e3)
    A = V @ blocks @ np.linalg.inv(V)
    B = rng.standard_normal((n, 1))
    C = rng.standard_normal((1, n))
    assume(abs((C @ B).item()) > 1e-3)  # a strictly proper admittance with relative degree 1
    return A.tolist(), B.tolist(), C.tolist()


DEVICE_DICT = st.one_of(
    stable_tf().map(lambda nd: {"admittance": {"num": nd[0], "den": nd[1]}}),
    stable_ss().map(lambda abc: {"state_space": {"A": abc[0], "B": abc[1], "C": abc[2]}}),
)


def _device(spec):
    """``as_device`` of a generated stable model: it must be accepted (or refused by name)."""
    return _contract(g.as_device, spec)


@PROFILE
@given(spec=DEVICE_DICT, T=PERIOD, delay=DELAY, velocity=VELOCITY)
def test_stiffest_coupling_of_a_stable_device(spec, T, delay, velocity):
    dev = _device(spec)
    if dev is not None:
        _contract(g.max_stiffness_coupling, dev, T, delay, velocity, 801)


@PROFILE
@given(spec=DEVICE_DICT, T=SOME_T, b_c=MOSTLY0, delay=DELAY, velocity=VELOCITY)
def test_design_impedance_any_parameters(spec, T, b_c, delay, velocity):
    dev = _device(spec)
    if dev is not None:
        _contract(g.design_impedance, dev, T, b_c, delay, velocity, 801)


@PROFILE
@given(spec=DEVICE_DICT, T=SOME_T, k_c=MOSTLY0, b_c=MOSTLY0, delay=DELAY, velocity=VELOCITY)
def test_check_impedance_any_parameters(spec, T, k_c, b_c, delay, velocity):
    dev = _device(spec)
    if dev is not None:
        _contract(g.check_impedance, dev, T, k_c, b_c, delay, velocity, 801)


@PROFILE
@given(spec=DEVICE_DICT, T=SOME_T, K_p=MOSTLY0, K_i=MOSTLY0, m_c=MOSTLY, b_c=MOSTLY0)
def test_admittance_design_and_check(spec, T, K_p, K_i, m_c, b_c):
    dev = _device(spec)
    if dev is not None:
        _contract(g.design_admittance, dev, T, K_p, K_i, m_c, 801)
        _contract(g.check_admittance, dev, T, K_p, K_i, m_c, b_c, 801)


@PROFILE
@given(nd=stable_tf(), T=PERIOD, n=st.integers(2, 60))
def test_measured_data_of_a_stable_device(nd, T, n):
    """frd data sampled from a stable model on (0, Nyquist): a design or a reason, and the band
    the data cover inside (0, pi/T)."""
    num, den = nd
    f = np.geomspace(1e-3, 0.45 / T, n)
    s = 2j * np.pi * f
    Y = np.polyval(num, s) / np.polyval(den, s)
    assume(np.all(np.isfinite(Y)) and np.all(Y != 0))
    dev = _contract(g.as_device, {"frd": {"f_hz": f.tolist(), "re": Y.real.tolist(),
                                          "im": Y.imag.tolist()}})
    if dev is not None:
        _contract(g.max_stiffness_coupling, dev, T, 0, "ideal", 801)
        lo, hi = _contract(g.frd_band, dev, T)[:2]
        assert 0 <= lo <= hi


@PROFILE
@given(nd=stable_tf(), w=st.lists(MAG, min_size=1, max_size=5))
def test_python_control_models_are_the_same_device(nd, w):
    """``as_device(control.tf(num, den))`` and ``as_device(control.ss(...))`` of it have the
    admittance ``num(jw)/den(jw)`` (numpy.polyval, the oracle)."""
    control = pytest.importorskip("control")
    num, den = nd
    w = np.asarray(w)
    expected = np.polyval(num, 1j * w) / np.polyval(den, 1j * w)
    assume(np.all(np.isfinite(expected)))
    for model in (control.tf(num, den), control.ss(control.tf(num, den))):
        dev = g.as_device(model)
        got = g.Y_continuous(dev, 1j * w)
        np.testing.assert_allclose(got, expected, rtol=1e-6, atol=1e-12 * np.max(np.abs(expected)))


@PROFILE
@given(
    den=st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=4),
    num=st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=1),
    T=PERIOD,
)
def test_a_device_with_a_pole_in_the_right_half_plane_gets_no_design(den, num, T):
    """Poles anywhere: when ``numpy.roots(den)`` has one clearly in the open right half plane, the
    design is infeasible ("unstable") and the check says not stable, whatever the gains."""
    assume(den[0] != 0 and num[0] != 0)
    dev = _contract(g.as_device, {"admittance": {"num": num, "den": den}})
    if dev is None:
        return
    d = _contract(g.max_stiffness_coupling, dev, T, 0, "ideal", 801)
    try:
        with np.errstate(all="ignore"):  # the oracle's own overflow: such a den is skipped
            roots = np.roots(den)
    except np.linalg.LinAlgError:
        return
    if not np.all(np.isfinite(roots)):
        return
    scale = max(1.0, float(np.max(np.abs(roots))))
    if not np.any(roots.real > 1e-6 * scale):
        return
    assert not d.feasible and "unstable" in d.reason
    c = g.check_impedance(dev, T, 1.0, 1.0, n=801)
    assert not c.unconditionally_stable and "unstable" in c.reason


@PROFILE
@given(spec=st.one_of(
    ANY,
    st.dictionaries(st.sampled_from(["admittance", "state_space", "frd", "x"]),
                    st.one_of(ANY, st.dictionaries(st.sampled_from(
                        ["num", "den", "A", "B", "C", "D", "f_hz", "re", "im"]),
                        st.one_of(ANY, st.lists(st.one_of(IN, ANY), max_size=4),
                                  st.lists(st.lists(MOSTLY, max_size=3), max_size=3)))),
                    max_size=2),
))
def test_as_device_of_anything(spec):
    _contract(g.as_device, spec)


@pytest.mark.xfail(strict=True, reason="issue 25, open: the message names the internal p11")
def test_known_violation_at_a_tiny_period():
    """Found by test_check_impedance_any_parameters over the whole T band: a device of
    relative degree 3 at T = 1e-20 s, k_c = 1e-20, b_c = 0 raises "p11 must contain finite
    numbers of magnitude <= 1e+75", a value the user never gave, instead of naming T (or
    answering).  Strict: fixing it makes this test fail, as a reminder to widen SOME_T."""
    dev = g.as_device({"admittance": {"num": [1.0], "den": [1.0, 3.0, 3.0, 1.0]}})
    _contract(g.check_impedance, dev, 1e-20, 1e-20, 0.0, 0, "ideal", 801)
