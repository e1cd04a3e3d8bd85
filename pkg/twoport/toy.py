"""A pymunk toy: push a simulated haptic device into a virtual wall through the coupling (8).

The paper's stability bound (12) is derived for a *model* of the sampled
system: Tustin's device (4) and the hold approximation (5).  This module
builds the real thing in miniature and lets the reader push on it.

The physical world (pymunk, fine substeps ``h = T/substeps``)
    * the haptic **device**: a pymunk dynamic body of mass ``m`` (kg), moving
      along ``x``; its viscous damping ``b`` (N s/m) is applied as the force
      ``-b v`` at every substep;
    * the operator's **hand**: a passive mass-spring-damper.  The hand mass
      ``m_h`` (kg) grasps the device rigidly (it is added to the mass pymunk
      integrates); a :class:`pymunk.DampedSpring` of stiffness ``k_h`` (N/m)
      and damping ``b_h`` (N s/m) ties the device to a kinematic body, the
      hand's *rest point* ``r(t)``, which moves toward the wall at
      ``hand_speed`` (m/s) for ``hand_travel`` (m) and then holds.  A
      constant force ``hand_force`` (N) may be added (``k_h = b_h = 0`` with a
      ``hand_force`` is a pure force push; all zero is a released device).

The controller (every ``T`` s, a true zero-order hold)
    It samples the device velocity ``v_d[k]`` (and, for the record, the
    position), updates the virtual coupling and the virtual environment,
    and applies ``-F_c[k]`` to the device, held constant for the whole period.
    The coupling is exactly (8), ``Z_cI = b_c + k_c T/(z - 1)``::

        F_c[k]     = b_c (v_d[k] - v_e[k]) + k_c delta[k]
        delta[k+1] = delta[k] + T (v_d[k] - v_e[k])          (rectangular rule)

    with ``delta = xhat_d - x_p``: ``xhat_d`` is the controller's integral of
    the sampled device velocity (it differs from the true position by the
    rectangular rule's error, which vanishes at rest up to O(T^2)) and
    ``x_p`` the position of the **proxy** (the virtual tool), a massless
    point, ``x_p[k+1] = x_p[k] + T v_e[k]``.  ``F_c > 0`` pushes the proxy
    toward ``+x`` and the device toward ``-x``.

The virtual environment (``environment``)
    ``'rigid'``: a wall at ``wall_x`` the proxy cannot pass (a constraint,
    i.e. an admittance-type environment; ``Z_L = inf`` in contact).  Each
    period the proxy moves so that ``F_c = 0`` (free motion) unless that
    would take it past the wall; then it stops at the wall and
    ``F_c >= 0`` is the contact force.
    ``'penalty'``: a spring-damper wall, ``F_c = b_w v_e + k_w q`` with the
    penetration ``q = x_p - wall_x > 0`` integrated by the same rectangular
    rule (passive, as a sampled impedance, iff ``b_w >= k_w T/2``).
    ``'none'``: free space, ``F_c = 0``.
    Contact is unilateral unless ``bilateral=True`` (once touched, the wall
    holds the proxy in both directions: the linear system of
    :func:`contact_loop_poles`, used to measure growth rates).

Nothing is random and the substep count is fixed, so two runs are identical.
The module imports pymunk at call time (``pip install twoport[toy]``); it
never imports matplotlib.  :func:`run_interactive` needs pygame.

The 2-D toy
    This module is the 1-D analysis toy (exact contact poles, thresholds by
    bisection).  The playable 2-D toy -- a box, a block and a slanted wall,
    both displays (the impedance display's coupling (8) and the admittance
    display (13) with the coupling (17)), an actuator force limit and an
    energy meter -- is :mod:`twoport.toy_sim` (headless, ``run(scenario) ->
    Trace``; its names are re-exported here) and :mod:`twoport.toy_window`
    (the pygame window).  ``python -m twoport.toy`` opens the window.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from . import _validate as v
from .defaults import IMPEDANCE as _DEVICE
from .toy_sim import (PROXY_RADIUS, PUSH_FACE_X, TOY_GRIPS, V_MAX, WALLS, Engine, LibraryVerdict, Scenario, Trace,
                      contact_stiffness, library_verdict, push_scenario, run)

__all__ = [
    "ToyConfig",
    "ToyResult",
    "BoundCoupling",
    "simulate_push",
    "build_space",
    "couplings_at_fractions",
    "contact_config",
    "contact_loop_poles",
    "released_hand_rigid_limit",
    "expected_contact_stiffness",
    "contact_growth_rate",
    "instability_threshold",
    "run_interactive",
    # the 2-D toy (twoport.toy_sim)
    "PROXY_RADIUS",
    "PUSH_FACE_X",
    "TOY_GRIPS",
    "V_MAX",
    "WALLS",
    "Engine",
    "LibraryVerdict",
    "Scenario",
    "Trace",
    "contact_stiffness",
    "library_verdict",
    "push_scenario",
    "run",
]

_ENVIRONMENTS = ("rigid", "penalty", "none")


@dataclass(frozen=True)
class ToyConfig:
    """Parameters of one toy run (SI units).

    Coupling: ``k_c`` (N/m, >= 0), ``b_c`` (N s/m, > 0: the massless proxy
    needs a damper).  Device: ``m`` (kg), ``b`` (N s/m), ``T`` (s), by
    default :data:`twoport.defaults.IMPEDANCE`.
    Environment: ``environment`` in {'rigid', 'penalty', 'none'}, ``wall_x``
    (m), ``k_w`` (N/m), ``b_w`` (N s/m), ``bilateral``.  Hand: ``m_h`` (kg),
    ``k_h`` (N/m), ``b_h`` (N s/m), rest point starting at ``hand_x0`` (m,
    default ``x0``) moving at ``hand_speed`` (m/s) for ``hand_travel`` (m),
    plus ``hand_force`` (N).  Initial state: device at ``x0`` (m) with
    velocity ``v0`` (m/s), proxy at ``proxy0`` (m, default ``x0``).
    Simulation: ``substeps`` pymunk steps per period, ``duration`` (s, a
    whole number of periods), stop early (``diverged``) when the device or
    the proxy leaves ``x0 +- max_excursion`` (m).  ``grip_length`` (m) is the
    geometric rest length of the pymunk spring (it has no physical effect).
    """

    k_c: float
    b_c: float
    m: float = _DEVICE["m"]
    b: float = _DEVICE["b"]
    T: float = _DEVICE["T"]
    environment: str = "rigid"
    wall_x: float = 0.01
    k_w: float = 2.0e4
    b_w: float = 20.0
    bilateral: bool = False
    m_h: float = 0.0
    k_h: float = 300.0
    b_h: float = 3.0
    hand_x0: float | None = None
    hand_speed: float = 0.05
    hand_travel: float = 0.02
    hand_force: float = 0.0
    x0: float = 0.0
    v0: float = 0.0
    proxy0: float | None = None
    substeps: int = 40
    duration: float = 1.0
    max_excursion: float = 1.0
    grip_length: float = 0.1

    def __post_init__(self):
        s = lambda name, val: object.__setattr__(self, name, val)  # noqa: E731
        s("k_c", v.nonnegative("k_c", self.k_c, "N/m"))
        b_c = v.finite_real("b_c", self.b_c)
        if not b_c > 0:
            raise ValueError(f"b_c must be in (0, inf) N s/m (the massless proxy needs coupling damping), got {b_c}")
        s("b_c", b_c)
        s("m", v.positive("m", self.m, "kg"))
        s("b", v.nonnegative("b", self.b, "N s/m"))
        s("T", v.positive("T", self.T, "s"))
        if self.environment not in _ENVIRONMENTS:
            raise ValueError(f"environment must be one of {_ENVIRONMENTS}, got {self.environment!r}")
        s("wall_x", v.finite_real("wall_x", self.wall_x))
        s("k_w", v.positive("k_w", self.k_w, "N/m"))
        s("b_w", v.nonnegative("b_w", self.b_w, "N s/m"))
        if not isinstance(self.bilateral, (bool, np.bool_)):
            raise ValueError(f"bilateral must be True or False, got {self.bilateral!r}")
        s("bilateral", bool(self.bilateral))
        s("m_h", v.nonnegative("m_h", self.m_h, "kg"))
        s("k_h", v.nonnegative("k_h", self.k_h, "N/m"))
        s("b_h", v.nonnegative("b_h", self.b_h, "N s/m"))
        s("x0", v.finite_real("x0", self.x0))
        s("v0", v.finite_real("v0", self.v0))
        if self.hand_x0 is not None:
            s("hand_x0", v.finite_real("hand_x0", self.hand_x0))
        if self.proxy0 is not None:
            s("proxy0", v.finite_real("proxy0", self.proxy0))
        s("hand_speed", v.finite_real("hand_speed", self.hand_speed))
        s("hand_travel", v.nonnegative("hand_travel", self.hand_travel, "m"))
        s("hand_force", v.finite_real("hand_force", self.hand_force))
        s("substeps", v.integer("substeps", self.substeps, 1))
        s("duration", v.positive("duration", self.duration, "s"))
        n = self.duration / self.T
        if abs(n - round(n)) > 1e-6 * max(1.0, n) or round(n) < 1:
            raise ValueError(f"duration must be a whole number (>= 1) of periods T = {self.T:.6g} s, got {self.duration:.6g} s")
        s("max_excursion", v.positive("max_excursion", self.max_excursion, "m"))
        s("grip_length", v.positive("grip_length", self.grip_length, "m"))
        if self.grip_length <= self.hand_travel + abs(self.hand_start - self.x0) + 1e-3:
            raise ValueError(f"grip_length must exceed hand_travel + |hand_x0 - x0| + 1 mm so the pymunk spring never "
                             f"passes through zero length, got {self.grip_length:.6g} m")
        if self.environment == "rigid" and self.proxy_start > self.wall_x:
            raise ValueError(f"proxy0 must be <= wall_x = {self.wall_x:.6g} m for a rigid wall (the proxy cannot start "
                             f"inside it), got {self.proxy_start:.6g} m")

    @property
    def n_periods(self) -> int:
        """Number of control periods simulated."""
        return int(round(self.duration / self.T))

    @property
    def hand_start(self) -> float:
        """Initial rest point of the grip (m): ``hand_x0``, or ``x0`` when it is None."""
        return self.x0 if self.hand_x0 is None else self.hand_x0

    @property
    def proxy_start(self) -> float:
        """Initial proxy position (m): ``proxy0``, or ``x0`` when it is None."""
        return self.x0 if self.proxy0 is None else self.proxy0

    @property
    def mass(self) -> float:
        """Mass pymunk integrates: device plus hand, ``m + m_h`` (kg)."""
        return self.m + self.m_h

    def hand_rest(self, t):
        """Rest point ``r(t)`` (m) of the hand's grip spring at time(s) ``t`` (s)."""
        t = np.asarray(t, dtype=float)
        if self.hand_speed == 0.0 or self.hand_travel == 0.0:
            return np.full_like(t, self.hand_start)
        t_stop = self.hand_travel / abs(self.hand_speed)
        return self.hand_start + self.hand_speed * np.clip(t, 0.0, t_stop)


@dataclass(frozen=True)
class ToyResult:
    """Trajectories of one run, sampled at the control instants ``t = k T``.

    ``x_device``, ``v_device`` (m, m/s): the pymunk device; ``x_proxy`` (m);
    ``x_hand`` (m): the hand's rest point ``r(t)``; ``F_coupling`` (N):
    ``F_c[k]``, held on ``[kT, (k+1)T)`` (the device feels ``-F_c``);
    ``E_port`` (J): energy the device has delivered into the controller port,
    ``sum_j F_c[j] (x_d[j+1] - x_d[j])`` -- exact, because the force is held
    constant; negative means the controller has *generated* energy.
    ``delta`` (m): the coupling spring's stretch, the controller state of (8),
    ``xhat_d - x_p`` (``xhat_d`` is the integral of the sampled velocity).
    ``contact``: the environment was in contact during period k.
    ``diverged``: the run stopped early at ``max_excursion``.
    """

    config: ToyConfig
    t: np.ndarray
    x_device: np.ndarray
    v_device: np.ndarray
    x_proxy: np.ndarray
    x_hand: np.ndarray
    F_coupling: np.ndarray
    E_port: np.ndarray
    delta: np.ndarray
    contact: np.ndarray
    diverged: bool = False

    def _window(self, t0, t1):
        t1 = self.t[-1] if t1 is None else t1
        sel = (self.t >= t0 - 1e-12) & (self.t <= t1 + 1e-12)
        if not np.any(sel):
            raise ValueError(f"the window [{t0:.6g}, {t1:.6g}] s contains no samples (run ends at {self.t[-1]:.6g} s)")
        return sel

    def amplitude(self, t0: float, t1: float | None = None, signal: str = "x_device") -> float:
        """Peak-to-peak value of ``signal`` (an array attribute) over ``t0 <= t <= t1`` (s)."""
        x = getattr(self, signal)[self._window(t0, t1)]
        return float(np.max(x) - np.min(x))

    def rendered_stiffness(self, t0: float, t1: float | None = None) -> float:
        """Mean contact force over mean device penetration ``x_d - wall_x`` on ``[t0, t1]`` (N/m)."""
        sel = self._window(t0, t1)
        pen = float(np.mean(self.x_device[sel])) - self.config.wall_x
        if pen <= 0:
            raise ValueError(f"the device is not inside the wall on [{t0:.6g}, {self.t[-1] if t1 is None else t1:.6g}] s")
        return float(np.mean(self.F_coupling[sel])) / pen

    def growth_rate(self, t0: float | None = None, n_windows: int = 16) -> float:
        """Exponential growth rate (1/s) of the device velocity's envelope.

        The run is cut into ``n_windows`` windows; the log of each window's
        RMS velocity is fitted by a straight line over the windows from
        ``t0`` (default: the later half of the usable windows, where the
        slowest mode dominates).  Windows below ``1e-8`` times the largest
        (rounding noise of a motion that has died out) are not used.
        Negative: the motion dies out; positive: it grows.
        """
        n_windows = v.integer("n_windows", n_windows, 4)
        n = len(self.t)
        w = max(2, n // n_windows)
        nw = n // w
        if nw < 3:
            raise ValueError(f"the run has {n} samples: too few to fit a growth rate")
        seg = self.v_device[:nw * w].reshape(nw, w)
        env = np.sqrt(np.mean(seg * seg, axis=1))
        tc = self.t[:nw * w].reshape(nw, w).mean(axis=1)
        idx = np.nonzero(env > 1e-8 * np.max(env))[0]
        idx = idx[idx >= 1]  # the first window holds the initial kick
        if t0 is not None:
            idx = idx[tc[idx] >= t0]
        elif len(idx) >= 4:
            idx = idx[len(idx) // 2:]
        if len(idx) < 2:
            raise ValueError("too few windows above the noise floor to fit a growth rate; use a shorter run or more windows")
        return float(np.polyfit(tc[idx], np.log(env[idx]), 1)[0])


@dataclass(frozen=True)
class BoundCoupling:
    """A coupling at ``fraction`` times the largest stiffness admitted by (12).

    ``k_c = fraction * k_c_bound`` (N/m) with damping ``b_c`` (N s/m);
    ``unconditionally_stable`` is the verdict of :func:`twoport.check_impedance`.
    """

    fraction: float
    k_c: float
    b_c: float
    k_c_bound: float
    unconditionally_stable: bool


# ------------------------------------------------------------------ pymunk

def _pymunk():
    try:
        import pymunk
    except ImportError as exc:  # pragma: no cover - pymunk is a listed dependency of the toy
        raise ImportError("twoport.toy needs pymunk >= 7: pip install 'twoport[toy]'") from exc
    return pymunk


@dataclass
class _Scene:
    space: object
    device: object
    anchor: object
    proxy: object
    wall: object
    grip: object = None
    extras: dict = field(default_factory=dict)


def build_space(cfg: ToyConfig, shapes: bool = True):
    """The pymunk scene of a run, at ``t = 0``.

    Returns an object with attributes ``space`` (:class:`pymunk.Space`, no
    gravity), ``device`` (dynamic body, mass ``m + m_h``, infinite moment),
    ``anchor`` (kinematic body at ``r(0) - grip_length``), ``grip``
    (:class:`pymunk.DampedSpring`, or None for a released hand), ``proxy``
    (kinematic body, moved by the controller) and ``wall`` (static body).
    Every shape is a sensor: collisions happen in the virtual world only.
    The shapes (circles for the bodies, a segment for the wall) are for
    drawing; ``shapes=False`` leaves them out (faster, same physics).
    """
    pymunk = _pymunk()
    space = pymunk.Space()
    space.gravity = (0.0, 0.0)
    radius = 0.004
    device = pymunk.Body(cfg.mass, math.inf)
    device.position = (cfg.x0, 0.0)
    device.velocity = (cfg.v0, 0.0)
    anchor = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    anchor.position = (cfg.hand_start - cfg.grip_length, 0.0)
    proxy = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    proxy.position = (cfg.proxy_start, 2.5 * radius)
    wall = pymunk.Body(body_type=pymunk.Body.STATIC)
    space.add(device, anchor, proxy, wall)
    if shapes:
        sh = [pymunk.Circle(device, radius), pymunk.Circle(anchor, 0.5 * radius), pymunk.Circle(proxy, radius)]
        if cfg.environment != "none":
            sh.append(pymunk.Segment(wall, (cfg.wall_x + radius, -2 * radius), (cfg.wall_x + radius, 5 * radius), 0.0005))
        for shape in sh:
            shape.sensor = True
        space.add(*sh)
    grip = None
    if cfg.k_h > 0 or cfg.b_h > 0:
        grip = pymunk.DampedSpring(anchor, device, (0.0, 0.0), (0.0, 0.0), cfg.grip_length, cfg.k_h, cfg.b_h)
        space.add(grip)
    return _Scene(space, device, anchor, proxy, wall, grip, {"radius": radius})


def _environment(cfg, vd, delta, xp, touched):
    """One controller update.  Returns ``(F_c, v_e, contact)``."""
    T, b_c, k_c = cfg.T, cfg.b_c, cfg.k_c
    v_free = vd + k_c * delta / b_c  # proxy velocity that makes F_c = 0
    if cfg.environment == "none":
        return 0.0, v_free, False
    if cfg.environment == "rigid":
        if (cfg.bilateral and touched) or xp + T * v_free > cfg.wall_x:
            ve = (cfg.wall_x - xp) / T
            return b_c * (vd - ve) + k_c * delta, ve, True
        return 0.0, v_free, False
    q = xp - cfg.wall_x
    if q > 0 or (cfg.bilateral and touched):
        ve = (b_c * vd + k_c * delta - cfg.k_w * q) / (b_c + cfg.b_w)
        F = cfg.b_w * ve + cfg.k_w * q
        if F >= 0 or cfg.bilateral:
            return F, ve, True
    return 0.0, v_free, False


def simulate_push(cfg: ToyConfig) -> ToyResult:
    """Run the toy: pymunk physics with ``substeps`` steps per period, the controller every ``T``.

    See the module docstring for the model.  Deterministic.
    """
    if not isinstance(cfg, ToyConfig):
        raise ValueError(f"cfg must be a ToyConfig, got {type(cfg).__name__}")
    sc = build_space(cfg, shapes=False)
    dev, anchor, proxy, step = sc.device, sc.anchor, sc.proxy, sc.space.step
    y_proxy = proxy.position.y
    n, N, T = cfg.n_periods, cfg.substeps, cfg.T
    h = T / N
    b, hand_force, L = cfg.b, cfg.hand_force, cfg.grip_length
    rest_all = cfg.hand_rest(np.arange(n * N + 1) * h)  # rest point at every substep
    rest = rest_all.tolist()
    anchor_v = (np.diff(rest_all) / h).tolist()
    out = {key: np.empty(n + 1) for key in ("x", "v", "xp", "r", "F", "E", "d")}
    contact = np.zeros(n + 1, dtype=bool)
    xp, xhat, E, touched = cfg.proxy_start, cfg.x0, 0.0, False
    va = math.nan  # anchor velocity currently set
    lo, hi = cfg.x0 - cfg.max_excursion, cfg.x0 + cfg.max_excursion
    last = n
    diverged = False
    for k in range(n + 1):
        xd, vd = dev.position.x, dev.velocity.x
        F, ve, c = _environment(cfg, vd, xhat - xp, xp, touched)
        touched = touched or c
        out["x"][k], out["v"][k], out["xp"][k], out["r"][k] = xd, vd, xp, rest[k * N]
        out["F"][k], out["E"][k], out["d"][k], contact[k] = F, E, xhat - xp, c
        if k == n:
            break
        if not (lo <= xd <= hi and lo <= xp <= hi and math.isfinite(F)):
            last, diverged = k, True
            break
        proxy.position = (xp, y_proxy)
        anchor.position = (rest[k * N] - L, 0.0)  # no round-off drift of the kinematic body
        for j in range(k * N, (k + 1) * N):
            if anchor_v[j] != va:
                va = anchor_v[j]
                anchor.velocity = (va, 0.0)
            dev.force = (hand_force - F - b * dev.velocity.x, 0.0)
            step(h)
        E += F * (dev.position.x - xd)
        xp += T * ve
        xhat += T * vd
    sl = slice(0, last + 1)
    return ToyResult(cfg, np.arange(last + 1) * T, out["x"][sl].copy(), out["v"][sl].copy(), out["xp"][sl].copy(),
                     out["r"][sl].copy(), out["F"][sl].copy(), out["E"][sl].copy(), out["d"][sl].copy(),
                     contact[sl].copy(), diverged)


# ------------------------------------------------------------ bound helpers

def couplings_at_fractions(m: float, b: float, T: float, fractions=(0.5, 1.0, 2.0, 4.0), b_c: float | None = None):
    """Couplings at multiples of the bound's stiffest ``k_c``, with the library's verdicts.

    ``b_c=None``: the stiffest coupling of (12), :func:`twoport.max_stiffness_coupling`
    (``k_c_bound ~ 9.35 b/T`` at ``b_c ~ 10.52 b``).  Otherwise the upper end
    of the interval :func:`twoport.design_impedance` gives for that ``b_c``.
    Returns a tuple of :class:`BoundCoupling`.
    """
    from .design import check_impedance, design_impedance, max_stiffness_coupling

    if b_c is None:
        d = max_stiffness_coupling(m, b, T)
    else:
        d = design_impedance(m, b, T, b_c)
    if not d.feasible:
        raise ValueError(f"no coupling satisfies (12) here: {d.reason}")
    out = []
    for f in np.atleast_1d(np.asarray(fractions, dtype=float)):
        f = v.positive("fraction", f)
        k_c = f * d.k_c_max
        out.append(BoundCoupling(f, k_c, d.b_c, d.k_c_max, check_impedance(m, b, T, k_c, d.b_c).unconditionally_stable))
    return tuple(out)


def contact_config(cfg: ToyConfig, push_force: float = 2.0, kick: float = 1e-3, duration: float | None = None) -> ToyConfig:
    """A copy of ``cfg`` that starts in steady contact, pressed with ``push_force`` (N), with a velocity ``kick`` (m/s).

    The device, proxy and hand are placed at the static equilibrium (hand
    rest point held still; for ``k_h = 0`` the push is a constant
    ``hand_force``); the wall is made bilateral so the loop is linear.  Used
    to measure growth rates (:func:`contact_growth_rate`).
    """
    F0 = v.positive("push_force", push_force, "N")
    kick = v.finite_real("kick", kick)
    if cfg.environment == "none":
        raise ValueError("environment must be 'rigid' or 'penalty' for a contact run, got 'none'")
    if cfg.k_c == 0:
        raise ValueError("k_c must be > 0 for a static contact (no spring, no static force)")
    q0 = 0.0 if cfg.environment == "rigid" else F0 / cfg.k_w
    proxy0 = cfg.wall_x + q0
    x0 = proxy0 + F0 / cfg.k_c
    if cfg.k_h > 0:
        hand_x0, hand_force = x0 + F0 / cfg.k_h, 0.0
    else:
        hand_x0, hand_force = x0, F0
    kw = dict(x0=x0, v0=kick, proxy0=proxy0, hand_x0=hand_x0, hand_force=hand_force, hand_speed=0.0,
              hand_travel=0.0, bilateral=True)
    if duration is not None:
        kw["duration"] = duration
    return replace(cfg, **kw)


def contact_loop_poles(cfg: ToyConfig) -> np.ndarray:
    """Poles of the linearised contact loop, computed exactly (no pymunk).

    The continuous device-plus-hand ``(m + m_h) dv/dt = -(b + b_h) v - k_h x - F``
    (hand rest point fixed) is discretised exactly under the zero-order hold
    (matrix exponential), and closed with the coupling (8) and the bilateral
    wall of ``cfg.environment`` ('rigid' or 'penalty').  The loop always has
    one pole at exactly ``z = 1``: a line of equilibria, along which the
    device position and the controller's integral ``delta`` shift together
    with no change of force (``x`` itself when ``k_h = 0``).  It is neutral
    and is removed; the returned poles (sorted by decreasing modulus) decide
    stability: all ``|z| < 1``.
    """
    from scipy.linalg import expm

    if cfg.environment == "none":
        raise ValueError("environment must be 'rigid' or 'penalty' for the contact loop, got 'none'")
    M, T, b_c, k_c = cfg.mass, cfg.T, cfg.b_c, cfg.k_c
    Ac = np.array([[0.0, 1.0, 0.0], [-cfg.k_h / M, -(cfg.b + cfg.b_h) / M, -1.0 / M], [0.0, 0.0, 0.0]])
    E = expm(Ac * T)
    Phi, G = E[:2, :2], E[:2, 2]
    # state (x, v, delta, q); v_e and F_c are linear in the state
    if cfg.environment == "rigid":
        ve = np.zeros(4)
    else:
        ve = np.array([0.0, b_c, k_c, -cfg.k_w]) / (b_c + cfg.b_w)
    F = np.array([0.0, b_c, k_c, 0.0]) - b_c * ve
    A = np.zeros((4, 4))
    A[:2, :2] = Phi
    A[:2, :] += np.outer(G, F)
    A[2, :] = np.array([0.0, T, 1.0, 0.0]) - T * ve
    A[3, :] = np.array([0.0, 0.0, 0.0, 1.0]) + T * ve
    if cfg.environment == "rigid":
        A = A[:3, :3]
    ev = np.linalg.eigvals(A)
    ev = np.delete(ev, int(np.argmin(np.abs(ev - 1.0))))
    return ev[np.argsort(-np.abs(ev), kind="stable")]


def released_hand_rigid_limit(m: float, b: float, T: float, b_c: float) -> float:
    """Largest stable ``k_c`` (N/m) of the toy's contact with a rigid wall when the hand lets go.

    With no grip (``k_h = b_h = 0``; ``m`` is the whole moving mass, device
    plus any hand mass) the contact loop is second order.  Under the exact
    hold, ``a = exp(-b T/m)`` and ``g = (1 - a)/b`` (``T/m`` for ``b = 0``),
    its characteristic polynomial is
    ``z^2 - (1 + a - g b_c) z + (a - g b_c + g k_c T)``, and Jury's test gives
    stability iff ``0 < k_c < (b + b_c)/T`` (from ``a0 < 1``, since
    ``(1 - a)/g = b``), provided ``b_c < b coth(b T/(2 m))`` (about ``2 m/T``;
    beyond, the other Jury conditions bind and this function raises).  The
    limit does not depend on ``m``.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    T = v.positive("T", T, "s")
    b_c = v.positive("b_c", b_c, "N s/m")
    x = b * T / (2.0 * m)
    b_c_max = 2.0 * m / T if b == 0 else b / math.tanh(x)
    if not b_c < b_c_max:
        raise ValueError(f"b_c must be < b coth(b T/(2 m)) = {b_c_max:.6g} N s/m for this closed form, got {b_c:.6g}")
    return (b + b_c) / T


def expected_contact_stiffness(k_c: float, k_w: float = math.inf, T: float = 0.0, M: float = math.inf) -> float:
    """Static stiffness (N/m) the toy renders: ``1/k = 1/k_c + 1/k_w - T^2/(12 M)``.

    The coupling spring ``k_c`` in series with the wall (``k_w = inf``: rigid).
    The last term is a second-order effect of the rectangular rule in (8):
    the spring stretch is the integral of *sampled* velocities, and while a
    continuous force (the grip spring) builds up against the held actuator
    force, ``sum T v[k]`` overshoots the true displacement by
    ``T^2 dF/(12 M)`` for a force change ``dF``.  Pass ``T`` and the moving
    mass ``M = m + m_h`` (kg) for a push whose force builds up continuously
    from zero (the default grip push); leave ``T = 0`` for a force applied as
    a step at a sample instant (``k_h = b_h = 0`` with ``hand_force``), where
    the term vanishes.
    """
    k_c = v.positive("k_c", k_c, "N/m")
    k_w = v.positive_or_inf("k_w", k_w, "N/m")
    T = v.nonnegative("T", T, "s")
    M = v.positive_or_inf("M", M, "kg")
    return 1.0 / (1.0 / k_c + 1.0 / k_w - T * T / (12.0 * M))


def contact_growth_rate(cfg: ToyConfig, push_force: float = 2.0, kick: float = 1e-3, duration: float = 0.5) -> float:
    """Growth rate (1/s) of a kicked steady contact simulated in pymunk (see :func:`contact_config`).

    Compare ``log(max |contact_loop_poles|)/T``.
    """
    return simulate_push(contact_config(cfg, push_force, kick, duration)).growth_rate()


def instability_threshold(cfg: ToyConfig, k_lo: float, k_hi: float, rel_tol: float = 2e-3, method: str = "simulation",
                          **contact_kw) -> float:
    """The coupling stiffness (N/m, at ``cfg.b_c``) where the toy's contact loop becomes unstable, by bisection.

    ``method='simulation'``: the sign of :func:`contact_growth_rate` (pymunk);
    ``method='poles'``: whether ``max |contact_loop_poles| >= 1`` (exact, no
    pymunk).  ``k_lo`` must be stable and ``k_hi`` unstable; assumes one
    crossing in between.
    """
    k_lo = v.positive("k_lo", k_lo, "N/m")
    k_hi = v.positive("k_hi", k_hi, "N/m")
    rel_tol = v.positive("rel_tol", rel_tol)
    if not k_lo < k_hi:
        raise ValueError(f"k_lo must be < k_hi, got {k_lo:.6g} and {k_hi:.6g}")
    if method == "simulation":
        unstable = lambda k: contact_growth_rate(replace(cfg, k_c=k), **contact_kw) > 0  # noqa: E731
    elif method == "poles":
        unstable = lambda k: float(np.abs(contact_loop_poles(replace(cfg, k_c=k))[0])) >= 1.0  # noqa: E731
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


# ------------------------------------------------------------- interactive

def run_interactive(cfg: ToyConfig | None = None, **window_kw):  # pragma: no cover - interactive
    """Push the 2-D toy with the mouse (needs pygame): :func:`twoport.toy_window.run_window`.

    ``cfg`` (a 1-D :class:`ToyConfig`) supplies the device, the coupling and
    the grip (``m``, ``b``, ``T``, ``k_c``, ``b_c``, ``m_h``, ``b_h``,
    ``k_h``) and the environment type ('none' plays as 'rigid').  Keyword
    arguments go to :func:`~twoport.toy_window.run_window`.
    """
    from .toy_window import run_window

    scenario = None
    if cfg is not None:
        if not isinstance(cfg, ToyConfig):
            raise ValueError(f"cfg must be a ToyConfig, got {type(cfg).__name__}")
        scenario = Scenario(m=cfg.m, b=cfg.b, T=cfg.T, k_c=cfg.k_c, b_c=cfg.b_c, m_h=cfg.m_h, b_h=cfg.b_h, k_h=cfg.k_h,
                            environment="penalty" if cfg.environment == "penalty" else "rigid", k_w=cfg.k_w,
                            b_w=cfg.b_w, hand=((0.0, -0.02, 0.0),), duration=0.5)
    return run_window(scenario, **window_kw)


if __name__ == "__main__":  # python -m twoport.toy
    import sys

    from .toy_window import main

    sys.exit(main())
