"""Issue 13's table, every row side by side in one run: twoport against its peer, as ratios.

    .venv/bin/python benchmarks/bench_speed.py [--fast] [--runs N] [--markdown FILE] [--peer REV]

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
5. ``make book-clean`` (goal: under 45 s on 2 cores), ``make test`` (under
   60 s) and ``.ci/run`` on a fresh clone after the venv install (under
   3 min): measured once each (minutes per run; ``--fast`` skips them).  With
   ``--peer REV`` the book and test rows also time commit ``REV`` just before
   ours, in this venv (:func:`peer_checkout`): the machine's speed drifts
   within a day, and only a ratio measured in the same run says whether a
   change made them faster.

Rows 1-4: ``--runs`` (default 9, at least 7; row 1 at least 15) repetitions,
the two sides interleaved so that both see the same load; min and median of
each side and the ratio of the mins and of the medians.  The machine may be
shared, so absolute times are noisy; the ratios measured in the same run are
what counts.  Row 1 is judged on the processes' CPU time (user + system):
their wall time on a loaded machine is mostly waiting for a core (both ratios
are printed).  Times with ``time.perf_counter``; nothing here is a test.
The header and the last line give a speed probe (:func:`speed_probe`) taken
at the start and at the end: the absolute rows are only comparable between
runs at similar probes.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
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


# --------------------------------------------------- 5. book, tests, CI (once each)


def _run(cmd, cwd=ROOT, env=None):
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env)
    return time.perf_counter() - t0, proc


def _pytest_line():
    return [
        str(ROOT / ".venv/bin/python"),
        "-m",
        "pytest",
        "-m",
        "not built_book",
        "-n",
        "auto",
        "--dist",
        "loadfile",
        "-q",
    ]


def peer_checkout(rev, tmp):
    """A clone of this repository at ``rev`` that runs in this checkout's venv: ``.venv`` a link
    to ours, ``PYTHONPATH`` its own ``pkg`` (ahead of our editable install, in every kernel and
    subprocess too), and the venv's stamp touched after the clone, so that the clone's make
    does not rebuild it.  The same machine, packages and load, other code: the peer of rows 5
    when ``--peer`` is given."""
    clone = tmp / "peer"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    subprocess.run(["git", "checkout", "-q", rev], cwd=clone, check=True)
    (clone / ".venv").symlink_to(ROOT / ".venv", target_is_directory=True)
    os.utime(ROOT / ".venv" / ".installed")  # newer than the clone's requirements.txt
    return clone, dict(os.environ, PYTHONPATH=str(clone / "pkg")), rev


def _peer_run(target, peer):
    """``make target`` in the peer checkout (run just before ours): ``([seconds], name)``, or
    ``([], "")`` without a peer."""
    if peer is None:
        return [], ""
    clone, env, rev = peer
    dt_peer, proc = _run(["make", target], cwd=clone, env=env)
    if proc.returncode != 0:
        return [dt_peer], f"{rev}, FAILED (exit {proc.returncode})"
    return [dt_peer], rev


def _peer_note(dt, peer_times, peer_name):
    """The ratio to the peer, when there is one and it passed."""
    if not peer_times or "FAILED" in peer_name:
        return ""
    return f"; {dt / peer_times[0]:.2f}x the peer's time in the same run"


def row_book(peer=None):
    peer_times, peer_name = _peer_run("book-clean", peer)
    dt, proc = _run(["make", "book-clean"])
    ok = proc.returncode == 0
    note = "" if ok else f"FAILED (exit {proc.returncode})"
    note += _peer_note(dt, peer_times, peer_name)
    return Row(
        "clean book build (`make book-clean`)",
        [dt],
        peer_times,
        peer_name,
        "< 45 s on 2 cores",
        ok and dt < 45.0,
        note.lstrip("; "),
        unit="s",
    )


def _make_test(cwd):
    """``make test``; when its first step (ruff) fails, the two steps timed apart."""
    dt, proc = _run(["make", "test"], cwd=cwd)
    if proc.returncode == 0:
        return dt, ""
    ruff = [str(Path(cwd) / ".venv/bin/ruff"), "check", "pkg", "tests", "benchmarks"]
    t_ruff, p_ruff = _run(ruff, cwd=cwd)
    if p_ruff.returncode == 0:
        return dt, f"FAILED (exit {proc.returncode})"
    env = dict(os.environ, MPLBACKEND="Agg")
    line = [str(Path(cwd) / ".venv/bin/python")] + _pytest_line()[1:]
    t_py, p_py = _run(line, cwd=cwd, env=env)
    status = "passed" if p_py.returncode == 0 else f"FAILED (exit {p_py.returncode})"
    return t_ruff + t_py, (
        f"`ruff check` fails (files of other branches), so ruff ({t_ruff:.1f} s) and "
        f"pytest ({t_py:.1f} s, {status}) timed apart"
    )


def row_test(peer=None):
    peer_times, peer_name = _peer_run("test", peer)
    dt, note = _make_test(ROOT)
    note += _peer_note(dt, peer_times, peer_name)
    return Row(
        "`make test`",
        [dt],
        peer_times,
        peer_name,
        "< 60 s",
        dt < 60.0 and "FAILED" not in note,
        note.lstrip("; "),
        unit="s",
    )


def row_ci():
    tmp = Path(tempfile.mkdtemp(prefix="twoport-ci-"))
    try:
        clone = tmp / "clone"
        branch = subprocess.run(
            ["git", "rev-parse", "--abbrev-ref", "HEAD"],
            cwd=ROOT,
            check=True,
            capture_output=True,
            text=True,
        ).stdout.strip()  # the branch checked out here (ROOT may be a worktree)
        subprocess.run(["git", "clone", "-q", "-b", branch, str(ROOT), str(clone)], check=True)
        t_venv, proc = _run(["make", "venv"], cwd=clone)
        if proc.returncode != 0:
            return Row(
                "`.ci/run` on a fresh clone",
                [math.nan],
                [],
                "",
                "< 3 min",
                False,
                "venv install failed",
                unit="s",
            )
        dt, proc = _run([str(clone / ".ci/run")], cwd=clone)
        note = f"venv install {t_venv:.0f} s, not counted"
        if proc.returncode != 0:
            # CI stops at make test's ruff: time its steps as .ci/run runs them
            t_test, test_note = _make_test(clone)
            shutil.rmtree(clone / "_build", ignore_errors=True)
            t_book, p_book = _run(["make", "check-book"], cwd=clone)
            dt = t_test + t_book
            book = "passed" if p_book.returncode == 0 else f"FAILED (exit {p_book.returncode})"
            note += (
                f"; .ci/run exits {proc.returncode}: its steps timed apart, make test "
                f"{t_test:.0f} s ({test_note}), make check-book {t_book:.0f} s ({book})"
            )
            ok = "FAILED" not in note
        else:
            ok = True
        return Row(
            "`.ci/run` on a fresh clone, after the venv install",
            [dt],
            [],
            "",
            "< 180 s",
            ok and dt < 180.0,
            note,
            unit="s",
        )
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
    ap.add_argument("--markdown", help="also write the table to this file")
    ap.add_argument(
        "--peer",
        metavar="REV",
        help="also time make book-clean and make test of this commit, just before ours, in this "
        "venv: the machine's speed drifts within a day, a ratio in the same run does not",
    )
    args = ap.parse_args(argv)
    if args.runs < 7:
        ap.error(f"--runs must be >= 7, got {args.runs}")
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
        tmp = Path(tempfile.mkdtemp(prefix="twoport-peer-"))
        try:
            peer = peer_checkout(args.peer, tmp) if args.peer else None
            if peer:
                print(f"  peer: {args.peer} in {peer[0]}", flush=True)
            for fn in (lambda: row_book(peer), lambda: row_test(peer), row_ci):
                rows.append(fn())
                print(
                    f"  {rows[-1].what}: {rows[-1].ours[0]:.1f} s {rows[-1].note}: "
                    f"{'met' if rows[-1].met else 'NOT MET'}",
                    flush=True,
                )
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    text = table(rows)
    tail = f"speed probe at the end: {speed_probe() * 1e3:.0f} ms"
    print()
    print(text)
    print(tail)
    if args.markdown:
        Path(args.markdown).write_text(f"{head}\n\n{text}\n\n{tail}\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
