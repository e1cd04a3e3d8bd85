"""twoport: an executable companion to Adams & Hannaford (1998).

"A Two-Port Framework for the Design of Unconditionally Stable Haptic
Interfaces", IROS 1998.  Every numbered equation of the paper is a named
function here; see the book's equation index for the map.

Layout.  The core is flat, one module per step of the paper, numpy only for
the algebra (``import twoport`` loads numpy and the standard library only); the wings are
subpackages: :mod:`twoport.sampled` (the true sampled-data loop),
:mod:`twoport.general` (any linear device), :mod:`twoport.atlas`,
:mod:`twoport.figures` (the ``figures`` extra) and :mod:`twoport.toy` (the
``toy`` extra).  Which module may import which is written once, in ``ORDER``
of ``tests/test_layering.py``; the README's "What is where" gives each
folder a line.
"""

from .immittance import *  # noqa: F401,F403
from .llewellyn import *  # noqa: F401,F403
from .discrete import *  # noqa: F401,F403
from .device import *  # noqa: F401,F403
from .impedance import *  # noqa: F401,F403
from .admittance import *  # noqa: F401,F403
from .duality import *  # noqa: F401,F403
from .scalar import *  # noqa: F401,F403
from .design import *  # noqa: F401,F403
from .zwidth import *  # noqa: F401,F403
from .passivity import *  # noqa: F401,F403
from . import defaults  # noqa: F401
from . import (
    immittance,
    llewellyn,
    discrete,
    device,
    impedance,
    admittance,
    duality,
    scalar,
    design,
    zwidth,
    passivity,
)

__version__ = "0.1.0"

__all__ = (
    immittance.__all__
    + llewellyn.__all__
    + discrete.__all__
    + device.__all__
    + impedance.__all__
    + admittance.__all__
    + duality.__all__
    + scalar.__all__
    + design.__all__
    + zwidth.__all__
    + passivity.__all__
    + ["defaults", "sampled", "general"]  # noqa: F405 (the wings: imported on first use)
)


#: The wings imported when first used: the sampled-data loop and the general devices.
_LAZY = ("sampled", "general")


def __getattr__(name):
    """``twoport.sampled`` and ``twoport.general`` are imported when first used (PEP 562):
    ``import twoport`` (and the CLI's process) pays for numpy and the core only, and scipy is
    loaded only by what needs it; ``from twoport import sampled`` and ``twoport.sampled.X``
    work as before."""
    if name in _LAZY:
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
