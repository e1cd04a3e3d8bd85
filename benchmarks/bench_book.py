"""Time the book's build and the test suite, as a maintainer runs them.

    .venv/bin/python benchmarks/bench_book.py [--runs N] [--skip-test] [--skip-browser]

(or ``make benchmarks-book``).  With the environment already in ``.venv``, it
times, N times each (default 1), in this order:

* ``make book-clean``: ``_build`` removed, figures regenerated, every notebook
  executed, the whole book written (the targets: under 90 s on 2 cores);
* ``make book`` right after it: a no-change rebuild (target: under 10 s);
* ``make book`` once more (the steady no-change case);
* ``make test`` (target: under 3 minutes);
* the browser checks alone (``pytest tests/test_browser.py``, on the built book).

It prints one line per step (best and worst of the runs, seconds) and the
notebook execution times that the clean build reported.  It removes and
rebuilds ``_build``: do not run it while you read the built book.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGETS = {"make book-clean": 90.0, "make book (no change)": 10.0, "make test": 180.0}


def timed(cmd, env=None):
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.stderr.write(proc.stdout[-3000:] + proc.stderr[-3000:])
        raise SystemExit(f"{' '.join(cmd)} failed (exit {proc.returncode})")
    return dt, proc.stdout + proc.stderr


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1, help="repetitions of each step (default 1)")
    ap.add_argument("--skip-test", action="store_true", help="do not time make test")
    ap.add_argument("--skip-browser", action="store_true", help="do not time the browser checks")
    args = ap.parse_args(argv)
    if args.runs < 1:
        ap.error(f"--runs must be >= 1, got {args.runs}")
    if not (ROOT / ".venv" / ".installed").exists():
        raise SystemExit(
            "no .venv: run `make test` or `make book` once first (the install is not timed)"
        )

    times = {}
    executions = {}
    for _ in range(args.runs):
        dt, log = timed(["make", "book-clean"])
        times.setdefault("make book-clean", []).append(dt)
        for name, secs in re.findall(
            r"book/(\w+)\.ipynb: Executed notebook in ([0-9.]+) seconds", log
        ):
            executions.setdefault(name, []).append(float(secs))
        dt, log = timed(["make", "book"])
        times.setdefault("make book (no change)", []).append(dt)
        changed = re.search(r"updating environment: \S*\s*(\d+) added, (\d+) changed", log)
        times.setdefault("  pages re-read by it", []).append(
            float(changed.group(2)) if changed else 0.0
        )
        dt, _ = timed(["make", "book"])
        times.setdefault("make book (no change, again)", []).append(dt)
        if not args.skip_browser:
            env = dict(os.environ, TWOPORT_REQUIRE_BOOK="1")
            dt, _ = timed(
                [
                    str(ROOT / ".venv/bin/python"),
                    "-m",
                    "pytest",
                    "-q",
                    "-p",
                    "no:xdist",
                    "tests/test_browser.py",
                ],
                env=env,
            )
            times.setdefault("browser checks (all pages)", []).append(dt)
        if not args.skip_test:
            dt, _ = timed(["make", "test"])
            times.setdefault("make test", []).append(dt)

    print(f"{'step':34s} {'best (s)':>9s} {'worst (s)':>9s} {'target':>8s}")
    for step, values in times.items():
        target = TARGETS.get(step)
        mark = (
            ""
            if target is None
            else (f"< {target:g}" + (" ok" if max(values) < target else " MISSED"))
        )
        print(f"{step:34s} {min(values):9.1f} {max(values):9.1f} {mark:>8s}")
    if executions:
        print("\nnotebook execution in the clean build (s):")
        for name, values in sorted(executions.items(), key=lambda kv: -max(kv[1])):
            print(f"  {name:16s} {min(values):6.2f} - {max(values):6.2f}")
        print(f"  {'sum':16s} {sum(min(v) for v in executions.values()):6.2f}")


if __name__ == "__main__":
    main()
