"""A window session as a file: the scenario, the frame rate and the actions per frame (JSON).

The window is deterministic frame by frame: each frame simulates ``1/fps``
s, or the seconds of its ``"dt"`` action (a real-time frame's, which follow
the wall clock), so the starting scenario, ``fps``, ``hand_speed`` and the
list of actions (mouse motion and clicks in window pixels, keys, frame
times) replay the session exactly.  The file also holds the final
engine state, which :func:`twoport.toy.window.replay` compares with the
replay's own.

Format (version 1)::

    {"format": "twoport.toy recording", "version": 1,
     "scenario": {...Scenario fields; inf as "inf"; hand as [[t, x, y], ...]},
     "fps": 60, "hand_speed": 0.5, "frames": N,
     "actions": [[frame, "motion", px, py], [frame, "key", "K"], [frame, "click", px, py],
                 [frame, "dt", seconds], ...],
     "final": {"t": ..., "x_device": [x, y], "v_device": [vx, vy], "energy": ...}}

Floats are written with Python's shortest round-tripping repr (JSON numbers),
so the final state compares exactly.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from .scene import Scenario

__all__ = ["FORMAT", "encode_scenario", "decode_scenario", "save_recording", "load_recording"]

#: The ``format`` field of a recording.
FORMAT = "twoport.toy recording"
_ACTIONS = {"motion": 2, "click": 2, "key": 1, "quit": 0, "dt": 1}


def _enc(x):
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if isinstance(x, (tuple, list)):
        return [_enc(y) for y in x]
    return x


def encode_scenario(s: Scenario) -> dict:
    """The scenario as JSON-ready data (``inf`` as the string ``"inf"``)."""
    return {k: _enc(val) for k, val in s.to_dict().items()}


def decode_scenario(d: object) -> Scenario:
    """The inverse of :func:`encode_scenario` (validated by :class:`Scenario`)."""
    if not isinstance(d, dict):
        raise ValueError(f"scenario must be a JSON object, got {type(d).__name__}")
    out = {}
    for k, val in d.items():
        if val in ("inf", "-inf"):
            val = float(val)
        if k == "hand":
            val = tuple(tuple(float(c) for c in p) for p in val)
        out[k] = val
    try:
        return Scenario(**out)
    except TypeError as exc:
        raise ValueError(f"scenario: {exc}") from None


def save_recording(path, scenario, fps, hand_speed, frames, actions, final) -> Path:
    """Write a recording (see the module docstring); returns the path."""
    data = {
        "format": FORMAT,
        "version": 1,
        "scenario": encode_scenario(scenario),
        "fps": fps,
        "hand_speed": hand_speed,
        "frames": frames,
        "actions": [list(a) for a in actions],
        "final": {
            k: _enc(list(val) if isinstance(val, tuple) else val) for k, val in final.items()
        },
    }
    path = Path(path)
    path.write_text(json.dumps(data, indent=None, separators=(",", ":")) + "\n", encoding="utf-8")
    return path


def load_recording(path) -> dict:
    """Read and check a recording: ``scenario`` (a Scenario), ``fps``, ``hand_speed``, ``frames``,
    ``actions`` (tuples ``(frame, kind, *args)``), ``final`` (dict)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not a JSON recording ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("version") != 1:
        raise ValueError(f"{path}: not a {FORMAT!r} file of version 1")
    actions = []
    for a in data.get("actions", []):
        if (
            not isinstance(a, list)
            or len(a) < 2
            or a[1] not in _ACTIONS
            or len(a) != 2 + _ACTIONS[a[1]]
            or not isinstance(a[0], int)
        ):
            raise ValueError(f"{path}: bad action {a!r} (expected [frame, kind, *args])")
        actions.append(tuple(a))
    frames = data.get("frames")
    if not isinstance(frames, int) or frames < 1:
        raise ValueError(f"{path}: frames must be an integer >= 1, got {frames!r}")
    return {
        "scenario": decode_scenario(data.get("scenario")),
        "fps": data.get("fps", 60),
        "hand_speed": data.get("hand_speed", 0.5),
        "frames": frames,
        "actions": actions,
        "final": data.get("final", {}),
    }
