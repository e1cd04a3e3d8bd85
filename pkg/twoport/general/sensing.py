"""What real devices add to (7): a computation delay and a velocity estimated from an encoder.

The paper's hybrid matrix (7) has the actuator path ``ZOH(z)`` (5) in the
upper-right entry and the exact sampled velocity in the lower-left one.  A
real controller adds

a computation delay
    the force computed from the sample at ``kT`` is applied one sample later
    (``delay = 1``): the actuator path becomes ``ZOH(z) z^-delay``;
an encoder
    the controller reads a quantised position and estimates the velocity by
    the backward difference ``v_hat[k] = (x[k] - x[k-1])/T``
    (``velocity='backward_difference'``).  In the paper's model the position
    is the Tustin integral of the velocity, ``X = (T/2)(z + 1)/(z - 1) V``, so
    ``V_hat = (1 - z^-1)/T X = (z + 1)/(2 z) V``: the estimate is the
    velocity filtered by exactly the same half-sample lag as the hold (5).

The interface (9) then reads ``[[Z_dI, G_a], [-F_v, 1/Z_cI]]`` with
``G_a = ZOH z^-delay`` and ``F_v`` the velocity filter, and Llewellyn's (1)
gives the bound (12) with ``ZOH`` replaced by the loop factor
``G = G_a F_v`` (only the product ``p12 p21 = -G`` enters (1))::

    Re(1/Z_cI) >= (|G| - Re G) / (2 Re Z_dI).

On the unit circle ``G = cos(x)^k exp(-j c x)`` (``x = w T/2``) with
``k = 1`` (``2`` with the backward difference) and
``c = 1 + 2 delay (+ 1 with the backward difference)``, so
``|G| - Re G = cos(x)^k 2 sin^2(c x/2)``, computed in that form (no
cancellation near DC).

The quantiser.  Rounding the position to ``1/counts_per_m`` is a bounded
error added to the measured position.  It is an input to the loop, not a
change of the loop: the linear bound, the poles and the designed coupling
are the same with and without it.  What it changes is the force ripple:
the spring state integrates the backward difference, which telescopes to a
difference of two quantised positions, so the force error is at most
``(k_c + b_c/T)/counts_per_m`` (:func:`quantisation_force_bound`).  The
velocity filter that the encoder forces on the controller, on the other
hand, does change the bound, through ``F_v``.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as v
from ..discrete import ZOH, unit_circle

__all__ = [
    "VELOCITY",
    "check_sensing",
    "actuator_path",
    "velocity_filter",
    "loop_factor",
    "phase_loss",
    "phase_loss_dc",
    "quantisation_force_bound",
]

#: How the controller gets the velocity: exact samples, or the backward difference of the position.
VELOCITY = ("ideal", "backward_difference")


def check_sensing(delay, velocity):
    """Validated ``(delay, velocity)``: ``delay`` an int in [0, 10] samples, ``velocity`` in
    :data:`VELOCITY`."""
    return v.integer("delay", delay, 0, 10), v.choice("velocity", velocity, VELOCITY)


def _exponents(delay, velocity):
    bd = velocity == "backward_difference"
    return 1 + int(bd), 1 + 2 * delay + int(bd)


def actuator_path(w, T: float, delay: int = 0) -> np.ndarray:
    """``G_a = ZOH(z) z^-delay`` on the grid ``w`` (rad/s): the upper-right entry of (7)."""
    delay, _ = check_sensing(delay, "ideal")
    c = unit_circle(w, T)
    return ZOH(c) * np.exp(-1j * delay * c.w * c.T)


def velocity_filter(w, T: float, velocity: str = "ideal") -> np.ndarray:
    """``F_v``: 1 (ideal) or ``(z + 1)/(2 z)`` (backward difference of the Tustin position)."""
    _, velocity = check_sensing(0, velocity)
    c = unit_circle(w, T)
    return ZOH(c) if velocity == "backward_difference" else np.ones(len(c), dtype=complex)


def loop_factor(w, T: float, delay: int = 0, velocity: str = "ideal") -> np.ndarray:
    """``G = G_a F_v``, the factor that replaces ``ZOH`` in (11)-(12)."""
    return actuator_path(w, T, delay) * velocity_filter(w, T, velocity)


def phase_loss(x, delay: int = 0, velocity: str = "ideal") -> np.ndarray:
    """``|G| - Re G`` at ``x = w T/2`` (in [0, pi/2)): ``cos(x)^k 2 sin^2(c x/2)``.

    The numerator of the generalised (12); ``u (1 - u)`` (``u = cos x``) for the paper's model.
    """
    delay, velocity = check_sensing(delay, velocity)
    k, c = _exponents(delay, velocity)
    x = np.asarray(x, dtype=float)
    return np.cos(x) ** k * 2.0 * np.sin(0.5 * c * x) ** 2


def phase_loss_dc(delay: int = 0, velocity: str = "ideal") -> float:
    """``lim_{x -> 0} (|G| - Re G)/x^2 = c^2/2`` (1/2 for the paper's model)."""
    delay, velocity = check_sensing(delay, velocity)
    _, c = _exponents(delay, velocity)
    return 0.5 * c * c


def quantisation_force_bound(counts_per_m: float, T: float, k_c: float, b_c: float) -> float:
    """Largest coupling-force error (N) caused by rounding the position to ``1/counts_per_m``.

    ``(k_c + b_c/T)/counts_per_m``: the damper sees the backward difference of
    two rounded positions (error <= ``1/(counts_per_m T)`` m/s), the spring its
    telescoped sum (error <= ``1/counts_per_m`` m).  Bounded whatever the
    loop does, so it cannot change the linear stability bound.

    ``counts_per_m, T`` : float in [1e-20, 1e20]; ``k_c, b_c`` : float, 0 or in [1e-20, 1e20].
    """
    q = v.positive("counts_per_m", counts_per_m, "1/m")
    T = v.positive("T", T, "s")
    k_c = v.nonnegative("k_c", k_c, "N/m")
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    return (k_c + b_c / T) / q
