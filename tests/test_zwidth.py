"""Z-width (Sections II.D, IV): impedances presented with a free and a rigid environment.

Oracles: the closed forms derived by hand from (9) and (18) (listed in each
test), and a direct 4x4 linear solve of the port equations with a load.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import twoport as tp
from _oracles import solve_port1

M, B, T, KP, KI = 0.1, 1.0, 1e-3, 20.0, 500.0
W = np.geomspace(1e-4 * np.pi / T, (1 - 1e-6) * np.pi / T, 300)


def _z(w):
    return np.exp(1j * w * T)


def _Z_dI(z):
    return M * (2 / T) * (z - 1) / (z + 1) + B


def _ZOH(z):
    return (z + 1) / (2 * z)


def _Z_cI(z, k_c, b_c):
    return b_c + k_c * T / (z - 1)


def _Z_dA(z):
    return _Z_dI(z) + (KP + KI * T / (z - 1)) * _ZOH(z)


def _Z_cA(z, m_c, b_c):
    return 1.0 / (1.0 / b_c + (0.0 if np.isinf(m_c) else T / (m_c * (z - 1))))


@pytest.mark.parametrize("k_c,b_c", [(5000.0, 8.0), (0.0, 2.0), (2000.0, 6.0)])
def test_impedance_interface_zwidth(k_c, b_c):
    zw = tp.impedance_zwidth(W, M, B, T, k_c, b_c)
    z = _z(W)
    # free environment (F_e = 0): F_h = Z_dI v_h
    assert_allclose(zw.Z_free, _Z_dI(z), rtol=1e-10)
    # rigid environment (v_e = 0): F_e = Z_cI v_h, F_h = (Z_dI + ZOH Z_cI) v_h
    assert_allclose(zw.Z_rigid, _Z_dI(z) + _ZOH(z) * _Z_cI(z, k_c, b_c), rtol=1e-10)
    assert_allclose(zw.w, W, rtol=0)
    assert_allclose(zw.ratio, np.abs(zw.Z_rigid) / np.abs(zw.Z_free), rtol=1e-15)
    assert_allclose(
        tp.zwidth_db(zw), 20 * np.log10(np.abs(zw.Z_rigid / zw.Z_free)), rtol=1e-12, atol=1e-12
    )


@pytest.mark.parametrize("m_c,b_c", [(np.inf, 4000.0), (0.05, 4000.0), (2.0, 50.0)])
def test_admittance_interface_zwidth(m_c, b_c):
    zw = tp.admittance_zwidth(W, M, B, T, KP, KI, m_c, b_c)
    z = _z(W)
    zda = _Z_dA(z)
    t = _ZOH(z) * (KP + KI * T / (z - 1)) / zda
    # rigid (v_e = 0): v_h = F_h/Z_dA
    assert_allclose(zw.Z_rigid, zda, rtol=1e-9)
    # free (F_e = 0): -v_e = -F_h/Z_cA, v_h = F_h/Z_dA + T F_h/Z_cA
    assert_allclose(1 / zw.Z_free, 1 / zda + t / _Z_cA(z, m_c, b_c), rtol=1e-9)


@pytest.mark.parametrize(
    "Z_env",
    [lambda z: 50.0 + 2000.0 * T / (z - 1), lambda z: 0.5 + 0.0 * z, lambda z: 3e4 + 0.0 * z],
)
def test_finite_passive_environment_impedance_interface(Z_env):
    """A spring-damper environment (or a damper): input impedance by a direct linear solve of (9)
    with the load."""
    k_c, b_c = 5000.0, 8.0
    tpo = tp.impedance_interface_hybrid(W, M, B, T, k_c, b_c)
    zl = Z_env(_z(W))
    got = tpo.input_impedance(Z_L=zl)
    ref = np.array([solve_port1(tpo.p[:, :, k], "h", zl[k], drive="effort") for k in range(W.size)])
    assert_allclose(got, ref, rtol=1e-9)
    # closed form: the coupling in series with the load (same force, velocities add), behind the
    # display
    z = _z(W)
    zc = _Z_cI(z, k_c, b_c)
    series = 1 / (1 / zc + 1 / zl)
    assert_allclose(got, _Z_dI(z) + _ZOH(z) * series, rtol=1e-9)


@pytest.mark.parametrize("Z_env", [lambda z: 50.0 + 2000.0 * T / (z - 1), lambda z: 0.5 + 0.0 * z])
def test_finite_passive_environment_admittance_interface(Z_env):
    m_c, b_c = np.inf, 4000.0
    tpo = tp.admittance_interface_alt_hybrid(W, M, B, T, KP, KI, m_c, b_c)
    zl = Z_env(_z(W))
    got = tpo.input_impedance(Z_L=zl)
    ref = np.array([solve_port1(tpo.p[:, :, k], "g", zl[k], drive="effort") for k in range(W.size)])
    assert_allclose(got, ref, rtol=1e-9)


def test_z_width_of_arbitrary_two_port_is_free_and_rigid_solve():
    rng = np.random.default_rng(30)
    n = 50
    p = rng.normal(size=(2, 2, n)) + 1j * rng.normal(size=(2, 2, n)) + 2 * np.eye(2)[:, :, None]
    w = np.linspace(1.0, 2.0, n)
    for form in ("z", "y", "h", "g"):
        zw = tp.z_width(tp.TwoPort(p, form, w))
        free = np.array([solve_port1(p[:, :, k], form, 0.0, drive="effort") for k in range(n)])
        rigid = np.array([solve_port1(p[:, :, k], form, np.inf, drive="effort") for k in range(n)])
        assert_allclose(zw.Z_free, free, rtol=1e-9, err_msg=form)
        assert_allclose(zw.Z_rigid, rigid, rtol=1e-9, err_msg=form)


# ------------------------------------------------------------------ sweeps


def test_impedance_zwidth_sweep_matches_individual_designs():
    values = [0.5, 1.0, 2.0]
    sw = tp.impedance_zwidth_sweep(M, B, T, "b", values, n=200)
    assert sw.param == "b" and list(sw.values) == values
    for b_, d, zw in zip(values, sw.designs, sw.zwidths):
        # the stiffest coupling scales as 2 KAPPA_STAR b/T (closed form of the design chapter)
        assert_allclose(d.k_c_max, 2 * tp.KAPPA_STAR * b_ / T, rtol=1e-12)
        w = tp.w_grid(T, 200)
        assert_allclose(zw.w, w)
        # rtol 1e-8: the direct z formulas here lose ~1e-9 next to Nyquist, where z + 1 -> 0
        assert_allclose(
            zw.Z_rigid,
            _Z_dI(_z(w)) + (b_ - B) + _ZOH(_z(w)) * _Z_cI(_z(w), d.k_c_max, d.b_c),
            rtol=1e-8,
        )


def test_impedance_zwidth_sweep_over_T_uses_each_band():
    sw = tp.impedance_zwidth_sweep(M, B, T, "T", [0.5e-3, 2e-3], n=100)
    for T_, zw in zip(sw.values, sw.zwidths):
        assert zw.w.max() < np.pi / T_ and zw.w.min() > 0


def test_admittance_zwidth_sweep_floor_is_the_nyquist_limit():
    sw = tp.admittance_zwidth_sweep(M, B, T, KP, KI, "K_p", [5.0, 20.0, 80.0], n=200)
    for kp, d, zw in zip(sw.values, sw.designs, sw.zwidths):
        assert_allclose(d.b_c_min, 2 * M * (kp - KI * T / 2) / (B * T), rtol=1e-9)
        w = tp.w_grid(T, 200)
        zda = _Z_dI(_z(w)) + (kp + KI * T / (_z(w) - 1)) * _ZOH(_z(w))
        assert_allclose(zw.Z_rigid, zda, rtol=1e-8)


def test_sweeps_report_infeasible_points_and_bad_names():
    sw = tp.admittance_zwidth_sweep(M, B, T, KP, KI, "b", [0.0, 1.0], n=50)
    assert sw.zwidths[0] is None and not sw.designs[0].feasible
    assert sw.zwidths[1] is not None
    with pytest.raises(ValueError, match="vary must be one of"):
        tp.impedance_zwidth_sweep(M, B, T, "k_c", [1.0])
