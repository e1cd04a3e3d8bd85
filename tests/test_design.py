"""Tests of the design procedures in :mod:`twoport.design`, by independent derivation.

Nothing here reuses the library's algebra: the closed forms are derived with
sympy from the max-min problem, and the admissible intervals are recomputed
by brute force from the *original* inequalities (12) and (21), with this
file's own numpy formulas for ``Z_dI``, ``ZOH``, ``Z_cI``, ``K_PI``,
``T(z)``, ``Z_dA`` and ``Z_cA`` on the unit circle, a dense frequency grid and
plain bisection.

Notation: ``x = w T/2``, ``u = cos x``, ``K = k_c T/2``, ``a = b_c - K``.
"""

import math
import re

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import minimize_scalar

import twoport as tp

M0, B0, T0 = tp.defaults.IMPEDANCE["m"], tp.defaults.IMPEDANCE["b"], tp.defaults.IMPEDANCE["T"]
ADM = tp.defaults.ADMITTANCE


# --------------------------------------------------------------------------
# sympy: the stiffest coupling, derived here from the max-min problem
# --------------------------------------------------------------------------


def _derive_stiffest():
    """kappa^2 = max_alpha min_u g(alpha, u), g = (2 alpha - alpha^2 u(1-u))(1+u)/u^3.

    Envelope condition dg/dalpha = 0 gives alpha u (1-u) = 1; stationarity in u
    then leaves a polynomial in u whose root in (0, 1) is u*.
    """
    u, al = sp.symbols("u alpha", positive=True)
    g = (2 * al - al**2 * u * (1 - u)) * (1 + u) / u**3
    sol_al = sp.solve(sp.diff(g, al), al)
    assert len(sol_al) == 1
    al_u = sp.simplify(sol_al[0])
    assert sp.simplify(al_u * u * (1 - u) - 1) == 0  # the envelope condition
    stat = sp.factor(sp.numer(sp.together(sp.diff(g, u).subs(al, al_u))))
    poly = sp.Poly(stat, u)
    roots = [r for r in sp.solve(poly.as_expr(), u) if r.is_real and 0 < r < 1]
    assert len(roots) == 1
    u_s = sp.simplify(roots[0])
    al_s = sp.simplify(al_u.subs(u, u_s))
    kap2 = sp.simplify(g.subs({al: al_s, u: u_s}))
    # second-order conditions: concave in alpha, a local minimum in u
    assert sp.diff(g, al, 2).subs({al: al_s, u: u_s}) < 0
    assert sp.N(sp.diff(g, u, 2).subs({al: al_s, u: u_s})) > 0
    return u, stat, u_s, al_s, kap2


_U, _STAT, _U_S, _AL_S, _KAP2_S = _derive_stiffest()
U_S = float(_U_S)
AL_S = float(_AL_S)
KAP_S = math.sqrt(float(_KAP2_S))


def test_sympy_stationarity_polynomial_is_2u2_plus_u_minus_2():
    # the stationarity numerator must contain the factor 2 u^2 + u - 2 (and nothing else vanishing
    # in (0,1))
    q, r = sp.div(sp.Poly(_STAT, _U), sp.Poly(2 * _U**2 + _U - 2, _U))
    assert r.is_zero
    assert sp.simplify(_U_S - (sp.sqrt(17) - 1) / 4) == 0


def test_sympy_closed_form_matches_library_constants():
    assert tp.U_STAR == pytest.approx(U_S, rel=1e-14)
    assert tp.ALPHA_STAR == pytest.approx(AL_S, rel=1e-14)
    assert tp.KAPPA_STAR == pytest.approx(KAP_S, rel=1e-14)
    # kappa*^2 = alpha*(1 + u*)/u*^3 (the brief's form) and alpha* = 1/(u*(1-u*))
    assert sp.simplify(_KAP2_S - _AL_S * (1 + _U_S) / _U_S**3) == 0
    assert sp.simplify(_AL_S - 1 / (_U_S * (1 - _U_S))) == 0
    assert KAP_S == pytest.approx(
        4.6752806673, rel=1e-9
    )  # ~4.68x Colgate-Schenkel's 2b/T, k_c ~ 9.35 b/T


def _g(al, u):
    return (2 * al - al**2 * u * (1 - u)) * (1 + u) / u**3


def test_bruteforce_maxmin_agrees_with_closed_form():
    """Max over alpha of min over u of g on dense, successively zoomed grids (no library code)."""
    u_glob = np.linspace(1e-3, 1.0, 4001)  # guards against a competing minimum anywhere in (0, 1]
    a_lo, a_hi = 1.0, 30.0
    u_c, du = 0.5, 0.5
    best = None
    for _ in range(7):
        al = np.linspace(a_lo, a_hi, 201)[:, None]
        u = np.unique(
            np.concatenate([u_glob, np.linspace(max(u_c - du, 1e-4), min(u_c + du, 1.0), 4001)])
        )[None, :]
        vals = _g(al, u)
        jmin = np.argmin(vals, axis=1)
        inner = vals[np.arange(al.shape[0]), jmin]
        i = int(np.argmax(inner))
        best = (float(al[i, 0]), float(u[0, jmin[i]]), float(inner[i]))
        step_a = (a_hi - a_lo) / 200
        a_lo, a_hi = best[0] - 3 * step_a, best[0] + 3 * step_a
        u_c, du = best[1], max(du / 30, 1e-9)
    al_bf, u_bf, k2_bf = best
    assert math.sqrt(k2_bf) == pytest.approx(KAP_S, rel=1e-6)
    assert al_bf == pytest.approx(AL_S, rel=1e-6)
    assert u_bf == pytest.approx(U_S, rel=1e-6)


# --------------------------------------------------------------------------
# own unit-circle formulas and brute force on the ORIGINAL inequality (12)
# --------------------------------------------------------------------------


def _circle(x):
    """z - 1, z + 1, z on the unit circle z = exp(2 j x), to full precision."""
    e = np.exp(1j * x)
    return 2j * np.sin(x) * e, 2.0 * np.cos(x) * e, e * e


def _abs_minus_re(c):
    """|c| - Re c without cancellation (= Im^2/(|c| + Re c) where Re c > 0)."""
    a, r = np.abs(c), c.real
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(r > 0, c.imag**2 / (a + r), a - r)


def ratio_12(x, m, b, T, k_c, b_c):
    """Re(1/Z_cI) divided by the right-hand side of (12); (12) holds at x iff >= 1."""
    zm1, zp1, z = _circle(x)
    Z_dI = m * (2.0 / T) * zm1 / zp1 + b  # Tustin (4), (6)
    zoh = zp1 / (2.0 * z)  # (5)
    Z_cI = b_c + k_c * T / zm1  # (8): s -> (z-1)/T
    lhs = (1.0 / Z_cI).real
    with np.errstate(divide="ignore", invalid="ignore"):
        rhs = _abs_minus_re(zoh) / (2.0 * Z_dI.real)  # (1 - cos(angle ZOH)) |ZOH| / (2 Re Z_dI)
        return lhs / rhs


def x_grid(n_lin=20001, n_log=2000, x_lo=1e-7):
    """Dense grid of x = w T/2 in (0, pi/2): uniform, plus a log-spaced part down to x_lo near
    DC."""
    return np.unique(
        np.concatenate([np.geomspace(x_lo, 1e-2, n_log), np.linspace(0, np.pi / 2, n_lin)[1:-1]])
    )


X_STD = x_grid()


def rho_12(k_c, b_c, m=M0, b=B0, T=T0, X=X_STD):
    return float(np.min(ratio_12(X, m, b, T, k_c, b_c)))


def bruteforce_k_interval(b_c, m=M0, b=B0, T=T0, X=X_STD):
    """The admissible k_c interval from (12) by scan + bisection; None when empty.

    rho(k) = min_w ratio is quasi-concave in k (each ratio's super-level sets
    are intervals), and k >= 2 b_c/T gives Re(1/Z_cI) <= 0, so bisection works.
    """

    def rho(k):
        return rho_12(k, b_c, m, b, T, X)

    k_top = 2.0 * b_c / T
    ks = np.linspace(0.0, k_top, 41)[:-1]
    r = np.array([rho(k) for k in ks])
    i = int(np.argmax(r))
    if r[i] >= 1.0:
        k_f = float(ks[i])
    else:
        res = minimize_scalar(
            lambda k: -rho(k),
            bounds=(ks[max(i - 1, 0)], ks[min(i + 1, len(ks) - 1)]),
            method="bounded",
            options={"xatol": 1e-10 * k_top},
        )
        if -res.fun < 1.0:
            return None
        k_f = float(res.x)

    def bisect(lo, hi, lo_feasible):
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if (rho(mid) >= 1.0) == lo_feasible:
                lo = mid
            else:
                hi = mid
            if hi - lo <= 1e-12 * k_top:
                break
        return 0.5 * (lo + hi)

    k_hi = bisect(k_f, k_top, True)
    k_lo = 0.0 if rho(0.0) >= 1.0 else bisect(0.0, k_f, False)
    return k_lo, k_hi


def dc_root(b, T, b_c):
    """Largest k_c with k_c^2 T^2 <= 16 b (b_c - k_c T/2): y = k_c T solves y^2 + 8 b y - 16 b
    b_c = 0."""
    return 4.0 * (math.sqrt(b * b + b * b_c) - b) / T


def test_own_ratio_matches_margin_identity():
    """(12) <=> 2ab - a^2 u(1-u) - K^2 u^3/(1+u) >= 0: the margin equals (Re(1/Z_cI) - bound)
    2b(a^2 + K^2 cot^2 x)."""
    rng = np.random.default_rng(11)
    for _ in range(50):
        b = 10 ** rng.uniform(-1, 1)
        T = 10 ** rng.uniform(-4, -2)
        b_c = 10 ** rng.uniform(-1, 1.5) * b
        k_c = rng.uniform(0, 1.9) * b_c / T
        x = rng.uniform(1e-3, np.pi / 2 - 1e-3, 64)
        u = np.cos(x)
        K, a = k_c * T / 2, b_c - k_c * T / 2
        bound = u * (1 - u) / (2 * b)
        lhs = a / (a * a + (K / np.tan(x)) ** 2)
        expect = (lhs - bound) * 2 * b * (a * a + (K / np.tan(x)) ** 2)
        got = tp.impedance_margin_u(u, b, k_c, b_c, T)
        np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-12 * b * b_c)
        # and my ratio from the complex formulas agrees with the closed form Re(1/Z_cI)/bound
        np.testing.assert_allclose(ratio_12(x, 0.37, b, T, k_c, b_c), lhs / bound, rtol=1e-9)


# ---------------------------------------------------------------- stiffest


@pytest.mark.parametrize(
    "m,b,T", [(0.1, 1.0, 1e-3), (2.0, 3.7, 2.5e-4), (1e-3, 0.05, 1e-2), (50.0, 20.0, 1e-4)]
)
def test_max_stiffness_coupling_closed_form(m, b, T):
    d = tp.max_stiffness_coupling(m, b, T)
    assert d.feasible
    assert d.k_c_max == pytest.approx(2 * KAP_S * b / T, rel=1e-12)
    assert d.b_c == pytest.approx((AL_S + KAP_S) * b, rel=1e-12)
    assert d.worst_w == pytest.approx(2 * math.acos(U_S) / T, rel=1e-12)
    # the returned k_c_min is the lower end of the interval at that b_c
    d2 = tp.design_impedance(m, b, T, d.b_c)
    assert d.k_c_min == pytest.approx(d2.k_c_min, rel=1e-12)
    # the design procedure at b_c* recovers the closed form and its tight frequency
    assert d2.k_c_max == pytest.approx(2 * KAP_S * b / T, rel=1e-9)
    assert d2.worst_w == pytest.approx(2 * math.acos(U_S) / T, rel=1e-6)


def test_max_stiffness_independent_of_mass():
    ref = tp.max_stiffness_coupling(1.0, 1.5, 1e-3)
    for m in (1e-4, 1e-2, 0.1, 10.0, 1e3):
        d = tp.max_stiffness_coupling(m, 1.5, 1e-3)
        assert d.k_c_max == pytest.approx(ref.k_c_max, rel=1e-12)
        assert d.b_c == pytest.approx(ref.b_c, rel=1e-12)
        assert d.k_c_min == pytest.approx(ref.k_c_min, rel=1e-9)
        assert d.worst_w == pytest.approx(ref.worst_w, rel=1e-12)
    # and the brute force on (12) (which does contain m through Z_dI) gives the same interval for
    # any m
    for m in (1e-3, 10.0):
        lo, hi = bruteforce_k_interval(ref.b_c, m=m, b=1.5, T=1e-3)
        assert hi == pytest.approx(ref.k_c_max, rel=1e-6)
        assert lo == pytest.approx(ref.k_c_min, rel=1e-6)


def test_stiffest_coupling_bruteforce_and_tightness():
    d = tp.max_stiffness_coupling(M0, B0, T0)
    lo, hi = bruteforce_k_interval(d.b_c)
    assert hi == pytest.approx(2 * KAP_S * B0 / T0, rel=1e-6)
    assert lo == pytest.approx(d.k_c_min, rel=1e-6)
    # b_c* is where k_c_max(b_c) peaks: a little more or less damping gives a softer maximum
    for f in (0.97, 1.03):
        lo_f, hi_f = bruteforce_k_interval(f * d.b_c)
        assert hi_f < hi * (1 - 1e-5)
        assert tp.design_impedance(M0, B0, T0, f * d.b_c).k_c_max < d.k_c_max * (1 - 1e-5)
    # the brute-force worst frequency at k_c_max is (2/T) arccos(u*)
    r = ratio_12(X_STD, M0, B0, T0, d.k_c_max, d.b_c)
    assert 2 * X_STD[np.argmin(r)] / T0 == pytest.approx(2 * math.acos(U_S) / T0, rel=1e-3)


def test_scaling_laws():
    base = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    for lam, mu in [(2.0, 1.0), (1.0, 0.25), (7.5, 3.0), (0.01, 10.0)]:
        d = tp.max_stiffness_coupling(0.1, lam * 1.0, mu * 1e-3)
        assert d.k_c_max == pytest.approx(base.k_c_max * lam / mu, rel=1e-12)  # k_c ~ b/T
        assert d.b_c == pytest.approx(base.b_c * lam, rel=1e-12)  # b_c ~ b, independent of T
        assert d.worst_w == pytest.approx(base.worst_w / mu, rel=1e-12)
        for bc in (3.0, 9.5, 10.8):
            e0 = tp.design_impedance(0.1, 1.0, 1e-3, bc)
            e = tp.design_impedance(0.1, lam, mu * 1e-3, lam * bc)
            assert e.k_c_max == pytest.approx(e0.k_c_max * lam / mu, rel=1e-9)
            assert e.k_c_min == pytest.approx(e0.k_c_min * lam / mu, rel=1e-9, abs=1e-9 * e.k_c_max)


# ----------------------------------------------------- design_impedance

B_C_CASES = [0.05, 1.0, 4.0, 8.0, 8.5, 9.0, 9.8, 10.0, 10.52, 10.8, 11.0]


@pytest.mark.parametrize("b_c", B_C_CASES)
def test_design_impedance_matches_bruteforce(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert d.feasible and d.reason == ""
    lo, hi = bruteforce_k_interval(b_c)
    assert d.k_c_max == pytest.approx(hi, rel=1e-6)
    if lo == 0.0:
        assert d.k_c_min == pytest.approx(0.0, abs=1e-9 * d.k_c_max)
    else:
        assert d.k_c_min == pytest.approx(lo, rel=1e-6)


@pytest.mark.parametrize(
    "m,b,T,b_c",
    [(2.0, 3.7, 2.5e-4, 3.7 * 5.0), (2.0, 3.7, 2.5e-4, 3.7 * 10.3), (1e-3, 0.05, 1e-2, 0.05 * 9.2)],
)
def test_design_impedance_matches_bruteforce_other_devices(m, b, T, b_c):
    d = tp.design_impedance(m, b, T, b_c)
    lo, hi = bruteforce_k_interval(b_c, m=m, b=b, T=T)
    assert d.k_c_max == pytest.approx(hi, rel=1e-6)
    assert d.k_c_min == pytest.approx(lo, rel=1e-6, abs=1e-9 * hi)


@pytest.mark.parametrize("b_c", [1.0, 8.0, 9.0, 10.0, 10.52, 11.0])
def test_design_impedance_endpoints_are_tight(b_c):
    """Just inside the interval (12) holds everywhere; just outside it fails somewhere (own
    formula, dense grid)."""
    d = tp.design_impedance(M0, B0, T0, b_c)
    eps = 1e-6 * d.k_c_max
    assert rho_12(d.k_c_max - eps, b_c) >= 1.0
    assert rho_12(d.k_c_max + eps, b_c) < 1.0
    if d.k_c_min > 0:
        assert rho_12(d.k_c_min + eps, b_c) >= 1.0
        assert rho_12(d.k_c_min - eps, b_c) < 1.0
    else:
        assert rho_12(0.0, b_c) >= 1.0
    # the library's own conductance and bound agree with the verdict
    w = tp.w_grid(T0, 4000, w_min=1e-6 * math.pi / T0)
    mid = 0.5 * (max(d.k_c_min, 0.0) + d.k_c_max)
    assert np.all(tp.coupling_conductance(w, mid, b_c, T0) >= tp.bound_12(w, M0, B0, T0))


@pytest.mark.parametrize("b_c", [9.0, 11.0])
def test_design_impedance_k_c_min_accuracy_claim(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    lo, _ = bruteforce_k_interval(
        b_c
    )  # this grid reproduces a 40-digit mpmath solution of (*) to 1e-10
    assert d.k_c_min == pytest.approx(lo, rel=1e-8)


@pytest.mark.parametrize("b_c", [9.0, 10.52, 11.0])
def test_design_impedance_k_c_min_passes_check(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert tp.check_impedance(M0, B0, T0, d.k_c_min, b_c).unconditionally_stable


@pytest.mark.parametrize("b_c", [1.0, 9.0, 10.52, 11.0])
def test_design_impedance_k_c_max_passes_check(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert tp.check_impedance(M0, B0, T0, d.k_c_max, b_c).unconditionally_stable


def test_k_c_min_zero_iff_b_c_at_most_8b():
    for b in (1.0, 0.3):
        for f in (0.01, 1.0, 5.0, 7.99):
            assert tp.design_impedance(M0, b, T0, f * b).k_c_min == 0.0
            assert rho_12(0.0, f * b, b=b) >= 1.0  # k_c = 0 satisfies (12): min ratio = 8b/b_c
        d8 = tp.design_impedance(M0, b, T0, 8.0 * b)
        assert d8.k_c_min == pytest.approx(0.0, abs=1e-9 * d8.k_c_max)
        for f in (8.0001, 8.01, 9.0, 10.0):
            d = tp.design_impedance(M0, b, T0, f * b)
            assert d.k_c_min > 0.0
            assert rho_12(0.0, f * b, b=b) < 1.0
        assert rho_12(0.0, 8.0 * b, b=b) == pytest.approx(1.0, rel=1e-8)
    # just above 8b the lower end is small and still reproduced
    lo, _ = bruteforce_k_interval(8.01)
    assert tp.design_impedance(M0, B0, T0, 8.01).k_c_min == pytest.approx(lo, rel=1e-5)


def test_low_frequency_limit_sympy():
    """lim_{x->0} Re(1/Z_cI)/bound = 4 a b/K^2, so (12) at DC is k_c^2 T^2 <= 16 b (b_c - k_c
    T/2)."""
    x, a, K, b, T, k, bc = sp.symbols("x a K b T k b_c", positive=True)
    ratio = (a / (a**2 + K**2 * sp.cot(x) ** 2)) / ((1 - sp.cos(x)) * sp.cos(x) / (2 * b))
    assert sp.simplify(sp.limit(ratio, x, 0) - 4 * a * b / K**2) == 0
    cond = (K**2 - 4 * a * b).subs({K: k * T / 2, a: bc - k * T / 2})
    assert sp.expand(4 * cond - (k**2 * T**2 - 16 * b * (bc - k * T / 2))) == 0
    roots = [r for r in sp.solve(cond, k) if r.is_positive is not False]
    assert len(roots) == 1
    assert sp.simplify(roots[0] - 4 * (sp.sqrt(b**2 + b * bc) - b) / T) == 0


@pytest.mark.parametrize("b_c", [0.01, 0.5, 1.0, 4.0, 8.0, 9.0])
def test_small_b_c_k_c_max_is_dc_root(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert d.k_c_max == pytest.approx(dc_root(B0, T0, b_c), rel=1e-9)
    assert d.worst_w == 0.0  # tight only as w -> 0
    # the brute-force ratio at k_c_max is smallest (= 1) at the lowest grid frequency, larger in the
    # band
    r = ratio_12(X_STD, M0, B0, T0, d.k_c_max, b_c)
    assert r[0] == pytest.approx(1.0, abs=1e-9) and r[0] <= r.min() + 1e-12
    assert np.all(r[X_STD > 1e-2] > 1.0 + 1e-9)


@pytest.mark.parametrize("b_c", [10.0, 10.52, 11.0])
def test_large_b_c_k_c_max_below_dc_root_and_worst_w(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert d.k_c_max < dc_root(B0, T0, b_c) * (1 - 1e-6)
    r = ratio_12(X_STD, M0, B0, T0, d.k_c_max, b_c)
    assert d.worst_w == pytest.approx(2 * X_STD[np.argmin(r)] / T0, rel=1e-3)
    assert d.worst_w > 0


def test_design_impedance_infeasible_cases():
    for b, b_c in [(0.0, 5.0), (1.0, 0.0), (0.0, 0.0)]:
        d = tp.design_impedance(M0, b, T0, b_c)
        assert not d.feasible
        assert isinstance(d.reason, str) and len(d.reason) > 10
        assert math.isnan(d.k_c_max) and math.isnan(d.k_c_min)
        # independently: no k_c satisfies (12) (b = 0: the bound is infinite; b_c = 0: Re(1/Z_cI) <
        # 0)
        for k in (0.0, 10.0, 1e3, 1e5):
            if k == 0.0 and b_c == 0.0:
                continue
            assert rho_12(k, b_c, b=b) < 1.0
    assert "b = 0" in tp.design_impedance(M0, 0.0, T0, 5.0).reason
    assert "b_c = 0" in tp.design_impedance(M0, 1.0, T0, 0.0).reason
    assert not tp.max_stiffness_coupling(M0, 0.0, T0).feasible


def _critical_b_c():
    """Largest feasible b_c/b: the discriminant of (*) in K must be >= 0 at every u."""
    u, c, K = sp.symbols("u c K", positive=True)
    a = c - K
    q = sp.expand(a**2 * u * (1 - u) + K**2 * u**3 / (1 + u) - 2 * a)  # b = 1
    A, B, C = sp.Poly(q, K).all_coeffs()
    disc = sp.factor(sp.together(B**2 - 4 * A * C))
    # disc = 4 (c u^2 + 1)(c u^3 - c u^2 + u + 1)/(u + 1) up to the positive factor
    num = sp.numer(disc)
    crit = sp.solve([num, sp.diff(num, u)], [c, u], dict=True)
    crit = [s for s in crit if 0 < s[u] < 1]
    assert len(crit) == 1
    return crit[0][c], crit[0][u]


def test_largest_feasible_b_c():
    c_s, u_s = _critical_b_c()
    assert sp.simplify(c_s - (11 + 5 * sp.sqrt(5)) / 2) == 0  # = golden ratio ** 5
    assert sp.simplify(u_s - (sp.sqrt(5) - 1) / 2) == 0
    crit = float(c_s)
    for b in (1.0, 2.5):
        assert tp.design_impedance(M0, b, T0, crit * b * (1 - 1e-6)).feasible
        hi = tp.design_impedance(M0, b, T0, crit * b * (1 + 1e-6))
        assert not hi.feasible and "too large" in hi.reason
    # brute force on (12): a narrow interval just below, nothing just above
    below = bruteforce_k_interval(crit * (1 - 1e-4))
    assert below is not None and below[1] - below[0] < 0.05 * below[1]
    d = tp.design_impedance(M0, B0, T0, crit * (1 - 1e-4))
    assert d.k_c_max == pytest.approx(below[1], rel=1e-6)
    assert d.k_c_min == pytest.approx(below[0], rel=1e-6)
    assert bruteforce_k_interval(crit * (1 + 1e-4)) is None


@pytest.mark.parametrize("b_c", [12.0, 20.0, 1e3, 1e6])
def test_huge_b_c_infeasible(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    assert not d.feasible and "too large" in d.reason
    assert bruteforce_k_interval(b_c) is None


def test_design_impedance_grid_refinement():
    """Very dense brute force (6e4 uniform + 4000 log points) reproduces the design to 1e-6."""
    Xd = x_grid(60001, 4000, 1e-8)
    for b_c in (4.0, 10.3):
        d = tp.design_impedance(M0, B0, T0, b_c)
        lo, hi = bruteforce_k_interval(b_c, X=Xd)
        assert d.k_c_max == pytest.approx(hi, rel=1e-6)
        assert d.k_c_min == pytest.approx(lo, rel=1e-6, abs=1e-9 * hi)
        lo2, hi2 = bruteforce_k_interval(b_c)  # the standard grid already agrees with the dense one
        assert hi2 == pytest.approx(hi, rel=1e-7)


# --------------------------------------------------------------------------
# admittance display, own formulas for (21)
# --------------------------------------------------------------------------


def adm_parts(x, m, b, T, K_p, K_i):
    zm1, zp1, z = _circle(x)
    Z_dI = m * (2.0 / T) * zm1 / zp1 + b
    zoh = zp1 / (2.0 * z)
    K_PI = K_p + K_i * T / zm1  # rectangular PI, K_p + K_i T/(z-1)
    Z_dA = Z_dI + K_PI * zoh  # (15)
    Tz = zoh * K_PI / Z_dA  # (14)
    return Z_dA, Tz


def bound21(x, m, b, T, K_p, K_i):
    Z_dA, Tz = adm_parts(x, m, b, T, K_p, K_i)
    with np.errstate(divide="ignore", invalid="ignore"):
        return _abs_minus_re(Tz) / (2.0 * (1.0 / Z_dA).real)


def re_Z_cA(x, m_c, b_c, T):
    zm1, _, _ = _circle(x)
    Y = 1.0 / b_c + (0.0 if math.isinf(m_c) else T / (m_c * zm1))  # (17)
    return (1.0 / Y).real


def nyquist_limit_21(m, b, T, K_p, K_i):
    return 2 * m * max(K_p - K_i * T / 2, 0.0) / (b * T)


def dc_limit_21(b, T, K_p, K_i):
    return b * b / (4 * (b + K_p - K_i * T))


XA = np.unique(
    np.concatenate(
        [
            np.geomspace(1e-7, 1e-2, 2000),
            np.linspace(0, np.pi / 2, 40001)[1:-1],
            np.pi / 2 - np.geomspace(1e-9, 1e-3, 2000),
        ]
    )
)


@pytest.mark.parametrize("K_p,K_i", [(20.0, 500.0), (1.0, 500.0), (5.0, 2000.0), (20.0, 0.0)])
def test_pure_damper_b_c_min_is_sup_of_bound(K_p, K_i):
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    R = bound21(XA, m, b, T, K_p, K_i)
    assert np.all(np.isfinite(R))
    sup = max(
        R.max(),
        nyquist_limit_21(m, b, T, K_p, K_i),
        dc_limit_21(b, T, K_p, K_i) if K_i > 0 else 0.0,
    )
    assert d.feasible and d.b_c_max == math.inf and d.m_c == math.inf
    assert d.b_c_min == pytest.approx(sup, rel=1e-6)
    # my own bound approaches the two limits
    assert bound21(np.array([np.pi / 2 - 1e-7]), m, b, T, K_p, K_i)[0] == pytest.approx(
        nyquist_limit_21(m, b, T, K_p, K_i), rel=1e-6
    )
    if K_i > 0:
        assert bound21(np.array([1e-6]), m, b, T, K_p, K_i)[0] == pytest.approx(
            dc_limit_21(b, T, K_p, K_i), rel=1e-6
        )
    # for these gains the supremum is the Nyquist limit (the Tustin artefact)
    assert d.worst_w == pytest.approx(math.pi / T, rel=1e-9)


def test_pure_damper_defaults_nyquist_limit():
    m, b, T, K_p, K_i = (ADM[k] for k in ("m", "b", "T", "K_p", "K_i"))
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    assert d.b_c_min == pytest.approx(
        2 * 0.1 * (20.0 - 500.0 * 1e-3 / 2) / (1.0 * 1e-3), rel=1e-12
    )  # 3950 N s/m
    assert d.b_c_min == pytest.approx(tp.bound_21_nyquist_limit(m, b, T, K_p, K_i), rel=1e-12)
    assert np.all(bound21(XA, m, b, T, K_p, K_i) <= d.b_c_min * (1 + 1e-12))


@pytest.mark.parametrize("K_p,K_i", [(0.2, 500.0), (1.0, 1500.0), (0.5, 1000.0)])
def test_pure_damper_interior_maximum(K_p, K_i):
    """Gains for which (21) peaks inside the band: b_c_min = max of the bound (own formula, dense
    grid)."""
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    R = bound21(XA, m, b, T, K_p, K_i)
    i = int(np.argmax(R))
    assert R[i] > max(nyquist_limit_21(m, b, T, K_p, K_i), dc_limit_21(b, T, K_p, K_i))
    assert d.b_c_min == pytest.approx(R[i], rel=1e-6)
    assert d.worst_w == pytest.approx(2 * XA[i] / T, rel=5e-3)


@pytest.mark.parametrize("K_p,K_i", [(0.2, 500.0), (1.0, 1500.0)])
def test_pure_damper_interior_b_c_min_is_admissible(K_p, K_i):
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    R = bound21(XA, m, b, T, K_p, K_i)
    assert d.b_c_min >= R.max() * (1 - 1e-9)
    assert tp.check_admittance(m, b, T, K_p, K_i, math.inf, d.b_c_min).unconditionally_stable


@pytest.mark.parametrize("m_c", [1e-3, 0.5, 10.0, 1e4])
def test_finite_mass_infeasible_with_integrator(m_c):
    m, b, T, K_p, K_i = (ADM[k] for k in ("m", "b", "T", "K_p", "K_i"))
    d = tp.design_admittance(m, b, T, K_p, K_i, m_c)
    assert not d.feasible and "DC" in d.reason
    # independently: near DC Re Z_cA -> 0 while the bound stays near b^2/(4(b + K_p - K_i T)) > 0
    x = np.array([1e-10])
    R0 = bound21(x, m, b, T, K_p, K_i)[0]
    assert R0 == pytest.approx(dc_limit_21(b, T, K_p, K_i), rel=1e-6)
    for b_c in (1.0, 1e3, 1e6):
        assert re_Z_cA(x, m_c, b_c, T)[0] < 1e-3 * R0


def bruteforce_b_c_interval(m, b, T, K_p, m_c, X=XA):
    """b_c interval from (21) with K_i = 0 and a finite coupling mass; None when empty."""
    R = bound21(X, m, b, T, K_p, 0.0)
    R_nyq = nyquist_limit_21(m, b, T, K_p, 0.0)

    def rho(bc):  # the smallest Re Z_cA/R, its Nyquist limit included
        return min(
            float(np.min(re_Z_cA(X, m_c, bc, T) / R)), (1.0 / (1.0 / bc - T / (2 * m_c))) / R_nyq
        )

    top = 2 * m_c / T  # 1/b_c - T/(2 m_c) > 0 is needed
    bcs = np.geomspace(1e-3 * R_nyq, top, 81)[:-1]
    r = np.array([rho(v) for v in bcs])
    i = int(np.argmax(r))
    if r[i] < 1:
        return None
    f = float(bcs[i])

    def bisect(lo, hi, lo_feasible):
        for _ in range(200):
            mid = math.sqrt(lo * hi)
            if (rho(mid) >= 1.0) == lo_feasible:
                lo = mid
            else:
                hi = mid
            if hi / lo - 1 <= 1e-12:
                break
        return math.sqrt(lo * hi)

    return bisect(1e-6 * R_nyq, f, False), bisect(f, top, True)


@pytest.mark.parametrize("K_p,m_c", [(20.0, 3.0), (20.0, 10.0), (20.0, 100.0), (5.0, 10.0)])
def test_design_admittance_finite_mass_no_integrator(K_p, m_c):
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    d = tp.design_admittance(m, b, T, K_p, 0.0, m_c)
    assert d.feasible and d.m_c == m_c
    lo, hi = bruteforce_b_c_interval(m, b, T, K_p, m_c)
    assert d.b_c_min == pytest.approx(lo, rel=1e-6)
    assert d.b_c_max == pytest.approx(hi, rel=1e-6)
    # the Nyquist-tight lower end in closed form: Re Z_cA(pi/T) = 1/(1/b_c - T/(2 m_c)) = R_nyq
    R_nyq = nyquist_limit_21(m, b, T, K_p, 0.0)
    assert d.b_c_min == pytest.approx(1.0 / (1.0 / R_nyq + T / (2 * m_c)), rel=1e-9)
    # inside/outside agree with check_admittance
    for bc, ok in [
        (d.b_c_min * (1 + 1e-4), True),
        (math.sqrt(d.b_c_min * d.b_c_max), True),
        (d.b_c_max * (1 - 1e-4), True),
        (d.b_c_min * (1 - 1e-3), False),
        (d.b_c_max * (1 + 1e-3), False),
    ]:
        assert tp.check_admittance(m, b, T, K_p, 0.0, m_c, bc).unconditionally_stable is ok, bc


def test_design_admittance_finite_mass_too_light():
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    d = tp.design_admittance(m, b, T, 20.0, 0.0, 0.5)
    assert not d.feasible and d.reason
    assert bruteforce_b_c_interval(m, b, T, 20.0, 0.5) is None


def _own_inner_loop_radius(m, b, T, K_p, K_i):
    """Zeros of Z_dA: 2 z (z - 1) N_d(z) + (z + 1)^2 (K_p (z - 1) + K_i T), N_d = (2m/T)(z-1) +
    b(z+1)."""
    P = np.polynomial.Polynomial
    z = P([0.0, 1.0])
    Nd = (2 * m / T) * (z - 1) + b * (z + 1)
    N = 2 * z * (z - 1) * Nd + (z + 1) ** 2 * (K_p * (z - 1) + K_i * T)
    return float(np.max(np.abs(N.roots())))


@pytest.mark.parametrize("K_i", [1e5, 1e6])
def test_unstable_inner_loop_infeasible(K_i):
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    assert _own_inner_loop_radius(m, b, T, 20.0, K_i) > 1.0
    for m_c in (math.inf, 1.0):
        d = tp.design_admittance(m, b, T, 20.0, K_i, m_c)
        assert not d.feasible and "unstable" in d.reason
    c = tp.check_admittance(m, b, T, 20.0, K_i, math.inf, 1e4)
    assert not c.unconditionally_stable and "unstable" in c.reason


def test_negative_re_Z_dA_infeasible():
    """b + K_p - K_i T <= 0 with a stable loop: Re(1/Z_dA) < 0 near DC, condition (19) fails."""
    m, b, T, K_p, K_i = 0.1, 1.0, 1e-3, 0.0, 1001.0
    assert _own_inner_loop_radius(m, b, T, K_p, K_i) < 1.0
    Z_dA, _ = adm_parts(np.array([1e-4]), m, b, T, K_p, K_i)
    assert (1.0 / Z_dA).real[0] < 0
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    assert not d.feasible and "(19)" in d.reason
    c = tp.check_admittance(m, b, T, K_p, K_i, math.inf, 1e4)
    assert not c.unconditionally_stable


def test_zero_device_damping_infeasible():
    """b = 0: the bound (21) grows without limit towards Nyquist, so no pure damper works."""
    m, T, K_p, K_i = 0.1, 1e-3, 20.0, 500.0
    R = bound21(np.pi / 2 - np.geomspace(1e-3, 1e-7, 5), m, 0.0, T, K_p, K_i)
    assert np.all(np.diff(R) > 0) and R[-1] > 1e6
    d = tp.design_admittance(m, 0.0, T, K_p, K_i, math.inf)
    assert not d.feasible and d.reason


def test_zero_device_damping_reason_is_true():
    d = tp.design_admittance(0.1, 0.0, 1e-3, 20.0, 500.0, math.inf)
    quoted = re.search(r"b \+ K_p - K_i T = ([-+0-9.eE]+)", d.reason)
    assert quoted is None or float(quoted.group(1)) <= 0


# --------------------------------------------------------------------------
# checks agree with the designs
# --------------------------------------------------------------------------


@pytest.mark.parametrize("b_c", [1.0, 4.0, 9.0, 10.0, 10.52, 11.0])
def test_check_impedance_agrees_with_design(b_c):
    d = tp.design_impedance(M0, B0, T0, b_c)
    lo, hi = max(d.k_c_min, 0.0), d.k_c_max
    inside = [hi * (1 - 1e-4), 0.5 * (lo + hi)] + ([lo + 1e-4 * hi] if lo > 0 else [0.0])
    outside = [hi * (1 + 1e-4), 1.5 * hi] + ([lo - 1e-4 * hi] if lo > 0 else [])
    for k in inside:
        assert tp.check_impedance(M0, B0, T0, k, b_c).unconditionally_stable, k
    for k in outside:
        assert not tp.check_impedance(M0, B0, T0, k, b_c).unconditionally_stable, k
    c = tp.check_impedance(M0, B0, T0, hi * (1 - 1e-9), b_c)
    if d.worst_w == 0.0:
        assert c.worst_w == 0.0
    else:
        assert c.worst_w == pytest.approx(d.worst_w, rel=1e-3)
    assert c.ratio_min == pytest.approx(1.0, abs=1e-6)


def test_check_impedance_stiffest_worst_frequency():
    d = tp.max_stiffness_coupling(M0, B0, T0)
    c = tp.check_impedance(M0, B0, T0, d.k_c_max * (1 - 1e-9), d.b_c)
    assert c.unconditionally_stable
    assert c.worst_w == pytest.approx(2 * math.acos(U_S) / T0, rel=1e-3)
    assert not tp.check_impedance(M0, B0, T0, d.k_c_max * (1 + 1e-5), d.b_c).unconditionally_stable


def test_check_admittance_agrees_with_pure_damper_design():
    m, b, T, K_p, K_i = (ADM[k] for k in ("m", "b", "T", "K_p", "K_i"))
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    for bc in (d.b_c_min * (1 + 1e-6), 2 * d.b_c_min, 1e6):
        assert tp.check_admittance(m, b, T, K_p, K_i, math.inf, bc).unconditionally_stable
    for bc in (d.b_c_min * (1 - 1e-3), 0.5 * d.b_c_min, 10.0):
        c = tp.check_admittance(m, b, T, K_p, K_i, math.inf, bc)
        assert not c.unconditionally_stable
    c = tp.check_admittance(m, b, T, K_p, K_i, math.inf, d.b_c_min * (1 - 1e-3))
    assert c.worst_w == pytest.approx(math.pi / T, rel=1e-6)
    # finite masses are rejected by the check as well (DC)
    assert not tp.check_admittance(m, b, T, K_p, K_i, 10.0, 1e4).unconditionally_stable


def test_check_admittance_unilateral():
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    c = tp.check_admittance(m, b, T, 0.0, 0.0, math.inf, 100.0)
    assert c.unconditionally_stable


# --------------------------------------------------------------------------
# the core's bounded scalar minimiser (scalar._bounded_minimum) is scipy's 'bounded' method
# --------------------------------------------------------------------------


def _step_function(x):
    return math.floor(8.0 * x) / 8.0


_MINIMISER_CASES = [
    (lambda x: (x - 0.3) ** 2, 0.0, 1.0, 1e-13),  # smooth, interior minimum
    (lambda x: abs(x - 0.7123), 0.0, 1.0, 1e-13),  # a kink
    (lambda x: x**3, -1.0, 2.0, 1e-13),  # at the lower end
    (lambda x: -x, 0.0, 5.0, 1e-9),  # at the upper end
    (lambda x: 1.0, 0.0, 1.0, 1e-13),  # flat
    (_step_function, 0.0, 1.0, 1e-13),  # piecewise constant
    (lambda x: math.cos(7.0 * x) + 0.1 * x, -3.0, 3.0, 1e-13),  # several local minima
    (lambda x: math.exp(x) - 3.0 * x, 1e-7, 1e-6, 1e-20),  # a tiny bracket
    (lambda x: (x - 2e5) ** 2, 1e5, 3e5, 1e-13 * 2e5),  # large x: the sqrt(eps) |x| term
]


@pytest.mark.parametrize("case", range(len(_MINIMISER_CASES)))
def test_bounded_minimum_is_scipys_bounded_brent_to_the_bit(case):
    from twoport.scalar import _bounded_minimum

    f, a, b, xatol = _MINIMISER_CASES[case]
    x, fx = _bounded_minimum(f, a, b, xatol)
    ref = minimize_scalar(f, bounds=(a, b), method="bounded", options={"xatol": xatol})
    assert (x, fx) == (float(ref.x), float(ref.fun))


def test_bounded_minimum_stops_at_maxfun_like_scipy():
    from twoport.scalar import _bounded_minimum

    calls = []

    def f(x):
        calls.append(x)
        return math.sin(40.0 * x)

    x, fx = _bounded_minimum(f, 0.0, 1.0, 0.0, maxfun=7)
    ref = minimize_scalar(
        f, bounds=(0.0, 1.0), method="bounded", options={"xatol": 0.0, "maxiter": 7}
    )
    assert len(calls) == 7 + ref.nfev and (x, fx) == (float(ref.x), float(ref.fun))


def test_design_refinement_finds_the_closed_form_optimum():
    # the refinement's own accuracy, against the closed form u* of the stiffest coupling: the
    # bound of k_c at b_c* is tight at u*, so the minimiser must land on it
    d = tp.design_impedance(M0, B0, T0, (tp.ALPHA_STAR + tp.KAPPA_STAR) * B0)
    assert d.k_c_max == pytest.approx(2.0 * tp.KAPPA_STAR * B0 / T0, rel=1e-12)
    assert math.cos(d.worst_w * T0 / 2.0) == pytest.approx(tp.U_STAR, abs=1e-6)


# the package's root finder (scalar._root) is scipy's brentq, step for step

_ROOT_CASES = [
    (lambda x: x**3 - 2.0 * x - 5.0, 2.0, 3.0, 1e-12),  # smooth
    (lambda x: math.cos(x) - x, 0.0, 1.0, 1e-6),  # a loose tolerance
    (lambda x: math.exp(x) - 1e-3, -10.0, 2.0, 2e-12),  # strongly curved
    (lambda x: (x - 0.3) ** 3, 0.0, 1.0, 1e-6),  # a triple root
    (lambda x: math.atan(1e4 * (x - 0.7)), 0.0, 1.0, 1e-12),  # a steep step
    (lambda x: x - 1e-300, 0.0, 1.0, 1e-320),  # the root near zero
    (lambda x: 2.0 - x, 0.0, 2.0, 1e-12),  # the root at an end
    (lambda x: math.log(x) + 13.0, 1e-9, 1.0, 1e-15),  # the search's log-radius shape
]


@pytest.mark.parametrize("case", range(len(_ROOT_CASES)))
def test_root_is_scipys_brentq_to_the_bit(case):
    from scipy.optimize import brentq

    from twoport.scalar import _root

    f, a, b, xtol = _ROOT_CASES[case]
    assert _root(f, a, b, xtol) == brentq(f, a, b, xtol=xtol)
    assert _root(f, a, b, xtol, rtol=1e-9) == brentq(f, a, b, xtol=xtol, rtol=1e-9)


def test_root_refuses_ends_without_a_sign_change():
    from twoport.scalar import _root

    with pytest.raises(ValueError, match="different signs"):
        _root(lambda x: x * x + 1.0, -1.0, 1.0, 1e-12)
