"""Execute the book's changed notebooks in parallel before Sphinx reads them.

Jupyter Book 1 (myst-nb, ``execute_notebooks: cache``) executes each notebook
when Sphinx reads it, one after another.  This extension runs first: on
``env-before-read-docs`` it takes the notebooks Sphinx is about to read, adds
them to the same jupyter-cache project myst-nb uses (``_build/.jupyter_cache``)
and executes those whose cached outputs are missing or stale with
jupyter-cache's ``local-parallel`` executor (one process per core, each in the
notebook's own folder, as myst-nb's local execution).  myst-nb then finds every
notebook in the cache and only merges its outputs, so the semantics of
``execute_notebooks: cache`` are unchanged: the cache is keyed on the code
cells, a notebook whose code did not change is not executed again, and a
failing notebook still fails the build (myst-nb re-executes it itself and
raises, with its traceback, as ``nb_execution_raise_on_error`` asks).
"""
from __future__ import annotations

import logging as std_logging
import time
from pathlib import Path

from sphinx.util import logging

LOGGER = logging.getLogger(__name__)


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
    # jupyter-cache logs each worker's progress to stderr at its logger's level: warnings only.
    quiet = std_logging.getLogger("twoport.parallel_execution")
    quiet.setLevel(std_logging.WARNING)
    executor = load_executor("local-parallel", cache=cache, logger=quiet)
    start = time.perf_counter()
    result = executor.run_and_cache(filter_pks=pks, timeout=cfg.execution_timeout,
                                    allow_errors=cfg.execution_allow_errors)
    failed = len(result.excepted) + len(result.errored)
    ran = len(result.succeeded) + failed
    LOGGER.info(f"parallel execution: {ran} of {len(notebooks)} notebooks executed in "
                f"{time.perf_counter() - start:.1f} s ({failed} failed)")
    # A failed notebook is left out of the cache: myst-nb executes it again while
    # reading it and reports the error with its traceback (and -W fails the build).


def setup(app):
    # After myst-nb's own builder-inited handler has set env.mystnb_config.
    app.connect("env-before-read-docs", _pre_execute, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
