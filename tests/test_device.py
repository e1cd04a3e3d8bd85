"""The benchmark device, eqs. (3)-(7).

Oracles: closed forms on the unit circle (``Z_dI = b + j (2m/T) tan(wT/2)``,
``ZOH = cos(wT/2) exp(-jwT/2)``), mpmath for the extreme ends of the band,
the continuous-time limit T -> 0 with the known Tustin warping error, and a
linear solve of the port equations for the hybrid matrix (7).
"""

import mpmath as mp
import numpy as np
import pytest
from numpy.testing import assert_allclose

import twoport as tp

PARAMS = [(0.1, 1.0, 1e-3), (2.0, 0.05, 1e-2), (1e-3, 30.0, 1e-4), (0.5, 0.0, 1e-3)]


def _grid(T, n=500, top=1e-9):
    return np.geomspace(1e-5 * np.pi / T, (1 - top) * np.pi / T, n)


@pytest.mark.parametrize("m,b,T", PARAMS)
def test_re_Z_dI_equals_b_on_the_circle(m, b, T):
    w = _grid(T)
    Z = tp.Z_dI(tp.z_of_w(w, T), m, b, T)
    # Tustin's s is exactly imaginary on the circle, and the library evaluates it so: no rounding in
    # Re
    assert np.all(Z.real == b)


@pytest.mark.parametrize("m,b,T", PARAMS)
def test_Z_dI_closed_form_on_circle(m, b, T):
    w = _grid(T)
    Z = tp.Z_dI(tp.z_of_w(w, T), m, b, T)
    assert_allclose(Z.imag, (2 * m / T) * np.tan(w * T / 2), rtol=1e-13)
    assert_allclose(tp.Y_dI(tp.z_of_w(w, T), m, b, T) * Z, 1.0, rtol=1e-14)


def test_Z_dI_extremes_vs_mpmath():
    mp.mp.dps = 40
    m, b, T = 0.1, 1.0, 1e-3
    w = np.array([1e-9, 1e-3, 0.5, 0.999, 1 - 1e-6, 1 - 1e-9]) * np.pi / T
    Z = tp.Z_dI(tp.z_of_w(w, T), m, b, T)
    theta = w * T  # the angle the library actually receives (rounded product)
    for th, Zi in zip(theta, Z):
        z = mp.expj(mp.mpf(float(th)))
        ref = complex(m * (2 / mp.mpf(T)) * (z - 1) / (z + 1) + b)
        # the float z = exp(j theta) fixes theta only to ~ulp(pi) near Nyquist: allow that
        # conditioning
        tol = 1e-14 + 4 * np.spacing(np.pi) / (np.pi - th)
        assert abs(Zi - ref) <= tol * abs(ref)
        assert abs(Zi.real - b) <= 1e-14 * abs(ref)


def test_Y_dI_converges_to_continuous_as_T_to_0():
    """|Y_dI - 1/(jwm + b)| ~ m w^3 T^2/12 |Y|^2: Tustin's frequency warping 2/T tan(wT/2) - w =
    w^3 T^2/12 + ..."""
    m, b, w = 0.1, 1.0, 10.0
    yc = tp.Y_d_continuous(1j * w, m, b)
    assert_allclose(yc, 1.0 / (1j * w * m + b), rtol=1e-15)
    errs = []
    for T in (1e-2, 1e-3, 1e-4, 1e-5):
        yd = tp.Y_dI(tp.z_of_w(w, T), m, b, T)[0]
        err = abs(yd - yc)
        pred = m * w**3 * T**2 / 12 * abs(yc) ** 2
        assert err == pytest.approx(pred, rel=2e-2)
        errs.append(err)
    assert errs[-1] < 1e-9 * abs(yc)


def test_Y_dI_passive_and_dc_gain():
    m, b, T = 0.1, 1.0, 1e-3
    w = _grid(T)
    y = tp.Y_dI(tp.z_of_w(w, T), m, b, T)
    assert np.all(y.real > 0)  # Tustin preserves passivity of 1/(ms + b)
    assert (
        abs(y[0] - 1 / b) <= 1.001 * w[0] * m / b**2
    )  # DC gain 1/b, departing as |1/(b + j w m) - 1/b|
    # Re Y_dI = b/|Z_dI|^2 with |Z_dI|^2 = b^2 + (2m/T)^2 tan^2(wT/2)
    assert_allclose(y.real, b / (b**2 + (2 * m / T) ** 2 * np.tan(w * T / 2) ** 2), rtol=1e-12)


def test_Y_dI_off_circle_matches_rational_function():
    m, b, T = 0.1, 1.0, 1e-3
    z = np.array([0.3 + 0.4j, 1.5 - 0.2j, -0.5 + 0.0j, 2j])
    ref = T * (z + 1) / ((2 * m + b * T) * z - (2 * m - b * T))
    assert_allclose(tp.Y_dI(z, m, b, T), ref, rtol=1e-13)
    assert_allclose(tp.Z_dI(z, m, b, T), 1 / ref, rtol=1e-13)


@pytest.mark.parametrize("m,b,T", PARAMS)
def test_hybrid_matrix_7_entries(m, b, T):
    w = _grid(T, n=200)
    hp = tp.impedance_display_hybrid(w, m, b, T)
    assert hp.form == "h" and hp.p.shape == (2, 2, w.size)
    assert_allclose(hp.w, w, rtol=0)
    x = w * T / 2
    assert_allclose(hp.p[0, 0], b + 1j * (2 * m / T) * np.tan(x), rtol=1e-13)
    assert_allclose(hp.p[0, 1], np.cos(x) * np.exp(-1j * x), rtol=1e-13)
    assert np.all(hp.p[1, 0] == -1.0)
    assert np.all(hp.p[1, 1] == 0.0)


def test_hybrid_matrix_7_from_port_equations():
    """Solve F_h = Z_dI v_h + ZOH F_d, v_d = v_h for the outputs (F_h, -v_d) given the inputs
    (v_h, F_d)."""
    m, b, T = 0.1, 1.0, 1e-3
    w = np.geomspace(1.0, 0.99 * np.pi / T, 25)
    hp = tp.impedance_display_hybrid(w, m, b, T)
    for k, wk in enumerate(w):
        z = np.exp(1j * wk * T)
        zd = m * (2 / T) * (z - 1) / (z + 1) + b
        zoh = (z + 1) / (2 * z)
        H = np.zeros((2, 2), dtype=complex)
        for col, (v_h, F_d) in enumerate([(1.0, 0.0), (0.0, 1.0)]):
            # unknowns [F_h, v_d]
            A = np.array([[1.0, 0.0], [0.0, 1.0]], dtype=complex)
            r = np.array([zd * v_h + zoh * F_d, v_h], dtype=complex)
            F_h, v_d = np.linalg.solve(A, r)
            H[:, col] = [F_h, -v_d]
        assert_allclose(hp.p[:, :, k], H, rtol=1e-11, atol=1e-14)
    # the same network as an impedance matrix does not exist (h22 = 0), but as G it does:
    g = hp.to("g").p
    # G = H^-1 = [[0, -1], [1/ZOH, Z_dI/ZOH]]
    z = np.exp(1j * w * T)
    zd = m * (2 / T) * (z - 1) / (z + 1) + b
    zoh = (z + 1) / (2 * z)
    assert_allclose(g[0, 1], -1.0, rtol=1e-12)
    assert_allclose(g[1, 1], zd / zoh, rtol=1e-10)
    with pytest.raises(ValueError, match="conversion does not exist"):
        hp.to("z")


def test_impedance_display_alone_is_not_unconditionally_stable_checkably():
    """(7) has h22 = 0, so 2 Re h11 Re h22 = 0 < |h12 h21| + Re(h12 h21) = |ZOH| - Re ZOH > 0:
    the bare display fails (1)."""
    m, b, T = 0.1, 1.0, 1e-3
    w = np.geomspace(1.0, 0.99 * np.pi / T, 50)
    hp = tp.impedance_display_hybrid(w, m, b, T)
    _, _, c2 = tp.llewellyn_terms(hp.p)
    x = w * T / 2
    assert_allclose(
        c2, -np.cos(x) * 2 * np.sin(x / 2) ** 2, rtol=1e-12
    )  # -(cos x - cos^2 x), cancellation-free
    assert not tp.is_unconditionally_stable(hp.p, w)
