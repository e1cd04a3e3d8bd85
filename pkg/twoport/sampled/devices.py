"""The true sampled-data loop of a general device, called device first: the calls of
:mod:`twoport.general`.

Each function builds the :class:`~twoport.sampled.ImpedanceInterface` of a
:class:`twoport.general.Device` (its ``device`` field; ``velocity``: the
sampled velocity or an encoder's backward difference) and asks the one loop
of this package: the plant from the device's state space under the exact
zero-order hold (:mod:`~twoport.sampled.plant`), the controller's own
difference equations (:mod:`~twoport.sampled.controllers`), the closed loop
and its poles (:mod:`~twoport.sampled.loop`), the worst termination and the
stability limit (:mod:`~twoport.sampled.search`).  Nothing here is a second
loop.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from ..discrete import z_of_w
from ..general.device import Device, _finite, as_device, state_space
from ..general.sensing import check_sensing
from .interfaces import ImpedanceInterface, check_human, check_env
from .loop import ClosedLoopPoles, _layout, assemble, closed_loop_poles as _poles
from .plant import exact_zoh, loop_plant
from .search import TerminationSet, max_stable_k_c as _max_stable_k_c, worst_termination
from .terminations import GRIPS, Environment, Human

__all__ = [
    "device_interface",
    "Y_zoh",
    "closed_loop_matrix",
    "closed_loop_poles",
    "termination_grid",
    "worst_radius",
    "max_stable_k_c",
    "simulate_quantised",
]


def device_interface(
    device: Device, T: float, k_c: float, b_c: float, velocity: str = "ideal"
) -> ImpedanceInterface:
    """The impedance display (8) of ``device`` (:class:`ImpedanceInterface` with ``device`` set).

    ``velocity``: ``'ideal'`` or ``'backward_difference'`` (:data:`twoport.general.VELOCITY`).

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.

    Returns
    -------
    ImpedanceInterface
        With ``m`` and ``b`` the device's handle mass and static damping.

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled.devices import device_interface
    >>> i = device_interface(dev, 1e-3, 1000.0, 2.0)
    >>> round(i.m, 12), round(i.b, 12)
    (0.1, 1.0)
    """
    return ImpedanceInterface(None, None, T, k_c, b_c, velocity=velocity, device=device)


def Y_zoh(device: Device, w, T: float) -> np.ndarray:
    """The device under the exact zero-order hold: sampled velocity per held force.

    ``C (zI - Ad)^-1 Bd + D`` at ``z = exp(j w T)``, with ``Ad = exp(A T)`` and
    ``Bd = int_0^T exp(A t) dt B`` (:func:`twoport.sampled.plant.exact_zoh`).
    This is what the true loop sees; the paper's model of it is
    ``ZOH(z) Y_dI(z)`` with (5) and (4).  Rational devices only.

    Parameters
    ----------
    device : twoport.general.Device
        A rational device model.
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    T : float > 0
        Sample period (s).

    Returns
    -------
    ndarray of complex
        The sampled admittance (m/(N s)) at each ``w``.

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    For the benchmark device it is :func:`twoport.sampled.plant.device_response`:

    >>> import math
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled.devices import Y_zoh
    >>> from twoport.sampled.plant import device_response
    >>> w = [math.pi / 2e-3]
    >>> bool(abs(Y_zoh(dev, w, 1e-3)[0] - device_response(w, 0.1, 1.0, 1e-3)[0]) < 1e-12)
    True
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


def _iface(device, T, k_c, b_c, delay, velocity):
    delay, velocity = check_sensing(delay, velocity)
    return device_interface(device, T, k_c, b_c, velocity), delay


def _loop(iface, human, env, delay):
    """``(Phi, E, F_row, names)`` of one termination: the closed loop, the column of the error
    added to the position read, the row (on ``[xi, e]``) of the force commanded."""
    check_human(human)
    check_env(iface, env)
    plant = loop_plant(iface, human.m_h, human.b_h, human.k_h, "exact")
    Phi, _, _, E, F = assemble(iface, env, plant, delay, error=True)
    return Phi[0], E[0], F[0], [nm for nm, _ in _layout(iface, env, delay)]


def closed_loop_matrix(
    device: Device,
    T: float,
    k_c: float,
    b_c: float,
    human: Human = Human(),
    env: Environment = Environment.rigid(),
    delay: int = 0,
    velocity: str = "ideal",
):
    """``(Phi, E, names)``: ``xi[k+1] = Phi xi[k] + E e[k]`` with ``e`` the error added to the
    position the controller reads (an encoder's quantisation error; it enters only with
    ``velocity='backward_difference'``).

    The state (``names``): the handle position ``x``, the device's states,
    the force held, the forces waiting in the delay line, the controller's
    states (:func:`twoport.sampled.closed_loop_matrix`, whose loop this is).

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).
    human : Human
        The operator's grip (default: no contact).
    env : Environment
        The environment (default: rigid).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.

    Returns
    -------
    Phi : ndarray of float, shape (n, n)
    E : ndarray of float, shape (n,)
    names : list of str

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled.devices import closed_loop_matrix
    >>> Phi, E, names = closed_loop_matrix(dev, 1e-3, 1000.0, 2.0)
    >>> Phi.shape, names
    ((4, 4), ['x', 'x_d0', 'F_prev', 's'])
    """
    iface, delay = _iface(device, T, k_c, b_c, delay, velocity)
    Phi, E, _, names = _loop(iface, human, env, delay)
    return Phi, E, names


def closed_loop_poles(
    device: Device,
    T: float,
    k_c: float,
    b_c: float,
    human: Human = Human(),
    env: Environment = Environment.rigid(),
    delay: int = 0,
    velocity: str = "ideal",
) -> ClosedLoopPoles:
    """:func:`twoport.sampled.closed_loop_poles` of the device's impedance display.

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).
    human : Human
        The operator's grip (default: no contact).
    env : Environment
        The environment (default: rigid).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.

    Returns
    -------
    ClosedLoopPoles

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    The benchmark as a device gives the benchmark's poles:

    >>> import twoport as tp
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled import Environment, Human, ImpedanceInterface
    >>> from twoport.sampled import closed_loop_poles as benchmark_poles
    >>> from twoport.sampled.devices import closed_loop_poles
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> r = closed_loop_poles(dev, 1e-3, d.k_c_max, d.b_c).radius
    >>> i = ImpedanceInterface(0.1, 1.0, 1e-3, d.k_c_max, d.b_c)
    >>> bool(abs(r - benchmark_poles(i, Human(), Environment.rigid()).radius) < 1e-12)
    True
    """
    iface, delay = _iface(device, T, k_c, b_c, delay, velocity)
    return _poles(iface, human, env, delay)


def termination_grid():
    """A finite set of terminations, ``(humans, envs)``, for :func:`worst_radius` and
    :func:`max_stable_k_c` (a :class:`twoport.sampled.TerminationSet` once given there).

    Grips: hand mass ``{0, 0.05, 0.3, 1}`` kg x damping ``{0, 1, 10, 50}`` N s/m
    x stiffness ``{0, 100, 2000, 1e5}`` N/m (64, including :data:`twoport.sampled.GRIPS`);
    environments: free, rigid, walls ``K_e in {1e2, 1e3, 1e4, 1e5, 1e6}`` N/m and
    virtual masses ``{0.01, 0.1, 1}`` kg.

    Returns
    -------
    humans : list of Human
        64 grips.
    envs : list of Environment
        10 environments.

    Examples
    --------
    >>> from twoport.sampled.devices import termination_grid
    >>> humans, envs = termination_grid()
    >>> len(humans), len(envs)
    (64, 10)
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


def _set(terminations):
    humans, envs = termination_grid() if terminations is None else terminations
    return TerminationSet(tuple(humans), tuple(envs))


def worst_radius(
    device: Device,
    T: float,
    k_c: float,
    b_c: float,
    delay: int = 0,
    velocity: str = "ideal",
    terminations=None,
):
    """``(radius, human, env)`` of the least stable termination of the set (the smallest damping
    ratio, :func:`twoport.sampled.worst_termination`): its spectral radius, > 1 iff some
    termination of the set is unstable.

    ``terminations``: ``(humans, envs)``, default :func:`termination_grid`.

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.
    terminations : (sequence of Human, sequence of Environment), optional
        The set searched (default :func:`termination_grid`).

    Returns
    -------
    radius : float >= 0
    human : Human
    env : Environment

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    >>> import twoport as tp
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled import Environment, Human
    >>> from twoport.sampled.devices import worst_radius
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> S = ([Human()], [Environment.rigid(), Environment.free()])
    >>> r, human, env = worst_radius(dev, 1e-3, d.k_c_max, d.b_c, terminations=S)
    >>> round(r, 4), env.kind
    (0.9892, 'rigid')
    """
    iface, delay = _iface(device, T, k_c, b_c, delay, velocity)
    w = worst_termination(iface, _set(terminations), delay)
    return w.radius, w.human, w.env


def max_stable_k_c(
    device: Device,
    T: float,
    b_c: float,
    delay: int = 0,
    velocity: str = "ideal",
    terminations=None,
    rtol: float = 1e-6,
) -> float:
    """The largest ``k_c`` (N/m) for which every termination of the set leaves the true loop
    stable: the ``value`` of :func:`twoport.sampled.max_stable_k_c` (``device=``, which returns
    the :class:`~twoport.sampled.StableRange` with the termination that sets the limit).

    ``terminations``: ``(humans, envs)``, default :func:`termination_grid`.
    ``rtol``: relative accuracy of the limit, in (0, 1).

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    b_c : float > 0
        Coupling damper (N s/m).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.
    terminations : (sequence of Human, sequence of Environment), optional
        The set searched (default :func:`termination_grid`).
    rtol : float in [0, 1)
        Relative accuracy of the limit.

    Returns
    -------
    float
        The limit (N/m).

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    The benchmark as a device, on the rigid wall alone: Jury's ``(b + b_c)/T``, as for
    :func:`twoport.sampled.max_stable_k_c` on the same set:

    >>> import twoport as tp
    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled import Environment, Human
    >>> from twoport.sampled.devices import max_stable_k_c
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> k = max_stable_k_c(dev, 1e-3, d.b_c, terminations=([Human()], [Environment.rigid()]))
    >>> bool(abs(k / ((1.0 + d.b_c) / 1e-3) - 1) < 1e-6)
    True
    """
    delay, velocity = check_sensing(delay, velocity)
    rtol = v.tolerance("rtol", rtol)
    r = _max_stable_k_c(
        None,
        None,
        T,
        b_c,
        family=_set(terminations),
        delay=delay,
        rtol=rtol,
        velocity=velocity,
        device=device,
    )
    return r.value


def simulate_quantised(
    device: Device,
    T: float,
    k_c: float,
    b_c: float,
    counts_per_m: float,
    human: Human = Human(),
    env: Environment = Environment.rigid(),
    delay: int = 0,
    n_steps: int = 2000,
    x0: float = 1e-3,
):
    """Simulate the true loop with an encoder (backward difference of the rounded position).

    Starts at rest with the handle at ``x0`` (m) and the coupling's spring
    stretched to match (pressed ``x0`` into the environment).  Returns
    ``(t, x, F)``: times (s), handle positions (m) and the coupling forces
    commanded (N) along ``n_steps`` samples.  The loop is linear; the
    quantiser is the only nonlinearity, entering as the bounded error
    ``round(x counts_per_m)/counts_per_m - x`` (the column ``E`` of
    :func:`closed_loop_matrix`).

    Parameters
    ----------
    device : twoport.general.Device
        A strictly proper linear device model (transfer function or state space).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0
        Coupling damper (N s/m).
    counts_per_m : float > 0
        Encoder resolution (1/m).
    human : Human
        The operator's grip (default: no contact).
    env : Environment
        The environment (default: rigid).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    n_steps : int, 1 <= n_steps <= 10**7
        Samples simulated.
    x0 : float, finite
        Initial handle position (m).

    Returns
    -------
    t, x, F : ndarray of float
        Times (s), handle positions (m), commanded forces (N), each of length ``n_steps``.

    Raises
    ------
    ValueError
        If an argument is outside its range or the device has no model the loop takes (the
        message names it).

    Examples
    --------
    Pressed 1 mm into a rigid wall with a 1000 N/m spring, 1e4 counts per metre:

    >>> from twoport.general.device import benchmark_device
    >>> dev = benchmark_device(0.1, 1.0)
    >>> from twoport.sampled.devices import simulate_quantised
    >>> t, x, F = simulate_quantised(dev, 1e-3, 1000.0, 2.0, 1e4, n_steps=3)
    >>> [round(float(f), 6) for f in F]
    [1.0, 1.0, 1.0]
    """
    iface, delay = _iface(device, T, k_c, b_c, delay, "backward_difference")
    q = v.positive("counts_per_m", counts_per_m, "1/m")
    n_steps = v.integer("n_steps", n_steps, 1, v.N_MAX)
    x0 = v.finite_real("x0", x0)
    Phi, E, F_row, names = _loop(iface, human, env, delay)
    xi = np.zeros(len(names))
    xi[names.index("x")] = x0
    if "s" in names:
        xi[names.index("s")] = x0
    if "x_prev" in names:
        xi[names.index("x_prev")] = round(x0 * q) / q
    ix = names.index("x")
    xs, Fs = np.empty(n_steps), np.empty(n_steps)
    for k in range(n_steps):
        x = xi[ix]
        e = round(x * q) / q - x
        xs[k] = x
        Fs[k] = F_row[:-1] @ xi + F_row[-1] * e
        xi = Phi @ xi + E * e
    return np.arange(n_steps) * T, xs, Fs
