"""Replaying a recorded window session headless: ``python -m twoport.toy --replay FILE``.

:func:`replay` runs the window on a recording (:mod:`twoport.toy.recording`)
with the same starting scenario, frame rate and actions per frame, without
waiting for the clock, and writes the trace (CSV, one row per period) and a
screenshot (PNG).  Since a frame always simulates ``1/fps`` s, the replay is
the session itself: the final engine state must equal the recording's
exactly, and :func:`replay` says whether it does.  :func:`main` is the entry
point of ``python -m twoport.toy`` (window, ``--record``, ``--replay``).
"""

from __future__ import annotations

import os
from dataclasses import replace

from .recording import load_recording
from .scene import GRIPS, Scenario
from .window import default_coupling, run_window

__all__ = ["replay", "main"]


def replay(path, trace=None, screenshot=None) -> dict:
    """Replay a recording (:mod:`twoport.toy.recording`) headless: same actions, same frames.

    Writes the trace (CSV) and the screenshot (PNG) when given.  Returns
    :func:`run_window`'s dict plus ``identical``: whether the final engine
    state equals the recording's exactly.
    """
    rec = load_recording(path)
    out = run_window(
        rec["scenario"],
        max_frames=rec["frames"],
        fps=rec["fps"],
        hand_speed=rec["hand_speed"],
        actions=rec["actions"],
        realtime=False,
        screenshot=screenshot,
        trace=trace,
    )
    st = out["state"]
    want = rec["final"]
    got = {k: (list(st[k]) if isinstance(st[k], tuple) else st[k]) for k in want}
    out["identical"] = bool(want) and got == want
    return out


def main(argv=None) -> int:  # pragma: no cover - interactive
    """Entry point of ``python -m twoport.toy``: open the window (needs a display, or
    ``SDL_VIDEODRIVER=dummy``), or replay a recording headless (``--replay``)."""
    import argparse
    from pathlib import Path

    p = argparse.ArgumentParser(
        prog="python -m twoport.toy", description="Push a haptic device against virtual walls."
    )
    p.add_argument("--display", choices=("impedance", "admittance"), default="impedance")
    p.add_argument("--environment", choices=("rigid", "penalty"), default="rigid")
    p.add_argument("--grip", choices=list(GRIPS), default="firm")
    p.add_argument("--frames", type=int, default=None, help="stop after this many frames")
    p.add_argument("--screenshot", default=None, help="save the window to this PNG at the end")
    p.add_argument("--record", default=None, help="write the session to this JSON file")
    p.add_argument("--replay", default=None, help="replay this recording headless")
    p.add_argument("--out", default=".", help="with --replay: folder for <name>.csv and .png")
    a = p.parse_args(argv)
    if a.replay is not None:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
        stem = Path(a.out) / Path(a.replay).stem
        try:
            out = replay(a.replay, trace=f"{stem}.csv", screenshot=a.screenshot or f"{stem}.png")
        except (OSError, ValueError) as exc:
            print(f"error: {exc}")
            return 2
        print(
            f"{out['frames']} frames, {out['sim_time']:.3f} s simulated; wrote {stem}.csv and "
            f"{a.screenshot or f'{stem}.png'}; replay "
            f"{'identical to' if out['identical'] else 'DIFFERS from'} the recording"
        )
        return 0 if out["identical"] else 1
    g = GRIPS[a.grip]
    s = Scenario(
        display=a.display,
        environment=a.environment,
        m_h=g.m_h,
        b_h=g.b_h,
        k_h=g.k_h,
        hand=((0.0, -0.02, 0.0),),
        duration=0.5,
        b_c=1.0 if a.display == "admittance" else None,
    )
    s = replace(s, **default_coupling(s))
    out = run_window(s, max_frames=a.frames, screenshot=a.screenshot, record=a.record)
    print(f"{out['frames']} frames, {out['sim_time']:.2f} s simulated, {out['fps']:.1f} fps")
    return 0
