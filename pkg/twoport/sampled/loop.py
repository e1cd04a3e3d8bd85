"""The closed loop ``xi[k+1] = Phi xi[k]`` (plant, held force, delay register, controller) and its
poles."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .controllers import FORCE, POS, VEL, controller_layout, linear_step
from .interfaces import check_env, check_iface, check_loop
from .plant import loop_plant
from .terminations import Environment, Human

__all__ = ["closed_loop_matrix", "ClosedLoopPoles", "closed_loop_poles"]


def _layout(iface, env, delay):
    """(name, kind) of every closed-loop state: the plant (``x, v`` for the mass-damper (3),
    ``x`` and the device's states ``x_d0, x_d1, ...`` for a general device), the held force,
    the forces waiting in the delay line (``F_next``, then ``F_next2``, ...), the controller."""
    if iface.device is None:
        names = [("x", POS), ("v", VEL)]
    else:  # the device's states, balanced as velocities (their scale only conditions Phi)
        names = [("x", POS)] + [(f"x_d{i}", VEL) for i in range(iface._ss[0].shape[0])]
    names.append(("F_prev", FORCE))
    names += [("F_next" + (str(j + 1) if j else ""), FORCE) for j in range(delay)]
    return names + controller_layout(iface, env)


def phi_batch(iface, env, m_h, b_h, k_h, delay, model="exact"):
    """Closed-loop matrices for a batch of operators, or for one operator and a grid of couplings
    (:func:`~twoport.sampled.controllers.grid_interface`): ``Phi (N, n, n)``, state scales
    ``(N, n)``, ``drop_x (N,)``."""
    Phi, scale, reads_x = assemble(iface, env, loop_plant(iface, m_h, b_h, k_h, model), delay)
    return Phi, scale, (np.atleast_1d(np.asarray(k_h, dtype=float)) == 0) & ~np.asarray(reads_x)


def assemble(iface, env, plant, delay, controllers=None, error=False):
    """Stack a batch of plants (from :func:`~twoport.sampled.plant.loop_plant`) with the controller
    of ``(iface, env)``.

    ``iface`` may carry a grid of couplings (:func:`~twoport.sampled.controllers.grid_interface`,
    ``N`` values): one plant is then closed with each of them.  ``controllers``: instead, the
    matrices ``(Ac, Bc, Cc, Dc)`` of :func:`~twoport.sampled.controllers.linear_step` stacked
    along a first axis of the plants' batch length ``N``, one controller per plant (the grid
    search's environments of one kind, all with the layout of ``env``).  Returns ``Phi``, the
    state scales and whether the controller reads the position ``x`` (per batch entry for a grid
    or stacked controllers).  ``error=True``: also ``E (N, n)``, the column of an error added to
    the position the controller reads (an encoder's quantisation: ``xi[k+1] = Phi xi + E e``),
    and the row ``(N, n + 1)`` of the force commanded at the sample (on ``[xi, e]``).
    """
    Ad, Bd, Cy, Dp, Da, M, alpha, beta = plant
    check_iface(iface)
    check_env(iface, env)
    if controllers is None:
        Ac, Bc, Cc, Dc, _, _ = linear_step(iface, env)  # the matrices of controller_ss
    else:
        Ac, Bc, Cc, Dc = controllers
    grid = Dc.ndim == 2
    N = max(Ad.shape[0], Dc.shape[0]) if grid else Ad.shape[0]
    if grid:  # one plant, N controllers: the plant's arrays repeated (views)
        Ad, Bd, Cy, Dp, Da = (np.broadcast_to(a, (N,) + a.shape[1:]) for a in (Ad, Bd, Cy, Dp, Da))
        M = np.broadcast_to(M, (N,))  # alpha, beta: scalars
    nc = Ac.shape[-1]
    npl = Ad.shape[-1]  # plant states: [x, v] or [x, x_d]
    i_f = npl
    i_q = npl + 1 if delay else None  # the delay line: i_q applied next, i_q + delay - 1 newest
    i_c = npl + 1 + delay
    n = i_c + nc
    cols = n + int(error)  # with ``error``: one more column, the error added to the position read
    eye = np.eye(n, cols)
    # one controller: "j,..."; a grid of them: "nj,..." (the same products, summed in one order)
    c = "n" if grid else ""
    DcDa = np.einsum(f"{c}j,nj->n", Dc, Da)  # (N,)
    # controller output fc = Cc xc + Dc y with y = Cy p + Dp u_prev + Da f (+ e on x),
    # f = alpha u + beta u_prev
    base = np.zeros((N, cols))
    base[:, 0:npl] = np.einsum(f"{c}j,njk->nk", Dc, Cy)
    base[:, i_f] = np.einsum(f"{c}j,nj->n", Dc, Dp) + beta * DcDa
    base[:, i_c:n] = Cc
    if error:
        base[:, n] = Dc[..., 0]
    if delay == 0:
        fc = (
            base / (1.0 - alpha * DcDa)[:, None]
        )  # u = fc: the algebraic loop solved (paper's model only)
        urow = fc
    else:
        fc = base + (alpha * DcDa)[:, None] * eye[i_q][None, :]
        urow = np.broadcast_to(eye[i_q], (N, cols))
    frow = alpha * urow + beta * eye[i_f][None, :]
    yrow = np.zeros((N, 3, cols))
    yrow[:, :, 0:npl] = Cy
    yrow[:, :, i_f] += Dp
    yrow += Da[:, :, None] * frow[:, None, :]
    if error:
        yrow[:, 0, n] += 1.0
    Phi = np.zeros((N, n, cols))
    Phi[:, 0:npl, 0:npl] = Ad
    Phi[:, 0:npl, :] += Bd[:, :, None] * frow[:, None, :]
    Phi[:, i_f, :] = urow
    for j in range(delay):  # the line shifts; the newest command enters at its end
        Phi[:, i_q + j, :] = eye[i_q + j + 1] if j < delay - 1 else fc
    Phi[:, i_c:, :] = np.einsum(f"{c}ij,njk->nik", Bc, yrow)
    Phi[:, i_c:, i_c:n] += Ac
    kinds = np.array([k for _, k in _layout(iface, env, delay)])
    T = iface.T
    scale = np.empty((N, n))
    scale[:, kinds == POS] = 1.0
    scale[:, kinds == VEL] = 1.0 / T
    scale[:, kinds == FORCE] = (M / T**2)[:, None]
    reads_x = (
        np.any(Bc[..., :, 0] != 0, axis=-1) | (Dc[..., 0] != 0)
        if grid
        else bool(np.any(Bc[:, 0] != 0) or Dc[0] != 0)
    )
    if error:
        return Phi[..., :n], scale, reads_x, Phi[..., n], fc
    return Phi, scale, reads_x


def closed_loop_matrix(iface, human: Human, env: Environment, delay: int = 0, model: str = "exact"):
    """The discrete closed loop ``xi[k+1] = Phi xi[k]``: the true sampled-data loop
    (``model='exact'``) or the paper's model of it (``model='paper'``).

    State ``xi = [x, v, F_prev, (F_next, F_next2, ... for delay >= 1), controller states]``:
    handle position and velocity, the force held on the previous interval
    (the force sensor sees it through the hand mass), the ``delay`` forces computed
    but not yet applied, then the states listed by :func:`controller_ss`.
    With ``model='paper'`` the plant is the Tustin model (4) of device and
    operator (whose state only approximates ``[x, v]``), fed through
    ``ZOH(z) = (z + 1)/(2 z)`` of (5), and ``F_prev`` is the previous command.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        The interface.
    human : Human
        The operator's grip.
    env : Environment
        The virtual environment.
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    model : {'exact', 'paper'}
        The true sampled-data loop or the paper's model of it.

    Returns
    -------
    Phi : ndarray of float, shape (n, n)
        The loop matrix (SI units per state).
    names : list of str
        The state names, in the order of ``xi``.

    Raises
    ------
    ValueError
        If an argument is not one the loop takes or ``delay`` is outside its range (the message
        names it).

    Examples
    --------
    >>> from twoport.sampled import GRIPS, Environment, ImpedanceInterface
    >>> from twoport.sampled.loop import closed_loop_matrix
    >>> i = ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 2.0)
    >>> Phi, names = closed_loop_matrix(i, GRIPS["firm"], Environment.rigid())
    >>> Phi.shape, names
    ((4, 4), ['x', 'v', 'F_prev', 's'])
    >>> closed_loop_matrix(i, GRIPS["firm"], Environment.rigid(), delay=2)[1]
    ['x', 'v', 'F_prev', 'F_next', 'F_next2', 's']
    """
    delay, model = check_loop(iface, human, env, delay, model)
    Phi = phi_batch(iface, env, human.m_h, human.b_h, human.k_h, delay, model)[0]
    return Phi[0], [nm for nm, _ in _layout(iface, env, delay)]


_EQ_TOL = 1e-10


def metrics(Phi, scale, drop_x=None):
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
    if N == 1:  # one termination (the worst-case search's many calls): no selection to make
        sub = slice(1, n) if drop_x[0] else slice(0, n)
        lam[:, sub] = np.linalg.eigvals(S[:, sub, sub])
    else:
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

    Parameters
    ----------
    poles : ndarray of complex
        Every eigenvalue of ``Phi``, sorted.
    n_equilibria : int >= 0
        Eigenvalues at ``z = 1`` set aside as lines of equilibria.
    radius : float >= 0
        Largest modulus of the other poles.
    stable : bool
        ``radius < 1``.
    rate : float
        ``log(radius)/T`` (1/s); ``-inf`` for ``radius = 0``.
    zeta : float
        Smallest damping ratio of the other poles.

    Examples
    --------
    >>> from twoport.sampled import GRIPS, Environment, ImpedanceInterface, closed_loop_poles
    >>> p = closed_loop_poles(ImpedanceInterface(0.1, 1.0, 1e-3, 1000.0, 2.0), GRIPS["firm"],
    ...                       Environment.rigid())
    >>> p.stable, p.n_equilibria, round(p.radius, 6)
    (True, 1, 0.985094)
    """

    poles: np.ndarray
    n_equilibria: int
    radius: float
    stable: bool
    rate: float
    zeta: float


def closed_loop_poles(
    iface, human: Human, env: Environment, delay: int = 0, model: str = "exact"
) -> ClosedLoopPoles:
    """Closed-loop poles for one termination (see :class:`ClosedLoopPoles`).

    ``model='exact'``: the true sampled-data loop; ``model='paper'``: the
    paper's model of it (Tustin device and operator, ZOH (5)), for comparison.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        The interface.
    human : Human
        The operator's grip.
    env : Environment
        The virtual environment.
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    model : {'exact', 'paper'}
        The true sampled-data loop or the paper's model of it.

    Returns
    -------
    ClosedLoopPoles

    Raises
    ------
    ValueError
        If an argument is not one the loop takes or ``delay`` is outside its range (the message
        names it).

    Examples
    --------
    The stiffest coupling of (12) is stable on a rigid wall; three times as stiff is not:

    >>> import twoport as tp
    >>> from twoport.sampled import Environment, Human, ImpedanceInterface, closed_loop_poles
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> for k_c in (d.k_c_max, 3 * d.k_c_max):
    ...     p = closed_loop_poles(ImpedanceInterface(0.1, 1.0, 1e-3, k_c, d.b_c), Human(),
    ...                           Environment.rigid())
    ...     print(p.stable, round(p.radius, 4))
    True 0.9892
    False 1.0791
    """
    delay, model = check_loop(iface, human, env, delay, model)
    Phi, scale, drop = phi_batch(iface, env, human.m_h, human.b_h, human.k_h, delay, model)
    rad, zeta, nul, _ = metrics(Phi, scale, drop)
    r = float(rad[0])
    rate = math.log(r) / iface.T if r > 0 else -math.inf
    return ClosedLoopPoles(
        np.sort_complex(np.linalg.eigvals(Phi[0])),
        int(nul[0]),
        r,
        bool(r < 1.0),
        rate,
        float(zeta[0]),
    )
