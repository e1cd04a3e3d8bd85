"""General devices: the impedance-display design of Section III.A for any linear device.

The paper designs the coupling for one device, the mass-damper (3).  This
subpackage does the same for a device given as a transfer function, a state
space or measured frequency-response data (:mod:`~twoport.general.device`),
with what real controllers add, a computation delay and an encoder's
backward-difference velocity (:mod:`~twoport.general.sensing`): the bound
(12), the ``k_c`` interval for a given ``b_c`` and the stiffest coupling,
computed numerically on the unit circle (:mod:`~twoport.general.design`).
The true sampled-data loop of a device is the one loop of
:mod:`twoport.sampled` (its interfaces take ``device=``); its device-first
calls (:func:`closed_loop_poles`, :func:`worst_radius`,
:func:`max_stable_k_c`, :func:`simulate_quantised`, ...) are those of
:mod:`twoport.sampled.devices`, re-exported here.  For the benchmark device
every result equals the closed forms of :mod:`twoport.design`
(tests/test_general.py).
"""

from . import design, device, sensing
from .device import *  # noqa: F401,F403
from .sensing import *  # noqa: F401,F403
from .design import *  # noqa: F401,F403

#: The true loop's device-first calls, from :mod:`twoport.sampled.devices` (loaded on first
#: use: :mod:`twoport.sampled` itself imports :mod:`~twoport.general.device`).
_LOOP = (
    "device_interface",
    "Y_zoh",
    "closed_loop_matrix",
    "closed_loop_poles",
    "termination_grid",
    "worst_radius",
    "max_stable_k_c",
    "simulate_quantised",
)

__all__ = device.__all__ + sensing.__all__ + design.__all__ + list(_LOOP)


def __getattr__(name):
    if name in _LOOP:
        from ..sampled import devices

        return getattr(devices, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LOOP))
