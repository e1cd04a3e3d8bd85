"""The sampled controllers: the coupling (8) or the PI loop (13) with the coupling (17), and the
environment,
written once as the per-sample difference equations a haptic program would run.

Each controller step is ``step(xc, y) -> (xc_next, F_d, v_e)`` with
``y = [x, v, F_meas]``.  The steps are linear, so their state-space
matrices are read off by applying a step to unit vectors
(:func:`controller_ss`): the loop analysed is the loop simulated.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .interfaces import ImpedanceInterface, check_env, check_iface
from .terminations import Environment

__all__ = ["controller_ss", "controller_frequency_response"]

#: Physical kinds of a loop state, for the balancing scales of the closed-loop matrix.
POS, VEL, FORCE = 0, 1, 2


def _encoder(iface, env):
    """True when the controller estimates the velocity by the backward difference of the sampled
    position (``iface.velocity``), keeping the previous sample as a state (not for the impedance
    display in free space, whose force is 0 whatever it reads)."""
    if iface.velocity != "backward_difference":
        return False
    return not (isinstance(iface, ImpedanceInterface) and env.kind == "free")


def controller_layout(iface, env):
    """Names and physical kinds (position / velocity / force) of the controller states."""
    names = [("x_prev", POS)] if _encoder(iface, env) else []
    if isinstance(iface, ImpedanceInterface):
        if iface.sensing == "position":
            if env.kind == "rigid":
                names += [("x_prev", POS), ("s", POS)]
        else:
            if env.kind == "rigid":
                names += [("s", POS)]
            elif env.kind == "wall":
                names += [("s", POS), ("q", POS)]
            elif env.kind == "mass":
                names += [("s", POS), ("p", VEL)]
    else:
        names.append(("e_int", POS))  # the PI integrator: the integral of the velocity error
        if not math.isinf(iface.m_c):
            names.append(("w", VEL))
        if env.kind == "wall":
            names.append(("q", POS))
        elif env.kind == "mass":
            names.append(("p", VEL))
    return names


def _vec(*parts):
    """The next controller state as one array: ``(n,)`` for scalar gains, ``(n, N)`` when a gain
    is a grid of ``N`` values (:func:`grid_interface`); each entry is the same arithmetic."""
    if all(np.ndim(p) == 0 for p in parts):
        return np.array(parts, dtype=float)
    return np.array(np.broadcast_arrays(*parts), dtype=float)


def _impedance_step(iface, env, xc, y):
    T, k_c, b_c = iface.T, iface.k_c, iface.b_c
    x, vd = y[0], y[1]
    if env.kind == "free":
        return np.zeros(0), 0.0, 0.0
    if iface.sensing == "position":
        # Colgate-Schenkel wall: spring on the sampled position, damper on its backward difference.
        x_prev, s = xc
        d = x - x_prev
        s_new = s + d
        u = k_c * s_new + b_c * d / T
        return _vec(x, s_new), u, 0.0
    if env.kind == "rigid":
        (s,) = xc
        u = k_c * s + b_c * vd
        return _vec(s + T * vd), u, 0.0
    if env.kind == "wall":
        s, q = xc
        Bw = (
            env.B_e + 0.5 * env.K_e * T
        )  # trapezoidal spring = rectangular spring + K_e T/2 of damping
        ve = (k_c * s - env.K_e * q + b_c * vd) / (b_c + Bw)
        u = k_c * s + b_c * (vd - ve)
        return _vec(s + T * (vd - ve), q + T * ve), u, ve
    # mass: v_e = p + tau F, p[k+1] = p[k] + 2 tau F  (trapezoidal)
    s, p = xc
    tau = 0.5 * T / env.m_e
    u = (k_c * s + b_c * (vd - p)) / (1.0 + b_c * tau)
    ve = p + tau * u
    return _vec(s + T * (vd - ve), p + 2.0 * tau * u), u, ve


def _admittance_step(iface, env, xc, y):
    T, b_c, m_c = iface.T, iface.b_c, iface.m_c
    vd, F = y[1], y[2]
    i = 0
    e_int = xc[i]
    i += 1
    finite_mc = not math.isinf(m_c)
    w = 0.0
    if finite_mc:
        w = xc[i]
        i += 1
    nxt = []
    if env.kind == "rigid":
        vc = 0.0
        Fc = b_c * (vc - w)
    elif env.kind == "free":
        Fc = F
        vc = w + F / b_c
    elif env.kind == "wall":
        q = xc[i]
        Bw = env.B_e + 0.5 * env.K_e * T
        vc = (F + b_c * w - env.K_e * q) / (b_c + Bw)
        Fc = b_c * (vc - w)
        nxt.append(q + T * vc)
    else:  # mass
        p = xc[i]
        tau = 0.5 * T / env.m_e
        vc = (p + tau * F + tau * b_c * w) / (1.0 + tau * b_c)
        Fc = b_c * (vc - w)
        Fe = F - Fc
        nxt.append(p + 2.0 * tau * Fe)
    e = vd - vc
    u = iface.K_p * e + iface.K_i * e_int
    head = [e_int + T * e]
    if finite_mc:
        head.append(w + T * Fc / m_c)
    return _vec(*head, *nxt), u, vc


def step(iface, env, xc, y):
    """One controller sample: ``(xc_next, F_d, v_e)`` (``v_e``: the environment-side velocity).

    With ``iface.velocity = 'backward_difference'`` the first state is the
    previous position sample and the coupling reads ``(x[k] - x[k-1])/T`` in
    place of the sampled velocity.
    """
    law = _impedance_step if isinstance(iface, ImpedanceInterface) else _admittance_step
    if not _encoder(iface, env):
        return law(iface, env, xc, y)
    x = y[0]
    xn, u, ve = law(iface, env, xc[1:], (x, (x - xc[0]) / iface.T, y[2]))
    return _vec(x, *xn), u, ve


def controller_ss(iface, env: Environment):
    """State-space matrices of the sampled controller (coupling + environment [+ PI loop]).

    ``xc[k+1] = Ac xc[k] + Bc y[k]``, ``F_d[k] = Cc xc[k] + Dc y[k]`` with
    ``y = [x, v, F_meas]``.  Obtained from the controller's difference
    equations (the code :func:`simulate_loop` runs) by linearity.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        The interface (its coupling and gains).
    env : Environment
        The virtual environment the interface can render.

    Returns
    -------
    dict
        ``Ac (n, n)``, ``Bc (n, 3)``, ``Cc (n,)``, ``Dc (3,)``, ``states`` (names).

    Raises
    ------
    ValueError
        If ``iface`` or ``env`` is not one the loop takes (the message names it).

    Examples
    --------
    The coupling (8) against a rigid environment: one state, the spring's extension:

    >>> from twoport.sampled import Environment, ImpedanceInterface
    >>> from twoport.sampled.controllers import controller_ss
    >>> c = controller_ss(ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 2.0), Environment.rigid())
    >>> c["states"], c["Cc"].tolist(), c["Dc"].tolist()
    (['s'], [1000.0], [0.0, 2.0, 0.0])
    """
    check_iface(iface)
    check_env(iface, env)
    Ac, Bc, Cc, Dc, _, _ = linear_step(iface, env)
    return {
        "Ac": Ac,
        "Bc": Bc,
        "Cc": Cc,
        "Dc": Dc,
        "states": [nm for nm, _ in controller_layout(iface, env)],
    }


#: The gains :func:`grid_interface` may set to a grid, per display.
GRID_GAINS = {"impedance": ("k_c", "b_c"), "admittance": ("b_c",)}


def grid_interface(iface, **gains):
    """A copy of ``iface`` whose coupling gains are 1-D grids of ``N`` values (``k_c``, ``b_c`` of
    the impedance display; ``b_c`` of the admittance display, whose ``m_c`` sets the layout).

    For :func:`linear_step` on a whole grid of couplings at once: the steps
    are written in elementwise arithmetic, so each entry of the batched
    matrices is computed by the same operations as for one coupling.  Every
    value is validated by the interface's own checks (the same messages).
    """
    names = GRID_GAINS[iface.display]
    if not gains or set(gains) - set(names):
        raise ValueError(f"grid_interface takes {', '.join(names)} (got {sorted(gains)})")
    grids = {k: np.atleast_1d(np.asarray(g, dtype=float)) for k, g in gains.items()}
    sizes = {g.shape for g in grids.values()}
    if len(sizes) != 1 or len(next(iter(sizes))) != 1 or next(iter(sizes))[0] == 0:
        raise ValueError("the grids must be non-empty, 1-D and of one length")
    for k, g in grids.items():  # validate each value, as the interface itself would
        for value in np.unique(g):
            dataclasses.replace(iface, **{k: float(value)})
    out = dataclasses.replace(iface)
    for k, g in grids.items():
        object.__setattr__(out, k, g)
    return out


def _linear_step_one(iface, env, n):
    """:func:`linear_step` for one coupling: one :func:`step` on all ``n + 3`` unit inputs at once.

    The columns of ``[xc; y]`` are the unit vectors of the ``n`` states and
    the 3 inputs, so each entry of the result is computed by the same
    elementwise operations as one :func:`step` on that unit vector (the
    same bits), in one pass instead of ``n + 3`` (the worst-case search
    builds a controller for each of its thousands of evaluations).
    """
    k = n + 3
    units = np.eye(k)
    xn, u, ve = step(iface, env, units[:n], units[n:])
    xn = np.broadcast_to(xn, (n, k)) if n else np.zeros((0, k))
    u, ve = np.broadcast_to(u, (k,)), np.broadcast_to(ve, (k,))
    # Ac, Bc, Cc, Dc, Ec, Fe: the state and the input columns (copies: writeable, contiguous)
    return tuple(a[..., cols].copy() for a in (xn, u, ve) for cols in (slice(0, n), slice(n, k)))


def linear_step(iface, env):
    """:func:`step` as matrices, read off by linearity (arguments already checked).

    ``xc[k+1] = Ac xc + Bc y``, ``F_d = Cc xc + Dc y``, ``v_e = Ec xc + Fe y``:
    the rows of :func:`controller_ss` and the row of the environment-side
    velocity, which the simulation's fast path records.  For an interface of
    :func:`grid_interface` each matrix has a leading axis of the grid's length.
    """
    n = len(controller_layout(iface, env))
    gains = [getattr(iface, k) for k in GRID_GAINS[iface.display]]
    # the interfaces store validated floats; only grid_interface puts arrays there
    if all(type(g) is float for g in gains):
        return _linear_step_one(iface, env, n)
    batch = np.broadcast_shapes(*(np.shape(g) for g in gains))
    Ac = np.zeros(batch + (n, n))
    Bc = np.zeros(batch + (n, 3))
    Cc, Ec = np.zeros(batch + (n,)), np.zeros(batch + (n,))
    Dc, Fe = np.zeros(batch + (3,)), np.zeros(batch + (3,))
    # a grid: the next state is (n, N), the grid axis moved first
    eye_n, eye_3, zeros_n, zeros_3 = np.eye(n), np.eye(3), np.zeros(n), np.zeros(3)
    for j in range(n):
        xn, Cc[..., j], Ec[..., j] = step(iface, env, eye_n[j], zeros_3)
        Ac[..., :, j] = np.moveaxis(xn, 0, -1)
    for j in range(3):
        xn, Dc[..., j], Fe[..., j] = step(iface, env, zeros_n, eye_3[j])
        Bc[..., :, j] = np.moveaxis(xn, 0, -1)
    return Ac, Bc, Cc, Dc, Ec, Fe


def controller_frequency_response(iface, env: Environment, w, signal: str = "v"):
    """Frequency response of the sampled controller at ``z = exp(j w T)``.

    ``signal='v'``: ``F_d / v`` (the impedance the controller presents to
    the sampled velocity, e.g. ``Z_cI`` for a rigid environment);
    ``signal='F'``: ``F_d / F_meas`` (admittance display).  For checking the
    difference equations against the paper's transfer functions.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        The interface.
    env : Environment
        The virtual environment.
    w : array of float
        Angular frequencies (rad/s).
    signal : {'v', 'F'}
        The controller input the response is to.

    Returns
    -------
    ndarray of complex
        ``F_d/v`` (N s/m) or ``F_d/F_meas`` (dimensionless) at each ``w``.

    Raises
    ------
    ValueError
        If ``signal``, ``iface`` or ``env`` is not one the loop takes, or ``signal='v'`` with
        ``sensing='position'`` (the message names it).

    Examples
    --------
    Against a rigid environment the controller is ``Z_cI``:

    >>> import math
    >>> import twoport as tp
    >>> from twoport.sampled import Environment, ImpedanceInterface
    >>> from twoport.sampled.controllers import controller_frequency_response
    >>> i = ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> r = controller_frequency_response(i, Environment.rigid(), [math.pi / 2e-3])
    >>> bool(abs(r[0] - tp.Z_cI(1j, 1000.0, 2.0, 1e-3)) < 1e-12)
    True
    """
    if signal not in ("v", "F"):
        raise ValueError(f"signal must be 'v' or 'F', got {signal!r}")
    if isinstance(iface, ImpedanceInterface) and iface.sensing == "position" and signal == "v":
        raise ValueError(
            "sensing='position' reads position, not velocity: its response to v is not defined"
        )
    ss = controller_ss(iface, env)
    T = iface.T
    z = np.exp(1j * np.asarray(w, dtype=float) * T)
    j = 1 if signal == "v" else 2
    Ac, Bc, Cc, Dc = ss["Ac"], ss["Bc"][:, j], ss["Cc"], ss["Dc"][j]
    n = Ac.shape[0]
    if n == 0:
        return np.full(z.shape, Dc, dtype=complex)
    out = np.empty(z.shape, dtype=complex)
    for idx, zz in np.ndenumerate(z):
        out[idx] = Cc @ np.linalg.solve(zz * np.eye(n) - Ac, Bc) + Dc
    return out


#: The environments :func:`free_velocity` and :func:`coupling_step` run :func:`step` with.
_NO_WALL, _RIGID = Environment.wall(0.0, 0.0), Environment.rigid()


def free_velocity(iface, xc, y):
    """The environment-side velocity at which the coupling exerts no force on its environment.

    :func:`step` against a wall of zero stiffness and damping (impedance display, ``v_d + k_c
    s/b_c``) or free space (admittance display, ``w + F_meas/b_c``).  For a caller that solves
    its own environment (the toy's proxy) before :func:`coupling_step`.

    Parameters
    ----------
    iface : ImpedanceInterface (sensing='velocity') or AdmittanceInterface
        The interface (already checked).
    xc : sequence
        The controller state in the layout of the rigid environment
        (:func:`controller_layout`); entries may be arrays (one value per axis).
    y : sequence
        ``[x, v, F_meas]`` (m, m/s, N), entries broadcasting with ``xc``'s.

    Returns
    -------
    float or ndarray
        The free velocity (m/s).

    Examples
    --------
    >>> from twoport.sampled import ImpedanceInterface
    >>> iface = ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 10.0)
    >>> float(free_velocity(iface, [0.01], [0.0, 0.5, 0.0]))
    1.5
    """
    if isinstance(iface, ImpedanceInterface):
        return step(iface, _NO_WALL, [xc[0], 0.0 * xc[0]], y)[2]
    return step(iface, Environment.free(), xc, y)[2]


def coupling_step(iface, xc, y, v_e):
    """One controller sample with the environment side's velocity ``v_e`` given: ``(xc_next, F_d)``.

    :func:`step` with the rigid environment, seen from the frame that moves
    with ``v_e``: the coupling (8) and the PI loop (13) act on velocities
    relative to the environment side (the spring's stretch, the velocity
    error), and the coupling mass of (17) on its velocity relative to it, so
    ``v`` and ``w`` are shifted by ``-v_e`` into the rigid step and ``w`` back.
    For an environment the caller solves itself (the toy's god-object and
    penalty walls); the difference equations stay those of :func:`step`.

    Parameters
    ----------
    iface : ImpedanceInterface (sensing='velocity') or AdmittanceInterface
        The interface (already checked).
    xc : sequence
        The controller state in the rigid environment's layout (:func:`controller_layout`).
    y : sequence
        ``[x, v, F_meas]`` (m, m/s, N).
    v_e : float or ndarray
        The environment side's velocity over the period (m/s).

    Returns
    -------
    xc_next : ndarray
        The next controller state, same layout.
    F_d : float or ndarray
        The actuator command (N).

    Examples
    --------
    >>> from twoport.sampled import ImpedanceInterface
    >>> iface = ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 10.0)
    >>> xn, F = coupling_step(iface, [0.01], [0.0, 0.5, 0.0], 0.2)
    >>> round(float(F), 12), round(float(xn[0]), 12)
    (13.0, 0.0103)
    """
    x, v, F = y
    if isinstance(iface, ImpedanceInterface):
        xn, u, _ = step(iface, _RIGID, xc, [x, v - v_e, F])
        return xn, u
    if math.isinf(iface.m_c):
        xn, u, _ = step(iface, _RIGID, xc, [x, v - v_e, F])
        return xn, u
    xn, u, _ = step(iface, _RIGID, [xc[0], xc[1] - v_e], [x, v - v_e, F])
    xn[1] = xn[1] + v_e
    return xn, u


def coupling_matrices(iface):
    """:func:`coupling_step` and :func:`free_velocity` as matrices, read off by linearity (as
    :func:`linear_step` reads :func:`step`): for a caller that runs them every sample.

    With the input ``u = [x, v, F_meas, v_e]``: ``xc_next = A xc + B u``,
    ``F_d = C xc + D u`` and ``v_free = E xc + G u`` (``G[3] = 0``), ``xc`` in
    the rigid environment's layout (:func:`controller_layout`).

    Parameters
    ----------
    iface : ImpedanceInterface (sensing='velocity') or AdmittanceInterface
        The interface (already checked).

    Returns
    -------
    dict
        ``A (n, n)``, ``B (n, 4)``, ``C (n,)``, ``D (4,)``, ``E (n,)``, ``G (4,)``.

    Examples
    --------
    >>> from twoport.sampled import ImpedanceInterface
    >>> m = coupling_matrices(ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 10.0))
    >>> m["C"].tolist(), m["D"].tolist()  # F_d = k_c s + b_c (v - v_e)
    ([1000.0], [0.0, 10.0, 0.0, -10.0])
    """
    n = len(controller_layout(iface, _RIGID))
    units = np.eye(n + 4)
    xc, y, v_e = list(units[:n]), list(units[n : n + 3]), units[n + 3]
    xn, u = coupling_step(iface, xc, y, v_e)
    vf = np.broadcast_to(free_velocity(iface, xc, y), (n + 4,))
    xn = np.broadcast_to(xn, (n, n + 4))
    u = np.broadcast_to(u, (n + 4,))
    return {
        "A": xn[:, :n].copy(),
        "B": xn[:, n:].copy(),
        "C": u[:n].copy(),
        "D": u[n:].copy(),
        "E": vf[:n].copy(),
        "G": vf[n:].copy(),
    }
