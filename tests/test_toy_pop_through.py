"""Penalty-wall pop-through (twoport.toy.pop_through): the penalty proxy crosses the thin slanted
wall, the god-object proxy never does; the geometry helpers agree with twoport.toy.WALLS."""

import numpy as np
import pytest

from twoport import toy


def test_slant_geometry():
    W = np.array(toy.WALLS["slant"])
    d = toy.slant_side(W)
    # the four corners lie +-half the thickness from the mid-plane (8.49 mm thick)
    assert np.sort(np.abs(d)) == pytest.approx([0.0042426] * 4, abs=1e-6)
    assert np.linalg.norm(toy.pop_through.SLANT_NORMAL) == pytest.approx(1.0)


@pytest.mark.parametrize("grip", ["stiff", "firm"])
def test_penalty_proxy_pops_through_rigid_proxy_does_not(grip):
    pen = toy.run(toy.pop_through_scenario("penalty", grip))
    rig = toy.run(toy.pop_through_scenario("rigid", grip))
    # both start on the near side, 12 mm before the mid-plane
    assert toy.slant_side(pen.x_proxy[0]) == pytest.approx(-0.012)
    # penalty: the proxy ends beyond the wall's far face (+4.24 mm) plus its own radius
    far = 0.0042426 + toy.PROXY_RADIUS
    assert toy.slant_side(pen.x_proxy[-1]) > far
    # god-object: the proxy never passes the near face (stays at -(4.24 + 4) mm)
    side = toy.slant_side(rig.x_proxy)
    assert side.max() == pytest.approx(-far, abs=1e-5)
    # the actuator was at its limit in both: F_max does not bound the coupling's push on the proxy
    for tr in (pen, rig):
        assert np.hypot(*tr.F_device.T).max() == pytest.approx(tr.scenario.F_max)


def test_light_grip_cannot_push_through():
    """With the light grip the saturated actuator holds the hand back: no pop-through."""
    tr = toy.run(toy.pop_through_scenario("penalty", "light"))
    assert toy.slant_side(tr.x_proxy).max() < 0


def test_pop_through_validation():
    with pytest.raises(ValueError, match="grip"):
        toy.pop_through_scenario(grip="iron")
    with pytest.raises(ValueError, match="depth"):
        toy.pop_through_scenario(depth=-1.0)
