"""The chapters' general sentences, each tried at the extreme that broke it (issue 26).

Each test holds one corrected sentence of a chapter to an independent computation:

* impedance (atlas caption): past b_c = 11.09 b, where (12) admits no spring, the true loop is
  stable with every termination of the family searched (grips up to 1e5 N/m), and *not* with a
  stiffer, massless grip (9.6e5 N/m) on a rigid wall;
* admittance: the Nyquist limit (21b) is the supremum of (21) for the defaults, not for every
  stable PI loop: with K_p = 0.5 N s/m, K_i = 800 N/m the bound peaks in mid-band (the bound
  recomputed here from (4)-(5), (13a)-(15) by hand, not with the library's bound_21);
* sampled_data: (5) has the phase of the true hold exactly only as bT/m -> 0 (about 8 degrees
  off at bT/m = 2; the true loop gain written by hand as the ZOH equivalent of 1/(m s + b));
* sampled_data: "(21) errs on the safe side" stops where the verdict on its pure damper turns,
  about 9.06e5 N/m; the numbers glued into the page (``sd_turn_k_h``, ``sd_radius_1e6``) are read
  from the stored notebook and held to a computation here;
* own_device: the true loop does not confirm the designs with delay or encoder "to a few per
  cent": the ratios the page's table prints are re-derived here.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import twoport as tp
from twoport import sampled as sim

ROOT = Path(__file__).resolve().parents[1]
IMP = tp.defaults.IMPEDANCE
ADM = tp.defaults.ADMITTANCE


def _glued(notebook: str) -> dict:
    """{name: text/plain} of every value a stored notebook glues (myst-nb's scrapbook outputs)."""
    nb = json.loads((ROOT / "book" / notebook).read_text(encoding="utf-8"))
    out = {}
    for cell in nb["cells"]:
        for o in cell.get("outputs", []):
            name = o.get("metadata", {}).get("scrapbook", {}).get("name")
            text = o.get("data", {}).get("application/papermill.record/text/plain")
            if name and text is not None:
                text = "".join(text) if isinstance(text, list) else text
                out[name] = text.strip("'\"")  # a glued str is stored as its repr
    return out


# ----------------------------------------------------------- impedance: the atlas past 11.09 b


@pytest.mark.parametrize("b_c", [11.5, 12.0])
def test_atlas_past_the_closing_b_c_is_stable_only_for_the_family(b_c):
    from twoport.atlas import load_atlas

    m, b, T = IMP["m"], IMP["b"], IMP["T"]
    assert not tp.design_impedance(m, b, T, b_c * b).feasible  # (12) admits no spring there
    atlas = load_atlas(ROOT / "figures" / "atlas_impedance.npz")
    axes = dict(atlas.spec.axes)
    assert atlas.spec.families[0].k_h_max == 1e5
    j = list(axes["b_c"]).index(b_c)
    stable = np.asarray(atlas.stable).reshape(len(axes["k_c"]), len(axes["b_c"]))[:, j]
    k_cs = np.asarray(axes["k_c"])[stable]
    assert len(k_cs) >= 10 and k_cs[0] == 0.0  # stable for the family: the caption's claim
    for k_c in (k_cs[0], k_cs[-1]):
        iface = sim.ImpedanceInterface(m, b, T, float(k_c), b_c * b)
        phi = sim.closed_loop_matrix(iface, sim.Human(0.0, 0.0, 9.6e5), sim.Environment("rigid"))
        phi = phi[0] if isinstance(phi, tuple) else phi
        radius = np.abs(np.linalg.eigvals(np.asarray(phi))).max()  # numpy, not the library's poles
        assert radius > 1.003, (k_c, radius)


# ---------------------------------------------------- admittance: where (21) has its supremum


def _bound_21_by_hand(w, m, b, T, K_p, K_i):
    z = np.exp(1j * w * T)
    Z_dI = m * (2 / T) * (z - 1) / (z + 1) + b  # (4), (6)
    ZOH = (z + 1) / (2 * z)  # (5)
    K_PI = K_p + K_i * T / (z - 1)  # (13a)
    Z_dA = Z_dI + K_PI * ZOH  # (15)
    Tz = ZOH * K_PI / Z_dA  # (14)
    return (1 - np.cos(np.angle(Tz))) * np.abs(Tz) / (2 * (1 / Z_dA).real)  # (21)


def test_bound_21_is_largest_at_nyquist_for_the_defaults():
    m, b, T = ADM["m"], ADM["b"], ADM["T"]
    w = np.linspace(1e-3, 1 - 1e-5, 200001) * math.pi / T  # the hand formula cancels nearer pi/T
    R = _bound_21_by_hand(w, m, b, T, ADM["K_p"], ADM["K_i"])
    assert np.all(np.diff(R[len(w) // 10 : -2000]) > 0)  # rising to the Nyquist end from 50 Hz on
    assert R.max() == pytest.approx(tp.bound_21_nyquist_limit(**ADM), rel=1e-4)


def test_bound_21_peaks_in_mid_band_for_a_small_proportional_gain():
    m, b, T, K_p, K_i = ADM["m"], ADM["b"], ADM["T"], 0.5, 800.0
    assert abs(tp.inner_loop_poles(m, b, T, K_p, K_i)).max() < 1 and b + K_p - K_i * T > 0
    w = np.linspace(1e-4, 1 - 1e-5, 400001) * math.pi / T
    R = _bound_21_by_hand(w, m, b, T, K_p, K_i)
    f_peak = w[np.argmax(R)] / (2 * math.pi)
    assert 60.0 < f_peak < 75.0  # mid-band, not the Nyquist frequency (500 Hz)
    assert R.max() > 5 * R[-1] and R.max() > 100 * R[0]
    # the design takes the supremum wherever it is
    d = tp.design_admittance(m, b, T, K_p, K_i, math.inf)
    assert d.b_c_min == pytest.approx(R.max(), rel=1e-4)


# --------------------------------------------------- sampled_data: the phase of the hold model


def _paper_over_true(bTm, n=4001):
    m, T = 0.1, 1e-3
    b = bTm * m / T
    w = np.linspace(1e-4, 1 - 1e-4, n) * math.pi / T
    z = np.exp(1j * w * T)
    model = ((z + 1) / (2 * z)) / (m * (2 / T) * (z - 1) / (z + 1) + b)  # ZOH(z) / Z_dI(z)
    a = math.exp(-bTm)
    true = (1 - a) / (b * (z - a))  # ZOH equivalent of 1 / (m s + b)
    return w * T, model / true


def test_hold_model_phase_is_exact_only_as_bT_over_m_vanishes():
    x, r = _paper_over_true(1e-7)
    np.testing.assert_allclose(r, np.cos(x / 2) ** 2, rtol=1e-5, atol=1e-12)
    assert np.degrees(np.abs(np.angle(r))).max() < 1e-4
    _, r = _paper_over_true(0.01)  # the benchmark device
    assert np.degrees(np.abs(np.angle(r))).max() < 1e-3
    x, r = _paper_over_true(2.0)
    phase = np.degrees(np.abs(np.angle(r))).max()
    assert 7.0 < phase < 8.5
    assert 0.28 < np.abs(np.abs(r) / np.cos(x / 2) ** 2 - 1).max() < 0.34


def test_library_device_response_agrees_with_the_hand_written_ratio():
    for bTm in (0.01, 2.0):
        m, T = 0.1, 1e-3
        b = bTm * m / T
        x, r = _paper_over_true(bTm, n=401)
        paper = sim.device_response(x / T, m, b, T, model="paper")
        lib = paper / sim.device_response(x / T, m, b, T)
        np.testing.assert_allclose(lib, r, rtol=1e-9)


# ------------------------------------ sampled_data: where (21)'s safe side stops; the glued values


def _free_grip_radius(k_h, m_h=0.0):
    damper = sim.AdmittanceInterface(
        ADM["m"], ADM["b"], ADM["T"], ADM["K_p"], ADM["K_i"], math.inf,
        tp.bound_21_nyquist_limit(**ADM),
    )
    phi = sim.closed_loop_matrix(damper, sim.Human(m_h, 0.0, k_h), sim.Environment("free"))
    phi = phi[0] if isinstance(phi, tuple) else phi
    eig = np.linalg.eigvals(np.asarray(phi))
    eig = eig[np.abs(eig - 1) > 1e-9]  # the line of equilibria at z = 1 is set aside
    return np.abs(eig).max()


def test_sampled_data_glued_turning_grip_is_where_the_pure_damper_turns():
    glued = _glued("sampled_data.ipynb")
    k_turn = float(glued["sd_turn_k_h"])
    radius_1e6 = float(glued["sd_radius_1e6"])
    # an independent bisection on numpy's eigenvalues of the massless free grip
    lo, hi = 1e5, 1e6
    assert _free_grip_radius(lo) < 1 < _free_grip_radius(hi)
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if _free_grip_radius(mid) < 1 else (lo, mid)
    assert 9.0e5 < lo < 9.1e5  # "fails above 9.06e5 N/m"
    assert k_turn == pytest.approx(lo, rel=2e-2)  # the page's number: the search's own bisection
    # the page's radius with grips up to 1e6 N/m is the search's worst case: a light hand in the
    # stiffest grip; a brute-force scan of the hand mass finds the same radius
    hands = np.concatenate([[0.0], np.geomspace(1e-5, 1.0, 121)])
    scan = max(_free_grip_radius(1e6, m_h) for m_h in hands)
    assert radius_1e6 == pytest.approx(scan, abs=3e-3)
    assert radius_1e6 > 1.05


# ------------------------------------------- own_device: what the true loop says about the designs


@pytest.fixture(scope="module")
def own_device_limits():
    from twoport import general as g

    T = IMP["T"]
    device = g.two_mass_device(m_1=0.06, b_1=0.5, m_2=0.04, b_2=0.5, k_t=1e4, b_t=0.05)
    out = {}
    for delay, velocity in ((0, "ideal"), (1, "ideal"), (0, "backward_difference"),
                            (1, "backward_difference")):
        d = g.max_stiffness_coupling(device, T, delay, velocity)
        out[delay, velocity] = g.max_stable_k_c(device, T, d.b_c, delay, velocity) / d.k_c_max
    return out


def test_own_device_true_loop_is_a_few_per_cent_only_for_the_papers_loop(own_device_limits):
    r = own_device_limits
    assert 0.96 < r[0, "ideal"] < 0.97  # "3 to 4 % below the bound"
    assert 0.6 < r[1, "ideal"] < 0.72  # the delay: about two thirds ("0.67")
    assert 0.55 < r[0, "backward_difference"] < 0.68  # the encoder ("0.62")
    # both: no stable spring at the design's damping (NaN: not even k_c = 0 is stable there),
    # seen directly: the loop with a spring of 1e-6 k_c,max already has a pole outside the circle
    assert np.isnan(r[1, "backward_difference"])
    from twoport import general as g

    device = g.two_mass_device(m_1=0.06, b_1=0.5, m_2=0.04, b_2=0.5, k_t=1e4, b_t=0.05)
    d = g.max_stiffness_coupling(device, IMP["T"], 1, "backward_difference")
    radius = g.worst_radius(device, IMP["T"], 1e-6 * d.k_c_max, d.b_c, 1, "backward_difference")[0]
    assert radius > 1.0
    glued = _glued("own_device.ipynb")
    assert float(glued["own_true_paper"]) == pytest.approx(r[0, "ideal"], abs=0.006)
    assert float(glued["own_true_delay"]) == pytest.approx(r[1, "ideal"], abs=0.006)
    assert float(glued["own_true_encoder"]) == pytest.approx(r[0, "backward_difference"], abs=0.006)


# ------------------------------------------- toy: the released hand's ratio, and where it stops


def _released_radius(bT_over_m, just_below=1e-9):
    """Spectral radius of the rigid-wall contact with the hand released, under the exact hold of
    the device alone (``a = exp(-bT/m)``, ``g = (1 - a)/b``), at the bound's coupling with the
    spring just below ``(b + b_c)/T``: the second-order loop written out from the physics."""
    T, b = 1e-3, 1.0
    m = b * T / bT_over_m
    d = tp.max_stiffness_coupling(m, b, T)
    k = (b + d.b_c) / T * (1.0 - just_below)
    a = math.exp(-b * T / m)
    g = (1.0 - a) / b
    poles = np.roots([1.0, -(1.0 + a - g * d.b_c), a - g * d.b_c + g * k * T])
    return float(np.max(np.abs(poles))), k / d.k_c_max, d.b_c / b


def test_released_hand_ratio_is_device_independent_only_below_bT_over_m_043():
    """The toy chapter: the released hand's limit over k_c,max is the same for every device on
    which the mass-free Jury condition binds, up to bT/m = 2 artanh(2b/(b_c - b)) (about 0.427 at
    the bound's b_c); beyond it the loop is unstable below (b + b_c)/T."""
    r_small, ratio_small, alpha = _released_radius(0.01)
    r_edge, ratio_edge, _ = _released_radius(0.42)
    r_past, _, _ = _released_radius(0.44)
    edge = 2.0 * math.atanh(2.0 / (alpha - 1.0))
    assert 0.42 < edge < 0.43
    assert r_small < 1.0 and r_edge < 1.0 and r_past > 1.0
    assert ratio_small == pytest.approx(ratio_edge, rel=1e-12)  # the same ratio up to the edge
    assert ratio_small == pytest.approx(1.2318, abs=1e-4)  # "about 23 % more spring"
