"""Measured data trusted between its points only as far as a margin covers (issue 25).

Between two measured points Re Z_dI is taken as the smaller of the two measured values (the
design and the check decrease with Re Z_dI), the phase loss on a dense grid.  Oracles: the
closed-form benchmark design and check of twoport.design (not the general engine), a device
whose Re Z_dI falls with frequency (so the margin is exercised), and a brute-force loop for the
envelope itself.

The issue's table (the benchmark m = 0.1 kg, b = 1 N s/m, T = 1 ms, exact data log-spaced over
0.1-1000 Hz), k_c,max from the data over the true k_c,max: before, 1.287 (3 points), 1.023
(10), 1.0042 (20), 1.0002 (100), each unstable on the true device; now 1.0 to rounding at each
count, each stable on the true device.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import twoport as tp
from twoport import general as g

M, B, T = 0.1, 1.0, 1e-3
BENCH = g.benchmark_device(M, B)


def sampled(dev, f):
    return g.admittance_frd(f, g.Y_continuous(dev, 2j * np.pi * np.asarray(f)))


@pytest.mark.parametrize("n", [3, 10, 20, 100])
def test_the_issue_table_closes(n):
    ref = tp.max_stiffness_coupling(M, B, T)  # closed form: the oracle
    frd = sampled(BENCH, np.geomspace(0.1, 1000.0, n))
    d = g.max_stiffness_coupling(frd, T)
    assert d.k_c_max / ref.k_c_max <= 1 + 1e-12  # never stiffer (was 1.287 ... 1.0002)
    assert d.k_c_max / ref.k_c_max >= 1 - 1e-9  # and no softer: Re Z_dI = b is exact
    true = tp.check_impedance(M, B, T, d.k_c_max, d.b_c)  # the true device, closed form
    assert true.unconditionally_stable, true
    assert g.check_impedance(frd, T, d.k_c_max, d.b_c).unconditionally_stable


def test_a_damper_measured_at_1_and_400_hz_only():
    b = 5.0  # Z = b: the benchmark's bound with m -> 0; the closed form needs m > 0, so b/m huge
    damper = g.admittance_tf([1.0], [b])
    frd = g.admittance_frd([1.0, 400.0], [1 / b, 1 / b])
    d = g.max_stiffness_coupling(frd, T)
    ref = tp.max_stiffness_coupling(1e-12, b, T)  # m -> 0: its bound is (12) with rho = b
    assert 1 - 1e-9 <= d.k_c_max / ref.k_c_max <= 1 + 1e-9  # was 4.6 % too stiff
    # (12) at every frequency of the band and beyond, where it failed at 200 Hz before:
    # (|G| - Re G)/(2 Re Z_dI) <= Re(1/Z_cI)
    w = 2 * np.pi * np.concatenate([[200.0], np.linspace(0.5, 499.0, 2000)])
    y_c = 1.0 / tp.Z_cI(tp.z_of_w(w, T), d.k_c_max, d.b_c, T)
    assert np.all(g.bound_12(damper, w, T) <= y_c.real * (1 + 1e-9))
    assert g.check_impedance(damper, T, d.k_c_max, d.b_c).unconditionally_stable


@pytest.mark.parametrize("n", [3, 10, 100])
def test_a_falling_damping_is_covered_by_the_margin(n):
    """Z = m s + b + c/(tau s + 1): Re Z_dI falls from b + c to b across the band, so a linear
    interpolation between points would be too stiff; the envelope is never too stiff."""
    m, b, c, tau = 0.1, 1.0, 4.0, 1e-3
    dev = g.admittance_tf([tau, 1.0], [m * tau, m + b * tau, b + c])
    f = np.geomspace(0.1, 1000.0, n)
    re = (1.0 / g.Y_continuous(dev, 2j * np.pi * f)).real
    assert np.all(np.diff(re) < 0)  # the device's damping falls between every two points
    d = g.max_stiffness_coupling(sampled(dev, f), T)
    ref = g.max_stiffness_coupling(dev, T)
    assert d.k_c_max <= ref.k_c_max * (1 + 1e-12)
    assert g.check_impedance(dev, T, d.k_c_max, d.b_c).unconditionally_stable


def test_the_envelope_against_a_brute_force_loop():
    rng = np.random.default_rng(7)
    f = np.sort(rng.uniform(1.0, 400.0, 9))
    Z = rng.uniform(0.5, 3.0, 9) + 1j * rng.uniform(-2, 2, 9)
    dev = g.admittance_frd(f, 1.0 / Z)
    un = 1.0 / np.sqrt(1.0 + (np.pi * f * T) ** 2)  # decreasing with f
    u = np.concatenate([np.linspace(un[-1], un[0], 301), un])
    got = g.frd_re_Z(dev, u, T)
    Z = 1.0 / dev.Y  # the measured impedance as the device holds it
    for uu, gg in zip(u, got):
        hit = np.flatnonzero(np.isclose(un, uu, rtol=1e-13, atol=0))
        if hit.size:
            want = Z[hit[0]].real
        else:
            i = int(np.flatnonzero(un > uu)[-1])  # un[i] > uu > un[i + 1]
            want = min(Z[i].real, Z[i + 1].real)
        assert gg == want
    with pytest.raises(ValueError, match="measured band"):
        g.frd_re_Z(dev, [un[-1] * 0.99], T)


def test_the_cli_says_which_band_the_data_cover(tmp_path):
    f = np.geomspace(0.1, 1000.0, 10)
    g.write_frd_csv(tmp_path / "m.csv", f, g.Y_continuous(BENCH, 2j * np.pi * f))
    (tmp_path / "d.json").write_text(json.dumps({"frd": "m.csv"}))
    run = subprocess.run(
        [sys.executable, "-m", "twoport", "design", "impedance", "--T", "1e-3", "--device",
         str(tmp_path / "d.json")], capture_output=True, text=True,
    )
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    lo, hi = out["measured_band_hz"]
    # Tustin's map of 0.1 Hz and 1000 Hz: f_w = arctan(pi f T)/(pi T)
    assert lo == pytest.approx(np.arctan(np.pi * 0.1 * T) / (np.pi * T), rel=1e-12)
    assert hi == pytest.approx(np.arctan(np.pi * 1000.0 * T) / (np.pi * T), rel=1e-12)
    assert out["nyquist_hz"] == 500.0 and "measured band" in out["band_note"]
