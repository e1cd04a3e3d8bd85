"""twoport: an executable companion to Adams & Hannaford (1998).

"A Two-Port Framework for the Design of Unconditionally Stable Haptic
Interfaces", IROS 1998.  Every numbered equation of the paper is a named
function here; see the book's equation index for the map.

Layers (each imports only from those above it):

1. :mod:`twoport.immittance`, :mod:`twoport.llewellyn` -- two-port algebra, eqs. (1)-(2)
2. :mod:`twoport.discrete` -- z-grid, Tustin, rectangular rule, ZOH (5)
3. :mod:`twoport.device`, :mod:`twoport.impedance`, :mod:`twoport.admittance` -- eqs. (3)-(21)
4. :mod:`twoport.duality`, :mod:`twoport.design`, :mod:`twoport.zwidth`,
   :mod:`twoport.passivity`, :mod:`twoport.sampled` (the true sampled-data loop)
5. :mod:`twoport.cli`, :mod:`twoport.figures` (matplotlib), :mod:`twoport.toy` (pymunk)
"""
from .immittance import *  # noqa: F401,F403
from .llewellyn import *  # noqa: F401,F403
from .discrete import *  # noqa: F401,F403
from .device import *  # noqa: F401,F403
from .impedance import *  # noqa: F401,F403
from .admittance import *  # noqa: F401,F403
from .duality import *  # noqa: F401,F403
from .design import *  # noqa: F401,F403
from .zwidth import *  # noqa: F401,F403
from .passivity import *  # noqa: F401,F403
from . import defaults  # noqa: F401
from . import sampled  # noqa: F401  (the true sampled-data loop; not star-imported)
from . import immittance, llewellyn, discrete, device, impedance, admittance, duality, design, zwidth, passivity

__version__ = "0.1.0"

__all__ = (
    immittance.__all__ + llewellyn.__all__ + discrete.__all__ + device.__all__
    + impedance.__all__ + admittance.__all__ + duality.__all__ + design.__all__
    + zwidth.__all__ + passivity.__all__ + ["defaults", "sampled"]
)
