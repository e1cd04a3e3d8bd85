"""General devices: the impedance-display design of Section III.A for any linear device.

The paper designs the coupling for one device, the mass-damper (3).  This
subpackage does the same for a device given as a transfer function, a state
space or measured frequency-response data (:mod:`~twoport.general.device`),
with what real controllers add, a computation delay and an encoder's
backward-difference velocity (:mod:`~twoport.general.sensing`): the bound
(12), the ``k_c`` interval for a given ``b_c`` and the stiffest coupling,
computed numerically on the unit circle (:mod:`~twoport.general.design`),
and the true sampled-data loop of the device under the exact zero-order
hold (:mod:`~twoport.general.loop`).  For the benchmark device every result
equals the closed forms of :mod:`twoport.design` (tests/test_general.py).
"""

from . import design, device, loop, sensing
from .device import *  # noqa: F401,F403
from .sensing import *  # noqa: F401,F403
from .design import *  # noqa: F401,F403
from .loop import *  # noqa: F401,F403

__all__ = device.__all__ + sensing.__all__ + design.__all__ + loop.__all__
