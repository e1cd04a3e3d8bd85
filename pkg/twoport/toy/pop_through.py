"""Penalty-wall pop-through: why haptic rendering keeps a god-object.

A penalty wall pushes the proxy back with ``k_w q`` (``q``: how deep the
proxy's disc is in the wall) along the normal of the *nearest* face.  The
proxy is pushed in by the coupling, ``k_c s + b_c (v_d - v_e)``, and nothing
limits that force: the actuator limit ``F_max`` acts on the device, not on
the virtual proxy.  A stiff grip drags the real device through the wall
(the actuator saturates at ``F_max`` and cannot hold the hand), the coupling
stretches, the proxy sinks deeper, and once its centre passes the wall's
mid-plane the nearest face is the far one: the penalty force turns round
and pushes the proxy *out of the far side*.  The proxy has popped through
a wall thinner than twice its radius plus the stretch's share.

The rigid wall of :class:`twoport.toy.Engine` is a god-object: the proxy
is a constrained point that moves only by swept, collision-checked steps,
so it stays on the face it touched whatever the stretch (and renders the
stretch as force, up to ``F_max``).  This is the reason god-objects exist
(Zilles and Salisbury, 1995): a penalty method has no memory of which side
the proxy came from.

:func:`pop_through_scenario` is the scripted push through the thin slanted
wall (:data:`twoport.toy.WALLS` ``'slant'``, 8.5 mm thick);
:func:`slant_side` is the signed distance (m) of points from its mid-plane,
negative on the side the hand starts.  With the stiff or the firm grip the
penalty proxy ends on the far side, the god-object proxy stays on the
face; with the light grip the actuator holds the hand back and neither pops
(``tests/test_toy_pop_through.py``).
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from .scene import GRIPS, WALLS, Scenario

__all__ = ["SLANT_CENTRE", "SLANT_NORMAL", "slant_side", "pop_through_scenario"]

_W = np.array(WALLS["slant"], dtype=float)
#: The slanted wall's centre (m).
SLANT_CENTRE = tuple(_W.mean(axis=0))
_t = (_W[2] - _W[1]) / np.linalg.norm(_W[2] - _W[1])
#: Unit normal of the slanted wall's long faces, pointing from the lower-right side (where the
#: hand starts) to the upper-left.
SLANT_NORMAL = (float(-_t[1]), float(_t[0]))


def slant_side(points) -> np.ndarray:
    """Signed distance (m) of ``points`` (..., 2) from the slanted wall's mid-plane (< 0: the start
    side)."""
    p = np.asarray(points, dtype=float)
    return (p - np.asarray(SLANT_CENTRE)) @ np.asarray(SLANT_NORMAL)


def pop_through_scenario(
    environment: str = "penalty",
    grip="stiff",
    start: float = 0.012,
    depth: float = 0.025,
    duration_move: float = 0.6,
    hold: float = 0.6,
    **params,
) -> Scenario:
    """The hand moves across the slanted wall, from ``start`` (m) before its mid-plane to ``depth``
    (m) beyond it in ``duration_move`` (s), then holds for ``hold`` (s).

    ``grip`` names one of :data:`twoport.toy.GRIPS` or is a
    :class:`~twoport.sampled.Human`; other keyword arguments are
    :class:`Scenario` fields (default: the impedance display with the bound's
    coupling (12)).
    """
    g = GRIPS[grip] if isinstance(grip, str) and grip in GRIPS else grip
    if not hasattr(g, "k_h"):
        raise ValueError(f"grip must be one of {list(GRIPS)} or a Human, got {grip!r}")
    start = v.positive("start", start, "m")
    depth = v.positive("depth", depth, "m")
    duration_move = v.positive("duration_move", duration_move, "s")
    hold = v.nonnegative("hold", hold, "s")
    c, n = np.asarray(SLANT_CENTRE), np.asarray(SLANT_NORMAL)
    a, b = c - start * n, c + depth * n
    T = params.get("T", Scenario.T)
    total = T * round((duration_move + hold) / T)
    return Scenario(
        environment=environment,
        m_h=g.m_h,
        b_h=g.b_h,
        k_h=g.k_h,
        hand=((0.0, float(a[0]), float(a[1])), (duration_move, float(b[0]), float(b[1]))),
        duration=total,
        **params,
    )
