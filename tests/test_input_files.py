"""Inputs that are not inputs (issue 25): device and data files are regular files under a size
limit, JSON depth, digit and duplicate-key limits named with the field, messages that name the
user's flag or file, never a design-internal value; no RuntimeWarning from the edges of the
domain."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest

import twoport as tp
from twoport import general as g

T0 = 1e-3


def cli(*argv, timeout=60):
    """Run the CLI; a hang fails the test by the timeout instead of blocking the suite."""
    run = subprocess.run(
        [sys.executable, "-m", "twoport", *argv], capture_output=True, text=True, timeout=timeout
    )
    return run.returncode, run.stdout, run.stderr


def design_device(path):
    return cli("design", "impedance", "--T", "1e-3", "--device", str(path))


def one_error_line(rc, out, err, *needles):
    assert rc == 2 and out == "", (rc, out, err)
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    assert "internal error" not in err and "Traceback" not in err
    return lines[0]


@pytest.fixture
def fifo(tmp_path):
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    path = tmp_path / "pipe"
    os.mkfifo(path)  # nobody ever writes: reading it would block forever
    return path


def test_dev_zero_and_a_fifo_are_refused_not_read(tmp_path, fifo):
    one_error_line(*design_device("/dev/zero"), "--device '/dev/zero'", "not a regular file")
    one_error_line(*design_device(fifo), "FIFO", "not a regular file")
    for target in ("/dev/zero", str(fifo)):
        js = tmp_path / "d.json"
        js.write_text(json.dumps({"frd": target}))
        one_error_line(*design_device(js), "--device", "frd file", "not a regular file")


def test_the_library_readers_refuse_the_same(fifo):
    with pytest.raises(ValueError, match="FIFO"):
        g.read_frd_csv(fifo)
    with pytest.raises(ValueError, match="character device"):
        g.read_device_json("/dev/zero")


def test_a_file_over_the_size_limit_is_refused_by_its_size(tmp_path, monkeypatch):
    path = tmp_path / "big.csv"
    path.write_text("f_hz,re,im\n" + "1,1,0\n" * 100)
    monkeypatch.setattr(g.device, "MAX_FILE_BYTES", 50)
    with pytest.raises(ValueError, match=r"has 611 bytes, more than the limit of 50"):
        g.device._read_text(path, "frd file", g.device.MAX_FILE_BYTES)


def test_empty_path_and_directory(tmp_path):
    one_error_line(*design_device(""), "--device: empty path")
    one_error_line(*design_device(tmp_path), "is a directory, not a regular file")


def test_json_limits_name_the_field(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 100_000 + "]" * 100_000)
    one_error_line(*design_device(deep), "deep.json", "nested deeper than 16 levels")
    deep.write_text('{"admittance": {"num": [1, ' + "[" * 30 + "]" * 30 + '], "den": [1, 1]}}')
    one_error_line(*design_device(deep), ": admittance.num[1][0]", "nested deeper than 16")
    dig = tmp_path / "dig.json"
    dig.write_text('{"admittance": {"num": [1], "den": [1' + "0" * 5000 + ", 1]}}")
    one_error_line(*design_device(dig), "admittance.den[0]", "a number of 5001 characters")
    dup = tmp_path / "dup.json"
    dup.write_text('{"admittance": {"num": [1], "den": [0.1, 1], "den": [-0.1, 1]}}')
    one_error_line(*design_device(dup), "the key 'den' is given twice")


def test_non_utf8_csv_is_blamed_on_the_csv(tmp_path):
    (tmp_path / "m.csv").write_bytes(b"f_hz,re,im\n1,\xff,0\n2,1,0\n")
    js = tmp_path / "d.json"
    js.write_text(json.dumps({"frd": "m.csv"}))
    line = one_error_line(*design_device(js), "frd file", "m.csv'", "is not UTF-8 text")
    assert "JSON" not in line


def test_design_internal_values_are_not_reported_as_if_given(tmp_path):
    """Z = (s + 1e-20)/1e20: its stiffest coupling would need b_c ~ 1e-39, which no flag gave."""
    js = tmp_path / "d.json"
    js.write_text(json.dumps({"admittance": {"num": [1e20], "den": [1, 1e-20]}}))
    rc, out, err = design_device(js)
    assert rc == 0, err
    reason = json.loads(out)["reason"]
    assert "stiffest coupling would need b_c = 1.05e-39" in reason and "got" not in reason
    js.write_text(json.dumps({"state_space": {"A": [[-1]], "B": [[1]], "C": [[0]]}}))
    one_error_line(*design_device(js), "admittance is 0 at every frequency", "C and D")


def test_two_mass_with_scales_apart_is_a_named_error_not_linalg():
    with pytest.raises(ValueError, match="two_mass_device: the ratios") as e:
        g.max_stiffness_coupling(g.two_mass_device(20, 0, 1e-20, 0, 1e-20, 0), T=1.0)
    assert not isinstance(e.value, np.linalg.LinAlgError)


def test_no_runtime_warning_at_the_edges():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        z = np.array([[7e-210, 1.0], [1.0, 7e-210]])
        with pytest.raises(ValueError, match="not finite"):
            tp.to_abcd(z, "z")
        with pytest.raises(ValueError):
            tp.to_abcd(-z, "z")
        w = np.array([1e19, 1e20])  # inside (0, pi/T) for T = 1e-20
        r = tp.conditions_19_20(w, 1e-20, 1e-20, 1e-20, 0.0, 0.0, np.inf, 1e-20)
    # T(z) = 0 here (no PI gains): (20) holds wherever (19) does, as in Llewellyn's unilateral case
    assert np.all(r["lhs_20"] == np.inf) and np.all(r["re_Y_dA"] > 0)
