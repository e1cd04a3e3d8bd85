"""The page "Design a coupling in five lines" (book/design.md): its shown code runs as shown,
in a fresh namespace, and what it prints is right.

The page is a MyST notebook; the build executes it and its prose takes every number from the
cells through ``glue``.  Here the cells a reader sees (not the ``remove-cell`` glue cells) are
run in order, exactly as written, and their results are checked against an independent
oracle: the bound (12) in its closed form on the unit circle (erratum E9,
``(1 - cos(wT/2)) cos(wT/2) / (2b)``), and the coupling (8) as ``b_c + k_c T/(z - 1)``,
evaluated here by brute force on a dense grid, not by the library.
"""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import numpy as np
import pytest

PAGE = Path(__file__).resolve().parents[1] / "book" / "design.md"
_CELL = re.compile(r"^```\{code-cell\}[^\n]*\n(.*?)^```", re.MULTILINE | re.DOTALL)


def _shown_cells():
    cells = []
    for body in _CELL.findall(PAGE.read_text(encoding="utf-8")):
        lines = body.splitlines()
        options = [ln for ln in lines if ln.startswith(":")]
        if any("remove-cell" in ln for ln in options):
            continue
        cells.append("\n".join(ln for ln in lines if not ln.startswith(":")))
    return cells


@pytest.fixture(scope="module")
def run():
    namespace: dict = {}
    printed = []
    for source in _shown_cells():
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(source, str(PAGE), "exec"), namespace)
        printed.append(out.getvalue())
    return namespace, printed


def _conductance_margin(k_c, b_c, m, b, T, n=200_001):
    """min over the open band of Re(1/Z_cI) - (12), both in closed form, by brute force."""
    theta = np.linspace(0, np.pi, n)[1:-1]
    z = np.exp(1j * theta)
    Z_c = b_c + k_c * T / (z - 1)
    bound = (1 - np.cos(theta / 2)) * np.cos(theta / 2) / (2 * b)
    return np.min(np.real(1 / Z_c) - bound)


def test_the_page_shows_five_steps_of_code_that_call_the_library():
    cells = _shown_cells()
    assert len(cells) >= 5
    calls = sum(len(re.findall(r"\b(?:tp|sim|g)\.\w+\(", c)) for c in cells)
    assert calls >= 8, calls


def test_step_1_the_bound_is_the_closed_form(run):
    ns, printed = run
    b, T, w = ns["b"], ns["T"], ns["w"]
    closed = (1 - np.cos(w * T / 2)) * np.cos(w * T / 2) / (2 * b)
    np.testing.assert_allclose(ns["need"], closed, rtol=1e-12, atol=1e-15)
    assert f"{closed.max():.4f} s/kg" in printed[1]


def test_step_2_the_interval_is_exactly_where_12_holds(run):
    ns, printed = run
    m, b, T, d = ns["m"], ns["b"], ns["T"], ns["design"]
    assert d.feasible
    assert _conductance_margin(d.k_c_max * (1 - 1e-6), d.b_c, m, b, T) >= -1e-12
    assert _conductance_margin(d.k_c_max * (1 + 1e-4), d.b_c, m, b, T) < 0
    assert _conductance_margin(d.k_c_min * (1 + 1e-6), d.b_c, m, b, T) >= -1e-12
    assert _conductance_margin(d.k_c_min * (1 - 1e-3), d.b_c, m, b, T) < 0
    assert f"k_c from {d.k_c_min:.0f} to {d.k_c_max:.0f} N/m" in printed[2]


def test_step_2_no_other_damper_admits_a_stiffer_spring(run):
    ns, _ = run
    m, b, T, best = ns["m"], ns["b"], ns["T"], ns["best"]
    for b_c in best.b_c * np.array([0.5, 0.8, 0.95, 1.05, 1.25, 2.0]):
        # the stiffest spring (12) admits with this damper, by bisection on the brute force
        lo, hi = 0.0, 2 * best.k_c_max
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _conductance_margin(mid, b_c, m, b, T, 20_001) >= 0 else (lo, mid)
        assert lo < best.k_c_max * (1 + 1e-6), (b_c, lo, best.k_c_max)


def test_step_2_llewellyn_agrees(run):
    ns, printed = run
    assert ns["check"].unconditionally_stable
    assert printed[3].strip() == "unconditionally stable"


def test_step_3_the_true_loop_is_below_the_bound_and_set_by_a_stiff_grip_on_a_wall(run):
    ns, printed = run
    best, true_loop = ns["best"], ns["true_loop"]
    assert 0.85 * best.k_c_max < true_loop.value < best.k_c_max
    worst = true_loop.worst
    # what the prose says about the termination that sets the limit
    assert worst.env.kind == "wall"
    assert worst.human.k_h >= 1e4 and worst.human.b_h < 1e-3
    assert f"{true_loop.value:.0f} N/m" in printed[4]


def test_step_4_delay_and_encoder_cost_stiffness(run):
    ns, printed = run
    best, real, limit = ns["best"], ns["real"], ns["limit"]
    assert real.feasible and 0 < real.k_c_max < best.k_c_max
    assert 0 < limit < best.k_c_max
    assert f"up to {real.k_c_max:.0f} N/m" in printed[5] and f"up to {limit:.0f} N/m" in printed[5]
