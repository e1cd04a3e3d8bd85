"""Speed of the 2-D pymunk toy (twoport.toy.run, twoport.toy.window): issue 17's two goals.

1. Headless, ``twoport.toy.run`` of 10 simulated seconds at T = 1 ms with
   the default 8 substeps (a scripted push into the block, then holding it;
   and free space): the real-time factor, simulated seconds per wall-clock
   second, min and median of ``--runs`` runs.  Goal: the median at least 50x.
2. The window (SDL_VIDEODRIVER=dummy, SDL_AUDIODRIVER=dummy) with every
   panel on (strip chart, force-penetration plot, contact inset, coupling
   map, force arrow, buzz band), pushed into the block; each frame
   simulates 1/60 s of the 1 kHz loop and draws everything:
   * paced at 60 fps: frames per wall-clock second over ``--frames``
     frames; goal 60 fps (met when the median is within 1 % of 60: the
     deadline schedule ends each run on the last frame's deadline);
   * unpaced (not waiting for the clock): the wall-clock cost of a frame
     (ms) and its ratio to the 60 fps budget of 16.7 ms; goal: below the
     budget.

Every row is min and median of ``--runs`` runs (at least 7), printed as a
table with the goal and whether it is met, with the load average before
and after (the machine is shared: a load above the number of cores makes
every wall-clock time longer than on an idle machine).

Run: .venv/bin/python benchmarks/bench_toy.py [--runs N] [--frames N]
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
        paced, cost = [], []
        for _ in range(runs):
            for realtime in (False, True):
                r = tw.run_window(s, max_frames=frames, events=[(0, push)], realtime=realtime)
                assert all(r["panels"].values()), r["panels"]
                (paced if realtime else cost).append(
                    r["fps"] if realtime else r["seconds"] / frames
                )
        out.append((name, paced, cost))
    return out


def _row(what, lo_med, ratio, goal, met):
    return f"| {what} | {lo_med} | {ratio} | {goal} | {'met' if met else 'not met'} |"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--runs", type=int, default=7, help="runs per row (at least 7)")
    p.add_argument("--frames", type=int, default=180, help="frames per window run")
    a = p.parse_args(argv)
    if a.runs < 7:
        p.error("--runs must be at least 7")
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; {_machine()}")
    print(
        f"python {sys.version.split()[0]}; T = 1 ms, {ts.Scenario().substeps} pymunk substeps "
        f"per period; {a.runs} runs per row; before: {_load()}"
    )
    print()
    print("| what | min / median | ratio (min / median) | goal | met |")
    print("|---|---|---|---|---|")
    for name, times in headless(a.runs):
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
    for name, paced, cost in window(a.runs, a.frames):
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
    print()
    print(f"after: {_load()}")


if __name__ == "__main__":
    main()
