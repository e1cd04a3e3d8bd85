"""Tests that notice (issue 25): each kills a hand-made mutant that the rest of the suite let
live (verified by applying the mutant: see the docstrings).

- ``llewellyn._eta``'s unilateral 0/0 case (``num >= 0`` -> ``num > 0``);
- the encoder's ``round`` -> ``floor`` in the quantised loop (``general.simulate_quantised``).
"""

from __future__ import annotations

import numpy as np
import pytest

import twoport as tp
from twoport import general as g
from twoport.sampled import Human

W = np.geomspace(1.0, 1e3, 7)


def test_unilateral_lossless_two_port_meets_1_with_equality():
    """p12 p21 = 0 and Re p11 Re p22 = 0: condition (1), ``2 Re p11 Re p22 >= |p12 p21| +
    Re(p12 p21)``, holds with equality (0 >= 0), so eta = (2 Re p11 Re p22 - Re(p12 p21)) /
    |p12 p21| is 0/0, read as +inf (stable side), as for every other unilateral two-port
    with (1) met.  The mutant ``num > 0`` makes it -inf."""
    p = tp.as_matrix(1j * W, 0.0, 5.0, np.ones_like(W))  # p11 lossless, p12 = 0: unilateral
    re11, re22, lhs_minus_rhs = tp.llewellyn_terms(p)
    assert np.all(re11 * re22 == 0) and np.all(lhs_minus_rhs == 0)  # the oracle: (1) by hand
    assert np.all(np.isposinf(tp.llewellyn_eta(p)))
    q = tp.as_matrix(-1j * W, 0.0, 5.0, np.ones_like(W))  # the same with p11 = -j w
    assert np.all(np.isposinf(tp.llewellyn_eta(q)))


@pytest.mark.parametrize("x0_counts", [10.7, 10.2, -3.6])
def test_the_encoder_reads_the_nearest_count(x0_counts):
    """The quantised loop's coupling force against a rigid virtual wall is the spring-damper
    (8) on the *measured* position: ``F_k = k_c s_k + b_c d_k/T`` with ``d_k = xm_k - xm_{k-1}``
    and ``s_{k+1} = s_k + d_k`` (``s_0 = x_0``).  So the measured increments follow from the
    forces alone, and the measured positions ``xm_k = round(x_0 q)/q + sum d`` must each be a
    whole count and the nearest one to the true position: ``|xm_k - x_k| <= 1/(2 q)``.  The
    mutant ``floor`` (``xm <= x``, up to one count off) fails it."""
    dev = g.two_mass_device(0.06, 0.5, 0.04, 0.5, 1e4, 0.05)
    T = 1e-3
    best = g.max_stiffness_coupling(dev, T, 0, "backward_difference")
    k_c, b_c, q = 0.5 * best.k_c_max, best.b_c, 1e4
    x0 = x0_counts / q
    t, x, F = g.simulate_quantised(
        dev, T, k_c, b_c, q, Human(0.3, 10.0, 2000.0), delay=0, n_steps=400, x0=x0
    )
    assert F[0] == pytest.approx(k_c * x0, rel=1e-12)  # at rest: the spring alone
    s, xm = x0, [np.round(x0 * q) / q]
    for k in range(1, len(F)):
        d = (F[k] - k_c * s) * T / b_c
        xm.append(xm[-1] + d)
        s += d
    xm = np.array(xm)
    counts = xm * q
    assert np.max(np.abs(counts - np.round(counts))) < 1e-6  # whole counts
    assert np.max(np.abs(xm - x)) <= 0.5 / q * (1 + 1e-6)  # the nearest count
    assert np.ptp(np.round(counts)) >= 3  # the handle crossed several counts: a real test
