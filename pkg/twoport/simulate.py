"""The true sampled-data loop: continuous device, sampled controller, exact zero-order hold.

The paper's analysis replaces the zero-order hold by ``(z + 1)/(2 z)`` (5)
and the device (and, implicitly, the operator) by discrete Tustin models
(4).  This module builds the loop those formulas approximate and asks
whether the bounds (12) and (21) still guarantee its stability.

The loop
--------
*Plant (continuous).*  The device of (3), ``m dv/dt + b v = F_h - F_d``,
gripped by a passive operator: a hand mass ``m_h`` rigidly attached to the
handle (it adds to ``m``), a damper ``b_h`` and a spring ``k_h`` from the
handle to a fixed hand anchor.  ``x`` is the handle position measured from
the anchor, so the operator's force on the device is
``F_h = -(m_h dv/dt + b_h v + k_h x)``.  ``m_h = b_h = k_h = 0`` is no
contact.  With ``M = m + m_h`` and ``B = b + b_h``::

    dx/dt = v,     M dv/dt = -B v - k_h x - F_d(t).

*Hold (exact).*  ``F_d(t) = u[k]`` on ``[kT, (k+1)T)``.  The plant is
discretised *exactly* (the ZOH equivalent, from ``expm`` of the augmented
matrix ``[[A, B_u], [0, 0]] T``), so the sampled model is exact, not an
approximation of the continuous one.

*Sampling.*  At ``t = kT`` the controller reads ``x(kT)``, ``v(kT)`` and the
operator force ``F_h(kT^-)`` (the force sensor's reading just before the new
command takes effect; with ``m_h > 0`` the force jumps with the command).

*Controller (discrete, period T).*

- impedance display (Section III.A): the spring-damper coupling (8),
  ``F_d = (b_c + k_c T/(z - 1)) (v_d - v_e)``: the spring extension
  ``s[k+1] = s[k] + T (v_d[k] - v_e[k])`` (rectangular rule), force
  ``k_c s[k] + b_c (v_d[k] - v_e[k])``.  ``sensing='position'`` instead
  renders Colgate and Schenkel's wall ``K x[k] + B (x[k] - x[k-1])/T`` from
  the sampled *position* (spring ``k_c`` on the exact position, damper
  ``b_c`` on the backward difference); only the free and rigid environments.
- admittance display (Section III.B): the PI velocity loop (13) with
  ``K_PI = K_p + K_i T/(z - 1)`` (the library's reading, finding 2),
  ``F_d = K_PI (v_d - v_com)``, and the mass-damper coupling (17),
  ``Y_cA = 1/b_c + T/(m_c (z - 1))``, which shunts the node
  ``v_com = v_e`` (this is what (18) says: ``F_e = F_meas - Z_cA v_e``).

*Environments (discrete, passive).*  ``free`` (``F_e = 0``), ``rigid``
(``v_e = 0``: the coupling is tied to a fixed point), ``wall``
(``Z_e = B_e + K_e (T/2)(z + 1)/(z - 1)``, a spring-damper integrated by
the trapezoidal rule, passive for every ``K_e, B_e >= 0``; it equals the
rectangular rule of (8) with damping ``B_e + K_e T/2``), and ``mass``, an
admittance-type environment (a virtual mass, ``Y_e = (T/(2 m_e))(z + 1)/(z - 1)``,
trapezoidal, lossless).

*Computational delay.*  ``delay=0``: the sample taken at ``kT`` produces
the force held on ``[kT, (k+1)T)`` (instantaneous computation).  This is
the loop the paper models: the exact hold has the same linear phase
``-w T/2`` as (5), which is a half-sample delay; the models differ in
magnitude (``sin(x)/x`` against ``cos(x)``, ``x = w T/2``) and in the
device model.  ``delay=1``: the force computed at ``kT`` is held on
``[(k+1)T, (k+2)T)`` (a full sample of computation time), a loop the paper
does not model.

Closed loop and structural equilibria
-------------------------------------
:func:`closed_loop_matrix` stacks the exact plant, the held force, the
delay register and the controller (whose state-space matrices are obtained
from the controller's own difference equations by linearity) into one
matrix ``Phi`` with ``xi[k+1] = Phi xi[k]``.  Its eigenvalues are the
closed-loop poles.  The velocity-integrating coupling (8) and the PI
integrator keep their own position estimate, independent of the handle
position, so with a grounded operator (``k_h > 0``) the loop has a *line of
equilibria* (the static force can split between the hand spring and the
coupling spring in many ways): an eigenvalue exactly at ``z = 1`` for every
parameter value, as has the handle position when nothing acts on it.
These equilibria are not instabilities; :func:`closed_loop_poles` sets
them aside (eigenvalues within 1e-10 of 1; their rounding error is below
1e-13, the nearest genuine poles are orders of magnitude farther) and
reports the spectral radius of the remaining poles.  ``radius < 1``: every
trajectory converges (to an equilibrium).  When the handle position is a
pure output (no hand spring, and a controller that does not read it) it is
left out, so that a steady drift is not taken for an instability.

``model='paper'`` builds the same loop as the paper models it: device and
operator by Tustin's rule (4) (i.e. the operator as the passive discrete
one-port ``Z_h(z)``), the hold by (5).  Comparing the two models on the same
termination separates the effect of the approximations from everything else.

Worst case and limits
---------------------
:func:`worst_termination` searches a :class:`TerminationFamily` (grips and
environments) for the least stable termination: a grid, then Nelder-Mead,
minimising the smallest damping ratio of the closed-loop poles (a search,
not a proof).  :func:`max_stable_k_c` and :func:`min_stable_b_c` bisect on
that worst case for the stability limit of the coupling, to compare with
:func:`twoport.design_impedance` and :func:`twoport.design_admittance`.

Energy and the passivity observer
---------------------------------
Along every simulation (:func:`simulate_loop`) the energy flows are computed
exactly: the stored mechanical energy ``W = M v^2/2 + k_h x^2/2``, the
dissipation ``(b + b_h) int v^2 dt`` (Van Loan's block exponential), the
energy delivered by the handle to the actuator, ``int F_d v dt =
sum u[k] (x[k+1] - x[k])`` (exact, because ``F_d`` is held), and the energy
the operator puts into the device port, ``E_port = int F_h v dt``.  The
passivity observer of Hannaford and Ryu (2002) is the sampled estimate
``po[n] = T sum_{k <= n} F_h[k] v[k]``, with the same sign (energy into the
interface from the operator): for a passive interface started at rest it
cannot fall below zero; a growing negative ``po`` is energy the interface
generates.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import scipy.linalg as sla
from scipy.optimize import minimize

from . import _validate as v
from .design import design_admittance, design_impedance
from .device import Z_dI
from .discrete import ZOH, tustin, z_of_w

__all__ = [
    "Human",
    "GRIPS",
    "Environment",
    "ImpedanceInterface",
    "AdmittanceInterface",
    "plant_zoh",
    "device_response",
    "controller_ss",
    "controller_frequency_response",
    "closed_loop_matrix",
    "ClosedLoopPoles",
    "closed_loop_poles",
    "SimResult",
    "simulate_loop",
    "passivity_observer",
    "growth_rate",
    "TerminationFamily",
    "DEFAULT_FAMILY",
    "WorstCase",
    "worst_termination",
    "StableRange",
    "max_stable_k_c",
    "min_stable_b_c",
]


# ------------------------------------------------------------- terminations

@dataclass(frozen=True)
class Human:
    """A passive operator grip: hand mass ``m_h`` (kg) on the handle, damper ``b_h`` (N s/m) and spring ``k_h`` (N/m) to a fixed hand anchor.

    All three are >= 0 and finite; ``Human()`` is no contact.
    """

    m_h: float = 0.0
    b_h: float = 0.0
    k_h: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "m_h", v.nonnegative("m_h", self.m_h, "kg"))
        object.__setattr__(self, "b_h", v.nonnegative("b_h", self.b_h, "N s/m"))
        object.__setattr__(self, "k_h", v.nonnegative("k_h", self.k_h, "N/m"))

    def label(self) -> str:
        """A short description, 3 significant digits; values below 1e-4 kg, 1e-3 N s/m, 0.1 N/m print as 0."""
        m_h, b_h, k_h = _tiny(self.m_h, 1e-4), _tiny(self.b_h, 1e-3), _tiny(self.k_h, 0.1)
        if m_h == 0 and b_h == 0 and k_h == 0:
            return "no contact"
        return f"m_h={m_h:.3g} kg, b_h={b_h:.3g} N s/m, k_h={k_h:.3g} N/m"


def _tiny(x, eps):
    return 0.0 if abs(x) < eps else x


#: Named grips from no contact to a stiff grip (all inside :data:`DEFAULT_FAMILY`).
GRIPS = {
    "none": Human(),
    "light": Human(0.05, 1.0, 100.0),
    "firm": Human(0.3, 10.0, 2000.0),
    "stiff": Human(1.0, 50.0, 1e5),
}

_ENV_KINDS = ("free", "rigid", "wall", "mass")


@dataclass(frozen=True)
class Environment:
    """A passive discrete virtual environment.

    ``kind`` is ``'free'`` (``F_e = 0``), ``'rigid'`` (``v_e = 0``),
    ``'wall'`` (spring ``K_e`` N/m and damper ``B_e`` N s/m to ground,
    trapezoidal rule, an impedance-type environment) or ``'mass'`` (a
    virtual mass ``m_e`` kg, trapezoidal rule, an admittance-type
    environment).  Use the constructors :meth:`free`, :meth:`rigid`,
    :meth:`wall`, :meth:`mass`.
    """

    kind: str
    K_e: float = 0.0
    B_e: float = 0.0
    m_e: float = math.inf

    def __post_init__(self):
        if self.kind not in _ENV_KINDS:
            raise ValueError(f"environment kind must be one of {_ENV_KINDS}, got {self.kind!r}")
        object.__setattr__(self, "K_e", v.nonnegative("K_e", self.K_e, "N/m"))
        object.__setattr__(self, "B_e", v.nonnegative("B_e", self.B_e, "N s/m"))
        if self.kind == "mass":
            object.__setattr__(self, "m_e", v.positive("m_e", self.m_e, "kg"))
        else:
            object.__setattr__(self, "m_e", v.positive_or_inf("m_e", self.m_e, "kg"))
        if self.kind != "wall" and (self.K_e != 0 or self.B_e != 0):
            raise ValueError(f"K_e and B_e apply only to kind='wall', got kind={self.kind!r}")
        if self.kind != "mass" and not math.isinf(self.m_e):
            raise ValueError(f"m_e applies only to kind='mass', got kind={self.kind!r}")

    @classmethod
    def free(cls):
        """Free space: the environment exerts no force."""
        return cls("free")

    @classmethod
    def rigid(cls):
        """A rigid constraint: the environment side of the coupling does not move."""
        return cls("rigid")

    @classmethod
    def wall(cls, K_e: float, B_e: float = 0.0):
        """A virtual wall, ``Z_e = B_e + K_e (T/2)(z + 1)/(z - 1)`` (passive for all ``K_e, B_e >= 0``)."""
        return cls("wall", K_e=K_e, B_e=B_e)

    @classmethod
    def mass(cls, m_e: float):
        """A virtual mass (admittance-type environment), ``Y_e = (T/(2 m_e))(z + 1)/(z - 1)``."""
        return cls("mass", m_e=m_e)

    def label(self) -> str:
        """A short description, 3 significant digits; values below 0.1 N/m and 1e-3 N s/m print as 0."""
        if self.kind == "wall":
            return f"wall K_e={_tiny(self.K_e, 0.1):.3g} N/m, B_e={_tiny(self.B_e, 1e-3):.3g} N s/m"
        if self.kind == "mass":
            return f"virtual mass m_e={self.m_e:.3g} kg"
        return self.kind


# --------------------------------------------------------------- interfaces

@dataclass(frozen=True)
class ImpedanceInterface:
    """Impedance display (3) + spring-damper coupling (8), sampled at ``T``.

    ``sensing='velocity'`` (default) is the paper's coupling (8) driven by
    the sampled velocity; ``sensing='position'`` is Colgate and Schenkel's
    wall ``k_c x[k] + b_c (x[k] - x[k-1])/T`` (free or rigid environment only).
    """

    m: float
    b: float
    T: float
    k_c: float
    b_c: float
    sensing: str = "velocity"

    def __post_init__(self):
        object.__setattr__(self, "m", v.positive("m", self.m, "kg"))
        object.__setattr__(self, "b", v.nonnegative("b", self.b, "N s/m"))
        object.__setattr__(self, "T", v.positive("T", self.T, "s"))
        object.__setattr__(self, "k_c", v.nonnegative("k_c", self.k_c, "N/m"))
        if self.sensing not in ("velocity", "position"):
            raise ValueError(f"sensing must be 'velocity' or 'position', got {self.sensing!r}")
        if self.sensing == "velocity":
            object.__setattr__(self, "b_c", v.positive("b_c", self.b_c, "N s/m"))
        else:
            object.__setattr__(self, "b_c", v.nonnegative("b_c", self.b_c, "N s/m"))

    display = "impedance"


@dataclass(frozen=True)
class AdmittanceInterface:
    """Admittance display (13) + mass-damper coupling (17), sampled at ``T``; ``m_c = inf`` is a pure damper."""

    m: float
    b: float
    T: float
    K_p: float
    K_i: float
    m_c: float
    b_c: float

    def __post_init__(self):
        object.__setattr__(self, "m", v.positive("m", self.m, "kg"))
        object.__setattr__(self, "b", v.nonnegative("b", self.b, "N s/m"))
        object.__setattr__(self, "T", v.positive("T", self.T, "s"))
        object.__setattr__(self, "K_p", v.nonnegative("K_p", self.K_p, "N s/m"))
        object.__setattr__(self, "K_i", v.nonnegative("K_i", self.K_i, "N/m"))
        object.__setattr__(self, "m_c", v.positive_or_inf("m_c", self.m_c, "kg"))
        object.__setattr__(self, "b_c", v.positive("b_c", self.b_c, "N s/m"))

    display = "admittance"


def _check_iface(iface):
    if not isinstance(iface, (ImpedanceInterface, AdmittanceInterface)):
        raise ValueError(f"iface must be an ImpedanceInterface or AdmittanceInterface, got {type(iface).__name__}")


def _check_env(iface, env):
    if not isinstance(env, Environment):
        raise ValueError(f"env must be an Environment, got {type(env).__name__}")
    if isinstance(iface, ImpedanceInterface) and iface.sensing == "position" and env.kind not in ("free", "rigid"):
        raise ValueError("sensing='position' (Colgate-Schenkel wall) supports only the 'free' and 'rigid' environments")


def _check_human(human):
    if not isinstance(human, Human):
        raise ValueError(f"human must be a Human, got {type(human).__name__}")


def _check_delay(delay):
    if isinstance(delay, (bool, np.bool_)) or delay not in (0, 1):
        raise ValueError(f"delay must be 0 or 1 (samples of computational delay), got {delay!r}")
    return int(delay)


# ------------------------------------------------------------------ plant

def _expm_batch(A):
    """Matrix exponential of a stack ``(N, n, n)`` of small matrices: scaling and squaring with a degree-16 Taylor polynomial.

    Each matrix is scaled by ``2^-s`` to a norm below 1/4 (truncation error
    below 1e-28 relative), so the result is accurate to rounding; much faster
    than a loop over :func:`scipy.linalg.expm` for 3x3 matrices.
    """
    A = np.asarray(A, dtype=float)
    N, n, _ = A.shape
    nrm = np.abs(A).sum(axis=2).max(axis=1)
    s = np.maximum(0, np.ceil(np.log2(np.maximum(nrm, 1e-300) / 0.25))).astype(int)
    X = A / (2.0 ** s)[:, None, None]
    eye = np.broadcast_to(np.eye(n), (N, n, n))
    E = eye.copy()
    term = eye.copy()
    for k in range(1, 17):
        term = term @ X / k
        E = E + term
    for i in range(int(s.max()) if N else 0):
        sq = E @ E
        E = np.where((i < s)[:, None, None], sq, E)
    return E


def _plant_batch(m, b, T, m_h, b_h, k_h):
    """Exact ZOH discretisation of the plant, batched over operator parameters.

    Returns ``Ad (N, 2, 2)``, ``Bd (N, 2)``, ``Cy (N, 3, 2)``, ``Dy (N, 3)``, ``M (N,)``
    for the state ``[x, v]``, input ``F_d`` (held) and sampled output ``[x, v, F_h(kT^-)]``.
    """
    m_h, b_h, k_h = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (m_h, b_h, k_h))
    m_h, b_h, k_h = np.broadcast_arrays(m_h, b_h, k_h)
    M = m + m_h
    Bt = b + b_h
    n = M.shape[0]
    # A T in the balanced coordinates [x, v T, F T^2/M] (entries of order 1), then undo the scaling.
    At = np.zeros((n, 3, 3))
    At[:, 0, 1] = 1.0
    At[:, 1, 0] = -k_h * T * T / M
    At[:, 1, 1] = -Bt * T / M
    At[:, 1, 2] = -1.0
    E = _expm_batch(At)
    sc = np.stack([np.ones(n), np.full(n, 1.0 / T), M / T**2], axis=1)
    E = E * sc[:, :, None] / sc[:, None, :]
    Ad = E[:, :2, :2]
    Bd = E[:, :2, 2]
    Cy = np.zeros((n, 3, 2))
    Cy[:, 0, 0] = 1.0
    Cy[:, 1, 1] = 1.0
    Cy[:, 2, 0] = -m * k_h / M
    Cy[:, 2, 1] = (m_h * b - m * b_h) / M
    Dy = np.zeros((n, 3))
    Dy[:, 2] = m_h / M
    return Ad, Bd, Cy, Dy, M


def _plant_batch_paper(m, b, T, m_h, b_h, k_h):
    """The paper's model of the same plant: Tustin's rule (4) applied to device + operator.

    The bilinear transform of the continuous system (input ``F``, outputs
    ``[x, v, F_h]``) is the loop of (7) with the operator as the passive
    discrete one-port ``Z_h(z) = m_h s + b_h + k_h/s`` at ``s = (2/T)(z-1)/(z+1)``:
    the bilinear substitution commutes with sums and inverses, so
    ``v = -Y(z) F`` with ``Y = 1/(Z_dI + Z_h)`` and ``F_h = -Z_h v``.  Returns
    ``Ad, Bd, Cd, Dd (N, 3), M`` (``Dd``: feedthrough of the force into the outputs).
    """
    m_h, b_h, k_h = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (m_h, b_h, k_h))
    m_h, b_h, k_h = np.broadcast_arrays(m_h, b_h, k_h)
    M = m + m_h
    Bt = b + b_h
    n = M.shape[0]
    A = np.zeros((n, 2, 2))
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -k_h / M
    A[:, 1, 1] = -Bt / M
    Bu = np.zeros((n, 2))
    Bu[:, 1] = -1.0 / M
    C = np.zeros((n, 3, 2))
    C[:, 0, 0] = 1.0
    C[:, 1, 1] = 1.0
    C[:, 2, 0] = -m * k_h / M
    C[:, 2, 1] = (m_h * b - m * b_h) / M
    D = np.zeros((n, 3))
    D[:, 2] = m_h / M
    eye = np.broadcast_to(np.eye(2), (n, 2, 2))
    P = eye - 0.5 * T * A
    Ad = np.linalg.solve(P, eye + 0.5 * T * A)
    Bd = np.linalg.solve(P, T * Bu[:, :, None])[:, :, 0]
    Cd = np.swapaxes(np.linalg.solve(np.swapaxes(P, 1, 2), np.swapaxes(C, 1, 2)), 1, 2)
    Dd = D + 0.5 * np.einsum("nij,nj->ni", C, Bd)
    return Ad, Bd, Cd, Dd, M


_MODELS = ("exact", "paper")


def _check_model(model):
    if model not in _MODELS:
        raise ValueError(f"model must be 'exact' (true sampled-data loop) or 'paper' (Tustin + (5)), got {model!r}")
    return model


def _plant(iface, m_h, b_h, k_h, model):
    """Plant batch in the common form ``(Ad, Bd, Cy, D_prev, D_app, M, alpha, beta)``.

    Outputs ``y = Cy p + D_prev u_prev + D_app f``, applied force
    ``f = alpha u + beta u_prev`` (``u``: this sample's command, ``u_prev``:
    the previous one).  Exact loop: ``f = u`` held, the force sensor sees
    ``u_prev`` through the hand mass.  Paper's model: ``f = (u + u_prev)/2``,
    i.e. ``ZOH(z) = (z + 1)/(2 z)`` of (5), into the Tustin plant.
    """
    if model == "exact":
        Ad, Bd, Cy, Dy, M = _plant_batch(iface.m, iface.b, iface.T, m_h, b_h, k_h)
        return Ad, Bd, Cy, Dy, np.zeros_like(Dy), M, 1.0, 0.0
    Ad, Bd, Cd, Dd, M = _plant_batch_paper(iface.m, iface.b, iface.T, m_h, b_h, k_h)
    return Ad, Bd, Cd, np.zeros_like(Dd), Dd, M, 0.5, 0.5


def plant_zoh(m: float, b: float, T: float, human: Human = Human()):
    """Exact zero-order-hold discretisation of device + operator.

    State ``p = [x, v]`` (handle position from the hand anchor, m; velocity,
    m/s); input ``F_d`` (N) held over ``[kT, (k+1)T)``;
    ``p[k+1] = Ad p[k] + Bd F_d[k]`` exactly.  The sampled outputs are
    ``y[k] = [x, v, F_h(kT^-)] = Cy p[k] + Dy F_d[k-1]``.

    Returns
    -------
    dict
        ``Ad (2, 2)``, ``Bd (2,)``, ``Cy (3, 2)``, ``Dy (3,)``, ``M`` (total mass, kg).
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    _check_human(human)
    Ad, Bd, Cy, Dy, M = _plant_batch(m, b, T, human.m_h, human.b_h, human.k_h)
    return {"Ad": Ad[0], "Bd": Bd[0], "Cy": Cy[0], "Dy": Dy[0], "M": float(M[0])}


def device_response(w, m: float, b: float, T: float, human: Human = Human(), model: str = "exact"):
    """Sampled velocity per unit commanded force, ``Y(z) = -v/F_d`` at ``z = exp(j w T)`` (device + operator).

    ``model='exact'``: the zero-order-hold equivalent of the continuous
    plant, ``-e_v (z I - Ad)^-1 Bd`` (what the true loop sees);
    ``model='paper'``: the paper's ``ZOH(z) / (Z_dI(z) + Z_h(z))`` with (4),
    (5), (6) and the operator ``Z_h = m_h s + b_h + k_h/s`` under Tustin's
    rule.  For ``b_h = k_h = m_h = 0`` and ``b -> 0`` their ratio
    (paper/exact) is ``cos^2(w T/2)``: the same phase, a gain that vanishes at
    the Nyquist frequency.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    _check_human(human)
    _check_model(model)
    z = z_of_w(w, T)
    if model == "paper":
        s = tustin(z, T)
        Zh = human.m_h * s + human.b_h + human.k_h / s
        return ZOH(z) / (Z_dI(z, m, b, T) + Zh)
    p = plant_zoh(m, b, T, human)
    Ad, Bd = p["Ad"], p["Bd"]
    det = (z - Ad[0, 0]) * (z - Ad[1, 1]) - Ad[0, 1] * Ad[1, 0]
    # second row of adj(zI - Ad) times Bd
    return -(Ad[1, 0] * Bd[0] + (z - Ad[0, 0]) * Bd[1]) / det


# ------------------------------------------------------------- controllers
#
# Each controller is written once, as the difference equations a haptic
# program would run, for one sample: ``step(xc, y) -> (xc_next, u)`` with
# ``y = [x, v, F_meas]``.  They are linear, so their state-space matrices
# are read off by applying the step to unit vectors (controller_ss).

_POS, _VEL, _FORCE = 0, 1, 2


def _controller_layout(iface, env):
    """Names and physical kinds (position / velocity / force) of the controller states."""
    names = []
    if isinstance(iface, ImpedanceInterface):
        if iface.sensing == "position":
            if env.kind == "rigid":
                names = [("x_prev", _POS), ("s", _POS)]
        else:
            if env.kind == "rigid":
                names = [("s", _POS)]
            elif env.kind == "wall":
                names = [("s", _POS), ("q", _POS)]
            elif env.kind == "mass":
                names = [("s", _POS), ("p", _VEL)]
    else:
        names = [("I", _POS)]
        if not math.isinf(iface.m_c):
            names.append(("w", _VEL))
        if env.kind == "wall":
            names.append(("q", _POS))
        elif env.kind == "mass":
            names.append(("p", _VEL))
    return names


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
        return np.array([x, s_new]), u, 0.0
    if env.kind == "rigid":
        (s,) = xc
        u = k_c * s + b_c * vd
        return np.array([s + T * vd]), u, 0.0
    if env.kind == "wall":
        s, q = xc
        Bw = env.B_e + 0.5 * env.K_e * T  # trapezoidal spring = rectangular spring + K_e T/2 of damping
        ve = (k_c * s - env.K_e * q + b_c * vd) / (b_c + Bw)
        u = k_c * s + b_c * (vd - ve)
        return np.array([s + T * (vd - ve), q + T * ve]), u, ve
    # mass: v_e = p + tau F, p[k+1] = p[k] + 2 tau F  (trapezoidal)
    s, p = xc
    tau = 0.5 * T / env.m_e
    u = (k_c * s + b_c * (vd - p)) / (1.0 + b_c * tau)
    ve = p + tau * u
    return np.array([s + T * (vd - ve), p + 2.0 * tau * u]), u, ve


def _admittance_step(iface, env, xc, y):
    T, b_c, m_c = iface.T, iface.b_c, iface.m_c
    vd, F = y[1], y[2]
    i = 0
    I = xc[i]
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
    u = iface.K_p * e + iface.K_i * I
    head = [I + T * e]
    if finite_mc:
        head.append(w + T * Fc / m_c)
    return np.array(head + nxt, dtype=float), u, vc


def _step(iface, env, xc, y):
    """One controller sample: returns ``(xc_next, F_d, v_e)`` (``v_e``: environment-side velocity)."""
    if isinstance(iface, ImpedanceInterface):
        return _impedance_step(iface, env, xc, y)
    return _admittance_step(iface, env, xc, y)


def controller_ss(iface, env: Environment):
    """State-space matrices of the sampled controller (coupling + environment [+ PI loop]).

    ``xc[k+1] = Ac xc[k] + Bc y[k]``, ``F_d[k] = Cc xc[k] + Dc y[k]`` with
    ``y = [x, v, F_meas]``.  Obtained from the controller's difference
    equations (the code :func:`simulate_loop` runs) by linearity.

    Returns
    -------
    dict
        ``Ac (n, n)``, ``Bc (n, 3)``, ``Cc (n,)``, ``Dc (3,)``, ``states`` (names).
    """
    _check_iface(iface)
    _check_env(iface, env)
    layout = _controller_layout(iface, env)
    n = len(layout)
    Ac = np.zeros((n, n))
    Bc = np.zeros((n, 3))
    Cc = np.zeros(n)
    Dc = np.zeros(3)
    for j in range(n):
        xn, u, _ = _step(iface, env, np.eye(n)[j], np.zeros(3))
        Ac[:, j] = xn
        Cc[j] = u
    for j in range(3):
        xn, u, _ = _step(iface, env, np.zeros(n), np.eye(3)[j])
        Bc[:, j] = xn
        Dc[j] = u
    return {"Ac": Ac, "Bc": Bc, "Cc": Cc, "Dc": Dc, "states": [nm for nm, _ in layout]}


def controller_frequency_response(iface, env: Environment, w, input: str = "v"):
    """Frequency response of the sampled controller at ``z = exp(j w T)``.

    ``input='v'``: ``F_d / v`` (the impedance the controller presents to
    the sampled velocity, e.g. ``Z_cI`` for a rigid environment);
    ``input='F'``: ``F_d / F_meas`` (admittance display).  For checking the
    difference equations against the paper's transfer functions.
    """
    if input not in ("v", "F"):
        raise ValueError(f"input must be 'v' or 'F', got {input!r}")
    if isinstance(iface, ImpedanceInterface) and iface.sensing == "position" and input == "v":
        raise ValueError("sensing='position' reads position, not velocity: its response to v is not defined")
    ss = controller_ss(iface, env)
    T = iface.T
    z = np.exp(1j * np.asarray(w, dtype=float) * T)
    j = 1 if input == "v" else 2
    Ac, Bc, Cc, Dc = ss["Ac"], ss["Bc"][:, j], ss["Cc"], ss["Dc"][j]
    n = Ac.shape[0]
    if n == 0:
        return np.full(z.shape, Dc, dtype=complex)
    out = np.empty(z.shape, dtype=complex)
    for idx, zz in np.ndenumerate(z):
        out[idx] = Cc @ np.linalg.solve(zz * np.eye(n) - Ac, Bc) + Dc
    return out


# -------------------------------------------------------------- closed loop

def _layout(iface, env, delay):
    """(name, kind) of every closed-loop state."""
    names = [("x", _POS), ("v", _VEL), ("F_prev", _FORCE)]
    if delay == 1:
        names.append(("F_next", _FORCE))
    return names + _controller_layout(iface, env)


def _phi_batch(iface, env, m_h, b_h, k_h, delay, model="exact"):
    """Closed-loop matrices for a batch of operators: ``Phi (N, n, n)``, state scales ``(N, n)``, ``drop_x (N,)``."""
    Phi, scale, reads_x = _assemble(iface, env, _plant(iface, m_h, b_h, k_h, model), delay)
    return Phi, scale, (np.atleast_1d(np.asarray(k_h, dtype=float)) == 0) & (not reads_x)


def _assemble(iface, env, plant, delay):
    """Stack a batch of plants (from :func:`_plant`) with the controller of ``(iface, env)``.

    Returns ``Phi``, the state scales and whether the controller reads the position ``x``.
    """
    Ad, Bd, Cy, Dp, Da, M, alpha, beta = plant
    ss = controller_ss(iface, env)
    Ac, Bc, Cc, Dc = ss["Ac"], ss["Bc"], ss["Cc"], ss["Dc"]
    N = Ad.shape[0]
    nc = Ac.shape[0]
    i_f = 2
    i_q = 3 if delay == 1 else None
    i_c = 3 + delay
    n = i_c + nc
    eye = np.eye(n)
    DcDa = np.einsum("j,nj->n", Dc, Da)  # (N,)
    # controller output fc = Cc xc + Dc y with y = Cy p + Dp u_prev + Da f, f = alpha u + beta u_prev
    base = np.zeros((N, n))
    base[:, 0:2] = np.einsum("j,njk->nk", Dc, Cy)
    base[:, i_f] = np.einsum("j,nj->n", Dc, Dp) + beta * DcDa
    base[:, i_c:] = Cc
    if delay == 0:
        fc = base / (1.0 - alpha * DcDa)[:, None]  # u = fc: the algebraic loop solved (paper's model only)
        urow = fc
    else:
        fc = base + (alpha * DcDa)[:, None] * eye[i_q][None, :]
        urow = np.broadcast_to(eye[i_q], (N, n))
    frow = alpha * urow + beta * eye[i_f][None, :]
    yrow = np.zeros((N, 3, n))
    yrow[:, :, 0:2] = Cy
    yrow[:, :, i_f] += Dp
    yrow += Da[:, :, None] * frow[:, None, :]
    Phi = np.zeros((N, n, n))
    Phi[:, 0:2, 0:2] = Ad
    Phi[:, 0:2, :] += Bd[:, :, None] * frow[:, None, :]
    Phi[:, i_f, :] = urow
    if delay == 1:
        Phi[:, i_q, :] = fc
    Phi[:, i_c:, :] = np.einsum("ij,njk->nik", Bc, yrow)
    Phi[:, i_c:, i_c:] += Ac
    kinds = np.array([k for _, k in _layout(iface, env, delay)])
    T = iface.T
    scale = np.empty((N, n))
    scale[:, kinds == _POS] = 1.0
    scale[:, kinds == _VEL] = 1.0 / T
    scale[:, kinds == _FORCE] = (M / T**2)[:, None]
    reads_x = bool(np.any(Bc[:, 0] != 0) or Dc[0] != 0)
    return Phi, scale, reads_x


def closed_loop_matrix(iface, human: Human, env: Environment, delay: int = 0, model: str = "exact"):
    """The discrete closed loop ``xi[k+1] = Phi xi[k]``: the true sampled-data loop (``model='exact'``) or the paper's model of it (``model='paper'``).

    State ``xi = [x, v, F_prev, (F_next if delay = 1), controller states]``:
    handle position and velocity, the force held on the previous interval
    (the force sensor sees it through the hand mass), the force computed
    but not yet applied (one-sample delay), then the states listed by
    :func:`controller_ss`.  With ``model='paper'`` the plant is the Tustin
    model (4) of device and operator (whose state only approximates
    ``[x, v]``), fed through ``ZOH(z) = (z + 1)/(2 z)`` of (5), and
    ``F_prev`` is the previous command.

    Returns
    -------
    (Phi, names)
    """
    _check_iface(iface)
    _check_human(human)
    _check_env(iface, env)
    delay = _check_delay(delay)
    _check_model(model)
    Phi = _phi_batch(iface, env, human.m_h, human.b_h, human.k_h, delay, model)[0]
    return Phi[0], [nm for nm, _ in _layout(iface, env, delay)]


_EQ_TOL = 1e-10


def _metrics(Phi, scale, drop_x=None):
    """Pole metrics after setting aside the structural equilibria.

    ``drop_x`` (bool per batch entry): the handle position is a pure output
    (``k_h = 0`` and the controller does not read it) and is left out, so
    that a steady drift of the whole system is not mistaken for a growing
    mode.  The eigenvalues are those of the balanced ``D^-1 Phi D`` (``D``
    the physical state scales); eigenvalues within ``1e-10`` of 1 are the
    equilibria (for the simple structural eigenvalue at 1 the rounding
    error is below 1e-14; the nearest genuine poles are orders of magnitude
    farther) and are set aside.  Returns ``radius (N,)`` (largest modulus
    of the others), ``zeta (N,)`` (smallest damping ratio ``-Re(s)/|s|``,
    ``s = log(z)``, of the others: negative iff unstable), ``n_equilibria``
    and the eigenvalues ``(N, n)`` (NaN in the place of a dropped position).
    """
    N, n, _ = Phi.shape
    S = Phi / scale[:, :, None] * scale[:, None, :]
    lam = np.full((N, n), np.nan + 0j)
    if drop_x is None:
        drop_x = np.zeros(N, dtype=bool)
    for sel, sub in ((~drop_x, slice(0, n)), (drop_x, slice(1, n))):
        if np.any(sel):
            lam[sel, sub] = np.linalg.eigvals(S[sel][:, sub, sub])
    valid = np.isfinite(lam)
    eq = valid & (np.abs(lam - 1.0) < _EQ_TOL)
    keep = valid & ~eq
    mod = np.where(keep, np.abs(lam), 0.0)
    rad = mod.max(axis=1) if n else np.zeros(N)
    with np.errstate(divide="ignore", invalid="ignore"):
        sl = np.log(np.where(keep & (mod > 1e-300), lam, 1e-300))
        z = -sl.real / np.abs(sl)
    z = np.where(np.isfinite(z), z, 1.0)
    zeta = np.where(keep, z, np.inf).min(axis=1) if n else np.ones(N)
    zeta = np.where(np.isfinite(zeta), zeta, 1.0)
    return rad, zeta, eq.sum(axis=1), lam


@dataclass(frozen=True)
class ClosedLoopPoles:
    """Closed-loop poles of the exact sampled-data loop.

    ``poles``: every eigenvalue of ``Phi``; ``n_equilibria``: how many of
    them (at ``z = 1``) belong to lines of equilibria and are set aside;
    ``radius``: the largest modulus of the others; ``stable``:
    ``radius < 1``; ``rate`` (1/s): ``log(radius)/T``, the exponential growth
    (> 0) or decay rate of the slowest mode; ``zeta``: the smallest damping
    ratio ``-Re(s)/|s|`` (``s = log(z)/T``) of the others, negative iff unstable.
    """

    poles: np.ndarray
    n_equilibria: int
    radius: float
    stable: bool
    rate: float
    zeta: float


def closed_loop_poles(iface, human: Human, env: Environment, delay: int = 0, model: str = "exact") -> ClosedLoopPoles:
    """Closed-loop poles for one termination (see :class:`ClosedLoopPoles`).

    ``model='exact'``: the true sampled-data loop; ``model='paper'``: the
    paper's model of it (Tustin device and operator, ZOH (5)), for comparison.
    """
    _check_iface(iface)
    _check_human(human)
    _check_env(iface, env)
    delay = _check_delay(delay)
    _check_model(model)
    Phi, scale, drop = _phi_batch(iface, env, human.m_h, human.b_h, human.k_h, delay, model)
    rad, zeta, nul, _ = _metrics(Phi, scale, drop)
    r = float(rad[0])
    rate = math.log(r) / iface.T if r > 0 else -math.inf
    return ClosedLoopPoles(np.sort_complex(np.linalg.eigvals(Phi[0])), int(nul[0]), r, bool(r < 1.0), rate,
                           float(zeta[0]))


# --------------------------------------------------------------- simulation

@dataclass(frozen=True)
class SimResult:
    """A simulation of the sampled-data loop; arrays at the sample instants ``t[k] = k T`` (``n + 1`` values).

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
    E = sla.expm(C * h)
    W = E[n:, n:].T @ E[:n, n:]
    return 0.5 * (W + W.T)


def passivity_observer(F, vel, T: float):
    """Hannaford and Ryu's passivity observer ``E_obs[n] = T sum_{k <= n} F[k] v[k]`` (J).

    With ``F`` the force applied *to* the interface and ``vel`` the velocity
    of the port, ``E_obs`` is the energy the interface has absorbed; a
    passive interface started at rest keeps ``E_obs >= 0`` (up to the
    sampling error of the sum).
    """
    T = v.positive("T", T, "s")
    F = np.asarray(F, dtype=float)
    vel = np.asarray(vel, dtype=float)
    if F.shape != vel.shape or F.ndim != 1:
        raise ValueError(f"F and vel must be 1-D arrays of the same length, got shapes {F.shape} and {vel.shape}")
    return T * np.cumsum(F * vel)


def simulate_loop(iface, human: Human, env: Environment, duration: float, x0: float = 0.0, v0: float = 0.0,
             delay: int = 0, substeps: int = 1, xc0=None, F_prev0: float = 0.0) -> SimResult:
    """Simulate the sampled-data loop for ``duration`` seconds (``round(duration/T)`` samples).

    The plant is propagated exactly (ZOH equivalent over ``T/substeps``);
    the controller runs its difference equations once per sample.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
    human : Human
    env : Environment
    duration : float
        Simulated time (s), at least one sample.
    x0, v0 : float
        Initial handle position from the hand anchor (m; ``x0 < 0`` with
        ``k_h > 0`` is a hand pushing forward) and velocity (m/s).
    delay : {0, 1}
        Samples of computational delay (module docstring).
    substeps : int
        Plant sub-steps per sample for the ``fine`` output (>= 1).
    xc0 : array, optional
        Initial controller state (default zeros; for the position-sensing
        wall the default is ``[x0, x0]``: the wall surface at the anchor).
    F_prev0 : float
        Force held before ``t = 0`` (N), seen by the force sensor at ``t = 0``
        through the hand mass.
    """
    _check_iface(iface)
    _check_human(human)
    _check_env(iface, env)
    delay = _check_delay(delay)
    duration = v.positive("duration", duration, "s")
    x0 = v.finite_real("x0", x0)
    v0 = v.finite_real("v0", v0)
    F_prev0 = v.finite_real("F_prev0", F_prev0)
    substeps = v.integer("substeps", substeps, 1)
    T = iface.T
    nsteps = int(round(duration / T))
    if nsteps < 1:
        raise ValueError(f"duration must cover at least one sample period T = {T:.6g} s, got {duration}")
    nc = len(_controller_layout(iface, env))
    if xc0 is None:
        xc = np.zeros(nc)
        if isinstance(iface, ImpedanceInterface) and iface.sensing == "position" and nc:
            xc = np.array([x0, x0])
    else:
        xc = np.asarray(xc0, dtype=float).reshape(-1)
        if xc.shape != (nc,) or not np.all(np.isfinite(xc)):
            raise ValueError(f"xc0 must hold {nc} finite controller states {[n for n, _ in _controller_layout(iface, env)]}")

    m, b = iface.m, iface.b
    m_h, b_h, k_h = human.m_h, human.b_h, human.k_h
    M, Bt = m + m_h, b + b_h
    h = T / substeps
    A = np.array([[0.0, 1.0, 0.0], [-k_h / M, -Bt / M, -1.0 / M], [0.0, 0.0, 0.0]])
    E = sla.expm(A * h)
    Ad, Bd = E[:2, :2], E[:2, 2]
    Qv = np.zeros((3, 3))
    Qv[1, 1] = 1.0
    Wv = _van_loan(A, Qv, h)  # int_0^h v^2 dt = xi' Wv xi, xi = [x, v, F]

    n1 = nsteps + 1
    out = {k: np.zeros(n1) for k in ("x", "v", "F_d", "F_h", "v_e", "W", "D", "E_act")}
    XC = np.zeros((n1, nc))
    fine_x = fine_v = fine_F = None
    if substeps > 1:
        nf = nsteps * substeps + 1
        fine_x, fine_v, fine_F = np.zeros(nf), np.zeros(nf), np.zeros(nf)
        fine_x[0], fine_v[0] = x0, v0
    p = np.array([x0, v0])
    f_prev = F_prev0
    f_next = 0.0  # delay = 1: force computed at the previous sample, applied now
    D = Eact = 0.0
    for k in range(n1):
        x, vel = p
        Fh = (m_h * f_prev + (m_h * b - m * b_h) * vel - m * k_h * x) / M
        y = np.array([x, vel, Fh])
        xc_next, u_c, ve = _step(iface, env, xc, y)
        f = u_c if delay == 0 else f_next
        out["x"][k], out["v"][k], out["F_h"][k], out["F_d"][k], out["v_e"][k] = x, vel, Fh, f, ve
        out["W"][k] = 0.5 * M * vel * vel + 0.5 * k_h * x * x
        out["D"][k], out["E_act"][k] = D, Eact
        XC[k] = xc
        if k == nsteps:
            break
        x_start = x
        for j in range(substeps):
            xi = np.array([p[0], p[1], f])
            D += Bt * float(xi @ Wv @ xi)
            p = Ad @ p + Bd * f
            if substeps > 1:
                i = k * substeps + j + 1
                fine_x[i], fine_v[i], fine_F[i - 1] = p[0], p[1], f
        Eact += f * (p[0] - x_start)
        xc = xc_next
        f_prev = f
        f_next = u_c
    # operator -> device port: E_port = (change of device kinetic energy) + b int v^2 + E_act;
    # the device's share of the dissipation is b/(b + b_h) of D.
    Wd = 0.5 * m * out["v"] ** 2
    Dd = out["D"] * (b / Bt) if Bt > 0 else np.zeros(n1)
    E_port = (Wd - Wd[0]) + Dd + out["E_act"]
    t = np.arange(n1) * T
    fine = {}
    if substeps > 1:
        fine_F[-1] = out["F_d"][-1]
        fine = {"t": np.arange(nsteps * substeps + 1) * h, "x": fine_x, "v": fine_v, "F_d": fine_F}
    return SimResult(t, out["x"], out["v"], out["F_d"], out["F_h"], out["v_e"], out["W"], out["D"],
                     out["E_act"], E_port, passivity_observer(out["F_h"], out["v"], T), XC, fine)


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
        raise ValueError(f"n_windows must be an integer >= 4 with at least 4 samples per window, got {n_windows!r}")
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


# ------------------------------------------------------- worst-case search

def _zero_log_map(u, hi, decades=4.0):
    """Map ``u`` in [0, 1] onto [0, hi], logarithmic over ``decades`` decades, with ``u = 0 -> 0``."""
    u = np.clip(u, 0.0, 1.0)
    return hi * (10.0 ** (decades * u) - 1.0) / (10.0 ** decades - 1.0)


def _log_map(u, lo, hi):
    u = np.clip(u, 0.0, 1.0)
    return lo * (hi / lo) ** u


@dataclass(frozen=True)
class TerminationFamily:
    """The passive terminations searched for the least stable one.

    Operator: ``m_h`` in ``[0, m_h_max]`` kg, ``b_h`` in ``[0, b_h_max]`` N s/m,
    ``k_h`` in ``[0, k_h_max]`` N/m.  Environments: the kinds in
    ``environments``; walls with ``K_e`` in ``[0, K_e_max]`` N/m and ``B_e``
    in ``[0, B_e_max]`` N s/m, virtual masses ``m_e`` in
    ``[m_e_min, m_e_max]`` kg.  Each parameter with a zero lower end is
    gridded on ``{0}`` and a logarithmic scale over the four decades below
    its maximum (``m_e``: logarithmic between its ends), with ``n_mass``
    points for masses, ``n_spring`` for stiffnesses and ``n_damper`` for
    dampers.  Then (``refine``) a bounded Nelder-Mead search from the worst
    grid point of each environment kind, over all parameters.
    """

    m_h_max: float = 1.0
    b_h_max: float = 50.0
    k_h_max: float = 1e5
    environments: tuple = ("free", "rigid", "wall", "mass")
    K_e_max: float = 1e6
    B_e_max: float = 100.0
    m_e_min: float = 1e-3
    m_e_max: float = 10.0
    n_mass: int = 6
    n_spring: int = 9
    n_damper: int = 3
    refine: bool = True

    def __post_init__(self):
        for name in ("m_h_max", "b_h_max", "k_h_max", "K_e_max", "B_e_max"):
            object.__setattr__(self, name, v.positive(name, getattr(self, name)))
        object.__setattr__(self, "m_e_min", v.positive("m_e_min", self.m_e_min, "kg"))
        object.__setattr__(self, "m_e_max", v.positive("m_e_max", self.m_e_max, "kg"))
        if self.m_e_min >= self.m_e_max:
            raise ValueError(f"m_e_min must be < m_e_max, got {self.m_e_min} and {self.m_e_max}")
        envs = tuple(self.environments)
        if not envs or any(e not in _ENV_KINDS for e in envs):
            raise ValueError(f"environments must be a non-empty subset of {_ENV_KINDS}, got {self.environments!r}")
        object.__setattr__(self, "environments", envs)
        for name in ("n_mass", "n_spring", "n_damper"):
            v.integer(name, getattr(self, name), 2)

    def human(self, u):
        """Operator for the unit-cube coordinates ``u = (u_m, u_b, u_k)``."""
        return Human(float(_zero_log_map(u[0], self.m_h_max)), float(_zero_log_map(u[1], self.b_h_max)),
                     float(_zero_log_map(u[2], self.k_h_max)))

    def env(self, kind, u=()):
        """Environment of ``kind`` for its unit-cube coordinates (wall: ``(u_K, u_B)``, mass: ``(u_m,)``)."""
        if kind == "wall":
            return Environment.wall(float(_zero_log_map(u[0], self.K_e_max)), float(_zero_log_map(u[1], self.B_e_max)))
        if kind == "mass":
            return Environment.mass(float(_log_map(u[0], self.m_e_min, self.m_e_max)))
        return Environment(kind)

    def _human_grid(self):
        gm, gb, gk = (np.linspace(0.0, 1.0, n) for n in (self.n_mass, self.n_damper, self.n_spring))
        return np.array(np.meshgrid(gm, gb, gk, indexing="ij")).reshape(3, -1).T

    def _env_grid(self, kind):
        if kind == "wall":
            gK, gB = np.linspace(0.0, 1.0, self.n_spring), np.linspace(0.0, 1.0, self.n_damper)
            return np.array(np.meshgrid(gK, gB, indexing="ij")).reshape(2, -1).T
        if kind == "mass":
            return np.linspace(0.0, 1.0, self.n_mass)[:, None]
        return np.zeros((1, 0))


#: The family of the issue: m_h in [0, 1] kg, b_h in [0, 50] N s/m, k_h in [0, 1e5] N/m, every environment kind.
DEFAULT_FAMILY = TerminationFamily()


@dataclass(frozen=True)
class WorstCase:
    """The least stable termination found.

    ``zeta``: its smallest closed-loop damping ratio (the search minimises
    it; negative iff unstable); ``radius``: its spectral radius (equilibria
    set aside); ``rate = log(radius)/T`` (1/s); ``human``, ``env``.
    """

    zeta: float
    radius: float
    rate: float
    human: Human
    env: Environment

    @property
    def stable(self) -> bool:
        """True when even the least stable termination found is stable."""
        return self.radius < 1.0


def _family_for(iface, family):
    if isinstance(iface, ImpedanceInterface) and iface.sensing == "position":
        kinds = tuple(k for k in family.environments if k in ("free", "rigid"))
        if not kinds:
            raise ValueError("sensing='position' supports only the 'free' and 'rigid' environments")
        return replace(family, environments=kinds)
    return family


def _grid_search(iface, family, delay, model):
    """For each environment kind, the worst grid point: list of (zeta, radius, u_human, kind, u_env)."""
    U = family._human_grid()
    mh = _zero_log_map(U[:, 0], family.m_h_max)
    bh = _zero_log_map(U[:, 1], family.b_h_max)
    kh = _zero_log_map(U[:, 2], family.k_h_max)
    plant = _plant(iface, mh, bh, kh, model)
    best = []
    for kind in family.environments:
        top = None
        for ue in family._env_grid(kind):
            env = family.env(kind, ue)
            Phi, scale, reads_x = _assemble(iface, env, plant, delay)
            rad, zeta, _, _ = _metrics(Phi, scale, (kh == 0) & (not reads_x))
            i = int(np.argmin(zeta))
            if top is None or zeta[i] < top[0]:
                top = (float(zeta[i]), float(rad[i]), U[i].copy(), kind, np.array(ue, dtype=float))
        best.append(top)
    return best


def _metrics_at(iface, family, kind, uh, ue, delay, model):
    h = family.human(uh)
    env = family.env(kind, ue)
    rad, zeta, _, _ = _metrics(*_phi_batch(iface, env, h.m_h, h.b_h, h.k_h, delay, model))
    return float(zeta[0]), float(rad[0])


_NM_EVALS = 30  # Nelder-Mead evaluations per searched parameter


def worst_termination(iface, family: TerminationFamily = DEFAULT_FAMILY, delay: int = 0,
                      model: str = "exact") -> WorstCase:
    """The termination of ``family`` with the smallest closed-loop damping ratio (the least stable one).

    A grid search over every environment kind, then (``family.refine``) a
    bounded Nelder-Mead minimisation of the damping ratio from the worst
    grid point of each kind.  The damping ratio, not the spectral radius, is
    minimised: slow, heavily loaded modes have radii close to 1 without
    being close to instability, and would mislead the search.  A search,
    not a proof: it returns the least stable termination *found*.
    """
    _check_iface(iface)
    if not isinstance(family, TerminationFamily):
        raise ValueError(f"family must be a TerminationFamily, got {type(family).__name__}")
    delay = _check_delay(delay)
    model = _check_model(model)
    family = _family_for(iface, family)
    results = []
    for z0, r0, uh, kind, ue in _grid_search(iface, family, delay, model):
        x0 = np.concatenate([uh, ue])
        best = (z0, r0, x0)
        if family.refine:
            nh = 3

            def f(xx):
                return _metrics_at(iface, family, kind, xx[:nh], xx[nh:], delay, model)[0]

            d = len(x0)
            simplex = [x0] + [np.clip(x0 + 0.08 * np.eye(d)[i] * (1 if x0[i] < 0.5 else -1), 0, 1) for i in range(d)]
            res = minimize(f, x0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * d,
                           options={"initial_simplex": np.array(simplex), "xatol": 1e-3, "fatol": 1e-9,
                                    "maxfev": _NM_EVALS * d})
            xr = np.clip(res.x, 0.0, 1.0)
            zr, rr = _metrics_at(iface, family, kind, xr[:nh], xr[nh:], delay, model)
            if zr < best[0]:
                best = (zr, rr, xr)
        results.append((best[0], best[1], kind, best[2]))
    zeta, r, kind, xx = min(results, key=lambda t: t[0])
    rate = math.log(r) / iface.T if r > 0 else -math.inf
    return WorstCase(zeta, r, rate, family.human(xx[:3]), family.env(kind, xx[3:]))


# ------------------------------------------------------ stability limits

@dataclass(frozen=True)
class StableRange:
    """A stability limit of the true loop over a termination family.

    ``value``: the limit (N/m for :func:`max_stable_k_c`, N s/m for
    :func:`min_stable_b_c`); ``worst``: the least stable termination just
    beyond the limit (the one that sets it); ``reason``: non-empty when no
    stable value was found in the searched range.
    """

    value: float
    worst: WorstCase | None
    reason: str = ""


def _per_termination_limit(make, human, env, delay, model, stable, unstable, rtol):
    """Bisection (geometric) for one termination between a ``stable`` and an ``unstable`` parameter value."""
    a, c = stable, unstable
    while abs(math.log(c / a)) > rtol:
        mid = math.sqrt(a * c)
        if closed_loop_poles(make(mid), human, env, delay, model).stable:
            a = mid
        else:
            c = mid
    return a


def _worst_limit(make, family, delay, model, stable_end, unstable_end, increasing, rtol, max_iter=6):
    """Limit over the family between a stable and an unstable parameter value.

    1. bisection with the grid-only search (cheap) to 10 %;
    2. the refined search at the unstable end gives the termination that
       sets the limit; bisection for that termination alone (to ``rtol``);
    3. the refined search just on the stable side of that limit: if it
       finds an unstable termination, it becomes the new candidate (step 2).
    """
    coarse = replace(family, refine=False)
    w_s = worst_termination(make(stable_end), coarse, delay, model)
    if not w_s.stable:
        return StableRange(math.nan, w_s, "the stable end of the searched range is already unstable for some termination of the family")
    w_u = worst_termination(make(unstable_end), coarse, delay, model)
    if w_u.stable:
        w_u = worst_termination(make(unstable_end), family, delay, model)
        if w_u.stable:
            return StableRange(unstable_end, w_u, "no instability found in the searched range")
    a, c = stable_end, unstable_end
    while abs(math.log(c / a)) > math.log(1.1):
        mid = math.sqrt(a * c)
        if worst_termination(make(mid), coarse, delay, model).stable:
            a = mid
        else:
            c = mid
    worst = worst_termination(make(c), family, delay, model)
    if worst.stable:
        worst = worst_termination(make(c), coarse, delay, model)
    lim = a
    for _ in range(max_iter):
        lim = _per_termination_limit(make, worst.human, worst.env, delay, model, stable_end, c, rtol)
        probe = lim * (1.0 - 10 * rtol) if increasing else lim * (1.0 + 10 * rtol)
        w = worst_termination(make(probe), family, delay, model)
        if w.stable:
            return StableRange(lim, worst)
        worst, c = w, probe
    return StableRange(lim, worst, "the family search did not settle")


def max_stable_k_c(m: float, b: float, T: float, b_c: float, k_c_start: float | None = None,
                   k_c_stop: float | None = None, family: TerminationFamily = DEFAULT_FAMILY, delay: int = 0,
                   rtol: float = 1e-6, model: str = "exact", sensing: str = "velocity") -> StableRange:
    """The largest spring stiffness ``k_c`` (N/m) for which the loop is stable for every termination found in ``family``.

    ``sensing='velocity'``: the coupling (8) with damping ``b_c``; the
    paper's counterpart is :func:`twoport.design_impedance` (``k_c_max``
    from (12)).  ``sensing='position'``: Colgate and Schenkel's wall
    ``k_c x[k] + b_c (x[k] - x[k-1])/T`` (``b_c >= 0``), whose counterpart is
    :func:`twoport.colgate_schenkel_max_stiffness`.

    The search starts at ``k_c_start`` (default: the bound's ``k_c_max/20``,
    or ``0.5 b/T`` when (12) is infeasible), which must be stable for every
    termination, and looks for the limit below ``k_c_stop`` (default ten
    times the bound's ``k_c_max``, or ``100 b/T``).  It assumes, as the
    bisection requires, that for each termination the stable ``k_c`` above
    ``k_c_start`` form an interval.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    rtol = v.positive("rtol", rtol)
    probe = ImpedanceInterface(m, b, T, 0.0, b_c, sensing)  # validates b_c and sensing
    b_c = probe.b_c
    d = design_impedance(m, b, T, b_c) if sensing == "velocity" else None
    if d is not None and d.feasible:
        ref_lo, ref_hi = d.k_c_max / 20.0, 10.0 * d.k_c_max
    else:
        bb = max(b, 1e-3)
        ref_lo, ref_hi = 0.5 * bb / T, 100.0 * bb / T
    lo = v.positive("k_c_start", k_c_start, "N/m") if k_c_start is not None else ref_lo
    hi = v.positive("k_c_stop", k_c_stop, "N/m") if k_c_stop is not None else ref_hi
    if lo >= hi:
        raise ValueError(f"k_c_start must be < k_c_stop, got {lo} and {hi}")

    def make(k):
        return ImpedanceInterface(m, b, T, k, b_c, sensing)

    return _worst_limit(make, family, _check_delay(delay), _check_model(model), lo, hi, True, rtol)


def min_stable_b_c(m: float, b: float, T: float, K_p: float, K_i: float, m_c: float = math.inf,
                   b_c_start: float | None = None, b_c_stop: float | None = None,
                   family: TerminationFamily = DEFAULT_FAMILY, delay: int = 0, rtol: float = 1e-6,
                   model: str = "exact") -> StableRange:
    """The smallest coupling damping ``b_c`` (N s/m) of the mass-damper (17) for which the true admittance loop is stable for every termination found in ``family``.

    The paper's counterpart is :func:`twoport.design_admittance`
    (``b_c_min`` from (21)).  Bisection between ``b_c_stop``, which must be
    stable for every termination (default: the bound's ``b_c_min`` when
    (21) is feasible, else ``m_c/T`` for a finite coupling mass -- above
    ``2 m_c/T`` the coupling's own pole ``1 - b_c T/m_c`` leaves the unit
    circle -- else ``1e6`` N s/m), and ``b_c_start`` (default
    ``1e-6 b_c_stop``); assumes that for each termination the stable
    ``b_c`` below ``b_c_stop`` form an interval.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    K_p = v.nonnegative("K_p", K_p, "N s/m")
    K_i = v.nonnegative("K_i", K_i, "N/m")
    m_c = v.positive_or_inf("m_c", m_c, "kg")
    rtol = v.positive("rtol", rtol)
    if b_c_stop is not None:
        hi = v.positive("b_c_stop", b_c_stop, "N s/m")
    else:
        d = design_admittance(m, b, T, K_p, K_i, m_c)
        hi = d.b_c_min if d.feasible else (m_c / T if math.isfinite(m_c) else 1e6)
    lo = v.positive("b_c_start", b_c_start, "N s/m") if b_c_start is not None else 1e-6 * hi
    if lo >= hi:
        raise ValueError(f"b_c_start must be < b_c_stop, got {lo} and {hi}")

    def make(bc):
        return AdmittanceInterface(m, b, T, K_p, K_i, m_c, bc)

    # stable end is hi; the limit is approached from above
    return _worst_limit(make, family, _check_delay(delay), _check_model(model), hi, lo, False, rtol)
