"""Equation-level tests of the two-port algebra (Section II.B; eqs. (2), (7), (9), (16), (18)).

Oracles
-------
* scikit-rf (``skrf.network``): its Z, Y, H and G (= H^-1) matrices use
  port voltages and currents with *both* currents flowing INTO the network,
  ``V = Z I``, ``[V1, I2] = H [I1, V2]``, ``[I1, V2] = G [V1, I2]``, and its
  ABCD matrix is ``[V1, I1] = [[A, B], [C, D]] [V2, -I2]``.  With the mapping
  ``V -> effort e``, ``I -> flow f`` this is exactly the library's convention
  (port-2 flow counted into the network, ``(e2, f2) = (F_e, -v_e)``), so the
  matrices are compared entry by entry with no sign changes.  scikit-rf
  stores frequency first, ``(nfreq, 2, 2)``; the library stores it last,
  ``(2, 2, nfreq)``.
* A brute-force 4x4 linear solve of the port equations for driving-point
  impedances and cascades.
"""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from skrf import network as rfn

import twoport as tp

from _oracles import ENTRY, FORMS, IO as _IO, SETTINGS, TWO_PORTS, solve_port1

PAIRS = [(a, b) for a in FORMS for b in FORMS if a != b]


# ----------------------------------------------------------------- strategies


def two_ports():
    return TWO_PORTS


# ------------------------------------------------------------ skrf as oracle


def _inv(p):
    return np.linalg.inv(p)


# to Z from each form, and from Z to each form, using only scikit-rf (arrays (nfreq, 2, 2)).
_SK_TO_Z = {"z": lambda p: p, "y": rfn.y2z, "h": rfn.h2z, "g": lambda p: rfn.h2z(_inv(p))}
_SK_FROM_Z = {"z": lambda p: p, "y": rfn.z2y, "h": rfn.z2h, "g": lambda p: _inv(rfn.z2h(p))}


def sk_convert(p, src, dst):
    """scikit-rf conversion of a single 2x2 matrix."""
    return _SK_FROM_Z[dst](_SK_TO_Z[src](p[None]))[0]


def _named(src, dst):
    return getattr(tp, f"{src}2{dst}")


# ------------------------------------------------------------- conversions


@SETTINGS
@given(p=two_ports())
def test_conversion_round_trip(p):
    """All twelve conversions, each followed by its inverse, and the named functions equal
    convert()."""
    for src, dst in PAIRS:
        q = tp.convert(p, src, dst)
        assert_allclose(tp.convert(q, dst, src), p, rtol=1e-11, atol=1e-12, err_msg=f"{src}->{dst}")
        assert_allclose(_named(src, dst)(p), q, rtol=0, atol=0, err_msg=f"{src}2{dst}")


@SETTINGS
@given(p=two_ports())
def test_conversion_matches_scikit_rf(p):
    """All twelve conversions against scikit-rf's (same sign convention, see module docstring)."""
    for src, dst in PAIRS:
        assert_allclose(
            tp.convert(p, src, dst),
            sk_convert(p, src, dst),
            rtol=1e-10,
            atol=1e-11,
            err_msg=f"{src}->{dst}",
        )


@SETTINGS
@given(p=two_ports())
def test_conversion_via_scattering_parameters(p):
    """Z -> S (scikit-rf, 50 ohm power waves) -> Y, H, G agrees with the library's direct
    conversions."""
    s = rfn.z2s(p[None], 50.0)
    assert_allclose(tp.z2y(p), rfn.s2y(s, 50.0)[0], rtol=1e-9, atol=1e-10)
    assert_allclose(tp.z2h(p), rfn.s2h(s, 50.0)[0], rtol=1e-9, atol=1e-10)
    assert_allclose(tp.z2g(p), rfn.s2g(s, 50.0)[0], rtol=1e-9, atol=1e-10)


@SETTINGS
@given(p=two_ports(), order=st.permutations(FORMS))
def test_conversion_cycles(p, order):
    """A closed chain through all four forms (e.g. z -> h -> g -> y -> z) returns the start."""
    cur = p
    seq = list(order) + [order[0]]
    for a, b in zip(seq[:-1], seq[1:]):
        cur = tp.convert(cur, a, b)
    assert_allclose(cur, p, rtol=1e-10, atol=1e-11)
    # and the chain ends in the same place as a single conversion to each intermediate form
    cur = p
    for a, b in zip(seq[:-2], seq[1:-1]):
        cur = tp.convert(cur, a, b)
        assert_allclose(cur, tp.convert(p, order[0], b), rtol=1e-10, atol=1e-11)


@SETTINGS
@given(p=two_ports())
def test_conversions_against_port_equations(p):
    """Definition check independent of any formula: the four matrices describe the same (e, f)
    pairs.

    Pick port flows (f1, f2), get (e1, e2) from Z, then verify Y, H, G map
    their inputs to their outputs for the same four numbers.
    """
    f = np.array([0.7 - 0.2j, -0.3 + 1.1j])
    e = p @ f
    e1, e2 = e
    f1, f2 = f
    assert_allclose(tp.z2y(p) @ e, f, rtol=1e-10, atol=1e-11)
    assert_allclose(tp.z2h(p) @ [f1, e2], [e1, f2], rtol=1e-10, atol=1e-11)
    assert_allclose(tp.z2g(p) @ [e1, f2], [f1, e2], rtol=1e-10, atol=1e-11)


def test_vectorised_conversions_match_per_sample():
    rng = np.random.default_rng(1)
    n = 64
    p = rng.normal(size=(2, 2, n)) + 1j * rng.normal(size=(2, 2, n)) + 2.0 * np.eye(2)[:, :, None]
    for src, dst in PAIRS:
        q = tp.convert(p, src, dst)
        assert q.shape == (2, 2, n)
        sk = _SK_FROM_Z[dst](_SK_TO_Z[src](np.moveaxis(p, -1, 0)))
        assert_allclose(q, np.moveaxis(sk, 0, -1), rtol=1e-9, atol=1e-10)


def test_convert_same_form_is_a_copy():
    p = np.array([[1.0, 2.0], [3.0, 4.0]], dtype=complex)
    q = tp.convert(p, "h", "h")
    assert_allclose(q, p, rtol=0, atol=0)
    q[0, 0] = 99.0
    assert p[0, 0] == 1.0


def test_as_matrix_layout_and_broadcast():
    a = np.array([1.0, 2.0, 3.0])
    m = tp.as_matrix(a, 5.0, -1.0, 1j * a)
    assert m.shape == (2, 2, 3)
    assert m.dtype == complex
    assert_allclose(m[0, 0], a, rtol=0)
    assert_allclose(m[0, 1], [5, 5, 5], rtol=0)
    assert_allclose(m[1, 0], [-1, -1, -1], rtol=0)
    assert_allclose(m[1, 1], 1j * a, rtol=0)


# ----------------------------------------------------------- chain matrices


@SETTINGS
@given(p=two_ports())
def test_to_abcd_matches_scikit_rf(p):
    for form in FORMS:
        z = sk_convert(p, form, "z")
        assert_allclose(
            tp.to_abcd(p, form), rfn.z2a(z[None])[0], rtol=1e-10, atol=1e-11, err_msg=form
        )
        assert_allclose(
            tp.from_abcd(tp.to_abcd(p, form), form), p, rtol=1e-10, atol=1e-11, err_msg=form
        )


@SETTINGS
@given(
    a=two_ports(),
    b=two_ports(),
    fa=st.sampled_from(FORMS),
    fb=st.sampled_from(FORMS),
    fout=st.sampled_from(FORMS),
)
def test_cascade_is_abcd_product(a, b, fa, fb, fout):
    za = sk_convert(a, fa, "z")[None]
    zb = sk_convert(b, fb, "z")[None]
    t_ref = rfn.z2a(za)[0] @ rfn.z2a(zb)[0]
    c_ref = rfn.a2z(t_ref[None])
    assume(abs(c_ref[0, 1, 0]) > 1e-3 and abs(np.linalg.det(c_ref[0])) > 1e-3)
    assume(abs(c_ref[0, 0, 0]) > 1e-3 and abs(c_ref[0, 1, 1]) > 1e-3)
    c = tp.cascade(a, fa, b, fb, form=fout)
    assert_allclose(tp.to_abcd(c, fout), t_ref, rtol=1e-8, atol=1e-9)
    assert_allclose(c, sk_convert(c_ref[0], "z", fout), rtol=1e-8, atol=1e-9)


def _brute_cascade_z(za, zb):
    """Z matrix of the cascade by solving the interconnection directly.

    Unknowns: e1a, e2a, e1b, e2b.  Inputs: f1 (= f1a) and f2 (= f2b).
    Constraints: e2a = e1b and f2a = -f1b (flow out of a enters b); the
    internal flow x = f1b = -f2a is a fifth unknown.
    """
    out = np.zeros((2, 2), dtype=complex)
    for k, (f1, f2) in enumerate([(1.0, 0.0), (0.0, 1.0)]):
        # x = [e1a, e2a, e1b, e2b, x]
        A = np.zeros((5, 5), dtype=complex)
        r = np.zeros(5, dtype=complex)
        # e1a = za11 f1 + za12 (-x); e2a = za21 f1 + za22 (-x)
        A[0, [0, 4]] = [1.0, za[0, 1]]
        r[0] = za[0, 0] * f1
        A[1, [1, 4]] = [1.0, za[1, 1]]
        r[1] = za[1, 0] * f1
        # e1b = zb11 x + zb12 f2; e2b = zb21 x + zb22 f2
        A[2, [2, 4]] = [1.0, -zb[0, 0]]
        r[2] = zb[0, 1] * f2
        A[3, [3, 4]] = [1.0, -zb[1, 0]]
        r[3] = zb[1, 1] * f2
        # e2a = e1b
        A[4, [1, 2]] = [1.0, -1.0]
        x = np.linalg.solve(A, r)
        out[:, k] = [x[0], x[3]]
    return out


@SETTINGS
@given(a=two_ports(), b=two_ports())
def test_cascade_matches_interconnection_solve(a, b):
    assume(abs(a[1, 1] + b[0, 0]) > 0.05 * (abs(a[1, 1]) + abs(b[0, 0])))
    ref = _brute_cascade_z(a, b)
    assume(abs(ref[1, 0]) > 1e-3)
    assert_allclose(tp.cascade(a, "z", b, "z", form="z"), ref, rtol=1e-8, atol=1e-9)


# --------------------------------------- erratum 1: (7) cascaded with the coupling is (9)

T0, M0, B0 = 1e-3, 0.1, 1.0
W = np.geomspace(1.0, 0.99 * np.pi / T0, 40)


def _z(w, T):
    return np.exp(1j * w * T)


def _Z_dI(z, m, b, T):
    return m * (2.0 / T) * (z - 1) / (z + 1) + b


def _ZOH(z):
    return (z + 1) / (2 * z)


@pytest.mark.parametrize("k_c,b_c", [(5000.0, 8.0), (200.0, 0.5), (0.0, 3.0)])
def test_erratum_1_cascade_of_7_with_coupling_gives_9_with_minus_one(k_c, b_c):
    z = _z(W, T0)
    zd, zoh = _Z_dI(z, M0, B0, T0), _ZOH(z)
    zc = b_c + k_c * T0 / (z - 1)
    h7 = tp.as_matrix(zd, zoh, -1.0, 0.0)
    # the coupling: a force-transmitting element, e1 = e2, f1 = e2/Z_cI - f2; as an H matrix
    one = np.ones_like(zc)
    h_coupling = tp.as_matrix(0.0 * one, one, -one, 1.0 / zc)
    chain = tp.as_matrix(one, 0.0 * one, 1.0 / zc, one)
    assert_allclose(tp.to_abcd(h_coupling, "h"), chain, rtol=1e-12, atol=1e-14)
    # cascade by the library, and by explicit chain-matrix multiplication
    h9 = tp.cascade(h7, "h", h_coupling, "h", form="h")
    h9_product = tp.from_abcd(np.einsum("ij...,jk...->ik...", tp.to_abcd(h7, "h"), chain), "h")
    expected = tp.as_matrix(zd, zoh, -1.0, 1.0 / zc)
    assert_allclose(h9, expected, rtol=1e-9, atol=1e-9)
    assert_allclose(h9_product, expected, rtol=1e-9, atol=1e-9)
    assert_allclose(h9[1, 0], -1.0, rtol=1e-9)
    lib = tp.impedance_interface_hybrid(W, M0, B0, T0, k_c, b_c)
    assert_allclose(lib.p, expected, rtol=1e-9, atol=1e-9)
    printed = tp.impedance_interface_hybrid(W, M0, B0, T0, k_c, b_c, sign="printed")
    assert np.all(np.abs(printed.p[1, 0] - h9[1, 0]) > 1.9)  # +1 vs -1


@pytest.mark.parametrize("m_c,b_c", [(0.5, 3.0), (np.inf, 10.0), (2e-3, 0.2)])
def test_cascade_of_16_with_coupling_gives_18(m_c, b_c):
    K_p, K_i = 20.0, 500.0
    z = _z(W, T0)
    zd, zoh = _Z_dI(z, M0, B0, T0), _ZOH(z)
    kpi = K_p + K_i * T0 / (z - 1)
    zda = zd + kpi * zoh
    t = zoh * kpi / zda
    yca = 1.0 / b_c + (0.0 if np.isinf(m_c) else T0 / (m_c * (z - 1)))
    zca = 1.0 / yca
    g16 = tp.as_matrix(1.0 / zda, -t, 1.0, 0.0)
    one = np.ones_like(z)
    chain = tp.as_matrix(one, zca, 0.0 * one, one)
    g18 = tp.from_abcd(np.einsum("ij...,jk...->ik...", tp.to_abcd(g16, "g"), chain), "g")
    expected = tp.as_matrix(1.0 / zda, -t, 1.0, zca)
    assert_allclose(g18, expected, rtol=1e-9, atol=1e-12)
    coupling = tp.from_abcd(chain, "g")
    assert_allclose(tp.cascade(g16, "g", coupling, "g", form="g"), expected, rtol=1e-9, atol=1e-12)
    lib = tp.admittance_interface_alt_hybrid(W, M0, B0, T0, K_p, K_i, m_c, b_c)
    assert lib.form == "g"
    assert_allclose(lib.p, expected, rtol=1e-9, atol=1e-12)


# ------------------------------------------------------------ input impedance


@pytest.mark.parametrize("form", FORMS)
@SETTINGS
@given(p=two_ports(), zl=st.one_of(ENTRY, st.sampled_from([0.0, np.inf])))
def test_input_impedance_against_linear_solve(form, p, zl):
    zl = complex(zl)
    den = p[1, 1] + (
        zl if form in ("z", "g") else (0.0 if np.isinf(zl) else (np.inf if zl == 0 else 1 / zl))
    )
    assume(np.isinf(den) or abs(den) > 0.05)
    ref = solve_port1(p, form, zl)
    assume(np.isfinite(ref) and abs(ref) < 1e6)
    got = tp.input_impedance(p, form, Z_L=zl)
    assert_allclose(got, ref, rtol=1e-9, atol=1e-10)
    yl = np.inf if zl == 0 else (0.0 if np.isinf(zl) else 1.0 / zl)
    assert_allclose(tp.input_impedance(p, form, Y_L=yl), ref, rtol=1e-9, atol=1e-10)
    # the same network in every other form gives the same driving-point impedance
    tpo = tp.TwoPort(p[:, :, None], form, np.array([1.0]))
    for other in FORMS:
        assert_allclose(tpo.to(other).input_impedance(Z_L=zl)[0], ref, rtol=1e-8, atol=1e-9)


def test_input_impedance_passive_network_passive_load():
    """A passive reciprocal RLC T-network with a passive load has Re Z_in >= 0 (sign convention
    of the load)."""
    w = np.geomspace(0.1, 1e3, 200)
    s = 1j * w
    R1, R2, R3, L, C = 2.0, 0.5, 1.0, 0.01, 0.02
    zs = R3 + 1.0 / (s * C)
    z = tp.as_matrix(R1 + s * L + zs, zs, zs, R2 + zs)
    for Z_L in (0.0, np.inf, 3.0 + 0.0j, 1.0 + 50.0j, 0.2 - 7.0j, -0.3 + 1.0j):
        zin = tp.input_impedance(z, "z", Z_L=Z_L)
        if np.isinf(Z_L) or Z_L.real >= 0:
            assert np.all(zin.real >= -1e-12)
        # explicit series/parallel reduction: Z_in = R1 + sL + zs || (R2 + Z_L)
        if np.isinf(Z_L):
            ref = R1 + s * L + zs
        else:
            ref = R1 + s * L + 1.0 / (1.0 / zs + 1.0 / (R2 + Z_L))
        assert_allclose(zin, ref, rtol=1e-12)


def test_perfect_transparency_eq_2():
    pt = tp.perfect_transparency()
    assert_allclose(pt, [[0, 1], [-1, 0]], rtol=0, atol=0)
    # lossless: e1 f1 + e2 f2 = 0 for any inputs (f1, e2)
    rng = np.random.default_rng(2)
    for _ in range(10):
        f1, e2 = rng.normal(size=2) + 1j * rng.normal(size=2)
        e1, f2 = pt @ [f1, e2]
        assert abs(e1 * f1 + e2 * f2) < 1e-14
    # the operator feels exactly the environment: Z_in = Z_L
    for Z_L in (0.0, 2.0, 1 - 3j, np.inf):
        got = tp.input_impedance(pt, "h", Z_L=Z_L)
        if np.isinf(Z_L):
            assert np.isinf(got)
        else:
            assert_allclose(got, Z_L, rtol=1e-15, atol=0)


def test_twoport_to_round_trip_and_metadata():
    rng = np.random.default_rng(3)
    p = rng.normal(size=(2, 2, 5)) + 1j * rng.normal(size=(2, 2, 5)) + 3 * np.eye(2)[:, :, None]
    w = np.linspace(1, 5, 5)
    a = tp.TwoPort(p, "h", w)
    b = a.to("g").to("y").to("z").to("h")
    assert b.form == "h"
    assert_allclose(b.w, w, rtol=0)
    assert_allclose(b.p, p, rtol=1e-10, atol=1e-12)


def test_input_impedance_unbounded_where_load_cancels_p22():
    """p22 + load = 0: the 4x4 system forces f1 = 0 for any e1 (the port is an open circuit),
    Z_in = +inf."""
    h = np.array([[1.0, 1.0], [1.0, -2.0]], dtype=complex)
    # brute force: with f1 = 1 the system is singular
    out, inp = _IO["h"]
    A = np.zeros((4, 4), dtype=complex)
    for i in range(2):
        A[i, out[i]] = 1.0
        for j in range(2):
            A[i, inp[j]] -= h[i, j]
    A[2, 2], A[2, 3] = 1.0, 0.5  # Z_L = 1/2, Y_L = 2 = -h22
    A[3, 1] = 1.0
    A_det = np.linalg.det(A)
    assert abs(A_det) < 1e-14
    assert np.isinf(tp.input_impedance(h, "h", Z_L=0.5))
    assert np.isinf(tp.input_impedance(h, "h", Y_L=2.0))
    z = np.array([[1.0, 1.0], [1.0, -3.0]], dtype=complex)
    assert np.isinf(tp.input_impedance(z, "z", Z_L=3.0))
