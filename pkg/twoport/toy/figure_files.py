"""The toy chapter's figure files, written by ``python -m twoport figures`` (``make figures``).

* ``toy_push.gif``: :func:`twoport.toy.plots.push_animation` of the
  scripted push with the light grip at ``k_c,max`` and ``2 k_c,max`` of (12)
  (the bound's ``b_c``), 1 s of simulated time in 84 frames of 12 periods,
  each shown 60 ms (16 fps; GIF delays are hundredths of a second): 0.2x
  real time;
* ``toy_window.png``: the window's screenshot at the end of the committed
  recording :data:`TOUR` (:func:`twoport.toy.replay.replay`, headless),
  scaled to the book's column (:data:`WIDTH_PX`): the page shows it at its
  natural size, the window itself is 1280 x 800.

Both are written only when their bytes change
(:func:`twoport.figures.write_if_changed`), and both are deterministic: the
same library gives the same bytes (the tests render them over copies of the
committed files, which are then not rewritten).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["TOUR", "FILENAMES", "write_toy_figures"]

#: The committed recording whose last frame is the chapter's window screenshot.
TOUR = Path(__file__).resolve().parent / "data" / "window_tour.json"
#: Width of the chapter's window screenshot (px): the book's column, as the library's figures.
WIDTH_PX = 660
#: The files :func:`write_toy_figures` writes, in order.
FILENAMES = ("toy_push.gif", "toy_window.png")


def _push_gif(path):
    from ..design import max_stiffness_coupling
    from ..defaults import IMPEDANCE as p
    from .plots import push_animation
    from .scene import push_scenario
    from .trace import run

    best = max_stiffness_coupling(p["m"], p["b"], p["T"])
    runs = [
        run(push_scenario("impedance", "light", "rigid", k_c=f * best.k_c_max, b_c=best.b_c))
        for f in (1.0, 2.0)
    ]
    labels = [
        f"$k_c = k_{{c,\\max}}$: {runs[0].verdict}",
        f"$k_c = 2\\,k_{{c,\\max}}$: {runs[1].verdict}",
    ]
    push_animation(runs, path, labels=labels, t0=0.35, t1=1.35, frame_dt=0.0125, fps=16, dpi=55)


def _window_png(path):
    from ..figures.output import write_if_changed
    from .replay import replay

    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "window.png"
        out = replay(TOUR, screenshot=shot)
        if not out["identical"]:
            raise RuntimeError(f"the replay of {TOUR} no longer ends where it was recorded")
        import pygame

        full = pygame.image.load(str(shot))
        w, h = full.get_size()
        small = pygame.transform.smoothscale(full, (WIDTH_PX, round(h * WIDTH_PX / w)))
        scaled = Path(tmp) / "scaled.png"
        pygame.image.save(small, str(scaled))
        write_if_changed(path, scaled.read_bytes())


def write_toy_figures(out_dir) -> list[Path]:
    """Write the toy chapter's figures into ``out_dir`` (created if missing); returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / name for name in FILENAMES]
    _push_gif(paths[0])
    _window_png(paths[1])
    return paths
