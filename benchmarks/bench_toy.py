"""Speed of the 2-D pymunk toy (twoport.toy, twoport.toy.window).

1. Headless: 10 simulated seconds at T = 1 ms with the default substeps
   (a scripted push into the block, then holding it): wall-clock time and
   the real-time factor (target: at least 50x, i.e. under 0.2 s).
2. The window (SDL_VIDEODRIVER=dummy): frames drawn per wall-clock second
   when not waiting for the frame clock (each frame simulates 1/60 s of
   the 1 kHz loop and draws it), and the achieved rate at 60 fps in real time.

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


def window(frames=600):
    from twoport.toy import window as tw
    import pygame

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
    fast = tw.run_window(max_frames=frames, events=ev, realtime=False)
    real = tw.run_window(max_frames=180, events=ev, realtime=True)
    return fast, real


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
    fast, real = window()
    print(
        f"window (dummy driver), unthrottled: {fast['frames']} frames in "
        f"{fast['seconds']:.2f} s = {fast['fps']:.0f} fps "
        f"({fast['sim_time'] / fast['seconds']:.1f} simulated s per wall-clock s)"
    )
    print(
        f"window at 60 fps in real time: {real['frames']} frames in "
        f"{real['seconds']:.2f} s = {real['fps']:.1f} fps"
    )


if __name__ == "__main__":
    main()
