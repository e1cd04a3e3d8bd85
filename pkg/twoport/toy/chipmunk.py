"""pymunk's C functions, called directly: the engine's per-period access to chipmunk.

:class:`~twoport.toy.Engine` makes the walls' queries (the proxy's swept disc
and point queries, the nearest wall) through pymunk's cffi module
``pymunk._chipmunk`` (the device itself it integrates exactly, without pymunk): the
same C functions pymunk's queries call, without the Python
objects (``Vec2d``, query-info tuples, shape look-ups) they build, which cost
several times the C call at this size.  The numbers are the same bit for bit.

``pymunk._chipmunk`` is private: :func:`checked_pymunk`, through which every
module of the toy imports pymunk, checks when it first loads it that every C
function, C type and private attribute the engine uses is there
(:data:`FUNCTIONS`, :data:`TYPES`, :data:`ATTRIBUTES`), and otherwise raises
one :class:`ImportError` naming what is missing and the supported pymunk
versions (:data:`SUPPORTED`, the range the ``toy`` and ``notebook`` extras
pin; tested with 7.4.0).
"""

from __future__ import annotations

from .._optional import MissingExtra, require

__all__ = ["checked_pymunk", "c_api", "SUPPORTED", "FUNCTIONS", "TYPES", "ATTRIBUTES"]

#: The pymunk releases the toy supports (pyproject.toml's ``toy`` and ``notebook`` extras).
SUPPORTED = ">=7,<8"

#: chipmunk's C functions the engine calls through ``pymunk._chipmunk.lib``.
FUNCTIONS = (
    "cpSpacePointQuery",
    "cpSpacePointQueryNearest",
    "cpSpaceSegmentQueryFirst",
)

#: The C types it builds or passes (``ffi.new``, ``ffi.callback``).
TYPES = ("cpShapeFilter *", "cpSegmentQueryInfo *", "cpPointQueryInfo *", "cpSpacePointQueryFunc")

#: pymunk's private attributes holding the C objects: (class, attribute).
ATTRIBUTES = (("Space", "_space"),)

_CHECKED: tuple | None = None  # (pymunk, ffi, lib) once checked
_API: dict[float, tuple] = {}  # proxy radius -> (ffi, lib, the point query's callback)


def _unsupported(pymunk, missing):
    """The one-line ImportError for a pymunk whose private C API lacks ``missing``."""
    version = getattr(pymunk, "version", "unknown")
    return MissingExtra(
        f"twoport.toy supports pymunk {SUPPORTED} (found {version}, whose private C module "
        f"lacks {', '.join(missing)}): pip install 'pymunk{SUPPORTED}'",
        name="pymunk",
    )


def checked_pymunk(by: str = "twoport.toy", extra: str = "toy"):
    """pymunk, once its private C module is checked to hold everything the engine uses.

    Parameters
    ----------
    by : str
        The part of the toy that needs it (named in the message when pymunk is missing).
    extra : str
        The extra that installs it (``'toy'``; ``'notebook'`` for the notebook toy).

    Returns
    -------
    module
        ``pymunk``.

    Raises
    ------
    ImportError
        Without pymunk: ``"<by> needs pymunk: pip install 'twoport[<extra>]'"``; with a pymunk
        whose private C module lacks a function, type or attribute the engine uses, one line
        naming them and the supported versions (:data:`SUPPORTED`).
    """
    global _CHECKED
    if _CHECKED is None:
        _CHECKED = _checked(require("pymunk", by, extra))
    return _CHECKED[0]


def _checked(pymunk):
    """``(pymunk, ffi, lib)`` after checking everything the engine uses."""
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
    return pymunk, ffi, lib


def c_api(radius: float):
    """pymunk's cffi module and a point-query callback that appends ``(q, gradient)``.

    The callback is chipmunk's ``cpSpacePointQueryFunc``, called by
    ``cpSpacePointQuery`` for each wall within reach in the order
    :meth:`pymunk.Space.point_query` reports them (``q = radius - distance``
    is the penetration of the proxy of that radius, the scene's
    ``PROXY_RADIUS``); its ``data`` is a handle to the caller's list, so
    engines in different threads do not share one.

    Raises
    ------
    ImportError
        Without pymunk (``pip install 'twoport[toy]'``), or with a pymunk whose private C
        module lacks a function, type or attribute the engine uses (the message names them
        and the supported versions, :data:`SUPPORTED`).
    """
    if radius not in _API:
        checked_pymunk()
        assert _CHECKED is not None
        _, ffi, lib = _CHECKED

        @ffi.callback("cpSpacePointQueryFunc")
        def hits(shape, point, distance, gradient, data):
            ffi.from_handle(data).append((radius - distance, gradient.x, gradient.y))

        _API[radius] = ffi, lib, hits
    return _API[radius]
