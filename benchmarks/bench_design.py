"""Benchmark: the design procedures and the CLI, in-process.

Times ``design_impedance`` (with ``b_c``), ``max_stiffness_coupling`` and
``twoport.cli.main([...])`` (stdout captured), plus, for information,
``design_admittance``, ``check_impedance`` and ``check_admittance``, at the
documented defaults.  Best of N repeats with ``time.perf_counter``.
Target: under 50 ms each for the first three.
Run with ``make benchmarks`` or ``.venv/bin/python benchmarks/bench_design.py``.
"""

from __future__ import annotations

import contextlib
import io
import math
import platform
import sys
import time

import numpy as np

import twoport as tp
from twoport import cli

TARGET_MS = 50.0
REPEATS = 20


def best_of(fn, repeats=REPEATS):
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def run_cli(argv):
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = cli.main(argv)
    assert rc == 0, buf.getvalue()
    return buf.getvalue()


def main() -> int:
    m, b, T = (tp.defaults.IMPEDANCE[k] for k in ("m", "b", "T"))
    K_p, K_i = tp.defaults.ADMITTANCE["K_p"], tp.defaults.ADMITTANCE["K_i"]
    dev = ["--m", repr(m), "--b", repr(b), "--T", repr(T)]
    stiff = tp.max_stiffness_coupling(m, b, T)
    cases = [
        ("design_impedance(m, b, T, b_c=9.5)", lambda: tp.design_impedance(m, b, T, 9.5), True),
        ("max_stiffness_coupling(m, b, T)", lambda: tp.max_stiffness_coupling(m, b, T), True),
        (
            "cli.main design impedance --b-c 9.5",
            lambda: run_cli(["design", "impedance", *dev, "--b-c", "9.5"]),
            True,
        ),
        ("cli.main design impedance", lambda: run_cli(["design", "impedance", *dev]), True),
        (
            "design_admittance(..., m_c=inf)",
            lambda: tp.design_admittance(m, b, T, K_p, K_i, math.inf),
            False,
        ),
        (
            "check_impedance(0.9 k_c*, b_c*)",
            lambda: tp.check_impedance(m, b, T, 0.9 * stiff.k_c_max, stiff.b_c),
            False,
        ),
        (
            "check_admittance(b_c = 4000)",
            lambda: tp.check_admittance(m, b, T, K_p, K_i, math.inf, 4000.0),
            False,
        ),
    ]
    print(f"Design procedures and CLI (in-process), best of {REPEATS} runs")
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")
    print(f"{'call':40s} {'time [ms]':>10s}  target")
    all_ok = True
    for name, fn, targeted in cases:
        fn()  # warm-up (imports, caches)
        t = 1e3 * best_of(fn)
        if targeted:
            ok = t < TARGET_MS
            all_ok &= ok
            status = f"< {TARGET_MS:g} ms {'met' if ok else 'MISSED'}"
        else:
            status = "(information)"
        print(f"{name:40s} {t:10.2f}  {status}")
    print(f"all targets met: {'yes' if all_ok else 'NO'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
