"""Impedance display with a spring-damper coupling, eqs. (8)-(12), and erratum 1.

Oracles: sympy (Llewellyn's (1) applied to (9) gives (11) and (12) only with
the lower-left entry -1; the closed forms on the unit circle), numpy closed
forms, mpmath evaluations of the definitions.
"""

import mpmath as mp
import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose

import twoport as tp

M, B, T = 0.1, 1.0, 1e-3


def _grid(T, n=600, lo=1e-5, top=1e-9):
    return np.geomspace(lo * np.pi / T, (1 - top) * np.pi / T, n)


# -------------------------------------------------------------- sympy: (1) -> (11) -> (12)


def _llewellyn_second_condition(h11_re, h22_re, h12, h21):
    """lhs - rhs of the second inequality of (1), symbolically."""
    P = sp.expand_complex(h12 * h21)
    return 2 * h11_re * h22_re - (sp.sqrt(sp.re(P) ** 2 + sp.im(P) ** 2) + sp.re(P))


def test_sympy_eq_1_on_eq_9_gives_eq_11_and_12_with_minus_one():
    R, G, rho = sp.symbols("R G rho", positive=True)  # Re Z_dI, Re(1/Z_cI), |ZOH|
    phi = sp.symbols("phi", real=True)  # angle of ZOH
    zoh = rho * sp.exp(sp.I * phi)
    c2 = _llewellyn_second_condition(R, G, zoh, -1)
    lhs_11 = sp.cos(phi) + 2 * R * G / rho  # (11): lhs_11 >= 1
    assert sp.simplify(c2 / rho - (lhs_11 - 1)) == 0
    # (12): dividing (11) - 1 by 2 Re Z_dI / |ZOH| > 0
    bound = (1 - sp.cos(phi)) / (2 * R) * rho
    assert sp.simplify((lhs_11 - 1) * rho / (2 * R) - (G - bound)) == 0


def test_sympy_printed_plus_one_gives_minus_cos():
    R, G, rho = sp.symbols("R G rho", positive=True)
    phi = sp.symbols("phi", real=True)
    zoh = rho * sp.exp(sp.I * phi)
    c2_printed = _llewellyn_second_condition(R, G, zoh, +1)
    # with +1: -cos(angle ZOH) + 2 R G/|ZOH| >= 1, not (11)
    assert sp.simplify(c2_printed / rho - (-sp.cos(phi) + 2 * R * G / rho - 1)) == 0
    lhs_11 = sp.cos(phi) + 2 * R * G / rho
    assert (
        sp.simplify(c2_printed / rho - (lhs_11 - 1) + 2 * sp.cos(phi)) == 0
    )  # differs by 2 cos(phi) != 0


def test_sympy_bound_12_closed_form_on_circle():
    th, b = sp.symbols("theta b", positive=True)
    z = sp.exp(sp.I * th)
    zoh = sp.expand_complex(((z + 1) / (2 * z)).rewrite(sp.cos))
    re_zoh = sp.simplify(sp.re(zoh))
    abs2 = sp.simplify(sp.re(zoh) ** 2 + sp.im(zoh) ** 2)
    assert sp.simplify(re_zoh - sp.cos(th / 2) ** 2) == 0
    assert sp.simplify(abs2 - sp.cos(th / 2) ** 2) == 0
    # for theta in (0, pi): |ZOH| = cos(theta/2) > 0, so |ZOH| - Re ZOH = cos(theta/2)(1 -
    # cos(theta/2))
    u = sp.cos(th / 2)
    bound = (u - re_zoh) / (2 * b)
    assert sp.simplify(bound - (1 - u) * u / (2 * b)) == 0


def test_sympy_Z_cI_on_circle():
    th, k, bc, Ts = sp.symbols("theta k_c b_c T", positive=True)
    z = sp.exp(sp.I * th)
    zc = bc + k / ((z - 1) / Ts)  # (8)
    target = (bc - k * Ts / 2) - sp.I * (k * Ts / 2) * sp.cot(th / 2)
    assert sp.simplify((zc - target).rewrite(sp.exp)) == 0


# ---------------------------------------------------------------- numeric (8)


@pytest.mark.parametrize(
    "k_c,b_c,Ts", [(5000.0, 8.0, 1e-3), (10.0, 0.1, 1e-2), (0.0, 2.0, 1e-3), (3e4, 0.0, 1e-4)]
)
def test_Z_cI_and_conductance_on_circle(k_c, b_c, Ts):
    w = _grid(Ts)
    x = w * Ts / 2
    a, K = b_c - k_c * Ts / 2, k_c * Ts / 2
    zc = tp.Z_cI(tp.z_of_w(w, Ts), k_c, b_c, Ts)
    assert_allclose(zc.real, a, rtol=1e-12, atol=1e-12 * np.abs(zc).max())
    assert_allclose(zc.imag, -K / np.tan(x), rtol=1e-12, atol=1e-300)
    cc = tp.coupling_conductance(w, k_c, b_c, Ts)
    assert_allclose(cc, a / (a * a + K * K / np.tan(x) ** 2), rtol=1e-11)


def test_Z_cI_off_circle_rational():
    z = np.array([0.5 + 0.5j, 2.0 + 0j, -1.0 + 0.1j])
    assert_allclose(tp.Z_cI(z, 300.0, 2.0, T), 2.0 + 300.0 * T / (z - 1), rtol=1e-14)


# ---------------------------------------------------------------- bound (12)


@pytest.mark.parametrize("m", [1e-3, 0.1, 10.0])
@pytest.mark.parametrize("b,Ts", [(1.0, 1e-3), (0.05, 1e-2), (40.0, 1e-4)])
def test_bound_12_equals_closed_form(m, b, Ts):
    w = tp.w_grid(Ts)  # the library's own default grid, up to (1 - 1e-9) pi/T
    b12 = tp.bound_12(w, m, b, Ts)
    x = w * Ts / 2
    ref = (1 - np.cos(x)) * np.cos(x) / (2 * b)
    assert_allclose(b12, tp.bound_12_closed_form(w, b, Ts), rtol=1e-10)
    # independent closed form, cancellation-free away from DC
    sel = x > 1e-3
    assert_allclose(b12[sel], ref[sel], rtol=1e-10)


def test_bound_12_definition_vs_mpmath():
    mp.mp.dps = 40
    w = np.concatenate([_grid(T, n=40), [0.5 * np.pi / T]])
    got = tp.bound_12(w, M, B, T)
    for wi, gi in zip(w, got):
        z = mp.expj(mp.mpf(float(wi * T)))
        zoh = (z + 1) / (2 * z)
        zd = M * (2 / mp.mpf(T)) * (z - 1) / (z + 1) + B
        ref = (1 - mp.cos(mp.arg(zoh))) * abs(zoh) / (2 * mp.re(zd))  # (12) as printed
        assert gi == pytest.approx(float(ref), rel=1e-12)


def test_bound_12_maximum():
    """max over w of u(1 - u)/(2b) is 1/(8b) at u = cos(wT/2) = 1/2, i.e. w = 2 pi/(3T)."""
    w = np.array([2 * np.pi / (3 * T)])
    assert tp.bound_12(w, M, B, T)[0] == pytest.approx(1 / (8 * B), rel=1e-14)
    assert np.all(tp.bound_12(_grid(T), M, B, T) <= 1 / (8 * B) * (1 + 1e-14))


def test_bound_12_closed_form_zero_damping_is_infinite():
    w = _grid(T, n=20)
    assert np.all(np.isposinf(tp.bound_12_closed_form(w, 0.0, T)))


def test_bound_12_zero_damping_is_infinite():
    """Docstring of bound_12: '+inf where Re Z_dI = 0 (b = 0)'; on the circle Re Z_dI = b exactly
    (Tustin)."""
    w = _grid(T, n=20)
    assert np.all(np.isposinf(tp.bound_12(w, M, 0.0, T)))


# ---------------------------------------------------------------- (10), (11)


def test_conditions_10_11_closed_forms():
    k_c, b_c = 2000.0, 6.0
    w = _grid(T)
    d = tp.conditions_10_11(w, M, B, T, k_c, b_c)
    x = w * T / 2
    a, K = b_c - k_c * T / 2, k_c * T / 2
    G = a / (a * a + K * K / np.tan(x) ** 2)
    assert_allclose(d["re_Z_dI"], B, rtol=1e-12)
    assert_allclose(d["re_Y_cI"], G, rtol=1e-11)
    # cos(angle ZOH) = cos(wT/2) and |ZOH| = cos(wT/2) on the circle
    assert_allclose(d["lhs_11"], np.cos(x) + 2 * B * G / np.cos(x), rtol=1e-11)


# couplings: one satisfying (12) at every frequency, and ones violating it somewhere
SATISFIES = [(0.0, 2.0), (2000.0, 6.0)]
VIOLATES = [(0.0, 20.0), (20000.0, 10.5), (9000.0, 30.0)]


@pytest.mark.parametrize("k_c,b_c", SATISFIES + VIOLATES)
def test_conditions_11_and_12_agree(k_c, b_c):
    w = _grid(T, n=3000, lo=1e-4)
    d = tp.conditions_10_11(w, M, B, T, k_c, b_c)
    cc = tp.coupling_conductance(w, k_c, b_c, T)
    b12 = tp.bound_12(w, M, B, T)
    # (11) - 1 scaled by |ZOH|/(2 Re Z_dI) is (12)'s lhs - rhs
    zoh_abs = np.cos(w * T / 2)
    diff11 = (d["lhs_11"] - 1) * zoh_abs / (2 * d["re_Z_dI"])
    assert_allclose(diff11, cc - b12, rtol=1e-7, atol=1e-10 * np.max(np.abs(cc)))
    sel = np.abs(cc - b12) > 1e-8 * np.maximum(cc, b12)
    assert np.array_equal((d["lhs_11"] >= 1)[sel], (cc >= b12)[sel])
    ok = bool(np.all(cc >= b12))
    assert ok == ((k_c, b_c) in SATISFIES)
    # and Llewellyn's test on the library's (9) gives the same verdict
    hp = tp.impedance_interface_hybrid(w, M, B, T, k_c, b_c)
    assert tp.is_unconditionally_stable(hp.p, w) == ok


@pytest.mark.parametrize("k_c,b_c", SATISFIES + VIOLATES)
def test_llewellyn_on_9_is_11(k_c, b_c):
    """2 Re h11 Re h22 - |h12 h21| - Re(h12 h21) of the library's (9) equals |ZOH| (lhs_11 - 1)."""
    w = _grid(T, n=500, lo=1e-3)
    hp = tp.impedance_interface_hybrid(w, M, B, T, k_c, b_c)
    _, _, c2 = tp.llewellyn_terms(hp.p)
    d = tp.conditions_10_11(w, M, B, T, k_c, b_c)
    zoh_abs = np.cos(w * T / 2)
    assert_allclose(c2, zoh_abs * (d["lhs_11"] - 1), rtol=1e-8, atol=1e-12)


def test_low_frequency_limit_of_12():
    """As w -> 0, Re(1/Z_cI) / bound -> 4 b a / K^2 (a = b_c - k_c T/2, K = k_c T/2), so (12) needs
    K^2 <= 4 a b.

    (Expansion done here: bound ~ x^2/(4b), Re(1/Z_cI) ~ a x^2/K^2 with x = wT/2.)
    """
    b_c = 4.0
    # solve K^2 = 4 b (b_c - K) for K: K^2 + 4bK - 4 b b_c = 0
    K0 = -2 * B + np.sqrt(4 * B * B + 4 * B * b_c)
    w = np.array([1e-5 * np.pi / T])
    for f, expect in ((0.99, True), (1.01, False)):
        k_c = 2 * K0 * f / T
        cc = tp.coupling_conductance(w, k_c, b_c, T)[0]
        b12 = tp.bound_12(w, M, B, T)[0]
        a, K = b_c - k_c * T / 2, k_c * T / 2
        assert cc / b12 == pytest.approx(4 * B * a / K**2, rel=1e-6)
        assert (cc >= b12) == expect


# ---------------------------------------------------------------- printed sign


def test_printed_sign_differs():
    k_c, b_c = 0.0, 2.0
    w = _grid(T, n=400, lo=1e-4)
    corr = tp.impedance_interface_hybrid(w, M, B, T, k_c, b_c)
    prin = tp.impedance_interface_hybrid(w, M, B, T, k_c, b_c, sign="printed")
    assert np.all(corr.p[1, 0] == -1.0) and np.all(prin.p[1, 0] == 1.0)
    assert_allclose(prin.p[[0, 0, 1], [0, 1, 1]], corr.p[[0, 0, 1], [0, 1, 1]], rtol=0)
    _, _, c_corr = tp.llewellyn_terms(corr.p)
    _, _, c_prin = tp.llewellyn_terms(prin.p)
    # corrected - printed = 2 Re(ZOH) = 2 cos^2(wT/2)
    assert_allclose(c_corr - c_prin, 2 * np.cos(w * T / 2) ** 2, rtol=1e-10, atol=1e-15)
    # this coupling satisfies (12) everywhere, but the printed matrix would call it unstable near DC
    assert tp.is_unconditionally_stable(corr.p, w)
    assert not tp.is_unconditionally_stable(prin.p, w)
    with pytest.raises(ValueError, match="sign"):
        tp.impedance_interface_hybrid(w, M, B, T, k_c, b_c, sign="plus")


# ------------------------------------------------ the closed form of (1) on (9) beside the general


def _general_terms(w, k_c, b_c, sign="corrected", m=M, b=B, Ts=T):
    return tp.llewellyn_terms(tp.impedance_interface_hybrid(w, m, b, Ts, k_c, b_c, sign).p)


def _fast_terms(w, k_c, b_c, sign="corrected", m=M, b=B, Ts=T):
    return tp.llewellyn_terms_9(w, m, b, Ts, k_c, b_c, sign)


PATHS = {"general": _general_terms, "closed form": _fast_terms}
STIFF = tp.max_stiffness_coupling(M, B, T)
COUPLINGS = SATISFIES + VIOLATES + [(STIFF.k_c_max, STIFF.b_c), (0.9 * STIFF.k_c_max, STIFF.b_c)]


def _edge_grid(Ts, n=400):
    # from the lowest admissible frequency to the last double below pi/T
    wn = np.pi / Ts
    return np.concatenate(
        [[1e-15 * wn], np.geomspace(1e-12 * wn, (1 - 1e-12) * wn, n), [np.nextafter(wn, 0.0)]]
    )


@pytest.mark.parametrize("sign", ["corrected", "printed"])
@pytest.mark.parametrize("k_c,b_c", COUPLINGS)
def test_closed_form_9_equals_the_general_path(k_c, b_c, sign):
    w = _edge_grid(T)
    g, f = _general_terms(w, k_c, b_c, sign), _fast_terms(w, k_c, b_c, sign)
    assert np.array_equal(f[0], g[0])  # Re Z_dI = b exactly, in both
    assert_allclose(f[1], g[1], rtol=1e-13, atol=0)
    # the difference of (1), to rounding of its two sides
    lhs = 2.0 * g[0] * g[1]
    scale = np.abs(lhs) + np.abs(lhs - g[2])
    assert np.all(np.abs(f[2] - g[2]) <= 1e-13 * scale)


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("sign", ["corrected", "printed"])
@pytest.mark.parametrize("k_c,b_c", [(0.9 * STIFF.k_c_max, STIFF.b_c), (20000.0, 10.5), (0, 2)])
def test_llewellyn_terms_of_9_against_mpmath(path, sign, k_c, b_c):
    # both paths, one oracle: (1) on (9) evaluated from the definitions at 50 digits, the
    # normalised margin (lhs - rhs)/(|lhs| + rhs) to 1e-13, from DC to Nyquist
    mp.mp.dps = 50
    w = np.concatenate([np.geomspace(1e-9, 1e-3, 7), [0.1, 0.5, 0.9, 0.999, 1 - 1e-9]]) * np.pi / T
    re11, re22, diff = PATHS[path](w, k_c, b_c, sign)
    h21 = -1 if sign == "corrected" else 1
    for i, wi in enumerate(w):
        z = mp.expj(mp.mpf(float(wi)) * mp.mpf(T))
        Z_dI = M * (2 / mp.mpf(T)) * (z - 1) / (z + 1) + B
        zoh = (z + 1) / (2 * z)
        y_c = 1 / (b_c + k_c * mp.mpf(T) / (z - 1))
        prod = zoh * h21
        lhs = 2 * mp.re(Z_dI) * mp.re(y_c)
        rhs = abs(prod) + mp.re(prod)
        assert re11[i] == pytest.approx(float(mp.re(Z_dI)), rel=1e-14)
        assert re22[i] == pytest.approx(float(mp.re(y_c)), rel=1e-13)
        margin = diff[i] / (abs(2 * re11[i] * re22[i]) + 2 * re11[i] * re22[i] - diff[i])
        assert margin == pytest.approx(float((lhs - rhs) / (abs(lhs) + rhs)), rel=1e-12, abs=1e-15)


@pytest.mark.parametrize("path", PATHS)
@pytest.mark.parametrize("k_c,b_c", COUPLINGS)
def test_llewellyn_terms_of_9_against_scikit_rf(path, k_c, b_c):
    # Rollett's K of scikit-rf (from the S-parameters of (9)'s z-matrix, built here from the
    # entries on z = exp(j w T)) is Llewellyn's eta; (1)'s difference is |h12 h21| (eta - 1)
    import skrf
    from skrf import network as rfn

    w = np.geomspace(1e-2, 0.99, 300) * np.pi / T
    z = np.exp(1j * w * T)
    h11 = M * (2 / T) * (z - 1) / (z + 1) + B
    h12, h21 = (z + 1) / (2 * z), -np.ones_like(z)
    h22 = 1 / (b_c + k_c * T / (z - 1))
    det = h11 * h22 - h12 * h21
    zm = np.moveaxis(np.array([[det / h22, h12 / h22], [-h21 / h22, 1 / h22]]), -1, 0)
    eta = skrf.Network(s=rfn.z2s(zm, 50.0), z0=50.0).stability
    _, _, diff = PATHS[path](w, k_c, b_c)
    assert_allclose(diff, np.abs(h12 * h21) * (eta - 1), rtol=1e-7, atol=1e-9 * B / b_c)


def test_closed_form_9_checks_its_arguments_and_leaves_w_alone():
    w = tp.w_grid(T, 50)
    w0 = w.copy()
    tp.llewellyn_terms_9(w, M, B, T, 1000.0, 5.0)
    assert np.array_equal(w, w0)
    for bad, match in [
        (dict(k_c=0.0, b_c=0.0), "both be 0"),
        (dict(k_c=-1.0), "k_c"),
        (dict(b_c=float("nan")), "b_c"),
        (dict(m=0.0), "m"),
        (dict(sign="plus"), "sign"),
    ]:
        kw = {"m": M, "b": B, "T": T, "k_c": 1000.0, "b_c": 5.0, "sign": "corrected", **bad}
        with pytest.raises(ValueError, match=match):
            tp.llewellyn_terms_9(w, **kw)
    with pytest.raises(ValueError, match="w must lie"):
        tp.llewellyn_terms_9(np.array([np.pi / T]), M, B, T, 1000.0, 5.0)
