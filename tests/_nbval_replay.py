"""nbval over the book build's executions: each notebook executed once per CI run.

``make test`` checks every notebook in ``book/`` with nbval (``--nbval-lax``, the sanitizers of
tests/sanitize.cfg): nbval executes the notebook in a fresh kernel and compares the outputs of
its checked cells with the committed ones.  The book build executes the same notebooks and
stores each execution in its jupyter-cache (``_build/.jupyter_cache``).  With
``TWOPORT_NBVAL_REPLAY=DIR`` (``.ci/run`` sets it, after building the book from nothing), this
plugin (loaded by ``make test`` with ``-p tests._nbval_replay``; without the variable it does
nothing) gives nbval, in place of a kernel, one that replays the execution stored in the cache at
DIR: each cell's stored outputs come back as the kernel's iopub messages would.  Everything else
is nbval's own: which cells are checked or skipped, the sanitizers, the coalescing of streams,
the comparison and its report, an error output failing its cell.

A notebook fails (each of its cells) when the cache holds no execution matching its code cells
(jupyter-cache's key: the code cells' sources and the kernelspec), or when that execution is
older than a file of the library (``pkg/**.py``, ``pkg/**.json``): jupyter-cache does not
execute a notebook again when only the library changed, so such an execution is not evidence
about the library being tested.
"""

from __future__ import annotations

import datetime
import os
import queue
from pathlib import Path

import pytest

ENV = "TWOPORT_NBVAL_REPLAY"
ROOT = Path(__file__).resolve().parents[1]
LIBRARY = ROOT / "pkg"


class ReplayError(Exception):
    """A notebook has no usable execution in the cache."""


def newest_library_file(library: Path = LIBRARY) -> float:
    """The latest mtime (s since the epoch) of the library's sources (``*.py`` and ``*.json``
    under ``library``; ``__pycache__`` is not a source)."""
    return max(p.stat().st_mtime for pattern in ("*.py", "*.json") for p in library.rglob(pattern))


def stored_execution(nb, path: Path, cache_dir: Path, library: Path = LIBRARY):
    """The code cells of the execution of ``nb`` (read from ``path``) stored in the jupyter-cache
    at ``cache_dir``, in order; ReplayError if there is none, or if it is older than the library."""
    from jupyter_cache import get_cache

    if not (cache_dir / "global.db").is_file():  # get_cache would create an empty cache
        raise ReplayError(f"{ENV}={cache_dir}: no jupyter-cache there (build the book first: "
                          f"make book; or unset {ENV} and nbval executes the notebooks)")
    cache = get_cache(cache_dir)
    try:
        record = cache.match_cache_notebook(nb)
    except KeyError:
        raise ReplayError(f"{path.name}: no execution in {cache_dir} matches its code cells "
                          f"(build the book first: make book; or unset {ENV})") from None
    # jupyter-cache stores naive UTC datetimes
    created = record.created.replace(tzinfo=datetime.timezone.utc).timestamp()
    if created < newest_library_file(library):
        raise ReplayError(f"{path.name}: its execution in {cache_dir} is older than the library "
                          f"(rebuild from nothing: make book-clean; or unset {ENV})")
    return list(cache.get_cache_bundle(record.pk).nb.cells)


def messages(cell, msg_id: str) -> list[dict]:
    """The iopub messages a kernel sends while executing ``cell``, as nbval reads them: one per
    stored output (stream, display_data, execute_result, error), then the idle status."""
    contents = {
        "stream": ("name", "text"),
        "display_data": ("data", "metadata"),
        "execute_result": ("data", "metadata", "execution_count"),
        "error": ("ename", "evalue", "traceback"),
    }
    out = []
    for output in cell.get("outputs", []):
        kind = output["output_type"]
        out.append({"msg_type": kind, "parent_header": {"msg_id": msg_id},
                    "content": {k: output.get(k, {} if k == "metadata" else None)
                                for k in contents[kind]}})
    out.append({"msg_type": "status", "parent_header": {"msg_id": msg_id},
                "content": {"execution_state": "idle"}})
    return out


class ReplayKernel:
    """The part of nbval's RunningKernel that nbval's cells use, replaying stored executions."""

    def __init__(self, cells):
        self.cells = cells
        self.cell_num = None  # set before each cell's test (pytest_runtest_call below)
        self._messages = queue.SimpleQueue()
        self._count = 0

    def is_alive(self):
        return True

    def execute_cell_input(self, source, allow_stdin=None):
        cell = self.cells[self.cell_num]
        if cell.source != source:  # cannot happen for a matching execution: its key is the sources
            raise ReplayError(f"code cell {self.cell_num}: the stored execution ran other code")
        self._count += 1
        msg_id = f"replay-{self._count}"
        for message in messages(cell, msg_id):
            self._messages.put(message)
        return msg_id

    def await_reply(self, msg_id, timeout=None):
        return None

    def await_idle(self, msg_id, timeout=None):
        while True:
            msg = self._messages.get_nowait()
            if msg["msg_type"] == "status" and msg["content"]["execution_state"] == "idle":
                return

    def get_message(self, stream, timeout=None):
        return self._messages.get_nowait()  # queue.Empty as the real kernel's timeout

    def interrupt(self):
        pass

    def stop(self):
        pass


def _replay_file_class():
    from nbval.plugin import IPyNbFile

    class ReplayNbFile(IPyNbFile):
        """nbval's notebook collector, with the replaying kernel in place of a real one."""

        def setup(self):
            cache_dir = Path(os.environ[ENV])
            if not cache_dir.is_absolute():
                cache_dir = Path(self.config.invocation_params.dir) / cache_dir
            self.kernel = ReplayKernel(stored_execution(self.nb, self.path, cache_dir))
            self.setup_sanitize_files()

    return IPyNbFile, ReplayNbFile


def pytest_report_header(config):
    if os.environ.get(ENV):
        return (f"notebooks: nbval compares the executions the book build stored in "
                f"{os.environ[ENV]} ({ENV}), executing none")
    return None


@pytest.hookimpl(wrapper=True)
def pytest_collect_file(file_path, parent):
    collected = yield
    if not os.environ.get(ENV):
        return collected
    nbfile, replay = _replay_file_class()
    return [replay.from_parent(parent, path=file_path) if type(c) is nbfile else c
            for c in collected]


@pytest.hookimpl(tryfirst=True)
def pytest_runtest_call(item):
    kernel = getattr(item.parent, "kernel", None)
    if isinstance(kernel, ReplayKernel):
        kernel.cell_num = item.cell_num
