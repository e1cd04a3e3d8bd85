"""Running an atlas: the missing chunks, serially or on Dask, into the store, with progress."""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import stat
import sys
import threading
import time
from dataclasses import dataclass

import numpy as np

from .._optional import require
from .compute import FIELDS, compute_chunk
from .grid import AtlasSpec
from .store import (
    Atlas,
    ChunkStore,
    StoreError,
    StoreMismatch,
    load_atlas,
    parts_dir,
    save_atlas,
)

__all__ = [
    "ChunkFailed",
    "Interrupted",
    "SchedulerError",
    "AtlasRun",
    "Progress",
    "finished_chunks",
    "run_atlas",
]

#: Seconds to wait for a ``scheduler`` address to answer before giving up.
CONNECT_TIMEOUT = 3.0


class ChunkFailed(RuntimeError):
    """A chunk raised: the run stopped; the chunks finished before it are in the store."""


class SchedulerError(ValueError):
    """The Dask scheduler given cannot be used (bad address, nobody answering in time)."""


class Interrupted(Exception):
    """The run was stopped by SIGINT (Ctrl-C) or SIGTERM; the finished chunks are kept.

    ``signal`` is the signal's name, ``exit_code`` the shell's convention (130, 143),
    ``stored`` and ``total`` the chunks in the store and in the atlas.
    """

    def __init__(self, signame: str, stored: int, total: int, store):
        self.signal, self.stored, self.total, self.store = signame, stored, total, store
        self.exit_code = 128 + (signal.SIGTERM if signame == "SIGTERM" else signal.SIGINT)
        where = f" in {str(store)!r}" if store is not None else " (in memory: nothing kept)"
        resume = "; run the same command again to resume" if store is not None else ""
        super().__init__(
            f"interrupted by {signame}: {stored} of {total} chunks are stored{where}{resume}"
        )


class _Terminated(BaseException):
    """SIGTERM turned into an exception in the main thread (so that ``finally`` blocks run)."""


@contextlib.contextmanager
def _sigterm_raises():
    """Within the block, SIGTERM raises :class:`_Terminated` (main thread only; restored)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise _Terminated()

    try:
        old = signal.signal(signal.SIGTERM, handler)
    except (ValueError, OSError):  # not allowed here (an embedded interpreter)
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


@dataclass(frozen=True)
class AtlasRun:
    """The result of :func:`run_atlas`."""

    atlas: Atlas  # the complete atlas
    computed: tuple  # indices of the chunks computed by this run, in the order they finished
    skipped: tuple  # indices of the chunks found finished in the store (or in the final file)
    seconds: float  # wall-clock time of the run


def _clock(seconds):
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else (f"{m}m{s:02d}s" if m else f"{s}s")


class Progress:
    """A plain-text progress bar on ``stream``: chunks done/total, percent, time left.

    On a terminal it redraws one line (carriage return); otherwise (a log
    file, CI) it prints a line at each tenth of the work, so a log stays short.
    Time left extrapolates the chunks computed in this run (skipped chunks
    cost nothing).
    """

    def __init__(self, total: int, done: int = 0, stream=None, width: int = 30):
        self.total, self.done, self.width = total, done, width
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start, self.start_done, self._last_tenth = time.monotonic(), done, -1
        self._draw()

    def _line(self):
        frac = self.done / self.total if self.total else 1.0
        bar = "#" * int(frac * self.width)
        ran = self.done - self.start_done
        if self.done >= self.total:
            left = "done"
        elif ran:
            left = _clock((time.monotonic() - self.start) / ran * (self.total - self.done))
            left += " left"
        else:
            left = "time left: --"
        return (
            f"atlas [{bar:<{self.width}}] {self.done}/{self.total} chunks "
            f"{100 * frac:3.0f}%  {left}"
        )

    def _draw(self):
        if self.tty:
            end = "\n" if self.done >= self.total else ""
            self.stream.write("\r" + self._line() + end)
        else:
            tenth = int(10 * self.done / self.total) if self.total else 10
            if tenth == self._last_tenth:
                return
            self._last_tenth = tenth
            self.stream.write(self._line() + "\n")
        self.stream.flush()

    def update(self, n: int = 1):
        """``n`` more chunks done."""
        self.done += n
        self._draw()


def _serial(spec, todo, sink):
    for i in todo:
        try:
            result = compute_chunk(spec, i)
        except Exception as e:
            raise ChunkFailed(f"chunk {i} failed: {type(e).__name__}: {e}") from e
        sink(i, result)


def _connect(distributed, scheduler):
    """A Client for ``scheduler`` (an address), or SchedulerError within CONNECT_TIMEOUT."""
    if not isinstance(scheduler, str) or not scheduler.strip():
        raise SchedulerError(
            "scheduler must be a dask.distributed.Client or an address such as "
            f"'tcp://host:8786', got {scheduler!r}"
        )
    try:
        return distributed.Client(scheduler, timeout=CONNECT_TIMEOUT)
    except Exception as e:  # OSError, TimeoutError, ValueError of an unknown scheme, ...
        why = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise SchedulerError(
            f"cannot use the Dask scheduler {scheduler!r}: {why} (gave up after at most "
            f"{CONNECT_TIMEOUT:g} s)"
        ) from None


def _dask(spec, todo, sink, scheduler, n_workers):
    require("dask", "twoport.atlas (parallel mode; --serial needs no Dask)", "atlas")
    distributed = require(
        "distributed", "twoport.atlas (parallel mode; --serial needs no Dask)", "atlas"
    )
    cluster, own = None, True
    if isinstance(scheduler, distributed.Client):
        client, own = scheduler, False  # the caller's: used, never closed
    elif scheduler is None:
        from dask.system import CPU_COUNT  # the container's CPU limit, not os.cpu_count()

        cluster = distributed.LocalCluster(
            n_workers=n_workers or CPU_COUNT or 1,
            threads_per_worker=1,  # the cells are numpy/scipy bound: one process a core
            processes=True,
            dashboard_address=":0",  # a free port: never a clash with a running cluster
            silence_logs=logging.ERROR,  # no worker warnings (cancelled tasks on Ctrl-C)
        )
        client = distributed.Client(cluster)
    else:
        client = _connect(distributed, scheduler)
    futures = {}
    try:
        futures = {
            client.submit(compute_chunk, spec, i, key=f"twoport-atlas-{spec.hash[:16]}-{i}"): i
            for i in todo
        }
        for fut in distributed.as_completed(futures):
            i = futures[fut]
            try:
                result = fut.result()
            except Exception as e:
                raise ChunkFailed(f"chunk {i} failed: {type(e).__name__}: {e}") from e
            sink(i, result)
            fut.release()
    finally:
        for other in futures:
            with contextlib.suppress(Exception):
                other.cancel()
        if own:
            client.close()
        if cluster is not None:
            cluster.close()


def _check_final(spec, out):
    """The atlas in the final file ``out`` (None if there is none); StoreMismatch if another,
    StoreError if ``out`` is not a regular file."""
    if out is None or not os.path.lexists(out):
        return None
    try:
        mode = os.stat(out).st_mode
    except OSError as e:
        raise StoreError(f"--out {str(out)!r} cannot be read: {e.strerror}") from None
    if not stat.S_ISREG(mode):
        kind = "a directory" if stat.S_ISDIR(mode) else "not a regular file"
        raise StoreError(
            f"--out {str(out)!r} is {kind}: the atlas is written to a file (FILE.npz); nothing "
            "was touched"
        )
    atlas = load_atlas(out)
    if atlas.spec.hash != spec.hash:
        raise StoreMismatch(
            f"{str(out)!r} holds an atlas of other parameters (hash "
            f"{atlas.spec.hash[:12]}, these are {spec.hash[:12]}): "
            "choose another output or delete it"
        )
    return atlas


def finished_chunks(spec: AtlasSpec, out) -> set:
    """The chunks of ``spec`` already on disk for the output ``out`` (the final file or its store),
    without writing anything; StoreMismatch if either holds another atlas."""
    if _check_final(spec, out) is not None:
        return set(range(spec.n_chunks))
    store = parts_dir(out)
    if not os.path.lexists(store):
        return set()
    return ChunkStore(store, spec).done()  # refuses a folder that is not this atlas's store


def run_atlas(
    spec: AtlasSpec,
    out=None,
    *,
    serial: bool = False,
    scheduler: str | None = None,
    n_workers: int | None = None,
    progress: bool = True,
    stream=None,
) -> AtlasRun:
    """Compute the atlas ``spec``: every chunk not already on disk, then the final file.

    Parameters
    ----------
    spec : AtlasSpec
        From :func:`impedance_atlas` or :func:`admittance_atlas`.
    out : path-like, optional
        The final ``.npz`` (:func:`save_atlas`); the chunks go to its store
        ``<out>.parts/`` as they finish, and the store is deleted once the
        final file is written.  An ``out`` that already holds this atlas is
        returned without computing anything.  ``None``: in memory only
        (nothing resumable).
    serial : bool
        Compute in this process, without Dask (small maps, tests).
    scheduler : str or dask.distributed.Client, optional
        Address of a running Dask scheduler (``'tcp://host:8786'``; one that
        does not answer within :data:`CONNECT_TIMEOUT` s raises
        :class:`SchedulerError`), or a ``Client`` you made (used, not closed);
        the workers need this library installed.  Default: an embedded
        ``LocalCluster`` of ``n_workers`` processes (default:
        ``dask.system.CPU_COUNT``, which honours a container's CPU limit), one
        thread each, shut down at the end.
    progress : bool
        Draw :class:`Progress` on ``stream`` (default stderr).

    Raises
    ------
    StoreMismatch
        ``out`` or its store holds an atlas of other parameters.
    StoreError
        ``out`` or its store is not this library's (a folder with foreign files or no
        spec, a damaged chunk, a directory as ``out``, ...): the message names the file and
        says whether deleting it is safe; nothing is deleted.
    StoreBusy
        Another run holds the store's lock.
    Interrupted
        SIGINT (Ctrl-C) or SIGTERM: the chunks finished so far are kept in the store, the
        same call resumes.
    SchedulerError
        ``scheduler`` cannot be used.
    ChunkFailed
        A chunk raised; the chunks finished before are kept, a rerun resumes.
    ImportError
        Parallel mode without Dask: ``pip install 'twoport[atlas]'``.
    """
    if not isinstance(spec, AtlasSpec):
        raise ValueError(f"spec must be an AtlasSpec, got {type(spec).__name__}")
    if serial and scheduler is not None:
        raise ValueError("serial=True and a scheduler exclude each other")
    if n_workers is not None and (
        isinstance(n_workers, bool) or not isinstance(n_workers, int) or n_workers < 1
    ):
        raise ValueError(f"n_workers must be an integer >= 1, got {n_workers!r}")
    t0 = time.monotonic()
    all_chunks = tuple(range(spec.n_chunks))
    atlas = _check_final(spec, out)
    if atlas is not None:
        return AtlasRun(atlas, (), all_chunks, time.monotonic() - t0)

    results: dict[int, dict[str, np.ndarray]] = {}  # chunk index -> its arrays (FIELDS)
    store = ChunkStore(parts_dir(out), spec, lock=True) if out is not None else None
    try:
        return _run(spec, out, serial, scheduler, n_workers, progress, stream, store, results, t0)
    except BaseException:
        # a run that failed before storing anything (a bad scheduler, no Dask) leaves no folder
        if store is not None and store.created and os.path.isdir(store.path):
            if not any(store.path.glob("chunk_*.npz")):
                store.remove()
        raise
    finally:
        if store is not None:
            store.close()


def _run(spec, out, serial, scheduler, n_workers, progress, stream, store, results, t0):
    all_chunks = tuple(range(spec.n_chunks))
    done = store.done() if store is not None else set()
    todo = [i for i in all_chunks if i not in done]
    bar = Progress(spec.n_chunks, len(done), stream) if progress else None
    computed = []

    def sink(i, arrays):
        if store is not None:
            store.write(i, arrays)
        else:
            results[i] = arrays
        computed.append(i)
        if bar is not None:
            bar.update()

    if todo:
        try:
            with _sigterm_raises():
                if serial:
                    _serial(spec, todo, sink)
                else:
                    _dask(spec, todo, sink, scheduler, n_workers)
        except (KeyboardInterrupt, _Terminated) as e:
            if bar is not None and bar.tty:
                bar.stream.write("\n")
            name = "SIGTERM" if isinstance(e, _Terminated) else "SIGINT"
            stored = len(done) + len(computed) if store is not None else 0
            raise Interrupted(
                name, stored, spec.n_chunks, store.path if store is not None else None
            ) from None
    if store is not None:
        atlas = store.assemble()
        save_atlas(out, atlas)
        store.remove()
    else:
        data = {
            f: np.concatenate([results[i][f] for i in all_chunks]).reshape(spec.shape)
            for f in FIELDS
        }
        atlas = Atlas(spec, data)
    return AtlasRun(atlas, tuple(computed), tuple(sorted(done)), time.monotonic() - t0)
