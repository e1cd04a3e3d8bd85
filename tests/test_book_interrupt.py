"""Ctrl-C during a book build ends it (issue 25).

A two-notebook book with the real ``parallel_execution`` extension (``book/_ext``): both notebooks
run in its pool, each writes its kernel's process id and then sleeps.  Once both kernels are up
(so the pool and its workers are running), the build gets SIGINT on its whole process group, as
a terminal's Ctrl-C sends it, or SIGTERM on the main process alone, as ``kill`` sends it: it
must exit non-zero within 10 s and leave no process behind (no worker, no kernel).
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest
import yaml

psutil = pytest.importorskip("psutil")

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "_config.yml").read_text(encoding="utf-8"))
JUPYTER_BOOK = Path(sys.executable).with_name("jupyter-book")

pytestmark = pytest.mark.skipif(
    not JUPYTER_BOOK.exists(), reason="jupyter-book is not installed next to this Python"
)

NAMES = ("one", "two")


def _book(tmp_path: Path) -> Path:
    book = tmp_path / "book"
    book.mkdir()
    ext = CONFIG["sphinx"]["local_extensions"]
    config = {
        "title": "interrupt test",
        "only_build_toc_files": True,
        "execute": {"execute_notebooks": "cache", "timeout": 300},
        "sphinx": {
            "local_extensions": {"parallel_execution": str(ROOT / ext["parallel_execution"])}
        },
    }
    (book / "_config.yml").write_text(yaml.safe_dump(config), encoding="utf-8")
    chapters = "".join(f"  - file: {n}\n" for n in NAMES)
    (book / "_toc.yml").write_text(f"format: jb-book\nroot: intro\nchapters:\n{chapters}")
    (book / "intro.md").write_text("# Intro\n\nA page.\n")
    for name in NAMES:
        nb = nbformat.v4.new_notebook()
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nb.cells = [
            nbformat.v4.new_markdown_cell(f"# {name}"),
            nbformat.v4.new_code_cell(
                "import os, pathlib, time\n"
                f"pathlib.Path({str(tmp_path / (name + '.pid'))!r}).write_text(str(os.getpid()))\n"
                "time.sleep(300)"
            ),
        ]
        nbformat.write(nb, book / f"{name}.ipynb")
    return book


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


@pytest.mark.parametrize("how", ["ctrl-c", "sigterm"])
def test_an_interrupted_build_stops_its_pool_and_exits_non_zero(tmp_path, how):
    book = _book(tmp_path)
    proc = subprocess.Popen(
        [str(JUPYTER_BOOK), "build", str(book), "-W", "-n"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True,
    )
    workers: list[int] = []
    try:
        pid_files = [tmp_path / f"{n}.pid" for n in NAMES]
        deadline = time.monotonic() + 240  # the build's start on a loaded machine
        while not all(p.exists() and p.read_text() for p in pid_files):
            assert proc.poll() is None, proc.stdout.read().decode()[-3000:]
            assert time.monotonic() < deadline, "the notebooks never started"
            time.sleep(0.2)
        kernels = [int(p.read_text()) for p in pid_files]
        workers = [c.pid for c in psutil.Process(proc.pid).children()]
        assert len(workers) == 2 and all(map(_alive, kernels))  # the pool runs both
        if how == "ctrl-c":
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGTERM)
        start = time.monotonic()
        try:
            code = proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            pytest.fail(f"the build did not exit within 10 s of {how}")
        elapsed = time.monotonic() - start
        output = proc.stdout.read().decode()
        assert code != 0, output[-3000:]
        assert "Interrupted" in output, output[-3000:]
        time.sleep(0.5)
        left = [pid for pid in kernels + workers if _alive(pid)]
        assert not left, f"processes left after {how} ({elapsed:.1f} s): {left}"
    finally:  # whatever happened, nothing of this build outlives the test
        with contextlib.suppress(psutil.NoSuchProcess):
            workers += [c.pid for c in psutil.Process(proc.pid).children(recursive=True)]
        for pid in [proc.pid, *workers] + [int(p.read_text()) for p in tmp_path.glob("*.pid")
                                           if p.read_text()]:
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        proc.wait()
