"""One test per entry of the errata chapter (book/errata.md): each pins the choice made.

Independent derivations only: closed forms written here, python-control, or
the library's generic two-port algebra used against its specialised functions.
"""

import math

import control
import numpy as np
import pytest
from numpy.testing import assert_allclose

import twoport as tp

P = tp.defaults.IMPEDANCE
A = tp.defaults.ADMITTANCE


def test_E1_only_minus_one_in_9_turns_1_into_11():
    m, b, T = P["m"], P["b"], P["T"]
    w = tp.w_grid(T, 3000)
    for k_c, b_c in [(1000.0, 4.0), (5000.0, 5.0), (9000.0, 10.5)]:
        lhs11 = tp.conditions_10_11(w, m, b, T, k_c, b_c)["lhs_11"]
        for sign, expected in [("corrected", True), ("printed", False)]:
            p = tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c, sign=sign).p
            _, _, c2 = tp.llewellyn_terms(p)
            # (11) in the paper's form <=> the second condition of (1) on (9) with -1
            agrees = np.array_equal(c2 >= -1e-12 * np.abs(p[0, 0] * p[1, 1]), lhs11 >= 1 - 1e-12)
            assert agrees == expected, (k_c, b_c, sign)
    # the verdict on the stiffest coupling flips with the printed sign
    s = tp.max_stiffness_coupling(m, b, T)
    kc = 0.999 * s.k_c_max
    assert tp.impedance_interface_hybrid(w, m, b, T, kc, s.b_c).to("h") is not None
    assert tp.is_unconditionally_stable(tp.impedance_interface_hybrid(w, m, b, T, kc, s.b_c).p, w)
    assert not tp.is_unconditionally_stable(
        tp.impedance_interface_hybrid(w, m, b, T, kc, s.b_c, sign="printed").p, w
    )


def test_E2_K_PI_is_the_rectangular_rule():
    T, K_p, K_i = A["T"], A["K_p"], A["K_i"]
    # K_p + K_i T/(z - 1) = (K_p z + K_i T - K_p)/(z - 1) as a python-control object
    K = control.tf([K_p, K_i * T - K_p], [1.0, -1.0], dt=T)
    z = np.exp(1j * tp.w_grid(T, 50) * T)
    assert_allclose(tp.K_PI(z, K_p, K_i, T), K(z), rtol=1e-10)  # control evaluates z - 1 directly
    # the integrator is x[k+1] = x[k] + T e[k]: its impulse response is 0, T, T, T, ...
    pulse = np.array([1.0, 0.0, 0.0, 0.0, 0.0])
    r = control.forced_response(control.tf([T], [1.0, -1.0], dt=T), T=np.arange(5) * T, U=pulse)
    assert_allclose(np.ravel(r.outputs), [0.0, T, T, T, T], atol=1e-15)


def test_E3_defaults_are_consistent_and_physical():
    m, b, T, K_p, K_i = (A[k] for k in ("m", "b", "T", "K_p", "K_i"))
    assert {k: P[k] for k in P} == {k: A[k] for k in P}, "the admittance display is the same device"
    assert m > 0 and b > 0 and T > 0 and K_p > 0 and K_i > 0
    assert b + K_p - K_i * T > 0
    assert np.max(np.abs(tp.inner_loop_poles(m, b, T, K_p, K_i))) < 1


def test_E4_re_p22_is_checked_even_when_re_p11_is_zero():
    p = tp.as_matrix(1j, 1.0, -1.0, -1.0)  # Re z11 = 0, Re z22 = -1: a negative damper at port 2
    _, _, c2 = tp.llewellyn_terms(p)
    assert c2 >= 0, "the second inequality of (1) alone is satisfied"
    for form in ("z", "y", "h", "g"):
        q = tp.convert(p, "z", form)
        assert not tp.llewellyn_test(q, [1.0]).unconditionally_stable, form


@pytest.mark.parametrize("m_c", [1.0, 100.0, 1e4])
def test_E6_mass_damper_violates_21_near_dc(m_c):
    m, b, T, K_p, K_i = (A[k] for k in ("m", "b", "T", "K_p", "K_i"))
    b_c = 1.01 * tp.bound_21_nyquist_limit(m, b, T, K_p, K_i)
    R0 = b * b / (4 * (b + K_p - K_i * T))  # the DC limit, written out
    # Re Z_cA of the series mass-damper, continuous form
    # b_c m_c^2 w^2/(b_c^2 + m_c^2 w^2) ~ m_c^2 w^2/b_c
    w0 = math.sqrt(R0 * b_c) / m_c  # below this the coupling's resistance is under the DC limit
    w = np.geomspace(1e-3 * w0, 0.5 * w0, 20)
    z = np.exp(1j * w * T)
    assert np.all(tp.Z_cA(z, m_c, b_c, T).real < tp.bound_21(w, m, b, T, K_p, K_i))
    d = tp.design_admittance(m, b, T, K_p, K_i, m_c)
    assert not d.feasible and "DC" in d.reason
    # without the integrator, or with a pure damper, the design exists
    assert tp.design_admittance(m, b, T, K_p, 0.0, 10.0).feasible
    assert tp.design_admittance(m, b, T, K_p, K_i, math.inf).feasible


def test_E7_pure_damper_floor_is_the_nyquist_limit_and_scales_like_1_over_T():
    m, b, K_p, K_i = (A[k] for k in ("m", "b", "K_p", "K_i"))
    for T in (1e-3, 5e-4, 2e-4):
        d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
        assert_allclose(d.b_c_min, 2 * m * (K_p - K_i * T / 2) / (b * T), rtol=1e-9)
        assert_allclose(d.worst_w, math.pi / T, rtol=1e-12)


def test_E9_bound_12_does_not_depend_on_the_mass():
    b, T = P["b"], P["T"]
    w = tp.w_grid(T, 500)
    ref = 2 * np.sin(w * T / 4) ** 2 * np.cos(w * T / 2) / (2 * b)
    for m in (1e-3, 0.1, 10.0, 1e3):
        assert_allclose(tp.bound_12(w, m, b, T), ref, rtol=1e-10)


def test_E10_eta_tends_to_one_at_dc_when_a_port_loses_its_real_part():
    """eta -> 1 at DC for a coupling with a spring (9), or with integral action or a finite mass
    (18).

    Not for every coupling: a pure damper on the impedance display tends to
    1 + 2 b/b_c, and with K_i = 0 on the admittance display to 1 + 2 b_c/K_p
    (tests/test_claims.py derives both limits with sympy).
    """
    m, b, T, K_p, K_i = (A[k] for k in ("m", "b", "T", "K_p", "K_i"))
    w = np.array([1e-7, 1e-6]) * math.pi / T
    interfaces = [
        tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c)
        for k_c, b_c in [(100.0, 1.0), (5000.0, 5.0), (9000.0, 10.5)]
    ]
    interfaces.append(tp.admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, math.inf, 4000.0))
    for tpt in interfaces:
        excess = tp.llewellyn_eta(tpt.p) - 1.0
        assert np.all(excess >= -1e-12)
        assert excess[0] < 1e-6
        # eta - 1 = O(w^2): a tenfold lower frequency gives a hundredfold smaller excess
        assert excess[0] <= 0.02 * excess[1] + 1e-13
    # the exceptions: no spring, or no integrator with a pure damper
    eta = tp.llewellyn_eta(tp.impedance_interface_hybrid(w, m, b, T, 0.0, 4.0 * b).p)
    np.testing.assert_allclose(eta, 1.5, rtol=1e-9)
    eta = tp.llewellyn_eta(
        tp.admittance_interface_alt_hybrid(w, m, b, T, K_p, 0.0, math.inf, 4000.0).p
    )
    np.testing.assert_allclose(eta, 1 + 2 * 4000.0 / K_p, rtol=1e-6)


@pytest.mark.parametrize("k_c,b_c", [(1000.0, 1.0), (1000.0, 0.4), (3000.0, 2.0)])
def test_E11_coupling_pole_inside_the_circle_iff_Re_Z_cI_positive(k_c, b_c):
    T = P["T"]
    z_pole = 1 - k_c * T / b_c  # zero of Z_cI = b_c + k_c T/(z - 1), i.e. pole of 1/Z_cI
    assert abs(tp.Z_cI(np.array([z_pole]), k_c, b_c, T)[0]) < 1e-9 * b_c
    inside = abs(z_pole) < 1
    assert inside == (b_c - k_c * T / 2 > 0)
    assert tp.check_impedance(P["m"], P["b"], T, k_c, b_c).unconditionally_stable <= inside


def test_E12_the_stiffest_coupling_touches_the_bound_at_one_frequency():
    m, b, T = P["m"], P["b"], P["T"]
    s = tp.max_stiffness_coupling(m, b, T)
    w = tp.w_grid(T, 20001, spacing="linear")
    ratio = tp.coupling_conductance(w, s.k_c_max, s.b_c, T) / tp.bound_12(w, m, b, T)
    assert ratio.min() >= 1 - 1e-6
    i = int(np.argmin(ratio))
    assert_allclose(w[i], s.worst_w, rtol=1e-3)  # the tangency is at w*
    touching = w[ratio < 1 + 1e-4]
    assert touching.min() > 0.9 * s.worst_w and touching.max() < 1.1 * s.worst_w  # and only there
    assert_allclose(s.worst_w, 2 / T * math.acos((math.sqrt(17) - 1) / 4), rtol=1e-12)
