"""Every example of issue 12 for the core and the CLI, pinned: each gives the contracted answer.

Library: a ValueError or TypeError naming the parameter (and its range).
CLI: exit 2, one stderr line naming the flag, nothing on stdout.
"""

import contextlib
import io
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import twoport as tp
from twoport import cli
from twoport._validate import ParameterTypeError

T = 1e-3
ADM = ["--m", "0.1", "--b", "1", "--T", "1e-3", "--k-p", "20", "--k-i", "500"]


def _cli(argv):
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        rc = cli.main(argv)
    return rc, o.getvalue(), e.getvalue()


def _bad(argv, flag):
    rc, out, err = _cli(argv)
    assert (rc, out) == (2, ""), (rc, out, err)
    assert len(err.splitlines()) == 1 and err.startswith("error: ") and flag in err, err
    return err


# ------------------------------------------------------------------ CLI


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["design", "impedance", "--m", "0.1", "--b", "1", "--T", "1e-310"], "--T"),
        (
            "design admittance --m 1e306 --b 1 --T 1e-3 --k-p 20 --k-i 500 --m-c inf".split(),
            "--m",
        ),
        (
            "design admittance --m 0.1 --b 5e-324 --T 1e-3 --k-p 20 --k-i 500 --m-c inf".split(),
            "--b",
        ),
        (["check", "admittance", *ADM, "--m-c", "1e-310", "--b-c", "4000"], "--m-c"),
        (
            "check impedance --m 0.1 --b 1e308 --T 1e-3 --k-c 8000 --b-c 10".split(),
            "--b",
        ),
    ],
)
def test_cli_extreme_magnitudes_exit_2(argv, flag):
    err = _bad(argv, flag)
    assert "domain" in err and "[1e-20, 1e+20]" in err


def test_cli_repeated_flag_is_rejected():
    err = _bad(["design", "impedance", "--m", "-1", "--m", "0.1", "--b", "1", "--T", "1e-3"], "--m")
    assert "more than once" in err


@pytest.mark.parametrize("text", ["\u0663", "1_0", "nan", "0x10", "1e", "", " 1", "\uff11"])
def test_cli_rejects_what_is_not_a_number(text):
    err = _bad(["design", "impedance", "--m", text, "--b", "1", "--T", "1e-3"], "--m")
    assert "ASCII decimal literal" in err


@pytest.mark.parametrize(
    "text, value", [("+1", 1.0), ("1e3", 1e3), ("1E-1", 0.1), (".5", 0.5), ("5.", 5.0)]
)
def test_cli_accepts_decimal_literals(text, value):
    a = _cli(["design", "impedance", "--m", "0.1", "--b", text, "--T", "1e-3"])
    b = _cli(["design", "impedance", "--m", "0.1", "--b", repr(value), "--T", "1e-3"])
    assert a[0] == 0 and a == b


def test_cli_accepts_inf_for_m_c():
    assert _cli(["design", "admittance", *ADM, "--m-c", "INF"])[0] == 0


def test_cli_figures_out_unusable(tmp_path):
    _bad(["figures", "--out", "/etc/passwd/x"], "--out")
    _bad(["figures", "--out", ""], "--out")
    _bad(["figures", "--out", str(tmp_path), "--out", str(tmp_path)], "--out")
    assert list(tmp_path.iterdir()) == []


def test_cli_closed_stdout_exits_quietly():
    """``python -m twoport ... | head -c0``: no BrokenPipeError traceback (Python's SIGPIPE
    advice)."""
    env = dict(os.environ, MPLBACKEND="Agg")
    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "twoport",
            "design",
            "impedance",
            "--m",
            "0.1",
            "--b",
            "1",
            "--T",
            "1e-3",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
    )
    p.stdout.close()  # the reader is gone before the program writes
    err = p.stderr.read().decode()
    rc = p.wait(timeout=120)
    p.stderr.close()
    assert err == "" and rc == 1, (rc, err)


def test_cli_help_documents_numbers():
    rc, out, err = _cli(["--help"])
    assert rc == 0 and "ASCII decimal literal" in out and "nan" in out


# -------------------------------------------------------------- library


def test_tustin_none_is_a_type_error():
    with pytest.raises(TypeError, match=r"^z must be an array of finite numbers, got None"):
        tp.tustin(None, 0.001)


def test_bound_21_dc_limit_outside_the_domain():
    with pytest.raises(ValueError, match=r"^b must be in \[0, inf\) N s/m, got 1e\+308"):
        tp.bound_21_dc_limit(1e308, 0.001, 20, 500)


def test_z_dI_with_nan_z():
    with pytest.raises(ValueError, match=r"^z must contain finite numbers"):
        tp.Z_dI(np.array([1j, np.nan]), 0.1, 1.0, T)


P = tp.impedance_interface_hybrid([1.0, 10.0, 1000.0], 0.1, 1.0, T, 5000.0, 8.0).p


def test_llewellyn_test_with_nan_frequency_is_not_stable():
    with pytest.raises(ValueError, match=r"^w must contain finite real numbers"):
        tp.llewellyn_test(P, [1.0, math.nan, 1000.0])


@pytest.mark.parametrize("tol", [math.nan, -1e-3, 1.0, math.inf])
def test_llewellyn_test_tol(tol):
    with pytest.raises(ValueError, match=r"^tol must be in \[0, 1\)"):
        tp.llewellyn_test(P, [1.0, 10.0, 1000.0], tol=tol)


@pytest.mark.parametrize("w", [[], [math.nan] * 3, [1.0, 2.0]])
def test_llewellyn_test_empty_nan_or_mismatched_w(w):
    with pytest.raises(ValueError, match=r"^w must"):
        tp.llewellyn_test(P, w)


@pytest.mark.parametrize("w", [[], [math.nan]])
def test_frequency_grids_empty_or_nan(w):
    with pytest.raises(ValueError, match=r"^w must"):
        tp.bound_12(w, 0.1, 1.0, T)
    with pytest.raises(ValueError, match=r"^w must"):
        tp.z_of_w(w, T)


def test_max_stiffness_coupling_huge_b():
    with pytest.raises(ValueError, match=r"^b must be in \[0, inf\)"):
        tp.max_stiffness_coupling(0.1, 1e306, 0.001)


def test_inner_loop_poles_huge_m():
    with pytest.raises(ValueError, match=r"^m must be in \(0, inf\) kg"):
        tp.inner_loop_poles(1e306, 1.0, 1e-3, 20.0, 500.0)


def test_min_impedance_admittance_coupling_huge_grid():
    with pytest.raises(ValueError, match=r"^m_c_grid must contain coupling masses"):
        tp.min_impedance_admittance_coupling(0.1, 1.0, 1e-3, 20.0, 0.0, m_c_grid=[1e308] * 3)


@pytest.mark.parametrize("call", [tp.z_width, tp.dual, tp.zwidth_db])
def test_none_two_port_is_a_type_error(call):
    with pytest.raises(TypeError, match=r"^(tp|zw) must be a (TwoPort|ZWidth), got NoneType"):
        call(None)


def test_sweep_names_w_min_hz():
    with pytest.raises(ValueError, match=r"^w_min_hz must be in \(0, 1/\(2T\)\) = \(0, 500\) Hz"):
        tp.impedance_zwidth_sweep(0.1, 1.0, 1e-3, "b", [1.0, 2.0], w_min_hz=-1)


def test_numeric_strings_are_refused_everywhere():
    """One policy: a string is not a number, in check_impedance and design_impedance alike."""
    with pytest.raises(ParameterTypeError, match=r"^k_c must be a real number"):
        tp.check_impedance(0.1, 1.0, 1e-3, "5000", 5.0)
    with pytest.raises(ParameterTypeError, match=r"^b_c must be a real number"):
        tp.design_impedance(0.1, 1.0, 1e-3, "5")
    assert issubclass(ParameterTypeError, TypeError) and issubclass(ParameterTypeError, ValueError)


def test_domain_edges_are_accepted_and_finite():
    """The band's edges are inside the domain: answers there are finite."""
    d = tp.design_impedance(1e20, 1e-20, 1e-20, 1e20)
    assert d.feasible is False or (math.isfinite(d.k_c_min) and math.isfinite(d.k_c_max))
    r = tp.check_impedance(1e-20, 1e20, 1e20, 1e-20, 1e20, n=64)
    assert not math.isnan(r.eta_min)
    for bad in (1e-21, 1e21, 5e-324, 1e-310):
        with pytest.raises(ValueError, match=r"^T must be in \(0, inf\) s, got .* \(domain"):
            tp.w_grid(bad)


# -------------------------------------------------- the sampled-data loop's run length


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(duration=1e-3, substeps=10**9), r"substeps .*<= 1000"),
        (dict(duration=10.0, substeps=1001), r"substeps .*<= 1000"),
        (dict(duration=1e4, substeps=2), r"substeps must keep duration/T \* substeps"),
        (dict(duration=1e5), r"duration must cover 1 to 1e\+07 sample periods"),
        (dict(duration=1e-5), r"duration must cover 1 to 1e\+07 sample periods"),
        (dict(duration=1e308), r"duration must be in \(0, inf\)"),
        (dict(duration=0.01, x0=1e308), r"x0 must be"),
    ],
)
def test_simulate_loop_refuses_runs_it_cannot_finish(kw, match):
    """Issue 12: substeps=10**9 ran for minutes; a run is bounded up front, naming the
    parameter (the fine grid holds at most 1e7 samples)."""
    from twoport import sampled as sim

    iface = sim.ImpedanceInterface(0.1, 1.0, 1e-3, 5000.0, 8.0)
    with pytest.raises(ValueError, match=match):
        sim.simulate_loop(iface, sim.Human(), sim.Environment("free"), **kw)
