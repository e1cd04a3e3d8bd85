"""The toy's contact along one line: the bound's couplings, the exact contact poles, thresholds, the
rendered stiffness.

A push into the block's face along x is a one-dimensional loop: the device
and the grip under the held force, the coupling (8), and a rigid or
penalty wall.  In steady contact it is linear, and it is exactly the loop
:func:`twoport.sampled.closed_loop_poles` analyses (the toy's penalty wall
``(k_w, b_w)`` is the trapezoidal wall ``K_e = k_w``, ``B_e = b_w - k_w T/2``).
So the poles here come from :mod:`twoport.sampled`, and the simulated
side is the toy's one engine, started in steady contact
(:func:`twoport.toy.contact_run`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import _validate as v
from ..sampled.timeseries import growth_rate
from .scene import Scenario, exact_environment
from .trace import contact_run

__all__ = [
    "BoundCoupling",
    "couplings_at_fractions",
    "contact_poles",
    "released_hand_rigid_limit",
    "expected_contact_stiffness",
    "contact_growth_rate",
    "instability_threshold",
]


@dataclass(frozen=True)
class BoundCoupling:
    """A coupling at ``fraction`` times the largest stiffness admitted by (12).

    ``k_c = fraction * k_c_bound`` (N/m) with damping ``b_c`` (N s/m);
    ``unconditionally_stable`` is the verdict of :func:`twoport.check_impedance`.

    Parameters
    ----------
    fraction : float > 0
        Multiple of the bound's ``k_c,max``.
    k_c : float > 0
        Coupling spring (N/m).
    b_c : float >= 0
        Coupling damper (N s/m).
    k_c_bound : float > 0
        The bound's ``k_c,max`` at this ``b_c`` (N/m).
    unconditionally_stable : bool
        :func:`twoport.check_impedance`'s verdict.

    Examples
    --------
    >>> from twoport.toy.line import couplings_at_fractions
    >>> c = couplings_at_fractions(0.1, 1.0, 1e-3, (1.0,))[0]
    >>> round(c.k_c_bound, 1), c.unconditionally_stable
    (9350.6, True)
    """

    fraction: float  # multiple of the bound's k_c,max
    k_c: float  # N/m
    b_c: float  # N s/m
    k_c_bound: float  # N/m, the bound's k_c,max at this b_c
    unconditionally_stable: bool  # check_impedance's verdict


def couplings_at_fractions(
    m: float, b: float, T: float, fractions=(0.5, 1.0, 2.0, 4.0), b_c: float | None = None
):
    """Couplings at multiples of the bound's stiffest ``k_c``, with the library's verdicts.

    ``b_c=None``: the stiffest coupling of (12), :func:`twoport.max_stiffness_coupling`
    (``k_c_bound ~ 9.35 b/T`` at ``b_c ~ 10.52 b``).  Otherwise the upper end
    of the interval :func:`twoport.design_impedance` gives for that ``b_c``.
    Returns a tuple of :class:`BoundCoupling`.

    Parameters
    ----------
    m : float > 0
        Device mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    fractions : sequence of float > 0
        Multiples of the bound's stiffest ``k_c``.
    b_c : float >= 0, optional
        Coupling damper (N s/m).

    Returns
    -------
    tuple of BoundCoupling

    Raises
    ------
    ValueError
        If a parameter is outside its range or no coupling satisfies (12) (the message names
        it).

    Examples
    --------
    The interval of (12) has a lower end too: half the stiffest spring, with its damper, is
    below it:

    >>> from twoport.toy.line import couplings_at_fractions
    >>> [c.unconditionally_stable for c in couplings_at_fractions(0.1, 1.0, 1e-3, (0.5, 1.0, 1.05))]
    [False, True, False]
    """
    from ..design import check_impedance, design_impedance, max_stiffness_coupling

    d = max_stiffness_coupling(m, b, T) if b_c is None else design_impedance(m, b, T, b_c)
    if not d.feasible:
        raise ValueError(f"no coupling satisfies (12) here: {d.reason}")
    out = []
    for f in np.atleast_1d(np.asarray(fractions, dtype=float)):
        f = v.positive("fraction", f)
        k_c = f * d.k_c_max
        out.append(
            BoundCoupling(
                f,
                k_c,
                d.b_c,
                d.k_c_max,
                check_impedance(m, b, T, k_c, d.b_c).unconditionally_stable,
            )
        )
    return tuple(out)


def contact_poles(s: Scenario):
    """The exact poles of the scenario's steady contact: :func:`twoport.sampled.closed_loop_poles`.

    The impedance display with the scenario's coupling, its grip, and its
    wall in contact (rigid: ``v_e = 0``; penalty: the trapezoidal wall
    ``K_e = k_w``, ``B_e = b_w - k_w T/2``: for ``b_w < k_w T/2`` the active wall, as simulated).
    Returns :class:`twoport.sampled.ClosedLoopPoles` (``radius``, ``rate``).

    Parameters
    ----------
    s : Scenario
        An impedance-display scenario.

    Returns
    -------
    ClosedLoopPoles

    Raises
    ------
    ValueError
        If ``s`` is not an impedance-display :class:`Scenario`.

    Examples
    --------
    >>> from twoport.toy import push_scenario
    >>> from twoport.toy.line import contact_poles
    >>> p = contact_poles(push_scenario("impedance", "firm", "rigid"))
    >>> p.stable, round(p.radius, 4)
    (True, 0.9849)
    """
    from .. import sampled as sim

    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    if s.display != "impedance":
        raise ValueError(f"s.display must be 'impedance' for the contact poles, got {s.display!r}")
    s = s.designed()
    assert s.k_c is not None and s.b_c is not None  # designed(): the coupling is set
    env = exact_environment(s)
    return sim.closed_loop_poles(sim.ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c), s.grip, env)


def released_hand_rigid_limit(m: float, b: float, T: float, b_c: float) -> float:
    """Largest stable ``k_c`` (N/m) of the contact with a rigid wall when the hand lets go.

    With no grip (``k_h = b_h = 0``; ``m`` is the whole moving mass) the
    contact loop is second order.  Under the exact hold, ``a = exp(-b T/m)``
    and ``g = (1 - a)/b`` (``T/m`` for ``b = 0``), its characteristic
    polynomial is ``z^2 - (1 + a - g b_c) z + (a - g b_c + g k_c T)``.
    Jury's test gives two conditions: ``0 < k_c < (b + b_c)/T`` (from
    ``a0 < 1``, since ``(1 - a)/g = b``) **and** ``b_c - k_c T/2 < b
    coth(b T/(2 m))`` (from ``P(-1) > 0``).  Only the first is free of ``m``;
    the second binds for a light device or a large damper (at ``m = 0.05``,
    ``b = 20``, ``T = 5 ms`` the bound's stiffest coupling has a pole of
    radius 8.07 with no grip at all).  This function returns the first
    limit and raises when ``b_c`` is so large that the second condition
    fails at it.

    Parameters
    ----------
    m : float > 0
        Moving mass (kg).
    b : float >= 0
        Device damping (N s/m).
    T : float > 0
        Sample period (s).
    b_c : float > 0
        Coupling damper (N s/m).

    Returns
    -------
    float
        ``(b + b_c)/T`` (N/m).

    Raises
    ------
    ValueError
        If a parameter is outside its range or the second condition fails at the limit.

    Examples
    --------
    >>> from twoport.toy.line import released_hand_rigid_limit
    >>> round(released_hand_rigid_limit(0.1, 1.0, 1e-3, 10.0), 6)
    11000.0
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    b_c = v.positive("b_c", b_c, "N s/m")
    x = b * T / (2.0 * m)
    coth = 2.0 * m / T if b == 0 else b / math.tanh(x)
    k_lim = (b + b_c) / T
    if not b_c - k_lim * T / 2 < coth:
        raise ValueError(
            f"b_c must satisfy b_c - (b + b_c)/2 < b coth(b T/(2 m)) = {coth:.6g} N s/m, i.e. "
            f"b_c < {2 * coth + b:.6g} N s/m, for this closed form, got {b_c:.6g}"
        )
    return k_lim


def expected_contact_stiffness(
    k_c: float, k_w: float = math.inf, T: float = 0.0, M: float = math.inf
) -> float:
    """Static stiffness (N/m) the toy renders: ``1/k = 1/k_c + 1/k_w - T^2/(12 M)``.

    The coupling spring ``k_c`` in series with the wall (``k_w = inf``: rigid).
    The last term is a second-order effect of the rectangular rule in (8):
    the spring stretch is the integral of *sampled* velocities, and while a
    continuous force (the grip spring) builds up against the held actuator
    force, ``sum T v[k]`` overshoots the true displacement by
    ``T^2 dF/(12 M)`` for a force change ``dF``.  Pass ``T`` and the moving
    mass ``M = m + m_h`` (kg) for a push whose force builds up continuously
    from zero (the scripted grip push); leave ``T = 0`` for a force applied
    as a step at a sample instant, where the term vanishes.

    Parameters
    ----------
    k_c : float > 0
        Coupling spring (N/m).
    k_w : float > 0 or inf
        Wall stiffness (N/m); ``inf`` is rigid.
    T : float >= 0
        Sample period (s), 0 to leave the second-order term out.
    M : float > 0 or inf
        Moving mass (kg).

    Returns
    -------
    float
        The stiffness (N/m).

    Raises
    ------
    ValueError
        If a parameter is outside its range (the message names it).

    Examples
    --------
    >>> from twoport.toy.line import expected_contact_stiffness
    >>> expected_contact_stiffness(1000.0), expected_contact_stiffness(1000.0, 1000.0)
    (1000.0, 500.0)
    """
    k_c = v.positive("k_c", k_c, "N/m")
    k_w = v.positive_or_inf("k_w", k_w, "N/m")
    T = v.nonnegative("T", T, "s")
    M = v.positive_or_inf("M", M, "kg")
    return 1.0 / (1.0 / k_c + 1.0 / k_w - T * T / (12.0 * M))


def contact_growth_rate(
    s: Scenario, push_force: float = 2.0, kick: float = 1e-3, duration: float = 0.5
) -> float:
    """Growth rate (1/s) of a kicked steady contact simulated by the engine
    (:func:`twoport.toy.contact_run`).

    :func:`twoport.sampled.growth_rate` of the device's velocity along x;
    compare ``contact_poles(s).rate``.

    Parameters
    ----------
    s : Scenario
        An impedance-display scenario.
    push_force : float > 0
        Static force of the contact (N).
    kick : float, finite
        Initial velocity along x (m/s).
    duration : float > 0
        Simulated time (s).

    Returns
    -------
    float
        The rate (1/s).

    Raises
    ------
    ValueError
        If an argument is outside its range or the run stopped (the message names it).

    Examples
    --------
    The engine's decay agrees with the exact poles' rate to 1 %:

    >>> from twoport.toy import push_scenario
    >>> from twoport.toy.line import contact_growth_rate, contact_poles
    >>> s = push_scenario("impedance", "firm", "rigid")
    >>> bool(abs(contact_growth_rate(s) / contact_poles(s).rate - 1) < 0.01)
    True
    """
    tr = contact_run(s, push_force, kick, duration)
    if tr.verdict == "diverged" and tr.reason.startswith("the state"):
        raise ValueError(f"the contact run stopped: {tr.reason}")
    return growth_rate(tr.t, tr.v_device[:, 0])


def instability_threshold(
    s: Scenario,
    k_lo: float,
    k_hi: float,
    rel_tol: float = 2e-3,
    method: str = "simulation",
    **contact_kw,
) -> float:
    """The coupling stiffness (N/m, at ``s.b_c``) where the scenario's contact becomes unstable, by
    bisection.

    ``method='simulation'``: the sign of :func:`contact_growth_rate` (the
    engine); ``method='poles'``: whether ``contact_poles(...).radius >= 1``
    (exact).  ``k_lo`` must be stable and ``k_hi`` unstable; assumes one
    crossing in between.

    Parameters
    ----------
    s : Scenario
        An impedance-display scenario.
    k_lo, k_hi : float > 0, k_lo < k_hi
        A stable and an unstable coupling spring (N/m).
    rel_tol : float > 0
        Relative width of the final bracket.
    method : {'simulation', 'poles'}
        The engine's growth rate or the exact poles.
    **contact_kw
        Passed to :func:`contact_growth_rate` (``method='simulation'``).

    Returns
    -------
    float
        The threshold (N/m).

    Raises
    ------
    ValueError
        If an argument is outside its range, or ``k_lo`` is unstable or ``k_hi`` stable (the
        message names it).

    Examples
    --------
    With the hand released, the exact threshold is :func:`released_hand_rigid_limit`:

    >>> from twoport.toy import Scenario
    >>> from twoport.toy.line import instability_threshold, released_hand_rigid_limit
    >>> s = Scenario(k_c=9000.0, b_c=10.0, m_h=0.0, b_h=0.0, k_h=0.0)
    >>> k = instability_threshold(s, 5000.0, 20000.0, rel_tol=1e-9, method="poles")
    >>> bool(abs(k / released_hand_rigid_limit(s.m, s.b, s.T, s.b_c) - 1) < 1e-8)
    True
    """
    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    s = s.designed()  # its b_c: the library's where it says None
    k_lo = v.positive("k_lo", k_lo, "N/m")
    k_hi = v.positive("k_hi", k_hi, "N/m")
    rel_tol = v.positive("rel_tol", rel_tol)
    if not k_lo < k_hi:
        raise ValueError(f"k_lo must be < k_hi, got {k_lo:.6g} and {k_hi:.6g}")
    if method == "simulation":
        unstable = lambda k: contact_growth_rate(replace(s, k_c=k), **contact_kw) > 0  # noqa: E731
    elif method == "poles":
        unstable = lambda k: contact_poles(replace(s, k_c=k)).radius >= 1.0  # noqa: E731
    else:
        raise ValueError(f"method must be 'simulation' or 'poles', got {method!r}")
    if unstable(k_lo):
        raise ValueError(f"k_lo = {k_lo:.6g} N/m is already unstable")
    if not unstable(k_hi):
        raise ValueError(f"k_hi = {k_hi:.6g} N/m is still stable")
    while k_hi - k_lo > rel_tol * k_lo:
        mid = 0.5 * (k_lo + k_hi)
        if unstable(mid):
            k_hi = mid
        else:
            k_lo = mid
    return 0.5 * (k_lo + k_hi)
