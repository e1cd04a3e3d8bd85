"""The toy's one engine: the simulated device and the sampled controller, advanced period by period.

:class:`Engine` is the toy's dynamics; the headless runs
(:func:`twoport.toy.run`), the 1-D analysis (:mod:`twoport.toy.line`), the
window and the notebook toy all step it.  pymunk holds the virtual walls
(the proxy's queries, :mod:`twoport.toy.scene`); the device is integrated
exactly.

The physical world (a continuous, linear, passive device; per axis of the plane)
    * the **device**: a mass ``M = m + m_h`` (the hand mass ``m_h`` grasps it
      rigidly) with viscous damping ``b`` (N s/m) to the ground;
    * the **hand**: follows the scripted waypoints (or the mouse), linearly
      in time within each period; the **grip** ties it to the device, the
      linear, isotropic spring-damper ``k_h (r - x) + b_h (dr/dt - v)``
      (:func:`twoport.toy.grip_force`, the :class:`~twoport.sampled.Human`
      of the exact loop on each axis).  Grips from a light touch to a stiff
      grip: :data:`twoport.toy.GRIPS`;
    * the **actuator**: the controller's force ``-F_d[k]`` held constant over
      the period (a true zero-order hold), limited to ``|F_d| <= F_max``
      (a real device saturates: an unstable setting buzzes, bounded,
      instead of running off to NaN).

    Between two samples this world is linear with constant inputs (the held
    force, the hand's constant velocity), so the engine advances it by its
    **exact** solution over the period: in the coordinates ``e = x - r``
    (device relative to the hand) it is the device-and-grip system of
    :func:`twoport.sampled.plant.continuous_plant` driven by ``F_d + b dr/dt``,
    whose zero-order-hold equivalent is :func:`twoport.sampled.plant.zoh_plant`
    (the one exact hold of the package, the same matrices the exact loop
    analyses).  So the simulated world is passive to rounding: with the
    controller replaced by a passive force law its energy
    ``M |v|^2/2 + k_h |x - r|^2/2`` never rises (pinned over 10 s for every
    grip in ``tests/test_toy_engine.py``).  Earlier versions stepped the
    device and a :class:`pymunk.DampedSpring` grip with pymunk's
    semi-implicit Euler substeps, which is not passive: the grip spring's
    substepped integration against the held force's kicks fed a sustained
    Nyquist buzz.  ``Scenario.substeps`` no longer changes the dynamics
    (it is kept, and validated, so that scripts and recordings load).  The
    controller's integrals (``s``, ``I``) are rectangular sums of sampled
    velocities, so they differ from true displacements by ``O(T^2)`` while
    a force ramps (see :func:`twoport.toy.line.expected_contact_stiffness`).

The controller (every ``T``; it samples ``x_d[k]``, ``v_d[k]`` and, for the
admittance display, the operator force ``F_h[k]`` just before the sample)
    The coupling's difference equations are those of
    :func:`twoport.sampled.controllers.step`: the engine applies, on each
    axis, the matrices :func:`~twoport.sampled.controllers.coupling_matrices`
    reads off :func:`~twoport.sampled.controllers.coupling_step` and
    :func:`~twoport.sampled.controllers.free_velocity` by linearity (the
    step with the rigid environment, in the frame of the proxy), so the toy's
    linearised contact is the loop :func:`twoport.sampled.closed_loop_poles`
    analyses exactly (``tests/test_toy_engine.py`` replays a run through
    ``step`` itself: the same forces to 1e-12):

    * impedance display, the spring-damper coupling (8),
      ``Z_cI = b_c + k_c T/(z - 1)``::

          F_d[k] = b_c (v_d[k] - v_e[k]) + k_c s[k],   s[k+1] = s[k] + T (v_d[k] - v_e[k])

    * admittance display, the PI velocity loop (13) with
      ``K_PI = K_p + K_i T/(z - 1)`` around the mass-damper coupling (17),
      ``Y_cA = 1/b_c + T/(m_c (z - 1))``, which shunts the node ``v_e``::

          F_c = b_c (v_e - w),   w[k+1] = w[k] + T F_c/m_c          (the coupling mass m_c)
          F_d[k] = K_p (v_d - v_e) + K_i I[k],   I[k+1] = I[k] + T (v_d - v_e)

      (``m_c = inf`` is a pure damper, ``w = 0``).

The virtual environment (a pymunk space, static walls only: a box,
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
      trapezoidal wall :func:`twoport.toy.penalty_wall`, ``K_e = k_w``,
      ``B_e = b_w - k_w T/2``: passive iff ``b_w >= k_w T/2``, an *active*
      wall below (:func:`twoport.toy.wall_is_active`), which the verdict
      analyses as it is.

    A proxy faster than :data:`V_MAX` (m/s), and the coupling mass's velocity
    ``w``, are limited to it: this engages only in a run-away (for example
    ``Re Z_cI < 0``) and keeps every state finite.

The energy meter (a passivity observer at the controller port)
    ``energy`` (J) is the work the device has done on the controller: over
    each held period the force ``F_d`` times the continuous device's
    displacement, ``sum_k F_d[k] . (x_d[k+1] - x_d[k])``, the negative of the
    work the held force ``-F_d`` does on the device.  The device is
    integrated exactly, so this is the work at the port of the continuous
    device, not of an integrator: at rest under a held force it does not
    move; a falling meter is energy the sampled controller generates (the
    tests hold it to an independent exact-hold oracle).

A state that is no longer finite stops the engine (``failed`` says when
and why); nothing downstream ever calls such a run stable.

Nothing is random and the step sizes are fixed: identical scenarios give
identical traces.  pymunk is imported at call time; this module never
imports matplotlib or pygame.
"""

from __future__ import annotations

import math

import numpy as np

from ..sampled import AdmittanceInterface, ImpedanceInterface
from ..sampled.controllers import coupling_matrices
from ..sampled.plant import zoh_plant
from .chipmunk import c_api, checked_pymunk
from .scene import PROXY_RADIUS, V_MAX, Scenario, _walls_space, grip_force

__all__ = ["Engine", "RECORD", "record_array"]

_PAIRS = ("x_device", "v_device", "x_proxy", "x_hand", "F_device", "F_hand")
_SCALARS = ("energy", "contact", "saturated")

#: The engine's per-period record (:meth:`Engine.advance`) as a numpy structured dtype: the
#: sample at the period's start, with the names of :meth:`Engine.state` (pairs are ``(2,)``
#: fields: ``x_device``, ``v_device``, ``x_proxy``, ``x_hand``, ``F_device`` (the force held over
#: the period), ``F_hand``; then ``energy``, and ``contact``, ``saturated`` as 0.0 or 1.0).
RECORD = np.dtype(
    [(name, np.float64, (2,)) for name in _PAIRS] + [(name, np.float64) for name in _SCALARS]
)


def record_array(rec) -> np.ndarray:
    """The records an :meth:`Engine.advance` appended to ``rec``, as a structured array of
    :data:`RECORD` (one entry per period; ``a["x_device"]`` is ``(n, 2)``).

    Parameters
    ----------
    rec : list of tuple
        The engine's flat records (15 numbers each).

    Returns
    -------
    ndarray of RECORD, shape (n,)
    """
    a = np.array(rec, dtype=np.float64).reshape(-1, len(_PAIRS) * 2 + len(_SCALARS))
    return np.ascontiguousarray(a).view(RECORD)[:, 0]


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
        self.walls = _walls_space()
        self.filter = pymunk.ShapeFilter()
        x0, y0 = scenario.hand[0][1:]
        # chipmunk's query functions (module docstring of twoport.toy.chipmunk)
        ffi, lib, self._hits_cb = c_api(PROXY_RADIUS)
        self._ffi, self._lib = ffi, lib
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
        self._hits: list[tuple] = []  # filled by the query callback (_hits_cb)
        self._hits_data = ffi.new_handle(self._hits)
        self.t = 0.0
        self.k = 0
        self._t_base, self._k_base = 0.0, 0  # t = t_base + (k - k_base) T since T last changed
        self.xd, self.yd, self.vx, self.vy = x0, y0, 0.0, 0.0  # the device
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
        self.scenario: Scenario | None = None  # set by configure, before any use
        self.configure(scenario)

    def _reset_controller(self):
        self.sx = self.sy = 0.0  # (8): coupling spring stretch
        self.wx = self.wy = 0.0  # (17): coupling mass velocity
        self.Ix = self.Iy = 0.0  # (13): PI integrator
        self._clear = 0.0

    def configure(self, scenario: Scenario, reset_controller: bool | None = None):
        """Use the parameters of ``scenario`` from now on (its hand waypoints are not used here).

        The controller state is reset when the display or the environment type
        changes (or ``reset_controller=True``); the device keeps moving, and
        the elapsed time ``t`` goes on from where it was (a new ``T`` counts
        the periods from now on).
        """
        if not isinstance(scenario, Scenario):
            raise ValueError(f"scenario must be a Scenario, got {type(scenario).__name__}")
        scenario = scenario.designed()  # the library's coupling where it says None
        old = self.scenario
        if reset_controller is None:
            reset_controller = old is not None and (
                old.display != scenario.display or old.environment != scenario.environment
            )
        if reset_controller:
            self._reset_controller()
        s = scenario
        if old is not None and old.T != s.T:  # elapsed time is kept, not rescaled by the new T
            self._t_base, self._k_base = self.t, self.k
        self.scenario = s
        self._iface: ImpedanceInterface | AdmittanceInterface
        assert s.b_c is not None  # designed(): the coupling is set (k_c for the impedance display)
        if s.display == "impedance":
            assert s.k_c is not None
            self._iface = ImpedanceInterface(s.m, s.b, s.T, s.k_c, s.b_c)
        else:
            self._iface = AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, s.m_c, s.b_c)
        # the control law: sampled.controllers.step, as the matrices of coupling_step and
        # free_velocity (read off by linearity), with u = [x, v, F_meas, v_e]
        c = coupling_matrices(self._iface)
        self._law = tuple(tuple(map(tuple, c[k].reshape(len(c[k]), -1).tolist())) for k in "AB") + (
            tuple(c["C"].tolist()),
            tuple(c["D"].tolist()),
            tuple(c["E"].tolist()),
            tuple(c["G"].tolist()),
        )
        # the exact hold of device + grip over one period (module docstring)
        Ad, Bd, _, _, _ = zoh_plant(s.m, s.b, s.T, s.m_h, s.b_h, s.k_h)
        self._hold = tuple(Ad[0].ravel().tolist()) + tuple(Bd[0].tolist())

    @property
    def x_device(self):
        """The device's position ``(x, y)`` (m)."""
        return (self.xd, self.yd)

    @property
    def v_device(self):
        """The device's velocity ``(v_x, v_y)`` (m/s)."""
        return (self.vx, self.vy)

    def state(self):
        """Current sample: dict of device/proxy/hand positions (m), device velocity, held force,

        energy.
        """
        return {
            "t": self.t,
            "x_device": (self.xd, self.yd),
            "v_device": (self.vx, self.vy),
            "x_proxy": (self.xp, self.yp),
            "x_hand": (self.rx, self.ry),
            "F_device": self.F,
            "energy": self.energy,
            "contact": self.contact,
            "saturated": self.saturated,
            "F_hand": grip_force(
                self.scenario.k_h,
                self.scenario.b_h,
                self.rx - self.xd,
                self.ry - self.yd,
                self._hand_v[0] - self.vx,
                self._hand_v[1] - self.vy,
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
        self.xd, self.yd = vals[0:2]
        self.vx, self.vy = vals[6:8]
        self.xp, self.yp = vals[2:4]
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
        period is appended, the sample at the period's start: read them with
        :func:`record_array` (the fields of :data:`RECORD`).  ``forces`` (a sequence of
        ``(F_x, F_y)``, one per period): hold these instead of the
        controller's (open loop: tests of the physics and of the meter).
        Returns the number of periods simulated: fewer when the state stops
        being finite (then ``failed`` says when; the engine no longer moves).
        """
        if self.failed is not None:
            return 0
        s = self.scenario
        T = s.T
        M, b, m_h = s.mass, s.b, s.m_h
        imp = s.display == "impedance"
        A, B, C, D, Ev, G = self._law
        rows = tuple(zip(A, B))  # (A_j, B_j): the next state's j-th entry
        d0, d1, d2, d3 = D
        g0, g1, g2, _ = G
        mc_finite = not imp and not math.isinf(s.m_c)
        rigid = s.environment == "rigid"
        F_max, vmax_T = s.F_max, V_MAX * T
        k_h, b_h = s.k_h, s.b_h
        a00, a01, a10, a11, b0, b1 = self._hold  # the exact hold (module docstring)
        xp, yp = self.xp, self.yp
        Fx, Fy = self.F
        E = self.energy
        hvx, hvy = self._hand_v
        contact, sat = self.contact, self.saturated
        append = record.append if record is not None else None
        # the grip's force at the sample: recorded, and the admittance display's force sensor
        grip_needed = append is not None or not imp
        rigid_move, sweep, penalty = self._rigid, self._sweep, self._penalty
        clear = self._clear
        hypot, isfinite = math.hypot, math.isfinite
        n = len(hx) - 1
        if forces is not None and len(forces) < n:
            raise ValueError(f"forces must hold one (F_x, F_y) per period ({n}), got {len(forces)}")
        xd, yd, vx, vy = self.xd, self.yd, self.vx, self.vy
        ghx = ghy = 0.0
        # the controller state, per axis, in the layout of coupling_matrices
        if imp:
            cx, cy = [self.sx], [self.sy]
        else:
            cx, cy = [self.Ix], [self.Iy]
            if mc_finite:
                cx.append(self.wx)
                cy.append(self.wy)
        Fmx = Fmy = 0.0
        done = n
        for k in range(n):
            rx, ry = hx[k], hy[k]
            if grip_needed:  # grip_force: the spring-damper at the sample
                ghx = k_h * (rx - xd) + b_h * (hvx - vx)
                ghy = k_h * (ry - yd) + b_h * (hvy - vy)
            if forces is not None:
                ux, uy = forces[k]
                nxp, nyp, contact, sat = xp, yp, False, False
            else:
                # the controller's inputs u = [x, v, F_meas, v_e], per axis
                if not imp:
                    # force sensor: F_h(kT^-) = grip force - m_h a(kT^-), a under the previous held
                    # force
                    Fmx = ghx - m_h * (ghx - b * vx - Fx) / M
                    Fmy = ghy - m_h * (ghy - b * vy - Fy) / M
                # velocity the proxy would take with no environment: v_free = E xc + G u
                vfx = g0 * xd + g1 * vx + g2 * Fmx
                vfy = g0 * yd + g1 * vy + g2 * Fmy
                for e, a, b_ in zip(Ev, cx, cy):
                    vfx += e * a
                    vfy += e * b_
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
                # the coupling and the actuator command (twoport.sampled.controllers.step):
                # F_d = C xc + D u, xc' = A xc + B u
                ux = d0 * xd + d1 * vx + d2 * Fmx + d3 * vex
                uy = d0 * yd + d1 * vy + d2 * Fmy + d3 * vey
                for c_, a, b_ in zip(C, cx, cy):
                    ux += c_ * a
                    uy += c_ * b_
                nx_, ny_ = [], []
                for Aj, (b0_, b1_, b2_, b3_) in rows:
                    sx_ = b0_ * xd + b1_ * vx + b2_ * Fmx + b3_ * vex
                    sy_ = b0_ * yd + b1_ * vy + b2_ * Fmy + b3_ * vey
                    for a_, a, b_ in zip(Aj, cx, cy):
                        sx_ += a_ * a
                        sy_ += a_ * b_
                    nx_.append(sx_)
                    ny_.append(sy_)
                cx, cy = nx_, ny_
                if mc_finite:  # the coupling mass's speed limit
                    wn = hypot(cx[1], cy[1])
                    if wn > V_MAX:
                        cx[1], cy[1] = cx[1] * V_MAX / wn, cy[1] * V_MAX / wn
                        sat = True
                un = hypot(ux, uy)
                if un > F_max:
                    ux, uy = ux * F_max / un, uy * F_max / un
                    sat = True
            Fx, Fy = ux, uy
            if append is not None:
                append((xd, yd, vx, vy, xp, yp, rx, ry, Fx, Fy, ghx, ghy, E, contact, sat))
            # hold the force and move the hand over the period: the exact hold, per axis, in the
            # device's coordinates relative to the hand, driven by F_d + b dr/dt
            rx1, ry1 = hx[k + 1], hy[k + 1]
            hvx, hvy = (rx1 - rx) / T, (ry1 - ry) / T
            ex, ey, evx, evy = xd - rx, yd - ry, vx - hvx, vy - hvy
            fx, fy = Fx + b * hvx, Fy + b * hvy
            x1 = a00 * ex + a01 * evx + b0 * fx + rx1
            y1 = a00 * ey + a01 * evy + b0 * fy + ry1
            v1x = a10 * ex + a11 * evx + b1 * fx + hvx
            v1y = a10 * ey + a11 * evy + b1 * fy + hvy
            # the meter (module docstring): the held force times the device's displacement
            E += Fx * (x1 - xd) + Fy * (y1 - yd)
            xd, yd, vx, vy = x1, y1, v1x, v1y
            xp, yp = nxp, nyp
            if not isfinite(E + xd + yd + vx + vy + xp + yp + sum(cx) + sum(cy)):
                done = k + 1
                self.failed = (
                    f"the state stopped being finite in the period starting at "
                    f"t = {self._t_base + (self.k + k - self._k_base) * T:.6g} s "
                    f"(overflow or NaN); the run stopped"
                )
                break
        self._clear = clear
        self.xd, self.yd, self.vx, self.vy = xd, yd, vx, vy
        self.xp, self.yp = xp, yp
        if imp:
            self.sx, self.sy = cx[0], cy[0]
        else:
            self.Ix, self.Iy = cx[0], cy[0]
            if mc_finite:
                self.wx, self.wy = cx[1], cy[1]
        self.F = (Fx, Fy)
        self.energy = E
        self._hand_v = (hvx, hvy)
        self.contact, self.saturated = contact, sat
        self.rx, self.ry = hx[done], hy[done]
        self.k += done
        self.t = self._t_base + (self.k - self._k_base) * T
        return done
