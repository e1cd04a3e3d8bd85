"""A device is checked before it is designed for: unstable devices, devices beyond double
precision, data that cannot be told apart at T (issue 25).

Oracles: the poles from sympy (exact roots of the denominator, exact eigenvalues of A), not the
library's numpy roots; the CLI's output for the issue's three device files.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from twoport import general as g

T0 = 1e-3
s = sp.symbols("s")

UNSTABLE = [
    {"admittance": {"num": [1], "den": [-0.1, 1]}},  # negative mass
    {"admittance": {"num": [1, -2], "den": [1, 2, -3]}},  # a pole at s = +1
    {"state_space": {"A": [[-10, 0], [0, 1]], "B": [[10], [0]], "C": [[1, 1]]}},  # observable
]
STABLE = [
    {"admittance": {"num": [1], "den": [0.1, 1]}},  # the benchmark
    {"admittance": {"num": [1], "den": [0.1, 0]}},  # a free mass: one simple pole at 0
    {"admittance": {"num": [1, 0], "den": [0.1, 2, 400]}},  # a damped resonance
]


def sympy_poles(spec):
    """Exact poles: the roots of den, or of det(sI - A)."""
    if "admittance" in spec:
        coeffs = reversed(spec["admittance"]["den"])
        den = sum(sp.nsimplify(c) * s**k for k, c in enumerate(coeffs))
        return [complex(r) for r in sp.Poly(den, s).all_roots()]
    A = sp.Matrix(spec["state_space"]["A"]).applyfunc(sp.nsimplify)
    return [complex(r) for r in sp.Poly((s * sp.eye(A.shape[0]) - A).det(), s).all_roots()]


@pytest.mark.parametrize("spec", UNSTABLE)
def test_unstable_devices_are_refused_by_design_and_check(spec):
    assert max(p.real for p in sympy_poles(spec)) > 0  # the oracle: a pole in the RHP
    dev = g.as_device(spec)
    for d in (g.max_stiffness_coupling(dev, T0), g.design_impedance(dev, T0, 5.0)):
        assert not d.feasible
        assert d.reason.startswith("infeasible: the device itself is unstable (a pole in the right")
    c = g.check_impedance(dev, T0, 1000.0, 5.0)
    assert not c.unconditionally_stable and "the device itself is unstable" in c.reason
    assert c.eta_min == -np.inf  # no margin, not NaN


@pytest.mark.parametrize("spec", STABLE)
def test_stable_devices_pass(spec):
    poles = sympy_poles(spec)
    assert all(p.real < 0 for p in poles if p != 0) and sum(p == 0 for p in poles) <= 1
    assert g.instability(g.as_device(spec)) == ""
    d = g.max_stiffness_coupling(g.as_device(spec), T0)
    # the free mass has no damping: refused by (10), not as unstable
    assert d.feasible or d.reason.startswith("Re(Z_dI) = 0 N s/m <= 0")


@pytest.mark.parametrize(
    "den, what",
    [([1.0, 0.0, 0.0], "repeated pole at s = 0"), ([1.0, 0.0, 400.0], "imaginary axis")],
)
def test_marginal_poles_other_than_one_at_zero_are_refused(den, what):
    assert what in g.instability(g.admittance_tf([1.0], den))


def test_pole_at_zero_of_a_state_space_free_two_mass_device_is_allowed():
    dev = g.two_mass_device(0.06, 0.0, 0.04, 0.0, 1e4, 0.05)  # no damping to ground
    assert g.instability(dev) == ""
    assert np.sum(np.abs(g.poles(dev)) < 1e-9) == 1


@pytest.mark.parametrize("spec", UNSTABLE)
@pytest.mark.parametrize("command", ["design", "check"])
def test_cli_refuses_the_issue_devices(tmp_path, spec, command):
    path = tmp_path / "d.json"
    path.write_text(json.dumps(spec))
    argv = [sys.executable, "-m", "twoport", command, "impedance"]
    argv += ["--device", str(path), "--T", "1e-3"]
    if command == "check":
        argv += ["--k-c", "1000", "--b-c", "5"]
    run = subprocess.run(argv, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    key = "feasible" if command == "design" else "unconditionally_stable"
    assert out[key] is False and "device itself is unstable" in out["reason"]


def test_state_space_beyond_double_precision_is_a_named_error():
    m = 1e300  # the benchmark with m = 1e300 kg: A = -b/m, B = 1/m
    with pytest.raises(ValueError, match=r"A entries must be 0 or of magnitude in \[1e-20"):
        g.admittance_ss([[-1.0 / m]], [[1.0 / m]], [[1.0]])
    with pytest.raises(ValueError, match="two_mass_device: the ratios"):
        g.max_stiffness_coupling(g.two_mass_device(20, 0, 1e-20, 0, 1e-20, 0), T=1.0)


def test_data_at_1e_20_hz_is_a_named_error_not_nan():
    dev = g.admittance_frd([1e-20, 2e-20], [1.0, 1.0])
    with pytest.raises(ValueError, match=r"frd f_hz: the measured frequency 1e-20 Hz"):
        g.max_stiffness_coupling(dev, T0)
    with pytest.raises(ValueError, match=r"frd f_hz"):
        g.check_impedance(dev, T0, 1.0, 1.0)
