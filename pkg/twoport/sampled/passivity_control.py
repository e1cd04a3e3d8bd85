"""Time-domain passivity control of the sampled-data loop (Hannaford and Ryu, 2002).

The paper's bound is a fixed design: a coupling that is stable against every
passive operator and environment.  Hannaford and Ryu's passivity controller
is the opposite philosophy: watch the energy at the controller's port while
the loop runs, and add a variable damper only when that energy would turn
negative (the port would have generated energy), sized to dissipate the
deficit.

Impedance display (velocity in, force out)
------------------------------------------
*Observer.*  The port between the sampled controller and the continuous
device: the held force ``u[k]`` does the work ``u[k] (x[k+1] - x[k])`` on
the device over the period ``[kT, (k+1)T)`` (exact, because ``u`` is constant
over the period; the displacement is the exact plant's), so the energy the
controller has absorbed by sample ``n`` is

    E_obs[n] = sum_{k < n} u[k] (x[k+1] - x[k])          (exact, J)

which is :attr:`SimResult.E_act` (``int F_d v dt``) at the samples.  At
sample ``n`` the controller knows ``E_obs[n]`` exactly; the coming period's
work is not yet known, and is estimated as in Hannaford and Ryu by the
sampled product ``u[n] v[n] T``: the observer the controller acts on is
``W[n] = E_obs[n] + u[n] v[n] T``.

*Controller.*  With ``u1`` the coupling's force, ``W1 = E_obs[n] + u1 v[n] T``;
if ``W1 < 0`` (and ``v[n] != 0``) a damper ``alpha = -W1/(T v[n]^2)`` is added,
``u = u1 + alpha v[n]``, which makes ``W[n] = 0``; otherwise ``alpha = 0``
and ``u = u1`` (the same floating-point number: the controller never acts
while the observed energy is non-negative).  The energy the damper removes
over the period is ``alpha v[n] (x[n+1] - x[n])`` (exact).  ``E_obs``
itself can dip below zero by the estimate's error ``u (x[n+1] - x[n] - v[n] T)``
of one period, which the next sample corrects.

Admittance display (force in, velocity out)
-------------------------------------------
The port between the coupling (17) and the PI loop: the coupling reads the
measured force ``F[n]`` and commands the velocity ``v_c[n]``; the observer
is Hannaford and Ryu's ``W[n] = T sum_{k <= n} F[k] v_c[k]``
(:func:`~twoport.sampled.timeseries.passivity_observer`).  The controller's
form for this causality adds ``beta F[n]`` to the commanded velocity,
``beta = -W1/(T F[n]^2)`` when ``W1 < 0``, a parallel damper ``1/beta``
(the PI loop then tracks ``v_c + beta F``).

Reference: B. Hannaford and J.-H. Ryu, "Time-domain passivity control of
haptic interfaces", IEEE Trans. Robotics and Automation 18(1), 2002.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _validate as check
from .interfaces import ImpedanceInterface, check_iface
from .terminations import Environment, Human
from .timeseries import SimResult, passivity_observer, simulate_loop_per_sample

__all__ = ["PassivityResult", "port_energy", "simulate_passivity_control"]


def port_energy(F_d, x):
    """The exact port energy of the sampled loop at the samples, ``E[0] = 0``,
    ``E[n] = sum_{k < n} F_d[k] (x[k+1] - x[k])`` (J).

    ``F_d[k]``: the force held over ``[kT, (k+1)T)``; ``x[k]``: the handle
    position at ``kT``.  Exact for a held force: the work of a constant force
    is the force times the displacement.  Positive: energy absorbed by the
    controller.

    Parameters
    ----------
    F_d, x : array of float, 1-D, the same length >= 1

    Returns
    -------
    ndarray, the length of ``x``

    Raises
    ------
    ValueError
        If the arrays are not 1-D of one length.

    Examples
    --------
    >>> port_energy([2.0, 1.0, 0.0], [0.0, 0.5, 0.25])
    array([0.  , 1.  , 0.75])
    """
    F_d = np.asarray(F_d, dtype=float)
    x = np.asarray(x, dtype=float)
    if F_d.shape != x.shape or x.ndim != 1 or x.size == 0:
        raise ValueError(
            f"F_d and x must be 1-D arrays of one length, got shapes {F_d.shape} and {x.shape}"
        )
    if x.size == 1:
        return np.zeros(1)
    # T sum F (dx/T) with T = 1: the one sampled-energy sum of the library on the displacements
    return np.concatenate([[0.0], passivity_observer(F_d[:-1], np.diff(x), 1.0)])


@dataclass(frozen=True)
class PassivityResult:
    """A run of the loop with (or without) the passivity controller; arrays at the samples.

    ``sim``: the :class:`~twoport.sampled.timeseries.SimResult` (``F_d`` is the
    force actually held, the controller's damper included); ``E_obs``: the
    observed port energy (impedance display: :func:`port_energy` of the meter's positions;
    admittance display: ``W``); ``W``: the observer the controller acts on
    (``E_obs`` plus the coming period's estimate, module docstring);
    ``alpha``: the controller's added damping at each sample (N s/m;
    admittance display: ``beta``, m/(N s)); ``E_pc``: the energy the
    controller has dissipated by each sample (J); ``acted``: where it acted;
    ``E_true``: the exact port energy (``E_obs`` itself unless the meter is
    quantised, ``resolution > 0``).
    """

    sim: SimResult
    E_obs: np.ndarray
    W: np.ndarray
    alpha: np.ndarray
    E_pc: np.ndarray
    acted: np.ndarray
    E_true: np.ndarray


class _Controller:
    """The hook of :func:`~twoport.sampled.timeseries.simulate_loop_per_sample`: observer and
    controller, one sample at a time (the arithmetic a haptic program would run)."""

    def __init__(self, iface, on, cap, q):
        self.imp = isinstance(iface, ImpedanceInterface)
        self.T, self.on, self.cap, self.q = iface.T, on, cap, q
        self.E_true = 0.0
        self.K_p = 0.0 if self.imp else iface.K_p
        self.E = 0.0  # impedance: exact port energy up to this sample; admittance: the observer
        self.E_pc = 0.0
        self.rec = []  # E_obs, W, alpha, E_pc at each sample
        self.x_prev = self.u_prev = self.diss_prev = self.xq_prev = 0.0

    def __call__(self, k, y, xc_next, u, v_e):
        x, v, F = y
        T = self.T
        if self.imp:
            xq = x if self.q == 0.0 else self.q * round(x / self.q)  # the meter's position
            if k > 0:  # the period just ended: its exact work and the damper's share of it
                dx = x - self.x_prev
                self.E_true += self.u_prev * dx
                self.E = (
                    self.E_true if self.q == 0.0 else self.E + self.u_prev * (xq - self.xq_prev)
                )
                self.E_pc += self.diss_prev * dx
            W = self.E + u * v * T
            alpha = 0.0
            if self.on and W < 0.0 and v != 0.0:
                alpha = min(-W / (T * v * v), self.cap)
                u = u + alpha * v
                W = self.E + u * v * T
            self.rec.append((self.E, W, alpha, self.E_pc, self.E_true))
            self.x_prev, self.u_prev, self.diss_prev, self.xq_prev = x, u, alpha * v, xq
            return xc_next, u
        # admittance display: the port of the coupling (force F in, velocity v_e out)
        W = self.E + F * v_e * T
        beta = 0.0
        if self.on and W < 0.0 and F != 0.0:
            beta = min(-W / (T * F * F), self.cap)
            dv = beta * F
            xc_next = np.array(xc_next, dtype=float)
            xc_next[0] -= T * dv  # the PI loop tracks v_e + beta F: its integrator and
            u = u - self.K_p * dv  # its proportional term see the added velocity
            self.E_pc += beta * F * F * T
            W = self.E + F * (v_e + dv) * T
        self.E = W
        self.rec.append((W, W, beta, self.E_pc, W))
        return xc_next, u


def simulate_passivity_control(
    iface,
    human: Human,
    env: Environment,
    duration: float,
    x0: float = 0.0,
    v0: float = 0.0,
    passivity_control: bool = True,
    substeps: int = 1,
    xc0=None,
    F_prev0: float = 0.0,
    alpha_max=None,
    resolution: float = 0.0,
) -> PassivityResult:
    """Simulate the loop sample by sample with Hannaford and Ryu's passivity observer and, with
    ``passivity_control=True``, their passivity controller (module docstring).

    The same loop as :func:`~twoport.sampled.timeseries.simulate_loop_per_sample`
    (same exact plant, same controller step, through its ``hook``), without
    computational delay.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        Mass-damper device with sampled velocity (``device=None``, ``velocity='ideal'``).
    human : Human
    env : Environment
    duration : float, T/2 <= duration <= 1e7 T
        Simulated time (s).
    x0, v0 : float
        Initial handle position from the hand anchor (m) and velocity (m/s).
    passivity_control : bool
        ``False``: the observer only (the controller never acts).
    alpha_max : float > 0 or None
        Largest damping the controller adds (N s/m; admittance display:
        ``beta`` in m/(N s)).  ``None``: Hannaford and Ryu's controller as
        published, unbounded, which keeps ``W >= 0`` exactly.  A bound (for
        the impedance display ``m/T``, half of the ``2 m/T`` beyond which a
        sampled damper alone destabilises the handle's mass) leaves a deficit
        to the next samples (``W`` can then dip below zero) but keeps the
        damper from pushing energy in when ``v[n]`` is small and the
        displacement of the coming period has the other sign.
    resolution : float >= 0
        The meter's position resolution (m, an encoder's count; impedance
        display): the observer sums ``u[k]`` times the quantised displacement.
        ``0``: exact.  The coupling still reads the ideal velocity.
    substeps, xc0, F_prev0
        As in :func:`~twoport.sampled.timeseries.simulate_loop`.

    Returns
    -------
    PassivityResult

    Raises
    ------
    ValueError
        For the arguments :func:`~twoport.sampled.timeseries.simulate_loop` refuses,
        or a ``passivity_control`` that is not a bool.

    Examples
    --------
    >>> import twoport as tp
    >>> from twoport import sampled as sim
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> iface = sim.ImpedanceInterface(0.1, 1.0, 1e-3, 4 * d.k_c_max, d.b_c)
    >>> grip, wall = sim.GRIPS["firm"], sim.Environment.rigid()
    >>> r = simulate_passivity_control(iface, grip, wall, 0.5, x0=-1e-3)
    >>> bool(r.W.min() >= -1e-15 * abs(r.W).max())
    True
    """
    if not isinstance(passivity_control, (bool, np.bool_)):
        raise ValueError(f"passivity_control must be True or False, got {passivity_control!r}")
    check_iface(iface)
    cap = math.inf if alpha_max is None else check.positive("alpha_max", alpha_max, "N s/m")
    q = check.nonnegative("resolution", resolution, "m")
    ctl = _Controller(iface, bool(passivity_control), cap, q)
    r = simulate_loop_per_sample(
        iface, human, env, duration, x0, v0, 0, substeps, xc0, F_prev0, hook=ctl
    )
    E_obs, W, alpha, E_pc, E_true = np.array(ctl.rec).T.copy()
    return PassivityResult(r, E_obs, W, alpha, E_pc, alpha != 0.0, E_true)
