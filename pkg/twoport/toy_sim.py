"""The 2-D pymunk toy, headless: push a device against virtual walls through the coupling.

``run(scenario) -> Trace``.  A :class:`Scenario` is plain data (the device,
the coupling, the grip, the virtual environment and the hand's trajectory as
waypoints); tests, the book and the desktop window (:mod:`twoport.toy_window`)
all run the same :class:`Engine`.  SI units everywhere (metres, newtons,
seconds); pixels exist only in the window and the plots.

The physical world (a pymunk space, ``substeps`` steps of ``h = T/substeps``
per sample period, so the device behaves like the continuous one)
    * the **device**: a dynamic body of mass ``M = m + m_h`` (the hand mass
      ``m_h`` grasps it rigidly) in the plane; its viscous damping ``b``
      (N s/m) is pymunk's velocity damping ``exp(-b/M)`` per second (exact
      exponential decay within each substep);
    * the **hand**: a kinematic body that follows the scripted waypoints (or
      the mouse); the **grip** ties it to the device, a passive
      spring-damper, :class:`pymunk.DampedSpring` of rest length 0, stiffness
      ``k_h`` (N/m) and damping ``b_h`` (N s/m).  Its spring is the linear,
      isotropic ``k_h (r - x_d)``; its damper acts along the line hand-device
      (for the straight pushes of the tests and the book that is all of it).
      Grips from a light touch to a stiff grip: :data:`TOY_GRIPS`;
    * the **actuator**: the controller's force ``-F_d[k]`` held constant over
      the period (a true zero-order hold), limited to ``|F_d| <= F_max``
      (a real device saturates: an unstable setting buzzes, bounded,
      instead of running off to NaN).  It enters pymunk as the uniform
      acceleration ``space.gravity = -F_d/M`` (the device is the only dynamic
      body; pymunk does not reset it between substeps).  The substeps call
      pymunk's ``cpSpaceStep`` directly (the space has no callbacks or
      add/remove queues for :meth:`pymunk.Space.step` to service).

    pymunk's step is semi-implicit Euler: positions first, then the grip's
    spring impulse, then the velocity damping, then the held force.  Two
    consequences of order ``h`` (both pinned in the tests): at rest the held
    force balances the grip's pull ``k_h d`` times ``exp(-b h/M)``, and the
    loop's poles are those of the exact analysis to a few per cent in the
    rate.  The controller's integrals (``s``, ``I``) are rectangular sums of
    sampled velocities, so they differ from true displacements by
    ``O(T^2)`` while a force ramps (see :func:`twoport.toy.expected_contact_stiffness`).

The controller (every ``T``; it samples ``x_d[k]``, ``v_d[k]`` and, for the
admittance display, the operator force ``F_h[k]`` just before the sample)
    * impedance display, the spring-damper coupling (8),
      ``Z_cI = b_c + k_c T/(z - 1)``::

          F_d[k] = b_c (v_d[k] - v_e[k]) + k_c s[k],   s[k+1] = s[k] + T (v_d[k] - v_e[k])

      (2-D vectors; ``s`` is the coupling spring's stretch);
    * admittance display, the PI velocity loop (13) with
      ``K_PI = K_p + K_i T/(z - 1)`` around the mass-damper coupling (17),
      ``Y_cA = 1/b_c + T/(m_c (z - 1))``, which shunts the node ``v_e``::

          F_c = b_c (v_e - w),   w[k+1] = w[k] + T F_c/m_c          (the coupling mass m_c)
          F_d[k] = K_p (v_d - v_e) + K_i I[k],   I[k+1] = I[k] + T (v_d - v_e)

      (``m_c = inf`` is a pure damper, ``w = 0``).  These are the difference
      equations of :mod:`twoport.simulate`, so the toy's linearised contact
      is the loop :func:`twoport.simulate.closed_loop_poles` analyses exactly.

The virtual environment (a second pymunk space, static walls only: a box,
an inner block and a slanted wall, :data:`WALLS`)
    The environment side of the coupling is the **proxy**, a massless disc of
    radius :data:`PROXY_RADIUS` at ``x_e`` with velocity ``v_e``.  Each period
    the controller computes the proxy's *free* velocity ``v_free`` (the one
    that makes the force on it vanish: ``v_d + k_c s/b_c`` for (8),
    ``w + F_h/b_c`` for (17)); then

    * ``'rigid'``: a rigid constraint.  The proxy moves toward
      ``x_e + T v_free`` and stops where it touches a wall, sliding along it
      (a god-object proxy: pymunk's swept-disc query ``segment_query_first``
      finds the contact, up to three slides for corners), so it never
      enters a wall; ``v_e`` is its displacement over ``T``.  Contact is
      unilateral: the wall pushes, never pulls.  In steady contact
      ``v_e = 0`` along the normal: :meth:`twoport.simulate.Environment.rigid`.
    * ``'penalty'``: an impedance-type environment.  The proxy enters the
      walls; each wall it penetrates by ``q_i`` (pymunk's point query, normal
      ``n_i``) pushes it out with ``k_w q_i + b_w dq_i/dt`` (unilateral), and
      ``v_e`` solves the force balance on the massless proxy,
      ``(b_c I + b_w sum n_i n_i^T) v_e = b_c v_free + k_w sum q_i n_i``.  The
      penetration advances by the rectangular rule like (8); it is the
      trapezoidal wall :meth:`twoport.simulate.Environment.wall` with
      ``K_e = k_w``, ``B_e = b_w - k_w T/2`` (passive iff ``b_w >= k_w T/2``).

    A proxy faster than :data:`V_MAX` (m/s), and the coupling mass's velocity
    ``w``, are limited to it: this engages only in a run-away (for example
    ``Re Z_cI < 0``) and keeps every state finite.

The energy meter (a passivity observer at the controller port)
    ``energy[k] = sum_{j<k} F_d[j] . (x_d[j+1] - x_d[j])`` (J): the work the
    device has done on the controller, exact because the force is held.  A
    passive coupling and environment can return at most what they have
    stored; a steadily falling meter is energy the sampled controller
    generates.

Nothing is random and the step sizes are fixed: identical scenarios give
identical traces.  pymunk is imported at call time; this module never
imports matplotlib or pygame.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from . import _validate as v
from .defaults import ADMITTANCE as _ADM
from .defaults import IMPEDANCE as _DEV
from .sampled import GRIPS as _SIM_GRIPS

__all__ = [
    "PROXY_RADIUS",
    "V_MAX",
    "WALLS",
    "ROOM",
    "PUSH_FACE_X",
    "TOY_GRIPS",
    "Scenario",
    "Trace",
    "Engine",
    "run",
    "push_scenario",
    "contact_stiffness",
    "LibraryVerdict",
    "library_verdict",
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
ROOM = (max(x for x, _ in WALLS["box_left"]), min(x for x, _ in WALLS["box_right"]),
        max(y for _, y in WALLS["box_bottom"]), min(y for _, y in WALLS["box_top"]))
#: The block's left face (m): the scripted pushes go along y = 0 in +x into it.
PUSH_FACE_X = 0.03

#: Grips from a light touch to a stiff grip, ``(m_h kg, b_h N s/m, k_h N/m)``.  The first four are
#: :data:`twoport.simulate.GRIPS`; 'stiff, undamped' is the worst grip of
#: :func:`twoport.simulate.worst_termination` at the bound's stiffest coupling (finding E13).
TOY_GRIPS = {name: (g.m_h, g.b_h, g.k_h) for name, g in _SIM_GRIPS.items()}
TOY_GRIPS["stiff, undamped"] = (0.0, 0.0, _SIM_GRIPS["stiff"].k_h)

_DISPLAYS = ("impedance", "admittance")
_ENVIRONMENTS = ("rigid", "penalty")
_EPS = 1e-7          # the god-object proxy stops this far (m) before a wall
_CLEAR_MAX = 0.01    # clearance (m) looked for around the proxy; beyond it no query is needed
_QUERY_LEN = 1e-3    # shortest swept-disc query (m)
_SETTLE_SPEED = 1e-5  # m/s: below this RMS speed the device is at rest (verdict)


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
    m, b, T : float
        Device mass (kg), damping (N s/m), sample period (s); default
        :data:`twoport.defaults.IMPEDANCE`.
    k_c, b_c : float or None
        Coupling spring (N/m, impedance display only) and damper (N s/m) of
        the chosen display.  ``None``: the library's design -- the stiffest
        coupling of the bound (12) (:func:`twoport.max_stiffness_coupling`)
        for the impedance display; for the admittance display ``b_c`` from
        the bound (21) (:func:`twoport.design_admittance`, the pure damper's
        3950 N s/m at the defaults, finding E7) or, when (21) is infeasible
        for ``m_c`` (finding E6), the pure damper's value.  Give ``b_c``
        again when switching display with :func:`dataclasses.replace`.
    m_c : float
        Coupling mass of (17) (kg, ``inf``: a pure damper).
    K_p, K_i : float
        PI velocity loop (13), N s/m and N/m; default :data:`twoport.defaults.ADMITTANCE`.
    m_h, b_h, k_h : float
        The grip: hand mass (kg), damper (N s/m), spring (N/m); see :data:`TOY_GRIPS`.
    environment : {'rigid', 'penalty'}
        Rigid walls (a constraint on the proxy) or penalty walls ``k_w`` (N/m), ``b_w`` (N s/m).
    hand : tuple of (t, x, y)
        The hand's waypoints (s, m, m), ``t`` strictly increasing from 0;
        the hand moves linearly between them and holds the last.  The device
        and the proxy start at rest at the first.
    duration : float
        Simulated time (s), a whole number of periods; the hand must hold
        still for the last 0.5 s (the verdict looks at how the run settles).
    substeps : int
        pymunk steps per period.
    F_max : float
        Actuator force limit (N).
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
    m_h: float = TOY_GRIPS["firm"][0]
    b_h: float = TOY_GRIPS["firm"][1]
    k_h: float = TOY_GRIPS["firm"][2]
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
        s("b", v.nonnegative("b", self.b, "N s/m"))
        s("T", v.positive("T", self.T, "s"))
        s("m_c", v.positive_or_inf("m_c", self.m_c, "kg"))
        s("K_p", v.nonnegative("K_p", self.K_p, "N s/m"))
        s("K_i", v.nonnegative("K_i", self.K_i, "N/m"))
        if self.display == "impedance":
            if self.k_c is None or self.b_c is None:
                if self.k_c is not None or self.b_c is not None:
                    raise ValueError("k_c and b_c must be given together (or both None: the library's stiffest coupling of (12))")
                from .design import max_stiffness_coupling

                d = max_stiffness_coupling(self.m, self.b, self.T)
                if not d.feasible:
                    raise ValueError(f"k_c and b_c must be given: no coupling satisfies (12) here ({d.reason})")
                s("k_c", float(d.k_c_max))
                s("b_c", float(d.b_c))
            s("k_c", v.nonnegative("k_c", self.k_c, "N/m"))
            s("b_c", v.positive("b_c", self.b_c, "N s/m"))
        else:
            if self.b_c is None:
                from .design import design_admittance

                d = design_admittance(self.m, self.b, self.T, self.K_p, self.K_i, self.m_c)
                if not d.feasible:
                    d = design_admittance(self.m, self.b, self.T, self.K_p, self.K_i, math.inf)
                if not d.feasible:
                    raise ValueError(f"b_c must be given: (21) is infeasible here ({d.reason})")
                s("b_c", float(d.b_c_min))
            s("b_c", v.positive("b_c", self.b_c, "N s/m"))
            if self.k_c is not None:
                s("k_c", v.nonnegative("k_c", self.k_c, "N/m"))
        s("m_h", v.nonnegative("m_h", self.m_h, "kg"))
        s("b_h", v.nonnegative("b_h", self.b_h, "N s/m"))
        s("k_h", v.nonnegative("k_h", self.k_h, "N/m"))
        if self.environment not in _ENVIRONMENTS:
            raise ValueError(f"environment must be one of {_ENVIRONMENTS}, got {self.environment!r}")
        s("k_w", v.positive("k_w", self.k_w, "N/m"))
        s("b_w", v.nonnegative("b_w", self.b_w, "N s/m"))
        s("substeps", v.integer("substeps", self.substeps, 1))
        s("F_max", v.positive("F_max", self.F_max, "N"))
        s("duration", v.positive("duration", self.duration, "s"))
        n = self.duration / self.T
        if abs(n - round(n)) > 1e-6 * max(1.0, n):
            raise ValueError(f"duration must be a whole number of periods T = {self.T:.6g} s, got {self.duration:.6g} s")
        try:
            pts = [tuple(p) for p in self.hand]
        except TypeError:
            raise ValueError(f"hand must be a sequence of waypoints (t, x, y), got {self.hand!r}") from None
        if not pts or any(len(p) != 3 for p in pts):
            raise ValueError(f"hand must be a non-empty sequence of waypoints (t, x, y), got {self.hand!r}")
        pts = tuple((v.finite_real("hand t", t), v.finite_real("hand x", x), v.finite_real("hand y", y))
                    for t, x, y in pts)
        if pts[0][0] != 0.0 or any(b[0] <= a[0] for a, b in zip(pts, pts[1:])):
            raise ValueError("hand waypoint times t must start at 0 and increase strictly")
        s("hand", pts)
        x0, y0 = pts[0][1:]
        if not _inside_room(x0, y0, PROXY_RADIUS) or _overlaps_wall(x0, y0, PROXY_RADIUS):
            raise ValueError(f"hand must start in free space inside the box (the device and proxy start there), "
                             f"got ({x0:.6g}, {y0:.6g}) m")
        if self.duration < self.t_hold + 0.5 - 1e-12:
            raise ValueError(f"duration must be >= the last waypoint's time + 0.5 s = {self.t_hold + 0.5:.6g} s "
                             f"(the verdict needs the hand at rest), got {self.duration:.6g} s")

    @property
    def n_periods(self) -> int:
        """Number of sample periods simulated."""
        return int(round(self.duration / self.T))

    @property
    def t_hold(self) -> float:
        """Time (s) from which the hand holds still: the last waypoint's."""
        return self.hand[-1][0]

    @property
    def mass(self) -> float:
        """The moving mass ``M = m + m_h`` (kg)."""
        return self.m + self.m_h

    def hand_at(self, t):
        """Hand position(s) ``(N, 2)`` (m) at time(s) ``t`` (s): linear between the waypoints."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tw = np.array([p[0] for p in self.hand])
        return np.stack([np.interp(t, tw, [p[1] for p in self.hand]), np.interp(t, tw, [p[2] for p in self.hand])],
                        axis=-1)

    def to_dict(self) -> dict:
        """The scenario as a plain dict (``Scenario(**d)`` rebuilds it)."""
        return asdict(self)


_WALL_SPACE = None


def _walls_space():
    """A pymunk space holding the static walls (built once; queries only)."""
    global _WALL_SPACE
    if _WALL_SPACE is None:
        import pymunk

        sp = pymunk.Space()
        for verts in WALLS.values():
            sp.add(pymunk.Poly(sp.static_body, verts))
        _WALL_SPACE = sp
    return _WALL_SPACE


def _overlaps_wall(x, y, r):
    import pymunk

    return _walls_space().point_query_nearest((x, y), r, pymunk.ShapeFilter()) is not None


def push_scenario(display: str = "impedance", grip: str = "firm", environment: str = "rigid",
                  push_force: float = 2.0, speed: float | None = None, gap: float | None = None, hold: float = 2.0,
                  **params) -> Scenario:
    """A scripted push along ``y = 0`` into the block's face :data:`PUSH_FACE_X`.

    The hand starts ``gap`` (m) in front of the point where the proxy
    touches the face, approaches at ``speed`` (m/s) and stops where the
    static force through the grip, the coupling and the wall would be
    ``push_force`` (N) (:func:`contact_stiffness`); it then holds still for
    ``hold`` (s).  Defaults: the impedance display's massless proxy follows
    the hand freely, ``speed = 0.05``, ``gap = 0.02``; the admittance
    display renders the damper ``b_c`` in free space, so the hand moves at
    ``2 push_force/b_c`` (at most 0.05)
    from ``gap = 0.001``.  ``grip`` names one of :data:`TOY_GRIPS` (not
    'none': nothing would push).  Other keyword arguments are
    :class:`Scenario` fields.
    """
    if grip not in TOY_GRIPS or grip == "none":
        raise ValueError(f"grip must be one of {[g for g in TOY_GRIPS if g != 'none']}, got {grip!r}")
    F0 = v.positive("push_force", push_force, "N")
    hold = v.positive("hold", hold, "s")
    if hold < 0.5:
        raise ValueError(f"hold must be >= 0.5 s (the verdict needs the hand at rest), got {hold}")
    m_h, b_h, k_h = TOY_GRIPS[grip]
    base = Scenario(display=display, environment=environment, m_h=m_h, b_h=b_h, k_h=k_h, **params)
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


def contact_stiffness(s: Scenario) -> float:
    """Static stiffness (N/m) from the hand to a wall: the grip, the rendered contact and the wall in series.

    Impedance display: ``1/k = 1/k_h + 1/k_c (+ 1/k_w)``; admittance display:
    the PI loop holds the device ``F/K_i`` from the proxy, ``1/k = 1/k_h +
    1/K_i (+ 1/k_w)`` (a rigid wall adds nothing).  Static force balance, to
    leading order (the rectangular rule's ``T^2/(12 M)`` is left out).
    """
    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    k_r = s.k_c if s.display == "impedance" else s.K_i
    if s.k_h == 0 or k_r == 0:
        raise ValueError("k_h and the rendered stiffness (k_c or K_i) must be > 0 for a static push")
    inv = 1.0 / s.k_h + 1.0 / k_r + (1.0 / s.k_w if s.environment == "penalty" else 0.0)
    return 1.0 / inv


# --------------------------------------------------------------------------- engine

def _grip_force(k_h, b_h, dx, dy, dvx, dvy):
    """The grip's force (N) on the device, as pymunk's :class:`~pymunk.DampedSpring` of rest length 0 applies it.

    ``(dx, dy)``: hand minus device position (m); ``(dvx, dvy)``: hand minus
    device velocity (m/s).  The spring ``k_h (dx, dy)``, plus the damper
    ``b_h`` on the relative velocity along the line hand-device.
    """
    gx, gy = k_h * dx, k_h * dy
    if b_h > 0.0:
        L = math.hypot(dx, dy)
        if L > 0.0:
            nx, ny = dx / L, dy / L
            vr = dvx * nx + dvy * ny
            gx += b_h * vr * nx
            gy += b_h * vr * ny
    return gx, gy


class Engine:
    """The toy's physics and controller, advanced period by period (used by :func:`run` and the window).

    ``Engine(scenario)`` places the device, the proxy and the hand at rest at
    the scenario's first waypoint.  :meth:`configure` changes parameters
    (coupling, grip, environment, display) while keeping the physical state;
    :meth:`advance` simulates periods.
    """

    def __init__(self, scenario: Scenario):
        import pymunk

        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
        self._pymunk = pymunk
        self.walls = _walls_space()
        self.filter = pymunk.ShapeFilter()
        x0, y0 = scenario.hand[0][1:]
        self.space = pymunk.Space()
        self.space.iterations = 1
        self.device = pymunk.Body(scenario.mass, math.inf)
        self.device.position = (x0, y0)
        self.hand = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.hand.position = (x0, y0)
        self.space.add(self.device, self.hand)
        self.space.step(0.0)  # pymunk's checks of newly added bodies (a zero step does not move anything)
        try:  # pymunk's own cpSpaceStep: Space.step's Python bookkeeping (add/remove queues, post-step
            # callbacks, none of which this space uses) costs twice the step itself; fall back if it moves
            from pymunk._chipmunk import lib as _lib

            self._cstep, self._cspace = _lib.cpSpaceStep, self.space._space
        except (ImportError, AttributeError):  # pragma: no cover - another pymunk
            self._cstep = self._cspace = None
        self.grip = None
        self.t = 0.0
        self.k = 0
        self.xp, self.yp = x0, y0
        self.rx, self.ry = x0, y0
        self._hand_v = (0.0, 0.0)
        self.energy = 0.0
        self.F = (0.0, 0.0)  # held actuator force F_d (device feels -F_d)
        self.contact = False
        self.saturated = False
        self._clear = 0.0
        self._reset_controller()
        self.scenario = None
        self.configure(scenario)

    def _reset_controller(self):
        self.sx = self.sy = 0.0   # (8): coupling spring stretch
        self.wx = self.wy = 0.0   # (17): coupling mass velocity
        self.Ix = self.Iy = 0.0   # (13): PI integrator
        self._clear = 0.0

    def configure(self, scenario: Scenario, reset_controller: bool | None = None):
        """Use the parameters of ``scenario`` from now on (its hand waypoints are not used here).

        The controller state is reset when the display or the environment type
        changes (or ``reset_controller=True``); the device keeps moving.
        """
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
        old = self.scenario
        if reset_controller is None:
            reset_controller = old is not None and (old.display != scenario.display or old.environment != scenario.environment)
        if reset_controller:
            self._reset_controller()
        s = scenario
        self.scenario = s
        self.device.mass = s.mass
        self.space.damping = math.exp(-s.b / s.mass)
        if self.grip is not None:
            self.space.remove(self.grip)
            self.grip = None
        if s.k_h > 0 or s.b_h > 0:
            pm = self._pymunk
            self.grip = pm.DampedSpring(self.hand, self.device, (0.0, 0.0), (0.0, 0.0), 0.0, s.k_h, s.b_h)
            self.space.add(self.grip)

    def state(self):
        """Current sample: dict of device/proxy/hand positions (m), device velocity, held force, energy."""
        p, vv = self.device.position, self.device.velocity
        return {"t": self.t, "x_device": (p.x, p.y), "v_device": (vv.x, vv.y), "x_proxy": (self.xp, self.yp),
                "x_hand": (self.rx, self.ry), "F_device": self.F, "energy": self.energy,
                "contact": self.contact, "saturated": self.saturated,
                "F_hand": _grip_force(self.scenario.k_h, self.scenario.b_h, self.rx - p.x, self.ry - p.y,
                                      self._hand_v[0] - vv.x, self._hand_v[1] - vv.y)}

    # -- the proxy's environment ------------------------------------------------
    def _rigid(self, px, py, gx, gy):
        """God-object move from (px, py) toward (gx, gy): new position and whether a wall stopped it.

        :meth:`advance` calls it only for a move not shorter than the known
        clearance ``self._clear`` (shorter moves it makes itself, with no query).
        """
        dx, dy = gx - px, gy - py
        L = math.sqrt(dx * dx + dy * dy)
        if self._clear != 0.0:  # 0: in contact last period, go straight to the sweep
            nearest = self.walls.point_query_nearest((px, py), PROXY_RADIUS + _CLEAR_MAX, self.filter)
            self._clear = (nearest.distance - PROXY_RADIUS - 2 * _EPS) if nearest is not None else _CLEAR_MAX
            if L < self._clear:
                self._clear -= L
                return gx, gy, False
        self._clear = -1.0  # unknown after a sweep without contact
        px, py, hit = self._sweep(px, py, gx, gy)
        if hit:
            self._clear = 0.0
        return px, py, hit

    def _sweep(self, px, py, gx, gy):
        query = self.walls.segment_query_first
        hit_any = False
        for _ in range(3):
            dx, dy = gx - px, gy - py
            L = math.sqrt(dx * dx + dy * dy)
            if L <= 1e-15:
                return px, py, hit_any
            # pymunk's swept-disc query misses contacts along very short segments: query at least _QUERY_LEN
            Lq = max(L, _QUERY_LEN)
            hit = query((px, py), (px + dx * Lq / L, py + dy * Lq / L), PROXY_RADIUS, self.filter)
            if hit is None:
                return gx, gy, hit_any
            nx, ny = hit.normal
            if dx * nx + dy * ny >= 0.0:  # touching a wall but moving off it
                return gx, gy, hit_any
            c = hit.alpha * Lq - _EPS  # how far the proxy may go before it is _EPS from the wall
            if c >= L:
                return gx, gy, hit_any
            hit_any = True
            if c > 0.0:
                px += dx * c / L
                py += dy * c / L
            rn = (gx - px) * nx + (gy - py) * ny
            if rn < 0.0:  # slide: drop the motion into the wall
                gx -= rn * nx
                gy -= rn * ny
        return px, py, True

    def _penalty(self, px, py, vfx, vfy):
        """Proxy velocity against penalty walls at (px, py): ``(v_e, contact)``.

        :meth:`advance` calls it only when no positive clearance is known
        (with one, the proxy moves freely and it makes the move itself).
        """
        s = self.scenario
        infos = self.walls.point_query((px, py), PROXY_RADIUS, self.filter)
        if not infos:
            nearest = self.walls.point_query_nearest((px, py), PROXY_RADIUS + _CLEAR_MAX, self.filter)
            self._clear = (nearest.distance - PROXY_RADIUS) if nearest is not None else _CLEAR_MAX
            return vfx, vfy, False
        contacts = [(PROXY_RADIUS - i.distance, i.gradient.x, i.gradient.y) for i in infos]
        b_c, k_w, b_w = s.b_c, s.k_w, s.b_w
        while contacts:
            a11 = a22 = b_c
            a12 = 0.0
            r1, r2 = b_c * vfx, b_c * vfy
            for q, nx, ny in contacts:
                a11 += b_w * nx * nx
                a12 += b_w * nx * ny
                a22 += b_w * ny * ny
                r1 += k_w * q * nx
                r2 += k_w * q * ny
            det = a11 * a22 - a12 * a12
            vex = (a22 * r1 - a12 * r2) / det
            vey = (a11 * r2 - a12 * r1) / det
            keep = [c for c in contacts if k_w * c[0] - b_w * (vex * c[1] + vey * c[2]) >= 0.0]
            if len(keep) == len(contacts):
                return vex, vey, True
            contacts = keep
        return vfx, vfy, False

    # -- the loop ---------------------------------------------------------------
    def advance(self, hx, hy, record=None):
        """Simulate ``len(hx) - 1`` periods while the hand moves through ``(hx[k], hy[k])`` at ``t = kT``.

        ``hx[0], hy[0]`` must be the current hand position; the hand moves
        linearly within each period.  When ``record`` is a list, one tuple per
        period is appended: ``(x_d, y_d, v_x, v_y, x_e, y_e, r_x, r_y, F_x,
        F_y, Fh_x, Fh_y, energy, contact, saturated)`` at the period's start
        (``F`` is the force held over it).
        """
        s = self.scenario
        T, N = s.T, s.substeps
        h = T / N
        M, b, m_h = s.mass, s.b, s.m_h
        imp = s.display == "impedance"
        k_c = s.k_c if imp else 0.0
        b_c, m_c, K_p, K_i = s.b_c, s.m_c, s.K_p, s.K_i
        mc_finite = not math.isinf(m_c)
        rigid = s.environment == "rigid"
        F_max, vmax_T = s.F_max, V_MAX * T
        k_h, b_h = s.k_h, s.b_h
        dev, hand, space = self.device, self.hand, self.space
        step = space.step
        cstep, cspace = self._cstep, self._cspace
        xp, yp = self.xp, self.yp
        sx, sy, wx, wy, Ix, Iy = self.sx, self.sy, self.wx, self.wy, self.Ix, self.Iy
        Fx, Fy = self.F
        E = self.energy
        hvx, hvy = self._hand_v
        contact, sat = self.contact, self.saturated
        append = record.append if record is not None else None
        rigid_move, penalty = self._rigid, self._penalty
        clear = self._clear
        hypot = math.hypot
        grip_force = _grip_force
        n = len(hx) - 1
        p = dev.position
        xd, yd = p.x, p.y
        for k in range(n):
            vv = dev.velocity
            vx, vy = vv.x, vv.y
            rx, ry = hx[k], hy[k]
            ghx, ghy = grip_force(k_h, b_h, rx - xd, ry - yd, hvx - vx, hvy - vy)
            # velocity the proxy would take with no environment
            if imp:
                vfx, vfy = vx + k_c * sx / b_c, vy + k_c * sy / b_c
            else:
                # force sensor: F_h(kT^-) = grip force - m_h a(kT^-), a under the previous held force
                Fmx = ghx - m_h * (ghx - b * vx - Fx) / M
                Fmy = ghy - m_h * (ghy - b * vy - Fy) / M
                vfx, vfy = wx + Fmx / b_c, wy + Fmy / b_c
            sat = False
            if rigid:
                d = T * hypot(vfx, vfy)
                if d > vmax_T:
                    gx, gy = xp + T * vfx * vmax_T / d, yp + T * vfy * vmax_T / d
                    d = vmax_T
                    sat = True
                else:
                    gx, gy = xp + T * vfx, yp + T * vfy
                if d < clear:  # far from every wall: a free move, no query
                    clear -= d
                    nxp, nyp, contact = gx, gy, False
                else:
                    self._clear = clear
                    nxp, nyp, contact = rigid_move(xp, yp, gx, gy)
                    clear = self._clear
                vex, vey = (nxp - xp) / T, (nyp - yp) / T
            else:
                if clear > 0.0:
                    vex, vey, contact = vfx, vfy, False
                else:
                    self._clear = clear
                    vex, vey, contact = penalty(xp, yp, vfx, vfy)
                    clear = self._clear
                d = hypot(vex, vey) * T
                if d > vmax_T:
                    vex, vey = vex * vmax_T / d, vey * vmax_T / d
                    d = vmax_T
                    sat = True
                nxp, nyp = xp + T * vex, yp + T * vey
                clear -= d
            # the coupling and the actuator command
            ex, ey = vx - vex, vy - vey
            if imp:
                ux, uy = b_c * ex + k_c * sx, b_c * ey + k_c * sy
                sx += T * ex
                sy += T * ey
            else:
                if mc_finite:
                    wx += T * b_c * (vex - wx) / m_c
                    wy += T * b_c * (vey - wy) / m_c
                    wn = hypot(wx, wy)
                    if wn > V_MAX:
                        wx, wy = wx * V_MAX / wn, wy * V_MAX / wn
                        sat = True
                ux, uy = K_p * ex + K_i * Ix, K_p * ey + K_i * Iy
                Ix += T * ex
                Iy += T * ey
            un = hypot(ux, uy)
            if un > F_max:
                ux, uy = ux * F_max / un, uy * F_max / un
                sat = True
            Fx, Fy = ux, uy
            if append is not None:
                append((xd, yd, vx, vy, xp, yp, rx, ry, Fx, Fy, ghx, ghy, E, contact, sat))
            # hold the force and move the hand over the period
            space.gravity = (-Fx / M, -Fy / M)
            nvx, nvy = (hx[k + 1] - rx) / T, (hy[k + 1] - ry) / T
            if nvx != hvx or nvy != hvy:
                hvx, hvy = nvx, nvy
                hand.position = (rx, ry)
                hand.velocity = (hvx, hvy)
            if cstep is not None:
                for _ in range(N):
                    cstep(cspace, h)
            else:  # pragma: no cover
                for _ in range(N):
                    step(h)
            p = dev.position
            E += Fx * (p.x - xd) + Fy * (p.y - yd)
            xd, yd = p.x, p.y
            xp, yp = nxp, nyp
        self._clear = clear
        self.xp, self.yp = xp, yp
        self.sx, self.sy, self.wx, self.wy, self.Ix, self.Iy = sx, sy, wx, wy, Ix, Iy
        self.F = (Fx, Fy)
        self.energy = E
        self._hand_v = (hvx, hvy)
        self.contact, self.saturated = contact, sat
        self.rx, self.ry = hx[-1], hy[-1]
        self.k += n
        self.t = self.k * T


# --------------------------------------------------------------------------- trace

@dataclass(frozen=True)
class Trace:
    """One toy run, sampled at ``t = k T`` (k = 0..n).

    ``x_device``, ``v_device``, ``x_proxy``, ``x_hand`` (n+1, 2) in m and
    m/s; ``F_device`` (n+1, 2): the actuator force ``F_d[k]`` (N) held on
    ``[kT, (k+1)T)`` after the limit ``F_max`` (the device feels ``-F_d``; the
    last row repeats the last held force); ``F_hand`` (n+1, 2): the grip's
    force on the device at ``kT`` (N); ``energy`` (n+1,): the energy meter
    (J, see the module docstring); ``contact``: the proxy touched a wall in
    period k; ``saturated``: a limiter engaged in period k (``F_max`` or
    :data:`V_MAX`).

    The verdict (``verdict``, ``stable``, ``diverged``) looks at the run
    after the hand has stopped (from ``t_hold + 0.1 s``, cut into 8
    windows): *diverged* if a limiter engaged there, or the contact
    chattered (was lost), or the device still moves (RMS speed above
    1e-5 m/s in the last window) with a growing envelope (``growth > 0``,
    the fitted exponential rate of the windows' RMS speed, 1/s); *stable*
    otherwise (the device has come to rest, or its motion is decaying).
    ``reason`` says which.
    """

    scenario: Scenario
    t: np.ndarray
    x_device: np.ndarray
    v_device: np.ndarray
    x_proxy: np.ndarray
    x_hand: np.ndarray
    F_device: np.ndarray
    F_hand: np.ndarray
    energy: np.ndarray
    contact: np.ndarray
    saturated: np.ndarray
    verdict: str = ""
    growth: float = math.nan
    reason: str = ""

    @property
    def stable(self) -> bool:
        """The run settled (see the class docstring)."""
        return self.verdict == "stable"

    @property
    def diverged(self) -> bool:
        """The run did not settle: it grew, chattered or saturated."""
        return self.verdict == "diverged"

    @property
    def penetration(self) -> np.ndarray:
        """How far (m) the device is beyond the point where the proxy touches the block's face, along x."""
        return self.x_device[:, 0] - (PUSH_FACE_X - PROXY_RADIUS)

    def energy_generated(self, t0: float | None = None) -> float:
        """Net energy (J) the controller has put into the device since ``t0`` (s; default ``t_hold + 0.1``): ``-(energy[-1] - energy(t0))``."""
        t0 = self.scenario.t_hold + 0.1 if t0 is None else v.finite_real("t0", t0)
        i = int(np.searchsorted(self.t, t0 - 1e-12))
        if i >= len(self.t):
            raise ValueError(f"t0 must be within the run (ends at {self.t[-1]:.6g} s), got {t0:.6g}")
        return float(self.energy[i] - self.energy[-1])


def _verdict(s, t, vel, contact, sat):
    t_a = s.t_hold + 0.1
    sel = t >= t_a - 1e-12
    n = int(np.count_nonzero(sel))
    nw = 8
    w = n // nw
    speed = np.hypot(vel[sel, 0], vel[sel, 1])[: w * nw].reshape(nw, w)
    rms = np.sqrt(np.mean(speed * speed, axis=1))
    tc = t[sel][: w * nw].reshape(nw, w).mean(axis=1)
    use = rms[nw // 2:] > 0
    growth = float(np.polyfit(tc[nw // 2:][use], np.log(rms[nw // 2:][use]), 1)[0]) if np.count_nonzero(use) >= 2 else -math.inf
    if np.any(sat[sel]):
        return "diverged", growth, "a limiter engaged after the hand stopped (actuator force F_max or proxy speed)"
    c = contact[sel]
    if np.any(c[:-1] & ~c[1:]):
        return "diverged", growth, "the contact chattered (was lost) after the hand stopped"
    if rms[-1] > _SETTLE_SPEED and growth > 0:
        return "diverged", growth, f"the device still moves (RMS {rms[-1]:.3g} m/s) and its motion grows ({growth:.3g} 1/s)"
    if rms[-1] <= _SETTLE_SPEED:
        return "stable", growth, f"the device has come to rest (RMS speed {rms[-1]:.3g} m/s in the last window)"
    return "stable", growth, f"the device's motion decays ({growth:.3g} 1/s)"


def run(scenario: Scenario) -> Trace:
    """Run ``scenario`` headless and return its :class:`Trace` (with the verdict).  Deterministic; never raises for an unstable setting."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
    s = scenario
    n = s.n_periods
    t = np.arange(n + 1) * s.T
    hand = s.hand_at(t)
    eng = Engine(s)
    rec = []
    eng.advance(hand[:, 0].tolist(), hand[:, 1].tolist(), rec)
    st = eng.state()
    rec.append(st["x_device"] + st["v_device"] + st["x_proxy"] + st["x_hand"] + st["F_device"] + st["F_hand"]
               + (st["energy"], st["contact"], st["saturated"]))
    a = np.array(rec, dtype=float)
    contact = a[:, 13] != 0
    sat = a[:, 14] != 0
    verdict, growth, reason = _verdict(s, t, a[:, 2:4], contact, sat)
    return Trace(s, t, a[:, 0:2], a[:, 2:4], a[:, 4:6], a[:, 6:8], a[:, 8:10], a[:, 10:12], a[:, 12], contact, sat,
                 verdict, growth, reason)


# --------------------------------------------------------------------------- the library's verdicts

@dataclass(frozen=True)
class LibraryVerdict:
    """What the library says about a scenario's coupling.

    ``bound``: :func:`twoport.check_impedance` / :func:`twoport.check_admittance`
    (the paper's bound (12) / (21): unconditionally stable?), with its
    ``bound_reason``.  ``exact``: the exact sampled-data loop of
    :mod:`twoport.simulate` for this grip, stable both in steady contact with
    this environment (``contact_radius``, :func:`twoport.simulate.closed_loop_poles`)
    and in free space (``free_radius``; a unilateral wall lets the device
    leave it).  For the impedance display the toy's free space also has the
    massless proxy's own mode, the zero ``z = 1 - k_c T/b_c`` of (8), which
    ``free_radius`` includes.  ``exact_rate = log(max radius)/T`` (1/s).
    ``worst``: :func:`twoport.simulate.worst_termination` over the default
    family of passive terminations (``None`` unless asked for).
    """

    bound: bool
    bound_reason: str
    exact: bool
    contact_radius: float
    free_radius: float
    exact_rate: float
    worst: object = field(default=None)


def library_verdict(s: Scenario, worst: bool = False) -> LibraryVerdict:
    """The bound's and the exact sampled-data analysis's verdicts for the coupling, grip and environment of ``s``.

    The toy's penalty wall ``(k_w, b_w)`` is the trapezoidal wall of
    :mod:`twoport.simulate` with ``K_e = k_w``, ``B_e = b_w - k_w T/2``; it
    must be passive (``b_w >= k_w T/2``).  ``worst=True`` adds the worst
    termination of the default family (a search, about 0.1-1 s).
    """
    from . import sampled as sim
    from .design import check_admittance, check_impedance

    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    if s.display == "impedance":
        chk = check_impedance(s.m, s.b, s.T, s.k_c, s.b_c)
        iface = sim.ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c)
    else:
        chk = check_admittance(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
        iface = sim.AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
    if s.environment == "rigid":
        env = sim.Environment.rigid()
    else:
        if s.b_w < s.k_w * s.T / 2 * (1 - 1e-12):
            raise ValueError(f"b_w must be >= k_w T/2 = {s.k_w * s.T / 2:.6g} N s/m (a passive wall) for the exact "
                             f"analysis, got {s.b_w:.6g}")
        env = sim.Environment.wall(s.k_w, max(0.0, s.b_w - s.k_w * s.T / 2))
    human = sim.Human(s.m_h, s.b_h, s.k_h)
    r_contact = float(sim.closed_loop_poles(iface, human, env).radius)
    r_free = float(sim.closed_loop_poles(iface, human, sim.Environment.free()).radius)
    if s.display == "impedance":
        r_free = max(r_free, abs(1.0 - s.k_c * s.T / s.b_c))
    r = max(r_contact, r_free)
    rate = math.log(r) / s.T if r > 0 else -math.inf
    wc = sim.worst_termination(iface) if worst else None
    return LibraryVerdict(bool(chk.unconditionally_stable), chk.reason, bool(r < 1.0), r_contact, r_free, rate, wc)
