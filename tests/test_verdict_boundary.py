"""tp.verdict_boundary: the one bisection the book uses where a verdict turns."""

from __future__ import annotations

import math

import pytest

import twoport as tp


def test_finds_a_known_threshold_linear_and_log():
    good, bad = tp.verdict_boundary(lambda x: x < math.pi, 0.0, 10.0)
    assert good < math.pi <= bad and bad - good < 1e-12
    good, bad = tp.verdict_boundary(lambda x: x < 3.0e5, 1.0, 1e9, n=80, log=True)
    assert good < 3.0e5 <= bad and bad / good - 1 < 1e-12


def test_bad_end_may_lie_below_the_good_end():
    good, bad = tp.verdict_boundary(lambda x: x > 2.5, 10.0, 0.0)
    assert bad <= 2.5 < good and good - bad < 1e-12


def test_matches_the_impedance_interval_closing_point():
    """The hand-written bisection of the impedance chapter, now a call."""
    m, b, T = tp.defaults.IMPEDANCE.values()
    best = tp.max_stiffness_coupling(m, b, T)
    good, bad = tp.verdict_boundary(
        lambda bc: tp.design_impedance(m, b, T, bc).feasible, best.b_c, 12.0 * b
    )
    assert (
        tp.design_impedance(m, b, T, good).feasible
        and not tp.design_impedance(m, b, T, bad).feasible
    )
    assert 10.0 * b < good < 12.0 * b


@pytest.mark.parametrize(
    "good, bad, msg", [(5.0, 1.0, "must hold at good"), (0.0, 0.5, "must fail at bad")]
)
def test_a_bracket_that_does_not_bracket_raises(good, bad, msg):
    with pytest.raises(ValueError, match=msg):
        tp.verdict_boundary(lambda x: 1.0 < x < 2.0 or x == 0.5 or x == 0.0, good, bad)


def test_bad_input():
    with pytest.raises(TypeError, match="holds"):
        tp.verdict_boundary(3.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="differ"):
        tp.verdict_boundary(lambda x: True, 1.0, 1.0)
    with pytest.raises(ValueError, match="log=True"):
        tp.verdict_boundary(lambda x: x < 1, 0.0, 2.0, log=True)
    with pytest.raises(ValueError, match="good"):
        tp.verdict_boundary(lambda x: x < 1, math.nan, 2.0)
    with pytest.raises(ValueError, match="n"):
        tp.verdict_boundary(lambda x: x < 1, 0.0, 2.0, n=0)


def test_rtol_stops_once_the_bracket_is_that_narrow():
    calls = []

    def holds(x):
        calls.append(x)
        return x < math.pi

    good, bad = tp.verdict_boundary(holds, 1.0, 100.0, n=200, log=True, rtol=0.1)
    assert good < math.pi <= bad and bad / good <= 1.1 + 1e-15
    # each halving halves log(bad/good): from log(100) to log(1.1) takes ceil(log2(...)) of them
    assert len(calls) - 2 == math.ceil(math.log2(math.log(100.0) / math.log(1.1)))
    good, bad = tp.verdict_boundary(lambda x: x < math.pi, 0.0, 10.0, rtol=1e-6)
    assert good < math.pi <= bad and bad - good <= 1e-6 * bad


def test_ends_checked_skips_the_two_end_evaluations():
    calls = []

    def holds(x):
        calls.append(x)
        return x < 0.3

    tp.verdict_boundary(holds, 0.0, 1.0, n=5, ends_checked=True)
    assert calls == [0.5, 0.25, 0.375, 0.3125, 0.28125]
    with pytest.raises(ValueError, match="rtol"):
        tp.verdict_boundary(holds, 0.0, 1.0, rtol=1.0)
