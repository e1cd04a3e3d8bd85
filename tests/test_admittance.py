"""Admittance display with a mass-damper coupling, eqs. (13)-(21), and finding 5.

Oracles: sympy (Llewellyn's (1) applied to (18) gives (20) and (21); the
numerator polynomial of Z_dA), a linear solve of the port equations (3),
(7), (13) for (16), mpmath at 60-100 digits for the limits of the bound
(21) at DC and at Nyquist, and python-control (closed PI loop poles).
"""

import control
import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

import twoport as tp

M, B, T, KP, KI = 0.1, 1.0, 1e-3, 20.0, 500.0
DEFAULT = (M, B, T, KP, KI)
#: (m, b, T, K_p, K_i): defaults; another device; K_p < K_i T/2 (Nyquist limit 0); no integrator
PARAMS = [
    DEFAULT,
    (2.0, 0.3, 1e-2, 5.0, 40.0),
    (0.1, 1.0, 1e-3, 0.1, 500.0),
    (0.1, 1.0, 1e-3, 20.0, 0.0),
]


def _grid(T, n=400, lo=1e-5, top=1e-9):
    return np.geomspace(lo * np.pi / T, (1 - top) * np.pi / T, n)


def _closed_forms(w, m, b, T, K_p, K_i):
    """Z_dI, ZOH, K_PI on the unit circle from trigonometric closed forms (no z arithmetic)."""
    x = w * T / 2
    zd = b + 1j * (2 * m / T) * np.tan(x)
    zoh = np.cos(x) * np.exp(-1j * x)
    kpi = (K_p - K_i * T / 2) - 1j * (K_i * T / 2) / np.tan(x)
    return zd, zoh, kpi


# -------------------------------------------------------------- sympy: (1) -> (20) -> (21)


def test_sympy_eq_1_on_eq_18_gives_eq_20_and_21():
    Gd, Rc, tau = sp.symbols("G_d R_c tau", positive=True)  # Re(1/Z_dA), Re Z_cA, |T(z)|
    psi = sp.symbols("psi", real=True)  # angle of T(z)
    Tz = tau * sp.exp(sp.I * psi)
    P = sp.expand_complex(-Tz * 1)  # g12 g21 of (18)
    c2 = 2 * Gd * Rc - (sp.sqrt(sp.re(P) ** 2 + sp.im(P) ** 2) + sp.re(P))
    lhs_20 = sp.cos(psi) + 2 * Rc * Gd / tau
    assert sp.simplify(c2 / tau - (lhs_20 - 1)) == 0
    bound_21 = (1 - sp.cos(psi)) / (2 * Gd) * tau
    assert sp.simplify((lhs_20 - 1) * tau / (2 * Gd) - (Rc - bound_21)) == 0


def test_sympy_K_PI_and_Re_Z_dA_on_circle():
    th, Ts, Kp, Ki, m, b = sp.symbols("theta T K_p K_i m b", positive=True)
    z = sp.exp(sp.I * th)
    kpi = Kp + Ki * Ts / (z - 1)
    assert (
        sp.simplify(
            (kpi - (Kp - Ki * Ts / 2 - sp.I * (Ki * Ts / 2) * sp.cot(th / 2))).rewrite(sp.exp)
        )
        == 0
    )
    zda = m * (2 / Ts) * (z - 1) / (z + 1) + b + kpi * (z + 1) / (2 * z)
    re_zda = sp.re(sp.expand_complex(zda.rewrite(sp.cos)))
    target = b + sp.cos(th / 2) ** 2 * (Kp - Ki * Ts)
    assert sp.simplify(sp.trigsimp(re_zda - target)) == 0


# -------------------------------------------------------------- (13)-(15)


@pytest.mark.parametrize("m,b,Ts,K_p,K_i", PARAMS)
def test_K_PI_Z_dA_T_track_closed_forms(m, b, Ts, K_p, K_i):
    w = _grid(Ts, top=1e-6)
    z = tp.z_of_w(w, Ts)
    zd, zoh, kpi = _closed_forms(w, m, b, Ts, K_p, K_i)
    assert_allclose(tp.K_PI(z, K_p, K_i, Ts), kpi, rtol=1e-12)
    zda_ref = zd + kpi * zoh  # (15)
    zda = tp.Z_dA(z, m, b, Ts, K_p, K_i)
    assert_allclose(zda, zda_ref, rtol=1e-11)
    # Re Z_dA = b + cos^2(wT/2)(K_p - K_i T)
    assert_allclose(
        zda.real,
        b + np.cos(w * Ts / 2) ** 2 * (K_p - K_i * Ts),
        rtol=1e-9,
        atol=1e-12 * np.abs(zda).max(),
    )
    t = tp.T_track(z, m, b, Ts, K_p, K_i)
    assert_allclose(t, zoh * kpi / zda_ref, rtol=1e-10)  # (14)
    assert_allclose(t, 1 - zd / zda_ref, rtol=1e-9, atol=1e-13)


def test_T_track_limits():
    """Unity DC tracking with an integrator; T(z) -> real negative (180 deg) near Nyquist when
    K_p > K_i T/2."""
    z = tp.z_of_w(np.array([1e-6 * np.pi / T]), T)
    assert abs(tp.T_track(z, *DEFAULT)[0] - 1) < 1e-4
    z = tp.z_of_w(np.array([(1 - 1e-6) * np.pi / T]), T)
    t = tp.T_track(z, *DEFAULT)[0]
    assert t.real < 0 and abs(t.imag) < 1e-3 * abs(t)


def test_display_16_from_port_equations():
    """Solve F_h = Z_dI v_h + ZOH F_d, F_d = K_PI (v_h - v_com), F_meas = F_h for (v_h, F_meas)
    given (F_h, -v_com)."""
    w = np.geomspace(1.0, 0.99 * np.pi / T, 30)
    g16 = tp.admittance_display_alt_hybrid(w, *DEFAULT)
    assert g16.form == "g"
    for k, wk in enumerate(w):
        z = np.exp(1j * wk * T)
        zd = M * (2 / T) * (z - 1) / (z + 1) + B
        zoh = (z + 1) / (2 * z)
        kpi = KP + KI * T / (z - 1)
        G = np.zeros((2, 2), dtype=complex)
        for col, (F_h, minus_v_com) in enumerate([(1.0, 0.0), (0.0, 1.0)]):
            v_com = -minus_v_com
            # unknowns [v_h, F_d, F_meas]
            A = np.array([[zd, zoh, 0.0], [-kpi, 1.0, 0.0], [0.0, 0.0, 1.0]], dtype=complex)
            r = np.array([F_h, -kpi * v_com, F_h], dtype=complex)
            v_h, F_d, F_meas = np.linalg.solve(A, r)
            G[:, col] = [v_h, F_meas]
        assert_allclose(g16.p[:, :, k], G, rtol=1e-10, atol=1e-14)
        # and the printed entries of (16)
        assert_allclose(
            G,
            [[1 / (zd + kpi * zoh), -zoh * kpi / (zd + kpi * zoh)], [1, 0]],
            rtol=1e-10,
            atol=1e-14,
        )


# -------------------------------------------------------------- coupling (17)


@pytest.mark.parametrize("m_c,b_c,Ts", [(0.5, 3.0, 1e-3), (1e-3, 0.2, 1e-2), (np.inf, 7.0, 1e-3)])
def test_Y_cA_on_circle(m_c, b_c, Ts):
    w = _grid(Ts)
    z = tp.z_of_w(w, Ts)
    tau = 0.0 if np.isinf(m_c) else Ts / (2 * m_c)
    y_ref = (1 / b_c - tau) - 1j * tau / np.tan(w * Ts / 2)
    y = tp.Y_cA(z, m_c, b_c, Ts)
    assert y.shape == z.shape
    assert_allclose(y, y_ref, rtol=1e-12, atol=1e-15)
    assert_allclose(tp.Z_cA(z, m_c, b_c, Ts), 1 / y_ref, rtol=1e-12)


def test_Y_cA_pure_damper():
    z = tp.z_of_w(_grid(T, n=50), T)
    assert np.all(tp.Y_cA(z, np.inf, 4.0, T) == 0.25)
    assert np.all(tp.Z_cA(z, np.inf, 4.0, T) == 4.0)


def test_Re_Z_cA_vanishes_at_dc_for_finite_mass():
    """Finding 5: Re Z_cA -> 0 as w -> 0 for finite m_c (Re Z_cA = a/(a^2 + tau^2 cot^2) ~ a
    x^2/tau^2)."""
    m_c, b_c = 0.5, 3.0
    w = np.array([1e-6, 1e-4, 1e-2]) * np.pi / T
    zc = tp.Z_cA(tp.z_of_w(w, T), m_c, b_c, T)
    tau, x = T / (2 * m_c), w * T / 2
    a = 1 / b_c - tau
    assert_allclose(zc.real, a / (a * a + tau * tau / np.tan(x) ** 2), rtol=1e-10)
    assert zc.real[0] < 1e-6 and np.all(np.diff(zc.real) > 0)


# -------------------------------------------------------------- (19), (20), (21)


def test_conditions_19_20_closed_forms():
    m_c, b_c = np.inf, 4000.0
    w = _grid(T, top=1e-6)
    d = tp.conditions_19_20(w, *DEFAULT, m_c, b_c)
    zd, zoh, kpi = _closed_forms(w, *DEFAULT)
    zda = zd + kpi * zoh
    t = zoh * kpi / zda
    assert_allclose(d["re_Z_cA"], b_c, rtol=1e-14)
    assert_allclose(d["re_Y_dA"], (1 / zda).real, rtol=1e-9)
    assert_allclose(
        d["lhs_20"], np.cos(np.angle(t)) + 2 * b_c * (1 / zda).real / np.abs(t), rtol=1e-8
    )


COUPLINGS = [(np.inf, 4000.0), (np.inf, 3000.0), (np.inf, 1.0), (0.05, 4000.0)]


@pytest.mark.parametrize("m_c,b_c", COUPLINGS)
def test_conditions_20_and_21_agree_and_match_llewellyn(m_c, b_c):
    w = _grid(T, n=2000, lo=1e-4)
    d = tp.conditions_19_20(w, *DEFAULT, m_c, b_c)
    b21 = tp.bound_21(w, *DEFAULT)
    t_abs = np.abs(tp.T_track(tp.z_of_w(w, T), *DEFAULT))
    diff20 = (d["lhs_20"] - 1) * t_abs / (2 * d["re_Y_dA"])
    assert_allclose(diff20, d["re_Z_cA"] - b21, rtol=1e-7, atol=1e-9 * max(b_c, np.max(b21)))
    sel = np.abs(d["re_Z_cA"] - b21) > 1e-8 * np.maximum(np.abs(d["re_Z_cA"]), b21)
    assert np.array_equal((d["lhs_20"] >= 1)[sel], (d["re_Z_cA"] >= b21)[sel])
    g = tp.admittance_interface_alt_hybrid(w, *DEFAULT, m_c, b_c)
    _, _, c2 = tp.llewellyn_terms(g.p)
    assert_allclose(c2, t_abs * (d["lhs_20"] - 1), rtol=1e-7, atol=1e-12)


def test_verdicts_of_21_for_pure_dampers():
    """With the defaults sup(21) is the Nyquist limit 3950 N s/m: b_c = 4000 passes, 3000 fails
    (finding 5)."""
    w = _grid(T, n=3000, lo=1e-4)
    b21 = tp.bound_21(w, *DEFAULT)
    assert np.all(4000.0 >= b21)
    assert not np.all(3000.0 >= b21)
    assert np.max(b21) == pytest.approx(2 * M * (KP - KI * T / 2) / (B * T), rel=1e-9)


# -------------------------------------------------------------- bound (21) vs mpmath


def _bound21_mp(theta, m, b, T, K_p, K_i):
    """(21) as printed, evaluated from the definitions (14), (15), (5), (4) in mpmath."""
    z = mp.expj(theta)
    Tm = mp.mpf(T)
    zoh = (z + 1) / (2 * z)
    zd = m * 2 / Tm * (z - 1) / (z + 1) + b
    kpi = K_p + K_i * Tm / (z - 1)
    zda = zd + kpi * zoh
    t = zoh * kpi / zda
    return (1 - mp.cos(mp.arg(t))) * abs(t) / (2 * mp.re(1 / zda))


@pytest.mark.parametrize("params", PARAMS)
def test_bound_21_vs_mpmath(params):
    mp.mp.dps = 50
    Ts = params[2]
    w = tp.w_grid(Ts, 60)
    got = tp.bound_21(w, *params)
    ref = np.array([float(_bound21_mp(mp.mpf(float(wi * Ts)), *params)) for wi in w])
    assert_allclose(got, ref, rtol=1e-11, atol=1e-300)


@pytest.mark.parametrize("params", [p for p in PARAMS if p[4] > 0])
def test_bound_21_dc_limit_vs_mpmath(params):
    m, b, Ts, K_p, K_i = params
    mp.mp.dps = 80
    ref = _bound21_mp(mp.mpf("1e-25"), *params)
    assert tp.bound_21_dc_limit(b, Ts, K_p, K_i) == pytest.approx(float(ref), rel=1e-12)
    # and the library's own bound approaches it along the grid
    w = np.array([1e-7, 1e-6]) * np.pi / Ts
    assert_allclose(tp.bound_21(w, *params), float(ref), rtol=1e-4)


def test_bound_21_dc_limit_zero_without_integrator():
    """K_i = 0: T(1) = K_p/(b + K_p) is real and Re(1/Z_dA(1)) = 1/(b + K_p) > 0, so (21) -> 0 at
    DC."""
    mp.mp.dps = 80
    params = (0.1, 1.0, 1e-3, 20.0, 0.0)
    assert float(_bound21_mp(mp.mpf("1e-25"), *params)) < 1e-30
    assert tp.bound_21_dc_limit(1.0, 1e-3, 20.0, 0.0) == 0.0
    with pytest.raises(ValueError, match=r"b \+ K_p must be > 0"):
        tp.bound_21_dc_limit(0.0, 1e-3, 0.0, 0.0)


@pytest.mark.parametrize("params", PARAMS)
def test_bound_21_nyquist_limit_vs_mpmath(params):
    m, b, Ts, K_p, K_i = params
    mp.mp.dps = 120
    ref = _bound21_mp(mp.pi - mp.mpf("1e-30"), *params)
    lim = tp.bound_21_nyquist_limit(m, b, Ts, K_p, K_i)
    if K_p - K_i * Ts / 2 > 0:
        assert lim == pytest.approx(float(ref), rel=1e-12)
    else:
        assert lim == 0.0 and abs(float(ref)) < 1e-50


# -------------------------------------------------------------- inner loop poles


def _numerator_roots_sympy(m, b, T, K_p, K_i):
    z = sp.symbols("z")
    m, b, T, K_p, K_i = (sp.nsimplify(v) for v in (m, b, T, K_p, K_i))
    zda = m * (2 / T) * (z - 1) / (z + 1) + b + (K_p + K_i * T / (z - 1)) * (z + 1) / (2 * z)
    num, _ = sp.fraction(sp.cancel(sp.together(zda)))
    coeffs = [float(c) for c in sp.Poly(num, z).all_coeffs()]
    return np.sort_complex(np.roots(coeffs))


@pytest.mark.parametrize("params", PARAMS)
def test_inner_loop_poles_are_zeros_of_Z_dA(params):
    poles = tp.inner_loop_poles(*params)
    ref = _numerator_roots_sympy(*params)
    assert poles.size == ref.size == (3 if params[4] > 0 else 2)
    assert_allclose(poles, ref, rtol=1e-9, atol=1e-12)
    m, b, Ts, K_p, K_i = params
    for p in poles:
        zd = m * (2 / Ts) * (p - 1) / (p + 1) + b
        kz = (K_p + K_i * Ts / (p - 1)) * (p + 1) / (2 * p)
        assert abs(zd + kz) <= 1e-9 * (abs(zd) + abs(kz))


@pytest.mark.parametrize("params", PARAMS)
def test_inner_loop_poles_match_python_control_closed_loop(params):
    m, b, Ts, K_p, K_i = params
    zoh = control.tf([1.0, 1.0], [2.0, 0.0], dt=Ts)
    y_d = control.tf([Ts, Ts], [2 * m + b * Ts, -(2 * m - b * Ts)], dt=Ts)
    if K_i > 0:
        kpi = control.tf([K_p, K_i * Ts - K_p], [1.0, -1.0], dt=Ts)
    else:
        kpi = control.tf([K_p], [1.0], dt=Ts)
    closed = control.feedback(zoh * kpi * y_d, 1)  # T(z) = L/(1 + L)
    cl_poles = np.sort_complex(closed.poles())
    assert_allclose(tp.inner_loop_poles(*params), cl_poles, rtol=1e-8, atol=1e-10)


def test_default_inner_loop_is_stable():
    assert np.max(np.abs(tp.inner_loop_poles(*DEFAULT))) < 1
