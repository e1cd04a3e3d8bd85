"""pymunk's C functions, called directly: the engine's per-period access to chipmunk.

:class:`~twoport.toy.Engine` makes the walls' queries (the proxy's swept disc
and point queries, the nearest wall) through pymunk's cffi module
``pymunk._chipmunk`` (the device itself it integrates exactly, without pymunk): the
same C functions pymunk's queries call, without the Python
objects (``Vec2d``, query-info tuples, shape look-ups) they build, which cost
several times the C call at this size.  The numbers are the same bit for bit.
``pymunk._chipmunk`` is part of every pymunk since version 5 (the pin is 7.4.0).
"""

from __future__ import annotations

from .scene import PROXY_RADIUS

__all__ = ["c_api"]

_API = None  # (ffi, lib, the point query's callback), made on first use


def c_api():
    """pymunk's cffi module and a point-query callback that appends ``(q, gradient)``.

    The callback is chipmunk's ``cpSpacePointQueryFunc``, called by
    ``cpSpacePointQuery`` for each wall within reach in the order
    :meth:`pymunk.Space.point_query` reports them (``q = PROXY_RADIUS -
    distance`` is the proxy's penetration); its ``data`` is a handle to the
    caller's list, so engines in different threads do not share one.
    """
    global _API
    if _API is None:
        from pymunk._chipmunk import ffi, lib

        @ffi.callback("cpSpacePointQueryFunc")
        def hits(shape, point, distance, gradient, data):
            ffi.from_handle(data).append((PROXY_RADIUS - distance, gradient.x, gradient.y))

        _API = ffi, lib, hits
    return _API
