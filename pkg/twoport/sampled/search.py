"""The worst termination of a passive family and the stability limits of the couplings over it."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import _validate as check
from .._optional import require
from ..scalar import _root, verdict_boundary
from ..design import design_admittance, design_impedance
from .interfaces import (
    AdmittanceInterface,
    ImpedanceInterface,
    check_delay,
    check_iface,
    check_model,
)
from .controllers import linear_step
from .loop import assemble, metrics, phi_batch
from .plant import loop_plant
from .terminations import ENV_KINDS, Environment, Human

__all__ = [
    "TerminationFamily",
    "TerminationSet",
    "DEFAULT_FAMILY",
    "WorstCase",
    "worst_termination",
    "StableRange",
    "max_stable_k_c",
    "min_stable_b_c",
]


def _clip01(u):
    """``u`` clipped to [0, 1] (``np.clip``), except that one coordinate already inside (a float64
    of the Nelder-Mead point, the search's many single evaluations) is returned as it is,
    without the cost of the call."""
    if type(u) is np.float64 and 0.0 <= u <= 1.0:
        return u
    return np.clip(u, 0.0, 1.0)


def _zero_log_map(u, hi, decades=4.0):
    """Map ``u`` in [0, 1] onto [0, hi], logarithmic over ``decades`` decades, ``u = 0 -> 0``."""
    u = _clip01(u)
    return hi * (10.0 ** (decades * u) - 1.0) / (10.0**decades - 1.0)


def _log_map(u, lo, hi):
    u = _clip01(u)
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

    Parameters
    ----------
    m_h_max : float > 0
        Largest hand mass (kg).
    b_h_max : float > 0
        Largest hand damper (N s/m).
    k_h_max : float > 0
        Largest hand spring (N/m).
    environments : tuple of {'free', 'rigid', 'wall', 'mass'}, not empty
        The environment kinds searched.
    K_e_max : float > 0
        Largest wall spring (N/m).
    B_e_max : float > 0
        Largest wall damper (N s/m).
    m_e_min, m_e_max : float > 0, m_e_min < m_e_max
        Range of virtual masses (kg).
    n_mass, n_spring, n_damper : int >= 2
        Grid points per mass, stiffness and damper.
    refine : bool
        Refine the worst grid point by Nelder-Mead (scipy, imported when it runs).

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    The corners of the unit cube are the ends of the ranges:

    >>> from twoport.sampled import DEFAULT_FAMILY
    >>> DEFAULT_FAMILY.human((1, 1, 1))
    Human(m_h=1.0, b_h=50.0, k_h=100000.0)
    >>> DEFAULT_FAMILY.env("mass", (0,)).m_e
    0.001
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
            object.__setattr__(self, name, check.positive(name, getattr(self, name)))
        object.__setattr__(self, "m_e_min", check.positive("m_e_min", self.m_e_min, "kg"))
        object.__setattr__(self, "m_e_max", check.positive("m_e_max", self.m_e_max, "kg"))
        if self.m_e_min >= self.m_e_max:
            raise ValueError(f"m_e_min must be < m_e_max, got {self.m_e_min} and {self.m_e_max}")
        envs = tuple(self.environments)
        if not envs or any(e not in ENV_KINDS for e in envs):
            raise ValueError(
                f"environments must be a non-empty subset of {ENV_KINDS}, got {self.environments!r}"
            )
        object.__setattr__(self, "environments", envs)
        for name in ("n_mass", "n_spring", "n_damper"):
            check.integer(name, getattr(self, name), 2)

    def human(self, u):
        """Operator for the unit-cube coordinates ``u = (u_m, u_b, u_k)``."""
        return Human(*self._grip(u))

    def _grip(self, u):
        """``(m_h, b_h, k_h)`` of :meth:`human` as floats, in the family by construction (the
        search's evaluations skip the validation of a :class:`Human`)."""
        return (
            float(_zero_log_map(u[0], self.m_h_max)),
            float(_zero_log_map(u[1], self.b_h_max)),
            float(_zero_log_map(u[2], self.k_h_max)),
        )

    def env(self, kind, u=()):
        """Environment of ``kind`` for its unit-cube coordinates (wall: ``(u_K, u_B)``, mass:
        ``(u_m,)``)."""
        if kind == "wall":
            return Environment.wall(
                float(_zero_log_map(u[0], self.K_e_max)), float(_zero_log_map(u[1], self.B_e_max))
            )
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


@dataclass(frozen=True)
class TerminationSet:
    """A finite set of passive terminations, searched exhaustively: every grip of ``humans`` with
    every environment of ``envs`` (:class:`Human`, :class:`Environment`).

    :func:`worst_termination` returns the one with the smallest damping
    ratio, as for a :class:`TerminationFamily`; ``refine`` is there for the
    stability-limit searches and changes nothing (there is nothing between
    the points of a set to refine).

    Parameters
    ----------
    humans : sequence of Human, not empty
        The grips.
    envs : sequence of Environment, not empty
        The environments.
    refine : bool
        Ignored (kept for the limit searches).

    Raises
    ------
    ValueError
        If ``humans`` or ``envs`` is empty or holds another type (the message names it).

    Examples
    --------
    >>> from twoport.sampled import GRIPS, Environment, Human, TerminationSet
    >>> S = TerminationSet((Human(), GRIPS["firm"]), (Environment.rigid(), Environment.free()))
    >>> len(S.humans) * len(S.envs)
    4
    """

    humans: tuple
    envs: tuple
    refine: bool = False

    def __post_init__(self):
        humans, envs = tuple(self.humans), tuple(self.envs)
        if not humans or not all(isinstance(h, Human) for h in humans):
            raise ValueError("humans must be a non-empty sequence of twoport.sampled.Human")
        if not envs or not all(isinstance(e, Environment) for e in envs):
            raise ValueError("envs must be a non-empty sequence of twoport.sampled.Environment")
        object.__setattr__(self, "humans", humans)
        object.__setattr__(self, "envs", envs)


#: The default family of passive terminations: m_h in [0, 1] kg, b_h in [0, 50] N s/m, k_h in [0,
#: 1e5] N/m, every environment kind.
DEFAULT_FAMILY = TerminationFamily()


@dataclass(frozen=True)
class WorstCase:
    """The least stable termination found.

    ``zeta``: its smallest closed-loop damping ratio (the search minimises
    it; negative iff unstable); ``radius``: its spectral radius (equilibria
    set aside); ``rate = log(radius)/T`` (1/s); ``human``, ``env``.

    Parameters
    ----------
    zeta : float
        Smallest closed-loop damping ratio (negative iff unstable).
    radius : float >= 0
        Spectral radius, equilibria set aside.
    rate : float
        ``log(radius)/T`` (1/s).
    human : Human
        The grip found.
    env : Environment
        The environment found.

    Examples
    --------
    See :func:`worst_termination`.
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


def _optimize():
    """:mod:`scipy.optimize`, imported when a search first runs: ``import twoport`` (and with it
    this package) loads numpy only, and the simulation and the poles need nothing else."""
    return require("scipy.optimize", "twoport.sampled")


def _family_for(iface, family):
    if isinstance(iface, ImpedanceInterface) and iface.sensing == "position":
        if isinstance(family, TerminationSet):
            envs = tuple(e for e in family.envs if e.kind in ("free", "rigid"))
            kinds = tuple(e.kind for e in envs)
        else:
            kinds = tuple(k for k in family.environments if k in ("free", "rigid"))
        if not kinds:
            raise ValueError("sensing='position' supports only the 'free' and 'rigid' environments")
        if isinstance(family, TerminationSet):
            return replace(family, envs=envs)
        return replace(family, environments=kinds)
    return family


def _worst_of_set(iface, family, delay, model):
    """:func:`worst_termination` over a :class:`TerminationSet`: each environment closes every
    grip in one batch; the first smallest damping ratio."""
    mh, bh, kh = (np.array([getattr(h, a) for h in family.humans]) for a in ("m_h", "b_h", "k_h"))
    best = None
    for env in family.envs:
        rad, zeta, _, _ = metrics(*phi_batch(iface, env, mh, bh, kh, delay, model))
        i = int(np.argmin(zeta))
        if best is None or zeta[i] < best[0]:
            best = (float(zeta[i]), float(rad[i]), family.humans[i], env)
    zeta, r, human, env = best
    return WorstCase(zeta, r, math.log(r) / iface.T if r > 0 else -math.inf, human, env)


def _grid_search(iface, family, delay, model):
    """For each environment kind, the worst grid point: list of (zeta, radius, u_human, kind,
    u_env).

    All grid points of a kind in one batch: each environment's controller
    (:func:`linear_step`) closes the whole grid of operators, the ``P``
    environments' loops stacked environment by environment (``P H`` closed
    loops of ``H`` operators), then one :func:`metrics`.  Each closed loop is
    computed by the same operations as one environment at a time (the same
    bits: ``tests/test_sampled.py`` holds stacked controllers equal to a single
    one), in one pass instead of ``P`` (27 walls by default), and the worst is
    the one the loop over environments would pick: the first environment
    with the smallest of their minima, at its first minimising operator.
    """
    U = family._human_grid()
    mh = _zero_log_map(U[:, 0], family.m_h_max)
    bh = _zero_log_map(U[:, 1], family.b_h_max)
    kh = _zero_log_map(U[:, 2], family.k_h_max)
    plant = loop_plant(iface, mh, bh, kh, model)
    H = U.shape[0]
    best = []
    for kind in family.environments:
        grid = family._env_grid(kind)
        envs = [family.env(kind, ue) for ue in grid]
        P = len(envs)
        steps = [linear_step(iface, env)[:4] for env in envs]
        # environment-major: entry p H + h is environment p closing operator h
        controllers = tuple(np.repeat(np.stack(mats), H, axis=0) for mats in zip(*steps))
        plants = tuple(np.tile(a, (P,) + (1,) * (a.ndim - 1)) for a in plant[:6]) + plant[6:]
        Phi, scale, reads_x = assemble(iface, envs[0], plants, delay, controllers)
        rad, zeta, _, _ = metrics(Phi, scale, np.tile(kh == 0, P) & ~reads_x)
        rad, zeta = rad.reshape(P, H), zeta.reshape(P, H)
        i = np.argmin(zeta, axis=1)
        p = int(np.argmin(zeta[np.arange(P), i]))  # the first of the environments' minima
        h = int(i[p])
        best.append((float(zeta[p, h]), float(rad[p, h]), U[h].copy(), kind, np.array(grid[p])))
    return best


def _metrics_at(iface, family, kind, uh, ue, delay, model):
    env = family.env(kind, ue)
    rad, zeta, _, _ = metrics(*phi_batch(iface, env, *family._grip(uh), delay, model))
    return float(zeta[0]), float(rad[0])


_NM_EVALS = 30  # Nelder-Mead evaluations per searched parameter


def worst_termination(
    iface, family: TerminationFamily = DEFAULT_FAMILY, delay: int = 0, model: str = "exact"
) -> WorstCase:
    """The termination of ``family`` with the smallest closed-loop damping ratio (the least stable
    one).

    A grid search over every environment kind, then (``family.refine``) a
    bounded Nelder-Mead minimisation of the damping ratio from the worst
    grid point of each kind; over a :class:`TerminationSet`, every
    termination of the set.  The damping ratio, not the spectral radius, is
    minimised: slow, heavily loaded modes have radii close to 1 without
    being close to instability, and would mislead the search.  A search,
    not a proof: it returns the least stable termination *found*.

    Parameters
    ----------
    iface : ImpedanceInterface or AdmittanceInterface
        The interface.
    family : TerminationFamily or TerminationSet
        The terminations searched (default :data:`DEFAULT_FAMILY`).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    model : {'exact', 'paper'}
        The true sampled-data loop or the paper's model of it.

    Returns
    -------
    WorstCase

    Raises
    ------
    ValueError
        If an argument is not one the loop takes or is outside its range (the message names
        it).

    Examples
    --------
    The stiffest coupling of (12) over four terminations: the rigid wall without a hand is
    the least damped:

    >>> import twoport as tp
    >>> from twoport.sampled import (GRIPS, Environment, Human, ImpedanceInterface,
    ...                              TerminationSet, worst_termination)
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> S = TerminationSet((Human(), GRIPS["firm"]), (Environment.rigid(), Environment.free()))
    >>> w = worst_termination(ImpedanceInterface(0.1, 1.0, 1e-3, d.k_c_max, d.b_c), S)
    >>> w.stable, w.env.kind, w.human.label(), round(w.radius, 4)
    (True, 'rigid', 'no contact', 0.9892)
    """
    check_iface(iface)
    if not isinstance(family, (TerminationFamily, TerminationSet)):
        raise ValueError(
            f"family must be a TerminationFamily or a TerminationSet, got {type(family).__name__}"
        )
    delay = check_delay(delay)
    model = check_model(model)
    family = _family_for(iface, family)
    if isinstance(family, TerminationSet):
        return _worst_of_set(iface, family, delay, model)
    results = []
    for z0, r0, uh, kind, ue in _grid_search(iface, family, delay, model):
        x0 = np.concatenate([uh, ue])
        best = (z0, r0, x0)
        if family.refine:
            nh = 3

            def f(xx):
                return _metrics_at(iface, family, kind, xx[:nh], xx[nh:], delay, model)[0]

            d = len(x0)
            simplex = [x0] + [
                np.clip(x0 + 0.08 * np.eye(d)[i] * (1 if x0[i] < 0.5 else -1), 0, 1)
                for i in range(d)
            ]
            res = _optimize().minimize(
                f,
                x0,
                method="Nelder-Mead",
                bounds=[(0.0, 1.0)] * d,
                options={
                    "initial_simplex": np.array(simplex),
                    "xatol": 1e-3,
                    "fatol": 1e-9,
                    "maxfev": _NM_EVALS * d,
                },
            )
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

    Parameters
    ----------
    value : float
        The limit (N/m or N s/m).
    worst : WorstCase or None
        The termination that sets it.
    reason : str
        Why no limit was found ('' otherwise).

    Examples
    --------
    See :func:`max_stable_k_c`.
    """

    value: float
    worst: WorstCase | None
    reason: str = ""


def _log_radius(make, human, env, delay, model):
    """``log p -> log(radius)`` of the loop with parameter ``p`` and one termination: < 0 iff
    stable."""

    def f(log_p):
        Phi, scale, drop = phi_batch(
            make(math.exp(log_p)), env, human.m_h, human.b_h, human.k_h, delay, model
        )
        return math.log(max(float(metrics(Phi, scale, drop)[0][0]), 1e-300))

    return f


def _per_termination_limit(make, human, env, delay, model, stable, unstable, rtol):
    """The stability limit for one termination between a ``stable`` and an ``unstable``
    parameter value, to ``rtol/2`` relative.

    Brent's root finder (:func:`twoport.scalar._root`, step for step
    :func:`scipy.optimize.brentq`) on ``log(radius)``
    as a function of ``log p``: smooth near the limit (the radius is the
    modulus of one pole pair there), so the secant and inverse-quadratic
    steps converge superlinearly, about 9 pole evaluations where the
    geometric bisection this replaces needed 23 for ``rtol = 1e-6``; the
    bracket keeps it safe where the radius has a kink (two pole pairs
    crossing).
    """
    g = _log_radius(make, human, env, delay, model)
    seen = {}

    def f(x):  # brentq starts with the two ends, evaluated here already
        if x not in seen:
            seen[x] = g(x)
        return seen[x]

    lo, hi = math.log(stable), math.log(unstable)
    # no sign change (the termination is unstable at the stable end, or stable at the unstable
    # one): the end a bisection would have converged to
    if f(lo) >= 0:
        return stable
    if f(hi) < 0:
        return unstable
    return math.exp(_root(f, lo, hi, 0.5 * rtol))


def _worst_limit(
    make, family, delay, model, stable_end, unstable_end, increasing, rtol, max_iter=6
):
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
        return StableRange(
            math.nan,
            w_s,
            "the stable end of the searched range is already unstable for some termination of "
            "the family",
        )
    w_u = worst_termination(make(unstable_end), coarse, delay, model)
    if w_u.stable:
        w_u = worst_termination(make(unstable_end), family, delay, model)
        if w_u.stable:
            return StableRange(unstable_end, w_u, "no instability found in the searched range")
    a, c = verdict_boundary(  # to 10 %, the ends' verdicts known from w_s and w_u
        lambda p: worst_termination(make(p), coarse, delay, model).stable,
        stable_end,
        unstable_end,
        n=200,
        log=True,
        rtol=0.1,
        ends_checked=True,
    )
    worst = worst_termination(make(c), family, delay, model)
    if worst.stable:
        worst = worst_termination(make(c), coarse, delay, model)
    lim = a
    for _ in range(max_iter):
        lim = _per_termination_limit(
            make, worst.human, worst.env, delay, model, stable_end, c, rtol
        )
        probe = lim * (1.0 - 10 * rtol) if increasing else lim * (1.0 + 10 * rtol)
        w = worst_termination(make(probe), family, delay, model)
        if w.stable:
            return StableRange(lim, worst)
        worst, c = w, probe
    return StableRange(lim, worst, "the family search did not settle")


def max_stable_k_c(
    m: float | None,
    b: float | None,
    T: float,
    b_c: float,
    k_c_start: float | None = None,
    k_c_stop: float | None = None,
    family: TerminationFamily = DEFAULT_FAMILY,
    delay: int = 0,
    rtol: float = 1e-6,
    model: str = "exact",
    sensing: str = "velocity",
    velocity: str = "ideal",
    device=None,
) -> StableRange:
    """The largest spring stiffness ``k_c`` (N/m) for which the loop is stable for every termination
    found in ``family``.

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

    ``velocity``, ``device``: as for :class:`ImpedanceInterface` (a general
    device with ``m = b = None``; its default range is that of
    :func:`twoport.general.design_impedance` with this ``delay`` and
    ``velocity``).  ``family`` may also be a :class:`TerminationSet`.

    Parameters
    ----------
    m : float > 0, or None with ``device``
        Device mass (kg).
    b : float >= 0, or None with ``device``
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    b_c : float > 0 (``sensing='velocity'``), float >= 0 (``'position'``)
        Coupling damper (N s/m).
    k_c_start, k_c_stop : float > 0, k_c_start < k_c_stop, optional
        The search range (N/m).
    family : TerminationFamily or TerminationSet
        The terminations (default :data:`DEFAULT_FAMILY`).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    rtol : float > 0
        Relative width of the final bracket.
    model : {'exact', 'paper'}
        The true loop or the paper's model.
    sensing : {'velocity', 'position'}
        As for :class:`ImpedanceInterface`.
    velocity : {'ideal', 'backward_difference'}
        As for :class:`ImpedanceInterface`.
    device : twoport.general.Device, optional
        A general linear device in place of ``m`` and ``b``.

    Returns
    -------
    StableRange

    Raises
    ------
    ValueError
        If an argument is outside its range or ``k_c_start >= k_c_stop`` (the message names
        it).

    Examples
    --------
    On a rigid wall without a hand the limit is Jury's ``(b + b_c)/T``
    (:func:`twoport.toy.line.released_hand_rigid_limit`), about 23 % above what (12) allows:

    >>> import twoport as tp
    >>> from twoport.sampled import Environment, Human, TerminationSet, max_stable_k_c
    >>> d = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> r = max_stable_k_c(0.1, 1.0, 1e-3, d.b_c,
    ...                    family=TerminationSet((Human(),), (Environment.rigid(),)))
    >>> bool(abs(r.value / ((1.0 + d.b_c) / 1e-3) - 1) < 1e-6), round(r.value / d.k_c_max, 3)
    (True, 1.232)
    >>> r.worst.stable, r.reason
    (False, '')
    """
    # validates m, b, T, b_c, sensing, velocity and the device
    probe = ImpedanceInterface(m, b, T, 0.0, b_c, sensing, velocity, device)
    assert probe.m is not None and probe.b is not None  # set (from the device when it is given)
    m, b, T, b_c, device = probe.m, probe.b, probe.T, probe.b_c, probe.device
    rtol = check.positive("rtol", rtol)
    delay = check_delay(delay)
    if sensing != "velocity":
        d = None
    elif device is None:
        d = design_impedance(m, b, T, b_c)
    else:
        from ..general.design import design_impedance as general_design  # scipy: on use

        d = general_design(device, T, b_c, delay, velocity)
    if d is not None and d.feasible:
        ref_lo, ref_hi = d.k_c_max / 20.0, 10.0 * d.k_c_max
    else:
        bb = max(b, 1e-3)
        ref_lo, ref_hi = 0.5 * bb / T, 100.0 * bb / T
    lo = check.positive("k_c_start", k_c_start, "N/m") if k_c_start is not None else ref_lo
    hi = check.positive("k_c_stop", k_c_stop, "N/m") if k_c_stop is not None else ref_hi
    if lo >= hi:
        raise ValueError(f"k_c_start must be < k_c_stop, got {lo} and {hi}")

    def make(k):
        return replace(probe, k_c=k)

    return _worst_limit(make, family, delay, check_model(model), lo, hi, True, rtol)


def min_stable_b_c(
    m: float | None,
    b: float | None,
    T: float,
    K_p: float,
    K_i: float,
    m_c: float = math.inf,
    b_c_start: float | None = None,
    b_c_stop: float | None = None,
    family: TerminationFamily = DEFAULT_FAMILY,
    delay: int = 0,
    rtol: float = 1e-6,
    model: str = "exact",
    velocity: str = "ideal",
    device=None,
) -> StableRange:
    """The smallest coupling damping ``b_c`` (N s/m) of the mass-damper (17) for which the true
    admittance loop is stable for every termination found in ``family``.

    The paper's counterpart is :func:`twoport.design_admittance`
    (``b_c_min`` from (21)).  Bisection between ``b_c_stop``, which must be
    stable for every termination (default: the bound's ``b_c_min`` when
    (21) is feasible, else ``m_c/T`` for a finite coupling mass -- above
    ``2 m_c/T`` the coupling's own pole ``1 - b_c T/m_c`` leaves the unit
    circle -- else ``1e6`` N s/m), and ``b_c_start`` (default
    ``1e-6 b_c_stop``); assumes that for each termination the stable
    ``b_c`` below ``b_c_stop`` form an interval.

    ``velocity``, ``device``: as for :class:`AdmittanceInterface` (a general
    device with ``m = b = None``; the default ``b_c_stop`` is then that of
    its handle mass and static damping in (21)).

    Parameters
    ----------
    m : float > 0, or None with ``device``
        Device mass (kg).
    b : float >= 0, or None with ``device``
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    K_p : float >= 0
        Proportional gain (N s/m).
    K_i : float >= 0
        Integral gain (N/m).
    m_c : float > 0 or inf
        Coupling mass (kg); ``inf`` is a pure damper.
    b_c_start, b_c_stop : float > 0, b_c_start < b_c_stop, optional
        The search range (N s/m).
    family : TerminationFamily or TerminationSet
        The terminations (default :data:`DEFAULT_FAMILY`).
    delay : int, 0 <= delay <= 10
        Computation delay (samples).
    rtol : float > 0
        Relative width of the final bracket.
    model : {'exact', 'paper'}
        The true loop or the paper's model.
    velocity : {'ideal', 'backward_difference'}
        As for :class:`AdmittanceInterface`.
    device : twoport.general.Device, optional
        A general linear device in place of ``m`` and ``b``.

    Returns
    -------
    StableRange

    Raises
    ------
    ValueError
        If an argument is outside its range or ``b_c_start >= b_c_stop`` (the message names
        it).

    Examples
    --------
    Against the rigid and free environments alone no ``b_c`` down to ``1e-6`` times the
    bound's is unstable, and the result says so:

    >>> from twoport.sampled import Environment, Human, TerminationSet, min_stable_b_c
    >>> S = TerminationSet((Human(),), (Environment.rigid(), Environment.free()))
    >>> r = min_stable_b_c(0.1, 1.0, 1e-3, 20.0, 500.0, family=S)
    >>> round(r.value, 8), r.reason
    (0.00395, 'no instability found in the searched range')
    """
    # validates m, b, T, K_p, K_i, m_c, velocity and the device
    probe = AdmittanceInterface(m, b, T, K_p, K_i, m_c, 1.0, velocity, device)
    assert probe.m is not None and probe.b is not None  # set (from the device when it is given)
    m, b, T, K_p, K_i, m_c = probe.m, probe.b, probe.T, probe.K_p, probe.K_i, probe.m_c
    rtol = check.positive("rtol", rtol)
    if b_c_stop is not None:
        hi = check.positive("b_c_stop", b_c_stop, "N s/m")
    else:
        d = design_admittance(m, b, T, K_p, K_i, m_c) if b > 0 or device is None else None
        hi = d.b_c_min if d is not None and d.feasible else (m_c / T if math.isfinite(m_c) else 1e6)
    lo = check.positive("b_c_start", b_c_start, "N s/m") if b_c_start is not None else 1e-6 * hi
    if lo >= hi:
        raise ValueError(f"b_c_start must be < b_c_stop, got {lo} and {hi}")

    def make(bc):
        return replace(probe, b_c=bc)

    # stable end is hi; the limit is approached from above
    return _worst_limit(make, family, check_delay(delay), check_model(model), hi, lo, False, rtol)
