"""One-dimensional searches the design procedures share, numpy and the standard library only.

:func:`_refine` (the extremum of a function over a grid, refined by Brent's
method between the best point's neighbours: every closed-form design's
check), :func:`_bounded_minimum` (Brent's bounded minimiser, the package's only
one), :func:`_root` (Brent's root finder, the package's only one) and
:func:`verdict_boundary` (where a yes/no verdict turns, the one bisection).
"""

from __future__ import annotations

import math

import numpy as np

from . import _validate as v

__all__ = ["verdict_boundary"]


def _refine(f, grid, values, mode):
    """Extremum of ``f`` over the closed interval spanned by ``grid`` (sorted).

    Grid search, then a bounded Brent search between the neighbours of the
    best grid point.  ``mode`` is 'min' or 'max'.  Returns ``(x, f(x))``.
    """
    sgn = 1.0 if mode == "min" else -1.0
    i = int(np.argmin(sgn * values))
    x0, f0 = grid[i], values[i]
    if 0 < i < len(grid) - 1 and math.isfinite(f0):
        # Brent's parabolic steps need finite values: a non-finite one (an infinite ratio
        # where p12 p21 = 0, a complex root) is replaced by a finite value worse than f0.
        worse = abs(f0) * 2.0 + 1.0

        def g(x):
            y = sgn * f(x)
            return y if math.isfinite(y) else worse

        x, fx = _bounded_minimum(g, grid[i - 1], grid[i + 1], 1e-13 * max(1.0, abs(x0)))
        if fx < sgn * f0:  # fx is the minimum of sgn * f
            return float(x), float(sgn * fx)
    return float(x0), float(f0)


_SQRT_EPS = math.sqrt(2.2e-16)
_GOLDEN = 0.5 * (3.0 - math.sqrt(5.0))


def _bounded_minimum(f, a, b, xatol, maxfun=500):
    """Minimum ``(x, f(x))`` of the scalar function ``f`` on ``[a, b]`` by Brent's method.

    Golden-section steps safeguarding parabolic interpolation (Brent 1973,
    ch. 5; Forsythe, Malcolm & Moler's ``fmin``), stopped when the bracket
    around the best point is within ``2 (sqrt(eps) |x| + xatol/3)``.  Why
    here and not :func:`scipy.optimize.minimize_scalar`: the core imports
    numpy only (importing :mod:`scipy.optimize` costs more than the whole
    design), and this is the only scalar minimiser the core needs.  It is
    step for step the algorithm of ``minimize_scalar(method='bounded')``
    (same constants, same acceptance tests, same ``maxfun`` of 500), so the
    designs are those computed before to the last bit; the tests hold the
    two equal on smooth, kinked and flat functions.
    """
    fulc = nfc = xf = a + _GOLDEN * (b - a)
    rat = e = 0.0
    fx = f(xf)
    num = 1
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = _SQRT_EPS * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(xf - xm) > tol2 - 0.5 * (b - a):
        golden = True
        if abs(e) > tol1:  # try a parabola through the three best points
            golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, rat
            if abs(p) < abs(0.5 * q * r) and q * (a - xf) < p < q * (b - xf):
                rat = (p + 0.0) / q
                x = xf + rat
                if (x - a) < tol2 or (b - x) < tol2:
                    rat = tol1 if xm - xf >= 0 else -tol1
            else:
                golden = True
        if golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = _GOLDEN * e
        x = xf + (1.0 if rat >= 0 else -1.0) * max(abs(rat), tol1)
        fu = f(x)
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if fu <= fnfc or nfc == xf:
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif fu <= ffulc or fulc == xf or fulc == nfc:
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = _SQRT_EPS * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxfun:
            break
    return xf, fx


def _root(f, a, b, xtol, rtol=4 * 2.220446049250313e-16, maxiter=100):
    """A root of the scalar function ``f`` in ``[a, b]`` (``f(a)``, ``f(b)`` of opposite signs) by
    Brent's method.

    Inverse quadratic interpolation and secant steps safeguarded by
    bisection (Brent 1973, ch. 4), stopped when the bracket is within
    ``xtol + rtol |x|``.  Step for step the algorithm of
    :func:`scipy.optimize.brentq` (its C code: same tests, same defaults), so
    that neither the general design nor the stability-limit search needs
    scipy for it; the tests hold the two equal.  ``ValueError`` if the ends
    do not bracket a sign change.
    """
    xpre, xcur = float(a), float(b)
    fpre, fcur = f(xpre), f(xcur)
    if fpre * fcur > 0:
        raise ValueError(f"f(a) and f(b) must have different signs, got {fpre:g} and {fcur:g}")
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and (math.copysign(1, fpre) != math.copysign(1, fcur)):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # good short step
                spre, scur = scur, stry
            else:  # bisect
                spre = scur = sbis
        else:  # bisect
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = f(xcur)
    return xcur


def verdict_boundary(
    holds,
    good: float,
    bad: float,
    n: int = 60,
    log: bool = False,
    rtol: float = 0.0,
    ends_checked: bool = False,
) -> tuple[float, float]:
    """Where a yes/no verdict turns: bisection between a parameter where it holds and one where it
    fails.

    Parameters
    ----------
    holds : callable float -> bool
        The verdict, e.g. ``lambda b_c: design_impedance(m, b, T, b_c).feasible``.
    good : float
        A parameter value where ``holds`` is True.
    bad : float
        A parameter value where ``holds`` is False (on either side of ``good``).
    n : int >= 1
        Number of halvings: the bracket shrinks by ``2**n`` (linear) or its ratio
        by ``2**n`` in the exponent (``log``).
    log : bool
        Bisect in ``log(x)`` (both ends must then be > 0): for parameters that
        span decades, such as a grip stiffness.
    rtol : float in [0, 1)
        Stop early once the bracket is this narrow: ``|bad - good| <= rtol max(|good|, |bad|)``,
        or (``log``) ``|log(bad/good)| <= log(1 + rtol)``.  0: the ``n`` halvings.
    ends_checked : bool
        The caller has evaluated ``holds`` at both ends already (True at
        ``good``, False at ``bad``): they are not evaluated again.

    Returns
    -------
    (good, bad) : tuple of float
        The final bracket: ``holds(good)`` is True, ``holds(bad)`` is False.

    Raises
    ------
    TypeError
        If ``holds`` is not callable.
    ValueError
        If ``good``, ``bad``, ``n`` or ``rtol`` is outside its range, ``good == bad``, ``log``
        with an end <= 0, or (unless ``ends_checked``) the verdict does not hold at ``good``
        or holds at ``bad`` (the message names the parameter).

    Why a helper: the book's chapters asked the same question (where does an
    interval close, where does a design become infeasible) with hand-written
    loops; one helper checks both ends before it starts, so a bracket that does
    not bracket raises instead of silently returning one of its ends.  The
    verdict is assumed to turn once between the ends; if it turns several
    times, the bracket returned encloses one of the turns.

    Examples
    --------
    Where ``x**2 < 2`` turns, to 40 halvings of ``[1, 2]``:

    >>> from twoport.scalar import verdict_boundary
    >>> good, bad = verdict_boundary(lambda x: x * x < 2.0, 1.0, 2.0, n=40)
    >>> round(good, 9), round(bad, 9), good < 2**0.5 < bad
    (1.414213562, 1.414213562, True)
    """
    if not callable(holds):
        raise TypeError(f"holds must be callable, got {type(holds).__name__}")
    good = v.finite_real("good", good)
    bad = v.finite_real("bad", bad)
    n = v.integer("n", n, 1)
    if good == bad:
        raise ValueError(f"good and bad must differ, got {good} twice")
    if log and not (good > 0 and bad > 0):
        raise ValueError(f"log=True needs good > 0 and bad > 0, got {good} and {bad}")
    rtol = v.tolerance("rtol", rtol)
    if not ends_checked:
        if not holds(good):
            raise ValueError(f"the verdict must hold at good = {good:.6g}, but it does not")
        if holds(bad):
            raise ValueError(f"the verdict must fail at bad = {bad:.6g}, but it holds")

    def narrow(a, c):
        if log:
            return abs(math.log(c / a)) <= math.log1p(rtol)
        return abs(c - a) <= rtol * max(abs(a), abs(c))

    for _ in range(n):
        if rtol and narrow(good, bad):
            break
        mid = math.sqrt(good * bad) if log else 0.5 * (good + bad)
        if mid in (good, bad):  # the bracket is down to adjacent floats
            break
        if holds(mid):
            good = mid
        else:
            bad = mid
    return good, bad
