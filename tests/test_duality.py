"""Duality between the impedance and admittance displays (Section III.B).

The dual network exchanges efforts and flows at both ports.  With the
port-2 flow counted into the network, ``(e1, f1, e2, f2) -> (f1, e1, -f2, -e2)``
(an effort F_2 becomes the flow -v_2' ...).  The tests check the library's
``dual`` against that definition directly, then the paper's claims: the
dual of (7) is (16) and the dual of (9) is (18) under the substitutions
``Z_dI -> 1/Z_dA``, ``ZOH -> T(z)``, ``1/Z_cI -> Z_cA``, with the coupling
parameters of ``dual_coupling_parameters``.
"""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_allclose

import twoport as tp

from _oracles import FORMS, IO as _IO, SETTINGS, TWO_PORTS, UNIT as _UNIT

M, B, T, KP, KI = 0.1, 1.0, 1e-3, 20.0, 500.0
W = np.geomspace(1e-4 * np.pi / T, (1 - 1e-6) * np.pi / T, 300)


def _tp(p, form):
    return tp.TwoPort(np.asarray(p)[:, :, None], form, np.array([1.0]))


@SETTINGS
@given(p=TWO_PORTS, form=st.sampled_from(FORMS))
def test_dual_is_an_involution_and_swaps_forms(p, form):
    a = _tp(p, form)
    d = tp.dual(a)
    assert d.form == {"z": "y", "y": "z", "h": "g", "g": "h"}[form] == tp.DUAL_FORM[form]
    dd = tp.dual(d)
    assert dd.form == form
    assert_allclose(dd.p, a.p, rtol=0, atol=0)
    assert_allclose(tp.dual_matrix(tp.dual_matrix(p)), p, rtol=0, atol=0)


@SETTINGS
@given(p=TWO_PORTS, form=st.sampled_from(FORMS), u=hnp.arrays(np.float64, 4, elements=_UNIT))
def test_dual_against_effort_flow_exchange(p, form, u):
    """If (e1, f1, e2, f2) satisfies the network, (f1, e1, -f2, -e2) satisfies its dual."""
    out, inp = _IO[form]
    x = np.zeros(4, dtype=complex)
    x[list(inp)] = [u[0] + 1j * u[1], u[2] + 1j * u[3]]
    x[list(out)] = p @ x[list(inp)]
    e1, f1, e2, f2 = x
    xd = np.array([f1, e1, -f2, -e2])
    d = tp.dual(_tp(p, form))
    out_d, inp_d = _IO[d.form]
    assert_allclose(d.p[:, :, 0] @ xd[list(inp_d)], xd[list(out_d)], rtol=1e-12, atol=1e-12)
    # power is preserved: e1 f1 + e2 f2 of the dual equals that of the original
    assert_allclose(xd[0] * xd[1] + xd[2] * xd[3], e1 * f1 + e2 * f2, rtol=1e-12, atol=1e-12)


@SETTINGS
@given(p=TWO_PORTS, form=st.sampled_from(FORMS))
def test_eta_and_verdict_invariant_under_dual(p, form):
    d = tp.dual(_tp(p, form))
    assert_allclose(tp.llewellyn_eta(d.p), tp.llewellyn_eta(_tp(p, form).p), rtol=1e-14, atol=1e-14)
    a = tp.llewellyn_terms(_tp(p, form).p)
    b = tp.llewellyn_terms(d.p)
    for x, y in zip(a, b):
        assert_allclose(x, y, rtol=1e-14, atol=1e-14)


@SETTINGS
@given(p=TWO_PORTS)
def test_dual_commutes_with_conversion(p):
    """dual(convert(P, z, h)) == convert(dual(P), y, g): duality is a property of the network,
    not of the form."""
    for src, dst in (("z", "h"), ("z", "g"), ("h", "g"), ("y", "h")):
        lhs = tp.dual_matrix(tp.convert(p, src, dst))
        rhs = tp.convert(tp.dual_matrix(p), tp.DUAL_FORM[src], tp.DUAL_FORM[dst])
        assert_allclose(lhs, rhs, rtol=1e-10, atol=1e-11)


def _admittance_pieces(w):
    z = np.exp(1j * w * T)
    zd = M * (2 / T) * (z - 1) / (z + 1) + B
    zoh = (z + 1) / (2 * z)
    kpi = KP + KI * T / (z - 1)
    zda = zd + kpi * zoh
    return zda, zoh * kpi / zda


def test_dual_of_7_is_16_under_substitution():
    zda, t = _admittance_pieces(W)
    # the template of (7), [[Z_dI, ZOH], [-1, 0]] as H, with Z_dI -> 1/Z_dA and ZOH -> T(z)
    h7_substituted = tp.TwoPort(tp.as_matrix(1 / zda, t, -1.0, 0.0), "h", W)
    d = tp.dual(h7_substituted)
    g16 = tp.admittance_display_alt_hybrid(W, M, B, T, KP, KI)
    assert d.form == g16.form == "g"
    assert_allclose(d.p, g16.p, rtol=1e-9, atol=1e-14)
    # and the library's own (7), dualised, has the printed structure [[Z_dI, -ZOH], [1, 0]]
    h7 = tp.impedance_display_hybrid(W, M, B, T)
    d7 = tp.dual(h7)
    assert_allclose(d7.p[0, 0], h7.p[0, 0], rtol=0)
    assert_allclose(d7.p[0, 1], -h7.p[0, 1], rtol=0)
    assert np.all(d7.p[1, 0] == 1.0) and np.all(d7.p[1, 1] == 0.0)


@pytest.mark.parametrize("k_c,b_c", [(5000.0, 8.0), (20.0, 0.3), (1e5, 40.0)])
def test_dual_coupling_parameters_give_Z_cA_equal_1_over_Z_cI(k_c, b_c):
    m_c, b_c2 = tp.dual_coupling_parameters(k_c, b_c)
    assert m_c == pytest.approx(1 / k_c, rel=1e-15) and b_c2 == pytest.approx(1 / b_c, rel=1e-15)
    z = tp.z_of_w(W, T)
    assert_allclose(tp.Z_cA(z, m_c, b_c2, T), 1 / tp.Z_cI(z, k_c, b_c, T), rtol=1e-12)
    # also off the unit circle (it is an identity of rational functions)
    zz = np.array([0.3 + 0.4j, 2.0 - 1.0j, -0.7 + 0.0j])
    assert_allclose(tp.Z_cA(zz, m_c, b_c2, T), 1 / (b_c + k_c * T / (zz - 1)), rtol=1e-12)


@pytest.mark.parametrize("k_c,b_c", [(5000.0, 8.0), (20.0, 0.3)])
def test_dual_of_9_is_18_under_substitution(k_c, b_c):
    zda, t = _admittance_pieces(W)
    m_c, b_c2 = tp.dual_coupling_parameters(k_c, b_c)
    z = np.exp(1j * W * T)
    zca = 1 / (1 / b_c2 + T / (m_c * (z - 1)))  # (17), computed here
    # template of (9) (corrected, -1): [[Z_dI, ZOH], [-1, 1/Z_cI]], with Z_dI -> 1/Z_dA, ZOH -> T,
    # 1/Z_cI -> Z_cA
    h9_substituted = tp.TwoPort(tp.as_matrix(1 / zda, t, -1.0, zca), "h", W)
    g18 = tp.admittance_interface_alt_hybrid(W, M, B, T, KP, KI, m_c, b_c2)
    d = tp.dual(h9_substituted)
    assert d.form == "g"
    assert_allclose(d.p, g18.p, rtol=1e-9, atol=1e-14)
    # with the printed +1 the dual would have -1 in the lower-left, not the 1 of (18)
    d_printed = tp.dual(tp.TwoPort(tp.as_matrix(1 / zda, t, 1.0, zca), "h", W))
    assert np.all(d_printed.p[1, 0] == -1.0)


def test_dual_substitutions_table():
    rows = tp.dual_substitutions()
    assert all(len(r) == 2 and all(isinstance(c, str) and c for c in r) for r in rows)
    flat = " ".join(a + " | " + b for a, b in rows)
    for key in ("Z_dI", "1/Z_dA", "ZOH", "T(z)", "1/Z_cI", "Z_cA", "k_c", "1/m_c", "b_c", "1/b_c"):
        assert key in flat
