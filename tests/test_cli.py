"""Tests of the command-line contract of ``python -m twoport`` (see :mod:`twoport.cli`).

Contract: one JSON object on stdout (SI units, frequencies in Hz, no NaN or
Infinity); an infeasible design exits 0 with ``{"feasible": false, "reason": ...}``;
bad input exits 2 with exactly one line on stderr naming the parameter and
its valid range, and nothing on stdout.

Every subcommand is run once as a real subprocess (``sys.executable -m
twoport``; the runs are started together, so the file stays fast); the many
value checks use ``twoport.cli.main([...])`` in-process.  Values are compared
with direct calls of the library.
"""

import json
import math
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import pytest

import twoport as tp
from twoport import cli

DEV = ["--m", "0.1", "--b", "1", "--T", "1e-3"]
ADM = DEV + ["--k-p", "20", "--k-i", "500"]

RANGE = re.compile(r"[\[(]\s*0\s*,\s*inf\s*[\])]")  # e.g. "(0, inf)", "[0, inf)", "(0, inf]"

GOOD = {
    "design_impedance_bc": ["design", "impedance", *DEV, "--b-c", "9.5"],
    "design_impedance": ["design", "impedance", *DEV],
    "design_admittance": ["design", "admittance", *ADM, "--m-c", "inf"],
    "design_admittance_mass": [
        "design",
        "admittance",
        *DEV,
        "--k-p",
        "20",
        "--k-i",
        "0",
        "--m-c",
        "10",
    ],
    "check_impedance": ["check", "impedance", *DEV, "--k-c", "8000", "--b-c", "10"],
    "check_admittance": ["check", "admittance", *ADM, "--m-c", "inf", "--b-c", "4000"],
    "infeasible_impedance": ["design", "impedance", *DEV, "--b-c", "20"],
    "infeasible_admittance": ["design", "admittance", *ADM, "--m-c", "1"],
    "unilateral": [
        "check",
        "admittance",
        *DEV,
        "--k-p",
        "0",
        "--k-i",
        "0",
        "--m-c",
        "inf",
        "--b-c",
        "100",
    ],
}

SUBPROCESS_GOOD = (
    "design_impedance_bc",
    "design_impedance",
    "design_admittance",
    "check_impedance",
    "check_admittance",
    "infeasible_impedance",
    "unilateral",
)

# (argv, the flag that must be named, whether a range must be stated)
BAD = {
    "negative_m": (["design", "impedance", "--m", "-1", "--b", "1", "--T", "1e-3"], "--m", True),
    "zero_m": (["design", "impedance", "--m", "0", "--b", "1", "--T", "1e-3"], "--m", True),
    "zero_T": (["design", "impedance", "--m", "0.1", "--b", "1", "--T", "0"], "--T", True),
    "negative_T": (
        ["check", "impedance", "--m", "0.1", "--b", "1", "--T=-1e-3", "--k-c", "1", "--b-c", "1"],
        "--T",
        True,
    ),
    "negative_T_exponent": (
        ["design", "impedance", "--m", "0.1", "--b", "1", "--T", "-1e-3"],
        "--T",
        True,
    ),
    "negative_b": (
        ["design", "impedance", "--m", "0.1", "--b", "-0.5", "--T", "1e-3"],
        "--b",
        True,
    ),
    "nan_m": (["design", "impedance", "--m", "nan", "--b", "1", "--T", "1e-3"], "--m", True),
    "non_number_T": (["design", "impedance", "--m", "0.1", "--b", "1", "--T", "fast"], "--T", True),
    "missing_T": (["design", "impedance", "--m", "0.1", "--b", "1"], "--T", True),
    "unknown_option": (["design", "impedance", *DEV, "--foo", "3"], "--foo", False),
    "missing_subcommand": ([], "design", False),
}

SUBPROCESS_BAD = ("negative_m", "nan_m", "missing_subcommand")


def _bad_mark(k):
    return k


def _run(argv):
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.run(
        [sys.executable, "-m", "twoport", *argv],
        capture_output=True,
        text=True,
        timeout=120,
        env=env,
    )
    return p.returncode, p.stdout, p.stderr


@pytest.fixture(scope="module")
def runs():
    """All subprocess runs of this file, started together (they are independent)."""
    cases = {**{k: GOOD[k] for k in SUBPROCESS_GOOD}, **{k: BAD[k][0] for k in SUBPROCESS_BAD}}
    with ThreadPoolExecutor(max_workers=4) as ex:
        futures = {k: ex.submit(_run, argv) for k, argv in cases.items()}
        return {k: f.result() for k, f in futures.items()}


def _strict_json(text):
    def bad_constant(c):
        raise AssertionError(f"non-standard JSON constant {c}")

    lines = text.strip().splitlines()
    assert len(lines) == 1, text
    return json.loads(lines[0], parse_constant=bad_constant)


def _ok(runs, key):
    rc, out, err = runs[key] if key in runs else _inprocess(GOOD[key])
    assert rc == 0, err
    assert err == ""
    return _strict_json(out)


def _inprocess(argv):
    """cli.main in-process, capturing stdout/stderr (for the runs that are not subprocesses)."""
    import contextlib
    import io

    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        rc = cli.main(argv)
    return rc, o.getvalue(), e.getvalue()


def _hz(w):
    return w / (2 * math.pi)


# ------------------------------------------------------------------ good runs


def test_design_impedance_with_b_c(runs):
    r = _ok(runs, "design_impedance_bc")
    assert set(r) == {"k_c_min", "k_c_max", "b_c", "worst_frequency_hz"}
    d = tp.design_impedance(0.1, 1.0, 1e-3, 9.5)
    assert r["k_c_min"] == pytest.approx(d.k_c_min, rel=1e-12)
    assert r["k_c_max"] == pytest.approx(d.k_c_max, rel=1e-12)
    assert r["b_c"] == 9.5
    assert r["worst_frequency_hz"] == pytest.approx(_hz(d.worst_w), rel=1e-12, abs=0.0)


def test_design_impedance_stiffest(runs):
    r = _ok(runs, "design_impedance")
    assert {"k_c_max", "b_c"} <= set(r) <= {"k_c_max", "b_c", "worst_frequency_hz", "k_c_min"}
    assert set(r) == {"k_c_max", "b_c", "worst_frequency_hz"}
    d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    assert r["k_c_max"] == pytest.approx(d.k_c_max, rel=1e-12)
    assert r["b_c"] == pytest.approx(d.b_c, rel=1e-12)
    # closed form, independent of the library: k_c = 2 kappa* b/T, f* = arccos(u*)/(pi T)
    u = (math.sqrt(17) - 1) / 4
    kappa = math.sqrt((1 + u) / (u**4 * (1 - u)))
    assert r["k_c_max"] == pytest.approx(2 * kappa * 1.0 / 1e-3, rel=1e-12)
    assert r["worst_frequency_hz"] == pytest.approx(math.acos(u) / (math.pi * 1e-3), rel=1e-12)


def test_design_admittance_pure_damper(runs):
    r = _ok(runs, "design_admittance")
    assert set(r) == {"b_c_min", "b_c_max", "m_c", "worst_frequency_hz"}
    assert r["b_c_max"] is None  # unbounded
    assert r["m_c"] is None  # inf: a pure damper
    d = tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf)
    assert r["b_c_min"] == pytest.approx(d.b_c_min, rel=1e-12)
    assert r["b_c_min"] == pytest.approx(
        2 * 0.1 * (20 - 500 * 1e-3 / 2) / (1.0 * 1e-3), rel=1e-12
    )  # 3950
    assert r["worst_frequency_hz"] == pytest.approx(_hz(d.worst_w), rel=1e-12)
    assert r["worst_frequency_hz"] == pytest.approx(500.0, rel=1e-9)  # Nyquist


def test_design_admittance_finite_mass(runs):
    r = _ok(runs, "design_admittance_mass")
    assert set(r) == {"b_c_min", "b_c_max", "m_c", "worst_frequency_hz"}
    d = tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 0.0, 10.0)
    assert r["m_c"] == 10.0
    assert r["b_c_min"] == pytest.approx(d.b_c_min, rel=1e-12)
    assert r["b_c_max"] == pytest.approx(d.b_c_max, rel=1e-12)
    assert r["b_c_min"] < r["b_c_max"]


def test_check_impedance(runs):
    r = _ok(runs, "check_impedance")
    assert {"unconditionally_stable", "eta_min", "worst_frequency_hz"} <= set(r)
    assert set(r) <= {"unconditionally_stable", "eta_min", "worst_frequency_hz", "reason"}
    c = tp.check_impedance(0.1, 1.0, 1e-3, 8000.0, 10.0)
    assert isinstance(r["unconditionally_stable"], bool)
    assert r["unconditionally_stable"] is c.unconditionally_stable is True
    assert r["eta_min"] == pytest.approx(c.eta_min, rel=1e-12)
    assert r["worst_frequency_hz"] == pytest.approx(_hz(c.worst_w), rel=1e-12)


def test_check_admittance(runs):
    r = _ok(runs, "check_admittance")
    assert {"unconditionally_stable", "eta_min", "worst_frequency_hz"} <= set(r)
    assert set(r) <= {"unconditionally_stable", "eta_min", "worst_frequency_hz", "reason"}
    c = tp.check_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, 4000.0)
    assert r["unconditionally_stable"] is c.unconditionally_stable is True
    assert r["eta_min"] == pytest.approx(c.eta_min, rel=1e-12)
    assert r["worst_frequency_hz"] == pytest.approx(_hz(c.worst_w), rel=1e-12)


@pytest.mark.parametrize("key", ["infeasible_impedance", "infeasible_admittance"])
def test_infeasible_exits_0_with_reason(runs, key):
    r = _ok(runs, key)
    assert set(r) == {"feasible", "reason"}
    assert r["feasible"] is False
    assert isinstance(r["reason"], str) and r["reason"]


def test_unilateral_check_prints_json(runs):
    r = _ok(runs, "unilateral")
    assert r["unconditionally_stable"] is True


# ------------------------------------------------------------------ bad input


def _one_error_line(rc, out, err):
    assert rc == 2, (rc, out, err)
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def _check_bad_line(key, line):
    argv, flag, needs_range = BAD[key]
    assert flag in line, line
    if needs_range:
        assert RANGE.search(line), line


@pytest.mark.parametrize("key", [_bad_mark(k) for k in SUBPROCESS_BAD])
def test_bad_input_subprocess(runs, key):
    _check_bad_line(key, _one_error_line(*runs[key]))


@pytest.mark.parametrize("key", [_bad_mark(k) for k in BAD])
def test_bad_input_inprocess(capsys, key):
    rc = cli.main(BAD[key][0])
    out, err = capsys.readouterr()
    _check_bad_line(key, _one_error_line(rc, out, err))


@pytest.mark.parametrize("key", ["missing_T", "negative_T_exponent"])
def test_bad_input_exit_code_and_single_line(capsys, key):
    """The part of the contract these inputs do honour: exit 2, one line naming the flag, empty
    stdout."""
    rc = cli.main(BAD[key][0])
    out, err = capsys.readouterr()
    assert BAD[key][1] in _one_error_line(rc, out, err)


def test_missing_display_and_missing_value(capsys):
    line = _one_error_line(*_inprocess(["design"]))
    assert "impedance" in line and "admittance" in line
    rc = cli.main(["design", "impedance", "--m", "0.1", "--b", "1", "--T"])
    out, err = capsys.readouterr()
    assert "--T" in _one_error_line(rc, out, err)


# ------------------------------------------------------------------ in-process


def _main(capsys, argv):
    rc = cli.main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize("b_c", [0.5, 8.0, 10.0, 11.0])
@pytest.mark.parametrize("m,b,T", [(0.1, 1.0, 1e-3), (2.0, 3.7, 2.5e-4)])
def test_inprocess_design_impedance_values(capsys, m, b, T, b_c):
    argv = [
        "design",
        "impedance",
        "--m",
        repr(m),
        "--b",
        repr(b),
        "--T",
        repr(T),
        "--b-c",
        repr(b_c * b),
    ]
    rc, out, err = _main(capsys, argv)
    assert rc == 0 and err == ""
    r = _strict_json(out)
    d = tp.design_impedance(m, b, T, b_c * b)
    assert set(r) == {"k_c_min", "k_c_max", "b_c", "worst_frequency_hz"}
    assert (r["k_c_min"], r["k_c_max"], r["b_c"]) == (d.k_c_min, d.k_c_max, d.b_c)
    assert r["worst_frequency_hz"] == _hz(d.worst_w)


@pytest.mark.parametrize("m_c", ["inf", "3", "100"])
def test_inprocess_design_admittance_values(capsys, m_c):
    rc, out, err = _main(
        capsys, ["design", "admittance", *DEV, "--k-p", "20", "--k-i", "0", "--m-c", m_c]
    )
    assert rc == 0
    r = _strict_json(out)
    d = tp.design_admittance(0.1, 1.0, 1e-3, 20.0, 0.0, float(m_c))
    assert r["b_c_min"] == d.b_c_min
    assert r["b_c_max"] == (None if math.isinf(d.b_c_max) else d.b_c_max)
    assert r["m_c"] == (None if math.isinf(d.m_c) else d.m_c)


@pytest.mark.parametrize("k_c,b_c", [(8000.0, 10.0), (12000.0, 10.5), (0.0, 12.0), (100.0, 0.0)])
def test_inprocess_check_impedance_values(capsys, k_c, b_c):
    rc, out, err = _main(
        capsys, ["check", "impedance", *DEV, "--k-c", repr(k_c), "--b-c", repr(b_c)]
    )
    assert rc == 0
    r = _strict_json(out)
    c = tp.check_impedance(0.1, 1.0, 1e-3, k_c, b_c)
    assert r["unconditionally_stable"] is c.unconditionally_stable
    assert r["eta_min"] == c.eta_min and r["worst_frequency_hz"] == _hz(c.worst_w)
    assert ("reason" in r) == bool(c.reason)
    # independent verdict from the closed-form design interval
    d = tp.design_impedance(0.1, 1.0, 1e-3, b_c)
    inside = d.feasible and d.k_c_min <= k_c <= d.k_c_max
    assert r["unconditionally_stable"] is inside


@pytest.mark.parametrize("b_c,stable", [(3950.0 * 1.01, True), (3950.0 * 0.9, False)])
def test_inprocess_check_admittance_values(capsys, b_c, stable):
    rc, out, err = _main(capsys, ["check", "admittance", *ADM, "--m-c", "inf", "--b-c", repr(b_c)])
    assert rc == 0
    r = _strict_json(out)
    c = tp.check_admittance(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, b_c)
    assert r["unconditionally_stable"] is c.unconditionally_stable is stable
    assert r["eta_min"] == c.eta_min


@pytest.mark.parametrize(
    "argv,flag",
    [
        (["design", "impedance", "--m", "0.1", "--b", "1", "--T", "inf"], "--T"),
        (["design", "impedance", "--m", "inf", "--b", "1", "--T", "1e-3"], "--m"),
        (["design", "impedance", *DEV, "--b-c", "-1"], "--b-c"),
        (["design", "admittance", *ADM, "--m-c", "0"], "--m-c"),
        (["design", "admittance", *DEV, "--k-p", "-1", "--k-i", "0", "--m-c", "inf"], "--k-p"),
        (["design", "admittance", *DEV, "--k-p", "1", "--k-i", "-3", "--m-c", "inf"], "--k-i"),
        (["check", "impedance", *DEV, "--k-c", "-5", "--b-c", "1"], "--k-c"),
        (["check", "admittance", *ADM, "--m-c", "inf", "--b-c", "-2"], "--b-c"),
        (["check", "admittance", *ADM, "--m-c", "inf", "--b-c", "0"], "--b-c"),
        (["check", "impedance", *DEV, "--k-c", "0", "--b-c", "0"], "--k-c"),
        (["design", "impedance", "--m=-1", "--b", "1", "--T", "1e-3"], "--m"),
    ],
)
def test_inprocess_bad_values(capsys, argv, flag):
    rc, out, err = _main(capsys, argv)
    assert rc == 2 and out == ""
    lines = err.splitlines()
    assert len(lines) == 1 and flag in lines[0] and RANGE.search(lines[0]), err


def test_inprocess_matches_subprocess(capsys, runs):
    for key in (
        "design_impedance_bc",
        "design_admittance",
        "check_impedance",
        "infeasible_impedance",
    ):
        assert key in runs
        rc, out, err = _main(capsys, GOOD[key])
        assert (rc, out, err) == runs[key]
    for key in SUBPROCESS_BAD:
        rc, out, err = _main(capsys, BAD[key][0])
        assert (rc, out, err) == runs[key]


# `python -m twoport figures` as a process: tests/test_figures.py (one render shared by its checks).
