"""Discretisation: Tustin (4), the rectangular rule (8)/(17), the ZOH approximation (5), grids.

Oracles: sympy (closed forms on the unit circle), mpmath at 50 digits (the
precise ``z - 1`` and ``z + 1``), python-control (``sample_system`` with the
Tustin / forward-Euler / ZOH methods, and ``frequency_response`` of
``device_tf``).
"""

import math

import control
import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

import twoport as tp

M, B, T = 0.1, 1.0, 1e-3


def _grid(T, n=400, top=1e-6):
    """A log grid inside (0, pi/T) built here (not with w_grid)."""
    return np.geomspace(1e-5 * np.pi / T, (1 - top) * np.pi / T, n)


# ------------------------------------------------------------------ Tustin


def test_sympy_tustin_maps_unit_circle_to_imaginary_axis():
    th, Ts = sp.symbols("theta T", positive=True)
    z = sp.exp(sp.I * th)
    s = (2 / Ts) * (z - 1) / (z + 1)
    target = sp.I * (2 / Ts) * sp.tan(th / 2)
    assert sp.simplify((s - target).rewrite(sp.exp)) == 0
    # hence Re s = 0 on the circle
    assert sp.simplify(sp.re(sp.expand_complex(s.rewrite(sp.cos)))) == 0


@pytest.mark.parametrize("Ts", [1e-3, 0.25, 1.0 / 3.0])
def test_tustin_on_circle_numeric(Ts):
    w = _grid(Ts)
    s = tp.tustin(tp.z_of_w(w, Ts), Ts)
    ref = (2.0 / Ts) * np.tan(w * Ts / 2)
    assert_allclose(s.imag, ref, rtol=1e-13)
    assert np.all(np.abs(s.real) <= 1e-15 * np.abs(s))


def test_tustin_maps_left_half_plane_into_unit_disc_and_inverts():
    rng = np.random.default_rng(20)
    s = -rng.uniform(1e-3, 5e3, 300) + 1j * rng.uniform(-5e3, 5e3, 300)
    z = (1 + s * T / 2) / (1 - s * T / 2)  # inverse of s = (2/T)(z-1)/(z+1)
    assert np.all(np.abs(z) < 1)
    assert_allclose(tp.tustin(z, T), s, rtol=1e-11)


def test_sympy_tustin_form_of_eq_4():
    z, m, b, Ts = sp.symbols("z m b T", positive=True)
    s = (2 / Ts) * (z - 1) / (z + 1)
    y4 = 1 / (m * s + b)
    printed = Ts * (z + 1) / ((2 * m + b * Ts) * z - (2 * m - b * Ts))
    assert sp.cancel(y4 - printed) == 0


def test_Y_dI_equals_rational_form_numerically():
    w = _grid(T, top=1e-3)
    z = np.exp(1j * w * T)
    ref = T * (z + 1) / ((2 * M + B * T) * z - (2 * M - B * T))
    assert_allclose(tp.Y_dI(z, M, B, T), ref, rtol=1e-11)


def test_tustin_of_eq_3_matches_python_control_sample_system():
    yc = control.tf([1.0], [M, B])
    yd = control.sample_system(yc, T, method="tustin")
    w = _grid(T, top=1e-3)
    z = np.exp(1j * w * T)
    assert_allclose(tp.Y_dI(z, M, B, T), yd(z), rtol=1e-11)


def test_rectangular_rule_is_forward_euler_and_zoh_integrator():
    """``1/s -> T/(z - 1)``: python-control's forward-Euler and exact ZOH discretisations of 1/s
    agree."""
    w = _grid(T, top=1e-3)
    z = np.exp(1j * w * T)
    integ = control.tf([1.0], [1.0, 0.0])
    for method in ("euler", "zoh"):
        d = control.sample_system(integ, T, method=method)
        assert_allclose(1.0 / tp.rectangular(z, T), d(z), rtol=1e-10, err_msg=method)
    assert_allclose(tp.rectangular(z, T), (z - 1) / T, rtol=1e-9)


# --------------------------------------------------------------------- ZOH (5)


def test_sympy_zoh_on_circle():
    th = sp.symbols("theta", positive=True)
    z = sp.exp(sp.I * th)
    zoh = (z + 1) / (2 * z)
    assert sp.simplify((zoh - sp.cos(th / 2) * sp.exp(-sp.I * th / 2)).rewrite(sp.exp)) == 0
    # |ZOH| -> 0 at Nyquist and ZOH -> 1 at DC
    assert sp.limit(sp.cos(th / 2), th, sp.pi) == 0
    assert sp.simplify(zoh.subs(th, 0)) == 1


@pytest.mark.parametrize("Ts", [1e-3, 0.5])
def test_zoh_on_circle_closed_form(Ts):
    w = _grid(Ts, top=1e-9)
    got = tp.ZOH(tp.z_of_w(w, Ts))
    ref = np.cos(w * Ts / 2) * np.exp(-0.5j * w * Ts)
    assert_allclose(got, ref, rtol=1e-13)


def test_zoh_nyquist_and_dc_limits():
    for d in (1e-3, 1e-6, 1e-9):
        w = (1 - d) * np.pi / T
        h = tp.ZOH(tp.z_of_w(w, T))[0]
        # |ZOH| = sin(d pi/2) -> 0, phase = -(1-d) pi/2 -> -90 deg
        assert abs(h) == pytest.approx(math.sin(d * math.pi / 2), rel=1e-6)
        assert abs(np.degrees(np.angle(h)) + 90.0) <= 90.0 * d * 1.0001
    h = tp.ZOH(tp.z_of_w(1e-6 * np.pi / T, T))[0]
    assert abs(h - 1) < 2e-6
    # unity steady-state gain, monotone magnitude and phase on the band
    w = _grid(T)
    h = tp.ZOH(tp.z_of_w(w, T))
    assert np.all(np.diff(np.abs(h)) < 0) and np.all(np.diff(np.angle(h)) < 0)


def test_zoh_off_circle_is_plain_formula():
    z = np.array([0.5 + 0.2j, 2.0 - 1.0j, -0.3j])
    assert_allclose(tp.ZOH(z), (z + 1) / (2 * z), rtol=1e-15)


def test_zoh_exact_equals_direct_formula():
    w = np.concatenate([np.geomspace(1e-2, 10.0, 50) / T, [2 * np.pi / T, 3.0 * np.pi / T]])
    x = w * T
    direct = (1 - np.exp(-1j * x)) / (1j * x)
    assert_allclose(tp.zoh_exact(w, T), direct, rtol=1e-12, atol=1e-15)
    assert tp.zoh_exact(0.0, T) == 1.0
    # zero of the true hold at the sampling frequency
    assert abs(tp.zoh_exact(2 * np.pi / T, T)) < 1e-15


def test_zoh_exact_small_argument_vs_mpmath():
    mp.mp.dps = 50
    w = np.geomspace(1e-9, 1e-2, 30) / T
    got = tp.zoh_exact(w, T)
    ref = []
    for wi in w:
        x = mp.mpf(float(wi)) * mp.mpf(T)
        ref.append(complex((1 - mp.expj(-x)) / (mp.mpc(0, 1) * x)))
    assert_allclose(got, np.array(ref), rtol=1e-14)


def test_zoh_exact_and_eq_5_share_linear_phase():
    w = _grid(T, top=1e-3)
    ex = tp.zoh_exact(w, T)
    ap = tp.ZOH(tp.z_of_w(w, T))
    assert_allclose(np.angle(ex), -w * T / 2, rtol=1e-12)
    assert_allclose(np.angle(ap), -w * T / 2, rtol=1e-12)
    x = w * T / 2
    assert_allclose(np.abs(ex) / np.abs(ap), (np.sin(x) / x) / np.cos(x), rtol=1e-11)


# ------------------------------------------------------------------- grids


@pytest.mark.parametrize("spacing", ["log", "linear"])
@pytest.mark.parametrize("Ts", [1e-3, 0.7, 1.0 / 3.0, 1e-6])
@pytest.mark.parametrize("n", [2, 3, 2000])
def test_w_grid_is_open(spacing, Ts, n):
    w = tp.w_grid(Ts, n, spacing=spacing)
    assert w.shape == (n,)
    assert np.all(w > 0) and np.all(w < np.pi / Ts)
    assert np.all(np.diff(w) > 0)
    tp.z_of_w(w, Ts)  # the library accepts every point


def test_w_grid_spacings():
    n = 10
    lin = tp.w_grid(T, n, spacing="linear")
    h = np.pi / T / n
    assert_allclose(lin, (np.arange(n) + 0.5) * h, rtol=1e-15)
    assert_allclose(np.diff(lin), h, rtol=1e-10)
    lg = tp.w_grid(T, n)
    ratios = lg[1:] / lg[:-1]
    assert_allclose(ratios, ratios[0], rtol=1e-12)
    assert lg[0] == pytest.approx(1e-5 * np.pi / T, rel=1e-15)
    assert lg[-1] == pytest.approx((1 - 1e-9) * np.pi / T, rel=1e-15)
    lg2 = tp.w_grid(T, n, w_min=0.999 * np.pi / T)
    assert lg2[0] == pytest.approx(0.999 * np.pi / T, rel=1e-15) and lg2[-1] < np.pi / T


def test_z_of_w():
    w = np.array([1.0, 100.0, 3000.0])
    assert_allclose(tp.z_of_w(w, T), np.exp(1j * w * T), rtol=1e-15)
    assert tp.z_of_w(5.0, T).shape == (1,)


# ----------------------------------------------------- precise z - 1 and z + 1

mp.mp.dps = 50


def _mp_expj_pm1(theta, sign):
    v = mp.expj(mp.mpf(float(theta))) + sign
    return complex(v)


def test_z_minus_1_tiny_angles_vs_mpmath():
    th = np.geomspace(1e-12, 1e-1, 60)
    z = np.exp(1j * th)
    got = tp.z_minus_1(z)
    ref = np.array([_mp_expj_pm1(t, -1) for t in th])
    assert_allclose(got.real, ref.real, rtol=2e-15)
    assert_allclose(got.imag, ref.imag, rtol=2e-15)
    # the plain difference loses the real part entirely at the small end
    assert np.all((z - 1).real[:10] == 0.0) and np.all(got.real[:10] < 0)


def test_z_plus_1_vs_mpmath():
    # at tiny angles (trivially precise) and approaching Nyquist, where the real part
    # 2cos^2(theta/2)
    # is lost by the plain sum.  Near pi the float z itself only fixes theta to ~ulp(pi), so the
    # achievable relative accuracy is ~ulp(pi)/(pi - theta); the bound below is that plus 2e-15.
    th = np.concatenate([np.geomspace(1e-12, 1e-1, 30), np.pi - np.geomspace(1e-1, 1e-7, 30)])
    z = np.exp(1j * th)
    got = tp.z_plus_1(z)
    ref = np.array([_mp_expj_pm1(t, +1) for t in th])
    tol = 2e-15 + 4.0 * np.spacing(np.pi) / (np.pi - th)
    assert np.all(np.abs(got - ref) <= tol * np.abs(ref))
    assert np.all(np.abs(got.real - ref.real) <= tol * np.abs(ref.real))


def test_z_pm_1_off_circle_is_plain_difference():
    z = np.array([0.5 + 0.2j, 2.0 - 1.0j, 1e-3 + 0j, -3.0 + 0j])
    assert np.all(tp.z_minus_1(z) == z - 1)
    assert np.all(tp.z_plus_1(z) == z + 1)


# ----------------------------------------------------------- python-control


def test_device_tf_matches_numpy_to_1e12():
    tfs = tp.device_tf(M, B, T)
    for name in ("Y_dI", "Z_dI", "ZOH"):
        assert tfs[name].dt == T
    w = tp.w_grid(T, 200, spacing="linear")
    z = tp.z_of_w(w, T)
    lib = {"Y_dI": tp.Y_dI(z, M, B, T), "Z_dI": tp.Z_dI(z, M, B, T), "ZOH": tp.ZOH(z)}
    for name, sys in tfs.items():
        fr = control.frequency_response(sys, w)
        assert_allclose(fr.omega, w, rtol=1e-15)
        assert_allclose(fr.complex, lib[name], rtol=1e-12, err_msg=name)
        assert_allclose(sys(z), lib[name], rtol=1e-12, err_msg=name)
    # Y_dI Z_dI = 1 as systems
    prod = control.minreal(tfs["Y_dI"] * tfs["Z_dI"], verbose=False)
    assert_allclose(prod(z), 1.0, rtol=1e-12)
    # the device's discrete pole (2m - bT)/(2m + bT) is inside the unit circle
    assert_allclose(tfs["Y_dI"].poles(), [(2 * M - B * T) / (2 * M + B * T)], rtol=1e-14)
