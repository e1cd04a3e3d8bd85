"""Speed of the 2-D pymunk toy (twoport.toy, twoport.toy.window).

1. Headless: 10 simulated seconds at T = 1 ms with the default substeps
   (a scripted push into the block, then holding it): wall-clock time and
   the real-time factor (target: at least 50x, i.e. under 0.2 s).
2. The window (SDL_VIDEODRIVER=dummy) with every panel on: frames drawn per
   wall-clock second when not waiting for the frame clock (each frame
   simulates 1/60 s of the 1 kHz loop and draws the scene and the panels),
   and the achieved rate at 60 fps paced (target: 60, printed as a ratio).

Run: .venv/bin/python benchmarks/bench_toy.py
"""

import os
import statistics
import sys
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")

from twoport import toy as ts  # noqa: E402


def headless(repeats=7):
    rows = []
    for name, s in [
        (
            "impedance, firm grip, rigid wall",
            ts.push_scenario("impedance", "firm", "rigid", hold=9.5),
        ),
        (
            "impedance, firm grip, penalty wall",
            ts.push_scenario("impedance", "firm", "penalty", hold=9.5),
        ),
        (
            "admittance, stiff grip, penalty wall",
            ts.push_scenario("admittance", "stiff", "penalty", b_c=80.0, hold=9.5),
        ),
        ("free space (hand still)", ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=10.0)),
    ]:
        s = ts.Scenario(**{**s.to_dict(), "duration": 10.0})
        times, cpu = [], []
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            ts.run(s)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        best, med = min(times), statistics.median(times)
        rows.append((name, best, med, min(cpu), s.duration / med))
    return rows


def window(repeats=7, frames=120):
    """The window with every panel on (the default), pushed into the block.

    Two settings: the bound's coupling with the firm grip (a steady contact) and twice the bound's
    spring with the light grip (a buzzing contact: the force-penetration plot and the bands are
    full).  The coupling maps are computed once before timing (the window computes a map in a
    background thread when the grip or the wall changes; here they stay).  Returns, per setting,
    the unthrottled frames per second and the achieved rate at 60 fps paced, median of
    ``repeats`` runs of ``frames`` frames each.
    """
    import pygame

    from twoport import max_stiffness_coupling
    from twoport.toy import window as tw
    from twoport.toy.coupling_map import coupling_map

    best = max_stiffness_coupling(0.1, 1.0, 1e-3)
    light = ts.GRIPS["light"]
    settings = {
        "k_c,max, firm grip": ts.Scenario(hand=((0.0, -0.02, 0.0),), duration=0.5),
        "2 k_c,max, light grip (buzz)": ts.Scenario(
            hand=((0.0, -0.02, 0.0),),
            duration=0.5,
            k_c=2 * best.k_c_max,
            b_c=best.b_c,
            m_h=light.m_h,
            b_h=light.b_h,
            k_h=light.k_h,
        ),
    }
    ev = [
        (
            0,
            pygame.event.Event(
                pygame.MOUSEMOTION,
                pos=tw.to_pixels(ts.PUSH_FACE_X + 0.001, 0.0),
                rel=(0, 0),
                buttons=(0, 0, 0),
            ),
        )
    ]
    rows = []
    for name, s in settings.items():
        coupling_map(s)  # the map the window shows, cached
        fast, cpu = [], []
        for _ in range(repeats):
            c0 = time.process_time()
            fast.append(tw.run_window(s, max_frames=frames, events=ev, realtime=False))
            cpu.append(frames / (time.process_time() - c0))
        paced = [
            tw.run_window(s, max_frames=frames, events=ev, realtime=True) for _ in range(repeats)
        ]
        assert all(all(r["panels"].values()) for r in fast + paced)
        rows.append(
            (
                name,
                statistics.median(r["fps"] for r in fast),
                statistics.median(cpu),
                statistics.median(r["fps"] for r in paced),
            )
        )
    return rows


def main():
    print(
        f"python {sys.version.split()[0]}; T = 1 ms, "
        f"{ts.Scenario().substeps} pymunk substeps per period"
    )
    print("headless, 10 simulated seconds (wall clock: best and median of 7; CPU time: best):")
    for name, best, med, cpu, factor in headless():
        print(
            f"  {name:40s} best {best:6.3f} s, median {med:6.3f} s, CPU {cpu:6.3f} s "
            f"-> {factor:5.0f}x real time (median)"
        )
    print("window (dummy driver), every panel on, median of 7 runs of 120 frames:")
    print("  (unthrottled: frames per wall-clock second and per CPU second of this process;")
    print("   on a shared machine the CPU rate is the headroom, the paced rate what a user sees)")
    for name, fast, cpu, paced in window():
        print(
            f"  {name:30s} unthrottled {fast:6.1f} fps ({cpu:6.1f} per CPU s) | "
            f"paced at 60: {paced:5.1f} fps = {paced / 60:.3f} x 60"
        )


if __name__ == "__main__":
    main()
