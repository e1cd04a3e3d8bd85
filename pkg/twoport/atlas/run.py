"""Running an atlas: the missing chunks, serially or on Dask, into the store, with progress."""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._optional import require
from .compute import FIELDS, compute_chunk
from .grid import AtlasSpec
from .store import Atlas, ChunkStore, StoreMismatch, load_atlas, parts_dir, save_atlas

__all__ = ["ChunkFailed", "AtlasRun", "Progress", "finished_chunks", "run_atlas"]


class ChunkFailed(RuntimeError):
    """A chunk raised: the run stopped; the chunks finished before it are in the store."""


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


def _dask(spec, todo, sink, scheduler, n_workers):
    require("dask", "twoport.atlas (parallel mode; --serial needs no Dask)", "atlas")
    distributed = require(
        "distributed", "twoport.atlas (parallel mode; --serial needs no Dask)", "atlas"
    )
    cluster = None
    if scheduler is None:
        cluster = distributed.LocalCluster(
            n_workers=n_workers or os.cpu_count() or 1,
            threads_per_worker=1,  # the cells are numpy/scipy bound: one process a core
            processes=True,
            dashboard_address=":0",  # a free port: never a clash with a running cluster
        )
        client = distributed.Client(cluster)
    else:
        client = distributed.Client(scheduler)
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
                for other in futures:
                    other.cancel()
                raise ChunkFailed(f"chunk {i} failed: {type(e).__name__}: {e}") from e
            sink(i, result)
            fut.release()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _check_final(spec, out):
    """The atlas in the final file ``out`` (None if there is none); StoreMismatch if another."""
    if out is None or not Path(out).exists():
        return None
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
    if not (store / "spec.json").exists():
        return set()
    return ChunkStore(store, spec).done()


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
    scheduler : str, optional
        Address of a running Dask scheduler (``'tcp://host:8786'``); its
        workers need this library installed.  Default: an embedded
        ``LocalCluster`` of ``n_workers`` processes (default: the machine's
        cores), one thread each, shut down at the end.
    progress : bool
        Draw :class:`Progress` on ``stream`` (default stderr).

    Raises
    ------
    StoreMismatch
        ``out`` or its store holds an atlas of other parameters.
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

    results = {}
    store = ChunkStore(parts_dir(out), spec) if out is not None else None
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
        if serial:
            _serial(spec, todo, sink)
        else:
            _dask(spec, todo, sink, scheduler, n_workers)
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
