"""The two sampled haptic interfaces (device + display + coupling) and the loop's argument checks,
written once."""

from __future__ import annotations

from dataclasses import dataclass

import math

import numpy as np

from .. import _validate as check
from ..general.device import as_device, state_space
from ..general.sensing import VELOCITY, check_sensing
from .terminations import Environment, Human

__all__ = ["ImpedanceInterface", "AdmittanceInterface"]


def loop_device(device):
    """``(device, (A, B, C), m, b)`` for the ``device`` field of an interface: a rational,
    strictly proper :class:`twoport.general.Device` with at least one state, its state space,
    its handle mass ``1/(C B)`` (kg) and its static damping ``1/Y(0)`` (N s/m, 0 if ``Y(0)`` is
    unbounded): what the loop's plant, scales and search ranges need."""
    device = as_device(device)
    if not device.rational:
        raise ValueError(
            f"device {device.name!r}: the sampled-data loop needs a model (transfer function or "
            "state space), not measured data"
        )
    A, B, C, D = (np.asarray(a, dtype=float) for a in state_space(device))
    if A.shape[0] == 0:
        raise ValueError(f"device {device.name!r} must have at least one state")
    if D[0, 0] != 0:
        raise ValueError(
            f"device {device.name!r} has a feedthrough D = {D[0, 0]:g}: the true sampled-data "
            "loop needs a strictly proper admittance (D = 0, mass at the handle)"
        )
    CB = float(C[0] @ B[:, 0])
    if not CB > 0:
        raise ValueError(
            f"device {device.name!r}: C B = {CB:g} must be positive (C B = 1/m for a handle mass m)"
        )
    try:
        Y0 = float(-C[0] @ np.linalg.solve(A, B[:, 0]))
    except np.linalg.LinAlgError:  # a pole at s = 0: no static damping
        Y0 = math.inf
    b = 1.0 / Y0 if np.isfinite(Y0) and Y0 > 0 else 0.0
    return device, (A, B[:, 0], C[0]), 1.0 / CB, b


def _init_device_and_velocity(iface):
    """Normalise the ``velocity`` and ``device`` fields shared by both interfaces; with a device,
    ``m`` and ``b`` (given as None) become its handle mass and static damping."""
    _, velocity = check_sensing(0, iface.velocity)
    object.__setattr__(iface, "velocity", velocity)
    if iface.device is None:
        object.__setattr__(iface, "m", check.positive("m", iface.m, "kg"))
        object.__setattr__(iface, "b", check.nonnegative("b", iface.b, "N s/m"))
        return
    device, ss, m, b = loop_device(iface.device)
    # dataclasses.replace passes the derived m and b back: accepted as they are
    if (iface.m is not None and iface.m != m) or (iface.b is not None and iface.b != b):
        raise ValueError("give either m and b or a device (then m = b = None), not both")
    object.__setattr__(iface, "device", device)
    object.__setattr__(iface, "m", m)
    object.__setattr__(iface, "b", b)
    object.__setattr__(iface, "_ss", ss)


@dataclass(frozen=True)
class ImpedanceInterface:
    """Impedance display (3) + spring-damper coupling (8), sampled at ``T``.

    ``sensing='velocity'`` (default) is the paper's coupling (8) driven by
    the sampled velocity; ``sensing='position'`` is Colgate and Schenkel's
    wall ``k_c x[k] + b_c (x[k] - x[k-1])/T`` (free or rigid environment only).

    ``velocity`` (with ``sensing='velocity'``): how the controller gets the
    velocity, ``'ideal'`` (the sample ``v(kT)``) or ``'backward_difference'``
    ``(x[k] - x[k-1])/T`` of the sampled position (an encoder;
    :mod:`twoport.general.sensing`).  ``device``: a general linear device
    (:class:`twoport.general.Device`, transfer function or state space,
    strictly proper) in place of the mass-damper (3); then ``m = b = None``
    and they are set to its handle mass ``1/(C B)`` and static damping.

    Parameters
    ----------
    m : float > 0, or None with ``device``
        Device mass (kg).
    b : float >= 0, or None with ``device``
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    k_c : float >= 0
        Coupling spring (N/m).
    b_c : float > 0 (``sensing='velocity'``), float >= 0 (``'position'``)
        Coupling damper (N s/m).
    sensing : {'velocity', 'position'}
        The coupling (8) or Colgate and Schenkel's wall.
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity (``'ideal'`` with ``sensing='position'``).
    device : twoport.general.Device, optional
        A strictly proper linear device with at least one state, in place of ``m`` and ``b``.

    Raises
    ------
    ValueError
        If a parameter is outside its range, or ``m``, ``b`` are given with a ``device`` that
        disagrees (the message names it).

    Examples
    --------
    >>> from twoport.sampled import ImpedanceInterface
    >>> i = ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> i.display, i.sensing, i.velocity
    ('impedance', 'velocity', 'ideal')
    """

    m: float | None
    b: float | None
    T: float
    k_c: float
    b_c: float
    sensing: str = "velocity"
    velocity: str = "ideal"
    device: object = None

    def __post_init__(self):
        _init_device_and_velocity(self)
        object.__setattr__(self, "T", check.positive("T", self.T, "s"))
        object.__setattr__(self, "k_c", check.nonnegative("k_c", self.k_c, "N/m"))
        if self.sensing not in ("velocity", "position"):
            raise ValueError(f"sensing must be 'velocity' or 'position', got {self.sensing!r}")
        if self.sensing == "velocity":
            object.__setattr__(self, "b_c", check.positive("b_c", self.b_c, "N s/m"))
        else:
            object.__setattr__(self, "b_c", check.nonnegative("b_c", self.b_c, "N s/m"))
            if self.velocity != "ideal":
                raise ValueError(
                    "sensing='position' reads the position itself: velocity must be 'ideal'"
                )

    display = "impedance"


@dataclass(frozen=True)
class AdmittanceInterface:
    """Admittance display (13) + mass-damper coupling (17), sampled at ``T``; ``m_c = inf`` is a
    pure damper.

    The PI loop acts on the device's velocity at the handle: the sample
    ``v(kT)`` or (``velocity='backward_difference'``) the encoder's backward
    difference.  ``device``: a general linear device, as for
    :class:`ImpedanceInterface` (``m = b = None``).

    Parameters
    ----------
    m : float > 0, or None with ``device``
        Device mass (kg).
    b : float >= 0, or None with ``device``
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain of the PI velocity loop (N s/m).
    K_i : float >= 0
        Integral gain of the PI velocity loop (N/m).
    m_c : float > 0 or inf
        Coupling mass (kg); ``inf`` is a pure damper.
    b_c : float > 0
        Coupling damper (N s/m).
    velocity : {'ideal', 'backward_difference'}
        How the PI loop gets the velocity.
    device : twoport.general.Device, optional
        A strictly proper linear device, in place of ``m`` and ``b``.

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    >>> import math
    >>> from twoport.sampled import AdmittanceInterface
    >>> a = AdmittanceInterface(0.1, 1.0, 1e-3, 20.0, 500.0, math.inf, 4000.0)
    >>> a.display, a.m_c
    ('admittance', inf)
    """

    m: float | None
    b: float | None
    T: float
    K_p: float
    K_i: float
    m_c: float
    b_c: float
    velocity: str = "ideal"
    device: object = None

    def __post_init__(self):
        _init_device_and_velocity(self)
        object.__setattr__(self, "T", check.positive("T", self.T, "s"))
        object.__setattr__(self, "K_p", check.nonnegative("K_p", self.K_p, "N s/m"))
        object.__setattr__(self, "K_i", check.nonnegative("K_i", self.K_i, "N/m"))
        object.__setattr__(self, "m_c", check.positive_or_inf("m_c", self.m_c, "kg"))
        object.__setattr__(self, "b_c", check.positive("b_c", self.b_c, "N s/m"))

    display = "admittance"


#: The two models of the loop: the true sampled-data loop and the paper's (Tustin device, hold (5)).
MODELS = ("exact", "paper")


def check_iface(iface):
    """``iface`` must be one of the two interfaces."""
    if not isinstance(iface, (ImpedanceInterface, AdmittanceInterface)):
        raise ValueError(
            f"iface must be an ImpedanceInterface or AdmittanceInterface, "
            f"got {type(iface).__name__}"
        )


def check_env(iface, env):
    """``env`` must be an :class:`Environment` the interface can render."""
    if not isinstance(env, Environment):
        raise ValueError(f"env must be an Environment, got {type(env).__name__}")
    if (
        isinstance(iface, ImpedanceInterface)
        and iface.sensing == "position"
        and env.kind not in ("free", "rigid")
    ):
        raise ValueError(
            "sensing='position' (Colgate-Schenkel wall) supports only the 'free' "
            "and 'rigid' environments"
        )


def check_human(human):
    """``human`` must be a :class:`Human`."""
    if not isinstance(human, Human):
        raise ValueError(f"human must be a Human, got {type(human).__name__}")


def check_delay(delay) -> int:
    """``delay`` must be an integer in [0, 10] samples (:func:`twoport.general.check_sensing`);
    returned as int."""
    if isinstance(delay, (bool, np.bool_)):
        raise ValueError(f"delay must be an integer in [0, 10] samples, got {delay!r}")
    return check_sensing(delay, VELOCITY[0])[0]


def check_model(model) -> str:
    """``model`` must be one of :data:`MODELS`."""
    if model not in MODELS:
        raise ValueError(
            f"model must be 'exact' (true sampled-data loop) or 'paper' "
            f"(Tustin + (5)), got {model!r}"
        )
    return model


def check_loop(iface, human, env, delay=0, model="exact"):
    """The checks every function of one termination makes; returns ``(delay, model)`` normalised."""
    check_iface(iface)
    check_human(human)
    check_env(iface, env)
    return check_delay(delay), check_model(model)
