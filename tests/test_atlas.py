"""Tests of twoport.atlas: the cells against worst_termination, Dask against serial, resuming,
the store, the CLI contract, the stored atlas and its figure.

Small grids and a reduced termination family keep the file fast; the LocalCluster tests start
real worker processes (2 workers, one thread each), as the default parallel run does.
"""

from __future__ import annotations

import io
import json
import math
import os
import shlex
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import CLUSTER_ARGS

from twoport import atlas as A
from twoport import cli
from twoport.sampled import (
    AdmittanceInterface,
    Environment,
    Human,
    ImpedanceInterface,
    TerminationFamily,
    worst_termination,
)

REPO = Path(__file__).resolve().parents[1]
STORED = REPO / "figures" / "atlas_impedance.npz"
FAM = TerminationFamily(n_mass=2, n_spring=3, n_damper=2, refine=True)
FAM_GRID = TerminationFamily(n_mass=2, n_spring=3, n_damper=2, refine=False)


def small_spec(chunk=3, family=FAM, b_c=(1.0, 6.0, 11.0), **options):
    """12 cells in 4 chunks: both sides of the true loop's boundary at b = 1, T = 1 ms."""
    return A.impedance_atlas(
        0.1, 1.0, 1e-3, [0.0, 6000.0, 12000.0, 20000.0], list(b_c), family=family, chunk=chunk,
        **options,
    )


@pytest.fixture(scope="module")
def serial():
    """The small atlas computed serially, in memory."""
    return A.run_atlas(small_spec(), serial=True, progress=False)


def _assert_equal(a, b):
    for f in A.FIELDS:
        np.testing.assert_array_equal(a[f], b[f], err_msg=f)


# ------------------------------------------------------------ cells


def test_each_cell_is_worst_termination_called_directly(serial):
    spec, at = serial.atlas.spec, serial.atlas
    assert at["radius"].shape == spec.shape == (1, 1, 1, 1, 1, 4, 3)
    assert at.stable.any() and not at.stable.all()  # the map crosses the boundary
    for i, k_c in enumerate(spec.values("k_c")):
        for j, b_c in enumerate(spec.values("b_c")):
            w = worst_termination(ImpedanceInterface(0.1, 1.0, 1e-3, k_c, b_c), FAM)
            c = (0, 0, 0, 0, 0, i, j)
            assert at["zeta"][c] == w.zeta and at["radius"][c] == w.radius
            assert at["rate"][c] == w.rate
            assert Human(at["m_h"][c], at["b_h"][c], at["k_h"][c]) == w.human
            kind = A.ENV_KINDS[at["env"][c]]
            env = Environment(kind, at["K_e"][c], at["B_e"][c], at["m_e"][c])
            assert env == w.env
            assert at.stable[c] == w.stable


def test_admittance_cells_and_sweeps_over_device_and_delay():
    spec = A.admittance_atlas(
        0.1,
        [1.0, 2.0],
        1e-3,
        20.0,
        0.0,
        [0.05, 0.2],
        [2.0, 20.0],
        family=FAM_GRID,
        delay=(0, 1),
        chunk=5,
    )
    assert spec.names == ("m", "b", "T", "K_p", "K_i", "family", "delay", "m_c", "b_c")
    at = A.run_atlas(spec, serial=True, progress=False).atlas
    assert at["radius"].shape == (1, 2, 1, 1, 1, 1, 2, 2, 2)
    for flat in range(spec.n_cells):
        p = spec.cell(flat)
        iface = AdmittanceInterface(p["m"], p["b"], p["T"], p["K_p"], p["K_i"], p["m_c"], p["b_c"])
        w = worst_termination(iface, FAM_GRID, p["delay"])
        assert at["radius"].flat[flat] == w.radius and at["zeta"].flat[flat] == w.zeta


def test_chunks_cover_the_cells_once_in_c_order():
    spec = small_spec(chunk=5)
    cells = [i for k in range(spec.n_chunks) for i in spec.chunk_cells(k)]
    assert cells == list(range(12)) and spec.n_chunks == 3
    assert spec.cell(4)["k_c"] == 6000.0 and spec.cell(4)["b_c"] == 6.0


# ------------------------------------------------------------ Dask


def test_local_cluster_of_two_workers_equals_serial_and_resumes(
    serial, tmp_path, monkeypatch, lent_cluster
):
    """A serial run interrupted by a failing chunk, resumed on a LocalCluster of 2 workers:
    only the missing chunks run there, and the atlas equals the serial one exactly (bytes).  The
    cluster run_atlas starts is the session's (tests/conftest.py, lent_cluster), started with the
    arguments run_atlas asks for, and run_atlas closes it."""
    spec = small_spec()
    out = tmp_path / "a.npz"
    real = A.compute.cell

    def failing(s, flat):
        if flat == 7:  # chunk 2
            raise RuntimeError("made to fail")
        return real(s, flat)

    monkeypatch.setattr(A.compute, "cell", failing)
    with pytest.raises(A.ChunkFailed, match="chunk 2"):
        A.run_atlas(spec, out, serial=True, progress=False)
    monkeypatch.setattr(A.compute, "cell", real)
    assert A.finished_chunks(spec, out) == {0, 1} and not out.exists()
    r = A.run_atlas(spec, out, n_workers=2, progress=False)
    assert lent_cluster.calls == [CLUSTER_ARGS] and lent_cluster.closed == 1
    assert sorted(r.computed) == [2, 3] and r.skipped == (0, 1)
    _assert_equal(r.atlas, serial.atlas)
    ref = tmp_path / "serial.npz"
    A.save_atlas(ref, serial.atlas)
    assert out.read_bytes() == ref.read_bytes()
    assert not A.parts_dir(out).exists()  # the store is removed once the atlas is saved


def test_scheduler_address_runs_on_an_existing_cluster(serial, dask_cluster):
    r = A.run_atlas(small_spec(), scheduler=dask_cluster.scheduler_address, progress=False)
    _assert_equal(r.atlas, serial.atlas)


def test_missing_dask_says_how_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)
    monkeypatch.setitem(sys.modules, "dask", None)
    with pytest.raises(ImportError, match=r"pip install 'twoport\[atlas\]'"):
        A.run_atlas(small_spec(family=FAM_GRID), progress=False)


def test_the_core_and_a_serial_atlas_never_import_dask():
    code = (
        "import sys, twoport, twoport.cli, twoport.atlas as A\n"
        "from twoport.sampled import TerminationFamily as F\n"
        "s = A.impedance_atlas(0.1, 1, 1e-3, [0, 5e3], [2, 8], F(n_mass=2, n_spring=2, "
        "n_damper=2, refine=False))\n"
        "A.run_atlas(s, serial=True, progress=False)\n"
        "print(sorted(m for m in ('dask', 'distributed') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# ------------------------------------------------------------ resuming, the store


def test_interrupted_run_resumes_without_recomputing(tmp_path, monkeypatch, serial):
    spec = small_spec()
    out = tmp_path / "a.npz"
    real, calls, fail = A.compute.cell, [], {9}

    def counting(s, flat):
        calls.append(flat)
        if flat in fail:
            raise RuntimeError("made to fail")
        return real(s, flat)

    monkeypatch.setattr(A.compute, "cell", counting)
    with pytest.raises(A.ChunkFailed, match=r"chunk 3 failed: RuntimeError: made to fail"):
        A.run_atlas(spec, out, serial=True, progress=False)
    assert calls == list(range(10))
    # a crash mid-write leaves only a temporary file: it is not a finished chunk
    (A.parts_dir(out) / "chunk_000003.npz.x1y2.tmp").write_bytes(b"partial")
    assert A.finished_chunks(spec, out) == {0, 1, 2}
    calls.clear()
    fail.clear()
    r = A.run_atlas(spec, out, serial=True, progress=False)
    assert calls == [9, 10, 11] and r.computed == (3,) and r.skipped == (0, 1, 2)
    _assert_equal(r.atlas, serial.atlas)
    calls.clear()
    again = A.run_atlas(spec, out, serial=True, progress=False)  # finished: nothing to do
    assert calls == [] and again.computed == () and len(again.skipped) == 4


def test_a_store_of_other_parameters_is_refused(tmp_path):
    spec = small_spec(family=FAM_GRID)
    out = tmp_path / "a.npz"
    A.run_atlas(spec, out, serial=True, progress=False)
    other = small_spec(family=FAM_GRID, chunk=4)
    assert other.hash != spec.hash
    with pytest.raises(A.StoreMismatch, match="other parameters"):
        A.run_atlas(other, out, serial=True, progress=False)
    A.ChunkStore(tmp_path / "s", spec)
    with pytest.raises(A.StoreMismatch, match="other parameters"):
        A.ChunkStore(tmp_path / "s", other)


def test_saved_atlas_is_byte_stable_and_checked(tmp_path, serial):
    p1, p2 = tmp_path / "1.npz", tmp_path / "2.npz"
    A.save_atlas(p1, serial.atlas)
    back = A.load_atlas(p1)
    assert back.spec == serial.atlas.spec
    _assert_equal(back, serial.atlas)
    A.save_atlas(p2, back)
    assert p1.read_bytes() == p2.read_bytes()
    with np.load(p1) as f:  # numpy reads it as an ordinary npz
        assert f["radius"].shape == serial.atlas.spec.shape
    tampered = tmp_path / "t.npz"
    arrays = {
        **serial.atlas.data,
        "spec": np.array(serial.atlas.spec.to_json()),
        "hash": np.array("0" * 64),
    }
    np.savez(tampered, **arrays)
    with pytest.raises(ValueError, match="hash"):
        A.load_atlas(tampered)


def test_hash_names_every_parameter():
    base = small_spec()
    variants = [
        small_spec(chunk=4),
        small_spec(family=FAM_GRID),
        small_spec(delay=1),
        small_spec(b_c=(1.0, 6.0, 11.5)),
        small_spec(model="paper"),
    ]
    assert len({base.hash} | {v.hash for v in variants}) == 1 + len(variants)
    assert A.AtlasSpec.from_json(base.to_json()) == base


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"b_c": [0.0, 1.0]}, r"b_c\[0\] must be in \(0, inf\)"),
        ({"k_c": [-1.0]}, r"k_c must be in \[0, inf\)"),
        ({"T": [1e-3, 1e-3]}, "T must not repeat"),
        ({"m": []}, "m must be a number or a non-empty"),
        ({"delay": 2}, "delay must be 0, 1"),
        ({"chunk": 0}, "chunk must be an integer >= 1"),
        ({"family": "default"}, "family must be a TerminationFamily"),
    ],
)
def test_bad_spec_names_the_parameter(kwargs, match):
    args = {"m": 0.1, "b": 1.0, "T": 1e-3, "k_c": [0.0, 1e3], "b_c": [1.0, 2.0], **kwargs}
    with pytest.raises(ValueError, match=match):
        A.impedance_atlas(**args)


def test_progress_bar_counts_chunks_and_time_left():
    s = io.StringIO()
    bar = A.Progress(10, done=2, stream=s)
    for _ in range(8):
        bar.update()
    lines = s.getvalue().splitlines()
    assert (
        lines[0].startswith("atlas [") and "2/10 chunks" in lines[0] and "time left: --" in lines[0]
    )
    assert any("3/10 chunks" in ln and "left" in ln for ln in lines)
    assert lines[-1].endswith("10/10 chunks 100%  done")
    assert len(lines) <= 11  # one line per tenth on a non-terminal


# ------------------------------------------------------------ CLI


ARGS = "atlas impedance --m 0.1 --b 1 --T 0.001 --k-c 0:20000:3 --b-c 2,8 --out {out}"


@pytest.mark.parametrize(
    "change, flag",
    [
        (("--k-c 0:20000:3", "--k-c 0:20000:1"), "--k-c"),
        (("--k-c 0:20000:3", "--k-c 0:20000"), "--k-c"),
        (("--k-c 0:20000:3", "--k-c 9:1:3"), "--k-c"),
        (("--k-c 0:20000:3", "--k-c a,b"), "--k-c"),
        (("--b-c 2,8", "--b-c 0:12:61"), "--b-c"),
        (("--b-c 2,8", "--b-c 2,2"), "--b-c"),
        (("--m 0.1", "--m nan"), "--m"),
        (("--T 0.001", "--T 0"), "--T"),
        (("--b 1", ""), "--b"),
        (("--out {out}", "--out {out} --chunk 0"), "--chunk"),
        (("--out {out}", "--out {out} --delay 2"), "--delay"),
        (("--out {out}", "--out {out} --workers 2 --serial"), "--serial"),
    ],
)
def test_cli_bad_grid_exits_2_with_one_line_naming_it(tmp_path, capsys, change, flag):
    argv = ARGS.replace(*change).format(out=tmp_path / "a.npz")
    assert cli.main(shlex.split(argv)) == 2
    cap = capsys.readouterr()
    assert cap.out == ""
    lines = cap.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and flag in lines[0], cap.err
    assert not list(tmp_path.iterdir())  # nothing written


def test_cli_runs_prints_json_and_refuses_other_parameters(tmp_path):
    out = tmp_path / "a.npz"
    argv = shlex.split(ARGS.format(out=out)) + ["--serial", "--chunk", "4"]
    run = subprocess.run([sys.executable, "-m", "twoport", *argv], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    summary = json.loads(run.stdout)
    assert summary["cells"] == 6 and summary["chunks"] == 2 and summary["computed"] == 2
    assert "2/2 chunks 100%  done" in run.stderr
    at = A.load_atlas(out)
    assert summary["hash"] == at.spec.hash and summary["stable_cells"] == int(at.stable.sum())
    assert at.spec.values("k_c") == (0.0, 10000.0, 20000.0)
    other = [a.replace("2,8", "2,9") for a in argv]
    run = subprocess.run([sys.executable, "-m", "twoport", *other], capture_output=True, text=True)
    assert run.returncode == 2 and run.stdout == ""
    assert len(run.stderr.splitlines()) == 1 and "other parameters" in run.stderr


# ------------------------------------------------------------ the stored atlas and its figure


def _make_atlas_args():
    """The arguments of ``python -m twoport atlas`` in the Makefile's ``atlas`` target."""
    lines = (REPO / "Makefile").read_text().splitlines()
    cmd = [ln for ln in lines if "-m twoport atlas " in ln]
    assert len(cmd) == 1, cmd
    (var,) = [ln.split(":=")[1].strip() for ln in lines if ln.startswith("ATLAS ")]
    argv = shlex.split(cmd[0].split("-m twoport ", 1)[1].replace("$(ATLAS)", var))
    return [a for a in argv if a not in ("--quiet",)]


def test_stored_atlas_is_the_one_make_atlas_makes():
    stored = A.load_atlas(STORED)  # checks the stored hash against the stored parameters
    argv = _make_atlas_args()
    out = argv[argv.index("--out") + 1]
    assert (REPO / out).resolve() == STORED
    plan = cli.run(argv + ["--plan"])
    assert plan["hash"] == stored.spec.hash and plan["to_compute"] == 0
    assert stored.stable.any() and not stored.stable.all()


def test_stored_atlas_is_byte_stable(tmp_path):
    again = tmp_path / "a.npz"
    A.save_atlas(again, A.load_atlas(STORED))
    assert again.read_bytes() == STORED.read_bytes()


def test_stored_atlas_cells_recomputed():
    """Four cells recomputed: the stiffest and softest corners, and the two cells on either side
    of the true boundary at the bound's damping (equal to rounding: the search is deterministic;
    a change of worst_termination's results needs `make atlas`)."""
    at = A.load_atlas(STORED)
    spec = at.spec
    j = int(np.argmin(np.abs(np.array(spec.values("b_c")) - 10.5)))
    col = at.stable[0, 0, 0, 0, 0, :, j]
    edge = int(np.argmin(col)) if not col.all() else len(col) - 1
    cells = {(0, 0), (len(col) - 1, len(spec.values("b_c")) - 1), (edge - 1, j), (edge, j)}
    for i, jj in cells:
        flat = int(np.ravel_multi_index((0, 0, 0, 0, 0, i, jj), spec.shape))
        got = A.cell(spec, flat)
        want = tuple(at[f][(0, 0, 0, 0, 0, i, jj)] for f in A.FIELDS)
        np.testing.assert_allclose(got[:3], want[:3], rtol=1e-9, atol=0)
        assert got[6] == want[6]  # the same environment kind


def test_figure_from_the_stored_atlas(tmp_path, monkeypatch):
    """write_all draws the atlas figure when the atlas is stored beside it; the committed PNG is
    that drawing; its curves are the library's closed forms.

    The ten other figures are left out here (tests/test_figures.py renders them): write_all
    then writes the atlas figure alone."""
    pytest.importorskip("matplotlib")
    import matplotlib.image as mpimg

    from twoport import design, figures, passivity
    from twoport.figures import output

    (tmp_path / "atlas_impedance.npz").write_bytes(STORED.read_bytes())
    monkeypatch.setattr(output, "_all_figures", lambda: [])
    written = figures.write_all(tmp_path)
    assert [p.name for p in written] == ["atlas_impedance.png"]
    new, old = written[-1].read_bytes(), (REPO / "figures" / "atlas_impedance.png").read_bytes()
    if new != old:
        np.testing.assert_array_equal(mpimg.imread(io.BytesIO(new)), mpimg.imread(io.BytesIO(old)))
    at = A.load_atlas(STORED)
    fig = figures.atlas_plot(at, n=40)
    w, h = fig.get_size_inches() * fig.dpi
    assert w == figures.COLUMN_PX  # the book's column: shown at its natural size
    sizes = [px for px, _ in figures.text_sizes_px(fig)]
    assert min(sizes) >= figures.MIN_TEXT_PX  # every label at least the body text's size
    ax = fig.axes[0]
    lines = {ln.get_gid(): ln for ln in ax.get_lines()}
    b_c, k_hi = (np.asarray(a, float) for a in lines["bound_k_c_max"].get_data())
    for bc, k in zip(b_c[::7], k_hi[::7]):
        d = design.design_impedance(0.1, 1.0, 1e-3, bc)
        assert (math.isnan(k) and not d.feasible) or k == pytest.approx(d.k_c_max / 1e3, rel=1e-12)
    B, K = (np.asarray(a, float) for a in lines["colgate_schenkel"].get_data())
    assert K == pytest.approx(
        [passivity.colgate_schenkel_max_stiffness(1.0, 1e-3, x) / 1e3 for x in B]
    )
    assert K[0] == pytest.approx(2.0) and K[-1] == 0.0  # 2 b/T at B = 0, zero at B = b
    best = design.max_stiffness_coupling(0.1, 1.0, 1e-3)
    assert lines["stiffest"].get_data()[1][0] == pytest.approx(best.k_c_max / 1e3)
    assert any(c.get_gid() == "true_boundary" for c in ax.collections)


# ------------------------------------------------------------ the store owns only what it made
# (issue 25): foreign folders and files refused with nothing deleted, checksums, the lock, every
# store error naming the file; interrupts, schedulers, Clients, labelled results (issue 27).


def _partial_store(tmp_path, spec, fail_at=7):
    """A store with the chunks before the one holding cell ``fail_at``, as a crash leaves it."""
    out = tmp_path / "a.npz"
    real = A.compute.cell

    def failing(s, flat):
        if flat == fail_at:
            raise RuntimeError("made to fail")
        return real(s, flat)

    A.compute.cell = failing
    try:
        with pytest.raises(A.ChunkFailed):
            A.run_atlas(spec, out, serial=True, progress=False)
    finally:
        A.compute.cell = real
    return out


def _cli_one_line(argv, code=2, timeout=120):
    run = subprocess.run(
        [sys.executable, "-m", "twoport", *argv], capture_output=True, text=True, timeout=timeout
    )
    assert run.returncode == code, (run.returncode, run.stderr)
    lines = run.stderr.splitlines()
    assert len(lines) == 1, run.stderr
    assert "internal error" not in run.stderr and "Traceback" not in run.stderr
    return run, lines[0]


def test_a_foreign_parts_folder_is_refused_and_left_intact(tmp_path):
    out = tmp_path / "R.npz"
    parts = A.parts_dir(out)
    parts.mkdir()
    (parts / "important.txt").write_text("text\n")
    argv = shlex.split(ARGS.format(out=out)) + ["--serial", "--quiet"]
    _, line = _cli_one_line(argv)
    assert "has no spec.json" in line and "nothing was touched" in line
    assert sorted(p.name for p in parts.iterdir()) == ["important.txt"]  # not even a lock
    assert (parts / "important.txt").read_text() == "text\n" and not out.exists()


def test_a_store_with_a_foreign_file_is_refused_at_the_end_too(tmp_path):
    spec = small_spec(family=FAM_GRID)
    out = _partial_store(tmp_path, spec)
    (A.parts_dir(out) / "notes.txt").write_text("mine")
    with pytest.raises(A.StoreError, match=r"holds files it did not make \(notes.txt\)"):
        A.run_atlas(spec, out, serial=True, progress=False)
    assert (A.parts_dir(out) / "notes.txt").read_text() == "mine"


def test_a_store_whose_spec_was_deleted_is_not_adopted(tmp_path):
    """The issue's case: a b = 1 store without its spec.json rerun with b = 5 must not report
    the b = 1 chunks as the b = 5 atlas."""
    spec1 = small_spec(family=FAM_GRID)
    out = _partial_store(tmp_path, spec1)
    chunks = sorted(p.name for p in A.parts_dir(out).glob("chunk_*.npz"))
    assert chunks == ["chunk_000000.npz", "chunk_000001.npz"]
    (A.parts_dir(out) / "spec.json").unlink()
    spec5 = A.impedance_atlas(
        0.1, 5.0, 1e-3, [0.0, 6000.0, 12000.0, 20000.0], [1.0, 6.0, 11.0], family=FAM_GRID,
        chunk=3,
    )
    with pytest.raises(A.StoreError, match="has no spec.json"):
        A.run_atlas(spec5, out, serial=True, progress=False)
    with pytest.raises(A.StoreError, match="has no spec.json"):
        A.finished_chunks(spec5, out)
    assert sorted(p.name for p in A.parts_dir(out).glob("chunk_*.npz")) == chunks


def test_a_chunk_carries_a_checksum_of_its_contents_and_spec(tmp_path):
    spec = small_spec(family=FAM_GRID)
    out = _partial_store(tmp_path, spec)
    store = A.parts_dir(out)
    path = store / "chunk_000001.npz"
    with np.load(path) as f:
        arrays = {k: f[k] for k in f.files}
    assert set(arrays) == {*A.FIELDS, "checksum"}
    # an oracle of the checksum: SHA-256 over the spec's hash and each field, written here
    import hashlib

    h = hashlib.sha256(spec.hash.encode())
    for name in A.FIELDS:
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{a.dtype.str}:{a.shape}:".encode())
        h.update(a.tobytes())
    assert str(arrays["checksum"]) == h.hexdigest()
    # edited: a value changed, the old checksum kept
    edited = dict(arrays)
    edited["radius"] = arrays["radius"] * 0.5
    np.savez(path, **edited)
    with pytest.raises(A.StoreError, match=r"chunk_000001.npz'.*checksum does not match.*safe"):
        A.run_atlas(spec, out, serial=True, progress=False)
    # the same chunk of a store of other parameters (right shape): its checksum names the spec
    other = small_spec(family=FAM_GRID, b_c=(1.0, 6.0, 12.0))
    assert other.shape == spec.shape and other.hash != spec.hash
    np.savez(path, **arrays)  # the genuine chunk again: accepted
    assert A.finished_chunks(spec, out) == {0, 1}
    s_other = A.ChunkStore(tmp_path / "other", other)
    import shutil

    shutil.copy(path, s_other.path / "chunk_000001.npz")
    with pytest.raises(A.StoreError, match="checksum does not match"):
        s_other.done()


@pytest.mark.parametrize("damage", ["truncated", "empty", "directory", "fields"])
def test_a_damaged_chunk_is_named_and_safe_to_delete(tmp_path, damage):
    spec = small_spec(family=FAM_GRID)
    out = _partial_store(tmp_path, spec)
    path = A.parts_dir(out) / "chunk_000000.npz"
    if damage == "truncated":
        path.write_bytes(path.read_bytes()[:100])
    elif damage == "empty":
        path.write_bytes(b"")
    elif damage == "directory":
        path.unlink()
        path.mkdir()
    else:
        np.savez(path, radius=np.zeros(3))
    with pytest.raises(A.StoreError, match=r"chunk_000000.npz'.*deleting it is safe"):
        A.finished_chunks(spec, out)
    with pytest.raises(A.StoreError, match=r"chunk_000000.npz'.*deleting it is safe"):
        A.run_atlas(spec, out, serial=True, progress=False)
    assert os.path.lexists(path)  # nothing deleted
    path.unlink() if not path.is_dir() else path.rmdir()  # deleting it is safe: it is recomputed
    r = A.run_atlas(spec, out, serial=True, progress=False)
    assert 0 in r.computed


@pytest.mark.parametrize("kind", ["list", "directory", "not json"])
def test_a_bad_spec_json_is_named(tmp_path, kind):
    out = tmp_path / "R.npz"
    parts = A.parts_dir(out)
    parts.mkdir()
    meta = parts / "spec.json"
    if kind == "list":
        meta.write_text("[1, 2]")
    elif kind == "directory":
        meta.mkdir()
    else:
        meta.write_text("{not json")
    argv = shlex.split(ARGS.format(out=out)) + ["--serial", "--quiet"]
    _, line = _cli_one_line(argv)
    assert "spec.json' is not a store's spec" in line and "deleting the folder is safe" in line
    assert meta.exists()


@pytest.mark.parametrize("target", ["dir", "/dev/null"])
def test_out_that_is_not_a_file_is_refused(tmp_path, target):
    out = tmp_path if target == "dir" else Path(target)
    argv = shlex.split(ARGS.format(out=out)) + ["--serial", "--quiet"]
    _, line = _cli_one_line(argv)
    assert f"--out {str(out)!r} is " in line and "nothing was touched" in line


def test_a_read_only_folder_is_named(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        argv = shlex.split(ARGS.format(out=ro / "R.npz")) + ["--serial", "--quiet"]
        _, line = _cli_one_line(argv)
        assert "ro/R.npz.parts" in line
    finally:
        ro.chmod(0o755)


def test_a_second_run_on_the_same_out_is_refused_by_the_lock(tmp_path):
    spec = small_spec(family=FAM_GRID)
    out = tmp_path / "a.npz"
    with A.ChunkStore(A.parts_dir(out), spec, lock=True):  # a first run, in progress
        with pytest.raises(A.StoreBusy, match="another run is computing this atlas"):
            A.run_atlas(spec, out, serial=True, progress=False)
        assert A.finished_chunks(spec, out) == set()  # --plan does not need the lock
    r = A.run_atlas(spec, out, serial=True, progress=False)  # released: it runs
    assert len(r.computed) == spec.n_chunks and not A.parts_dir(out).exists()


def test_two_concurrent_cli_runs_one_computes_the_other_says_so(tmp_path):
    out = tmp_path / "a.npz"
    argv = shlex.split(ARGS.format(out=out)) + ["--serial", "--quiet", "--chunk", "1"]
    first = subprocess.Popen(
        [sys.executable, "-m", "twoport", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True,
    )
    try:
        _wait_for_chunks(A.parts_dir(out), 1, first)
        _, line = _cli_one_line(argv)
        assert "another run is computing this atlas" in line
    finally:
        stdout, stderr = first.communicate(timeout=300)
    assert first.returncode == 0, stderr
    assert json.loads(stdout)["computed"] == 6


def _wait_for_chunks(parts, n, proc, timeout=120.0):
    import time

    t0 = time.monotonic()
    while len(list(parts.glob("chunk_*.npz"))) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() - t0 < timeout
        time.sleep(0.05)


@pytest.mark.parametrize(
    "signame, code, mode",
    [("SIGINT", 130, "--serial"), ("SIGTERM", 143, "--serial"), ("SIGTERM", 143, "--workers=2")],
)
def test_an_interrupted_cli_run_keeps_its_chunks_and_says_how_to_resume(
    tmp_path, signame, code, mode
):
    import signal

    if mode != "--serial":
        pytest.importorskip("distributed")
    out = tmp_path / "a.npz"
    # 24 one-cell chunks: a loaded machine cannot finish them all between the first stored chunk
    # and the signal (with ARGS' 6 cells, two workers sometimes did)
    argv = shlex.split(ARGS.format(out=out).replace("0:20000:3", "0:20000:12")) + [
        mode, "--quiet", "--chunk", "1"
    ]
    proc = subprocess.Popen(
        [sys.executable, "-m", "twoport", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True,
    )
    _wait_for_chunks(A.parts_dir(out), 1, proc)
    proc.send_signal(getattr(signal, signame))
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == code, stderr
    assert stdout == "" and "Traceback" not in stderr
    (line,) = stderr.splitlines()
    stored = len(list(A.parts_dir(out).glob("chunk_*.npz")))
    assert 1 <= stored < 24
    assert line == (
        f"interrupted by {signame}: {stored} of 24 chunks are stored in "
        f"{str(A.parts_dir(out))!r}; run the same command again to resume"
    )
    run = subprocess.run([sys.executable, "-m", "twoport", *argv], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    summary = json.loads(run.stdout)
    assert summary["computed"] == 24 - stored and summary["skipped"] == stored


def test_plan_refuses_an_oversized_grid_from_the_axis_lengths():
    argv = shlex.split(
        "atlas impedance --m 0.1 --b 1 --T 0.001 --k-c 0:1:10000000 --b-c 0.1:1:10000000 "
        "--out x.npz --plan"
    )
    with pytest.raises(cli.UsageError, match=r"1e\+14 cells .* at most 10000000"):
        cli.run(argv)  # from the lengths: building a 1e7 axis alone would take a minute
    argv[argv.index("--b-c") + 1] = "0.1:1:" + "9" * 5000
    with pytest.raises(cli.UsageError, match="cells"):
        cli.run(argv)


def test_a_long_axis_is_checked_like_a_short_one(monkeypatch):
    """The fast check of a long axis (O(1) calls of the domain check) refuses exactly what the
    per-value check refuses, naming the index."""
    fn, unit = A.grid._CHECKS["k_c"]
    calls = []

    def counting(*args):
        calls.append(args)
        return fn(*args)

    monkeypatch.setitem(A.grid._CHECKS, "k_c", (counting, unit))
    good = [0.0] + list(np.geomspace(1e-20, 1e20, 99))
    assert A.axis_values("k_c", good) == tuple(good)
    assert len(calls) <= 5  # the fast path ran
    for i, bad in [(5, 1e-30), (50, -1.0), (99, 1e30), (7, float("nan")), (3, float("inf"))]:
        vals = list(good)
        vals[i] = bad
        with pytest.raises(ValueError, match=rf"k_c\[{i}\] must be in \[0, inf\)"):
            A.axis_values("k_c", vals)
        with pytest.raises(ValueError, match=r"k_c must be in \[0, inf\)"):
            A.axis_values("k_c", [bad])  # the per-value path: the same rule


def test_a_bad_scheduler_address_fails_fast_with_one_line(tmp_path):
    pytest.importorskip("distributed")
    assert A.run.CONNECT_TIMEOUT <= 5  # plus start-up: within 10 s
    out = tmp_path / "a.npz"
    for address in ("tcp://127.0.0.1:1", "tls://127.0.0.1:1", "ucx://127.0.0.1:1", "nonsense"):
        argv = shlex.split(ARGS.format(out=out)) + ["--scheduler", address, "--quiet"]
        run, line = _cli_one_line(argv, timeout=30)
        assert line.startswith(f"error: cannot use the Dask scheduler {address!r}"), line
        assert not list(tmp_path.iterdir())  # the store it made is gone again


def test_a_client_is_accepted_and_left_open(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as client:
        r = A.run_atlas(small_spec(), scheduler=client, progress=False)
        assert client.status == "running"  # the caller's client: not closed
        assert client.submit(lambda: 41 + 1).result() == 42
    _assert_equal(r.atlas, serial.atlas)


def test_the_local_cluster_is_sized_by_dask_cpu_count(monkeypatch):
    distributed = pytest.importorskip("distributed")
    import dask.system

    seen = {}

    class Stop(Exception):
        pass

    def fake_cluster(**kwargs):
        seen.update(kwargs)
        raise Stop

    monkeypatch.setattr(dask.system, "CPU_COUNT", 7)
    monkeypatch.setattr(distributed, "LocalCluster", fake_cluster)
    with pytest.raises(Stop):
        A.run_atlas(small_spec(family=FAM_GRID), progress=False)
    assert seen["n_workers"] == 7 and seen["threads_per_worker"] == 1


def test_to_xarray_labels_the_axes(serial):
    xr = pytest.importorskip("xarray")
    at = serial.atlas
    ds = at.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert tuple(ds["radius"].dims) == at.spec.names
    for n in at.spec.names:
        assert tuple(ds[n].values.tolist()) == at.spec.values(n)
    k, b = at.spec.values("k_c")[2], at.spec.values("b_c")[1]
    cell = ds["radius"].sel(k_c=k, b_c=b).values.item()
    want = worst_termination(ImpedanceInterface(0.1, 1.0, 1e-3, k, b), FAM).radius
    assert cell == want
    assert ds.attrs["hash"] == at.spec.hash
    assert bool(ds["stable"].sel(k_c=k, b_c=b)) == (want < 1)


def test_to_xarray_without_xarray_says_one_line(serial, monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)
    with pytest.raises(ImportError, match=r"^Atlas.to_xarray needs xarray: pip install xarray$"):
        serial.atlas.to_xarray()
