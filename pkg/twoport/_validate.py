"""Parameter validation shared by every public function.

Each check raises :class:`ValueError` whose message names the parameter and
the valid range, so bad input never surfaces as a traceback from deep inside
numpy.
"""
from __future__ import annotations

import math
from numbers import Real

import numpy as np

__all__ = ["positive", "nonnegative", "finite_real", "positive_or_inf", "frequencies"]


def _scalar(name, value):
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if math.isnan(x):
        raise ValueError(f"{name} must be a real number, got NaN")
    return x


def finite_real(name: str, value) -> float:
    """Return ``value`` as float; it must be finite."""
    x = _scalar(name, value)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 < value < inf."""
    x = _scalar(name, value)
    if not (0.0 < x < math.inf):
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in (0, inf){u}, got {x}")
    return x


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 <= value < inf."""
    x = _scalar(name, value)
    if not (0.0 <= x < math.inf):
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in [0, inf){u}, got {x}")
    return x


def positive_or_inf(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy 0 < value <= inf."""
    x = _scalar(name, value)
    if not x > 0.0:
        u = f" {unit}" if unit else ""
        raise ValueError(f"{name} must be in (0, inf]{u}, got {x}")
    return x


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
