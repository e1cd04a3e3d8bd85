"""Llewellyn's criteria, eq. (1), and the stable helpers |x| +- Re x.

Oracles: sympy (the algebraic equivalence of ``eta >= 1`` and the second
condition of (1)), scikit-rf's Rollett stability factor ``K`` computed from
S-parameters (``skrf.Network.stability``), hand-made networks whose
stability is known from circuit theory, and mpmath at 50 digits.
"""

import mpmath as mp
import numpy as np
import pytest
import skrf
import sympy as sp
from hypothesis import given
from numpy.testing import assert_allclose
from skrf import network as rfn

import twoport as tp

from _oracles import FORMS, SETTINGS, TWO_PORTS


def _rollett_k_skrf(z, z0=50.0):
    """Rollett's K from scikit-rf: Z -> S (power waves, real reference z0) -> Network.stability."""
    s = rfn.z2s(np.asarray(z)[None], z0)
    return skrf.Network(s=s, z0=z0).stability[0]


# ------------------------------------------------------------------ symbolic


def test_sympy_eta_ge_1_equivalent_to_second_condition():
    """(eta - 1)|p12 p21| == lhs - rhs of the second condition of (1), so with p12 p21 != 0 they
    have the same sign."""
    r11, r22, x, y = sp.symbols("r11 r22 x y", real=True)
    P = x + sp.I * y  # p12 p21
    absP = sp.sqrt(x**2 + y**2)
    assert sp.simplify(sp.Abs(P) - absP) == 0
    eta = (2 * r11 * r22 - sp.re(P)) / sp.Abs(P)
    cond2 = 2 * r11 * r22 - (sp.Abs(P) + sp.re(P))  # >= 0 is the second inequality of (1)
    assert sp.simplify((eta - 1) * sp.Abs(P) - cond2) == 0
    # |P| > 0 when P != 0, so sign(eta - 1) == sign(cond2): the two statements are equivalent
    assert sp.ask(sp.Q.positive(absP), sp.Q.nonzero(x)) is True


def test_sympy_conditions_imply_re_p22_nonnegative():
    """|P| + Re P >= 0 always; hence Re p11 > 0 and (1) imply Re p22 >= 0 (the remark after (1))."""
    x, y = sp.symbols("x y", real=True)
    absP = sp.sqrt(x**2 + y**2)
    # |P| + Re P = y^2/(|P| - x) >= 0 where x < 0, and is a sum of non-negatives where x >= 0
    assert sp.simplify((absP + x) * (absP - x) - y**2) == 0
    rng = np.random.default_rng(10)
    for _ in range(2000):
        p = rng.normal(size=(2, 2)) + 1j * rng.normal(size=(2, 2))
        re11, re22, c2 = tp.llewellyn_terms(p)
        if re11 > 0 and c2 >= 0:
            assert re22 >= 0


# ------------------------------------------------------------ numeric identities


@SETTINGS
@given(p=TWO_PORTS)
def test_terms_eta_margin_against_independent_formulas(p):
    # |x| + Re x at 80 digits (mpmath): in doubles it cancels for x near the negative real axis,
    # where the library's stable form is right and the naive sum is 0.
    prod = p[0, 1] * p[1, 0]
    lhs = 2 * p[0, 0].real * p[1, 1].real
    with mp.workdps(80):
        x = mp.mpc(complex(p[0, 1])) * mp.mpc(complex(p[1, 0]))
        rhs = float(abs(x) + mp.re(x))
    re11, re22, c2 = tp.llewellyn_terms(p)
    assert_allclose(re11, p[0, 0].real, rtol=0, atol=0)
    assert_allclose(re22, p[1, 1].real, rtol=0, atol=0)
    assert_allclose(c2, lhs - rhs, rtol=1e-12, atol=1e-13)
    eta = tp.llewellyn_eta(p)
    assert_allclose(eta, (lhs - prod.real) / abs(prod), rtol=1e-12, atol=1e-13)
    margin = tp.llewellyn_margin(p)
    assert -1.0 <= margin <= 1.0
    assert_allclose(margin, (lhs - rhs) / (abs(lhs) + rhs), rtol=1e-12, atol=1e-13)
    # eta >= 1  <=>  second condition of (1)  <=>  margin >= 0 (away from the boundary)
    if abs(c2) > 1e-9:
        assert (eta >= 1) == (c2 >= 0) == (margin >= 0)


@SETTINGS
@given(p=TWO_PORTS)
def test_eta_equals_rollett_k_from_scikit_rf(p):
    """Llewellyn's eta (Z form) is Rollett's K = (1 - |S11|^2 - |S22|^2 + |det S|^2)/(2|S12
    S21|)."""
    k = _rollett_k_skrf(p)
    assert_allclose(tp.llewellyn_eta(p), k, rtol=1e-9, atol=1e-9)
    # K does not depend on the (real) reference impedance: a sanity check of the oracle itself
    assert_allclose(_rollett_k_skrf(p, z0=1.0), k, rtol=1e-9, atol=1e-9)


@SETTINGS
@given(p=TWO_PORTS)
def test_eta_invariant_across_the_four_forms(p):
    """eta computed from Z, Y, H, G of one network is the same number (and equals Rollett's K)."""
    k = _rollett_k_skrf(p)
    for form in ("y", "h", "g"):
        q = tp.convert(p, "z", form)
        assert_allclose(tp.llewellyn_eta(q), k, rtol=1e-8, atol=1e-8, err_msg=form)
        # the verdict of (1) is the same too (away from the boundary)
        if (
            abs(k - 1) > 1e-6
            and min(abs(p[0, 0].real), abs(p[1, 1].real), abs(q[0, 0].real), abs(q[1, 1].real))
            > 1e-9
        ):
            assert _verdict(p) == _verdict(q), form


def _verdict(p):
    re11, re22, c2 = tp.llewellyn_terms(p)
    return bool(re11 >= 0 and re22 >= 0 and c2 >= 0)


def test_eta_vectorised_over_frequency_matches_skrf():
    rng = np.random.default_rng(11)
    n = 300
    p = rng.normal(size=(2, 2, n)) + 1j * rng.normal(size=(2, 2, n)) + 2.0 * np.eye(2)[:, :, None]
    s = rfn.z2s(np.moveaxis(p, -1, 0), 50.0)
    k = skrf.Network(s=s, z0=50.0).stability
    assert_allclose(tp.llewellyn_eta(p), k, rtol=1e-8, atol=1e-8)


# ------------------------------------------------------------ hand-made networks

W = np.geomspace(1e-2, 1e4, 400)


def _rc_tee(w, R1=2.0, R2=0.5, R3=1.0, C=0.02):
    """Passive reciprocal RC T-network: series R1, R2, shunt R3 + 1/(sC)."""
    zs = R3 + 1.0 / (1j * w * C)
    return tp.as_matrix(R1 + zs, zs, zs, R2 + zs)


def test_passive_reciprocal_rc_network_is_unconditionally_stable():
    z = _rc_tee(W)
    assert tp.is_unconditionally_stable(z, W)
    eta = tp.llewellyn_eta(z)
    assert np.all(eta >= 1.0)
    # Independent: for this network eta = 1 + 2 R1 R2/|zs|^2 + 2 R3 (R1 + R2)/|zs|^2 > 1
    zs = 1.0 + 1.0 / (1j * W * 0.02)
    assert_allclose(eta, 1 + (2 * 2.0 * 0.5 + 2 * 1.0 * (2.0 + 0.5)) / np.abs(zs) ** 2, rtol=1e-12)
    for form in FORMS:
        assert tp.is_unconditionally_stable(tp.convert(z, "z", form), W), form


def test_lossless_reciprocal_network_is_marginal():
    """A lossless reciprocal network (L-C T) has eta = 1 exactly: it passes only with the
    tolerance."""
    s = 1j * W
    zs = 1.0 / (s * 0.02)
    z = tp.as_matrix(s * 0.1 + zs, zs, zs, s * 0.3 + zs)
    assert_allclose(tp.llewellyn_eta(z), 1.0, rtol=1e-12)
    assert tp.is_unconditionally_stable(z, W)
    # an arbitrarily small negative resistance breaks it
    z2 = z.copy()
    z2[0, 0] -= 1e-3
    res = tp.llewellyn_test(z2, W)
    assert not res.unconditionally_stable and not res.condition1


def test_negative_resistance_is_not_unconditionally_stable():
    z = _rc_tee(W, R1=-1.5)
    res = tp.llewellyn_test(z, W)
    assert not res.unconditionally_stable
    assert not res.condition1
    # and the same verdict from the H form
    assert not tp.is_unconditionally_stable(tp.z2h(z), W)


def test_active_coupling_fails_only_the_second_condition():
    """Re p11, Re p22 > 0 but a strong forward transfer (an amplifier): (1)'s second condition
    fails."""
    z = tp.as_matrix(np.ones_like(W), 1.0, 10.0, 1.0)
    res = tp.llewellyn_test(z, W)
    assert res.condition1 and not res.condition2 and not res.unconditionally_stable
    # eta = (2 - 10)/10 = -0.8
    assert_allclose(res.eta_min, -0.8, rtol=1e-14)


def test_negative_p22_with_lossless_p11_is_not_stable():
    """Re p11 = 0, Re p22 < 0, p12 p21 = 0: (1)'s second inequality holds (0 >= 0), yet port 2 is a
    negative
    resistance (decoupled from port 1), so a passive resistor on port 2 makes the system
    unstable."""
    z = tp.as_matrix(1j * W, 0.0, 0.0, -np.ones_like(W))
    res = tp.llewellyn_test(z, W)
    assert res.condition2
    assert not res.condition1 and not res.unconditionally_stable


def test_unilateral_network_has_infinite_eta_and_is_stable():
    z = tp.as_matrix(np.ones_like(W), 0.0, 10.0, 1.0)
    assert np.all(np.isposinf(tp.llewellyn_eta(z)))
    assert tp.is_unconditionally_stable(z, W)


def test_llewellyn_test_worst_frequency_and_eta_min():
    """worst_w is where the normalised margin is smallest; eta_min is the minimum of eta
    (independent formulas)."""
    w = np.linspace(1.0, 10.0, 91)
    # Re p11 Re p22 dips at w = 4.2 while p12 p21 = +1
    r = 0.8 + (w - 4.2) ** 2
    p = tp.as_matrix(r, 1.0, 1.0, np.ones_like(w))
    res = tp.llewellyn_test(p, w)
    margin_ref = (2 * r - 2.0) / (2 * r + 2.0)
    assert (
        res.worst_w == pytest.approx(w[np.argmin(margin_ref)], abs=0)
        and abs(res.worst_w - 4.2) < 1e-12
    )
    eta_ref = (2 * r - 1.0) / 1.0
    assert res.eta_min == pytest.approx(eta_ref.min(), rel=1e-14)
    assert res.eta_min == pytest.approx(0.6, rel=1e-12)
    assert res.condition1 and not res.condition2 and not res.unconditionally_stable
    # with p12 p21 = -1 instead, |p12p21| + Re p12p21 = 0: stable for any positive r
    q = tp.as_matrix(r, 1.0, -1.0, np.ones_like(w))
    assert tp.is_unconditionally_stable(q, w)
    assert_allclose(tp.llewellyn_eta(q), 2 * r + 1.0, rtol=1e-14)


# ------------------------------------------------------------ |x| +- Re x

mp.mp.dps = 50


def _abs_plus_re_mp(x):
    re, im = mp.mpf(float(x.real)), mp.mpf(float(x.imag))
    return mp.sqrt(re * re + im * im) + re


@pytest.mark.parametrize("scale", [1e-8, 1.0, 1e8])
def test_abs_plus_re_near_negative_real_axis_vs_mpmath(scale):
    eps = np.geomspace(1e-1, 1e-12, 45)
    xs = scale * (-1.0 + 1j * eps)
    xs = np.concatenate([xs, scale * (-1.0 - 1j * eps), scale * np.exp(1j * (np.pi - eps))])
    got = tp.abs_plus_re(xs)
    ref = np.array([float(_abs_plus_re_mp(x)) for x in xs])
    assert_allclose(got, ref, rtol=2e-15, atol=0)
    # the naive sum loses everything here
    naive = np.abs(xs) + xs.real
    assert np.max(np.abs(naive - ref) / ref) > 1e-6


@pytest.mark.parametrize("scale", [1e-8, 1.0, 1e8])
def test_abs_minus_re_near_positive_real_axis_vs_mpmath(scale):
    eps = np.geomspace(1e-1, 1e-12, 45)
    xs = scale * np.concatenate([1.0 + 1j * eps, 1.0 - 1j * eps, np.exp(1j * eps)])
    got = tp.abs_minus_re(xs)
    ref = np.array([float(_abs_plus_re_mp(-x)) for x in xs])
    assert_allclose(got, ref, rtol=2e-15, atol=0)


def test_abs_plus_minus_re_everywhere_vs_mpmath():
    rng = np.random.default_rng(12)
    xs = (rng.normal(size=500) + 1j * rng.normal(size=500)) * 10.0 ** rng.uniform(-6, 6, 500)
    xs = np.concatenate([xs, [0.0, 1.0, -1.0, 1j, -1j, -2.0 + 0j, 3.0 + 0j]])
    plus = np.array([float(_abs_plus_re_mp(x)) for x in xs])
    minus = np.array([float(_abs_plus_re_mp(-x)) for x in xs])
    assert_allclose(tp.abs_plus_re(xs), plus, rtol=2e-15, atol=0)
    assert_allclose(tp.abs_minus_re(xs), minus, rtol=2e-15, atol=0)
    # exact values on the real axis
    assert tp.abs_plus_re(-2.0) == 0.0 and tp.abs_plus_re(3.0) == 6.0
    assert tp.abs_minus_re(3.0) == 0.0 and tp.abs_minus_re(-2.0) == 4.0


@SETTINGS
@given(p=TWO_PORTS)
def test_ratio_against_independent_formula(p):
    """llewellyn_ratio = 2 Re p11 Re p22 / (|p12 p21| + Re p12 p21), evaluated here directly with
    mpmath.

    At 80 digits whatever precision another test module left set: |x| + Re x cancels
    about 32 digits for x = -1 + 1.2e-16 j (40 digits left 8 and failed at rel=1e-9).
    """
    with mp.workdps(80):
        prod = mp.mpc(complex(p[0, 1])) * mp.mpc(complex(p[1, 0]))
        rhs = abs(prod) + mp.re(prod)
        lhs = 2 * mp.re(mp.mpc(complex(p[0, 0]))) * mp.re(mp.mpc(complex(p[1, 1])))
    got = float(tp.llewellyn_ratio(p[:, :, None])[0])
    if rhs == 0:
        assert np.isinf(got)
    else:
        assert got == pytest.approx(float(lhs / rhs), rel=1e-9, abs=1e-12)
    _, _, c2 = tp.llewellyn_terms(p)
    assert (got >= 1) == (c2 >= 0) or abs(got - 1) < 1e-9
