"""Parameter validation shared by every public function: the library's domain, stated once.

Each check raises an error whose message names the parameter and the valid
range, so bad input never surfaces as a traceback from deep inside numpy,
and no public function silently returns NaN.

The domain
----------
Numbers
    A parameter is a real number: a Python ``int`` or ``float``, a numpy
    integer or floating scalar, a 0-d real array, or any
    :class:`numbers.Real`.  Anything else (``None``, ``bool``, complex
    numbers, strings, even numeric strings such as ``"5000"``) raises
    :class:`ParameterTypeError`, a :class:`TypeError` that is also a
    :class:`ValueError` (so ``except ValueError`` still catches every bad
    input).  Text is parsed by the caller that reads it (the CLI), never
    guessed here.
Magnitudes: ``MAG_MIN = 1e-20 <= |x| <= MAG_MAX = 1e20`` (or exactly 0 where 0 is allowed)
    Every physical parameter (``m``, ``b``, ``T``, ``k_c``, ``b_c``, ``K_p``,
    ``K_i``, ``m_c``, ``K``, ``B``) lies in this band, in SI units; it
    spans every haptic device by many decades.  The band is where the
    float arithmetic is exact to rounding: the deepest expressions multiply
    or divide up to about a dozen parameter magnitudes (e.g. ``R^2 c^2`` in
    the admittance design: ``R ~ m K_p/(b T)``, ``c ~ T/(m_c tan(w T/2))``,
    squared), so ``12 x 20 = 240 < 308`` decades keep every intermediate
    a normal double with room for ``cot(w T/2) <= 1e15`` (an overflow is
    loud, an underflow to a subnormal silently loses digits).  Measured (a log-uniform scan of the
    design and check functions with the band widened to 1e-k .. 1e+k): no NaN and
    no internal error up to k = 100; at k = 120 ``4 m/T`` overflows in
    :func:`twoport.admittance.inner_loop_poles`; at k = 200 every function
    fails.  ``T = 1e-310`` is subnormal; ``b = 1e308`` overflows ``b^2``.
Frequencies ``w`` (rad/s)
    A non-empty real array in the open band ``(0, pi/T)`` with
    ``w >= W_REL_MIN pi/T = 1e-15 pi/T``: below that ``cot(w T/2)``
    exceeds 1e15 and the integrators' terms leave the band above.
Grid sizes ``n``
    Integers in ``[2, N_MAX = 10**7]`` (a larger grid does not fit a
    laptop's memory as a (2, 2, n) complex array).
Immittance entries
    Finite complex numbers of magnitude at most ``P_MAX = 1e75``, so that
    products of two entries (``p12 p21``, determinants) and their squares in
    :func:`twoport.llewellyn.abs_plus_re` stay finite.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = [
    "ParameterTypeError",
    "MAG_MIN",
    "MAG_MAX",
    "W_REL_MIN",
    "N_MAX",
    "P_MAX",
    "positive",
    "nonnegative",
    "finite_real",
    "positive_or_inf",
    "integer",
    "tolerance",
    "choice",
    "frequency",
    "real_array",
    "complex_array",
    "two_port",
    "frequencies",
    "finite_result",
    "PARAMETERS",
    "parameters",
]

#: Smallest nonzero magnitude of a physical parameter (SI units).
MAG_MIN = 1e-20
#: Largest magnitude of a physical parameter (SI units).
MAG_MAX = 1e20
#: Smallest angular frequency, as a fraction of the Nyquist frequency pi/T.
W_REL_MIN = 1e-15
#: Largest frequency grid.
N_MAX = 10**7
#: Largest magnitude of an immittance entry.
P_MAX = 1e75

_BAND = f"[{MAG_MIN:g}, {MAG_MAX:g}]"


class ParameterTypeError(TypeError, ValueError):
    """A parameter that is not a number: a TypeError, and a ValueError like every other bad
    input."""


def _is_real(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, numbers.Real)


def _scalar(name, value, rule):
    """``value`` as float, or an error naming ``name`` and its ``rule`` (e.g. 'must be in (0,
    inf) kg')."""
    as_number = (
        "must be a finite real number"
        if rule == "must be finite"
        else rule.replace("must be", "must be a real number", 1)
    )
    if not _is_real(value):
        raise ParameterTypeError(f"{name} {as_number}, got {value!r}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond the doubles, e.g. 10**400
        raise ValueError(f"{name} {rule}, got {value!r}") from None
    if math.isnan(x):
        raise ValueError(f"{name} {rule}, got NaN")
    return x


def _in_band(x):
    return MAG_MIN <= abs(x) <= MAG_MAX


#: The intervals of :func:`positive`, :func:`nonnegative` and :func:`positive_or_inf`, as the
#: messages write them: interval -> (the test of a float, the domain the message names).
_INTERVALS = {
    "(0, inf)": (lambda x: x > 0 and _in_band(x), _BAND),
    "[0, inf)": (lambda x: x == 0.0 or (x > 0 and _in_band(x)), f"0 or {_BAND}"),
    "(0, inf]": (lambda x: x == math.inf or (x > 0 and _in_band(x)), f"{_BAND} or inf"),
}


def _in_interval(name, value, interval, unit):
    """``value`` as float, or an error naming ``name``, its interval, unit and domain."""
    ok, domain = _INTERVALS[interval]
    rule = f"must be in {interval} {unit}" if unit else f"must be in {interval}"
    x = _scalar(name, value, rule)
    if not ok(x):
        raise ValueError(f"{name} {rule}, got {x} (domain: {domain})")
    return x


def finite_real(name: str, value) -> float:
    """Return ``value`` as float; it must be 0 or have magnitude in ``[MAG_MIN, MAG_MAX]``."""
    x = _scalar(name, value, "must be finite")
    if not (x == 0.0 or _in_band(x)):
        raise ValueError(f"{name} must be finite, got {x} (domain: 0 or |x| in {_BAND})")
    return x


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must satisfy ``MAG_MIN <= value <= MAG_MAX``."""
    return _in_interval(name, value, "(0, inf)", unit)


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must be 0 or satisfy ``MAG_MIN <= value <= MAG_MAX``."""
    return _in_interval(name, value, "[0, inf)", unit)


def positive_or_inf(name: str, value, unit: str = "") -> float:
    """Return ``value`` as float; it must be ``inf`` or satisfy ``MAG_MIN <= value <= MAG_MAX``."""
    return _in_interval(name, value, "(0, inf]", unit)


def integer(name: str, value, lo: int, hi: int | None = None) -> int:
    """Return ``value`` as int; it must be an integer (not a bool) in ``[lo, hi]``."""
    rule = f"must be an integer >= {lo}" + ("" if hi is None else f" and <= {hi}")
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ParameterTypeError(f"{name} {rule}, got {value!r}")
    if value < lo or (hi is not None and value > hi):
        raise ValueError(f"{name} {rule}, got {value!r}")
    return int(value)


def tolerance(name: str, value) -> float:
    """Return ``value`` as float; a relative tolerance in ``[0, 1)`` (1 would accept anything)."""
    x = _scalar(name, value, "must be in [0, 1)")
    if not 0.0 <= x < 1.0:
        raise ValueError(f"{name} must be in [0, 1), got {x}")
    return x


def choice(name: str, value, options):
    """Return ``value``; it must be one of the strings ``options``."""
    if not isinstance(value, str) or value not in options:
        err = ValueError if isinstance(value, str) else ParameterTypeError
        raise err(f"{name} must be one of {tuple(options)}, got {value!r}")
    return value


def _array(name, value, kinds, what):
    if value is None or isinstance(value, (str, bytes)):
        raise ParameterTypeError(f"{name} must be {what}, got {value!r}")
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):  # ragged nested sequences
        raise ParameterTypeError(f"{name} must be {what}, got {value!r}") from None
    if a.dtype.kind not in kinds:
        raise ParameterTypeError(f"{name} must be {what}, got an array of dtype {a.dtype}")
    return a


def real_array(name: str, value) -> np.ndarray:
    """``value`` as a float array: real numbers only (no NaN or inf), not empty."""
    a = _array(name, value, "iuf", "an array of finite real numbers").astype(float)
    if a.size == 0:
        raise ValueError(f"{name} must contain at least one value, got an empty array")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must contain finite real numbers (no NaN or inf)")
    return a


def complex_array(name: str, value, max_abs: float = MAG_MAX) -> np.ndarray:
    """``value`` as a complex array: finite, ``|x| <= max_abs``, not empty."""
    a = _array(name, value, "iufc", "an array of finite numbers").astype(complex)
    if a.size == 0:
        raise ValueError(f"{name} must contain at least one value, got an empty array")
    # NaN fails the comparison, so one reduction checks finiteness and magnitude.
    if not np.max(np.abs(a)) <= max_abs:
        raise ValueError(
            f"{name} must contain finite numbers of magnitude <= {max_abs:g} (no NaN or inf)"
        )
    return a


def two_port(name: str, value) -> np.ndarray:
    """``value`` as two-port parameters: a complex ``(2, 2, ...)`` array of finite entries with
    ``|p| <= P_MAX`` (the 2x2 matrix first, frequency or any batch on the trailing axes).

    The one check of every function of the two-port algebra (:mod:`twoport.immittance`,
    :mod:`twoport.llewellyn`, :mod:`twoport.duality`) that takes a matrix ``p`` (or a chain
    matrix ``t``): ``name`` is that parameter's name, which the messages quote.
    """
    p = complex_array(f"two-port parameters {name}", value, P_MAX)
    if p.ndim < 2 or p.shape[:2] != (2, 2):
        raise ValueError(f"two-port parameters {name} must have shape (2, 2, ...), got {p.shape}")
    return p


def frequency(name: str, value, T: float, hz: bool = False) -> float:
    """One frequency bound (e.g. ``w_min``): in ``[W_REL_MIN pi/T, pi/T)`` rad/s, or the same in
    Hz."""
    top, unit, top_name = (0.5 / T, "Hz", "1/(2T)") if hz else (math.pi / T, "rad/s", "pi/T")
    rule = f"must be in (0, {top_name}) = (0, {top:.6g}) {unit}, at least {W_REL_MIN:g} {top_name}"
    x = _scalar(name, value, rule)
    if not W_REL_MIN * top <= x < top:
        raise ValueError(f"{name} {rule}, got {x}")
    return x


def frequencies(w, T: float) -> np.ndarray:
    """Validate an angular-frequency grid for a sampled system of period ``T``.

    The grid must lie in the open interval (0, pi/T): z = 1 (w = 0) and
    z = -1 (w = pi/T) are poles of the integrators and of the Tustin device
    model, and are excluded; it must also be at least ``W_REL_MIN pi/T``
    (see the module docstring), non-empty and real.
    """
    wn = math.pi / T
    band = f"(0, pi/T) = (0, {wn:.6g}) rad/s, at least {W_REL_MIN:g} pi/T"
    w = _array("w", w, "iuf", f"an array of angular frequencies in {band}").astype(float)
    if w.ndim == 0:
        w = w.reshape(1)
    if w.size == 0:
        raise ValueError(f"w must contain at least one angular frequency in {band}, got none")
    if not np.all(np.isfinite(w)):
        raise ValueError("w must contain finite angular frequencies in (0, pi/T) rad/s")
    if np.any(w < W_REL_MIN * wn) or np.any(w >= wn):
        raise ValueError(
            f"w must lie in the open interval {band}; got values in [{w.min():.6g}, {w.max():.6g}]"
        )
    return w


def finite_result(what: str, x, names: str):
    """Return ``x`` when finite; else a ValueError: the arithmetic left the doubles for these
    inputs.

    The last line of defence behind the domain checks (which should make
    it unreachable): a public function never returns NaN silently.
    """
    if not np.all(np.isfinite(x)):
        raise ValueError(
            f"{what} is not finite for these {names}: the combination lies outside "
            f"the domain the float arithmetic covers (see twoport._validate)"
        )
    return x


#: The device and coupling parameters that the command line and the atlas take by name:
#: name -> (the library's domain check for it, its unit).
PARAMETERS = {
    "m": (positive, "kg"),
    "b": (nonnegative, "N s/m"),
    "T": (positive, "s"),
    "b_c": (nonnegative, "N s/m"),
    "k_c": (nonnegative, "N/m"),
    "K_p": (nonnegative, "N s/m"),
    "K_i": (nonnegative, "N/m"),
    "m_c": (positive_or_inf, "kg"),
}


def parameters(**values) -> tuple:
    """The named :data:`PARAMETERS` as floats, each checked in its domain, in the order given.

    One call for a function's run of device and coupling arguments, so that every function
    that takes ``m``, ``b``, ``T``... checks each the same way, with the same message.
    """
    return tuple(PARAMETERS[name][0](name, x, PARAMETERS[name][1]) for name, x in values.items())
