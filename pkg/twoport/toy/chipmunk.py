"""pymunk's C functions, called directly: the engine's per-period access to chipmunk.

:class:`~twoport.toy.Engine` steps its space with chipmunk's ``cpSpaceStep`` and
reads and writes the device's position and velocity, the held force, the hand
and the walls' queries through pymunk's cffi module ``pymunk._chipmunk``: the
same C functions pymunk's properties and queries call, without the Python
objects (``Vec2d``, query-info tuples, shape look-ups) they build, which cost
several times the C call at this size.  The numbers are the same bit for bit.

``pymunk._chipmunk`` is private: :func:`c_api` checks, when it first loads it,
that every C function, C type and private attribute the engine uses is there
(:data:`FUNCTIONS`, :data:`TYPES`, :data:`ATTRIBUTES`), and otherwise raises one
:class:`ImportError` naming what is missing and the supported pymunk versions
(:data:`SUPPORTED`, the range the ``toy`` extra pins; tested with 7.4.0).
"""

from __future__ import annotations

from .._optional import MissingExtra, require
from .scene import PROXY_RADIUS

__all__ = ["c_api", "SUPPORTED", "FUNCTIONS", "TYPES", "ATTRIBUTES"]

#: The pymunk releases the toy supports (pyproject.toml's ``toy`` and ``notebook`` extras).
SUPPORTED = ">=7,<8"

#: chipmunk's C functions the engine calls through ``pymunk._chipmunk.lib``.
FUNCTIONS = (
    "cpSpaceStep",
    "cpSpaceSetGravity",
    "cpSpacePointQuery",
    "cpSpacePointQueryNearest",
    "cpSpaceSegmentQueryFirst",
    "cpBodyGetPosition",
    "cpBodySetPosition",
    "cpBodyGetVelocity",
    "cpBodySetVelocity",
)

#: The C types it builds or passes (``ffi.new``, ``ffi.callback``).
TYPES = ("cpShapeFilter *", "cpSegmentQueryInfo *", "cpPointQueryInfo *", "cpSpacePointQueryFunc")

#: pymunk's private attributes holding the C objects: (class, attribute).
ATTRIBUTES = (("Space", "_space"), ("Body", "_body"))

_API = None  # (ffi, lib, the point query's callback), made on first use


def _unsupported(pymunk, missing):
    """The one-line ImportError for a pymunk whose private C API lacks ``missing``."""
    version = getattr(pymunk, "version", "unknown")
    return MissingExtra(
        f"twoport.toy supports pymunk {SUPPORTED} (found {version}, whose private C module "
        f"lacks {', '.join(missing)}): pip install 'pymunk{SUPPORTED}'",
        name="pymunk",
    )


def _checked_api():
    """``(ffi, lib)`` of ``pymunk._chipmunk`` after checking everything the engine uses."""
    pymunk = require("pymunk", "twoport.toy", "toy")
    try:
        chipmunk = require("pymunk._chipmunk", "twoport.toy", "toy")
        ffi, lib = chipmunk.ffi, chipmunk.lib
    except (ImportError, AttributeError):
        raise _unsupported(pymunk, ["pymunk._chipmunk.ffi/lib"]) from None
    missing = [f for f in FUNCTIONS if not hasattr(lib, f)]
    for t in TYPES:
        try:
            ffi.typeof(t)
        except Exception:  # cffi's ffi.error (a CDefError for an unknown type)
            missing.append(t)
    for cls, attr in ATTRIBUTES:
        try:
            obj = getattr(pymunk, cls)(1.0, 1.0) if cls == "Body" else getattr(pymunk, cls)()
            getattr(obj, attr)
        except Exception:
            missing.append(f"{cls}.{attr}")
    if missing:
        raise _unsupported(pymunk, missing)
    return ffi, lib


def c_api():
    """pymunk's cffi module and a point-query callback that appends ``(q, gradient)``.

    The callback is chipmunk's ``cpSpacePointQueryFunc``, called by
    ``cpSpacePointQuery`` for each wall within reach in the order
    :meth:`pymunk.Space.point_query` reports them (``q = PROXY_RADIUS -
    distance`` is the proxy's penetration); its ``data`` is a handle to the
    caller's list, so engines in different threads do not share one.

    Raises
    ------
    ImportError
        Without pymunk (``pip install 'twoport[toy]'``), or with a pymunk whose private C
        module lacks a function, type or attribute the engine uses (the message names them
        and the supported versions, :data:`SUPPORTED`).
    """
    global _API
    if _API is None:
        ffi, lib = _checked_api()

        @ffi.callback("cpSpacePointQueryFunc")
        def hits(shape, point, distance, gradient, data):
            ffi.from_handle(data).append((PROXY_RADIUS - distance, gradient.x, gradient.y))

        _API = ffi, lib, hits
    return _API
