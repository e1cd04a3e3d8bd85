"""The book's general claims, each tried at the extremes of its family (issue 16).

Each claim the book used to make in a general form ("for every coupling",
"for every termination", "whatever the mass") was found false somewhere.
The corrected statements are tested here against an independent derivation
(sympy limits, a hand-written Jury test, the library's own search pushed to a
larger family), so the book's corrected text cannot drift back.

1. Llewellyn's eta -> 1 at DC exactly when one port's real part vanishes at
   DC: the impedance interface (9) with a spring (k_c > 0); the admittance
   interface (18) with integral action (K_i > 0) or a finite coupling mass.
   Otherwise eta -> 1 + 2 b/b_c (impedance, pure damper) or
   1 + 2 b_c/K_p (admittance, K_i = 0, pure damper).
2. The admittance display's pure damper of (21) is stable in the true
   sampled-data loop for every grip of the family searched (k_h <= 1e5 N/m),
   not for every passive grip: a free handle held by a stiff, massless grip
   destabilises it, and the grip stiffness where the verdict turns is found.
3. The toy's released-hand contact with a rigid wall is stable iff
   0 < k_c < (b + b_c)/T *and* b_c - k_c T/2 < b coth(b T/(2 m)); the second
   condition depends on the mass.
5. The cascade argument of E1: the lower-left entry of (9) is the lower-left
   entry of (7), whatever sign is printed there.
(4, prose contradicting outputs, is fixed by glueing the numbers into the
text; tests/test_claims_book.py reads the values glued into the sampled-data
chapter from the stored notebook and holds them to an independent computation.)
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

import twoport as tp
from twoport import sampled as sim
import twoport.toy as toy

IMP = tp.defaults.IMPEDANCE
ADM = tp.defaults.ADMITTANCE


# ----------------------------------------------------------------- claim 1: eta at DC


def _eta_dc_sympy(p11, p12p21, p22, z, t):
    """Limit of eta = (2 Re p11 Re p22 - Re p12p21)/|p12p21| as w -> 0.

    On the unit circle ``z = (1 + j t)/(1 - j t)`` with ``t = tan(w T/2)`` real, so
    every entry is rational in ``t`` and its real part is ``(f + conj f)/2``.
    """
    zt = (1 + sp.I * t) / (1 - sp.I * t)

    def on(e):
        return sp.together(e.subs(z, zt))

    def re(e):
        return sp.cancel(sp.together((e + sp.conjugate(e)) / 2))

    x12 = on(p12p21)
    num = 2 * re(on(p11)) * re(on(p22)) - re(x12)
    den2 = sp.cancel(sp.together(x12 * sp.conjugate(x12)))
    lim = sp.limit(num / sp.sqrt(den2), t, 0, "+")
    # sqrt((K_p + b)^2 T^2) is (K_p + b) T for positive symbols, once the square is factored
    return sp.simplify(
        lim.replace(
            lambda e: e.is_Pow and e.exp == sp.Rational(1, 2), lambda e: sp.sqrt(sp.factor(e.base))
        )
    )


def test_claim1_impedance_eta_dc_sympy():
    """(9): eta -> 1 iff k_c > 0; a pure damper gives 1 + 2 b/b_c (sympy limit, independent of the
    library)."""
    z = sp.Symbol("z")
    t = sp.Symbol("t", real=True)
    m, b, T, k_c, b_c = sp.symbols("m b T k_c b_c", positive=True)
    Z_dI = m * 2 / T * (z - 1) / (z + 1) + b  # (4), (6)
    ZOH = (z + 1) / (2 * z)  # (5)
    for kc, expected in ((k_c, 1), (0, 1 + 2 * b / b_c)):
        Z_cI = b_c + kc * T / (z - 1)  # (8)
        lim = _eta_dc_sympy(Z_dI, -ZOH, 1 / Z_cI, z, t)
        assert sp.simplify(lim - expected) == 0, (kc, lim)


def test_claim1_admittance_eta_dc_sympy():
    """(18): eta -> 1 iff K_i > 0 or m_c finite; K_i = 0 with a pure damper gives 1 + 2 b_c/K_p."""
    z = sp.Symbol("z")
    t = sp.Symbol("t", real=True)
    m, b, T, K_p, K_i, m_c, b_c = sp.symbols("m b T K_p K_i m_c b_c", positive=True)
    Z_dI = m * 2 / T * (z - 1) / (z + 1) + b
    ZOH = (z + 1) / (2 * z)
    cases = (
        (K_i, 1 / b_c, 1),  # integral action, pure damper
        (K_i, 1 / b_c + T / (m_c * (z - 1)), 1),  # integral action, mass-damper (17)
        (0, 1 / b_c + T / (m_c * (z - 1)), 1),  # no integrator, finite mass
        (0, 1 / b_c, 1 + 2 * b_c / K_p),  # no integrator, pure damper: not marginal
    )
    for ki, Y_cA, expected in cases:
        K = K_p + ki * T / (z - 1)  # (13) with the rectangular rule (E2)
        Z_dA = Z_dI + K * ZOH  # (15)
        Tz = ZOH * K / Z_dA  # (14)
        lim = _eta_dc_sympy(1 / Z_dA, -Tz, 1 / Y_cA, z, t)
        assert sp.simplify(lim - expected) == 0, (ki, Y_cA, lim)


W_DC = np.array([1e-7, 1e-6, 1e-5])


@pytest.mark.parametrize("b_c", [1e-3, 0.5, 4.0, 10.52, 1e3])
def test_claim1_impedance_pure_damper_is_not_marginal_at_dc(b_c):
    """The library at w -> 0 agrees with the limit 1 + 2 b/b_c, from tiny to huge dampers."""
    for b in (1e-3, 1.0, 50.0):
        eta = tp.llewellyn_eta(
            tp.impedance_interface_hybrid(W_DC, IMP["m"], b, IMP["T"], 0.0, b_c).p
        )
        np.testing.assert_allclose(eta, 1 + 2 * b / b_c, rtol=1e-6)


def test_claim1_issue_example_is_one_and_a_half():
    eta = tp.llewellyn_eta(tp.impedance_interface_hybrid(np.array([1e-3]), 0.1, 1, 1e-3, 0, 4).p)
    np.testing.assert_allclose(eta, 1.5, rtol=1e-6)


@pytest.mark.parametrize("k_c", [1e-3, 1.0, 9350.56, 1e6])
def test_claim1_impedance_with_a_spring_tends_to_one(k_c):
    """Any spring, however weak, makes (9) marginal at DC (slowly for a weak spring: Re(1/Z_cI) ~
    w^2)."""
    w = np.array([1e-7 * min(k_c, 1.0)])  # eta - 1 ~ 2 b b_c w^2/k_c^2
    eta = tp.llewellyn_eta(
        tp.impedance_interface_hybrid(w, IMP["m"], IMP["b"], IMP["T"], k_c, 1e4).p
    )
    np.testing.assert_allclose(eta, 1.0, atol=1e-6)


def test_claim1_admittance_extremes():
    m, b, T, K_p = ADM["m"], ADM["b"], ADM["T"], ADM["K_p"]
    # K_i = 0, pure damper: 1 + 2 b_c/K_p (401 at b_c = 4000 N s/m, the K_i = 0 Nyquist floor)
    for b_c in (1.0, 4000.0):
        eta = tp.llewellyn_eta(
            tp.admittance_interface_alt_hybrid(W_DC, m, b, T, K_p, 0.0, math.inf, b_c).p
        )
        np.testing.assert_allclose(eta, 1 + 2 * b_c / K_p, rtol=1e-6)
    # K_i > 0 (any pure damper) or a finite mass: marginal
    for K_i, m_c in ((ADM["K_i"], math.inf), (1e-2, math.inf), (0.0, 0.5), (ADM["K_i"], 0.5)):
        w = np.array([1e-10]) if K_i == 1e-2 else W_DC
        eta = tp.llewellyn_eta(
            tp.admittance_interface_alt_hybrid(w, m, b, T, K_p, K_i, m_c, 4000.0).p
        )
        np.testing.assert_allclose(eta, 1.0, atol=1e-4)


# ------------------------------------------------ claim 2: (21) and the true loop


def _pure_damper():
    return sim.AdmittanceInterface(
        ADM["m"],
        ADM["b"],
        ADM["T"],
        ADM["K_p"],
        ADM["K_i"],
        math.inf,
        tp.bound_21_nyquist_limit(**ADM),
    )


def _free_stiff_grip_radius(k_h):
    poles = sim.closed_loop_poles(_pure_damper(), sim.Human(0.0, 0.0, k_h), sim.Environment("free"))
    return poles.radius


def test_claim2_bound_21_damper_is_3950():
    assert tp.bound_21_nyquist_limit(**ADM) == pytest.approx(3950.0, rel=1e-12)


def test_claim2_stable_for_the_family_searched():
    assert sim.worst_termination(_pure_damper()).stable


def test_claim2_stiffer_grips_destabilise_the_pure_damper():
    """The library's own search, with grips up to 1e6 N/m, finds a free handle in a massless stiff
    grip."""
    wc = sim.worst_termination(_pure_damper(), sim.TerminationFamily(k_h_max=1e6))
    assert not wc.stable
    assert wc.radius == pytest.approx(1.061, abs=2e-3)
    assert wc.human.k_h == pytest.approx(1e6, rel=1e-6) and wc.human.m_h < 0.01  # a light hand
    assert wc.env.kind == "free"


def test_claim2_where_the_verdict_turns():
    """One parameter decides: the grip stiffness; it turns between 1e5 and 1e6 N/m."""
    assert _free_stiff_grip_radius(1e5) < 1.0 < _free_stiff_grip_radius(1e6)
    good, bad = tp.verdict_boundary(
        lambda k: _free_stiff_grip_radius(k) < 1.0, 1e5, 1e6, n=40, log=True
    )
    assert 1e5 < good < bad < 1e6 and bad / good < 1 + 1e-9
    # an independent check of the turning point: the radius crosses 1 there, continuously
    assert _free_stiff_grip_radius(good * 0.99) < 1.0 < _free_stiff_grip_radius(bad * 1.01)


# ------------------------------------------------ claim 3: the toy's released-hand limit


def _jury_stable(m, b, T, k_c, b_c):
    """Hand-written: z^2 - (1 + a - g b_c) z + (a - g b_c + g k_c T), exact hold, rigid wall, no
    grip."""
    a = math.exp(-b * T / m)
    g = (1 - a) / b if b > 0 else T / m
    r = np.roots([1.0, -(1 + a - g * b_c), a - g * b_c + g * k_c * T])
    return bool(np.max(np.abs(r)) < 1.0), float(np.max(np.abs(r)))


def _two_conditions(m, b, T, k_c, b_c):
    coth = 2 * m / T if b == 0 else b / math.tanh(b * T / (2 * m))
    return 0 < k_c < (b + b_c) / T and b_c - k_c * T / 2 < coth


def test_claim3_issue_counterexample():
    """m = 0.05 kg, b = 20 N s/m, T = 5 ms: the stiffest coupling of (12) has no stable contact at
    all."""
    m, b, T = 0.05, 20.0, 5e-3
    d = tp.max_stiffness_coupling(m, b, T)
    assert d.k_c_max < (b + d.b_c) / T  # the one-condition claim says: stable
    stable, radius = _jury_stable(m, b, T, d.k_c_max, d.b_c)
    assert not stable and radius == pytest.approx(8.07, abs=0.01)
    assert not _two_conditions(m, b, T, d.k_c_max, d.b_c)
    with pytest.raises(ValueError, match="coth"):
        toy.released_hand_rigid_limit(m, b, T, d.b_c)


def test_claim3_two_conditions_are_exact_at_the_extremes():
    """Across decades of m, b, T, k_c, b_c (b = 0 and bT/m large included) the two conditions are
    the verdict."""
    rng = np.random.default_rng(16)
    seen = {True: 0, False: 0}
    for _ in range(4000):
        m = 10 ** rng.uniform(-3, 1)
        b = 0.0 if rng.random() < 0.1 else 10 ** rng.uniform(-3, 3)
        T = 10 ** rng.uniform(-4.5, -1.5)
        b_c = 10 ** rng.uniform(-2, 4)
        k_c = 10 ** rng.uniform(-1, 7)
        stable, radius = _jury_stable(m, b, T, k_c, b_c)
        if abs(radius - 1.0) < 1e-9:
            continue  # on the boundary: rounding decides
        assert stable == _two_conditions(m, b, T, k_c, b_c), (m, b, T, k_c, b_c, radius)
        seen[stable] += 1
    assert min(seen.values()) > 200  # both verdicts were exercised


def test_claim3_library_poles_agree_with_the_hand_written_polynomial():
    m, b, T = 0.05, 20.0, 5e-3
    d = tp.max_stiffness_coupling(m, b, T)
    s = toy.Scenario(k_c=d.k_c_max, b_c=d.b_c, m=m, b=b, T=T, k_h=0.0, b_h=0.0, m_h=0.0)
    assert toy.contact_poles(s).radius == pytest.approx(
        _jury_stable(m, b, T, d.k_c_max, d.b_c)[1], rel=1e-9
    )


# ------------------------------------------------ claim 5: E1, whichever sign is printed


def test_claim5_cascade_carries_the_lower_left_entry_of_7_into_9():
    """Cascading a display (7) with any lower-left entry h21 with the coupling gives (9) with the
    same h21."""
    Z_d, zoh, Z_c, h21, v_h, F_e = sp.symbols("Z_d ZOH Z_c h21 v_h F_e")
    # display (7): F_h = Z_d v_h + ZOH F_d, -v_d = h21 v_h; coupling: F_d = F_e, v_d = v_e + F_e/Z_c
    F_d = F_e
    v_d = -h21 * v_h
    v_e = v_d - F_e / Z_c
    F_h = Z_d * v_h + zoh * F_d
    H9 = sp.Matrix(
        [[sp.diff(F_h, v_h), sp.diff(F_h, F_e)], [sp.diff(-v_e, v_h), sp.diff(-v_e, F_e)]]
    )
    assert sp.simplify(H9 - sp.Matrix([[Z_d, zoh], [h21, 1 / Z_c]])) == sp.zeros(2, 2)
    # with (7) as printed (h21 = -1) the library's corrected (9) is the cascade
    w = np.geomspace(1e-2, 3e3, 7)
    p = tp.impedance_interface_hybrid(w, **IMP, k_c=100.0, b_c=5.0).p
    assert np.allclose(p[1, 0], -1.0)


def test_claim2_the_family_verdict_turns_near_9e5():
    """The search's verdict, as the family's stiffest grip grows, turns where the massless free
    grip turns."""
    good, bad = tp.verdict_boundary(
        lambda K: sim.worst_termination(_pure_damper(), sim.TerminationFamily(k_h_max=K)).stable,
        1e5,
        1e6,
        n=12,
        log=True,
    )
    g0, b0 = tp.verdict_boundary(
        lambda k: _free_stiff_grip_radius(k) < 1.0, 1e5, 1e6, n=40, log=True
    )
    assert 8e5 < good < bad < 1e6
    assert good <= b0 * (1 + 1e-3) and bad >= g0 * (1 - 1e-3)
