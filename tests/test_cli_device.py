"""The CLI with ``--device FILE`` (issue 18): same keys, same numbers, same contract."""

import json
import subprocess
import sys

import numpy as np
import pytest

from twoport import general as g
from twoport.cli import main

M, B, T = 0.1, 1.0, 1e-3


def run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def write(tmp_path, spec, name="dev.json"):
    p = tmp_path / name
    p.write_text(spec if isinstance(spec, str) else json.dumps(spec))
    return str(p)


@pytest.mark.parametrize("b_c", [None, "2.5", "10", "10.517609886515148"])
def test_design_with_a_transfer_function_equals_m_b(tmp_path, capsys, b_c):
    dev = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    extra = [] if b_c is None else ["--b-c", b_c]
    c1, o1, e1 = run(capsys, ["design", "impedance", "--device", dev, "--T", str(T)] + extra)
    c2, o2, e2 = run(
        capsys, ["design", "impedance", "--m", str(M), "--b", str(B), "--T", str(T)] + extra
    )
    assert c1 == c2 == 0 and e1 == e2 == ""
    a, b = json.loads(o1), json.loads(o2)
    assert a.keys() == b.keys()
    for k in a:
        assert abs(a[k] - b[k]) <= 1e-9 * abs(b[k]), k


def test_check_with_a_state_space_equals_m_b(tmp_path, capsys):
    dev = write(tmp_path, {"state_space": {"A": [[-B / M]], "B": [[1 / M]], "C": [[1]]}})
    for k_c in ("3000", "9400"):
        args = ["--T", str(T), "--k-c", k_c, "--b-c", "10.5"]
        c1, o1, _ = run(capsys, ["check", "impedance", "--device", dev] + args)
        c2, o2, _ = run(capsys, ["check", "impedance", "--m", str(M), "--b", str(B)] + args)
        a, b = json.loads(o1), json.loads(o2)
        assert c1 == c2 == 0 and a.keys() == b.keys()
        assert a["unconditionally_stable"] == b["unconditionally_stable"]
        assert abs(a["eta_min"] - b["eta_min"]) <= 1e-9 * abs(b["eta_min"])


def test_frd_path_is_relative_to_the_json_file(tmp_path, capsys):
    f = np.geomspace(0.01, 1e5, 3000)
    dev = g.benchmark_device(M, B)
    (tmp_path / "data").mkdir()
    g.write_frd_csv(tmp_path / "data" / "m.csv", f, g.Y_continuous(dev, 2j * np.pi * f))
    js = write(tmp_path, {"frd": "data/m.csv"})
    code, out, err = run(capsys, ["design", "impedance", "--device", js, "--T", str(T)])
    assert code == 0, err
    r = json.loads(out)
    assert abs(r["k_c_max"] / 9350.5613346038 - 1) < 1e-3


@pytest.mark.parametrize(
    "spec,field",
    [
        ({"admittance": {"num": [1]}}, "admittance.den"),
        ({"admittance": {"num": [1], "den": ["x", 1]}}, "den"),
        ({"admittance": {"num": [1, 2, 3], "den": [1, 1]}}, "proper"),
        ({"state_space": {"A": [[1, 2]], "B": [1], "C": [1]}}, "A must"),
        ({"state_space": {"A": [[-1]], "C": [1]}}, "state_space.B"),
        ({"frd": "missing.csv"}, "cannot be read"),
        ({"frd": 3}, "frd must be the path"),
        ({"shape": 1}, "exactly one of"),
        ([1, 2], "must be an object"),
        ("{not json", "not valid JSON"),
    ],
)
def test_bad_device_files_exit_2_with_one_line(tmp_path, capsys, spec, field):
    js = write(tmp_path, spec)
    code, out, err = run(capsys, ["design", "impedance", "--device", js, "--T", "1e-3"])
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and field in err, err


def test_device_excludes_m_and_b_and_bad_csv(tmp_path, capsys):
    js = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    code, out, err = run(capsys, ["design", "impedance", "--device", js, "--m", "1", "--T", "1"])
    assert code == 2 and out == "" and "--m" in err and err.count("\n") == 1
    (tmp_path / "bad.csv").write_text("f_hz,re,im\n1,2\n")
    js = write(tmp_path, {"frd": "bad.csv"}, "f.json")
    code, out, err = run(
        capsys, ["check", "impedance", "--device", js, "--T", "1e-3", "--k-c", "1", "--b-c", "1"]
    )
    assert code == 2 and out == "" and "line 2" in err and err.count("\n") == 1
    code, out, err = run(
        capsys, ["design", "impedance", "--device", str(tmp_path / "no.json"), "--T", "1e-3"]
    )
    assert code == 2 and out == "" and "cannot be read" in err


def test_subprocess_contract(tmp_path):
    js = write(tmp_path, {"admittance": {"num": [1]}})
    p = subprocess.run(
        [sys.executable, "-m", "twoport", "design", "impedance", "--device", js, "--T", "1e-3"],
        capture_output=True,
        text=True,
    )
    assert p.returncode == 2 and p.stdout == "" and p.stderr.count("\n") == 1
    assert "admittance.den" in p.stderr


# ------------------------------------------- the admittance display, delay and encoder

ADM = ["--T", str(T), "--k-p", "20", "--k-i", "500"]


@pytest.mark.parametrize("m_c", ["inf", "0.05"])
def test_design_and_check_admittance_with_a_device_equal_m_b(tmp_path, capsys, m_c):
    dev = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    mb = ["--m", str(M), "--b", str(B)]
    for cmd, extra in (("design", []), ("check", ["--b-c", "3"]), ("check", ["--b-c", "40"])):
        args = [cmd, "admittance"] + ADM + ["--m-c", m_c] + extra
        c1, o1, e1 = run(capsys, args + ["--device", dev])
        c2, o2, e2 = run(capsys, args + mb)
        assert c1 == c2 == 0 and e1 == e2 == "", (e1, e2)
        a, b = json.loads(o1), json.loads(o2)
        assert a.keys() == b.keys()
        for k in a:
            if isinstance(b[k], float):
                assert abs(a[k] - b[k]) <= 1e-9 * abs(b[k]), k
            else:
                assert a[k] == b[k], k


def test_delay_and_encoder_equal_the_library_and_m_b(tmp_path, capsys):
    dev = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    mb = ["--m", str(M), "--b", str(B)]
    sens = ["--delay", "1", "--encoder", "1e-5"]
    c1, o1, _ = run(capsys, ["design", "impedance", "--T", str(T), "--device", dev] + sens)
    c2, o2, _ = run(capsys, ["design", "impedance", "--T", str(T)] + mb + sens)
    a, b = json.loads(o1), json.loads(o2)
    assert c1 == c2 == 0 and a.keys() == b.keys()
    ref = g.max_stiffness_coupling(g.benchmark_device(M, B), T, 1, "backward_difference")
    for out in (a, b):
        assert abs(out["k_c_max"] - ref.k_c_max) <= 1e-9 * ref.k_c_max
        assert abs(out["b_c"] - ref.b_c) <= 1e-9 * ref.b_c
        ripple = (ref.k_c_max + ref.b_c / T) * 1e-5  # (k_c + b_c/T)/counts, counts = 1/1e-5
        assert abs(out["force_ripple_bound"] - ripple) <= 1e-9 * ripple
    # the delay alone: the stiffest spring of the benchmark falls to 14 % of the paper's
    _, o3, _ = run(capsys, ["design", "impedance", "--T", str(T), "--delay", "1"] + mb)
    _, o4, _ = run(capsys, ["design", "impedance", "--T", str(T)] + mb)
    ratio = json.loads(o3)["k_c_max"] / json.loads(o4)["k_c_max"]
    assert 0.10 < ratio < 0.18
    for k_c in ("300", "3000"):
        args = ["check", "impedance", "--T", str(T), "--k-c", k_c, "--b-c", "3"] + sens
        c1, o1, _ = run(capsys, args + ["--device", dev])
        c2, o2, _ = run(capsys, args + mb)
        a, b = json.loads(o1), json.loads(o2)
        r = g.check_impedance(
            g.benchmark_device(M, B), T, float(k_c), 3.0, 1, "backward_difference"
        )
        assert c1 == c2 == 0 and a == b
        assert a["unconditionally_stable"] == r.unconditionally_stable
        assert abs(a["eta_min"] - r.eta_min) <= 1e-9 * abs(r.eta_min)


@pytest.mark.parametrize(
    "flags,field",
    [
        (["--delay", "11"], "--delay"),
        (["--delay", "-1"], "--delay"),
        (["--delay", "1.5"], "--delay"),
        (["--encoder", "0"], "--encoder"),
        (["--encoder", "inf"], "--encoder"),
        (["--encoder", "x"], "--encoder"),
        (["--delay", "1", "--delay", "1"], "more than once"),
    ],
)
def test_bad_delay_and_encoder_exit_2_with_one_line(capsys, flags, field):
    args = ["check", "impedance", "--m", str(M), "--b", str(B), "--T", str(T)]
    code, out, err = run(capsys, args + ["--k-c", "100", "--b-c", "3"] + flags)
    assert code == 2 and out == "" and err.count("\n") == 1 and field in err, err


def test_the_device_path_imports_no_scipy(tmp_path):
    dev = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    code = (
        "from twoport.cli import run\n"
        f"run(['design', 'impedance', '--device', {dev!r}, '--T', '1e-3', '--delay', '1'])\n"
        f"run(['design', 'admittance', '--device', {dev!r}, '--T', '1e-3', '--k-p', '20', "
        "'--k-i', '500', '--m-c', 'inf'])\n"
        f"run(['check', 'impedance', '--device', {dev!r}, '--T', '1e-3', '--k-c', '100', "
        "'--b-c', '3', '--encoder', '1e-5'])\n"
        "import sys; print('scipy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_atlas_with_a_device_equals_m_b(tmp_path, capsys):
    dev = write(tmp_path, {"admittance": {"num": [1], "den": [M, B]}})
    grid = ["--T", str(T), "--k-c", "2000,12000", "--b-c", "10.5", "--serial", "--quiet"]
    c1, o1, e1 = run(
        capsys, ["atlas", "impedance", "--device", dev, "--out", str(tmp_path / "d.npz")] + grid
    )
    c2, o2, e2 = run(
        capsys,
        ["atlas", "impedance", "--m", str(M), "--b", str(B), "--out", str(tmp_path / "mb.npz")]
        + grid,
    )
    assert c1 == c2 == 0, (e1, e2)
    a, b = json.loads(o1), json.loads(o2)
    assert a["hash"] != b["hash"] and a["stable_cells"] == b["stable_cells"] == 1
    da, db = np.load(tmp_path / "d.npz"), np.load(tmp_path / "mb.npz")
    for k in ("zeta", "radius", "rate", "m_h", "b_h", "k_h", "env", "K_e", "B_e"):
        assert np.allclose(da[k], db[k], rtol=1e-9, atol=0), k
    # --device replaces --m and --b here too
    code, out, err = run(
        capsys,
        ["atlas", "impedance", "--device", dev, "--m", "1", "--out", str(tmp_path / "x.npz")]
        + grid,
    )
    assert code == 2 and out == "" and "--m" in err


def test_atlas_spec_of_a_device_round_trips_and_computes_its_own_loop():
    from twoport import atlas
    from twoport.sampled import TerminationFamily, worst_termination

    dev = g.two_mass_device(m_1=0.06, b_1=0.5, m_2=0.04, b_2=0.5, k_t=1e4, b_t=0.05)
    fam = TerminationFamily(n_mass=2, n_spring=2, n_damper=2, refine=False)
    spec = atlas.impedance_atlas(None, None, T, [1000.0, 5000.0], 5.8, family=fam, device=dev)
    assert spec.values("m") == (pytest.approx(0.06),) and spec.values("b") == (1.0,)
    assert atlas.AtlasSpec.from_json(spec.to_json()) == spec
    out = atlas.compute_chunk(spec, 0)
    for i, k_c in enumerate((1000.0, 5000.0)):
        w = worst_termination(g.device_interface(dev, T, k_c, 5.8), fam)
        assert out["zeta"][i] == w.zeta and out["radius"][i] == w.radius
    with pytest.raises(ValueError, match="either m and b or a device"):
        atlas.impedance_atlas(0.1, None, T, 1000.0, 5.8, device=dev)
