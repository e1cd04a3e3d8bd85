"""A push along a line into a virtual wall: the library's true loop driven by a moving hand.

This is the engine of the book's in-page toy (``book/push``).  The page runs
its JavaScript twin, ``window.twoportToy.simulate`` in
``book/_static/twoport_toy.js``, written with the same arithmetic; the
browser test holds the two equal.  Everything here is the loop of
:mod:`twoport.sampled` (its docstring is the reference) with two additions
that a reader's push needs: a *moving* hand anchor and a *unilateral* wall
(contact begins and ends).

The loop, precisely
-------------------
*Positions.*  One axis, metres.  ``x_d`` is the device (handle) position,
``a(t)`` the hand anchor, ``wall`` the wall surface; the device approaches
the wall from below (``x_d < wall`` is free space).

*Device and grip (continuous).*  The device of (3) with the hand mass
rigidly on the handle, ``M = m + m_h``, and the grip a spring ``k_h`` and a
damper ``b_h`` from the anchor::

    M dv/dt = -b v + k_h (a - x_d) + b_h (da/dt - v) - F_d(t).

*Hand (sampled, then linear).*  The waypoints ``hand = [[t, x], ...]`` (times
strictly increasing) are linear between them and constant before the
first and after the last.  The simulation uses the anchor values at the
sample instants, ``a_k = a(k T)`` (``numpy.interp``), and moves the anchor
linearly from ``a_k`` to ``a_{k+1}`` within each period, at
``r_k = (a_{k+1} - a_k)/T``.  This *is* the waypoint path when every
waypoint time is a multiple of ``T``; otherwise it is the path's linear
interpolant on the sample grid (the corners are rounded within one period).
The reason: with a constant anchor velocity ``r_k`` over the period, the
relative coordinates ``e = x_d - a``, ``w = v - r_k`` obey the library's
grip-to-a-fixed-anchor plant exactly, ``M dw/dt = -(b + b_h) w - k_h e -
(F_d + b r_k)``, with the held input ``F_d + b r_k``: the period is
integrated *exactly* by the library's zero-order-hold discretisation
(:func:`twoport.sampled.plant_zoh`, the matrix exponential), no new
discretisation.

*Controller (every T).*  At ``t_k = k T`` it samples the device velocity
``v_k`` and keeps ``xh``, the device position as the coupling (8) knows it:
``xh_0 = x_d(0)``, ``xh_{k+1} = xh_k + T v_k`` (the rectangular rule, as the
library).  The coupling's far end is a massless proxy ``p``:

- *free space* (``wall=None``): the proxy is the device, ``p = xh``;
  ``F_d = 0`` (the library's ``free`` environment).
- *in contact with the wall*: the controller state is the library's, ``xc =
  [s, q]``: the spring extension ``s_k = xh_k - wall - q_k`` and the proxy's depth in
  the wall ``q = p - wall`` (0 for a rigid wall), and ``F_d`` and ``q_{k+1}`` are the
  library's control law itself, the rows of
  :func:`twoport.sampled.controllers.linear_step` (the matrices of
  ``controllers.step``) for the ``rigid`` environment (``k_w`` None or inf:
  ``F_d = k_c s + b_c v_k``) or the ``wall`` environment (``K_e = k_w``, ``B_e = 0``, the
  trapezoidal rule: ``v_e = (k_c s - k_w q + b_c v_k)/(b_c + k_w T/2)``, ``F_d = k_c s +
  b_c (v_k - v_e)``, ``q_{k+1} = q_k + T v_e``).  At a sample with ``q_k <= 0`` (the
  proxy is not in the wall) the proxy is released to ``p_k = min(xh_k, wall)``, i.e.
  ``q_k = 0``, and contact is ``xh_k > wall``; outside contact ``F_d = 0`` and ``p = xh``.

*Actuator.*  The force held is limited to ``|F_d| <= F_max`` (default
:data:`F_MAX`, the window's), as a real device saturates: past the bound the
push buzzes, bounded, instead of flying away.  The limit acts on the held force
only; the controller's state is the coupling's, as in the window's engine.

The force ``F_d`` is held on ``[t_k, t_{k+1})`` (exact zero-order hold, no
computational delay: ``delay=0`` of the library).  In contact and below the limit the loop is
therefore the library's loop term for term, and its growth rate is that of
:func:`twoport.sampled.closed_loop_poles`; the tests check it.  The wall
is unilateral in position, not in force: a device leaving the wall fast
feels the coupling damper pull for the samples it is still "in" (as a
real coupling does).

Initial state: the device at rest at the hand, ``x_d(0) = a(0)``, ``v = 0``.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _validate as v

# The library's exact discretisation, control law and closed loop: the one place this module
# reaches into the sampled-data loop.
from ..sampled import Environment, ImpedanceInterface
from ..sampled.controllers import grid_interface, linear_step
from ..sampled.loop import _EQ_TOL
from ..sampled.loop import assemble as _assemble
from ..sampled.loop import metrics as _metrics
from ..sampled.plant import loop_plant as _plant
from ..sampled.plant import zoh_plant as _plant_batch
from .scene import Scenario

__all__ = ["line_trace", "stability_map", "MAX_SAMPLES", "F_MAX", "MARGINAL"]

#: Longest trace, in samples (a guard against a typo in ``duration`` or ``T``).
MAX_SAMPLES = 2_000_000

#: The actuator's force limit by default (N): the window's and the notebook toy's
#: (:class:`twoport.toy.Scenario`'s ``F_max``).
F_MAX = Scenario.F_max

#: A mode with ``| |z| - 1 | < MARGINAL`` is on the unit circle (marginal): the tolerance within
#: which the library's :func:`twoport.sampled.closed_loop_poles` takes an eigenvalue for the
#: equilibrium at ``z = 1``; its rate is reported as exactly 0 (neither decays nor grows).
MARGINAL = _EQ_TOL

#: The message of a trace that left the doubles (only possible with ``F_max = inf``).
NOT_FINITE = (
    "the trace is not finite for these parameters: the loop grew past the doubles"
    " (an unlimited actuator, F_max = inf, past the stability limit); a finite F_max bounds it"
)

_HAND = "hand must be a non-empty list of [t, x] waypoints (s, m)"


def _hand(hand):
    """Waypoints as two float arrays ``(t, x)``; ValueError naming ``hand`` otherwise.

    Each waypoint is a pair of real numbers (not text, not a bool: the library's
    :mod:`~twoport._validate` rule for a number), so that the page's twin, which receives
    JSON, can apply the very same rule.
    """
    if isinstance(hand, np.ndarray):
        hand = hand.tolist()
    if not isinstance(hand, (list, tuple)) or not hand:
        raise ValueError(_HAND)
    for i, h in enumerate(hand):
        if isinstance(h, np.ndarray):
            h = h.tolist()
        if not isinstance(h, (list, tuple)) or len(h) != 2:
            raise ValueError(f"{_HAND}: waypoint {i} is not a [t, x] pair")
        if not (v._is_real(h[0]) and v._is_real(h[1])):
            raise ValueError(f"{_HAND}: waypoint {i} must hold two real numbers")
    try:
        h = np.array([[float(a), float(b)] for a, b in hand])
    except OverflowError:  # an int beyond the doubles
        h = np.array([math.nan])
    if not np.all(np.isfinite(h)):
        raise ValueError("hand waypoints must be finite numbers")
    if np.any(np.diff(h[:, 0]) <= 0):
        raise ValueError("hand waypoint times must be strictly increasing")
    return h[:, 0].copy(), h[:, 1].copy()


def _wall(wall, k_w):
    if wall is None:
        if k_w is not None:
            raise ValueError(
                "k_w applies only with a wall position: without a wall the line is free space"
            )
        return None, math.inf
    wall = v.finite_real("wall", wall)
    k_w = math.inf if k_w is None else v.positive_or_inf("k_w", k_w, "N/m")
    return wall, k_w


def _contact_rows(m, b, T, k_c, b_c, k_w):
    """The coupling (8) against the wall in contact, as the rows of the library's control law.

    :func:`twoport.sampled.controllers.linear_step` of the ``rigid`` (``k_w`` inf) or
    ``wall`` (``K_e = k_w``) environment, the controller state ``xc = [s, q]``
    (``[s]`` for the rigid wall) and the input ``y = [x, v, F_meas]``; returned as
    the floats ``(c_s, c_q, d_x, d_v)`` of ``F_d`` and ``(a_s, a_q, b_x, b_v)`` of
    ``q[k+1]`` (the velocity display does not read ``F_meas``: its column is 0).
    The page's twin reads the same rows off its twin of the step, on the same unit
    vectors, so the two hold the same numbers.
    """
    iface = ImpedanceInterface(m, b, T, k_c, b_c)
    env = Environment.rigid() if math.isinf(k_w) else Environment.wall(k_w)
    Ac, Bc, Cc, Dc, Ec, Fe = linear_step(iface, env)
    assert Dc[2] == 0.0
    if Ac.shape[0] == 1:  # rigid: no wall state (v_e = 0), q stays 0
        return (float(Cc[0]), 0.0, float(Dc[0]), float(Dc[1])), (0.0, 0.0, 0.0, 0.0)
    return (
        (float(Cc[0]), float(Cc[1]), float(Dc[0]), float(Dc[1])),
        (float(Ac[1, 0]), float(Ac[1, 1]), float(Bc[1, 0]), float(Bc[1, 1])),
    )


def line_trace(m, b, T, k_c, b_c, m_h, b_h, k_h, wall, hand, duration, k_w=None, F_max=F_MAX):
    """Push the device along a line into a virtual wall through the coupling (8), the true loop.

    Semantics in the module docstring.  Every value is sampled at
    ``t_k = k T``, ``k = 0 .. round(duration/T)`` (Python's ``round``: half to even).
    Every magnitude lies in the library's band ``[1e-20, 1e20]`` (or is 0 where 0 is
    allowed), see :mod:`twoport._validate`.

    Parameters
    ----------
    m : float in (0, inf)
        Device mass (kg).
    b : float in [0, inf)
        Device damping (N s/m).
    T : float in (0, inf)
        Sample period (s).
    k_c : float in [0, inf)
        Coupling stiffness (N/m).
    b_c : float in (0, inf)
        Coupling damping (N s/m).
    m_h, b_h, k_h : float in [0, inf)
        Grip: hand mass on the handle (kg), damper (N s/m) and spring (N/m) to the hand anchor.
    wall : float or None
        Wall surface position (m), approached from below; None is free space.
    hand : sequence of [t, x]
        Hand-anchor waypoints (s, m), times strictly increasing, linear between them.
    duration : float in (0, inf)
        Simulated time (s), at least one sample, at most :data:`MAX_SAMPLES`.
    k_w : float in (0, inf] or None
        Wall stiffness (N/m); None or inf is a rigid wall.
    F_max : float in (0, inf]
        The actuator's force limit (N): the force held is the coupling's, limited to
        ``|F_d| <= F_max`` (the window's default, :data:`F_MAX`); inf is no limit.

    Returns
    -------
    dict of 1-D float arrays (one value per sample)
        ``t`` (s), ``x_device`` (m), ``force`` (N, the force ``F_d`` held from
        ``t_k``, after the limit; positive pushes the device back from the
        wall), ``x_proxy`` (m, the coupling's far end), ``x_hand`` (m, the anchor).

    Raises
    ------
    ValueError
        A parameter outside its domain (the message names it), or a trace that left the
        doubles (only with ``F_max = inf``).

    Examples
    --------
    >>> r = line_trace(0.1, 1.0, 1e-3, 5000.0, 10.0, 0.3, 10.0, 2000.0, 0.0,
    ...                [[0.0, -1e-3], [0.3, 5e-3]], 0.5)
    >>> len(r["t"]), bool(abs(r["force"]).max() <= 10.0)
    (501, True)
    """
    m, b, T, k_c = v.parameters(m=m, b=b, T=T, k_c=k_c)
    b_c = v.positive("b_c", b_c, "N s/m")
    m_h = v.nonnegative("m_h", m_h, "kg")
    b_h = v.nonnegative("b_h", b_h, "N s/m")
    k_h = v.nonnegative("k_h", k_h, "N/m")
    wall, k_w = _wall(wall, k_w)
    F_max = v.positive_or_inf("F_max", F_max, "N")
    tw, xw = _hand(hand)
    duration = v.positive("duration", duration, "s")
    n = int(round(duration / T))
    if n < 1:
        raise ValueError(
            f"duration must cover at least one sample period T = {T:.6g} s, got {duration}"
        )
    if n > MAX_SAMPLES:
        raise ValueError(
            f"duration must cover at most {MAX_SAMPLES} samples, got {duration} s = {n} samples"
            f" of T = {T:.6g} s"
        )

    Ad, Bd = (a[0] for a in _plant_batch(m, b, T, m_h, b_h, k_h)[:2])
    a00, a01, a10, a11 = (float(Ad[i, j]) for i in (0, 1) for j in (0, 1))
    g0, g1 = float(Bd[0]), float(Bd[1])
    (c_s, c_q, d_x, d_v), (a_s, a_q, b_x, b_v) = _contact_rows(m, b, T, k_c, b_c, k_w)
    t = np.arange(n + 1) * T
    a = np.interp(t, tw, xw)
    xd = np.empty(n + 1)
    force = np.empty(n + 1)
    proxy = np.empty(n + 1)
    al = a.tolist()  # Python floats: the loop's arithmetic is the twin's, with no numpy warnings
    isfinite = math.isfinite
    x, vel = al[0], 0.0
    xh = x
    q = 0.0
    for k in range(n + 1):
        u = 0.0
        if wall is None:
            p = xh
        else:
            if q <= 0.0:
                q = 0.0
            if q > 0.0 or xh > wall:  # in contact (the spring wall holds it while q > 0)
                s = xh - wall - q
                # the library's control law (linear_step's rows), xc = [s, q], y = [x, v, 0]
                u = c_s * s + c_q * q + d_x * x + d_v * vel
                p = wall + q
                q = a_s * s + a_q * q + b_x * x + b_v * vel  # 0 for the rigid wall
                if u > F_max:
                    u = F_max
                elif u < -F_max:
                    u = -F_max
            else:
                p = xh
        xd[k], force[k], proxy[k] = x, u, p
        if k == n:
            break
        r = (al[k + 1] - al[k]) / T
        e, w = x - al[k], vel - r
        fe = u + b * r
        e, w = a00 * e + a01 * w + g0 * fe, a10 * e + a11 * w + g1 * fe
        xh = xh + T * vel
        x, vel = e + al[k + 1], w + r
        if not (isfinite(x) and isfinite(vel) and isfinite(q)):
            raise ValueError(NOT_FINITE)
    if not (np.all(np.isfinite(force)) and np.all(np.isfinite(proxy))):
        raise ValueError(NOT_FINITE)
    return {"t": t, "x_device": xd, "force": force, "x_proxy": proxy, "x_hand": a}


def stability_map(m, b, T, k_c, b_c, m_h, b_h, k_h, k_w=None, B_e=0.0):
    """Growth rate (1/s) of the true loop in contact on a grid of couplings: the page's design map.

    ``rate[i, j] = log(radius)/T`` of :func:`twoport.sampled.closed_loop_poles`
    for the coupling ``(k_c[j], b_c[i])``, the grip ``(m_h, b_h, k_h)`` and
    the environment in contact (``k_w`` None or inf: ``Environment.rigid()``;
    finite: ``Environment.wall(k_w, B_e)``); negative is stable.  A radius within
    :data:`MARGINAL` of 1 (a mode on the unit circle, e.g. at ``z = -1`` on the line
    ``b_c = k_c T/2`` against a spring wall) is marginal: its rate is exactly 0, not the
    sign of the rounding.  The same matrices
    and pole metrics as ``closed_loop_poles``, with the plant discretised
    once for the whole grid and the eigenvalues computed in one batch.

    Parameters
    ----------
    m : float > 0
    b : float >= 0
    T : float > 0
    k_c : 1-D array of float >= 0
        Coupling stiffnesses (N/m).
    b_c : 1-D array of float > 0
        Coupling dampings (N s/m).
    m_h, b_h, k_h : float >= 0
        The grip.
    k_w : float in (0, inf] or None
    B_e : float >= 0
        The wall's damper beyond the trapezoidal spring's own (N s/m; the
        toy's penalty wall ``b_w`` is ``B_e = b_w - k_w T/2``).

    Returns
    -------
    ndarray (len(b_c), len(k_c))
        The rates (1/s): < 0 decays, > 0 grows, exactly 0 marginal.
    """
    k_c = np.atleast_1d(np.asarray(k_c, dtype=float))
    b_c = np.atleast_1d(np.asarray(b_c, dtype=float))
    if k_c.ndim != 1 or b_c.ndim != 1 or not k_c.size or not b_c.size:
        raise ValueError("k_c and b_c must be non-empty 1-D grids")
    env = (
        Environment.rigid()
        if k_w is None or math.isinf(v.positive_or_inf("k_w", k_w, "N/m"))
        else Environment.wall(k_w, v.nonnegative("B_e", B_e, "N s/m"))
    )
    # validates m, b, T and every k_c and b_c
    iface = ImpedanceInterface(m, b, T, float(k_c[0]), float(b_c[0]))
    m_h = v.nonnegative("m_h", m_h, "kg")
    b_h = v.nonnegative("b_h", b_h, "N s/m")
    k_h = v.nonnegative("k_h", k_h, "N/m")
    kk, bb = np.meshgrid(k_c, b_c)  # row i: b_c[i]; column j: k_c[j]
    grid = grid_interface(iface, k_c=kk.ravel(), b_c=bb.ravel())
    # the plant discretised once, closed with every coupling of the grid in one batch
    Phi, scale, reads_x = _assemble(grid, env, _plant(iface, m_h, b_h, k_h, "exact"), 0)
    rad, _, _, _ = _metrics(Phi, scale, (k_h == 0) & ~reads_x)
    with np.errstate(divide="ignore"):
        rate = np.log(rad) / T
    rate = np.where(np.abs(rad - 1.0) < MARGINAL, 0.0, rate)
    return rate.reshape(len(b_c), len(k_c))
