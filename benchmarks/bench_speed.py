"""Issues 13 and 28's table, every row side by side in one run: twoport against its peer, as ratios.

    .venv/bin/python benchmarks/bench_speed.py [--fast] [--runs N] [--markdown FILE]
        [--peer REV [--heavy-runs N] [--heavy ROWS] [--venv DIR]]

(``make benchmarks-speed``; ``make benchmarks`` runs it with ``--fast``).  Rows:

1. ``python -m twoport design impedance ...`` as a process against
   ``python -c "import numpy"`` (goal: at most 1.5x);
2. 10 s of the true sampled-data loop at T = 1 ms (``simulate_loop``) against
   python-control's ``forced_response`` of the same closed-loop matrix
   (goal: at least 10x faster);
3. Llewellyn's terms of (9) on 1e5 frequencies (``llewellyn_terms_9``) against
   python-control (the four entries as transfer functions,
   ``frequency_response``, then the same ``llewellyn_terms``; goal: 8x);
4. the per-termination stability limit (``_per_termination_limit``, brentq on
   ``log(radius)``) against the geometric bisection it replaced: pole
   evaluations and time (goal: brentq or better);
5. issue 28's rows, against commit ``--peer REV`` (a clone of it, run in the same venv,
   interleaved with ours: the peer first in each repetition), ``--heavy-runs`` repetitions
   (default 5; minutes each): ``make book-clean`` (wall time, goal <= 0.7x the peer's);
   ``make test`` as ``.ci/run`` runs it, right after that book build (CPU time, user + system
   of the children: goal <= 0.5x the peer's with as many tests; ours reads the build's
   executions, ``TWOPORT_NBVAL_REPLAY``); ``make test`` alone (CPU time, for reference);
   ``.ci/run`` on fresh clones of this branch and of the peer, after the
   venv (wall time, goal <= 0.6x the peer's).  Every make step runs in the venv ``--venv``
   (default ``.venv``), named by ``MAKEFLAGS`` with a stamp touched before each step, so that
   none creates or rebuilds a venv; ``PYTHONPATH`` is each checkout's ``pkg``.

Rows 1-4: ``--runs`` (default 9, at least 7; row 1 at least 15) repetitions,
the two sides interleaved so that both see the same load; min and median of
each side and the ratio of the mins and of the medians (rows 5 the same, over their
repetitions).  The machine may be
shared, so absolute times are noisy; the ratios measured in the same run are
what counts.  Row 1 and the ``make test`` rows are judged on the processes' CPU time
(user + system): their wall time on a loaded machine is mostly waiting for a core.
Times with ``time.perf_counter``; nothing here is a test.
The header and the last line give a speed probe (:func:`speed_probe`) taken
at the start and at the end, and the load average.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable


def _seconds(fn):
    """Wall time of one call of ``fn`` (s)."""
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def side_by_side(ours, peer, runs, measure=_seconds):
    """Interleaved repetitions (one untimed warm-up each), so that both sides see the same load:
    lists ``(ours, peer)`` of ``measure(side)`` (default: the seconds of one call)."""
    measure(ours), measure(peer)
    a, b = [], []
    for _ in range(runs):
        a.append(measure(ours))
        b.append(measure(peer))
    return a, b


def ratios(num, den):
    """``(ratio of the mins, ratio of the medians)`` of two lists of times."""
    return min(num) / min(den), statistics.median(num) / statistics.median(den)


def faster(what, ours, peer, peer_name, goal, factor, note):
    """The row of a goal "ours at least ``factor`` times faster than the peer", met when it is so
    by the mins and by the medians; the note begins with the two speed-ups."""
    r_min, r_med = ratios(peer, ours)
    note = f"{r_min:.1f}x (min), {r_med:.1f}x (median); {note}"
    return Row(what, ours, peer, peer_name, goal, r_min >= factor and r_med >= factor, note)


def benchmark_device():
    """``(m, b, T, design)``: the book's impedance display (:data:`twoport.defaults.IMPEDANCE`)
    and its stiffest coupling of (12) (:func:`twoport.max_stiffness_coupling`)."""
    import twoport as tp

    m, b, T = (tp.defaults.IMPEDANCE[k] for k in ("m", "b", "T"))
    return m, b, T, tp.max_stiffness_coupling(m, b, T)


class Row:
    """One line of the table: what, our times, the peer's, the goal and whether it is met."""

    def __init__(self, what, ours, peer, peer_name, goal, met, note="", unit="ms"):
        self.what, self.ours, self.peer, self.peer_name = what, ours, peer, peer_name
        self.goal, self.met, self.note, self.unit = goal, met, note, unit


def _stats(xs, unit):
    k = 1e3 if unit == "ms" else 1.0
    if len(xs) == 1:
        return f"{k * xs[0]:.4g} (once)"
    return f"{k * min(xs):.4g} / {k * statistics.median(xs):.4g}"


# ---------------------------------------------------------------- 1. the CLI process


def _process(cmd):
    """Wall time and CPU time (user + system, from the rusage of the children) of one process."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def row_cli(runs):
    cli = [PY, "-m", "twoport", "design", "impedance", "--m", "0.1", "--b", "1", "--T", "0.001"]
    bare = [PY, "-c", "import numpy"]
    runs = max(runs, 15)  # a process start is the noisiest of the rows: more repetitions
    ours, peer = side_by_side(cli, bare, runs, measure=_process)
    (w_min, w_med), (c_min, c_med) = (
        ratios([x[k] for x in ours], [x[k] for x in peer]) for k in (0, 1)
    )
    cpu = [x[1] for x in ours]
    return Row(
        "`python -m twoport design impedance` process / `python -c 'import numpy'`",
        [x[0] for x in ours],
        [x[0] for x in peer],
        "import numpy",
        "<= 1.5x",
        c_min <= 1.5 and c_med <= 1.5,
        f"CPU time {c_min:.2f}x (min), {c_med:.2f}x (median; {1e3 * min(cpu):.0f} / "
        f"{1e3 * statistics.median(cpu):.0f} ms); wall time {w_min:.2f}x (min), "
        f"{w_med:.2f}x (median); {runs} runs",
    )


# ------------------------------------------------------ 2. the sampled-data simulation


def row_simulation(runs):
    import control

    from twoport import sampled as sim
    from twoport.sampled.timeseries import simulate_loop_per_sample

    m, b, T, d = benchmark_device()
    iface = sim.ImpedanceInterface(m, b, T, 0.9 * d.k_c_max, d.b_c)
    human, env, duration, x0 = sim.Human(0.1, 5.0, 1e3), sim.Environment.rigid(), 10.0, -0.01
    Phi, names = sim.closed_loop_matrix(iface, human, env)
    n = Phi.shape[0]
    xi0 = np.zeros(n)
    xi0[0] = x0
    t = np.arange(int(round(duration / T)) + 1) * T
    peer_sys = control.ss(Phi, np.zeros((n, 1)), np.eye(n), np.zeros((n, 1)), dt=T)

    def ours():
        return sim.simulate_loop(iface, human, env, duration, x0=x0)

    def peer():
        return control.forced_response(peer_sys, T=t, U=0.0, X0=xi0)

    a, p = side_by_side(ours, peer, runs)
    r = ours()
    y = peer().states
    err = max(
        np.max(np.abs(r.x - y[0])) / np.max(np.abs(y[0])),
        np.max(np.abs(r.v - y[1])) / np.max(np.abs(y[1])),
    )
    t_ref = min(
        _seconds(lambda: simulate_loop_per_sample(iface, human, env, duration, x0=x0))
        for _ in range(3)
    )
    return faster(
        "10 s of `simulate_loop` at T = 1 ms / `control.forced_response` of the same Phi",
        a,
        p,
        "forced_response",
        ">= 10x faster",
        10,
        f"x, v agree to {err:.1e}; the per-sample reference: {1e3 * t_ref:.0f} ms",
    )


# ------------------------------------------------------------ 3. Llewellyn on (9)


def row_llewellyn(runs):
    import control

    import twoport as tp

    N = 100_000
    m, b, T, d = benchmark_device()
    k_c, b_c = 0.9 * d.k_c_max, d.b_c
    w = tp.w_grid(T, N, spacing="linear")

    def ours():
        return tp.llewellyn_terms_9(w, m, b, T, k_c, b_c)

    def general():
        return tp.llewellyn_terms(tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c).p)

    def peer():
        dev = tp.device_tf(m, b, T)  # Z_dI and ZOH as control.tf(..., dt=T)
        y_c = control.tf([1.0, -1.0], [b_c, k_c * T - b_c], dt=T)  # 1/Z_cI
        minus_one = control.tf([-1.0], [1.0], dt=T)
        tfs = [dev["Z_dI"], dev["ZOH"], minus_one, y_c]
        entries = [tf.frequency_response(w).complex.reshape(-1) for tf in tfs]
        return tp.llewellyn_terms(tp.as_matrix(*entries))

    a, p = side_by_side(ours, peer, runs)
    g, _ = side_by_side(general, lambda: None, runs)
    f, ref = ours(), general()
    scale = np.abs(2 * ref[0] * ref[1]) + np.abs(2 * ref[0] * ref[1] - ref[2])
    agree = float(np.max(np.abs(f[2] - ref[2]) / scale))
    return faster(
        "Llewellyn's terms of (9) on 1e5 frequencies (`llewellyn_terms_9`) / python-control",
        a,
        p,
        "tf entries + frequency_response",
        ">= 8x",
        8,
        f"the general path {ratios(p, g)[1]:.1f}x (median, "
        f"{1e3 * statistics.median(g):.2f} ms); closed form = general to {agree:.0e}",
    )


# ------------------------------------------------- 4. the per-termination limit


def row_limit(runs):
    from twoport import sampled as sim
    from twoport.sampled import search

    m, b, T, d = benchmark_device()
    # the termination that sets max_stable_k_c(m, b, T, b_c*) (worst_termination beyond it), and
    # the bracket _worst_limit hands over: the start k_c*/20 and the coarse bisection's 10 %
    human = sim.Human(1.2567307140742526e-06, 0.0, 1e5)
    env = sim.Environment.wall(7288.372392355491, 1.6004953721751422e-07)
    stable, unstable, rtol = d.k_c_max / 20.0, 9700.0, 1e-6

    def make(k):
        return sim.ImpedanceInterface(m, b, T, k, d.b_c)

    assert sim.closed_loop_poles(make(stable), human, env).stable
    assert not sim.closed_loop_poles(make(unstable), human, env).stable
    counts = {"ours": 0, "peer": 0}
    real = search._log_radius

    def counting(*args):
        f = real(*args)

        def g(x):
            counts["ours"] += 1
            return f(x)

        return g

    def ours():
        search._log_radius = counting
        try:
            return search._per_termination_limit(
                make, human, env, 0, "exact", stable, unstable, rtol
            )
        finally:
            search._log_radius = real

    def peer():  # the geometric bisection of before, verbatim
        a, c = stable, unstable
        while abs(math.log(c / a)) > rtol:
            mid = math.sqrt(a * c)
            counts["peer"] += 1
            if sim.closed_loop_poles(make(mid), human, env, 0, "exact").stable:
                a = mid
            else:
                c = mid
        return a

    a, p = side_by_side(ours, peer, runs)
    counts = {"ours": 0, "peer": 0}
    lim_new, lim_old = ours(), peer()
    r_med = ratios(p, a)[1]
    return Row(
        "per-termination limit (`_per_termination_limit`): brentq on log(radius) / bisection",
        a,
        p,
        "geometric bisection",
        "brentq or better",
        counts["ours"] < counts["peer"],
        f"{counts['ours']} pole evaluations against {counts['peer']}, {r_med:.1f}x (median); "
        f"limits {lim_new:.7g} and {lim_old:.7g} N/m ({abs(lim_new / lim_old - 1):.1e} apart)",
    )


# ------------------------------------- 5. book, tests, CI (issue 28: against the peer)


class Checkout:
    """A checkout that ``make`` runs in: its folder, its environment (``PYTHONPATH`` its own
    ``pkg``, ahead of the venv's editable install, in every kernel and subprocess too; ``MAKEFLAGS``
    naming the venv and a stamp, so that no make step creates or rebuilds a venv) and a name."""

    def __init__(self, path, venv, stamp, name):
        self.path, self.stamp, self.name = Path(path), Path(stamp), name
        self.env = dict(
            os.environ,
            PYTHONPATH=str(self.path / "pkg"),
            MAKEFLAGS=f"BIN={Path(venv) / 'bin'} STAMP={self.stamp}",
        )

    def run(self, cmd, **env):
        """``(wall s, CPU s, process)`` of ``cmd`` here; CPU: user + system of the children
        (every process they waited for), which a loaded machine moves less than wall time.  The
        stamp is touched first: newer than any file of a fresh clone, it keeps the venv as it is."""
        self.stamp.touch()
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=self.path, capture_output=True, text=True,
                              env={**self.env, **env})
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime), proc


def clone(rev, folder):
    """A fresh clone of this repository at ``rev`` (a commit or a branch) in ``folder``."""
    subprocess.run(["git", "clone", "-q", str(ROOT), str(folder)], check=True)
    subprocess.run(["git", "checkout", "-q", rev], cwd=folder, check=True)
    return folder


def _branch():
    """The branch checked out here (ROOT may be a worktree)."""
    return subprocess.run(["git", "rev-parse", "--abbrev-ref", "HEAD"], cwd=ROOT, check=True,
                          capture_output=True, text=True).stdout.strip()


def _tests(proc):
    """``(passed, skipped)`` from pytest's last summary line in ``proc``'s output."""
    text = proc.stdout + proc.stderr
    lines = [ln for ln in text.splitlines() if re.search(r"\d+ passed", ln)]
    if not lines:
        return 0, 0
    found = dict((k, int(n)) for n, k in re.findall(r"(\d+) (passed|skipped)", lines[-1]))
    return found.get("passed", 0), found.get("skipped", 0)


def _keep(times, value, proc, name, notes):
    """``value`` into ``times`` when ``proc`` passed, else a note naming the failure (a failed
    run is not a time)."""
    if proc.returncode == 0:
        times.append(value)
        print(f"    {name}: {value:.1f} s, load average {_load():.1f}", flush=True)
        return
    tail = (proc.stdout + proc.stderr).strip().splitlines()[-3:]
    notes.append(f"{name} FAILED (exit {proc.returncode}: {' / '.join(tail)[:300]})")


def _load():
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan


def at_most(what, ours, peer, peer_name, goal, factor, note, unit="s"):
    """The row of a goal "ours at most ``factor`` times the peer's", met when it is so by the
    mins and by the medians; the note begins with the two ratios."""
    if not ours or not peer:
        return Row(what, ours, peer, peer_name, goal, False, note, unit=unit)
    r_min, r_med = ratios(ours, peer)
    note = f"{r_min:.2f}x (min), {r_med:.2f}x (median); {note}"
    return Row(what, ours, peer, peer_name, goal, r_min <= factor and r_med <= factor, note, unit)


HEAVY = ("book", "test", "alone", "ci")


def rows_heavy(peer_rev, runs, venv, which=HEAVY):
    """Issue 28's rows, ``runs`` repetitions each, ours and the peer's interleaved (the peer
    first): ``make book-clean`` (wall), ``make test`` as ``.ci/run`` runs it, right after that
    build (CPU; ours with ``TWOPORT_NBVAL_REPLAY``, which the peer's make test does not read),
    ``make test`` alone (CPU) and ``.ci/run`` on fresh clones of this branch and of the peer,
    after the venv (wall; every make step in the venv ``venv``, none creating one); ``which``:
    the rows to measure (of :data:`HEAVY`).  Each time is printed as soon as it is measured.
    ``make test`` as CI runs it needs the book build before it: ``test`` implies ``book``."""
    tmp = Path(tempfile.mkdtemp(prefix="twoport-speed-"))
    stamp = tmp / "venv-stamp"
    try:
        ours = Checkout(ROOT, venv, stamp, "ours")
        peer = Checkout(clone(peer_rev, tmp / "peer"), venv, stamp, peer_rev)
        book, test, test_alone, ci = ([], []), ([], []), ([], []), ([], [])
        counts, notes, loads = {}, [], [_load()]
        replay = {"TWOPORT_NBVAL_REPLAY": "_build/.jupyter_cache"}
        for k in range(runs):
            if "book" in which or "test" in which:
                for side, co in ((1, peer), (0, ours)):
                    wall, _, proc = co.run(["make", "book-clean"])
                    _keep(book[side], wall, proc, f"{co.name} make book-clean (wall)", notes)
            if "test" in which:
                for side, co in ((1, peer), (0, ours)):
                    _, cpu, proc = co.run(["make", "test"], **replay)
                    counts.setdefault(co.name, _tests(proc))
                    _keep(test[side], cpu, proc, f"{co.name} make test after the build (CPU)",
                          notes)
            if "alone" in which:
                for side, co in ((1, peer), (0, ours)):
                    _, cpu, proc = co.run(["make", "test"])
                    _keep(test_alone[side], cpu, proc, f"{co.name} make test alone (CPU)", notes)
            if "ci" in which:
                for side, rev in ((1, peer_rev), (0, _branch())):
                    folder = tmp / f"ci-{k}-{side}"
                    co = Checkout(clone(rev, folder), venv, stamp, rev)
                    wall, _, proc = co.run([str(folder / ".ci" / "run")])
                    _keep(ci[side], wall, proc, f"{rev} .ci/run (wall)", notes)
                    shutil.rmtree(folder, ignore_errors=True)
            loads.append(_load())
            print(f"  heavy rows: repetition {k + 1} of {runs} done, load average {loads[-1]:.1f}",
                  flush=True)
        load = f"load average {min(loads):.1f}-{max(loads):.1f} between repetitions"
        fail = "; ".join(notes[:4])
        o_pass, o_skip = counts.get("ours", (0, 0))
        p_pass, p_skip = counts.get(peer_rev, (0, 0))
        tests = f"tests: {o_pass} passed, {o_skip} skipped; the peer's {p_pass} and {p_skip}"
        rows = []
        if book[0] or book[1]:
            rows.append(at_most("clean book build (`make book-clean`), wall", book[0], book[1],
                                peer_rev, "<= 0.7x the peer's", 0.7,
                                f"{len(book[0])} runs; {load}"))
        if "test" in which:
            rows.append(at_most(
                "`make test` as `.ci/run` runs it, after the book build: CPU s (user + sys)",
                test[0], test[1], peer_rev, "<= 0.5x the peer's, same or more tests", 0.5,
                f"{tests}; ours compares the build's executions (TWOPORT_NBVAL_REPLAY); "
                f"{len(test[0])} runs"))
            rows[-1].met = rows[-1].met and o_pass >= p_pass
        if "alone" in which:
            rows.append(at_most("`make test` alone (nbval executes the notebooks): CPU s",
                                test_alone[0], test_alone[1], peer_rev, "(for reference)",
                                math.inf, f"{len(test_alone[0])} runs"))
        if "ci" in which:
            rows.append(at_most("`.ci/run` on a fresh clone, after the venv: wall", ci[0], ci[1],
                                peer_rev, "<= 0.6x the peer's", 0.6, f"{len(ci[0])} runs; {load}"))
        if fail:
            rows[-1].note += f"; {fail}"
        return rows
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# -------------------------------------------------------------------------- main


def speed_probe(repeat=5):
    """Seconds (min of ``repeat``) for 1e6 additions in a pure-Python loop: the machine's speed at
    this moment, printed at the start and the end of a run.  The absolute rows (book, test, CI)
    scale with it: the machines these rows were measured on differ by about 2x, and one machine's
    speed drifted by 2x within minutes (benchmarks/README.md)."""
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        s = 0
        for i in range(1_000_000):
            s += i
        best = min(best, time.perf_counter() - t)
    return best


def machine():
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    return (
        f"{datetime.date.today().isoformat()}, {os.cpu_count()} cores (nproc), {cpu}, "
        f"Python {platform.python_version()}, numpy {np.__version__}; load average {load:.1f} "
        f"at the start; speed probe (1e6 Python additions) {speed_probe() * 1e3:.0f} ms"
    )


def table(rows):
    out = [
        "| what | twoport min / median | peer min / median | ratio | goal | met |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        peer = f"{_stats(r.peer, r.unit)} ({r.peer_name})" if r.peer else ""
        out.append(
            f"| {r.what} | {_stats(r.ours, r.unit)} {r.unit} | {peer} | {r.note} | {r.goal} | "
            f"{'met' if r.met else 'not met'} |"
        )
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fast", action="store_true", help="skip the book, test and CI rows")
    ap.add_argument("--runs", type=int, default=9, help="repetitions of rows 1-4 (>= 7)")
    ap.add_argument("--heavy-runs", type=int, default=5,
                    help="repetitions of the book, test and CI rows (>= 1; default 5)")
    ap.add_argument("--heavy", default=",".join(HEAVY),
                    help=f"the heavy rows to measure, of {','.join(HEAVY)} (default: all; test "
                    "needs the book build before it and times that too)")
    ap.add_argument("--venv", default=str(ROOT / ".venv"),
                    help="the venv every make step uses (default: .venv here); none is created")
    ap.add_argument("--markdown", help="also write the table to this file")
    ap.add_argument(
        "--peer",
        metavar="REV",
        help="the commit the book, test and CI rows are measured against, interleaved with ours "
        "in this venv: the machine's speed drifts within a day, a ratio in the same run does not",
    )
    args = ap.parse_args(argv)
    if args.runs < 7:
        ap.error(f"--runs must be >= 7, got {args.runs}")
    if args.heavy_runs < 1:
        ap.error(f"--heavy-runs must be >= 1, got {args.heavy_runs}")
    which = tuple(w for w in args.heavy.split(",") if w)
    if set(which) - set(HEAVY):
        ap.error(f"--heavy must name rows of {','.join(HEAVY)}, got {args.heavy!r}")
    if not args.fast and not args.peer:
        ap.error("the book, test and CI rows need --peer REV (or --fast)")
    if not args.fast and not (Path(args.venv) / "bin" / "python").exists():
        ap.error(f"--venv {args.venv}: no bin/python there (make venv first)")
    head = machine()
    print(head)
    rows = []
    for fn in (row_cli, row_simulation, row_llewellyn, row_limit):
        rows.append(fn(args.runs))
        print(
            f"  {rows[-1].what}: {rows[-1].note}: {'met' if rows[-1].met else 'NOT MET'}",
            flush=True,
        )
    if not args.fast:
        print(f"  peer: {args.peer}; {args.heavy_runs} repetitions of the heavy rows", flush=True)
        for row in rows_heavy(args.peer, args.heavy_runs, args.venv, which):
            rows.append(row)
            print(f"  {row.what}: {row.note}: {'met' if row.met else 'NOT MET'}", flush=True)
    text = table(rows)
    tail = f"speed probe at the end: {speed_probe() * 1e3:.0f} ms; load average {_load():.1f}"
    print()
    print(text)
    print(tail)
    if args.markdown:
        Path(args.markdown).write_text(f"{head}\n\n{text}\n\n{tail}\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
