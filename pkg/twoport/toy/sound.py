"""Sound for the window: the actuator force through pygame's mixer, so a buzz is heard as one.

The window feeds each frame's periods (:meth:`Sound.feed`); the force is
held over each period as the device feels it (a zero-order hold up to the
mixer's 22.05 kHz), high-passed at 20 Hz so that a steady push is silent
and a 50-170 Hz contact buzz is heard at its own pitch.  Off by default;
:meth:`Sound.toggle` starts the mixer on first use and reports, instead of
failing, when there is none (no audio device; SDL_AUDIODRIVER=dummy has one).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Sound"]


class Sound:
    """The force signal through pygame's mixer (22.05 kHz, mono): held samples, high-passed."""

    RATE = 22050

    def __init__(self, pygame):
        self.pg, self.on, self.ok, self.mean, self.phase = pygame, False, None, 0.0, 0.0

    def toggle(self):
        if self.ok is None:
            try:
                self.pg.mixer.init(self.RATE, -16, 1, 512)
                self.ok = self.pg.mixer.get_init() is not None
            except Exception:  # noqa: BLE001 - no audio device, or no mixer module at all
                self.ok = False
        self.on = self.ok and not self.on
        return "sound on" if self.on else ("sound off" if self.ok else "no sound: no mixer here")

    def feed(self, F, T):
        """Queue one frame of the force ``F`` (N, per period of ``T`` s)."""
        if not self.on or len(F) == 0:
            return
        n = int((self.phase + len(F) * T) * self.RATE)
        idx = np.minimum(((np.arange(n) / self.RATE - self.phase) / T).astype(int), len(F) - 1)
        self.phase = self.phase + len(F) * T - n / self.RATE
        a = math.exp(-2 * math.pi * 20.0 / self.RATE)  # a 20 Hz high-pass: the buzz, not the push
        x = np.asarray(F, dtype=float)[np.maximum(idx, 0)]
        out = np.empty(n)
        m = self.mean
        for k in range(n):
            m = a * m + (1 - a) * x[k]
            out[k] = x[k] - m
        self.mean = m
        pcm = (np.clip(out / 10.0, -1, 1) * 12000).astype(np.int16)
        ch = self.pg.mixer.Channel(0)
        snd = self.pg.mixer.Sound(buffer=pcm.tobytes())
        if not ch.get_busy():
            ch.play(snd)
        elif ch.get_queue() is None:
            ch.queue(snd)
