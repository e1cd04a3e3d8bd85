"""Fixtures shared by several test files, each made once per test run.

Under pytest-xdist (``make test``: ``-n auto --dist loadfile``) each worker is a process of its
own, so a session-scoped fixture would be made once per worker.  :func:`once_per_run` makes its
result once for the whole run: the first worker that asks makes it, under a lock, in the run's
temporary folder that every worker shares; the others read it from there.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
COMMITTED_FIGURES = ROOT / "figures"
OLD = 1_000_000_000  # an mtime in 2001: any rewrite moves it to now


def run_folder(tmp_path_factory) -> Path:
    """The temporary folder of this run: under xdist the parent of the workers' own folders
    (shared by them, a new one each run), else pytest's base folder."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@contextlib.contextmanager
def once_per_run(tmp_path_factory, name):
    """``with once_per_run(f, name) as (folder, make):`` the folder ``name`` of the run's shared
    temporary folder, and ``make``: True for the one caller that is to fill it (the others wait
    on the lock until it has, then find ``make`` False).  The folder counts as made when the
    block exits without an exception."""
    root = run_folder(tmp_path_factory)
    folder, done = root / name, root / f"{name}.done"
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        make = not done.exists()
        if make:
            shutil.rmtree(folder, ignore_errors=True)
            folder.mkdir()
        yield folder, make
        if make:
            done.touch()


@pytest.fixture(scope="session")
def figure_render(tmp_path_factory):
    """Every figure rendered once per run (tests/test_figures.py and tests/test_toy_figures.py
    share it), by ``python -m twoport figures --out DIR`` in a process of its own, over a copy of
    the committed files whose mtimes are set to 2001 and one of which is stale (other bytes).

    Returns ``(DIR, the process, the stale file)``; the process as a CompletedProcess (its
    ``returncode``, ``stdout`` and ``stderr``).
    """
    # every committed image but the atlas's (write_all draws it only beside its .npz:
    # tests/test_atlas.py renders it)
    names = sorted(p.name for p in COMMITTED_FIGURES.iterdir()
                   if p.suffix in (".png", ".gif") and not p.name.startswith("atlas_"))
    stale_name = "fig4_spring_damper_coupling.png"
    with once_per_run(tmp_path_factory, "figure-render") as (folder, make):
        out, result = folder / "figs", folder / "process.json"
        if make:
            out.mkdir()
            for name in names:
                shutil.copy(COMMITTED_FIGURES / name, out / name)
                os.utime(out / name, (OLD, OLD))
            (out / stale_name).write_bytes(b"not a figure")
            os.utime(out / stale_name, (OLD, OLD))
            p = subprocess.run(
                [sys.executable, "-m", "twoport", "figures", "--out", str(out)],
                capture_output=True,
                text=True,
                timeout=300,
                env=dict(os.environ, MPLBACKEND="Agg"),
            )
            result.write_text(json.dumps([p.returncode, p.stdout, p.stderr]), encoding="utf-8")
        returncode, stdout, stderr = json.loads(result.read_text(encoding="utf-8"))
    p = subprocess.CompletedProcess(["python", "-m", "twoport", "figures"], returncode, stdout,
                                    stderr)
    return out, p, out / stale_name



#: The LocalCluster ``twoport.atlas.run_atlas(..., n_workers=2)`` starts (twoport.atlas.run): two
#: worker processes of one thread each, the dashboard on a free port.
CLUSTER_ARGS = {
    "n_workers": 2,
    "threads_per_worker": 1,
    "processes": True,
    "dashboard_address": ":0",
    "silence_logs": logging.ERROR,
}


@pytest.fixture(scope="session")
def dask_cluster():
    """One dask LocalCluster of :data:`CLUSTER_ARGS` for the whole session (under xdist: per
    worker, and with ``--dist loadfile`` the cluster tests are all in tests/test_atlas.py):
    starting one costs two worker processes, each importing numpy, scipy and twoport."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(**CLUSTER_ARGS) as cluster:
        yield cluster


class LentCluster:
    """What :func:`lent_cluster` recorded: the arguments of each ``LocalCluster(...)`` call and
    the number of ``close()`` calls of the cluster it lent."""

    def __init__(self):
        self.calls, self.closed = [], 0


@pytest.fixture
def lent_cluster(dask_cluster, monkeypatch):
    """The session's cluster lent to code that starts its own (``run_atlas`` without a
    scheduler): ``distributed.LocalCluster(**kwargs)`` checks ``kwargs`` against LocalCluster's
    signature, records them and returns :func:`dask_cluster`, whose ``close()`` is recorded
    instead of done until the test ends.  A test then asserts the arguments are
    :data:`CLUSTER_ARGS` (the cluster that did the work is the cluster asked for) and that the
    cluster was closed."""
    import inspect

    import distributed

    lent, signature = LentCluster(), inspect.signature(distributed.LocalCluster)

    def local_cluster(*args, **kwargs):
        signature.bind(*args, **kwargs)  # TypeError for an argument LocalCluster does not take
        lent.calls.append(dict(kwargs) if not args else (args, kwargs))
        return dask_cluster

    def close(*args, **kwargs):
        lent.closed += 1

    monkeypatch.setattr(distributed, "LocalCluster", local_cluster)
    monkeypatch.setattr(dask_cluster, "close", close)
    return lent
