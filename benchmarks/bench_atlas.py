"""Benchmark: one atlas map, serial against a Dask LocalCluster, on this machine.

The map: the impedance display at the documented defaults (m = 0.1 kg,
b = 1 N s/m, T = 1 ms), k_c on 12 values in [0, 20000] N/m, b_c on 8 values
in [1, 12] N s/m (96 cells, chunks of 8), the default termination family.
Three ways, each timed REPEATS times (min and median, ``time.perf_counter``):

* serial: ``run_atlas(spec, serial=True)`` (no Dask);
* LocalCluster, cold: ``run_atlas(spec, n_workers=N)``, which starts and stops
  its own cluster (what the CLI does): the cluster's start-up is included;
* LocalCluster, warm: the chunks on an already running LocalCluster of N
  workers (``scheduler=ADDRESS``): the parallel work alone.

N is the machine's cores (``os.cpu_count()``).  The ratio serial/parallel is
the speed-up; on a shared machine the other jobs' load is printed with it.
Run with ``make benchmarks`` or ``.venv/bin/python benchmarks/bench_atlas.py``.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time

import numpy as np

from twoport import atlas as A

REPEATS = 3


def timed(fn, repeats=REPEATS):
    times = []
    result = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), statistics.median(times), result


def main() -> int:
    import distributed

    spec = A.impedance_atlas(
        0.1, 1.0, 1e-3, np.linspace(0.0, 20000.0, 12), np.linspace(1.0, 12.0, 8), chunk=8
    )
    n = os.cpu_count() or 1
    print(
        f"python {platform.python_version()}, {n} cores, load average before "
        f"{os.getloadavg()[0]:.2f}"
    )
    print(f"map: {spec.n_cells} cells in {spec.n_chunks} chunks of {spec.chunk}")
    rows = []
    s_min, s_med, ref = timed(lambda: A.run_atlas(spec, serial=True, progress=False))
    rows.append(("serial (no Dask)", s_min, s_med))
    c_min, c_med, cold = timed(lambda: A.run_atlas(spec, n_workers=n, progress=False))
    rows.append((f"LocalCluster, {n} workers, cold (start-up included)", c_min, c_med))
    with distributed.LocalCluster(
        n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster:
        addr = cluster.scheduler_address
        A.run_atlas(spec, scheduler=addr, progress=False)  # import twoport on the workers
        w_min, w_med, warm = timed(lambda: A.run_atlas(spec, scheduler=addr, progress=False))
    rows.append((f"LocalCluster, {n} workers, warm", w_min, w_med))
    same = all(np.array_equal(ref.atlas[f], r.atlas[f]) for r in (cold, warm) for f in A.FIELDS)
    print(f"load average after {os.getloadavg()[0]:.2f}; parallel results equal serial: {same}")
    print(f"{'run':52s} {'min (s)':>8s} {'median (s)':>11s} {'serial/this (min)':>18s}")
    for name, t_min, t_med in rows:
        print(f"{name:52s} {t_min:8.2f} {t_med:11.2f} {s_min / t_min:18.2f}")
    print(f"per cell, serial: {1e3 * s_min / spec.n_cells:.0f} ms")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
