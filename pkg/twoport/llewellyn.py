"""Llewellyn's criteria for unconditional stability, eq. (1) of the paper.

A linear two-port is unconditionally stable (no pair of passive terminating
one-ports makes the system unstable) if and only if, at every frequency, in
any of its immittance forms ``P``::

    Re(p11) >= 0
    2 Re(p11) Re(p22) >= |p12 p21| + Re(p12 p21)          (1)

Both imply ``Re(p22) >= 0``.  The second inequality is equivalent to
Llewellyn's ``eta >= 1`` with::

    eta = (2 Re p11 Re p22 - Re(p12 p21)) / |p12 p21|

(when ``p12 p21 != 0``), which equals the Rollett stability factor ``K`` of
microwave theory.  The criteria hold in each of the four forms and give the
same answer in each (``eta`` is invariant under the conversions).
The criteria also assume the two-port has no poles in the closed right
half-plane (outside the unit circle for sampled systems): that is a
property of the model, not of the frequency response, and is checked
separately where the model is built.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as v

__all__ = [
    "abs_plus_re",
    "abs_minus_re",
    "llewellyn_terms",
    "llewellyn_eta",
    "llewellyn_margin",
    "llewellyn_ratio",
    "LlewellynResult",
    "llewellyn_test",
    "is_unconditionally_stable",
]


def abs_plus_re(x):
    """``|x| + Re x = |x| (1 + cos(angle x))``, accurate also when ``x`` is near the negative real
    axis.

    Uses ``Im(x)^2 / (|x| - Re x)`` where ``Re x < 0``, which avoids the
    cancellation of the direct sum (the interfaces (9) and (18) have
    ``p12 p21 -> -1`` as ``w -> 0``).  ``x`` : complex array, ``|x| <= 1e150``
    (``Im(x)^2`` must not overflow).
    """
    return _abs_plus_re(v.complex_array("x", x, 1e150))


def _abs_plus_re(x):
    a, r = np.abs(x), x.real
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        stable = x.imag**2 / (a - r)
    return np.where(r < 0, stable, a + r)


def abs_minus_re(x):
    """``|x| - Re x = |x| (1 - cos(angle x))``, accurate also when ``x`` is near the positive
    real axis."""
    return _abs_plus_re(-v.complex_array("x", x, 1e150))


def _sides(p):
    """``(lhs, rhs, p12 p21)`` of the second condition of (1), each computed once.

    ``lhs = 2 Re p11 Re p22``, ``rhs = |p12 p21| + Re(p12 p21)`` (without cancellation).
    """
    prod = p[0, 1] * p[1, 0]
    return 2.0 * p[0, 0].real * p[1, 1].real, _abs_plus_re(prod), prod


def _eta(lhs, prod):
    num = lhs - prod.real
    den = np.abs(prod)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # p12 p21 = 0 (unilateral): +inf, also for num = 0 (0/0: (1) holds with equality), -inf if
        # num < 0.
        return np.where(
            den > 0, num / np.where(den > 0, den, 1.0), np.where(num >= 0, np.inf, -np.inf)
        )


def _margin(lhs, rhs):
    scale = np.abs(lhs) + rhs
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(scale > 0, (lhs - rhs) / np.where(scale > 0, scale, 1.0), 0.0)


def llewellyn_terms(p):
    """The three quantities of eq. (1) per frequency.

    Returns
    -------
    re11, re22 : ndarray
        ``Re p11`` and ``Re p22``.
    lhs_minus_rhs : ndarray
        ``2 Re p11 Re p22 - |p12 p21| - Re(p12 p21)``; the second condition
        of (1) holds where it is ``>= 0``.
    """
    p = v.two_port("p", p)
    lhs, rhs, _ = _sides(p)
    return p[0, 0].real, p[1, 1].real, lhs - rhs


def llewellyn_eta(p):
    """Llewellyn's stability factor (Rollett's K) per frequency.

    ``eta = (2 Re p11 Re p22 - Re(p12 p21)) / |p12 p21|``; ``+inf`` where
    ``p12 p21 = 0`` and the numerator is positive (a unilateral network).
    """
    p = v.two_port("p", p)
    prod = p[0, 1] * p[1, 0]
    return _eta(2.0 * p[0, 0].real * p[1, 1].real, prod)


def llewellyn_margin(p):
    """Normalised margin of the second condition of (1): ``(lhs - rhs)/(lhs + rhs)``.

    Dimensionless and finite in [-1, 1] where defined; ``>= 0`` exactly
    where the second condition of (1) holds.  Unlike ``eta - 1`` it stays
    bounded when ``p12 p21 -> 0``.
    """
    lhs, rhs, _ = _sides(v.two_port("p", p))
    return _margin(lhs, rhs)


def llewellyn_ratio(p):
    """``2 Re p11 Re p22 / (|p12 p21| + Re(p12 p21))`` per frequency.

    ``>= 1`` exactly where the second condition of (1) holds; unlike ``eta``
    it has a finite, informative limit as ``w -> 0`` for the interfaces (9)
    and (18) (where ``eta -> 1`` for every coupling).  ``+inf`` (or ``-inf``)
    where the right-hand side vanishes.
    """
    lhs, rhs, _ = _sides(v.two_port("p", p))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(
            rhs > 0, lhs / np.where(rhs > 0, rhs, 1.0), np.where(lhs >= 0, np.inf, -np.inf)
        )


@dataclass(frozen=True)
class LlewellynResult:
    """Outcome of Llewellyn's test on a frequency grid.

    Attributes
    ----------
    unconditionally_stable : bool
        Both conditions of (1) hold at every grid frequency (to ``tol``).
    eta_min : float
        Smallest ``eta`` over the grid.
    worst_w : float
        Angular frequency (rad/s) where the normalised margin is smallest.
    condition1, condition2 : bool
        Each condition of (1) on its own; ``condition1`` includes
        ``Re p22 >= 0``, which (1) implies only where ``Re p11 > 0``.
    """

    unconditionally_stable: bool
    eta_min: float
    worst_w: float
    condition1: bool
    condition2: bool


def llewellyn_test(p, w, tol: float = 1e-12) -> LlewellynResult:
    """Apply Llewellyn's criteria (1) on the grid ``w`` (rad/s, last axis of ``p``).

    ``tol`` is a relative tolerance on the normalised margin, so that a
    coupling designed exactly onto the bound (equality in (1)) passes.

    Parameters
    ----------
    p : array, shape (2, 2, ...)
        Immittance parameters, finite, ``|p| <= 1e75``.
    w : array of float
        Finite frequencies, one per entry of ``p.shape[2:]`` (only reported, as ``worst_w``).
    tol : float, 0 <= tol < 1

    Examples
    --------
    The paper's stiffest coupling for the benchmark device passes (1), a
    stiffer spring with the same damping does not:

    >>> import twoport as tp
    >>> w = tp.w_grid(1e-3, 2000)
    >>> best = tp.max_stiffness_coupling(0.1, 1.0, 1e-3)
    >>> p = tp.impedance_interface_hybrid(w, 0.1, 1.0, 1e-3, best.k_c_max, best.b_c).p
    >>> tp.llewellyn_test(p, w).unconditionally_stable
    True
    >>> p = tp.impedance_interface_hybrid(w, 0.1, 1.0, 1e-3, 1.05 * best.k_c_max, best.b_c).p
    >>> tp.llewellyn_test(p, w).unconditionally_stable
    False
    """
    p = v.two_port("p", p)
    tol = v.tolerance("tol", tol)
    w = v.real_array("w", w).reshape(-1)
    if w.size != p[0, 0].size:
        raise ValueError(
            f"w must have one frequency per entry of p.shape[2:] = {p.shape[2:]}, "
            f"got {w.size} values"
        )
    re11, re22 = p[0, 0].real, p[1, 1].real
    # Re p22 >= 0 is checked explicitly: (1) implies it only where Re p11 > 0
    # (with Re p11 = 0 the second inequality reduces to 0 >= |x| + Re x and
    # says nothing about p22).
    c1 = bool(
        np.all(re11 >= -tol * np.maximum(np.abs(p[0, 0]), 1e-300))
        and np.all(re22 >= -tol * np.maximum(np.abs(p[1, 1]), 1e-300))
    )
    lhs, rhs, prod = _sides(p)
    margin = _margin(lhs, rhs)
    c2 = bool(np.all(margin >= -tol))
    eta = _eta(lhs, prod)
    i = int(np.argmin(np.reshape(margin, -1)))
    return LlewellynResult(c1 and c2, float(np.min(eta)), float(w[i]), c1, c2)


def is_unconditionally_stable(p, w, tol: float = 1e-12) -> bool:
    """Yes/no answer of Llewellyn's criteria (1) on the grid ``w``."""
    return llewellyn_test(p, w, tol).unconditionally_stable
