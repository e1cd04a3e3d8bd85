"""The true sampled-data loop of a general device: exact zero-order hold, delay, encoder.

The paper's model replaces the hold by (5) and the device by Tustin's rule
(4).  Here the continuous device (any state space with ``D = 0``, input
force, output handle velocity) is gripped by a passive operator (the
:class:`twoport.sampled.Human` grip: hand mass ``m_h`` on the handle, damper
``b_h`` and spring ``k_h`` to a hand anchor) and discretised *exactly* with
:func:`twoport.sampled.plant.exact_zoh`.  With ``F = F_h - F_d`` the net
force on the handle and ``F_h = -(m_h dv/dt + b_h v + k_h x)``::

    dx_d/dt = A x_d + B F,   dx/dt = v = C x_d,
    F = (-m_h C A x_d - b_h C x_d - k_h x - F_d)/(1 + m_h C B).

The controller, at ``t = kT``: the velocity ``v_hat`` is the sample
``v(kT)`` (``velocity='ideal'``) or ``(x_m[k] - x_m[k-1])/T`` of the measured
position (``'backward_difference'``; with an encoder ``x_m`` is the
position rounded to ``1/counts_per_m``); the coupling (8) acts on
``v_hat - v_e``: spring state ``s[k+1] = s[k] + T (v_hat - v_e)``, force
``k_c s + b_c (v_hat - v_e)``, against the environment (a
:class:`twoport.sampled.Environment`: free, rigid, a trapezoidal wall or a
virtual mass, each solved with the coupling as one linear equation).  The
force is held over ``[(k + delay) T, (k + delay + 1) T)``.

Every step is linear in the state (the quantisation error enters as an
additive input), so the closed-loop matrix ``Phi`` and the input column of
the quantisation error come from applying the step to unit vectors.  Its
eigenvalues within ``1e-10`` of ``z = 1`` are structural equilibria (the
handle's position when nothing holds it, the offset between the coupling's
spring state and the measured position) and are set aside, as in
:mod:`twoport.sampled.loop`.  The search over terminations
(:func:`worst_radius`, :func:`max_stable_k_c`) is a grid, not a proof.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as v
from ..discrete import z_of_w
from ..sampled.loop import metrics
from ..sampled.plant import exact_zoh
from ..sampled.terminations import GRIPS, Environment, Human
from .device import Device, _finite, as_device, state_space
from .sensing import check_sensing

__all__ = [
    "Y_zoh",
    "LoopPoles",
    "closed_loop_matrix",
    "closed_loop_poles",
    "termination_grid",
    "worst_radius",
    "max_stable_k_c",
    "simulate_quantised",
]


def Y_zoh(device: Device, w, T: float) -> np.ndarray:
    """The device under the exact zero-order hold: sampled velocity per held force.

    ``C (zI - Ad)^-1 Bd + D`` at ``z = exp(j w T)``, with ``Ad = exp(A T)`` and
    ``Bd = int_0^T exp(A t) dt B`` (:func:`twoport.sampled.plant.exact_zoh`).
    This is what the true loop sees; the paper's model of it is
    ``ZOH(z) Y_dI(z)`` with (5) and (4).  Rational devices only.
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    z = z_of_w(w, T)
    A, B, C, D = state_space(device)
    if A.shape[0] == 0:
        return np.full(z.shape, D[0, 0], dtype=complex)
    Ad, Bd = exact_zoh(A, B, T)
    n = A.shape[0]
    M = z[:, None, None] * np.eye(n) - Ad
    x = np.linalg.solve(M, np.broadcast_to(Bd[:, 0], (len(z), n))[..., None])[..., 0]
    return _finite("Y_zoh", x @ C[0] + D[0, 0], device)


def _plant(device, T, humans):
    """Exact ZOH of device + grip for each human: ``Ad (N, n+1, n+1)``, ``Bd (N, n+1)``."""
    A, B, C, D = state_space(device)
    if D[0, 0] != 0:
        raise ValueError(
            f"device {device.name!r} has a feedthrough D = {D[0, 0]:g}: the true sampled-data "
            "loop needs a strictly proper admittance (D = 0, mass at the handle)"
        )
    n = A.shape[0]
    if n == 0:
        raise ValueError("the device must have at least one state")
    m_h = np.array([h.m_h for h in humans])
    b_h = np.array([h.b_h for h in humans])
    k_h = np.array([h.k_h for h in humans])
    CB = float(C[0] @ B[:, 0])
    den = 1.0 + m_h * CB
    if np.any(den <= 0):
        raise ValueError("1 + m_h C B must be positive (C B = 1/m for a handle mass m)")
    CA = C[0] @ A
    N = len(humans)
    Ap = np.zeros((N, n + 1, n + 1))
    Kd = -(m_h[:, None] * CA[None, :] + b_h[:, None] * C[0][None, :]) / den[:, None]
    Ap[:, :n, :n] = A[None] + B[:, 0][None, :, None] * Kd[:, None, :]
    Ap[:, :n, n] = B[:, 0][None, :] * (-k_h / den)[:, None]
    Ap[:, n, :n] = C[0]
    Bp = np.zeros((N, n + 1, 1))
    Bp[:, :n, 0] = B[:, 0][None, :] * (-1.0 / den)[:, None]
    Ad, Bd = exact_zoh(Ap, Bp, T)
    return Ad, Bd[..., 0], C[0], n


def _layout(n, env, delay, velocity):
    names = [f"x_d{i}" for i in range(n)] + ["x", "s"]
    if velocity == "backward_difference":
        names.append("x_prev")
    names += [f"F_queue{i}" for i in range(delay)]
    if env.kind in ("wall", "mass"):
        names.append("s_e" if env.kind == "wall" else "p_e")
    return names


def _step(xi, e, plant, T, k_c, b_c, env, delay, velocity):
    """One sample of the loop, linear in the state columns ``xi (N, n_xi, M)`` and the measurement
    error ``e (M,)`` added to the position the controller reads."""
    Ad, Bd, C, n = plant
    i = n + 2
    xd, x, s = xi[:, :n], xi[:, n], xi[:, n + 1]
    if velocity == "backward_difference":
        x_prev = xi[:, i]
        i += 1
        x_meas = x + e
        vhat = (x_meas - x_prev) / T
    else:
        vhat = np.einsum("j,njm->nm", C, xd)
    queue = [xi[:, i + j] for j in range(delay)]
    i += delay
    if env.kind == "free":
        F = np.zeros_like(s)
        s_next = s * (1.0 - k_c * T / b_c) if b_c > 0 else np.zeros_like(s)
        extra = []
    elif env.kind == "rigid":
        F = k_c * s + b_c * vhat
        s_next = s + T * vhat
        extra = []
    elif env.kind == "wall":
        s_e = xi[:, i]
        B_e = env.B_e + 0.5 * env.K_e * T
        if b_c + B_e <= 0:
            raise ValueError("b_c + B_e + K_e T/2 must be positive for a wall (two bare springs)")
        v_e = (k_c * s + b_c * vhat - env.K_e * s_e) / (b_c + B_e)
        F = env.K_e * s_e + B_e * v_e
        s_next = s + T * (vhat - v_e)
        extra = [s_e + T * v_e]
    else:  # a virtual mass, trapezoidal: v_e[k] = p[k] + tau F[k], p[k+1] = v_e[k] + tau F[k]
        p = xi[:, i]
        tau = T / (2.0 * env.m_e)
        F = (k_c * s + b_c * (vhat - p)) / (1.0 + b_c * tau)
        v_e = p + tau * F
        s_next = s + T * (vhat - v_e)
        extra = [v_e + tau * F]
    applied = queue[0] if delay else F
    queue_next = queue[1:] + [F] if delay else []
    pl = np.concatenate([xd, x[:, None]], axis=1)
    pl_next = np.einsum("nij,njm->nim", Ad, pl) + Bd[:, :, None] * applied[:, None, :]
    rows = [pl_next[:, k] for k in range(n + 1)] + [s_next]
    if velocity == "backward_difference":
        rows.append(x_meas)
    return np.stack(rows + queue_next + extra, axis=1)


def _phi(device, T, k_c, b_c, humans, env, delay, velocity):
    plant = _plant(device, T, humans)
    n_xi = len(_layout(plant[3], env, delay, velocity))
    N = len(humans)
    eye = np.broadcast_to(np.eye(n_xi), (N, n_xi, n_xi))
    Phi = _step(eye, np.zeros(n_xi), plant, T, k_c, b_c, env, delay, velocity)
    E = _step(np.zeros((N, n_xi, 1)), np.ones(1), plant, T, k_c, b_c, env, delay, velocity)
    return Phi, E[..., 0], plant[3]


def _args(device, T, k_c, b_c, delay, velocity):
    device = as_device(device)
    T = v.positive("T", T, "s")
    k_c = v.nonnegative("k_c", k_c, "N/m")
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    delay, velocity = check_sensing(delay, velocity)
    return device, T, k_c, b_c, delay, velocity


def closed_loop_matrix(
    device: Device, T: float, k_c: float, b_c: float, human: Human = Human(),
    env: Environment = Environment.rigid(), delay: int = 0, velocity: str = "ideal",
):
    """``(Phi, E, names)``: ``xi[k+1] = Phi xi[k] + E e[k]`` with ``e`` the position error the
    controller reads (the quantisation error; it enters only with ``'backward_difference'``).

    State: the device's states, the handle position ``x``, the coupling's
    spring state ``s``, ``x_prev`` (encoder), the forces waiting in the delay
    line, the environment's state.
    """
    device, T, k_c, b_c, delay, velocity = _args(device, T, k_c, b_c, delay, velocity)
    Phi, E, n = _phi(device, T, k_c, b_c, [human], env, delay, velocity)
    return Phi[0], E[0], _layout(n, env, delay, velocity)


def _radius(Phi):
    """``(radius, n_equilibria, eigenvalues)`` of ``Phi`` (one matrix or a batch): the exact
    loop's own pole measure, :func:`twoport.sampled.loop.metrics` (eigenvalues within 1e-10 of
    1 set aside as structural equilibria), without state scaling."""
    Phi = np.asarray(Phi)
    batch = Phi.reshape(-1, *Phi.shape[-2:])
    r, _, neq, lam = metrics(batch, np.ones(batch.shape[:2]))
    if Phi.ndim == 2:
        return r[0], neq[0], lam[0]
    return r, neq, lam


@dataclass(frozen=True)
class LoopPoles:
    """Closed-loop poles of the true sampled-data loop of a general device."""

    #: Every eigenvalue of Phi.
    poles: np.ndarray
    #: How many of them (at z = 1, within 1e-10) are structural equilibria, set aside.
    n_equilibria: int
    #: Largest modulus of the other poles.
    radius: float
    #: radius < 1.
    stable: bool


def closed_loop_poles(
    device: Device, T: float, k_c: float, b_c: float, human: Human = Human(),
    env: Environment = Environment.rigid(), delay: int = 0, velocity: str = "ideal",
) -> LoopPoles:
    """The poles of :func:`closed_loop_matrix`, called with the same arguments (see
    :class:`LoopPoles`)."""
    Phi, _, _ = closed_loop_matrix(device, T, k_c, b_c, human, env, delay, velocity)
    r, neq, lam = _radius(Phi)
    return LoopPoles(np.sort_complex(lam), int(neq), float(r), bool(r < 1.0))


def termination_grid():
    """The grips and environments searched by :func:`worst_radius`: a tuple ``(humans, envs)``.

    Grips: hand mass ``{0, 0.05, 0.3, 1}`` kg x damping ``{0, 1, 10, 50}`` N s/m
    x stiffness ``{0, 100, 2000, 1e5}`` N/m (64, including :data:`twoport.sampled.GRIPS`);
    environments: free, rigid, walls ``K_e in {1e2, 1e3, 1e4, 1e5, 1e6}`` N/m and
    virtual masses ``{0.01, 0.1, 1}`` kg.
    """
    humans = [
        Human(m_h, b_h, k_h)
        for m_h in (0.0, 0.05, 0.3, 1.0)
        for b_h in (0.0, 1.0, 10.0, 50.0)
        for k_h in (0.0, 100.0, 2000.0, 1e5)
    ]
    humans += [g for g in GRIPS.values() if g not in humans]
    envs = [Environment.free(), Environment.rigid()]
    envs += [Environment.wall(K) for K in (1e2, 1e3, 1e4, 1e5, 1e6)]
    envs += [Environment.mass(m) for m in (0.01, 0.1, 1.0)]
    return humans, envs


def worst_radius(
    device: Device, T: float, k_c: float, b_c: float, delay: int = 0, velocity: str = "ideal",
    terminations=None,
):
    """``(radius, human, env)``: the largest closed-loop pole modulus over the termination grid.

    ``terminations``: ``(humans, envs)``, default :func:`termination_grid`.
    """
    device, T, k_c, b_c, delay, velocity = _args(device, T, k_c, b_c, delay, velocity)
    humans, envs = termination_grid() if terminations is None else terminations
    best = (-1.0, None, None)
    for env in envs:
        Phi, _, _ = _phi(device, T, k_c, b_c, list(humans), env, delay, velocity)
        r, _, _ = _radius(Phi)
        j = int(np.argmax(r))
        if r[j] > best[0]:
            best = (float(r[j]), humans[j], env)
    return best


def max_stable_k_c(
    device: Device, T: float, b_c: float, delay: int = 0, velocity: str = "ideal",
    terminations=None, k_c_hi: float | None = None, rtol: float = 1e-4,
) -> float:
    """The largest ``k_c`` (N/m) for which every termination of the grid leaves the true loop
    stable, by bisection (assumes stability is lost once, as ``k_c`` grows).

    ``k_c_hi``: an unstable upper bracket (default: doubled from ``b_c/T`` until unstable).
    ``rtol``: relative width of the final bracket, in (0, 1).
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    b_c = v.positive("b_c", b_c, "N s/m")
    rtol = v.tolerance("rtol", rtol)

    def stable(k):
        return worst_radius(device, T, k, b_c, delay, velocity, terminations)[0] < 1.0

    lo = 0.0
    hi = b_c / T if k_c_hi is None else v.positive("k_c_hi", k_c_hi, "N/m")
    while stable(hi):
        lo, hi = hi, 2.0 * hi
        if hi > 1e6 * b_c / T:
            return math.inf
    if not stable(lo):
        return 0.0
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo


def simulate_quantised(
    device: Device, T: float, k_c: float, b_c: float, counts_per_m: float, human: Human = Human(),
    env: Environment = Environment.rigid(), delay: int = 0, n_steps: int = 2000, x0: float = 1e-3,
):
    """Simulate the true loop with an encoder (backward difference of the rounded position).

    Starts at rest with the handle at ``x0`` (m) and the coupling's spring
    stretched to match (pressed ``x0`` into the environment).  Returns
    ``(t, x, F)``: times (s), handle positions (m) and coupling forces (N)
    along ``n_steps`` samples.  The loop is linear; the quantiser is the
    only nonlinearity, entering as the bounded error
    ``round(x counts_per_m)/counts_per_m - x``.
    """
    device, T, k_c, b_c, delay, velocity = _args(device, T, k_c, b_c, delay, "backward_difference")
    q = v.positive("counts_per_m", counts_per_m, "1/m")
    n_steps = v.integer("n_steps", n_steps, 1, v.N_MAX)
    x0 = v.finite_real("x0", x0)
    Phi, E, names = closed_loop_matrix(device, T, k_c, b_c, human, env, delay, velocity)
    xi = np.zeros(len(names))
    ix, i_s, ip = names.index("x"), names.index("s"), names.index("x_prev")
    xi[ix] = xi[i_s] = x0
    xi[ip] = round(x0 * q) / q
    xs, Fs = np.empty(n_steps), np.empty(n_steps)
    for k in range(n_steps):
        x = xi[ix]
        e = round(x * q) / q - x
        xm = x + e
        xs[k] = x
        Fs[k] = k_c * xi[i_s] + b_c * (xm - xi[ip]) / T if env.kind == "rigid" else math.nan
        xi = Phi @ xi + E * e
    return np.arange(n_steps) * T, xs, Fs
