"""Parameter validation shared by every public function.

Each check raises :class:`ValueError` whose message names the parameter and
the valid range, so bad input never surfaces as a traceback from deep inside
numpy.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["positive", "nonnegative", "finite_real", "positive_or_inf", "frequencies"]


def _scalar(name, value, rule):
    """``value`` as float, or ValueError naming ``name`` and its ``rule`` (e.g. 'must be in (0, inf) kg')."""
    as_number = ("must be a finite real number" if rule == "must be finite"
                 else rule.replace("must be", "must be a real number", 1))
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} {as_number}, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} {as_number}, got {value!r}") from None
    if math.isnan(x):
        raise ValueError(f"{name} {rule}, got NaN")
    return x


def _check(name, value, interval, unit, ok):
    rule = f"must be in {interval} {unit}" if unit else f"must be in {interval}"
    x = _scalar(name, value, rule)
    if not ok(x):
        raise ValueError(f"{name} {rule}, got {x}")
    return x


def finite_real(name: str, value) -> float:
    """Return ``value`` as float; it must be finite."""
    x = _scalar(name, value, "must be finite")
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 < value < inf."""
    return _check(name, value, "(0, inf)", unit, lambda x: 0.0 < x < math.inf)


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 <= value < inf."""
    return _check(name, value, "[0, inf)", unit, lambda x: 0.0 <= x < math.inf)


def positive_or_inf(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 < value <= inf."""
    return _check(name, value, "(0, inf]", unit, lambda x: x > 0.0)


def integer(name: str, value, lo: int) -> int:
    """Return ``value`` as int; it must be an integer (not a bool) ``>= lo``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < lo:
        raise ValueError(f"{name} must be an integer >= {lo}, got {value!r}")
    return int(value)


def frequencies(w, T: float) -> np.ndarray:
    """Validate an angular-frequency grid for a sampled system of period ``T``.

    The grid must lie in the open interval (0, pi/T): z = 1 (w = 0) and
    z = -1 (w = pi/T) are poles of the integrators and of the Tustin device
    model, and are excluded.
    """
    w = np.asarray(w, dtype=float)
    if w.ndim == 0:
        w = w.reshape(1)
    if not np.all(np.isfinite(w)):
        raise ValueError("w must contain finite angular frequencies in (0, pi/T) rad/s")
    wn = math.pi / T
    if np.any(w <= 0.0) or np.any(w >= wn):
        raise ValueError(
            f"w must lie in the open interval (0, pi/T) = (0, {wn:.6g}) rad/s; "
            f"got values in [{w.min():.6g}, {w.max():.6g}]"
        )
    return w
