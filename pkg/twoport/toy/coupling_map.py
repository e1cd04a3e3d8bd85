"""The window's coupling map: where the bound and the true loop put the couplings, on a grid.

:func:`coupling_map` computes, for the scenario's device, grip and wall, a
grid of couplings -- ``(k_c, b_c)`` for the impedance display,
``(m_c, b_c)`` for the admittance display -- and on it

* the growth rate (1/s) of the true sampled-data loop
  (:mod:`twoport.sampled`), the slower of steady contact with the wall and
  free space, the same two checks as :func:`twoport.toy.library_verdict`
  (negative: stable);
* the region the paper's bound admits: ``k_c_min..k_c_max`` of
  :func:`twoport.design_impedance` for each ``b_c`` (12), or
  ``b_c_min..b_c_max`` of :func:`twoport.design_admittance` for each
  ``m_c`` (21);
* Colgate and Schenkel's passivity limit (:mod:`twoport.passivity`) for the
  coupling read as a virtual wall ``K = k_c``, ``B = b_c``:
  ``k_c < 2 (b - b_c)/T`` (impedance display only: on the admittance display
  the inner PI loop is the wall, ``K_i T/2 + K_p`` against ``b``, and no
  coupling changes it);
* the bound's own design point (the stiffest coupling of (12), or the pure
  damper of (21)).

Free space needs no grid for the impedance display: the massless proxy makes
the coupling force zero there, so the loop is the device and the grip alone
(one :func:`~twoport.sampled.closed_loop_poles`) plus the proxy's own mode
``z = 1 - k_c T/b_c`` (a closed form); contact is the whole grid in one batch.
The wall is the one simulated, :func:`twoport.toy.exact_environment` (an
active wall for ``b_w < k_w T/2``).  The admittance grid takes
every ``b_c`` of one ``m_c`` in one batch
(:func:`~twoport.sampled.controllers.grid_interface`, the matrices of
:func:`~twoport.sampled.closed_loop_poles` to the last bits), in contact and in
free space: about 0.2 s for the window's 40 x 32 grid.

Maps are cached by everything they depend on, and :class:`MapWorker`
computes them in a background thread so that the window keeps its frame
rate while the grip or the wall is switched; a replay waits for each map
(:meth:`MapWorker.get` with ``wait=True``), so its screenshots do not depend
on the machine's speed.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import numpy as np

from ..sampled.controllers import grid_interface
from ..sampled.loop import metrics as loop_metrics
from ..sampled.loop import phi_batch
from .scene import Scenario, exact_environment

__all__ = ["CouplingMap", "coupling_map", "map_key", "MapWorker"]

_CACHE: dict = {}
_CACHE_MAX = 32


@dataclass(frozen=True)
class CouplingMap:
    """One coupling map (see the module docstring); grids are log-spaced."""

    # 'impedance': x is k_c (N/m); 'admittance': x is m_c (kg), the last entry inf (pure damper)
    display: str
    # the x grid, ascending
    x: np.ndarray
    # the b_c grid (N s/m), ascending
    b_c: np.ndarray
    # growth rate (1/s) of the true loop, shape (len(b_c), len(x)); < 0 is stable
    rate: np.ndarray
    # the bound's region: impedance, per b_c row, k_c_min and k_c_max (nan where infeasible);
    # admittance, per m_c column, b_c_min and b_c_max (nan where infeasible, inf: no upper limit)
    bound_lo: np.ndarray
    bound_hi: np.ndarray
    # Colgate and Schenkel's largest passive k_c per b_c row (impedance; all nan for admittance)
    colgate: np.ndarray
    # the bound's design point (x, b_c): (k_c_max, b_c) of (12) or (inf, b_c_min) of (21)
    bound_point: tuple
    # what the map was computed for (map_key)
    key: tuple


def map_key(s: Scenario) -> tuple:
    """Everything a scenario's coupling map depends on (not the coupling itself)."""
    wall = ("rigid",) if s.environment == "rigid" else ("penalty", s.k_w, s.b_w)
    common = (s.display, s.m, s.b, s.T, s.m_h, s.b_h, s.k_h) + wall
    return common + ((s.K_p, s.K_i) if s.display == "admittance" else ())


def coupling_map(s: Scenario, n_x: int = 40, n_b: int = 32) -> CouplingMap:
    """The coupling map of ``s`` (cached; see the module docstring).

    Parameters
    ----------
    s : Scenario
        Device, display, grip and wall; its coupling is not used (the
        operating point is drawn over the map).
    n_x, n_b : int >= 2
        Grid sizes along ``k_c`` or ``m_c`` and along ``b_c``.
    """
    from .. import _validate as v

    if not isinstance(s, Scenario):
        raise ValueError(f"s must be a Scenario, got {type(s).__name__}")
    n_x = v.integer("n_x", n_x, 2)
    n_b = v.integer("n_b", n_b, 2)
    key = map_key(s) + (n_x, n_b)
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    out = (
        _impedance_map(s, n_x, n_b, key)
        if s.display == "impedance"
        else _admittance_map(s, n_x, n_b, key)
    )
    if len(_CACHE) >= _CACHE_MAX:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = out
    return out


def _impedance_map(s, n_x, n_b, key):
    from .. import sampled as sim
    from ..design import design_impedance, max_stiffness_coupling
    from ..passivity import colgate_schenkel_max_stiffness

    b_ref = s.b if s.b > 0 else 1.0
    k_c = np.geomspace(0.03, 100.0, n_x) * b_ref / s.T
    b_c = np.geomspace(0.1, 300.0, n_b) * b_ref
    kk, bb = np.meshgrid(k_c, b_c)  # row i: b_c[i]; column j: k_c[j]
    iface = sim.ImpedanceInterface(s.m, s.b, s.T, float(k_c[0]), float(b_c[0]))
    grid = grid_interface(iface, k_c=kk.ravel(), b_c=bb.ravel())
    radius = loop_metrics(*phi_batch(grid, exact_environment(s), s.m_h, s.b_h, s.k_h, 0))[0]
    with np.errstate(divide="ignore"):
        contact = (np.log(radius) / s.T).reshape(n_b, n_x)
    free = sim.closed_loop_poles(
        sim.ImpedanceInterface(s.m, s.b, s.T, float(k_c[0]), float(b_c[0])),
        s.grip,
        sim.Environment.free(),
    ).radius
    proxy = np.abs(1.0 - k_c[None, :] * s.T / b_c[:, None])  # the massless proxy's own pole
    with np.errstate(divide="ignore"):
        rate = np.maximum(contact, np.log(np.maximum(free, proxy)) / s.T)
    lo, hi = np.full(n_b, np.nan), np.full(n_b, np.nan)
    for i, bc in enumerate(b_c):
        d = design_impedance(s.m, s.b, s.T, float(bc))
        if d.feasible:
            lo[i], hi[i] = d.k_c_min, d.k_c_max
    colgate = np.array([colgate_schenkel_max_stiffness(s.b, s.T, float(bc)) for bc in b_c])
    colgate[colgate <= 0] = np.nan
    best = max_stiffness_coupling(s.m, s.b, s.T)
    point = (float(best.k_c_max), float(best.b_c)) if best.feasible else (math.nan, math.nan)
    return CouplingMap("impedance", k_c, b_c, rate, lo, hi, colgate, point, key)


def _admittance_map(s, n_x, n_b, key):
    from .. import sampled as sim
    from ..design import design_admittance

    b_ref = s.b if s.b > 0 else 1.0
    m_c = np.append(np.geomspace(0.01, 100.0, n_x - 1) * s.m, math.inf)
    b_c = np.geomspace(0.3, 3.0e4, n_b) * b_ref
    env, free = exact_environment(s), sim.Environment.free()
    rate = np.empty((n_b, n_x))
    g = s.grip
    for j, mc in enumerate(m_c):  # each m_c: every b_c in one batch, in contact and in free space
        iface = sim.AdmittanceInterface(s.m, s.b, s.T, s.K_p, s.K_i, float(mc), float(b_c[0]))
        grid = grid_interface(iface, b_c=b_c)
        r = np.maximum(
            *(loop_metrics(*phi_batch(grid, e, g.m_h, g.b_h, g.k_h, 0))[0] for e in (env, free))
        )
        with np.errstate(divide="ignore"):
            rate[:, j] = np.log(r) / s.T
    lo, hi = np.full(n_x, np.nan), np.full(n_x, np.nan)
    for j, mc in enumerate(m_c):
        d = design_admittance(s.m, s.b, s.T, s.K_p, s.K_i, float(mc))
        if d.feasible:
            lo[j], hi[j] = d.b_c_min, d.b_c_max
    d = design_admittance(s.m, s.b, s.T, s.K_p, s.K_i, math.inf)
    point = (math.inf, float(d.b_c_min)) if d.feasible else (math.nan, math.nan)
    return CouplingMap("admittance", m_c, b_c, rate, lo, hi, np.full(n_b, np.nan), point, key)


class MapWorker:
    """Computes coupling maps in one background thread (one request at a time, the newest wins).

    :meth:`get` returns the map of a scenario when it is ready (``None``
    while it is being computed), or computes it in the calling thread
    with ``wait=True``.  A computation that fails (a parameter the analysis
    does not take) stores its message in :attr:`error`.
    """

    def __init__(self, n_x: int = 40, n_b: int = 32):
        self.n_x, self.n_b = n_x, n_b
        self._lock = threading.Lock()
        self._thread: threading.Thread | None = None
        self._pending: Scenario | None = None
        self.error = None

    def get(self, s: Scenario, wait: bool = False):
        key = map_key(s) + (self.n_x, self.n_b)
        hit = _CACHE.get(key)
        if hit is not None:
            return hit
        if wait:
            return self._compute(s)
        with self._lock:
            self._pending = s
            if self._thread is None:  # the thread clears it, under the lock, as it ends
                self._thread = threading.Thread(target=self._run, daemon=True)
                self._thread.start()
        return None

    def _compute(self, s):
        try:
            self.error = None
            return coupling_map(s, self.n_x, self.n_b)
        except ValueError as exc:
            self.error = str(exc)
            return None

    def _run(self):
        while True:
            with self._lock:
                s, self._pending = self._pending, None
                if s is None:
                    self._thread = None
                    return
            self._compute(s)
