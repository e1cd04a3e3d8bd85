"""Speed of the 2-D toy (twoport.toy.run, the window, the notebook toy's kernel side): issue 17's
goals and issue 28's real time.

1. Headless, ``twoport.toy.run`` of 10 simulated seconds at T = 1 ms (the
   engine integrates the device and the grip exactly over each period: the
   Scenario's substeps no longer change the dynamics; a scripted push into
   the block, then holding it; and free space): the real-time factor,
   simulated seconds per wall-clock second, min and median of ``--runs``
   runs.  Goal: the median at least 50x.
2. The window (SDL_VIDEODRIVER=dummy, SDL_AUDIODRIVER=dummy) with every
   panel on (strip chart, force-penetration plot, contact inset, coupling
   map, force arrow, buzz band), pushed into the block, drawing everything:
   * paced at 60 fps in real time (each frame simulates the wall-clock time
     since the previous one, ``Session.due``): frames per wall-clock second
     over ``--frames`` frames, goal 60 fps (met when the median is within
     1 % of 60: the deadline schedule ends each run on the last frame's
     deadline); and simulated time / wall time, goal within 5 % of 1;
   * unpaced (each frame simulates 1/60 s, not waiting for the clock): the
     wall-clock cost of a frame (ms) and its ratio to the 60 fps budget of
     16.7 ms; goal: below the budget.
3. The notebook toy's kernel side (``ToySession``) at the front end's rate:
   a ``path`` message every 1/30 s of wall clock (pointer samples at 60 Hz,
   pushing into the block), each reply encoded as the comm does (JSON), for
   ``--seconds`` s: simulated time / wall time (goal within 5 % of 1) and
   the kernel's cost of a message (ms; goal below the 33 ms between
   messages).
4. With ``--browser``: the notebook toy's front end (``widget.js``) in
   headless Chromium, the page of tests/test_browser_toy_widget.py (the
   kernel is a ``ToySession`` in this process, called through Playwright:
   not JupyterLab's comm), the mouse pushing for ``--seconds`` s: the frames
   the module draws per second and the latency it measures and shows
   (pointer to drawn device), and simulated / wall time.  Goals (issue 28):
   >= 30 fps, <= 150 ms, within 5 % of 1.

Every row is min and median of ``--runs`` runs (at least 7), printed as a
table with the goal and whether it is met, with the load average before
and after (the machine is shared: a load above the number of cores makes
every wall-clock time longer than on an idle machine).

Run: .venv/bin/python benchmarks/bench_toy.py [--runs N] [--frames N] [--seconds S]
"""

import argparse
import os
import statistics
import sys
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

from twoport import toy as ts  # noqa: E402

SIMULATED = 10.0  # s, the headless goal's run
FPS = 60
BUDGET_MS = 1e3 / FPS
HEADLESS_GOAL = 50.0  # x real time (median)


def _machine():
    model = "unknown CPU"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            model = next(
                (ln.split(":", 1)[1].strip() for ln in f if ln.startswith("model name")), model
            )
    except OSError:
        pass
    return f"{os.cpu_count()} cores (nproc {len(os.sched_getaffinity(0))}), {model}"


def _load():
    return "load average {:.2f}, {:.2f}, {:.2f} (1, 5, 15 min)".format(*os.getloadavg())


def headless(runs):
    """Per scenario: wall-clock seconds of ``run`` over ``runs`` runs (after one warm-up)."""
    out, hold = [], {"hold": SIMULATED - 0.5}
    for name, s in [
        (
            "impedance, firm grip, rigid wall",
            ts.push_scenario("impedance", "firm", "rigid", **hold),
        ),
        (
            "impedance, firm grip, penalty wall",
            ts.push_scenario("impedance", "firm", "penalty", **hold),
        ),
        (
            "admittance, stiff grip, penalty wall",
            ts.push_scenario("admittance", "stiff", "penalty", b_c=80.0, **hold),
        ),
        ("free space (hand still)", ts.Scenario(hand=((0.0, -0.02, 0.0),))),
    ]:
        s = ts.Scenario(**{**s.to_dict(), "duration": SIMULATED})
        ts.run(s)
        times = []
        for _ in range(runs):
            t0 = time.perf_counter()
            ts.run(s)
            times.append(time.perf_counter() - t0)
        out.append((name, times))
    return out


def window(runs, frames):
    """Per setting: the paced rates (fps) and the unpaced frame costs (s) over ``runs`` runs.

    Two settings: the bound's coupling with the firm grip (a steady contact)
    and twice the bound's spring with the light grip (a buzzing contact: the
    force-penetration plot and the bands are full).  The coupling maps are
    computed once before timing (the window computes a map in a background
    thread when the grip or the wall changes; here they stay).
    """
    import pygame

    from twoport import max_stiffness_coupling
    from twoport.toy import window as tw
    from twoport.toy.coupling_map import coupling_map

    best = max_stiffness_coupling(0.1, 1.0, 1e-3)
    light = ts.GRIPS["light"]
    start = ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5)
    settings = {
        "k_c,max, firm grip": start,
        "2 k_c,max, light grip (buzz)": ts.Scenario(
            **{
                **start.to_dict(),
                "k_c": 2 * best.k_c_max,
                "b_c": best.b_c,
                "m_h": light.m_h,
                "b_h": light.b_h,
                "k_h": light.k_h,
            }
        ),
    }
    push = pygame.event.Event(
        pygame.MOUSEMOTION,
        pos=tw.to_pixels(ts.PUSH_FACE_X + 0.001, 0.0),
        rel=(0, 0),
        buttons=(0, 0, 0),
    )
    out = []
    for name, s in settings.items():
        coupling_map(s)  # the map the window shows, cached
        tw.run_window(s, max_frames=10, events=[(0, push)], realtime=False)  # warm-up
        paced, cost, ratio = [], [], []
        for _ in range(runs):
            for realtime in (False, True):
                r = tw.run_window(s, max_frames=frames, events=[(0, push)], realtime=realtime)
                assert all(r["panels"].values()), r["panels"]
                if realtime:
                    paced.append(r["fps"])
                    ratio.append(r["sim_time"] / r["seconds"])
                else:
                    cost.append(r["seconds"] / frames)
        out.append((name, paced, cost, ratio))
    return out


def notebook(runs, seconds):
    """The notebook toy's kernel side: per run, simulated / wall time and the cost of a message."""
    import json

    send, sample = 1 / 30, 1 / 60
    out_ratio, out_cost = [], []
    for _ in range(runs):
        s = ts.ToySession()
        clock = time.perf_counter
        t_first = clock()
        s.handle({"type": "path", "path": [], "until": t_first})
        deadline, next_sample, costs = t_first, t_first, []
        until = t_first
        while until - t_first < seconds:
            deadline += send
            pause = deadline - clock()
            if pause > 0:
                time.sleep(pause)
            until = clock()
            path = []
            while next_sample <= until:  # the pointer: 250 -> 368 px over the first 2 s
                px = 250 + min(1.0, (next_sample - t_first) / 2.0) * 118
                path.append([next_sample, px, 200.0])
                next_sample += sample
            t0 = clock()
            json.dumps(s.handle({"type": "path", "path": path, "until": until}), allow_nan=False)
            costs.append(clock() - t0)
        out_ratio.append(s.engine.t / (until - t_first))
        out_cost.append(statistics.median(costs))
    return out_ratio, out_cost


def browser(runs, seconds):
    """The front end in headless Chromium: per run, (fps, latency s, simulated / wall time)."""
    import functools
    import http.server
    import json
    import tempfile
    import threading
    from pathlib import Path

    from playwright.sync_api import sync_playwright

    tests = Path(__file__).resolve().parents[1] / "tests"
    sys.path.insert(0, str(tests))
    from _browser import CHROMIUM, CHROMIUM_ARGS, QuietHandler
    from test_browser_toy_widget import _HTML

    from twoport.toy import widget as W

    out = []
    with tempfile.TemporaryDirectory() as folder, sync_playwright() as pw:
        (Path(folder) / "widget.js").write_text(W.esm_source(), encoding="utf-8")
        (Path(folder) / "index.html").write_text(
            _HTML.replace("VIEW", json.dumps(W._view())), encoding="utf-8"
        )
        server = http.server.ThreadingHTTPServer(
            ("127.0.0.1", 0), functools.partial(QuietHandler, directory=folder)
        )
        threading.Thread(target=server.serve_forever, daemon=True).start()
        b = pw.chromium.launch(executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS)
        try:
            for _ in range(runs):
                session, paths = ts.ToySession(), []

                def kernel(msg, session=session, paths=paths):
                    if msg.get("type") == "path":
                        paths.append(msg["until"])
                    return session.handle(msg)

                p = b.new_page(viewport={"width": 900, "height": 820})
                p.expose_function("kernel", kernel)
                p.goto(f"http://127.0.0.1:{server.server_address[1]}/index.html")
                p.wait_for_function("window.sent > 2", timeout=20_000)
                box = p.locator("canvas").bounding_box()
                t_end = time.perf_counter() + seconds
                k = 0
                while time.perf_counter() < t_end:
                    p.mouse.move(box["x"] + 250 + (k % 120), box["y"] + 200)
                    p.wait_for_timeout(20)
                    k += 1
                fps, latency, draw_ms = p.evaluate(
                    "() => { const d = document.querySelector('.twoport-toy').dataset;"
                    " return [+d.fps, +d.latency, +d.drawms]; }"
                )
                print(
                    f"  browser run: {fps:.1f} fps, latency {latency * 1e3:.0f} ms, "
                    f"draw {draw_ms:.2f} ms a frame"
                )
                out.append((fps, latency, session.engine.t / (paths[-1] - paths[0])))
                p.close()
        finally:
            b.close()
            server.shutdown()
    return out


def _row(what, lo_med, ratio, goal, met):
    return f"| {what} | {lo_med} | {ratio} | {goal} | {'met' if met else 'not met'} |"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--runs", type=int, default=7, help="runs per row (at least 7)")
    p.add_argument("--frames", type=int, default=180, help="frames per window run")
    p.add_argument("--seconds", type=float, default=3.0, help="seconds per notebook-toy run")
    p.add_argument("--browser", action="store_true", help="also the front end in Chromium")
    p.add_argument("--only-notebook", action="store_true", help="only the notebook-toy rows")
    a = p.parse_args(argv)
    if a.runs < 7:
        p.error("--runs must be at least 7")
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {_machine()}")
    print(
        f"python {sys.version.split()[0]}; T = 1 ms, the device integrated exactly over each "
        f"period; {a.runs} runs per row; before: {_load()}"
    )
    print()
    print("| what | min / median | ratio (min / median) | goal | met |")
    print("|---|---|---|---|---|")
    for name, times in [] if a.only_notebook else headless(a.runs):
        lo, med = min(times), statistics.median(times)
        print(
            _row(
                f"headless `run`, {SIMULATED:g} s simulated: {name}",
                f"{lo:.3f} / {med:.3f} s",
                f"{SIMULATED / lo:.0f}x / {SIMULATED / med:.0f}x real time",
                f">= {HEADLESS_GOAL:g}x (median)",
                SIMULATED / med >= HEADLESS_GOAL,
            )
        )
    for name, paced, cost, ratio in [] if a.only_notebook else window(a.runs, a.frames):
        lo, med = min(paced), statistics.median(paced)
        print(
            _row(
                f"window paced at {FPS} fps, every panel on, {a.frames} frames: {name}",
                f"{lo:.2f} / {med:.2f} fps",
                f"{lo / FPS:.3f} / {med / FPS:.3f} x {FPS} fps",
                f"{FPS} fps (median within 1 %)",
                med >= 0.99 * FPS,
            )
        )
        lo, med = min(ratio), statistics.median(ratio)
        print(
            _row(
                f"window paced at {FPS} fps in real time: simulated / wall time, {name}",
                f"{lo:.3f} / {med:.3f}",
                f"{lo:.3f} / {med:.3f} x real time",
                "within 5 % of 1 (median)",
                abs(med - 1) <= 0.05,
            )
        )
        lo, med = min(cost) * 1e3, statistics.median(cost) * 1e3
        print(
            _row(
                f"window unpaced, every panel on: cost of a frame, {name}",
                f"{lo:.2f} / {med:.2f} ms",
                f"{lo / BUDGET_MS:.3f} / {med / BUDGET_MS:.3f} of the {BUDGET_MS:.1f} ms budget"
                f" ({BUDGET_MS / med:.1f}x headroom, median)",
                f"< {BUDGET_MS:.1f} ms (median)",
                med < BUDGET_MS,
            )
        )
    ratio, cost = notebook(a.runs, a.seconds)
    lo, med = min(ratio), statistics.median(ratio)
    print(
        _row(
            f"notebook toy's kernel, a path message every 1/30 s, {a.seconds:g} s: "
            "simulated / wall time",
            f"{lo:.3f} / {med:.3f}",
            f"{lo:.3f} / {med:.3f} x real time",
            "within 5 % of 1 (median)",
            abs(med - 1) <= 0.05,
        )
    )
    lo, med = min(cost) * 1e3, statistics.median(cost) * 1e3
    print(
        _row(
            "notebook toy's kernel: cost of a path message (33 periods, JSON reply)",
            f"{lo:.2f} / {med:.2f} ms",
            f"{lo / (1e3 / 30):.3f} / {med / (1e3 / 30):.3f} of the 33.3 ms between messages",
            "< 33.3 ms (median)",
            med < 1e3 / 30,
        )
    )
    if a.browser:
        rows = browser(a.runs, a.seconds)
        for i, (what, unit, goal, ok) in enumerate(
            [
                ("frames drawn per second", "fps", ">= 30 fps (median)", lambda m: m >= 30),
                (
                    "latency, pointer to drawn device",
                    "s",
                    "<= 0.150 s (median)",
                    lambda m: m <= 0.15,
                ),
                (
                    "simulated / wall time",
                    "",
                    "within 5 % of 1 (median)",
                    lambda m: abs(m - 1) <= 0.05,
                ),
            ]
        ):
            v = [r[i] for r in rows]
            lo, med = min(v), statistics.median(v)
            print(
                _row(
                    f"notebook toy's front end, headless Chromium, in-process kernel: {what}",
                    f"{lo:.3f} / {med:.3f} {unit}",
                    "-",
                    goal,
                    ok(med),
                )
            )
    print()
    print(f"after: {_load()}")


if __name__ == "__main__":
    main()
