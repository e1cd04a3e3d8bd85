"""Time series of the sampled-data loop: the simulation with its exact energy flows, the passivity
observer,
and the one growth-rate fit of the library."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import _validate as check
from .controllers import controller_layout, linear_step, step
from .interfaces import ImpedanceInterface, check_loop
from .loop import assemble
from .plant import continuous_plant, expm, zoh_plant
from .terminations import Environment, Human

__all__ = ["SimResult", "simulate_loop", "passivity_observer", "growth_rate"]


@dataclass(frozen=True)
class SimResult:
    """A simulation of the sampled-data loop; arrays at the sample instants ``t[k] = k T`` (``n +
    1`` values).

    ``x, v``: handle position (m, from the hand anchor) and velocity (m/s);
    ``F_d``: the force held on ``[t[k], t[k+1])`` (N); ``F_h``: operator force
    ``F_h(t[k]^-)`` (N); ``v_e``: environment-side velocity computed by the
    controller (m/s); ``W``: stored mechanical energy of device + hand (J);
    ``D``: energy dissipated in ``b`` and ``b_h`` since ``t = 0`` (J);
    ``E_act``: energy delivered by the handle to the actuator,
    ``int F_d v dt`` (J; negative: the controller injects energy);
    ``E_port``: energy the operator put into the device port,
    ``int F_h v dt`` (J); ``po``: Hannaford-Ryu passivity observer
    ``T sum_{j <= k} F_h[j] v[j]`` (J); ``xc``: controller states
    ``(n + 1, n_c)``.  With ``substeps > 1`` the ``fine`` dict holds
    ``t, x, v, F_d`` on the grid ``T/substeps`` (``F_d`` held, so it steps).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    F_d: np.ndarray
    F_h: np.ndarray
    v_e: np.ndarray
    W: np.ndarray
    D: np.ndarray
    E_act: np.ndarray
    E_port: np.ndarray
    po: np.ndarray
    xc: np.ndarray
    fine: dict = field(default_factory=dict)


def _van_loan(A, Q, h):
    """``int_0^h exp(A' t) Q exp(A t) dt`` by Van Loan's block exponential."""
    n = A.shape[0]
    C = np.zeros((2 * n, 2 * n))
    C[:n, :n] = -A.T
    C[:n, n:] = Q
    C[n:, n:] = A
    E = expm(C * h)
    W = E[n:, n:].T @ E[:n, n:]
    return 0.5 * (W + W.T)


def _velocity_gram(m, b, human, h):
    """``Wv`` with ``int_0^h v^2 dt = xi' Wv xi`` over one hold interval, ``xi = [x, v, F_d]`` at
    its start."""
    A, Bu, *_ = continuous_plant(m, b, human.m_h, human.b_h, human.k_h)
    Aa = np.zeros((3, 3))  # the state [x, v] augmented by the held force
    Aa[:2, :2] = A[0]
    Aa[:2, 2] = Bu[0, :, 0]
    return _van_loan(Aa, np.diag([0.0, 1.0, 0.0]), h)


def _initial_controller_state(iface, env, x0, xc0):
    layout = controller_layout(iface, env)
    nc = len(layout)
    if xc0 is None:
        if isinstance(iface, ImpedanceInterface) and iface.sensing == "position" and nc:
            return np.array([x0, x0])  # the wall surface at the anchor
        return np.zeros(nc)
    xc = np.asarray(xc0, dtype=float).reshape(-1)
    if xc.shape != (nc,) or not np.all(np.isfinite(xc)):
        raise ValueError(f"xc0 must hold {nc} finite controller states {[n for n, _ in layout]}")
    return xc


def passivity_observer(F, vel, T: float):
    """Hannaford and Ryu's passivity observer ``E_obs[n] = T sum_{k <= n} F[k] v[k]`` (J).

    With ``F`` the force applied *to* the interface and ``vel`` the velocity
    of the port, ``E_obs`` is the energy the interface has absorbed; a
    passive interface started at rest keeps ``E_obs >= 0`` (up to the
    sampling error of the sum).
    """
    T = check.positive("T", T, "s")
    F = np.asarray(F, dtype=float)
    vel = np.asarray(vel, dtype=float)
    if F.shape != vel.shape or F.ndim != 1:
        raise ValueError(
            f"F and vel must be 1-D arrays of the same length, got shapes {F.shape} and {vel.shape}"
        )
    return T * np.cumsum(F * vel)


#: Largest number of substeps per sample period (the fine grid is only for plotting).
MAX_SUBSTEPS = 1000


def _setup(iface, human, env, duration, x0, v0, delay, substeps, xc0, F_prev0):
    """Checked arguments and the one-substep plant shared by both simulation paths."""
    delay, _ = check_loop(iface, human, env, delay)
    if iface.device is not None or iface.velocity != "ideal":
        raise ValueError(
            "simulate_loop simulates the mass-damper (3) with sampled velocity (device=None, "
            "velocity='ideal'); for a general device or an encoder use "
            "twoport.sampled.devices.simulate_quantised"
        )
    if delay > 1:
        raise ValueError(f"simulate_loop takes delay 0 or 1 samples, got {delay}")
    duration = check.positive("duration", duration, "s")
    x0, v0, F_prev0 = (
        check.finite_real(n, a) for n, a in (("x0", x0), ("v0", v0), ("F_prev0", F_prev0))
    )
    substeps = check.integer("substeps", substeps, 1, MAX_SUBSTEPS)
    T = iface.T
    if not 0.5 * T <= duration <= check.N_MAX * T:
        raise ValueError(
            f"duration must cover 1 to {check.N_MAX:g} sample periods T = {T:.6g} s, "
            f"got {duration:.6g} s"
        )
    nsteps = int(round(duration / T))
    if nsteps * substeps > check.N_MAX:
        raise ValueError(
            f"substeps must keep duration/T * substeps <= {check.N_MAX:g} fine samples, "
            f"got {nsteps} periods x {substeps}"
        )
    xc = _initial_controller_state(iface, env, x0, xc0)
    h = T / substeps
    plant = [a[0] for a in zoh_plant(iface.m, iface.b, h, human.m_h, human.b_h, human.k_h)]
    return delay, x0, v0, F_prev0, substeps, nsteps, xc, h, plant


def simulate_loop(
    iface,
    human: Human,
    env: Environment,
    duration: float,
    x0: float = 0.0,
    v0: float = 0.0,
    delay: int = 0,
    substeps: int = 1,
    xc0=None,
    F_prev0: float = 0.0,
) -> SimResult:
    """Simulate the sampled-data loop for ``duration`` seconds (``round(duration/T)`` samples).

    The plant is propagated exactly (ZOH equivalent over ``T/substeps``),
    the controller's difference equations once per sample.

    How: the loop is linear, so one sample is the closed-loop matrix
    ``xi[k+1] = Phi xi[k]`` (:func:`~twoport.sampled.loop.assemble`, with the
    controller's matrices read off its own difference equations), and the
    trajectory is ``xi[k] = Phi^k xi[0]``: blocked powers (``Phi^j`` for
    ``j < L``, ``L ~ sqrt(n)``, applied to every ``L``-th state in one matrix
    product, in the balanced coordinates of the loop), so ``n`` samples cost
    about ``2 sqrt(n)`` small matrix products instead of ``n`` Python steps.
    The energy flows are quadratic forms of the sampled states, summed at
    once.  The per-sample loop (the controller's equations run one sample at
    a time, as a haptic program would) is kept as the reference the tests
    hold this path to (``~1e-11`` relative).

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
    human : Human
    env : Environment
    duration : float, T/2 <= duration <= 1e7 T
        Simulated time (s), at least one sample.
    x0, v0 : float
        Initial handle position from the hand anchor (m; ``x0 < 0`` with
        ``k_h > 0`` is a hand pushing forward) and velocity (m/s).
    delay : {0, 1}
        Samples of computational delay (module docstring).
    substeps : int, 1 <= substeps <= MAX_SUBSTEPS, with duration/T * substeps <= 1e7
        Plant sub-steps per sample for the ``fine`` output.
    xc0 : array, optional
        Initial controller state (default zeros; for the position-sensing
        wall the default is ``[x0, x0]``: the wall surface at the anchor).
    F_prev0 : float
        Force held before ``t = 0`` (N), seen by the force sensor at ``t = 0``
        through the hand mass.
    """
    delay, x0, v0, F_prev0, substeps, nsteps, xc, h, plant = _setup(
        iface, human, env, duration, x0, v0, delay, substeps, xc0, F_prev0
    )
    Ad, Bd, Cy, Dy, M = plant
    # one hold interval of [x, v, F_d] (F_d held) and its powers over the substeps
    Aa = np.eye(3)
    Aa[:2, :2], Aa[:2, 2] = Ad, Bd
    Apow = np.empty((substeps + 1, 3, 3))
    Apow[0] = np.eye(3)
    for i in range(substeps):
        Apow[i + 1] = Aa @ Apow[i]
    # the sample-to-sample plant in the form of loop_plant (exact model); for one substep it is
    # exactly the plant of closed_loop_matrix
    one = (Apow[-1][None, :2, :2], Apow[-1][None, :2, 2], Cy[None], Dy[None], np.zeros((1, 3)))
    Phi, scale, _ = assemble(iface, env, one + (np.array([M]), 1.0, 0.0), delay)
    Phi, scale = Phi[0], scale[0]
    n1 = nsteps + 1
    xi0 = np.zeros(Phi.shape[0])
    xi0[:3] = x0, v0, F_prev0
    xi0[3 + delay :] = xc
    X = _powers(Phi, scale, xi0, n1)
    # sampled outputs, rows of the state: F_h (sensor), the held force f (= the next F_prev), v_e
    x, vel = X[:, 0], X[:, 1]
    F_h = Cy[2] @ X[:, :2].T + Dy[2] * X[:, 2]
    F_d = X @ Phi[2]
    _, _, _, _, Ec, Fe = linear_step(iface, env)
    xcs = X[:, 3 + delay :]
    v_e = xcs @ Ec + Fe[0] * x + Fe[1] * vel + Fe[2] * F_h
    # energy: the dissipation of each hold interval is a quadratic form of [x, v, F_d] at its start
    Wv = _velocity_gram(iface.m, iface.b, human, h)
    Wq = np.einsum("iab,ac,icd->bd", Apow[:-1], Wv, Apow[:-1])
    Z = np.stack([x, vel, F_d], axis=1)[:-1]
    Bt = iface.b + human.b_h
    dD = Bt * np.einsum("ki,ij,kj->k", Z, Wq, Z)
    dE = F_d[:-1] * np.diff(x)
    D = np.concatenate([[0.0], np.cumsum(dD)])
    E_act = np.concatenate([[0.0], np.cumsum(dE)])
    fine = None
    if substeps > 1:
        P = np.einsum("imn,kn->kim", Apow[:-1, :2, :], Z).reshape(-1, 2)
        fine = np.empty((nsteps * substeps + 1, 3))
        fine[:-1, :2] = P
        fine[-1, :2] = x[-1], vel[-1]
        fine[:-1, 2] = np.repeat(F_d[:-1], substeps)
        fine[-1, 2] = F_d[-1]
    return _result(iface, human, x, vel, F_h, F_d, v_e, D, E_act, xcs, fine, h)


def _powers(Phi, scale, xi0, n1):
    """``xi[k] = Phi^k xi0`` for ``k < n1``, by blocked powers in the balanced coordinates.

    ``Phi^j`` for ``j < L`` (``L = ceil(sqrt(n1))``), the block starts
    ``xi[b L] = (Phi^L)^b xi0`` one after another, then every state in one
    matrix product.  In the coordinates ``xi/scale`` (positions, velocities
    times ``T``, forces times ``T^2/M``) the entries of ``Phi`` are of order
    one, so the powers lose no more digits than the sample-by-sample product.
    """
    n = Phi.shape[0]
    S = Phi / scale[:, None] * scale[None, :]
    L = max(1, math.isqrt(n1 - 1) + 1)
    P = np.empty((L, n, n))
    P[0] = np.eye(n)
    for j in range(1, L):
        P[j] = S @ P[j - 1]
    SL = S @ P[-1]
    nb = -(-n1 // L)
    starts = np.empty((nb, n))
    starts[0] = xi0 / scale
    for b in range(1, nb):
        starts[b] = SL @ starts[b - 1]
    X = (starts @ P.reshape(L * n, n).T).reshape(nb * L, n)[:n1]
    return X * scale


def _result(iface, human, x, vel, F_h, F_d, v_e, D, E_act, XC, fine, h):
    """The :class:`SimResult` of the sampled arrays: stored energy, port energy, observer."""
    T, m = iface.T, iface.m
    Bt = iface.b + human.b_h
    W = 0.5 * (m + human.m_h) * vel * vel + 0.5 * human.k_h * x * x
    # operator -> device port: E_port = (change of device kinetic energy) + b int v^2 + E_act;
    # the device's share of the dissipation is b/(b + b_h) of D.
    Wd = 0.5 * m * vel**2
    E_port = (Wd - Wd[0]) + (D * (iface.b / Bt) if Bt > 0 else 0.0) + E_act
    fine = (
        {}
        if fine is None
        else {
            "t": np.arange(fine.shape[0]) * h,
            "x": fine[:, 0],
            "v": fine[:, 1],
            "F_d": fine[:, 2],
        }
    )
    return SimResult(
        np.arange(x.size) * T,
        x,
        vel,
        F_d,
        F_h,
        v_e,
        W,
        D,
        E_act,
        E_port,
        passivity_observer(F_h, vel, T),
        XC,
        fine,
    )


def simulate_loop_per_sample(
    iface, human: Human, env: Environment, duration: float, x0: float = 0.0, v0: float = 0.0,
    delay: int = 0, substeps: int = 1, xc0=None, F_prev0: float = 0.0, hook=None,
) -> SimResult:
    """:func:`simulate_loop` one sample at a time: the reference of the fast path.

    The controller's difference equations (:func:`~twoport.sampled.controllers.step`)
    run once per sample on the sampled outputs, the exact plant once per
    substep, the energy flows accumulated as they go: the loop as a haptic
    program runs it, with nothing derived.  Same arguments (checked by the
    same :func:`_setup`) and result.

    ``hook``, optional: ``hook(k, y, xc_next, u, v_e) -> (xc_next, u)``,
    called once per sample after the controller's step with its sampled
    inputs ``y = [x, v, F_h]``, its next state, force and environment-side
    velocity; what it returns is
    what the loop holds and keeps (the passivity controller of
    :mod:`~twoport.sampled.passivity_control` acts through it).
    """
    delay, x0, v0, F_prev0, substeps, nsteps, xc, h, plant = _setup(
        iface, human, env, duration, x0, v0, delay, substeps, xc0, F_prev0
    )
    Ad, Bd, Cy, Dy, M = plant
    Bt = iface.b + human.b_h
    Wv = _velocity_gram(iface.m, iface.b, human, h)
    n1 = nsteps + 1
    rec = np.zeros((n1, 7))  # x, v, F_h, F_d, v_e, D, E_act at the samples
    XC = np.zeros((n1, xc.size))
    fine = np.zeros((nsteps * substeps + 1, 3))  # x, v, F_d on the grid T/substeps
    fine[0, :2] = x0, v0
    p = np.array([x0, v0])
    f_prev, f_next = F_prev0, 0.0  # f_next (delay = 1): the force computed at the previous sample
    D = E_act = 0.0
    for k in range(n1):
        F_h = Cy[2] @ p + Dy[2] * f_prev
        y = np.array([p[0], p[1], F_h])
        xc_next, u_c, v_e = step(iface, env, xc, y)
        if hook is not None:
            xc_next, u_c = hook(k, y, xc_next, u_c, v_e)
        f = u_c if delay == 0 else f_next
        rec[k] = p[0], p[1], F_h, f, v_e, D, E_act
        XC[k] = xc
        if k == nsteps:
            break
        x_start = p[0]
        for j in range(k * substeps, (k + 1) * substeps):
            xi = np.array([p[0], p[1], f])
            D += Bt * float(xi @ Wv @ xi)
            p = Ad @ p + Bd * f
            fine[j + 1, :2], fine[j, 2] = p, f
        E_act += f * (p[0] - x_start)
        xc, f_prev, f_next = xc_next, f, u_c
    fine[-1, 2] = f
    x, vel, F_h, F_d, v_e, D, E_act = rec.T.copy()
    return _result(
        iface, human, x, vel, F_h, F_d, v_e, D, E_act, XC, fine if substeps > 1 else None, h
    )


def growth_rate(t, y, n_windows: int = 20, fit_from: float = 0.5) -> float:
    """Exponential growth rate (1/s) of the envelope of an oscillating signal.

    The record is cut into ``n_windows`` equal windows; the logarithm of the
    peak ``|y|`` in each window, from the fraction ``fit_from`` of the record
    onwards, is fitted by a straight line against the window centres.
    Windows must span several periods of the oscillation.
    """
    t = np.asarray(t, dtype=float)
    y = np.abs(np.asarray(y, dtype=float))
    if t.shape != y.shape or t.ndim != 1:
        raise ValueError("t and y must be 1-D arrays of the same length")
    if not isinstance(n_windows, (int, np.integer)) or n_windows < 4 or len(t) < 4 * n_windows:
        raise ValueError(
            f"n_windows must be an integer >= 4 with at least 4 samples per window, "
            f"got {n_windows!r}"
        )
    if not 0.0 <= fit_from < 1.0:
        raise ValueError(f"fit_from must be in [0, 1), got {fit_from}")
    edges = np.linspace(0, len(t), n_windows + 1).astype(int)
    peaks = np.array([y[a:c].max() for a, c in zip(edges[:-1], edges[1:])])
    centres = np.array([t[a:c].mean() for a, c in zip(edges[:-1], edges[1:])])
    sel = np.arange(n_windows) >= int(fit_from * n_windows)
    if np.any(peaks[sel] <= 0) or not np.all(np.isfinite(peaks[sel])):
        raise ValueError("the signal must be finite and nonzero in every fitted window")
    slope = np.polyfit(centres[sel], np.log(peaks[sel]), 1)[0]
    return float(slope)
