"""Other tools' objects in: a python-control FRD, a scikit-rf Network (one-port, or the port
named) and python-control LTI objects are devices wherever a device is accepted, each equal to
the same device given as CSV (twoport.general.read_frd_csv) to 1e-12.

The measured device is a two-mass device's admittance computed here from its own formula
(numpy), written as CSV with 17 digits and read back: the reference.
"""

import math

import numpy as np
import pytest

from twoport import general
from twoport._validate import ParameterTypeError
from twoport.general import as_device, read_frd_csv, write_frd_csv

control = pytest.importorskip("control")
skrf = pytest.importorskip("skrf")

T = 1e-3
F_HZ = np.logspace(-1, math.log10(0.45 / T), 400)  # measured band, below Nyquist (500 Hz)


def _two_mass_admittance(f_hz, m1=0.08, m2=0.03, k=4.0e4, b12=2.0, b=1.0):
    """Y = v1/F of a grip mass m1 (damping b to ground) coupled to m2 by k, b12 (from the
    equations of motion, solved at each s = j 2 pi f)."""
    s = 2j * np.pi * f_hz
    z12 = b12 + k / s
    z1 = m1 * s + b + z12
    z2 = m2 * s + z12
    return z2 / (z1 * z2 - z12**2)


Y_MEAS = _two_mass_admittance(F_HZ)


@pytest.fixture
def csv_device(tmp_path):
    return read_frd_csv(write_frd_csv(tmp_path / "dev.csv", F_HZ, Y_MEAS))


def _same(dev, ref):
    assert dev.kind == ref.kind == "frd"
    np.testing.assert_allclose(dev.f_hz, ref.f_hz, rtol=1e-12, atol=0)
    np.testing.assert_allclose(dev.Y, ref.Y, rtol=1e-12, atol=0)
    # and through the library: the sampled display and the design it leads to
    w = 2 * np.pi * np.logspace(0, 2, 50)
    np.testing.assert_allclose(general.Y_dI(dev, w, T), general.Y_dI(ref, w, T), rtol=1e-12)
    a, b = general.max_stiffness_coupling(dev, T), general.max_stiffness_coupling(ref, T)
    assert a.feasible and b.feasible
    np.testing.assert_allclose([a.k_c_max, a.b_c], [b.k_c_max, b.b_c], rtol=1e-12)


def test_a_python_control_frd_is_measured_data(csv_device):
    sys = control.frd(Y_MEAS, 2 * np.pi * F_HZ)
    _same(as_device(sys), csv_device)


def test_a_python_control_frd_is_accepted_wherever_a_device_is(csv_device):
    sys = control.frd(Y_MEAS, 2 * np.pi * F_HZ)
    w = 2 * np.pi * np.array([1.0, 10.0, 100.0])
    np.testing.assert_allclose(general.Z_dI(sys, w, T), general.Z_dI(csv_device, w, T), rtol=1e-12)
    a = general.design_impedance(sys, T, 2.0)
    b = general.design_impedance(csv_device, T, 2.0)
    np.testing.assert_allclose(a.k_c_max, b.k_c_max, rtol=1e-12)


def test_a_scikit_rf_one_port_is_measured_data(csv_device):
    freq = skrf.Frequency.from_f(F_HZ, unit="Hz")
    net = skrf.Network(frequency=freq, y=Y_MEAS.reshape(-1, 1, 1), name="handle")
    dev = as_device(net)
    assert dev.name == "handle"
    _same(dev, csv_device)
    # the same network given by its impedance (force per velocity) or scattering parameters
    _same(as_device(skrf.Network(frequency=freq, z=(1 / Y_MEAS).reshape(-1, 1, 1))), csv_device)
    _same(as_device(skrf.Network(frequency=freq, s=net.s)), csv_device)


def test_the_named_port_of_a_scikit_rf_two_port(csv_device):
    freq = skrf.Frequency.from_f(F_HZ, unit="Hz")
    y = np.zeros((F_HZ.size, 2, 2), dtype=complex)
    y[:, 0, 0], y[:, 0, 1], y[:, 1, 0], y[:, 1, 1] = 3 * Y_MEAS, 0.2 * Y_MEAS, 0.2 * Y_MEAS, Y_MEAS
    net = skrf.Network(frequency=freq, y=y)
    _same(as_device(net, port=1), csv_device)
    with pytest.raises(ValueError, match=r"the network has 2 ports: name the device's port"):
        as_device(net)
    with pytest.raises(ValueError, match=r"^port must be an integer >= 0 and <= 1, got 2$"):
        as_device(net, port=2)
    with pytest.raises(ParameterTypeError, match="port applies to a scikit-rf Network only"):
        as_device(control.tf([1.0], [0.1, 1.0]), port=0)


def test_a_network_measured_at_dc_is_refused_by_the_frd_domain():
    freq = skrf.Frequency.from_f(np.array([0.0, 1.0, 2.0]), unit="Hz")
    net = skrf.Network(frequency=freq, y=np.ones((3, 1, 1), dtype=complex))
    with pytest.raises(ValueError, match="f_hz must be strictly increasing frequencies in"):
        as_device(net)


def test_python_control_lti_objects_are_the_same_device_wherever_accepted():
    m, b = 0.1, 1.0
    ref = general.benchmark_device(m, b)
    w = 2 * np.pi * np.logspace(-1, 2.6, 60)
    tf = control.tf([1.0], [m, b])
    for sys in (tf, control.ss(tf)):
        np.testing.assert_allclose(general.Y_dI(sys, w, T), general.Y_dI(ref, w, T), rtol=1e-12)
        a, r = general.max_stiffness_coupling(sys, T), general.max_stiffness_coupling(ref, T)
        np.testing.assert_allclose([a.k_c_max, a.b_c], [r.k_c_max, r.b_c], rtol=1e-12)
    # the FRD of that model, sampled on a grid, is that model there
    sys = control.frd(tf, 2 * np.pi * F_HZ)
    np.testing.assert_allclose(as_device(sys).Y, 1 / (m * 2j * np.pi * F_HZ + b), rtol=1e-12)


def test_other_objects_are_refused_naming_what_is_accepted():
    with pytest.raises(ParameterTypeError, match="scikit-rf Network, or a dict, got list"):
        as_device([1.0, 2.0])
    with pytest.raises(ParameterTypeError, match="must be a skrf.Network, got Frequency"):
        as_device(skrf.Frequency.from_f(F_HZ, unit="Hz"))
    with pytest.raises(ValueError, match="continuous-time"):
        as_device(control.tf([1.0], [1.0, 0.5], T))
