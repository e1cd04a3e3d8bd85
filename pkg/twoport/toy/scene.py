"""The toy's scene: the room and its walls, the grips, and :class:`Scenario`, one run as plain data.

SI units everywhere (metres, newtons, seconds); pixels exist only in the
window and the plots.  The walls are static convex polygons in pymunk
coordinates (y up): a box, an inner block and a slanted wall
(:data:`WALLS`).  The grips are the operator terminations of the true
sampled-data loop, :data:`twoport.sampled.GRIPS`, plus the stiff undamped
grip that :func:`twoport.sampled.worst_termination` finds at the bound's
stiffest coupling (:data:`GRIPS`, the same :class:`~twoport.sampled.Human`
objects, so the toy and the exact analysis speak of the same grip).

A :class:`Scenario` holds the device, the coupling of one of the two
displays, the grip, the virtual environment and the hand's trajectory
(waypoints); :func:`push_scenario` builds the scripted push into the
block's face that the tests and the book use.  Parameters beyond the toy's
limits (a grip resonance the substep does not resolve, a device damping
rate above 700 1/s) are refused here, with the reason.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

import numpy as np

from .. import _validate as v
from .chipmunk import checked_pymunk
from ..defaults import ADMITTANCE as _ADM
from ..defaults import IMPEDANCE as _DEV
from ..sampled import GRIPS as _SIM_GRIPS
from ..sampled import Environment, Human

__all__ = [
    "PROXY_RADIUS",
    "V_MAX",
    "WALLS",
    "ROOM",
    "PUSH_FACE_X",
    "grip_force",
    "GRIPS",
    "MAX_SUBSTEPS",
    "MAX_PERIODS",
    "Scenario",
    "push_scenario",
    "contact_stiffness",
    "exact_environment",
    "penalty_wall",
    "wall_is_active",
]

#: Radius of the proxy disc (m).
PROXY_RADIUS = 0.004
#: Speed limit of the proxy and of the coupling mass (m/s); engages only in a run-away.
V_MAX = 10.0
#: The virtual walls (m): convex polygons, pymunk coordinates (y up).  A 0.2 m x 0.12 m box
#: (walls 2 cm thick), an inner block and a slanted wall.
WALLS = {
    "box_left": ((-0.12, -0.08), (-0.10, -0.08), (-0.10, 0.08), (-0.12, 0.08)),
    "box_right": ((0.10, -0.08), (0.12, -0.08), (0.12, 0.08), (0.10, 0.08)),
    "box_bottom": ((-0.12, -0.08), (0.12, -0.08), (0.12, -0.06), (-0.12, -0.06)),
    "box_top": ((-0.12, 0.06), (0.12, 0.06), (0.12, 0.08), (-0.12, 0.08)),
    "block": ((0.03, -0.025), (0.07, -0.025), (0.07, 0.025), (0.03, 0.025)),
    "slant": ((-0.085, 0.006), (-0.079, 0.0), (-0.034, 0.045), (-0.040, 0.051)),
}
#: The inside of the box (m): ``(x_min, x_max, y_min, y_max)``, the inner faces of its four walls.
ROOM = (
    max(x for x, _ in WALLS["box_left"]),
    min(x for x, _ in WALLS["box_right"]),
    max(y for _, y in WALLS["box_bottom"]),
    min(y for _, y in WALLS["box_top"]),
)
#: The block's left face (m): the scripted pushes go along y = 0 in +x into it.
PUSH_FACE_X = 0.03


def clamp_to_room(x, y):
    """The point ``(x, y)`` (m) moved inside the box, a proxy radius and 1 mm from its walls: where
    the window's and the notebook toy's pointer may take the hand."""
    m = PROXY_RADIUS + 0.001
    x0, x1, y0, y1 = ROOM
    return min(max(x, x0 + m), x1 - m), min(max(y, y0 + m), y1 - m)


def bound_coupling(display):
    """The :class:`Scenario` fields that select the bound's own coupling for ``display``: the
    stiffest spring-damper of (12) (``k_c = b_c = None``), or the pure damper at ``b_c,min`` of
    (21) (``b_c = None``, ``m_c = inf``)."""
    if display == "impedance":
        return {"k_c": None, "b_c": None}
    if display == "admittance":
        return {"b_c": None, "m_c": math.inf}
    raise ValueError(f"display must be 'impedance' or 'admittance', got {display!r}")


def grip_force(k_h, b_h, dx, dy, dvx, dvy):
    """The grip's force (N) on the device: the linear, isotropic spring-damper ``k_h d + b_h dv``.

    ``(dx, dy)``: hand minus device position (m); ``(dvx, dvy)``: hand minus
    device velocity (m/s).  The grip of :class:`~twoport.sampled.Human` on
    each axis, which :class:`~twoport.toy.Engine` integrates exactly.

    Parameters
    ----------
    k_h : float >= 0
        Grip spring (N/m).
    b_h : float >= 0
        Grip damper (N s/m).
    dx, dy : float
        Hand minus device position (m).
    dvx, dvy : float
        Hand minus device velocity (m/s).

    Returns
    -------
    (float, float)
        The force (N) along x and y.  Not validated: the engine calls it every substep.

    Examples
    --------
    The firm grip, the hand 1 mm ahead and 0.1 m/s faster along y:

    >>> from twoport.toy.scene import grip_force
    >>> grip_force(2000.0, 10.0, 0.001, 0.0, 0.0, 0.1)
    (2.0, 1.0)
    """
    return k_h * dx + b_h * dvx, k_h * dy + b_h * dvy


def hand_step(hand, target, n, T, speed):
    """The hand's path over one frame of ``n`` periods: from ``hand`` straight toward ``target``
    (m), at most ``speed`` (m/s), linearly in time.

    Returns the ``n + 1`` waypoints ``xs, ys`` (lists, as :meth:`Engine.advance` takes them) and
    the frame's displacement ``(dx, dy)``.  The window and the notebook toy move the hand this way.
    """
    x0, y0 = hand
    dx, dy = target[0] - x0, target[1] - y0
    d = math.hypot(dx, dy)
    lim = speed * n * T
    if d > lim:
        dx, dy = dx * lim / d, dy * lim / d
    f = np.linspace(0.0, 1.0, n + 1)
    return (x0 + f * dx).tolist(), (y0 + f * dy).tolist(), (dx, dy)


#: Grips from none to a stiff grip (:class:`twoport.sampled.Human`).  The first four are
#: :data:`twoport.sampled.GRIPS`; 'stiff, undamped' is the worst grip of
#: :func:`twoport.sampled.worst_termination` at the bound's stiffest coupling (erratum E13).
GRIPS = dict(_SIM_GRIPS)
GRIPS["stiff, undamped"] = Human(0.0, 0.0, _SIM_GRIPS["stiff"].k_h)
#: Most substeps per period (10**6 would run for minutes per simulated second).
MAX_SUBSTEPS = 1000
# : Most sample periods in one scenario (a :class:`~twoport.toy.Trace` holds about 20 floats per
# period).
MAX_PERIODS = 10**6
# : the toy's largest device damping rate ``b/M`` (1/s).
_MAX_DAMPING_RATE = 700.0
# : Largest ``omega_h h`` (grip resonance times substep) accepted: semi-implicit Euler is unstable
# at 2.
_MAX_OMEGA_H = 1.0

_DISPLAYS = ("impedance", "admittance")
_ENVIRONMENTS = ("rigid", "penalty")


def _inside_room(x, y, margin):
    x0, x1, y0, y1 = ROOM
    return x0 + margin < x < x1 - margin and y0 + margin < y < y1 - margin


@dataclass(frozen=True)
class Scenario:
    """One toy run, as plain data (SI units).

    Parameters
    ----------
    display : {'impedance', 'admittance'}
        The impedance display with the spring-damper coupling (8), or the
        admittance display (13) with the mass-damper coupling (17).
    m, b, T : float, m > 0, b >= 0, T > 0
        Device mass (kg), damping (N s/m), sample period (s); default
        :data:`twoport.defaults.IMPEDANCE`.
    k_c, b_c : float (k_c >= 0, b_c > 0) or None
        Coupling spring (N/m, impedance display only) and damper (N s/m) of
        the chosen display.  ``None``: the library's design, made when the
        scenario runs (:meth:`designed`; the constructor designs nothing) -- the stiffest
        coupling of the bound (12) (:func:`twoport.max_stiffness_coupling`)
        for the impedance display; for the admittance display ``b_c`` from
        the bound (21) (:func:`twoport.design_admittance`, the pure damper's
        3950 N s/m at the defaults, finding E7) or, when (21) is infeasible
        for ``m_c`` (finding E6), the pure damper's value.  Give ``b_c``
        again when switching display with :func:`dataclasses.replace`.
    m_c : float > 0 or inf
        Coupling mass of (17) (kg, ``inf``: a pure damper).
    K_p, K_i : float >= 0
        PI velocity loop (13), N s/m and N/m; default :data:`twoport.defaults.ADMITTANCE`.
    m_h, b_h, k_h : float >= 0
        The grip: hand mass (kg), damper (N s/m), spring (N/m); see :data:`GRIPS`.
    environment : {'rigid', 'penalty'}
        Rigid walls (a constraint on the proxy) or penalty walls ``k_w`` (N/m), ``b_w`` (N s/m).
    k_w : float > 0
        Penalty wall stiffness (N/m).
    b_w : float >= 0
        Penalty wall damping (N s/m).
    hand : tuple of (t, x, y)
        The hand's waypoints (s, m, m), ``t`` strictly increasing from 0;
        the hand moves linearly between them and holds the last.  The device
        and the proxy start at rest at the first.
    duration : float > 0
        Simulated time (s), a whole number of periods (at most
        :data:`MAX_PERIODS`), not before the last waypoint.  The verdict looks
        at how the run settles after the hand has stopped; a run with too
        little of that is 'undetermined' (:func:`twoport.toy.judge`).
    substeps : int, 1 <= substeps <= MAX_SUBSTEPS
        Substeps per period, 1 to :data:`MAX_SUBSTEPS`; the substep
        ``h = T/substeps`` must resolve the grip's resonance,
        ``sqrt(k_h/(m + m_h)) h <= 1``.  The engine integrates the device and
        the grip exactly over the whole period (:class:`~twoport.toy.Engine`),
        so the dynamics do not depend on it; the limit on the grips is kept.
    F_max : float > 0
        Actuator force limit (N).

    Raises
    ------
    ValueError
        If a field is outside its range (the message names it).

    Examples
    --------
    Plain data: the coupling is designed when the scenario runs (:meth:`designed`):

    >>> from twoport.toy import Scenario
    >>> s = Scenario()
    >>> s.k_c is None, round(s.designed().k_c, 1)
    (True, 9350.6)
    """

    display: str = "impedance"
    m: float = _DEV["m"]
    b: float = _DEV["b"]
    T: float = _DEV["T"]
    k_c: float | None = None
    b_c: float | None = None
    m_c: float = math.inf
    K_p: float = _ADM["K_p"]
    K_i: float = _ADM["K_i"]
    m_h: float = GRIPS["firm"].m_h
    b_h: float = GRIPS["firm"].b_h
    k_h: float = GRIPS["firm"].k_h
    environment: str = "rigid"
    k_w: float = 2.0e4
    b_w: float = 20.0
    hand: tuple = ((0.0, 0.0, 0.0),)
    duration: float = 1.0
    substeps: int = 8
    F_max: float = 10.0

    def __post_init__(self):
        s = lambda name, val: object.__setattr__(self, name, val)  # noqa: E731
        if self.display not in _DISPLAYS:
            raise ValueError(f"display must be one of {_DISPLAYS}, got {self.display!r}")
        s("m", v.positive("m", self.m, "kg"))
        s("m_h", v.nonnegative("m_h", self.m_h, "kg"))
        b_max = _MAX_DAMPING_RATE * (self.m + self.m_h)
        s("b", v.nonnegative("b", self.b, "N s/m"))
        if self.b > b_max:
            raise ValueError(
                f"b must be in [0, {b_max:.6g}] N s/m (700 (m + m_h): the toy's largest damping "
                f"rate b/(m + m_h) is 700 1/s), got {self.b:.6g}"
            )
        s("T", v.positive("T", self.T, "s"))
        s("m_c", v.positive_or_inf("m_c", self.m_c, "kg"))
        s("K_p", v.nonnegative("K_p", self.K_p, "N s/m"))
        s("K_i", v.nonnegative("K_i", self.K_i, "N/m"))
        if self.display == "impedance":
            if (self.k_c is None) != (self.b_c is None):
                raise ValueError(
                    "k_c and b_c must be given together "
                    "(or both None: the library's stiffest coupling of (12))"
                )
        for name, unit, check in (("k_c", "N/m", v.nonnegative), ("b_c", "N s/m", v.positive)):
            if getattr(self, name) is not None:
                s(name, check(name, getattr(self, name), unit))
        s("b_h", v.nonnegative("b_h", self.b_h, "N s/m"))
        s("k_h", v.nonnegative("k_h", self.k_h, "N/m"))
        if self.environment not in _ENVIRONMENTS:
            raise ValueError(
                f"environment must be one of {_ENVIRONMENTS}, got {self.environment!r}"
            )
        s("k_w", v.positive("k_w", self.k_w, "N/m"))
        s("b_w", v.nonnegative("b_w", self.b_w, "N s/m"))
        s("substeps", v.integer("substeps", self.substeps, 1))
        if self.substeps > MAX_SUBSTEPS:
            raise ValueError(
                f"substeps must be an integer in [1, {MAX_SUBSTEPS}], got {self.substeps}"
            )
        h = self.T / self.substeps
        if math.sqrt(self.k_h / self.mass) * h > _MAX_OMEGA_H:
            k_max = _MAX_OMEGA_H**2 * self.mass / h**2
            raise ValueError(
                f"k_h must be <= (m + m_h)/h^2 = {k_max:.6g} N/m with h = T/substeps = {h:.6g} s "
                "(the substep must resolve the grip's resonance; raise substeps), "
                f"got {self.k_h:.6g}"
            )
        s("F_max", v.positive("F_max", self.F_max, "N"))
        s("duration", v.positive("duration", self.duration, "s"))
        n = self.duration / self.T
        if not n <= MAX_PERIODS:
            raise ValueError(
                f"duration must be in (0, {MAX_PERIODS:g} T] = (0, {MAX_PERIODS * self.T:.6g}] s "
                f"(at most {MAX_PERIODS:g} periods), got {self.duration:.6g} s"
            )
        if abs(n - round(n)) > 1e-6 * max(1.0, n):
            raise ValueError(
                f"duration must be a whole number of periods T = {self.T:.6g} s, "
                f"got {self.duration:.6g} s"
            )
        try:
            pts = [tuple(p) for p in self.hand]
        except TypeError:
            raise ValueError(
                f"hand must be a sequence of waypoints (t, x, y), got {self.hand!r}"
            ) from None
        if not pts or any(len(p) != 3 for p in pts):
            raise ValueError(
                f"hand must be a non-empty sequence of waypoints (t, x, y), got {self.hand!r}"
            )
        pts = tuple(
            (v.finite_real("hand t", t), v.finite_real("hand x", x), v.finite_real("hand y", y))
            for t, x, y in pts
        )
        if pts[0][0] != 0.0 or any(b[0] <= a[0] for a, b in zip(pts, pts[1:])):
            raise ValueError("hand waypoint times t must start at 0 and increase strictly")
        s("hand", pts)
        x0, y0 = pts[0][1:]
        if not _inside_room(x0, y0, PROXY_RADIUS) or _overlaps_wall(x0, y0, PROXY_RADIUS):
            raise ValueError(
                f"hand must start in free space inside the box (the device and proxy start there), "
                f"got ({x0:.6g}, {y0:.6g}) m"
            )
        if self.duration < self.t_hold - 1e-12:
            raise ValueError(
                f"duration must be >= the last waypoint's time {self.t_hold:.6g} s, "
                f"got {self.duration:.6g} s"
            )

    @property
    def n_periods(self) -> int:
        """Number of sample periods simulated."""
        return int(round(self.duration / self.T))

    @property
    def t_hold(self) -> float:
        """Time (s) from which the hand holds still: the last waypoint's."""
        return self.hand[-1][0]

    @property
    def grip(self) -> Human:
        """The grip ``(m_h, b_h, k_h)`` as the exact loop's :class:`~twoport.sampled.Human`."""
        return Human(self.m_h, self.b_h, self.k_h)

    @property
    def mass(self) -> float:
        """The moving mass ``M = m + m_h`` (kg)."""
        return self.m + self.m_h

    def hand_at(self, t):
        """Hand position(s) ``(N, 2)`` (m) at time(s) ``t`` (s): linear between the waypoints."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tw = np.array([p[0] for p in self.hand])
        return np.stack(
            [
                np.interp(t, tw, [p[1] for p in self.hand]),
                np.interp(t, tw, [p[2] for p in self.hand]),
            ],
            axis=-1,
        )

    def to_dict(self) -> dict:
        """The scenario as a plain dict (``Scenario(**d)`` rebuilds it)."""
        return asdict(self)

    @property
    def is_designed(self) -> bool:
        """Whether the coupling is given (no ``None`` left for :meth:`designed` to fill)."""
        return self.b_c is not None and (self.display != "impedance" or self.k_c is not None)

    def designed(self) -> Scenario:
        """This scenario with the library's coupling where it says ``None``: what runs.

        The impedance display's ``k_c = b_c = None`` is the stiffest coupling
        of (12) (:func:`twoport.max_stiffness_coupling`); the admittance
        display's ``b_c = None`` is ``b_c,min`` of (21)
        (:func:`twoport.design_admittance`) or, where (21) is infeasible for
        ``m_c`` (finding E6), the pure damper's.  The constructor designs
        nothing (a Scenario is plain data); the engine, the runs and the
        verdicts call this.  Returns ``self`` when the coupling is given.

        Raises
        ------
        ValueError
            No coupling satisfies the bound here (naming ``k_c``/``b_c``).

        Examples
        --------
        >>> s = Scenario()
        >>> s.k_c is None, round(s.designed().k_c)
        (True, 9351)
        """
        if self.is_designed:
            return self
        if self.display == "impedance":
            from ..design import max_stiffness_coupling

            d = max_stiffness_coupling(self.m, self.b, self.T)
            if not d.feasible:
                raise ValueError(
                    f"k_c and b_c must be given: no coupling satisfies (12) here ({d.reason})"
                )
            return replace(self, k_c=float(d.k_c_max), b_c=float(d.b_c))
        from ..design import design_admittance

        da = design_admittance(self.m, self.b, self.T, self.K_p, self.K_i, self.m_c)
        if not da.feasible:
            da = design_admittance(self.m, self.b, self.T, self.K_p, self.K_i, math.inf)
        if not da.feasible:
            raise ValueError(f"b_c must be given: (21) is infeasible here ({da.reason})")
        return replace(self, b_c=float(da.b_c_min))


_WALL_SPACE = None


def _walls_space():
    """A pymunk space holding the static walls (built once; queries only)."""
    global _WALL_SPACE
    if _WALL_SPACE is None:
        pymunk = checked_pymunk()
        sp = pymunk.Space()
        for verts in WALLS.values():
            sp.add(pymunk.Poly(sp.static_body, verts))
        _WALL_SPACE = sp
    return _WALL_SPACE


def _wall_distance(x, y, verts):
    """Signed distance (m) from ``(x, y)`` to the convex polygon ``verts`` (negative inside)."""
    n = len(verts)
    d_edge, inside = math.inf, True
    for i in range(n):
        (ax, ay), (bx, by) = verts[i], verts[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        t = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey)
        t = min(max(t, 0.0), 1.0)
        d_edge = min(d_edge, math.hypot(x - ax - t * ex, y - ay - t * ey))
        if ex * (y - ay) - ey * (x - ax) < 0.0:  # right of a counter-clockwise edge: outside
            inside = False
    return -d_edge if inside else d_edge


def _overlaps_wall(x, y, r):
    """Whether a disc of radius ``r`` (m) at ``(x, y)`` touches a wall (plain geometry: a
    Scenario is plain data and needs no pymunk)."""
    return any(_wall_distance(x, y, verts) < r for verts in WALLS.values())


def push_scenario(
    display: str = "impedance",
    grip="firm",
    environment: str = "rigid",
    push_force: float = 2.0,
    speed: float | None = None,
    gap: float | None = None,
    hold: float = 2.0,
    **params,
) -> Scenario:
    """A scripted push along ``y = 0`` into the block's face :data:`PUSH_FACE_X`.

    The hand starts ``gap`` (m) in front of the point where the proxy
    touches the face, approaches at ``speed`` (m/s) and stops where the
    static force through the grip, the coupling and the wall would be
    ``push_force`` (N) (:func:`contact_stiffness`); it then holds still for
    ``hold`` (s).  Defaults: the impedance display's massless proxy follows
    the hand freely, ``speed = 0.05``, ``gap = 0.02``; the admittance
    display renders the damper ``b_c`` in free space, so the hand moves at
    ``2 push_force/b_c`` (at most 0.05)
    from ``gap = 0.001``.  ``grip`` names one of :data:`GRIPS` (not
    'none': nothing would push) or is a :class:`~twoport.sampled.Human`.  Other keyword arguments
    are
    :class:`Scenario` fields.

    Parameters
    ----------
    display : {'impedance', 'admittance'}
        The display.
    grip : str or Human
        A name of :data:`GRIPS` other than 'none', or a grip.
    environment : {'rigid', 'penalty'}
        The walls.
    push_force : float > 0
        Static force of the push (N).
    speed : float > 0, optional
        Approach speed (m/s).
    gap : float, 0 < gap <= 0.05, optional
        Start in front of the face (m).
    hold : float > 0
        Time held still after the approach (s).
    **params
        Other :class:`Scenario` fields.

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        If an argument is outside its range (the message names it).

    Examples
    --------
    The firm grip pushing 2 N into the rigid face with the stiffest coupling:

    >>> from twoport.toy import push_scenario
    >>> s = push_scenario("impedance", "firm", "rigid")
    >>> round(s.k_c, 1), round(s.duration, 3)
    (9350.6, 2.425)
    """
    if isinstance(grip, Human):
        g = grip
    elif isinstance(grip, str) and grip in GRIPS and grip != "none":
        g = GRIPS[grip]
    else:
        raise ValueError(
            f"grip must be one of {[g for g in GRIPS if g != 'none']} or a twoport.sampled.Human, "
            f"got {grip!r}"
        )
    F0 = v.positive("push_force", push_force, "N")
    hold = v.positive("hold", hold, "s")
    m_h, b_h, k_h = g.m_h, g.b_h, g.k_h
    base = Scenario(
        display=display, environment=environment, m_h=m_h, b_h=b_h, k_h=k_h, **params
    ).designed()
    assert base.b_c is not None  # designed(): the coupling is set
    imp = base.display == "impedance"
    if speed is None:
        speed = 0.05 if imp else min(0.05, 2.0 * F0 / base.b_c)
    speed = v.positive("speed", speed, "m/s")
    if gap is None:
        gap = 0.02 if imp else 0.001
    gap = v.positive("gap", gap, "m")
    if gap > 0.05:
        raise ValueError(f"gap must be in (0, 0.05] m (the hand starts inside the box), got {gap}")
    x_contact = PUSH_FACE_X - PROXY_RADIUS
    x_start = x_contact - gap
    x_end = x_contact + F0 / contact_stiffness(base)
    T = base.T
    t_end = math.ceil((x_end - x_start) / speed / T) * T
    duration = round((t_end + hold) / T) * T
    return replace(base, hand=((0.0, x_start, 0.0), (t_end, x_end, 0.0)), duration=duration)


def penalty_wall(k_w: float, b_w: float, T: float) -> Environment:
    """The exact sampled-data loop's counterpart of the toy's penalty wall ``(k_w, b_w)``: the one
    place it is computed.

    The engine pushes the proxy out with ``k_w q + b_w dq/dt`` and advances
    the penetration ``q`` by the rectangular rule, like (8); that is the
    trapezoidal wall :meth:`twoport.sampled.Environment.wall` with
    ``K_e = k_w`` and ``B_e = b_w - k_w T/2`` (:func:`twoport.sampled.controllers.step`
    damps the proxy with ``B_e + K_e T/2 = b_w``).  For ``b_w < k_w T/2`` the
    wall is **active** (``B_e < 0``, :func:`wall_is_active`): it is returned
    as it is, so that an analysis of it is the analysis of the wall the toy
    simulates, not of a passive wall put in its place.

    Parameters
    ----------
    k_w : float in (0, inf)
        Wall stiffness (N/m).
    b_w : float in [0, inf)
        Wall damping (N s/m).
    T : float in (0, inf)
        Sample period (s).

    Returns
    -------
    Environment
        ``kind='wall'``, ``K_e = k_w``, ``B_e = b_w - k_w T/2`` (negative for an active wall).

    Raises
    ------
    ValueError
        A value outside its range (naming it).

    Examples
    --------
    >>> penalty_wall(2e4, 20.0, 1e-3).B_e
    10.0
    >>> penalty_wall(76.3e3, 20.0, 1e-3).B_e < 0
    True
    """
    k_w = v.positive("k_w", k_w, "N/m")
    b_w = v.nonnegative("b_w", b_w, "N s/m")
    T = v.positive("T", T, "s")
    B_e = b_w - 0.5 * k_w * T
    env = Environment.wall(k_w, max(B_e, 0.0))
    if B_e < 0.0:  # the active wall: Environment's constructor admits passive walls only
        object.__setattr__(env, "B_e", B_e)
    return env


def wall_is_active(s: Scenario) -> bool:
    """Whether the scenario's wall is active: a penalty wall with ``b_w < k_w T/2``
    (:func:`penalty_wall`).

    Parameters
    ----------
    s : Scenario

    Returns
    -------
    bool

    Raises
    ------
    ValueError
        If ``s`` is not a :class:`Scenario`.

    Examples
    --------
    >>> wall_is_active(Scenario(environment="penalty", k_w=76.3e3, b_w=20.0))
    True
    """
    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    return s.environment == "penalty" and penalty_wall(s.k_w, s.b_w, s.T).B_e < 0.0


def exact_environment(s: Scenario) -> Environment:
    """The exact sampled-data loop's environment for the toy's wall in steady contact: the wall
    that is simulated.

    ``'rigid'``: :meth:`twoport.sampled.Environment.rigid`.  ``'penalty'``:
    :func:`penalty_wall` (an active wall for ``b_w < k_w T/2``, as simulated).

    Parameters
    ----------
    s : Scenario

    Returns
    -------
    Environment

    Raises
    ------
    ValueError
        If ``s`` is not a :class:`Scenario`.

    Examples
    --------
    >>> from twoport.toy.scene import Scenario, exact_environment
    >>> env = exact_environment(Scenario(environment="penalty", k_w=2e4, b_w=20.0))
    >>> env.kind, env.K_e, env.B_e
    ('wall', 20000.0, 10.0)
    """
    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    if s.environment == "rigid":
        return Environment.rigid()
    return penalty_wall(s.k_w, s.b_w, s.T)


def contact_stiffness(s: Scenario) -> float:
    """Static stiffness (N/m) from the hand to a wall: the grip, the rendered contact and the wall
    in series.

    Impedance display: ``1/k = 1/k_h + 1/k_c (+ 1/k_w)``; admittance display:
    the PI loop holds the device ``F/K_i`` from the proxy, ``1/k = 1/k_h +
    1/K_i (+ 1/k_w)`` (a rigid wall adds nothing).  Static force balance, to
    leading order (the rectangular rule's ``T^2/(12 M)`` is left out).

    Parameters
    ----------
    s : Scenario
        With ``k_h > 0`` and a rendered stiffness (``k_c`` or ``K_i``) > 0.

    Returns
    -------
    float
        The stiffness (N/m).

    Raises
    ------
    ValueError
        If ``s`` is not a :class:`Scenario`, or ``k_h`` or the rendered stiffness is 0.

    Examples
    --------
    The firm grip (2000 N/m) in series with the stiffest coupling on a rigid wall:

    >>> from twoport.toy import push_scenario
    >>> from twoport.toy.scene import contact_stiffness
    >>> s = push_scenario("impedance", "firm", "rigid")
    >>> bool(abs(contact_stiffness(s) - 1 / (1 / 2000 + 1 / s.k_c)) < 1e-9)
    True
    """
    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    s = s.designed()
    k_r = s.k_c if s.display == "impedance" else s.K_i
    assert k_r is not None  # designed(): the impedance display's k_c is set
    if s.k_h == 0 or k_r == 0:
        raise ValueError(
            "k_h and the rendered stiffness (k_c or K_i) must be > 0 for a static push"
        )
    inv = 1.0 / s.k_h + 1.0 / k_r + (1.0 / s.k_w if s.environment == "penalty" else 0.0)
    return 1.0 / inv
