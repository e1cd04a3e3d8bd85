"""The plant: device (3) gripped by the operator, discretised exactly (the one zero-order-hold path)
or by
the paper's Tustin rule (4).

The continuous model is written once (:func:`continuous_plant`); the exact
loop takes its zero-order-hold equivalent with :func:`exact_zoh` (every
caller: the closed-loop matrix, the worst-case search and the time
simulation); the paper's model applies the bilinear transform to the same
matrices.
"""

from __future__ import annotations

import numpy as np

from .. import _validate as check
from ..device import Z_dI
from ..discrete import ZOH, tustin, z_of_w
from .interfaces import check_human, check_model
from .terminations import Human

__all__ = ["plant_zoh", "device_response"]


def expm(X):
    """Matrix exponential of a stack ``(..., n, n)`` of small matrices: scaling and squaring with a
    degree-16
    Taylor polynomial, carried as ``exp(X) - I``.

    Each matrix is scaled by ``2^-s`` to a norm below 1/4 (truncation error
    below 1e-28 relative), so the result is accurate to rounding; much faster
    than a loop over :func:`scipy.linalg.expm` for 3x3 matrices.  The sum
    and the squarings ``(I + R)^2 = I + (2 R + R R)`` work on ``R = exp(X) - I``
    and add the identity once at the end: over a short step ``exp(X)`` is
    close to ``I``, and carrying the identity would round away the low bits
    of ``R`` at every squaring (a systematic error that a simulation
    repeating the same step accumulates, e.g. in its energy balance).
    """
    X = np.asarray(X, dtype=float)
    lead, n = X.shape[:-2], X.shape[-1]
    A = X.reshape((-1, n, n))
    N = A.shape[0]
    nrm = np.abs(A).sum(axis=2).max(axis=1)
    s = np.maximum(0, np.ceil(np.log2(np.maximum(nrm, 1e-300) / 0.25))).astype(int)
    A = A / (2.0**s)[:, None, None]
    term = A.copy()
    R = A.copy()
    for k in range(2, 17):  # in place: the same operations, without a new array per step
        np.matmul(term, A, out=term)  # numpy buffers an output that overlaps an input
        term /= k
        R += term
    for i in range(int(s.max()) if N else 0):
        sq = 2.0 * R + R @ R
        # one matrix (the closed loop of one termination, the worst-case search's many calls):
        # every squaring applies, so no selection
        R = sq if N == 1 else np.where((i < s)[:, None, None], sq, R)
    return (R + np.eye(n)).reshape(lead + (n, n))


def exact_zoh(A, B, T, scale=None):
    """Exact zero-order-hold equivalent ``Ad = exp(A T)``, ``Bd = int_0^T exp(A t) dt B``, batched
    over the
    leading axes of ``A (..., n, n)`` and ``B (..., n, k)``.

    Both come from one exponential of the augmented matrix
    ``[[A, B], [0, 0]] T``.  ``scale (..., n + k)``, the physical size of each
    state and input: the exponential is taken in the balanced coordinates
    ``xi / scale`` (entries of order 1, so scaling and squaring stays short
    and accurate) and mapped back.
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    n, k = A.shape[-1], B.shape[-1]
    lead = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
    X = np.zeros(lead + (n + k, n + k))
    X[..., :n, :n] = A * T
    X[..., :n, n:] = B * T
    if scale is not None:
        s = np.asarray(scale, dtype=float)
        if s.shape != lead + (n + k,):
            s = np.broadcast_to(s, lead + (n + k,))
        X = X / s[..., :, None] * s[..., None, :]
    E = expm(X)
    if scale is not None:
        E = E * s[..., :, None] / s[..., None, :]
    return E[..., :n, :n], E[..., :n, n:]


def continuous_plant(m, b, m_h, b_h, k_h):
    """Device + operator in continuous time, batched over the operator parameters.

    State ``p = [x, v]``, input ``F_d``, outputs ``[x, v, F_h]``:
    ``dp/dt = A p + Bu F_d``, ``y = Cy p + Dy F_d`` (``F_h`` from the equation
    of motion ``M dv/dt = -B v - k_h x - F_d``, ``M = m + m_h``,
    ``B = b + b_h``).  Returns ``A (N, 2, 2)``, ``Bu (N, 2, 1)``,
    ``Cy (N, 3, 2)``, ``Dy (N, 3)``, ``M (N,)``.
    """
    if type(m_h) is float and type(b_h) is float and type(k_h) is float:  # one operator
        m_h, b_h, k_h = np.array([m_h]), np.array([b_h]), np.array([k_h])
    else:
        m_h, b_h, k_h = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (m_h, b_h, k_h))
        m_h, b_h, k_h = np.broadcast_arrays(m_h, b_h, k_h)
    M = m + m_h
    n = M.shape[0]
    A = np.zeros((n, 2, 2))
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -k_h / M
    A[:, 1, 1] = -(b + b_h) / M
    Bu = np.zeros((n, 2, 1))
    Bu[:, 1, 0] = -1.0 / M
    Cy = np.zeros((n, 3, 2))
    Cy[:, 0, 0] = 1.0
    Cy[:, 1, 1] = 1.0
    Cy[:, 2, 0] = -m * k_h / M
    Cy[:, 2, 1] = (m_h * b - m * b_h) / M
    Dy = np.zeros((n, 3))
    Dy[:, 2] = m_h / M
    return A, Bu, Cy, Dy, M


def zoh_plant(m, b, T, m_h, b_h, k_h):
    """Exact ZOH discretisation of the plant, batched over operator parameters.

    Returns ``Ad (N, 2, 2)``, ``Bd (N, 2)``, ``Cy (N, 3, 2)``, ``Dy (N, 3)``, ``M (N,)``:
    ``p[k+1] = Ad p[k] + Bd F_d[k]`` and the sampled outputs
    ``y[k] = [x, v, F_h(kT^-)] = Cy p[k] + Dy F_d[k-1]`` (the force held
    just before the sample).  The exponential is taken in the coordinates
    ``[x, v T, F T^2/M]``, whose entries are of order 1.
    """
    A, Bu, Cy, Dy, M = continuous_plant(m, b, m_h, b_h, k_h)
    scale = np.stack([np.ones_like(M), np.full_like(M, 1.0 / T), M / T**2], axis=1)
    Ad, Bd = exact_zoh(A, Bu, T, scale)
    return Ad, Bd[:, :, 0], Cy, Dy, M


def device_continuous_plant(ss, m, m_h, b_h, k_h):
    """A general device (state space ``(A, B, C)``, force in, handle velocity out, ``D = 0``)
    gripped by the operator: :func:`continuous_plant` for any linear device.

    State ``p = [x, x_d]`` (handle position, then the device's states), so
    that the position comes first as in :func:`continuous_plant`.  With
    ``F = F_h - F_d`` the net force on the handle and
    ``F_h = -(m_h dv/dt + b_h v + k_h x)``, ``dv/dt = C A x_d + C B F``::

        F = (-(m_h C A + b_h C) x_d - k_h x - F_d)/(1 + m_h C B).

    ``m``: the handle mass ``1/(C B)``.  Same returns as :func:`continuous_plant`
    (``M = m + m_h``, the scale of the force states).
    """
    A, B, C = ss
    m_h, b_h, k_h = (np.atleast_1d(np.asarray(a, dtype=float)) for a in (m_h, b_h, k_h))
    m_h, b_h, k_h = np.broadcast_arrays(m_h, b_h, k_h)
    n, N = A.shape[0], m_h.shape[0]
    den = 1.0 + m_h * float(C @ B)
    Kd = -(m_h[:, None] * (C @ A)[None, :] + b_h[:, None] * C[None, :]) / den[:, None]  # (N, n)
    Ap = np.zeros((N, n + 1, n + 1))
    Ap[:, 0, 1:] = C
    Ap[:, 1:, 1:] = A[None] + B[None, :, None] * Kd[:, None, :]
    Ap[:, 1:, 0] = B[None, :] * (-k_h / den)[:, None]
    Bu = np.zeros((N, n + 1, 1))
    Bu[:, 1:, 0] = B[None, :] * (-1.0 / den)[:, None]
    Cy = np.zeros((N, 3, n + 1))
    Cy[:, 0, 0] = 1.0
    Cy[:, 1, 1:] = C
    Cy[:, 2, 0] = -k_h / den  # F_h = F + F_d: the net force's state part ...
    Cy[:, 2, 1:] = Kd
    Dy = np.zeros((N, 3))
    Dy[:, 2] = 1.0 - 1.0 / den  # ... and the held force's share, m_h C B/(1 + m_h C B)
    return Ap, Bu, Cy, Dy, m + m_h


def plant_continuous(iface, m_h, b_h, k_h):
    """The continuous plant of ``iface``: the mass-damper (3) or its general ``device``."""
    if iface.device is None:
        return continuous_plant(iface.m, iface.b, m_h, b_h, k_h)
    return device_continuous_plant(iface._ss, iface.m, m_h, b_h, k_h)


def tustin_plant(continuous, T):
    """The paper's model of the plant: Tustin's rule (4) applied to device + operator.

    ``continuous``: the returns of :func:`continuous_plant` (or of
    :func:`device_continuous_plant`).  The bilinear transform of the
    continuous system (input ``F``, outputs ``[x, v, F_h]``) is the loop of
    (7) with the operator as the passive discrete one-port
    ``Z_h(z) = m_h s + b_h + k_h/s`` at ``s = (2/T)(z-1)/(z+1)``: the
    bilinear substitution commutes with sums and inverses, so
    ``v = -Y(z) F`` with ``Y = 1/(Z_dI + Z_h)`` and ``F_h = -Z_h v``.  Returns
    ``Ad, Bd, Cd, Dd (N, 3), M`` (``Dd``: feedthrough of the force into the outputs).
    """
    A, Bu, C, D, M = continuous
    eye = np.broadcast_to(np.eye(A.shape[-1]), A.shape)
    P = eye - 0.5 * T * A
    Ad = np.linalg.solve(P, eye + 0.5 * T * A)
    Bd = np.linalg.solve(P, T * Bu)[:, :, 0]
    Cd = np.swapaxes(np.linalg.solve(np.swapaxes(P, 1, 2), np.swapaxes(C, 1, 2)), 1, 2)
    Dd = D + 0.5 * np.einsum("nij,nj->ni", C, Bd)
    return Ad, Bd, Cd, Dd, M


def loop_plant(iface, m_h, b_h, k_h, model):
    """Plant batch in the common form ``(Ad, Bd, Cy, D_prev, D_app, M, alpha, beta)``.

    Outputs ``y = Cy p + D_prev u_prev + D_app f``, applied force
    ``f = alpha u + beta u_prev`` (``u``: this sample's command, ``u_prev``:
    the previous one).  Exact loop: ``f = u`` held, the force sensor sees
    ``u_prev`` through the hand mass.  Paper's model: ``f = (u + u_prev)/2``,
    i.e. ``ZOH(z) = (z + 1)/(2 z)`` of (5), into the Tustin plant.
    """
    if model == "exact":
        if iface.device is None:
            Ad, Bd, Cy, Dy, M = zoh_plant(iface.m, iface.b, iface.T, m_h, b_h, k_h)
        else:
            A, Bu, Cy, Dy, M = plant_continuous(iface, m_h, b_h, k_h)
            Ad, Bd = exact_zoh(A, Bu, iface.T)
            Bd = Bd[:, :, 0]
        return Ad, Bd, Cy, Dy, np.zeros_like(Dy), M, 1.0, 0.0
    Ad, Bd, Cd, Dd, M = tustin_plant(plant_continuous(iface, m_h, b_h, k_h), iface.T)
    return Ad, Bd, Cd, np.zeros_like(Dd), Dd, M, 0.5, 0.5


def _device(m, b, T, human):
    m = check.positive("m", m, "kg")
    b = check.nonnegative("b", b, "N s/m")
    T = check.positive("T", T, "s")
    check_human(human)
    return m, b, T


def plant_zoh(m: float, b: float, T: float, human: Human = Human()):
    """Exact zero-order-hold discretisation of device + operator.

    State ``p = [x, v]`` (handle position from the hand anchor, m; velocity,
    m/s); input ``F_d`` (N) held over ``[kT, (k+1)T)``;
    ``p[k+1] = Ad p[k] + Bd F_d[k]`` exactly.  The sampled outputs are
    ``y[k] = [x, v, F_h(kT^-)] = Cy p[k] + Dy F_d[k-1]``.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    human : Human
        The operator's grip (default: no contact).

    Returns
    -------
    dict
        ``Ad (2, 2)``, ``Bd (2,)``, ``Cy (3, 2)``, ``Dy (3,)``, ``M`` (total mass, kg).

    Raises
    ------
    ValueError
        If ``m``, ``b``, ``T`` is outside its range or ``human`` is not a :class:`Human` (the
        message names it).

    Examples
    --------
    Without a grip the velocity decays by ``exp(-b T/m)`` per sample:

    >>> import math
    >>> from twoport.sampled.plant import plant_zoh
    >>> p = plant_zoh(0.1, 1.0, 1e-3)
    >>> bool(abs(p["Ad"][1, 1] - math.exp(-1e-2)) < 1e-15), p["M"]
    (True, 0.1)
    """
    m, b, T = _device(m, b, T, human)
    Ad, Bd, Cy, Dy, M = zoh_plant(m, b, T, human.m_h, human.b_h, human.k_h)
    return {"Ad": Ad[0], "Bd": Bd[0], "Cy": Cy[0], "Dy": Dy[0], "M": float(M[0])}


def device_response(w, m: float, b: float, T: float, human: Human = Human(), model: str = "exact"):
    """Sampled velocity per unit commanded force, ``Y(z) = -v/F_d`` at ``z = exp(j w T)`` (device +
    operator).

    ``model='exact'``: the zero-order-hold equivalent of the continuous
    plant, ``-e_v (z I - Ad)^-1 Bd`` (what the true loop sees);
    ``model='paper'``: the paper's ``ZOH(z) / (Z_dI(z) + Z_h(z))`` with (4),
    (5), (6) and the operator ``Z_h = m_h s + b_h + k_h/s`` under Tustin's
    rule.  For ``b_h = k_h = m_h = 0`` and ``b -> 0`` their ratio
    (paper/exact) is ``cos^2(w T/2)``: the same phase, a gain that vanishes at
    the Nyquist frequency.

    Parameters
    ----------
    w : array of float, in (0, pi/T)
        Angular frequencies (rad/s).
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    human : Human
        The operator's grip (default: no contact).
    model : {'exact', 'paper'}
        The zero-order-hold equivalent or the paper's model.

    Returns
    -------
    ndarray of complex
        ``Y`` (m/(N s)) at each ``w``.

    Raises
    ------
    ValueError
        If a parameter, ``w`` or ``model`` is outside its range (the message names it).

    Examples
    --------
    At a quarter of the sampling rate, with ``b = 0``, the ratio is ``cos^2(pi/4) = 1/2``:

    >>> import math
    >>> from twoport.sampled.plant import device_response
    >>> w = [math.pi / 2e-3]
    >>> r = device_response(w, 0.1, 0.0, 1e-3, model="paper") / device_response(w, 0.1, 0.0, 1e-3)
    >>> bool(abs(r[0] - 0.5) < 1e-12)
    True
    """
    m, b, T = _device(m, b, T, human)
    check_model(model)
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
