"""The toy's one engine: the pymunk device and the sampled controller, advanced period by period.

:class:`Engine` is the only place that builds a pymunk space for the toy's
dynamics (the walls' query space is in :mod:`twoport.toy.scene`); the
headless runs (:func:`twoport.toy.run`), the 1-D analysis
(:mod:`twoport.toy.line`) and the window all step it.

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
      Grips from a light touch to a stiff grip: :data:`twoport.toy.GRIPS`;
    * the **actuator**: the controller's force ``-F_d[k]`` held constant over
      the period (a true zero-order hold), limited to ``|F_d| <= F_max``
      (a real device saturates: an unstable setting buzzes, bounded,
      instead of running off to NaN).  It enters pymunk as the uniform
      acceleration ``space.gravity = -F_d/M`` (the device is the only dynamic
      body; pymunk does not reset it between substeps).  The substeps call
      pymunk's ``cpSpaceStep`` directly (the space has no callbacks or
      add/remove queues for :meth:`pymunk.Space.step` to service), and every
      per-period call into pymunk goes straight to chipmunk
      (:mod:`twoport.toy.chipmunk`), the same numbers bit for bit.

    pymunk's step is semi-implicit Euler: positions first, then the grip's
    spring impulse, then the velocity damping, then the held force.  Two
    consequences of order ``h`` (both pinned in the tests): at rest the held
    force balances the grip's pull ``k_h d`` times ``exp(-b h/M)``, and the
    loop's poles are those of the exact analysis to a few per cent in the
    rate.  The controller's integrals (``s``, ``I``) are rectangular sums of
    sampled velocities, so they differ from true displacements by
    ``O(T^2)`` while a force ramps (see :func:`twoport.toy.line.expected_contact_stiffness`).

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
      equations of :mod:`twoport.sampled`, so the toy's linearised contact
      is the loop :func:`twoport.sampled.closed_loop_poles` analyses exactly.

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
      ``v_e = 0`` along the normal: :meth:`twoport.sampled.Environment.rigid`.
    * ``'penalty'``: an impedance-type environment.  The proxy enters the
      walls; each wall it penetrates by ``q_i`` (pymunk's point query, normal
      ``n_i``) pushes it out with ``k_w q_i + b_w dq_i/dt`` (unilateral), and
      ``v_e`` solves the force balance on the massless proxy,
      ``(b_c I + b_w sum n_i n_i^T) v_e = b_c v_free + k_w sum q_i n_i``.  The
      penetration advances by the rectangular rule like (8); it is the
      trapezoidal wall :meth:`twoport.sampled.Environment.wall` with
      ``K_e = k_w``, ``B_e = b_w - k_w T/2`` (passive iff ``b_w >= k_w T/2``).

    A proxy faster than :data:`V_MAX` (m/s), and the coupling mass's velocity
    ``w``, are limited to it: this engages only in a run-away (for example
    ``Re Z_cI < 0``) and keeps every state finite.

The energy meter (a passivity observer at the controller port)
    ``energy`` (J) is the work the device has done on the controller: the
    negative of the work the held force ``-F_d`` does on the simulated
    device, computed *as pymunk integrates it*.  pymunk's step is
    semi-implicit Euler: it moves the positions with the old velocity and
    then adds the force's ``a h``, so ``F_d . dx`` misses ``|F_d|^2 h^2/(2 M)``
    per substep (``F^2 T^2/(2 M N)`` per period, 62 mW at 10 N: a bias
    toward "absorbing" that hides a limit cycle).  The meter instead takes
    the force stage's own work, ``-F_d . h (u + u')/2`` with ``u, u'`` the
    velocity just before and after the force's kick.  Summed over a period
    that is ``F_d . S + N |F_d|^2 h^2/(2 M)`` with
    ``S = dx + h dv`` (pymunk's ``sum h v_{n+1}``) less the grip damper's
    impulses, which :class:`pymunk.DampedSpring` applies after the force
    stage as the exact decay ``1 - c``, ``c = 1 - exp(-b_h h/M)``, of the
    relative normal velocity; they are undone along the hand-device line
    in closed form (exact while that line does not turn within a period).
    So ``-energy`` equals the device's kinetic energy gained plus what its
    damping and the grip dissipated, to rounding (pinned by
    ``tests/test_toy_engine.py``).  A passive coupling and environment
    return at most what they stored; a falling meter is energy the sampled
    controller generates.

A state that is no longer finite stops the engine (``failed`` says when
and why); nothing downstream ever calls such a run stable.

Nothing is random and the step sizes are fixed: identical scenarios give
identical traces.  pymunk is imported at call time; this module never
imports matplotlib or pygame.
"""

from __future__ import annotations

import math

from .chipmunk import c_api, checked_pymunk
from .scene import PROXY_RADIUS, V_MAX, Scenario, _walls_space, grip_force

__all__ = ["Engine"]

_EPS = 1e-7  # the god-object proxy stops this far (m) before a wall
_CLEAR_MAX = 0.01  # clearance (m) looked for around the proxy; beyond it no query is needed
_QUERY_LEN = 1e-3  # shortest swept-disc query (m)


class Engine:
    """The toy's physics and controller, advanced period by period (used by :func:`run` and the
    window).

    ``Engine(scenario)`` places the device, the proxy and the hand at rest at
    the scenario's first waypoint.  :meth:`configure` changes parameters
    (coupling, grip, environment, display) while keeping the physical state;
    :meth:`advance` simulates periods.
    """

    def __init__(self, scenario: Scenario):
        pymunk = checked_pymunk()  # or one ImportError naming the extra or supported versions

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
        # pymunk's checks of newly added bodies (a zero step does not move anything)
        self.space.step(0.0)
        # chipmunk's own functions (module docstring): cpSpaceStep without Space.step's Python
        # bookkeeping (add/remove queues, post-step callbacks, none of which this space uses)
        ffi, lib, self._hits_cb = c_api(PROXY_RADIUS)
        self._ffi, self._lib = ffi, lib
        self._cstep, self._cspace = lib.cpSpaceStep, self.space._space
        self._cdevice, self._chand = self.device._body, self.hand._body
        self._cwalls = self.walls._space
        self._cfilter = ffi.new("cpShapeFilter *", tuple(self.filter))[0]
        # the swept-disc query's function and arguments, unpacked at once by _sweep
        self._seg = (
            lib.cpSpaceSegmentQueryFirst,
            self._cwalls,
            self._cfilter,
            ffi.new("cpSegmentQueryInfo *"),
            ffi.NULL,
        )
        self._point_info = ffi.new("cpPointQueryInfo *")
        self._hits = []
        self._hits_data = ffi.new_handle(self._hits)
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
        self.failed = None  # why the engine stopped (a non-finite state), or None
        self._clear = 0.0
        self._reset_controller()
        self.scenario = None
        self.configure(scenario)

    def _reset_controller(self):
        self.sx = self.sy = 0.0  # (8): coupling spring stretch
        self.wx = self.wy = 0.0  # (17): coupling mass velocity
        self.Ix = self.Iy = 0.0  # (13): PI integrator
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
            reset_controller = old is not None and (
                old.display != scenario.display or old.environment != scenario.environment
            )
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
            self.grip = pm.DampedSpring(
                self.hand, self.device, (0.0, 0.0), (0.0, 0.0), 0.0, s.k_h, s.b_h
            )
            self.space.add(self.grip)

    def state(self):
        """Current sample: dict of device/proxy/hand positions (m), device velocity, held force,

        energy.
        """
        p, vv = self.device.position, self.device.velocity
        return {
            "t": self.t,
            "x_device": (p.x, p.y),
            "v_device": (vv.x, vv.y),
            "x_proxy": (self.xp, self.yp),
            "x_hand": (self.rx, self.ry),
            "F_device": self.F,
            "energy": self.energy,
            "contact": self.contact,
            "saturated": self.saturated,
            "F_hand": grip_force(
                self.scenario.k_h,
                self.scenario.b_h,
                self.rx - p.x,
                self.ry - p.y,
                self._hand_v[0] - vv.x,
                self._hand_v[1] - vv.y,
            ),
        }

    # -- the proxy's environment ------------------------------------------------
    def nearest_wall(self, x, y, reach):
        """Distance (m) from the point ``(x, y)`` (m) to the nearest wall, or None when none is
        nearer than ``reach`` (m); negative inside a wall.

        :meth:`pymunk.Space.point_query_nearest`'s distance, from its C function
        (module docstring).
        """
        info = self._point_info
        shape = self._lib.cpSpacePointQueryNearest(self._cwalls, (x, y), reach, self._cfilter, info)
        return None if shape == self._ffi.NULL else info.distance

    def _rigid(self, px, py, gx, gy):
        """God-object move from (px, py) toward (gx, gy): new position and whether a wall stopped
        it.

        :meth:`advance` calls it only for a move not shorter than the known
        clearance ``self._clear`` (shorter moves it makes itself, with no query).
        """
        dx, dy = gx - px, gy - py
        L = math.sqrt(dx * dx + dy * dy)
        if self._clear != 0.0:  # 0: in contact last period, go straight to the sweep
            d = self.nearest_wall(px, py, PROXY_RADIUS + _CLEAR_MAX)
            self._clear = (d - PROXY_RADIUS - 2 * _EPS) if d is not None else _CLEAR_MAX
            if L < self._clear:
                self._clear -= L
                return gx, gy, False
        self._clear = -1.0  # unknown after a sweep without contact
        px, py, hit = self._sweep(px, py, gx, gy)
        if hit:
            self._clear = 0.0
        return px, py, hit

    def _sweep(self, px, py, gx, gy):
        # pymunk's segment_query_first, without its SegmentQueryInfo
        query, walls, flt, info, NULL = self._seg
        hit_any = False
        for _ in range(3):
            dx, dy = gx - px, gy - py
            L = math.sqrt(dx * dx + dy * dy)
            if L <= 1e-15:
                return px, py, hit_any
            # pymunk's swept-disc query misses contacts along very short segments: query at least
            # _QUERY_LEN
            Lq = _QUERY_LEN if _QUERY_LEN > L else L  # max(L, _QUERY_LEN)
            shape = query(
                walls, (px, py), (px + dx * Lq / L, py + dy * Lq / L), PROXY_RADIUS, flt, info
            )
            if shape == NULL:
                return gx, gy, hit_any
            normal = info.normal
            nx, ny = normal.x, normal.y
            if dx * nx + dy * ny >= 0.0:  # touching a wall but moving off it
                return gx, gy, hit_any
            c = info.alpha * Lq - _EPS  # how far the proxy may go before it is _EPS from the wall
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
        hits = self._hits  # pymunk's point_query, without its PointQueryInfo
        hits.clear()
        self._lib.cpSpacePointQuery(
            self._cwalls, (px, py), PROXY_RADIUS, self._cfilter, self._hits_cb, self._hits_data
        )
        if not hits:
            d = self.nearest_wall(px, py, PROXY_RADIUS + _CLEAR_MAX)
            self._clear = (d - PROXY_RADIUS) if d is not None else _CLEAR_MAX
            return vfx, vfy, False
        contacts = hits  # (penetration q_i, normal n_i) of each wall the proxy is in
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

    # -- placing the state ---------------------------------------------------------
    def set_state(
        self,
        x_device,
        x_proxy,
        x_hand,
        v_device=(0.0, 0.0),
        s=(0.0, 0.0),
        e_int=(0.0, 0.0),
        w=(0.0, 0.0),
        F=(0.0, 0.0),
    ):
        """Place the device, the proxy and the hand (m), the device velocity (m/s) and the
        controller state.

        ``s``: the coupling spring's stretch of (8) (m); ``e_int``: the PI
        integrator of (13) (m); ``w``: the coupling mass's velocity of (17)
        (m/s); ``F``: the held force (N).  The hand rests at ``x_hand``; the
        proxy's wall clearance is looked up afresh.  Used to start a run in
        steady contact (:func:`twoport.toy.contact_run`).
        """
        vals = [
            float(c) for pair in (x_device, x_proxy, x_hand, v_device, s, e_int, w, F) for c in pair
        ]
        if len(vals) != 16 or not all(math.isfinite(c) for c in vals):
            raise ValueError("set_state takes finite (x, y) pairs")
        self.device.position = tuple(vals[0:2])
        self.device.velocity = tuple(vals[6:8])
        self.xp, self.yp = vals[2:4]
        self.hand.position = tuple(vals[4:6])
        self.hand.velocity = (0.0, 0.0)
        self.rx, self.ry = vals[4:6]
        self._hand_v = (0.0, 0.0)
        self.sx, self.sy, self.Ix, self.Iy, self.wx, self.wy = vals[8:14]
        self.F = tuple(vals[14:16])
        self._clear = 0.0
        self.failed = None

    # -- the loop ---------------------------------------------------------------
    def advance(self, hx, hy, record=None, forces=None):
        """Simulate ``len(hx) - 1`` periods while the hand moves through ``(hx[k], hy[k])`` at ``t =
        kT``.

        ``hx[0], hy[0]`` must be the current hand position; the hand moves
        linearly within each period.  When ``record`` is a list, one tuple per
        period is appended: ``(x_d, y_d, v_x, v_y, x_e, y_e, r_x, r_y, F_x,
        F_y, Fh_x, Fh_y, energy, contact, saturated)`` at the period's start
        (``F`` is the force held over it).  ``forces`` (a sequence of
        ``(F_x, F_y)``, one per period): hold these instead of the
        controller's (open loop: tests of the physics and of the meter).
        Returns the number of periods simulated: fewer when the state stops
        being finite (then ``failed`` says when; the engine no longer moves).
        """
        if self.failed is not None:
            return 0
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
        # the meter: the force stage's kick is h/M per unit force; the grip damper's decay c per
        # substep
        kick_E = N * h * h / (2.0 * M)
        c_grip = -math.expm1(-b_h * h / M) if (b_h > 0.0 and self.grip is not None) else 0.0
        # chipmunk's functions on the raw pointers (module docstring), looked up once
        lib = self._lib
        get_p, get_v = lib.cpBodyGetPosition, lib.cpBodyGetVelocity
        set_p, set_v, set_g = lib.cpBodySetPosition, lib.cpBodySetVelocity, lib.cpSpaceSetGravity
        cdev, chand = self._cdevice, self._chand
        cstep, cspace = self._cstep, self._cspace
        substeps = range(N)
        xp, yp = self.xp, self.yp
        sx, sy, wx, wy, Ix, Iy = self.sx, self.sy, self.wx, self.wy, self.Ix, self.Iy
        Fx, Fy = self.F
        E = self.energy
        hvx, hvy = self._hand_v
        contact, sat = self.contact, self.saturated
        append = record.append if record is not None else None
        # the grip's force at the sample: recorded, and the admittance display's force sensor
        grip_needed = append is not None or not imp
        damped = b_h > 0.0
        rigid_move, sweep, penalty = self._rigid, self._sweep, self._penalty
        clear = self._clear
        hypot, isfinite = math.hypot, math.isfinite
        n = len(hx) - 1
        if forces is not None and len(forces) < n:
            raise ValueError(f"forces must hold one (F_x, F_y) per period ({n}), got {len(forces)}")
        p, vv = get_p(cdev), get_v(cdev)
        xd, yd, vx, vy = p.x, p.y, vv.x, vv.y
        ghx = ghy = 0.0
        done = n
        for k in range(n):
            rx, ry = hx[k], hy[k]
            if grip_needed:  # grip_force, inline (the same operations in the same order)
                dx, dy = rx - xd, ry - yd
                ghx, ghy = k_h * dx, k_h * dy
                if damped:
                    L = hypot(dx, dy)
                    if L > 0.0:
                        nx, ny = dx / L, dy / L
                        vr = (hvx - vx) * nx + (hvy - vy) * ny
                        ghx += b_h * vr * nx
                        ghy += b_h * vr * ny
            if forces is not None:
                ux, uy = forces[k]
                vex = vey = 0.0
                nxp, nyp, contact, sat = xp, yp, False, False
            else:
                # velocity the proxy would take with no environment
                if imp:
                    vfx, vfy = vx + k_c * sx / b_c, vy + k_c * sy / b_c
                else:
                    # force sensor: F_h(kT^-) = grip force - m_h a(kT^-), a under the previous held
                    # force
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
                    elif clear == 0.0:  # in contact last period: _rigid's sweep, called here
                        nxp, nyp, contact = sweep(xp, yp, gx, gy)
                        clear = 0.0 if contact else -1.0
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
            set_g(cspace, (-Fx / M, -Fy / M))
            nvx, nvy = (hx[k + 1] - rx) / T, (hy[k + 1] - ry) / T
            if nvx != hvx or nvy != hvy:
                hvx, hvy = nvx, nvy
                set_p(chand, (rx, ry))
                set_v(chand, (hvx, hvy))
            for _ in substeps:
                cstep(cspace, h)
            p, vv = get_p(cdev), get_v(cdev)
            x1, y1, v1x, v1y = p.x, p.y, vv.x, vv.y
            # the meter (module docstring): S = sum h v_{n+1}, less the grip damper's impulses
            Sx, Sy = x1 - xd + h * (v1x - vx), y1 - yd + h * (v1y - vy)
            if c_grip:
                ax_, ay_ = x1 - hx[k + 1], y1 - hy[k + 1]
                L = hypot(ax_, ay_)
                if L > 0.0:
                    nx, ny = ax_ / L, ay_ / L
                    sn = Sx * nx + Sy * ny
                    dn = (sn - c_grip * T * (hvx * nx + hvy * ny)) / (1.0 - c_grip) - sn
                    Sx += dn * nx
                    Sy += dn * ny
            E += Fx * Sx + Fy * Sy + kick_E * (Fx * Fx + Fy * Fy)
            xd, yd, vx, vy = x1, y1, v1x, v1y
            xp, yp = nxp, nyp
            if not isfinite(E + xd + yd + vx + vy + xp + yp + sx + sy + wx + wy + Ix + Iy):
                done = k + 1
                self.failed = (
                    f"the state stopped being finite in the period starting at "
                    f"t = {(self.k + k) * T:.6g} s "
                    f"(overflow or NaN); the run stopped"
                )
                break
        self._clear = clear
        self.xp, self.yp = xp, yp
        self.sx, self.sy, self.wx, self.wy, self.Ix, self.Iy = sx, sy, wx, wy, Ix, Iy
        self.F = (Fx, Fy)
        self.energy = E
        self._hand_v = (hvx, hvy)
        self.contact, self.saturated = contact, sat
        self.rx, self.ry = hx[done], hy[done]
        self.k += done
        self.t = self.k * T
        return done
