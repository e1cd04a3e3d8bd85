"""Execute the book's changed notebooks in parallel before Sphinx reads them.

Jupyter Book 1 (myst-nb, ``execute_notebooks: cache``) executes each notebook
when Sphinx reads it, one after another.  This extension runs first: on
``env-before-read-docs`` it takes the notebooks Sphinx is about to read, adds
them to the same jupyter-cache project myst-nb uses (``_build/.jupyter_cache``)
and executes those whose cached outputs are missing or stale with
jupyter-cache's local parallel worker (one process per core, each in the
notebook's own folder, as myst-nb's local execution), longest first.  myst-nb then finds every
notebook in the cache and only merges its outputs, so the semantics of
``execute_notebooks: cache`` are unchanged: the cache is keyed on the code
cells, a notebook whose code did not change is not executed again, and a
failing notebook still fails the build (myst-nb re-executes it itself and
raises, with its traceback, as ``nb_execution_raise_on_error`` asks).

The order matters on few cores: jupyter-cache's own ``local-parallel`` executor hands the
notebooks to ``Pool.map`` in pairs, in name order, so the longest chapter could start last.
Here each notebook is one task (``imap_unordered``, ``chunksize=1``), the longest first
(longest-processing-time scheduling), its length read from the cell timings nbclient stored
in the committed notebook (a notebook without them counts as longest: it has never been timed).

Ctrl-C (SIGINT) or SIGTERM while the pool runs stops it: the workers are out of the terminal's
reach, the main process terminates them and the kernels they started, and the build exits
non-zero (issue 25).
"""
from __future__ import annotations

import contextlib
import json
import math
import multiprocessing
import os
import signal
import threading
import time
from datetime import datetime
from pathlib import Path

from sphinx.util import logging

LOGGER = logging.getLogger(__name__)


def stored_seconds(path) -> float:
    """The execution time of a notebook as its stored cell timings say (``inf`` without them).

    The sum over code cells of ``shell.execute_reply - iopub.execute_input``, the timestamps
    nbclient records in each cell's ``metadata.execution``: the kernel's start is left out, which
    is about the same for every notebook.
    """
    total, timed = 0.0, False
    keys = ("iopub.execute_input", "shell.execute_reply")
    for cell in json.loads(Path(path).read_text(encoding="utf-8")).get("cells", []):
        t = cell.get("metadata", {}).get("execution", {})
        if cell.get("cell_type") == "code" and all(k in t for k in keys):
            start, end = (datetime.fromisoformat(t[k].replace("Z", "+00:00")) for k in keys)
            total += (end - start).total_seconds()
            timed = True
    return total if timed else math.inf


def _worker_init():
    """A worker's initializer: a process group of its own, which a terminal's Ctrl-C does not
    reach (nbclient would shut the kernel down and jupyter-cache report the notebook as failed,
    and the worker would take the next one): the main process alone decides, and stops the pool
    and the kernels."""
    os.setpgrp()
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextlib.contextmanager
def _interruptible():
    """SIGINT and SIGTERM raise ``KeyboardInterrupt`` in the main process while the pool runs
    (SIGTERM would otherwise kill the main process alone and leave the workers and their kernels
    running); the previous handlers come back afterwards.  Outside the main thread: nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        raise KeyboardInterrupt(f"signal {signal.Signals(signum).name}")

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def _run_longest_first(cache, records, timeout, allow_errors):
    """Execute and cache ``records`` on a pool of one process per core, the longest first; returns
    the ``(status, uri)`` of each (0 cached, 1 excepted, 2 failed), as jupyter-cache's workers.

    An interrupt (SIGINT, SIGTERM) stops the workers and their kernels and raises
    ``KeyboardInterrupt`` (the build then exits non-zero, "Interrupted!")."""
    from jupyter_cache.executors.basic import ExecutionWorkerLocalMProc, ProcessData

    records = sorted(records, key=lambda r: stored_seconds(r.uri), reverse=True)
    data = [ProcessData(r.pk, r.uri, cache, timeout, allow_errors) for r in records]
    results = []
    with _interruptible():
        pool = multiprocessing.Pool(min(len(data), os.cpu_count() or 1), _worker_init)
        try:
            tasks = pool.imap_unordered(ExecutionWorkerLocalMProc(), data, chunksize=1)
            while len(results) < len(data):
                try:  # a bounded wait: the signal handler runs between two waits at the latest
                    results.append(tasks.next(timeout=0.5))
                except multiprocessing.TimeoutError:
                    continue
        except BaseException:
            _stop(pool)
            raise
        pool.close()
        pool.join()
    return results


def _stop(pool, grace=1.0):
    """Stop ``pool``, its workers and their kernels, a second Ctrl-C notwithstanding.

    A worker survives SIGTERM (nbclient catches it, shuts its kernel down and the worker takes
    the next notebook), so ``Pool.terminate`` alone would wait for it forever: it runs in a thread
    (it stops the worker handler, so that no worker is replaced any more), while this one stops
    every process the main one started: the workers get SIGKILL, their kernels (in sessions of
    their own, out of a terminal's reach) SIGTERM and ``grace`` seconds, then whatever is left
    SIGKILL, until ``terminate`` returns or, if it waits for a lock a killed worker held, for
    ``3 grace`` seconds (the thread is left behind; the pool's exit handler is spent: the
    interpreter exits without it).  SIGINT is ignored meanwhile."""
    import psutil

    def descendants():
        return psutil.Process().children(recursive=True)

    main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
    try:
        everything = descendants()  # the workers and their kernels
        workers = [p for p in everything if p.ppid() == os.getpid()]
        for p in workers:  # at once: a worker would log its kernel's death as a failure
            with contextlib.suppress(psutil.NoSuchProcess):
                p.kill()
        for p in everything:
            if p not in workers:
                with contextlib.suppress(psutil.NoSuchProcess):
                    p.terminate()
        psutil.wait_procs(everything, timeout=grace)
        stopper = threading.Thread(target=pool.terminate, daemon=True)
        stopper.start()
        deadline = time.monotonic() + 3 * grace
        while True:
            stopper.join(0.2)
            left = descendants()  # a worker the handler started before it stopped
            for p in left:
                with contextlib.suppress(psutil.NoSuchProcess):
                    p.kill()
            psutil.wait_procs(left, timeout=grace)
            if not left and (not stopper.is_alive() or time.monotonic() > deadline):
                break
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


def _pre_execute(app, env, docnames):
    cfg = getattr(env, "mystnb_config", None)
    if cfg is None or cfg.execution_mode != "cache" or not docnames:
        return
    paths = [Path(env.doc2path(name)) for name in docnames]
    notebooks = [p for p in paths if p.suffix == ".ipynb"]
    if len(notebooks) < 2:  # nothing to gain: myst-nb executes a single one itself
        return
    from jupyter_cache import get_cache
    from jupyter_cache.executors import load_executor

    cache = get_cache(cfg.execution_cache_path)
    pks = [cache.add_nb_to_project(str(p)).pk for p in notebooks]
    # the executor only selects the records (missing or stale); the workers run them, and log
    # through multiprocessing's logger, which has no handler: only a warning (a notebook that
    # raised) reaches stderr
    executor = load_executor("local-parallel", cache=cache)
    records = executor.get_records(filter_pks=pks, clear_tracebacks=True)
    start = time.perf_counter()
    results = _run_longest_first(cache, records, cfg.execution_timeout,
                                 cfg.execution_allow_errors) if records else []
    ran = len(results)
    failed = sum(1 for status, _ in results if status != 0)
    LOGGER.info(f"parallel execution: {ran} of {len(notebooks)} notebooks executed in "
                f"{time.perf_counter() - start:.1f} s ({failed} failed)")
    # A failed notebook is left out of the cache: myst-nb executes it again while
    # reading it and reports the error with its traceback (and -W fails the build).


def _encrypted_kernels():
    """The build's kernels get CurveZMQ keys from their manager where the kernelspec declares
    support (``transport_encryption = 'auto'``): ipykernel then does not warn, once per
    notebook, that it runs over TCP without encryption (issue 27).  nbclient makes a
    KernelManager per notebook, here and in the forked workers, with no way to configure it
    through jupyter-cache or myst-nb: the trait's default is set instead (a jupyter_client or
    pyzmq without Curve support keeps its own default)."""
    import zmq
    from jupyter_client.manager import KernelManager

    trait = getattr(KernelManager, "transport_encryption", None)
    if trait is not None and zmq.has("curve"):
        trait.default_value = "auto"


def setup(app):
    _encrypted_kernels()
    # After myst-nb's own builder-inited handler has set env.mystnb_config.
    app.connect("env-before-read-docs", _pre_execute, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
