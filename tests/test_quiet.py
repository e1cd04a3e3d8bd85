"""Quiet runs: nothing on stderr that the user did not cause.

The book's kernels (book/_ext/parallel_execution.py) get CurveZMQ keys from their manager, so
ipykernel does not warn once per notebook that TCP is unencrypted (the same execution without
them, the control, does warn); a toy run, a headless window and a notebook session exit without an
"Exception ignored" from pymunk's ffi.gc finalisers or anything else.
"""

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
WARNING = "Kernel is running over TCP without encryption"

_EXECUTE = """
import sys
sys.path.insert(0, {ext!r})
import nbformat
from jupyter_cache.executors.utils import single_nb_execution
if {book}:
    import parallel_execution
    parallel_execution._encrypted_kernels()
nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("print(6 * 7)")])
result = single_nb_execution(nb, cwd={cwd!r}, timeout=60, allow_errors=False)
assert result.err is None, result.err
print(nb.cells[0].outputs[0]["text"].strip())
"""


@pytest.mark.parametrize("book", [True, False], ids=["book", "control-unencrypted"])
def test_the_books_kernels_do_not_warn_about_tcp(book, tmp_path):
    code = _EXECUTE.format(ext=str(ROOT / "book" / "_ext"), book=book, cwd=str(tmp_path))
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, timeout=300
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "42"
    assert (WARNING in r.stderr) is (not book), r.stderr
    if book:
        assert r.stderr == ""
        assert list(tmp_path.iterdir()) == []  # nothing left in the notebook's folder


RUNS = {
    "toy.run": """
        from twoport import toy
        toy.run(toy.push_scenario())
    """,
    "engines-alive-at-exit": """
        from twoport import toy
        import twoport.toy.scene as scene
        scene._walls_space()
        ENGINES = [toy.Engine(toy.Scenario(hand=((0.0, -0.02, 0.0),))) for _ in range(3)]
        SESSION = toy.ToySession()
    """,
    "window": """
        from twoport.toy.replay import main
        main(["--frames", "30"])
    """,
}


@pytest.mark.parametrize("name", RUNS)
def test_a_toy_run_exits_with_nothing_on_stderr(name, tmp_path):
    pytest.importorskip("pymunk")
    if name == "window":
        pytest.importorskip("pygame")
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy", MPLBACKEND="Agg")
    r = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(RUNS[name])],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=300,
    )
    assert (r.returncode, r.stderr) == (0, "")
