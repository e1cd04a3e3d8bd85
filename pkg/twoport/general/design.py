"""The spring-damper coupling (8) for a general device: bound (12), k_c interval, stiffest coupling.

The engine is the benchmark's (:mod:`twoport.design`) with the device
damping ``b`` replaced by the frequency-dependent ``rho = Re Z_dI`` and the
hold's phase loss ``u (1 - u)`` by ``q = |G| - Re G``
(:func:`twoport.general.sensing.phase_loss`; ``G = ZOH`` in the paper's
model).  With ``x = w T/2``, ``K = k_c T/2`` and ``a = b_c - K = Re Z_cI``,
``Z_cI = a - j K cot x`` and (12) is, multiplied by ``2 rho (a^2 + K^2 cot^2 x)``::

    q a^2 + q cot^2(x) K^2 <= 2 rho a          at every x in (0, pi/2).    (*)

For fixed ``b_c`` this is ``A K^2 + B K + C <= 0`` with ``A = q/sin^2 x``,
``B = 2 (rho - q b_c)``, ``C = b_c (q b_c - 2 rho)``: a convex quadratic per
frequency, so the admissible ``k_c`` form an interval (the intersection of
the per-frequency root intervals), found on a grid and refined by Brent's
method.  The end ``x -> 0`` is the exact limit ``q ~ q_0 x^2``:
``q_0 K^2 + 2 rho_0 K - 2 rho_0 b_c <= 0`` (``rho_0 = 1/Y(0)``).

The stiffest coupling.  At each ``x`` (*) has a real solution ``a`` only if
its discriminant in ``a`` is non-negative: ``K <= F(x) = rho tan(x)/q``.  So
``K <= K_1 = min_x F(x)``, and ``K_1`` is attained, with
``a_1 = rho(x_1)/q(x_1)`` (the double root at the minimiser ``x_1``), if and
only if ``a_1`` satisfies (*) at every other frequency.  For the benchmark
this is the closed form of :func:`twoport.max_stiffness_coupling`
(``F^2 = b^2 (1 + u)/(u^4 (1 - u))``, minimal at ``u* = (sqrt(17) - 1)/4``).
``x_1`` is found as the root of ``d log F/dx`` (from the analytic derivative
of ``Z(s)``), so ``b_c = a_1 + K_1`` is accurate to rounding rather than to
the square root of it that minimising ``F`` directly would give.  When
``a_1`` fails elsewhere (two frequencies are tight at the optimum), the
optimum is found by maximising the interval's upper end over ``b_c``.

Grid.  Uniform in ``u = cos x`` (4001 points, as the benchmark design), plus
clusters of points around every complex pole and zero of ``Y(s)``
(transmission resonances), where ``rho`` changes on the scale of the damping
ratio.  Measured data: the same uniform grid over the measured band plus the
measured points, with ``Re Z_dI`` between points the smaller of its two
neighbours (:func:`twoport.general.device.frd_re_Z`: a margin that covers the
gaps for any device whose damping is monotone between samples); the design
holds on the measured band.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .. import _validate as v
from ..admittance import Z_cA, _bound_21, _display, bound_21_dc_limit, bound_21_nyquist_limit
from ..design import (
    AdmittanceDesign,
    CheckResult,
    ImpedanceDesign,
    _admittance_coupling_check,
    _admittance_design,
    _check,
    _failed,
    _impedance_coupling_reason,
    _no_spring,
    _quadratic_roots,
    _too_large,
)
from ..scalar import _bounded_minimum, _refine, _root
from ..discrete import unit_circle, w_grid
from ..immittance import TwoPort, as_matrix
from ..impedance import Z_cI
from .device import (
    Device,
    _rational,
    as_device,
    check_device,
    frd_design_u,
    frd_re_Z,
    resonances,
    state_space,
)
from .sensing import _exponents, actuator_path, check_sensing, phase_loss, velocity_filter

__all__ = [
    "bound_12",
    "interface_hybrid",
    "design_grid",
    "design_impedance",
    "max_stiffness_coupling",
    "check_impedance",
    "inner_loop_poles",
    "design_admittance",
    "check_admittance",
]

_N_GRID = 4001


def _args(device, T, delay, velocity):
    device = as_device(device)
    T = v.positive("T", T, "s")
    delay, velocity = check_sensing(delay, velocity)
    return device, T, delay, velocity


def bound_12(device: Device, w, T: float, delay: int = 0, velocity: str = "ideal") -> np.ndarray:
    """Right-hand side of (12) for a general device: ``(|G| - Re G)/(2 Re Z_dI)``.

    ``G = ZOH`` (5) in the paper's model; ``ZOH z^-delay`` times the velocity
    filter with a computation delay or an encoder
    (:mod:`twoport.general.sensing`).  ``+inf`` where ``Re Z_dI <= 0``.

    Parameters
    ----------
    device : Device (or anything :func:`~twoport.general.device.as_device` accepts)
    w : array of float in (0, pi/T) rad/s
    T : float in [1e-20, 1e20]
        Sample period (s).
    delay : int in [0, 10]
        Computation delay in samples.
    velocity : {'ideal', 'backward_difference'}
        How the controller gets the velocity.

    Examples
    --------
    The benchmark device gives the paper's closed form
    ``(1 - cos(w T/2)) cos(w T/2)/(2 b)``:

    >>> import numpy as np
    >>> import twoport as tp
    >>> from twoport.general import benchmark_device, bound_12
    >>> w = np.array([100.0, 1000.0])
    >>> bool(np.allclose(bound_12(benchmark_device(0.1, 1.0), w, 1e-3),
    ...                  tp.bound_12_closed_form(w, 1.0, 1e-3), rtol=1e-12))
    True
    """
    from .device import Z_dI

    device, T, delay, velocity = _args(device, T, delay, velocity)
    w = v.frequencies(w, T)
    rho = Z_dI(device, w, T).real
    q = phase_loss(0.5 * w * T, delay, velocity)
    with np.errstate(divide="ignore"):
        return np.where(rho > 0, q / (2.0 * np.where(rho > 0, rho, 1.0)), np.inf)


def interface_hybrid(
    device: Device,
    w,
    T: float,
    k_c: float,
    b_c: float,
    delay: int = 0,
    velocity: str = "ideal",
) -> TwoPort:
    """Hybrid matrix (9) of display + coupling for a general device, with delay and encoder.

    ``[[Z_dI, ZOH z^-delay], [-F_v, 1/Z_cI]]`` on the grid ``w`` (the
    corrected lower-left sign of (9), see the errata); ``F_v`` is 1 or the
    backward-difference filter ``(z + 1)/(2 z)``.
    """
    from .device import Z_dI

    device, T, delay, velocity = _args(device, T, delay, velocity)
    w = v.frequencies(w, T)
    from ..discrete import unit_circle

    yc = 1.0 / Z_cI(unit_circle(w, T), k_c, b_c, T)
    p = as_matrix(
        Z_dI(device, w, T), actuator_path(w, T, delay), -velocity_filter(w, T, velocity), yc
    )
    return TwoPort(p, "h", w)


# ------------------------------------------------------------------- the grid


def _u_of_Omega(Om, T):
    return 1.0 / np.sqrt(1.0 + (0.5 * Om * T) ** 2)


def design_grid(device: Device, T: float, n: int = _N_GRID) -> np.ndarray:
    """The points ``u = cos(w T/2)`` in (0, 1] on which the design is computed (increasing).

    Rational devices: ``n`` points uniform in ``u`` (``u = 1`` is the exact
    limit ``w -> 0``) plus 241 points around each complex pole and zero of
    ``Y(s)``, spread over +-30 damping ratios (log-spaced in ``Omega``).
    Measured data: the measured frequencies mapped by Tustin's rule.
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    n = v.integer("n", n, 2, v.N_MAX)
    if device.kind == "frd":  # dense over the measured band (general/device.py)
        return frd_design_u(device, T, n)
    parts = [np.linspace(0.0, 1.0, n)[1:]]
    t = np.linspace(-30.0, 30.0, 241)
    for Om, zeta in resonances(device):
        if Om * T < 1e12:
            parts.append(_u_of_Omega(Om * np.exp(max(zeta, 1e-9) * t), T))
    u = np.unique(np.concatenate(parts))
    return u[(u > 0) & (u <= 1)]


class _Model:
    """``rho``, ``q`` and ``sin^2 x`` at points ``u``, with the ``u = 1`` limit."""

    def __init__(self, device, T, delay, velocity):
        self.device, self.T, self.delay, self.velocity = device, T, delay, velocity
        self.k, self.c = _exponents(delay, velocity)
        self.q0 = 0.5 * self.c**2
        if device.rational:
            with np.errstate(all="ignore"):
                try:
                    z0 = complex(_rational(device, np.array([0.0]), "Z")[0])
                except np.linalg.LinAlgError:  # A singular: a pole of Y at s = 0
                    z0 = 0.0
            self.rho0 = z0.real if np.isfinite(z0) else math.inf
        else:
            self.rho0 = math.nan  # no DC point for measured data
            # the measured points themselves, in increasing u (no arccos round trip near u = 1)
            u = _u_of_Omega(2 * math.pi * device.f_hz, T)
            order = np.argsort(u)
            self.u_data, self.rho_data = u[order], (1.0 / device.Y[order]).real

    def rho(self, u):
        u = np.atleast_1d(np.asarray(u, dtype=float))
        out = np.empty_like(u)
        dc = u >= 1.0
        out[dc] = self.rho0
        if np.any(~dc):
            x = np.arccos(u[~dc])
            s = 1j * (2.0 / self.T) * np.tan(x)
            if self.device.rational:
                out[~dc] = _rational(self.device, s, "Z").real
            else:  # the lower envelope between measured points (general/device.py)
                out[~dc] = frd_re_Z(self.device, u[~dc], self.T)
        return out

    def coefficients(self, u, b_c):
        """``A, B, C`` of ``A K^2 + B K + C <= 0`` and ``rho`` at ``u``."""
        u = np.atleast_1d(np.asarray(u, dtype=float))
        rho = self.rho(u)
        x = np.arccos(np.minimum(u, 1.0))
        dc = u >= 1.0
        q = phase_loss(x, self.delay, self.velocity)
        s2 = np.where(dc, 1.0, 1.0 - u * u)
        A = np.where(dc, self.q0, q / s2)
        q = np.where(dc, 0.0, q)
        B = 2.0 * (rho - q * b_c)
        C = b_c * (q * b_c - 2.0 * rho)
        return A, B, C, rho

    def F(self, x):
        """``rho tan(x)/q``: the largest ``K`` that (*) admits at ``x`` (for some ``a``)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        return self.rho(np.cos(x)) * np.tan(x) / phase_loss(x, self.delay, self.velocity)

    def dlogF(self, x):
        """``d log F/dx`` from the analytic derivative of ``Z(s)`` (rational devices)."""
        T, k, c = self.T, self.k, self.c
        s = 1j * (2.0 / T) * math.tan(x)
        Z, dZ = (complex(_rational(self.device, np.array([s]), w)[0]) for w in ("Z", "dZ"))
        drho = -dZ.imag * (2.0 / T) / math.cos(x) ** 2
        return (
            drho / Z.real
            + 1.0 / (math.sin(x) * math.cos(x))
            + k * math.tan(x)
            - c / math.tan(0.5 * c * x)
        )


def _w_of_u(u, T):
    return 0.0 if u >= 1.0 else 2.0 * math.acos(u) / T


def _hz(u, T):
    return _w_of_u(u, T) / (2 * math.pi)


# -------------------------------------------------------------------- design


def design_impedance(
    device: Device,
    T: float,
    b_c: float,
    delay: int = 0,
    velocity: str = "ideal",
    n: int = _N_GRID,
) -> ImpedanceDesign:
    """The interval of ``k_c`` for which the spring-damper coupling satisfies (12) for ``device``.

    Parameters
    ----------
    device : Device (or anything :func:`~twoport.general.device.as_device` accepts)
    T : float in [1e-20, 1e20]
        Sample period (s).
    b_c : float, 0 or in [1e-20, 1e20]
        Coupling damping (N s/m).
    delay : int in [0, 10]
        Computation delay in samples (the actuator path ``ZOH z^-delay``).
    velocity : {'ideal', 'backward_difference'}
        Exact velocity samples, or the backward difference of the position.
    n : int, 2 <= n <= 10**7
        Points of the uniform ``u`` grid (:func:`design_grid`).

    Returns
    -------
    ImpedanceDesign
        The same result as :func:`twoport.design_impedance` (to about 1e-12
        relative for the benchmark device); ``feasible`` False with a
        ``reason`` when ``Re Z_dI <= 0`` somewhere, ``b_c = 0`` or no ``k_c``
        works.

    Examples
    --------
    >>> import twoport as tp
    >>> from twoport.general import benchmark_device, design_impedance
    >>> d = design_impedance(benchmark_device(0.1, 1.0), 1e-3, 10.0)
    >>> ref = tp.design_impedance(0.1, 1.0, 1e-3, 10.0)
    >>> abs(d.k_c_max / ref.k_c_max - 1) < 1e-9
    True
    """
    device, T, delay, velocity = _args(device, T, delay, velocity)
    b_c = v.nonnegative("b_c", b_c, "N s/m")
    n = v.integer("n", n, 2, v.N_MAX)
    unstable = check_device(device, T)  # poles, overflow, unusable data (general/device.py)
    if unstable:
        return ImpedanceDesign(False, b_c, reason="infeasible: " + unstable)
    model = _Model(device, T, delay, velocity)
    u = design_grid(device, T, n)
    if math.isinf(model.rho0):
        u = u[u < 1.0]  # Y(0) = 0: no constraint at DC beyond a > 0
    A, B, C, rho = model.coefficients(u, b_c)
    why = _passivity_reason(rho, u, T)
    if why:
        return ImpedanceDesign(False, b_c, reason=why)
    if b_c == 0:
        return _no_spring(b_c)
    lo, hi = _quadratic_roots(A, B, C)
    if np.any(np.isnan(lo)):
        return _too_large(b_c, "this device", f"{_hz(u[np.argmax(np.isnan(lo))], T):.6g} Hz")

    def roots(uu):
        return _quadratic_roots(*model.coefficients(uu, b_c)[:3])

    # refined between grid points for measured data too (its Re Z_dI is the lower envelope)
    u_hi, K_hi = _refine(lambda x: float(roots(x)[1][0]), u, hi, "min")
    _, K_lo = _refine(lambda x: float(roots(x)[0][0]), u, lo, "max")
    K_hi = min(K_hi, b_c)  # Re Z_cI = b_c - K > 0 (implied by the DC end when it is present)
    K_lo = max(K_lo, 0.0)
    if K_lo > K_hi * (1 + 1e-12):
        return ImpedanceDesign(
            False,
            b_c,
            reason=f"b_c = {b_c:.6g} N s/m: the admissible k_c interval is empty for this device",
        )
    k_c = v.finite_result("the k_c interval", np.array([2 * K_lo / T, 2 * K_hi / T]), "T, b_c")
    return ImpedanceDesign(True, b_c, float(k_c[0]), float(k_c[1]), _w_of_u(u_hi, T))


def _passivity_reason(rho, u, T):
    bad = ~(rho > 0)
    if np.any(bad):
        i = int(np.argmax(bad))
        return (
            f"Re(Z_dI) = {rho[i]:.6g} N s/m <= 0 near {_hz(u[i], T):.6g} Hz: the device's "
            "damping must be positive for unconditional stability (condition (10))"
        )
    return ""


def max_stiffness_coupling(
    device: Device, T: float, delay: int = 0, velocity: str = "ideal", n: int = _N_GRID
) -> ImpedanceDesign:
    """The spring-damper coupling with the largest ``k_c`` that satisfies (12) for ``device``.

    ``K_1 = min_x rho tan(x)/q`` and ``b_c = rho/q + K_1`` at the minimiser
    when that damping passes (12) everywhere (the benchmark's closed form is
    this case); otherwise the interval's upper end maximised over ``b_c``.
    ``worst_w`` is where (12) is tight.  Parameters as :func:`design_impedance`.

    Examples
    --------
    >>> import twoport as tp
    >>> from twoport.general import benchmark_device, max_stiffness_coupling
    >>> d = max_stiffness_coupling(benchmark_device(0.1, 1.0), 1e-3)
    >>> ref = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> abs(d.k_c_max / ref.k_c_max - 1) < 1e-9, abs(d.b_c / ref.b_c - 1) < 1e-9
    (True, True)
    """
    device, T, delay, velocity = _args(device, T, delay, velocity)
    n = v.integer("n", n, 2, v.N_MAX)
    unstable = check_device(device, T)  # poles, overflow, unusable data (general/device.py)
    if unstable:
        return ImpedanceDesign(False, 0.0, reason="infeasible: " + unstable)
    model = _Model(device, T, delay, velocity)
    u_all = design_grid(device, T, n)
    rho_all = model.rho(u_all)
    why = _passivity_reason(rho_all, u_all, T)
    if why:
        return ImpedanceDesign(False, 0.0, reason=why)
    u = u_all[u_all < 1.0]
    x = np.arccos(u)
    Fx = model.F(x)
    i = int(np.argmin(Fx))
    x1, K1 = float(x[i]), float(Fx[i])
    if 0 < i < len(x) - 1:  # measured data too: refined between its grid points (Brent)
        lo, hi = sorted((float(x[i - 1]), float(x[i + 1])))
        g_lo, g_hi = (model.dlogF(lo), model.dlogF(hi)) if device.rational else (0.0, 0.0)
        if g_lo < 0 < g_hi:
            x1 = _root(model.dlogF, lo, hi, xtol=1e-15 * hi, rtol=4 * np.finfo(float).eps)
        else:
            lx, K1 = _refine(lambda t: float(model.F(t)[0]), x[::-1], Fx[::-1], "min")
            x1 = lx
        K1 = float(model.F(x1)[0])
    q1 = float(phase_loss(x1, delay, velocity))
    a1 = float(model.rho(math.cos(x1))[0]) / q1
    # does a1 pass (*) at every other grid point?
    if math.isinf(model.rho0):
        u_all = u
    A, B, C, rho = model.coefficients(u_all, a1 + K1)
    margin = -(A * K1 * K1 + B * K1 + C)  # >= 0 where (*) holds
    scale = 2.0 * rho * a1
    if np.all(margin >= -1e-9 * scale):
        b_c = a1 + K1
        if not v.MAG_MIN <= b_c <= v.MAG_MAX:  # a value the user never gave: say what it means
            return ImpedanceDesign(False, 0.0, reason=_b_c_out_of_range(b_c))
        interval = design_impedance(device, T, b_c, delay, velocity, n)
        return ImpedanceDesign(True, b_c, interval.k_c_min, 2.0 * K1 / T, 2.0 * x1 / T)
    # two frequencies are tight: every admissible a satisfies q a <= 2 rho, so b_c <= a_max + K_1
    q_all = phase_loss(np.arccos(np.minimum(u_all, 1.0)), delay, velocity)
    a_max = float(np.min(2.0 * rho[q_all > 0] / q_all[q_all > 0]))
    return _max_over_b_c(device, T, delay, velocity, n, a_max + K1)


def _b_c_out_of_range(b_c):
    return (
        f"infeasible: the stiffest coupling would need b_c = {b_c:.3g} N s/m, outside "
        f"[{v.MAG_MIN:g}, {v.MAG_MAX:g}]: the device's damping Re Z_dI is beyond double "
        "precision's range here (rescale the device's units)"
    )


def _max_over_b_c(device, T, delay, velocity, n, a_max):
    """Two frequencies tight at the optimum: maximise ``k_c_max(b_c)`` over ``b_c``."""

    def kmax(lb):
        if not v.MAG_MIN <= math.exp(lb) <= v.MAG_MAX:
            return 0.0
        d = design_impedance(device, T, math.exp(lb), delay, velocity, n)
        return d.k_c_max if d.feasible else 0.0

    grid = np.linspace(math.log(a_max) - 12.0, math.log(a_max), 61)
    vals = np.array([kmax(g) for g in grid])
    j = int(np.argmax(vals))
    if vals[j] <= 0:
        return ImpedanceDesign(False, 0.0, reason="no b_c admits a spring: (12) fails everywhere")
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
    x, fx = _bounded_minimum(lambda g: -kmax(g), lo, hi, 1e-10)
    lb = float(x) if -fx > vals[j] else float(grid[j])
    if not v.MAG_MIN <= math.exp(lb) <= v.MAG_MAX:
        return ImpedanceDesign(False, 0.0, reason=_b_c_out_of_range(math.exp(lb)))
    return design_impedance(device, T, math.exp(lb), delay, velocity, n)


# --------------------------------------------------------------------- check


def check_impedance(
    device: Device,
    T: float,
    k_c: float,
    b_c: float,
    delay: int = 0,
    velocity: str = "ideal",
    n: int = _N_GRID,
) -> CheckResult:
    """Llewellyn's criteria (1) for the interface (9) of a general device.

    On the benchmark's log grid from ``1e-7 pi/T`` (``n`` points) plus the
    resonance clusters of :func:`design_grid`, refined at the worst point by
    Brent's method; measured data on its own points.  Same result type and,
    for the benchmark device, the same numbers as
    :func:`twoport.check_impedance`.
    """
    device, T, delay, velocity = _args(device, T, delay, velocity)
    k_c, b_c = v.nonnegative("k_c", k_c, "N/m"), v.nonnegative("b_c", b_c, "N s/m")
    n = v.integer("n", n, 2, v.N_MAX)
    unstable = check_device(device, T)  # poles, overflow, unusable data (general/device.py)
    if unstable:
        return CheckResult(False, -math.inf, -math.inf, 0.0, "not stable: " + unstable)
    w = _check_grid(device, T, n)

    def build(ww):
        return interface_hybrid(device, ww, T, k_c, b_c, delay, velocity)

    res = _check(build, T, n, w, refine=device.rational)
    if res.reason:  # condition 1 of (1)
        return replace(res, reason="Re(p11) = Re(Z_dI) < 0 at some frequency")
    why = _impedance_coupling_reason(k_c, b_c, T)
    return _failed(res, why) if why else res


def _check_grid(device, T, n):
    """The check's grid: the benchmark's log grid plus the resonance clusters of
    :func:`design_grid`; measured data on its own points."""
    if device.kind == "frd":
        u = design_grid(device, T)
        w = np.sort(2.0 * np.arccos(u) / T)
        return w[(w > 0) & (w < math.pi / T)]
    w = w_grid(T, n, w_min=1e-7 * math.pi / T)
    u_extra = design_grid(device, T, 2)
    extra = 2.0 * np.arccos(u_extra[(u_extra > 0) & (u_extra < 1)]) / T
    if extra.size and len(resonances(device)):
        w = np.unique(np.concatenate([w, extra[(extra > w[0]) & (extra < w[-1])]]))
    return w


# ------------------------------------------------------------ admittance display


def _zdi(device, w, T):
    from .device import Z_dI

    return Z_dI(device, w, T)


def _high_frequency(device):
    """``(m_inf, b_inf)``: the mass and damping the handle feels as ``s -> inf``,
    ``Z(s) = m_inf s + b_inf + O(1/s)`` (``m_inf = 1/(C B)``, ``b_inf = -C A B m_inf^2``), or
    ``None`` when the admittance is not of relative degree 1."""
    A, B, C, D = state_space(device)
    if A.shape[0] == 0 or D[0, 0] != 0:
        return None
    CB = float(C[0] @ B[:, 0])
    if not CB > 0:
        return None
    m_inf = 1.0 / CB
    return m_inf, -float(C[0] @ A @ B[:, 0]) * m_inf * m_inf


def _static_damping(device):
    """``1/Y(0)`` (N s/m), 0 when ``Y(0)`` is unbounded."""
    A, B, C, D = state_space(device)
    if A.shape[0] == 0:
        return 1.0 / float(D[0, 0])
    try:
        Y0 = float(-C[0] @ np.linalg.solve(A, B[:, 0]) + D[0, 0])
    except np.linalg.LinAlgError:
        return 0.0
    return 1.0 / Y0 if Y0 != 0 and math.isfinite(Y0) else 0.0


def inner_loop_poles(device: Device, T: float, K_p: float, K_i: float) -> np.ndarray:
    """Poles of ``1/Z_dA`` and ``T(z)`` for a general device: the closed PI velocity loop (13).

    ``Z_dI = den/num`` (``Y = num/den`` from the state space) under Tustin's
    rule (4), both multiplied by ``(z + 1)^n``; with ``ZOH K_PI = (z + 1)(K_p (z - 1) +
    K_i T)/(2 z (z - 1))`` the poles are the roots of
    ``2 z (z - 1) D(z) + (z + 1)(K_p (z - 1) + K_i T) N(z)`` (``z - 1`` cancelled when
    ``K_i = 0``): for the benchmark, :func:`twoport.inner_loop_poles`.
    """
    device = as_device(device)
    A, B, C, D = state_space(device)
    n = A.shape[0]
    den = np.poly(A) if n else np.array([1.0])
    num = (np.poly(A - B @ C) - den) if n else np.zeros(1)
    num = num + D[0, 0] * den
    P = np.polynomial.Polynomial
    zm, zp = P([-1.0, 1.0]), P([1.0, 1.0])

    def tustin(c):  # (z + 1)^n c(s), s = (2/T)(z - 1)/(z + 1), c of degree <= n, descending
        c = np.concatenate([np.zeros(n + 1 - len(c)), c])
        return sum((c[k] * (2.0 / T) ** (n - k)) * zm ** (n - k) * zp**k for k in range(n + 1))

    Dz, Nz = tustin(den), tustin(num)
    zz = P([0.0, 1.0])
    if K_i == 0:
        poly = 2 * zz * Dz + zp * K_p * Nz
    else:
        poly = 2 * zz * zm * Dz + zp * (K_p * zm + K_i * T) * Nz
    return poly.roots()


def _admittance_reason(device, T, K_p, K_i):
    """Why (21) cannot be used for this device's admittance display, or ``''`` (the device
    counterpart of the benchmark's checks)."""
    if not device.rational:
        return (
            f"device {device.name!r}: measured data; the PI loop's stability needs a model "
            "(transfer function or state space)"
        )
    hf = _high_frequency(device)
    if hf is not None and hf[1] <= 0:
        return (
            "the device's damping at high frequency (-C A B/(C B)^2) is 0: Re(1/Z_dA) vanishes at "
            "the Nyquist frequency faster than |T(z)| - Re T(z) and the bound (21) is unbounded"
        )
    r = float(np.max(np.abs(inner_loop_poles(device, T, K_p, K_i))))
    if r >= 1.0:
        return (
            f"the PI velocity loop is unstable (largest pole modulus {r:.6g} >= 1): "
            "the display (16) itself is unstable"
        )
    b0 = _static_damping(device)
    if K_i > 0 and b0 + K_p - K_i * T <= 0:
        return (
            f"Re(1/Z_dA) < 0 near DC: the static damping 1/Y(0) plus K_p - K_i T must be positive; "
            f"here {b0 + K_p - K_i * T:.6g} N s/m"
        )
    return ""


def _adm_args(device, T, K_p, K_i, m_c):
    device = as_device(device)
    T = v.positive("T", T, "s")
    K_p, K_i = v.nonnegative("K_p", K_p, "N s/m"), v.nonnegative("K_i", K_i, "N/m")
    return device, T, K_p, K_i, v.positive_or_inf("m_c", m_c, "kg")


def design_admittance(
    device: Device, T: float, K_p: float, K_i: float, m_c: float, n: int = _N_GRID
) -> AdmittanceDesign:
    """The interval of ``b_c`` for which the mass-damper coupling (17) satisfies (21) with a
    general device in the PI loop (13).

    ``Z_dA = Z_dI + K_PI ZOH`` (15) with the device's Tustin ``Z_dI``, on the
    benchmark's grid plus the device's resonance clusters; the limits as
    ``w -> 0`` and ``w -> pi/T`` are the benchmark's with ``b`` the static
    damping ``1/Y(0)`` and ``m, b`` the mass and damping the handle feels at
    high frequency.  Same engine and result as :func:`twoport.design_admittance`,
    which it equals for the benchmark device.
    """
    device, T, K_p, K_i, m_c = _adm_args(device, T, K_p, K_i, m_c)
    n = v.integer("n", n, 2, v.N_MAX)
    why = _admittance_reason(device, T, K_p, K_i)
    if why:
        return AdmittanceDesign(False, m_c, reason=why)
    b0 = _static_damping(device)
    R0 = bound_21_dc_limit(b0, T, K_p, K_i)
    hf = _high_frequency(device)
    R_nyq = bound_21_nyquist_limit(hf[0], hf[1], T, K_p, K_i) if hf is not None else None

    def bound(ww):
        z = unit_circle(ww, T)
        return _bound_21(*_display(z, None, None, T, K_p, K_i, _zdi(device, ww, T)))

    w = _check_grid(device, T, n)
    return _admittance_design(bound, w, R0, R_nyq, T, K_i, b0, m_c, "device, T, K_p, K_i")


def check_admittance(
    device: Device, T: float, K_p: float, K_i: float, m_c: float, b_c: float, n: int = _N_GRID
) -> CheckResult:
    """Llewellyn's criteria (1) for the admittance interface (18) of a general device, plus the
    stability of its PI loop: :func:`twoport.check_admittance` for any linear device."""
    device, T, K_p, K_i, m_c = _adm_args(device, T, K_p, K_i, m_c)
    b_c = v.positive("b_c", b_c, "N s/m")
    n = v.integer("n", n, 2, v.N_MAX)
    why = _admittance_reason(device, T, K_p, K_i)
    if why and not device.rational:
        raise ValueError(why)

    def build(ww):
        z = unit_circle(ww, T)
        zda, t = _display(z, None, None, T, K_p, K_i, _zdi(device, ww, T))
        return TwoPort(as_matrix(1.0 / zda, -t, 1.0, Z_cA(z, m_c, b_c, T)), "g", ww)

    res = _check(build, T, n, _check_grid(device, T, n))
    b0 = _static_damping(device)
    return _admittance_coupling_check(
        res, why, m_c, b_c, T, K_i, b0, lambda: bound_21_dc_limit(b0, T, K_p, K_i)
    )
