"""General impedance-display devices: eq. (4) and (6) for any linear one-port device.

The paper's benchmark device (3) is the admittance ``Y(s) = 1/(m s + b)``.
Here the device is any linear, time-invariant, *collocated* one-port: the
operator's force ``F_h`` and the actuator's force ``F_d`` act at the handle,
whose velocity ``v_d = v_h`` is what the controller senses, and
``v = Y(s) (F_h - F_d)``.  It is given in one of three forms:

``admittance_tf(num, den)``
    ``Y(s) = num(s)/den(s)``, coefficients in descending powers of ``s``
    (the benchmark is ``num = [1]``, ``den = [m, b]``).
``admittance_ss(A, B, C, D)``
    ``dx/dt = A x + B F``, ``v = C x + D F`` (input force, output velocity).
``admittance_frd(f_hz, Y)``
    Measured frequency-response data: frequencies in Hz and the complex
    admittance (m/s per N); :func:`read_frd_csv` reads it from a CSV file.

A non-collocated device (the operator on one body, the actuator and encoder
on another) is a two-port, not a one-port admittance, and is not covered.

Under Tustin's rule (4) the device's discrete admittance on the unit circle
is its continuous response at the *warped* frequency
``Omega = (2/T) tan(w T/2)``: ``Y_dI(exp(j w T)) = Y(j Omega)``.  So
``Re Z_dI(w) = Re(1/Y(j Omega))``, which for the benchmark is exactly ``b``.
For measured data the same map sends each measured frequency to one point of
the unit circle, ``w = (2/T) arctan(Omega T/2)``; between measured points
``Re Z_dI`` is the smaller of its two neighbouring measured values (a margin
that covers the gaps, :func:`frd_re_Z`) and ``Im Z_dI`` is linear in log
frequency, and nothing is known outside the measured band (evaluating there
is an error; :func:`frd_band` says which part of ``(0, Nyquist)`` it is).

The exact zero-order hold (the true sampled-data loop) needs a state-space
model: :func:`twoport.general.Y_zoh` is ``C (zI - Ad)^-1 Bd`` with ``Ad, Bd`` from
:func:`twoport.sampled.plant.exact_zoh`; a transfer function is first
realised in controllable canonical form (:func:`state_space`).
python-control objects (``tf``, ``ss``, ``frd``) and scikit-rf networks are
accepted by :func:`as_device`, so by every function that takes a device
(imported lazily: the library never imports either at import time).
"""

from __future__ import annotations

import csv
import json
import math
import os
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import _validate as v

__all__ = [
    "Device",
    "admittance_tf",
    "admittance_ss",
    "admittance_frd",
    "benchmark_device",
    "two_mass_device",
    "as_device",
    "read_frd_csv",
    "read_device_json",
    "MAX_FILE_BYTES",
    "write_frd_csv",
    "state_space",
    "warped_frequency",
    "unwarped_frequency",
    "Y_continuous",
    "Z_continuous",
    "Y_dI",
    "Z_dI",
    "re_Z_dI",
    "resonances",
    "poles",
    "instability",
    "check_device",
    "frd_band",
    "frd_re_Z",
    "frd_design_u",
]

_KINDS = ("tf", "ss", "frd")


@dataclass(frozen=True, eq=False)
class Device:
    """A collocated one-port device, ``v = Y(s) (F_h - F_d)``; build it with the constructors.

    Exactly one group of fields is set, the others are ``None``.
    """

    #: 'tf' (transfer function), 'ss' (state space) or 'frd' (measured data).
    kind: str
    #: Numerator of Y(s), descending powers of s (kind 'tf'); leading zeros trimmed.
    num: np.ndarray | None = None
    #: Denominator of Y(s), descending powers of s, leading coefficient nonzero (kind 'tf').
    den: np.ndarray | None = None
    #: State matrix (n, n) (kind 'ss').
    A: np.ndarray | None = None
    #: Input matrix (n, 1): the force enters here (kind 'ss').
    B: np.ndarray | None = None
    #: Output matrix (1, n): the velocity (kind 'ss').
    C: np.ndarray | None = None
    #: Feedthrough (1, 1) (kind 'ss').
    D: np.ndarray | None = None
    #: Measured frequencies in Hz, increasing, > 0 (kind 'frd').
    f_hz: np.ndarray | None = None
    #: Measured admittance (m/s per N) at f_hz (kind 'frd').
    Y: np.ndarray | None = None
    #: A label for tables and error messages.
    name: str = ""

    @property
    def rational(self) -> bool:
        """True for a transfer function or state space (a model known at every frequency)."""
        return self.kind in ("tf", "ss")


# The fields of one kind, typed: its constructor sets them (the assert never fires; it narrows
# ``ndarray | None`` for the type checker).
def _tf(device: Device) -> tuple[np.ndarray, np.ndarray]:
    """``(num, den)`` of a 'tf' device."""
    assert device.num is not None and device.den is not None, device.kind
    return device.num, device.den


def _ss(device: Device) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C, D)`` of an 'ss' device."""
    A, B, C, D = device.A, device.B, device.C, device.D
    assert A is not None and B is not None and C is not None and D is not None, device.kind
    return A, B, C, D


def _frd(device: Device) -> tuple[np.ndarray, np.ndarray]:
    """``(f_hz, Y)`` of an 'frd' device."""
    assert device.f_hz is not None and device.Y is not None, device.kind
    return device.f_hz, device.Y


def _coefficients(name, c):
    a = v.real_array(name, c)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a flat list of coefficients, got shape {a.shape}")
    if np.any((a != 0) & ((np.abs(a) < v.MAG_MIN) | (np.abs(a) > v.MAG_MAX))):
        raise ValueError(
            f"{name} coefficients must be 0 or of magnitude in [{v.MAG_MIN:g}, {v.MAG_MAX:g}]"
        )
    nz = np.flatnonzero(a)
    if nz.size == 0:
        raise ValueError(f"{name} must have a nonzero coefficient, got all zeros")
    return a[nz[0] :]


def admittance_tf(num, den, name: str = "") -> Device:
    """A device given by its admittance ``Y(s) = num(s)/den(s)`` (velocity per force).

    Parameters
    ----------
    num, den : sequence of float, finite, not all zero, ``len(num) <= len(den)``
        Coefficients in descending powers of ``s`` (m/s per N); ``Y`` must be
        proper (a device cannot respond to force with infinite velocity at high
        frequency).  The benchmark device (3) is ``num = [1]``, ``den = [m, b]``.
    name : str
        A label.

    Examples
    --------
    >>> from twoport.general import admittance_tf, re_Z_dI
    >>> dev = admittance_tf([1.0], [0.1, 1.0])   # m = 0.1 kg, b = 1 N s/m
    >>> [round(float(r), 12) for r in re_Z_dI(dev, [10.0, 1000.0], 1e-3)]
    [1.0, 1.0]
    """
    n = _coefficients("num", num)
    d = _coefficients("den", den)
    if len(n) > len(d):
        raise ValueError(
            f"num has degree {len(n) - 1} > den degree {len(d) - 1}: the admittance must be proper"
        )
    return Device("tf", num=n, den=d, name=name)


def _matrix(name, a, shape):
    a = v.real_array(name, a)
    a = a.reshape(shape) if a.size == math.prod(shape) and a.ndim <= 2 else a
    if a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
    if np.any((a != 0) & ((np.abs(a) < v.MAG_MIN) | (np.abs(a) > v.MAG_MAX))):
        raise ValueError(
            f"{name} entries must be 0 or of magnitude in [{v.MAG_MIN:g}, {v.MAG_MAX:g}]"
        )
    return a


def admittance_ss(A, B, C, D=0.0, name: str = "") -> Device:
    """A device in state space: ``dx/dt = A x + B F``, ``v = C x + D F``.

    Parameters
    ----------
    A : array (n, n) of float, 1 <= n <= 50
        State matrix.
    B : array (n,) or (n, 1) of float
        Force input.
    C : array (n,) or (1, n) of float
        Velocity output.
    D : float or array (1, 1), optional
        Feedthrough (0 for every device with mass at the handle; the true
        sampled-data loop requires 0).
    name : str
        A label.
    """
    A = v.real_array("A", A)
    if A.ndim == 0:
        A = A.reshape(1, 1)
    if A.ndim != 2 or A.shape[0] != A.shape[1] or not 1 <= A.shape[0] <= 50:
        raise ValueError(f"A must be a square matrix of size 1 to 50, got shape {A.shape}")
    n = A.shape[0]
    A = _matrix("A", A, (n, n))
    return Device(
        "ss",
        A=A,
        B=_matrix("B", B, (n, 1)),
        C=_matrix("C", C, (1, n)),
        D=_matrix("D", D, (1, 1)),
        name=name,
    )


def admittance_frd(f_hz, Y, name: str = "") -> Device:
    """A device given by measured frequency-response data.

    Parameters
    ----------
    f_hz : array of float, strictly increasing, each in [1e-20, 1e20] Hz, at least 2 points
        Measured frequencies (Hz).
    Y : array of complex, same length, finite, nonzero
        Admittance (velocity per force, m/s per N) at ``f_hz``.
    name : str
        A label.
    """
    f = v.real_array("f_hz", f_hz).reshape(-1)
    Y = v.complex_array("Y", Y).reshape(-1)
    if f.size < 2:
        raise ValueError(f"f_hz must contain at least 2 frequencies, got {f.size}")
    if Y.shape != f.shape:
        raise ValueError(f"Y must have one value per frequency: {Y.size} values, {f.size} Hz")
    if np.any(f < v.MAG_MIN) or np.any(f > v.MAG_MAX) or np.any(np.diff(f) <= 0):
        raise ValueError(
            f"f_hz must be strictly increasing frequencies in [{v.MAG_MIN:g}, {v.MAG_MAX:g}] Hz"
        )
    if np.any(Y == 0):
        raise ValueError("Y must be nonzero at every frequency (Z_dI = 1/Y)")
    return Device("frd", f_hz=f, Y=Y, name=name)


def benchmark_device(m: float, b: float) -> Device:
    """The paper's device (3) as a transfer function, ``Y(s) = 1/(m s + b)``.

    ``m`` : float in [1e-20, 1e20] kg; ``b`` : float, 0 or in [1e-20, 1e20] N s/m.
    """
    m = v.positive("m", m, "kg")
    b = v.nonnegative("b", b, "N s/m")
    return admittance_tf([1.0], [m, b], name=f"benchmark m={m:g}, b={b:g}")


def two_mass_device(
    m_1: float, b_1: float, m_2: float, b_2: float, k_t: float, b_t: float
) -> Device:
    """Two masses joined by a transmission (a cable's stiffness and damping), gripped at mass 1.

    The operator, the actuator and the encoder act on mass ``m_1`` (damping
    ``b_1`` to ground); a second mass ``m_2`` (damping ``b_2``) hangs on it
    through the transmission ``k_t`` (N/m), ``b_t`` (N s/m)::

        m_1 dv_1/dt = F - b_1 v_1 - k_t d - b_t (v_1 - v_2)
        m_2 dv_2/dt =   - b_2 v_2 + k_t d + b_t (v_1 - v_2),   dd/dt = v_1 - v_2

    State ``[v_1, v_2, d]`` (``d`` the transmission's stretch), output ``v_1``.
    Below the resonance ``sqrt(k_t (m_1 + m_2)/(m_1 m_2))`` it is the rigid
    device ``m = m_1 + m_2``, ``b = b_1 + b_2``; far above it mass 2 is
    decoupled and the handle feels ``m_1`` and ``b_1 + b_t``.

    ``m_1, m_2, k_t`` : float in [1e-20, 1e20]; ``b_1, b_2, b_t`` : float, 0 or in [1e-20, 1e20].
    """
    m_1, m_2 = v.positive("m_1", m_1, "kg"), v.positive("m_2", m_2, "kg")
    b_1, b_2 = v.nonnegative("b_1", b_1, "N s/m"), v.nonnegative("b_2", b_2, "N s/m")
    k_t, b_t = v.positive("k_t", k_t, "N/m"), v.nonnegative("b_t", b_t, "N s/m")
    A = [
        [-(b_1 + b_t) / m_1, b_t / m_1, -k_t / m_1],
        [b_t / m_2, -(b_2 + b_t) / m_2, k_t / m_2],
        [1.0, -1.0, 0.0],
    ]
    try:
        return admittance_ss(A, [1.0 / m_1, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0, name="two-mass")
    except ValueError:
        raise ValueError(
            "two_mass_device: the ratios k_t/m_1, k_t/m_2, b/m_1, b/m_2 and 1/m_1 must each be 0 "
            f"or of magnitude in [{v.MAG_MIN:g}, {v.MAG_MAX:g}], got m_1 = {m_1:g} kg, "
            f"m_2 = {m_2:g} kg, k_t = {k_t:g} N/m (the scales are too far apart)"
        ) from None


# ------------------------------------------------------------- conversions


def as_device(obj: Any, name: str = "", port: int | None = None) -> Device:
    """A :class:`Device` from a Device, a python-control ``TransferFunction``, ``StateSpace``
    (continuous time, SISO) or ``FrequencyResponseData`` (``control.frd``, SISO), a scikit-rf
    ``Network``, or a dict of the CLI's JSON form.

    The dict forms: ``{"admittance": {"num": [...], "den": [...]}}``,
    ``{"state_space": {"A": ..., "B": ..., "C": ..., "D": ...}}`` (``D``
    optional) and ``{"frd": {"f_hz": [...], "re": [...], "im": [...]}}``.
    (The CLI's ``{"frd": "PATH.csv"}`` is read by the CLI.)

    Parameters
    ----------
    obj : Device, control.LTI, skrf.Network or dict
        The device: its admittance ``Y = v/F`` (m/s per N).  A python-control FRD is measured
        data at its frequencies ``omega`` (rad/s); a scikit-rf network is measured data at its
        frequencies ``f`` (Hz), with the force as the voltage and the velocity as the current
        (the impedance analogy), so ``Y`` is the network's admittance parameter of ``port``.
    name : str
        A label (default: the network's name for a scikit-rf network).
    port : int in [0, nports - 1], optional
        The port of a scikit-rf network (``Y = y[:, port, port]``: the driving-point
        admittance with no force at the other ports); may be omitted for a one-port.

    Returns
    -------
    Device

    Raises
    ------
    ValueError
        A model that is not continuous-time SISO, a multi-port network without ``port``, a
        port out of range, data outside :func:`admittance_frd`'s domain.
    ParameterTypeError
        Any other object (or ``port`` given for something that is not a network).
    """
    mod = (type(obj).__module__ or "").split(".")[0]
    if mod == "skrf":
        return _from_network(obj, name, port)
    if port is not None:
        raise v.ParameterTypeError(f"port applies to a scikit-rf Network only, got port={port!r}")
    if isinstance(obj, Device):
        return obj
    if isinstance(obj, dict):
        return _from_dict(obj, name)
    if mod == "control":
        return _from_control(obj, name)
    raise v.ParameterTypeError(
        "device must be a twoport.general.Device, a python-control TransferFunction, "
        f"StateSpace or FRD, a scikit-rf Network, or a dict, got {type(obj).__name__}"
    )


def _from_network(net, name, port):
    """A measured device from a scikit-rf ``Network``: ``Y = y[:, port, port]`` at ``f`` (Hz)."""
    from .._optional import require

    skrf = require("skrf", "twoport.general", None)
    if not isinstance(net, skrf.Network):
        raise v.ParameterTypeError(
            f"a scikit-rf device must be a skrf.Network, got {type(net).__name__}"
        )
    n = net.nports
    if port is None:
        if n != 1:
            raise ValueError(f"the network has {n} ports: name the device's port (port=0..{n - 1})")
        port = 0
    port = v.integer("port", port, 0, n - 1)
    return admittance_frd(
        np.asarray(net.f, dtype=float), net.y[:, port, port], name=name or (net.name or "")
    )


def _from_control(sys, name):
    from .._optional import require

    control = require("control", "twoport.general", "control")
    dt = getattr(sys, "dt", 0)
    if dt not in (0, None):
        raise ValueError(f"the device must be a continuous-time model (dt = 0), got dt = {dt}")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(
            f"the device must be SISO (force in, velocity out), got {sys.ninputs} inputs "
            f"and {sys.noutputs} outputs"
        )
    if isinstance(sys, control.StateSpace):
        A, B, C, D = control.ssdata(sys)
        return admittance_ss(A, B, C, D, name=name)
    if isinstance(sys, control.FrequencyResponseData):  # measured data at omega (rad/s)
        data = sys.frdata if hasattr(sys, "frdata") else sys.fresp  # renamed in 0.10.1
        return admittance_frd(np.asarray(sys.omega) / (2.0 * math.pi), data[0, 0, :], name=name)
    if not isinstance(sys, control.TransferFunction):
        raise v.ParameterTypeError(
            "a python-control device must be a TransferFunction, StateSpace or "
            f"FrequencyResponseData, got {type(sys).__name__}"
        )
    num, den = control.tfdata(sys)
    return admittance_tf(np.ravel(num[0][0]), np.ravel(den[0][0]), name=name)


def _field(spec, key, where):
    if not isinstance(spec, dict) or key not in spec:
        raise ValueError(f"{where}.{key} is missing")
    return spec[key]


def _from_dict(d, name):
    keys = [k for k in ("admittance", "state_space", "frd") if k in d]
    if len(keys) != 1:
        raise ValueError(
            "device: exactly one of 'admittance', 'state_space', 'frd' must be given, "
            f"got keys {sorted(d)}"
        )
    key = keys[0]
    spec = d[key]
    try:
        if key == "admittance":
            return admittance_tf(
                _field(spec, "num", key), _field(spec, "den", key), name=name or "admittance"
            )
        if key == "state_space":
            D = spec.get("D", 0.0) if isinstance(spec, dict) else 0.0
            return admittance_ss(
                _field(spec, "A", key),
                _field(spec, "B", key),
                _field(spec, "C", key),
                D,
                name=name or "state space",
            )
        f = np.asarray(_field(spec, "f_hz", key), dtype=float)
        Y = np.asarray(_field(spec, "re", key), dtype=float) + 1j * np.asarray(
            _field(spec, "im", key), dtype=float
        )
        return admittance_frd(f, Y, name=name or "frd")
    except (TypeError, ValueError) as e:
        msg = str(e)
        raise type(e)(msg if msg.startswith(key) else f"{key}: {msg}") from None


#: Largest device or data file read (bytes): 64 MiB, about a million CSV lines.
MAX_FILE_BYTES = 64 * 2**20
#: Deepest nesting of a device JSON file (the forms need 3 levels).
MAX_JSON_DEPTH = 16
#: Longest number literal in a device JSON file (a double needs at most about 25 characters).
MAX_JSON_DIGITS = 100


def _read_text(path, what: str, max_bytes: int = MAX_FILE_BYTES) -> str:
    """The UTF-8 text of the *regular* file ``path`` of at most ``max_bytes`` bytes.

    Never blocks and never reads without bound: a FIFO, a device (``/dev/zero``), a
    directory or a socket is refused from its ``stat`` before it is opened (and the file is
    opened non-blocking and checked again, in case it was swapped in between).  ValueError
    naming ``what`` (the flag or the file field) otherwise.
    """
    if str(path).strip() == "":
        raise ValueError(f"{what}: empty path (give the path of a file)")
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError as e:
        raise ValueError(f"{what} {str(path)!r} cannot be read: {e.strerror}") from None
    kinds = [
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ]
    for test, kind in kinds:
        if test(st.st_mode):
            raise ValueError(f"{what} {str(path)!r} is {kind}, not a regular file")
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{what} {str(path)!r} is not a regular file")
    if st.st_size > max_bytes:
        raise ValueError(
            f"{what} {str(path)!r} has {st.st_size} bytes, more than the limit of {max_bytes}"
        )
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise ValueError(f"{what} {str(path)!r} cannot be read: {e.strerror}") from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
            raise ValueError(f"{what} {str(path)!r} is not a regular file")
        data = f.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise ValueError(f"{what} {str(path)!r} is larger than the limit of {max_bytes} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ValueError(
            f"{what} {str(path)!r} is not UTF-8 text (byte 0x{data[e.start]:02x} at offset "
            f"{e.start})"
        ) from None


class _Number(str):
    """A JSON number literal, kept as text until its field is known."""


def _json_too_deep(text: str, limit: int):
    """``(offset, field)`` where ``text`` nests deeper than ``limit`` brackets (None if it never
    does); ``field`` is the path there (``admittance.num[0][0]``), read without parsing."""
    stack: list[list[Any]] = []  # per open bracket: [kind, key or index]
    depth, in_str, esc, start, last = 0, False, False, 0, None
    for i, ch in enumerate(text):
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str, last = False, text[start + 1 : i]
        elif ch == '"':
            in_str, start = True, i
        elif ch == ":" and stack and stack[-1][0] == "{":
            stack[-1][1] = last
        elif ch == "," and stack and stack[-1][0] == "[":
            stack[-1][1] += 1
        elif ch in "[{":
            depth += 1
            if depth > limit:
                field = ""
                for kind, key in stack:
                    if kind == "{":
                        field += f".{key}" if field else str(key)
                    else:
                        field += f"[{key}]"
                return i, field or "(top level)"
            stack.append([ch, 0 if ch == "[" else None])
        elif ch in "]}":
            depth -= 1
            if stack:
                stack.pop()
    return None


def _no_duplicates(pairs):
    out = {}
    for k, val in pairs:
        if k in out:
            raise ValueError(f"the key {k!r} is given twice (JSON would silently use the last)")
        out[k] = val
    return out


def _numbers(x, where):
    """Replace every number literal in the parsed JSON ``x`` by a float, naming the field of a
    literal longer than :data:`MAX_JSON_DIGITS`."""
    if isinstance(x, dict):
        return {k: _numbers(val, f"{where}.{k}" if where else k) for k, val in x.items()}
    if isinstance(x, list):
        return [_numbers(val, f"{where}[{i}]") for i, val in enumerate(x)]
    if isinstance(x, _Number):
        if len(x) > MAX_JSON_DIGITS:
            raise ValueError(
                f"{where}: a number of {len(x)} characters, more than {MAX_JSON_DIGITS} "
                "(a coefficient is a double: at most 17 significant digits matter)"
            )
        return float(x)
    return x


def read_device_json(path: str | Path, what: str = "device file") -> Device:
    """A device from a JSON file: one of the forms of :func:`as_device`, or
    ``{"frd": "PATH.csv"}`` (the CSV path relative to the JSON file, :func:`read_frd_csv`).

    The file must be a regular file of at most :data:`MAX_FILE_BYTES` bytes, nested at most
    :data:`MAX_JSON_DEPTH` deep, with number literals of at most :data:`MAX_JSON_DIGITS`
    characters and no key given twice; each error is a ValueError naming ``what`` (the CLI
    passes ``--device FILE``) and, where there is one, the field.
    """
    path = Path(path) if str(path).strip() else path
    text = _read_text(path, what)
    where = f"{what} {str(path)!r}"
    deep = _json_too_deep(text, MAX_JSON_DEPTH)
    if deep is not None:
        offset, field = deep
        line = text.count("\n", 0, offset) + 1
        raise ValueError(
            f"{where}: {field[:200]}: nested deeper than {MAX_JSON_DEPTH} levels (line {line}, "
            f"character {offset + 1}); a device needs 3"
        )
    try:
        raw = json.loads(
            text,
            object_pairs_hook=_no_duplicates,
            parse_int=_Number,
            parse_float=_Number,
            parse_constant=lambda c: (_ for _ in ()).throw(
                ValueError(f"{c} is not a number a device can have")
            ),
        )
        spec = _numbers(raw, "")
    except json.JSONDecodeError as e:
        raise ValueError(f"{where}: not valid JSON: {str(e).splitlines()[0]}") from None
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None
    if not isinstance(spec, dict):
        raise ValueError(f"{where}: the JSON must be an object with one of admittance, "
                         "state_space, frd")
    try:
        if "frd" in spec and len(spec) == 1:
            if not isinstance(spec["frd"], str) or not spec["frd"].strip():
                raise ValueError("frd must be the path of a CSV file (f_hz, re, im)")
            return read_frd_csv(Path(path).parent / spec["frd"])
        return as_device(spec, name=Path(path).stem)
    except ValueError as e:  # ParameterTypeError is a ValueError too
        raise ValueError(f"{where}: {str(e).splitlines()[0]}") from None


def read_frd_csv(path: str | Path, name: str = "") -> Device:
    """Read measured data from a CSV file: columns frequency (Hz), Re Y, Im Y (m/s per N).

    A first line that is not numeric is a header and is skipped; lines
    starting with ``#`` are comments.  Errors name the file and the line.
    The file must be a regular UTF-8 file of at most :data:`MAX_FILE_BYTES` bytes (a FIFO or
    a device such as ``/dev/zero`` is refused before it is read).
    """
    text = _read_text(path, "frd file")
    path = Path(path)
    rows = []
    header_allowed = True
    for i, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not row or row[0].lstrip().startswith("#"):
            continue
        try:
            vals = [float(c) for c in row]
        except ValueError:
            if header_allowed:  # the first non-comment line may be a header
                header_allowed = False
                continue
            raise ValueError(f"frd file {path.name!r} line {i}: not three numbers: {row}") from None
        if len(vals) != 3:
            raise ValueError(
                f"frd file {path.name!r} line {i}: expected 3 columns (f_hz, re, im), "
                f"got {len(vals)}"
            )
        header_allowed = False
        rows.append(vals)
    if len(rows) < 2:
        raise ValueError(f"frd file {path.name!r}: at least 2 data lines are needed")
    a = np.array(rows)
    try:
        return admittance_frd(a[:, 0], a[:, 1] + 1j * a[:, 2], name=name or path.stem)
    except ValueError as e:
        raise ValueError(f"frd file {path.name!r}: {e}") from None


def write_frd_csv(path: str | Path, f_hz, Y, header: str = "") -> Path:
    """Write ``f_hz, Re Y, Im Y`` as CSV (17 significant digits: read back exactly)."""
    dev = admittance_frd(f_hz, Y)
    path = Path(path)
    lines = [f"# {ln}" for ln in header.splitlines()] + ["f_hz,re,im"]
    lines += [f"{f:.17g},{y.real:.17g},{y.imag:.17g}" for f, y in zip(*_frd(dev))]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def state_space(device: Device):
    """``(A, B, C, D)`` of a rational device (a transfer function in controllable canonical form).

    Raises ValueError for measured data, which has no state space.
    """
    if device.kind == "ss":
        return _ss(device)
    if device.kind != "tf":
        raise ValueError(f"device {device.name!r}: measured data (frd) has no state space")
    tnum, tden = _tf(device)
    den = tden / tden[0]
    num = np.zeros(len(den))
    num[len(den) - len(tnum) :] = tnum / tden[0]
    n = len(den) - 1
    D = np.array([[num[0]]])
    if n == 0:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), D
    rest = num[1:] - num[0] * den[1:]  # strictly proper part, descending
    A = np.zeros((n, n))
    A[0, :] = -den[1:]
    A[1:, :-1] = np.eye(n - 1)
    B = np.zeros((n, 1))
    B[0, 0] = 1.0
    C = rest.reshape(1, n)
    return A, B, C, D


# --------------------------------------------------------- frequency maps


def warped_frequency(w, T: float) -> np.ndarray:
    """Tustin's frequency map: ``Omega = (2/T) tan(w T/2)`` (rad/s) for ``w`` in (0, pi/T)."""
    T = v.positive("T", T, "s")
    return (2.0 / T) * np.tan(0.5 * v.frequencies(w, T) * T)


def unwarped_frequency(Omega, T: float) -> np.ndarray:
    """The inverse map, ``w = (2/T) arctan(Omega T/2)``: where a continuous frequency lands."""
    T = v.positive("T", T, "s")
    Om = v.real_array("Omega", Omega)
    if np.any(Om <= 0):
        raise ValueError("Omega must contain positive angular frequencies (rad/s)")
    return (2.0 / T) * np.arctan(0.5 * Om * T)


# --------------------------------------------------------------- evaluation


def _resolvent(device, s):
    """``(s I - A)^-1 B`` for each ``s`` (shape (N, n))."""
    A, B = device.A, device.B[:, 0]
    n = A.shape[0]
    M = s[:, None, None] * np.eye(n) - A
    return np.linalg.solve(M, np.broadcast_to(B, (len(s), n))[..., None])[..., 0]


def _rational(device, s, what):
    """``Y(s)`` (``what='Y'``), ``Z(s)`` or their derivatives ``dY/ds``, ``dZ/ds``."""
    s = np.asarray(s, dtype=complex).reshape(-1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if device.kind == "tf":
            n, d = np.polyval(device.num, s), np.polyval(device.den, s)
            if what == "Y":
                return n / d
            if what == "Z":
                return d / n
            dn, dd = np.polyval(np.polyder(device.num), s), np.polyval(np.polyder(device.den), s)
            if what == "dY":
                return (dn * d - n * dd) / (d * d)
            return (dd * n - d * dn) / (n * n)
        x = _resolvent(device, s)
        Y = x @ device.C[0] + device.D[0, 0]
        if what == "Y":
            return Y
        if what == "Z":
            return 1.0 / Y
        # dY/ds = -C (sI - A)^-2 B
        n = device.A.shape[0]
        M = s[:, None, None] * np.eye(n) - device.A
        dY = -(np.linalg.solve(M, x[..., None])[..., 0] @ device.C[0])
        return dY if what == "dY" else -dY / (Y * Y)


def _finite(what, x, device):
    if not np.all(np.isfinite(x)):
        raise ValueError(
            f"{what} of device {device.name!r} is not finite at some frequency "
            "(a pole of Y or of 1/Y on the frequency axis)"
        )
    return x


def Y_continuous(device: Device, s) -> np.ndarray:
    """The continuous admittance ``Y(s)`` (m/s per N) of a rational device at complex ``s``."""
    device = as_device(device)
    if not device.rational:
        raise ValueError("Y_continuous needs a rational device (tf or ss), got measured data")
    return _finite("Y(s)", _rational(device, v.complex_array("s", s), "Y"), device)


def Z_continuous(device: Device, s) -> np.ndarray:
    """The continuous impedance ``Z(s) = 1/Y(s)`` (N s/m) of a rational device."""
    device = as_device(device)
    if not device.rational:
        raise ValueError("Z_continuous needs a rational device (tf or ss), got measured data")
    return _finite("Z(s)", _rational(device, v.complex_array("s", s), "Z"), device)


def _u_nodes(device, T):
    """``u = cos(w T/2)`` of the measured frequencies under Tustin's map, increasing (the
    formula :func:`twoport.general.design.design_grid` uses for rational devices too)."""
    u = 1.0 / np.sqrt(1.0 + (math.pi * device.f_hz * T) ** 2)
    return u[::-1], (1.0 / device.Y[::-1])


def frd_re_Z(device: Device, u, T: float) -> np.ndarray:
    """``Re Z_dI`` of measured data at points ``u = cos(w T/2)`` of the measured band: the
    measured value at a measured point, and between two neighbouring points the *smaller* of
    their two values.

    This is the margin that covers the gaps (no interpolation is trusted): the design
    (:func:`twoport.general.design.design_impedance`) and the check depend on the device only
    through ``Re Z_dI``, and decrease with it, so a coupling designed with this lower envelope
    holds for every device whose ``Re Z_dI`` between two measured points is not below the
    smaller of the two -- in particular for every device whose ``Re Z_dI`` is monotone between
    neighbouring samples (the benchmark device, a damper, any device sampled finely enough to
    resolve its resonances).  The phase loss and ``tan(w T/2)`` are known at every frequency
    and are evaluated on a dense grid (not at the measured points only), so the design from 3
    samples of the benchmark is the design of the benchmark (tests/test_frd_gaps.py).  Where
    ``Re Z_dI`` dips between samples (an unresolved resonance) nothing measured can bound it:
    measure more densely there.  Outside the measured band nothing is known: the design holds
    on the band (:func:`frd_band`), which the CLI reports.
    """
    u = np.atleast_1d(np.asarray(u, dtype=float))
    un, Zn = _u_nodes(device, T)
    rho = Zn.real
    lo, hi = un[0], un[-1]
    if np.any(u < lo * (1 - 1e-12)) or np.any(u > hi * (1 + 1e-12)):
        raise ValueError(
            f"u must lie in the measured band of device {device.name!r} ({_frd(device)[0][0]:.6g} "
            f"to {_frd(device)[0][-1]:.6g} Hz)"
        )
    uc = np.clip(u, lo, hi)
    j = np.clip(np.searchsorted(un, uc, side="right") - 1, 0, len(un) - 2)  # interval [j, j+1]
    out = np.minimum(rho[j], rho[j + 1])
    at_node = np.isclose(uc, un[j], rtol=1e-13, atol=0.0)
    out[at_node] = rho[j][at_node]
    at_next = np.isclose(uc, un[j + 1], rtol=1e-13, atol=0.0)
    out[at_next] = rho[j + 1][at_next]
    return out


def frd_design_u(device: Device, T: float, n: int) -> np.ndarray:
    """The design grid of measured data: ``n`` points uniform in ``u`` over the measured band,
    plus the measured points and their neighbours at 1e-9 relative (where :func:`frd_re_Z`
    steps), increasing."""
    un, _ = _u_nodes(device, T)
    lo, hi = un[0], un[-1]
    near = np.concatenate([un * (1 - 1e-9), un, un * (1 + 1e-9)])
    u = np.concatenate([np.linspace(lo, hi, max(int(n), 2)), near])
    u = np.unique(u[(u >= lo) & (u <= hi) & (u < 1.0)])
    return u


def _frd_interp(device, w, T):
    """Measured ``Y`` at the unit-circle frequencies ``w``: ``1/Z`` with ``Re Z`` from
    :func:`frd_re_Z` (the lower envelope) and ``Im Z`` linear in log(Omega) between points."""
    Om = (2.0 / T) * np.tan(0.5 * w * T)
    lo, hi = 2 * math.pi * device.f_hz[0], 2 * math.pi * device.f_hz[-1]
    if np.any(Om < lo * (1 - 1e-9)) or np.any(Om > hi * (1 + 1e-9)):
        raise ValueError(
            f"w must lie in the measured band of device {device.name!r}: the data cover "
            f"{device.f_hz[0]:.6g} to {device.f_hz[-1]:.6g} Hz, i.e. w in "
            f"[{unwarped_frequency([lo], T)[0]:.6g}, {unwarped_frequency([hi], T)[0]:.6g}] rad/s "
            "under Tustin's map"
        )
    Om = np.clip(Om, lo, hi)
    u = 1.0 / np.sqrt(1.0 + (0.5 * Om * T) ** 2)
    lx = np.log(2 * math.pi * device.f_hz)
    im = np.interp(np.log(Om), lx, (1.0 / device.Y).imag)
    return 1.0 / (frd_re_Z(device, u, T) + 1j * im)


def Y_dI(device: Device, w, T: float) -> np.ndarray:
    """The device under Tustin's rule, eq. (4) generalised, on the unit circle.

    ``Y_dI(exp(j w T)) = Y(j Omega)``, ``Omega = (2/T) tan(w T/2)``.

    Parameters
    ----------
    device : Device (or anything :func:`as_device` accepts)
    w : array of float in (0, pi/T) rad/s
        For measured data: inside the measured band (mapped by Tustin's rule).
    T : float in [1e-20, 1e20]
        Sample period (s).
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    w = v.frequencies(w, T)
    if device.kind == "frd":
        return _frd_interp(device, w, T)
    return _finite("Y_dI", _rational(device, 1j * warped_frequency(w, T), "Y"), device)


def Z_dI(device: Device, w, T: float) -> np.ndarray:
    """The open-loop device impedance, eq. (6) generalised: ``1/Y_dI`` on the unit circle.

    For a transfer function it is computed as ``den/num`` (no rounding from a
    reciprocal: the benchmark's real part is exactly ``b``).
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    w = v.frequencies(w, T)
    if device.kind == "frd":
        return 1.0 / _frd_interp(device, w, T)
    return _finite("Z_dI", _rational(device, 1j * warped_frequency(w, T), "Z"), device)


def re_Z_dI(device: Device, w, T: float) -> np.ndarray:
    """``Re Z_dI`` on the grid ``w``: the display's physical damping (first condition of (10))."""
    return Z_dI(device, w, T).real


def resonances(device: Device) -> np.ndarray:
    """``(Omega, zeta)`` rows of the complex poles and zeros of ``Y(s)`` (upper half plane).

    Used to place grid points where ``Re Z_dI`` varies fast.  Empty for
    measured data and for devices with real poles and zeros only.
    """
    device = as_device(device)
    if device.kind == "frd":
        return np.zeros((0, 2))
    if device.kind == "tf":
        roots = np.concatenate([np.roots(r) for r in _tf(device)])
    else:
        A, B, C, D = _ss(device)
        # SISO: C (sI - A)^-1 B = (det(sI - A + B C) - det(sI - A))/det(sI - A)
        den = np.poly(A)
        num = np.poly(A - B @ C) - den + D[0, 0] * den
        nz = np.flatnonzero(np.abs(num) > 1e-12 * np.max(np.abs(num)))
        zeros = np.roots(num[nz[0] :]) if nz.size else np.zeros(0)
        roots = np.concatenate([np.linalg.eigvals(A), zeros])
    roots = roots[(roots.imag > 0) & np.isfinite(roots)]
    mag = np.abs(roots)
    return np.column_stack([mag, -roots.real / mag]) if roots.size else np.zeros((0, 2))


# ------------------------------------------------------------ is it a device at all?

#: Relative distance from the imaginary axis (and from s = 0) below which a pole counts as on it:
#: ``|Re p| <= _AXIS_TOL * scale``, ``scale`` the largest pole magnitude (rounding of the roots
#: and eigenvalues is about ``1e-16 * scale``; a double root spreads to ``1e-8 * scale``).
_AXIS_TOL = 1e-9


def poles(device: Device) -> np.ndarray:
    """The poles of a rational device: the roots of the denominator (tf), the eigenvalues of
    ``A`` (ss, every mode, observable or not).  Empty for measured data (no model)."""
    device = as_device(device)
    if device.kind == "tf":
        den = _tf(device)[1]
        return np.roots(den) if len(den) > 1 else np.zeros(0, complex)
    if device.kind == "ss":
        return np.linalg.eigvals(_ss(device)[0])
    return np.zeros(0, complex)


def instability(device: Device) -> str:
    """Why ``device`` is not a stable device ("" when it is).

    Allowed: every pole in the open left half plane, plus at most one *simple* pole at
    ``s = 0`` (a free mass: the velocity under a constant force is bounded, the position is
    not, which the coupling's spring handles).  Refused: a pole with ``Re p > 0``, a pole on
    the imaginary axis away from 0 (an undamped resonance) and a repeated pole at 0 (the
    velocity grows without bound).  "On the axis" means ``|Re p| <= 1e-9 * max|p|``.
    Llewellyn's criterion (1) presupposes a two-port without such poles: the design and the
    check of an unstable device would call an unstable loop stable.  Measured data has no
    poles to check (its band is reported instead, :func:`frd_band`).
    """
    p = poles(device)
    if p.size == 0:
        return ""
    scale = float(np.max(np.abs(p)))
    tol = _AXIS_TOL * scale
    at_zero = np.abs(p) <= tol
    bad = ""
    if np.count_nonzero(at_zero) > 1:
        bad = f"a repeated pole at s = 0 ({np.count_nonzero(at_zero)} of them)"
    else:
        rest = p[~at_zero]
        worst = rest[np.argmax(rest.real)] if rest.size else None
        if worst is not None and worst.real > -tol:
            where = "on the imaginary axis" if worst.real <= tol else "in the right half plane"
            bad = f"a pole {where} at s = {worst.real:.6g}{worst.imag:+.6g}j rad/s"
    if not bad:
        return ""
    return (
        f"the device itself is unstable ({bad}); a stable device has its poles in "
        "the open left half plane, or one simple pole at s = 0 (a free mass)"
    )


def frd_band(device: Device, T: float) -> tuple:
    """``(f_lo, f_hi, f_nyquist)`` in Hz: the part of ``(0, 1/(2T))`` of the unit circle that the
    measured data of ``device`` cover (its lowest and highest frequencies mapped by Tustin's
    rule), and the Nyquist frequency."""
    device = as_device(device)
    T = v.positive("T", T, "s")
    if device.kind != "frd":
        raise ValueError(f"frd_band needs measured data, got a {device.kind} device")
    lo, hi = unwarped_frequency(2 * math.pi * _frd(device)[0][[0, -1]], T) / (2 * math.pi)
    return float(lo), float(hi), 0.5 / T


def check_device(device: Device, T: float) -> str:
    """Checks before a design or a check for ``device`` at the sample period ``T``.

    Returns the reason why the device is unstable (:func:`instability`, "" if it is not).
    Raises ValueError naming the field when the device cannot be evaluated at ``T``: a
    model whose response overflows or is singular on the unit circle, measured data whose
    frequencies are too low for ``T`` to tell apart from 0 Hz (``f T`` below about 1e-8) or
    from each other.
    """
    device = as_device(device)
    T = v.positive("T", T, "s")
    if device.kind == "frd":
        f_hz = _frd(device)[0]
        w = unwarped_frequency(2 * math.pi * f_hz, T)
        u = np.cos(0.5 * w * T)
        if np.any(u >= 1.0) or np.any(np.diff(u) >= 0):
            i = int(np.argmax((u >= 1.0) | np.append(np.diff(u) >= 0, False)))
            raise ValueError(
                f"frd f_hz: the measured frequency {f_hz[i]:.6g} Hz is indistinguishable "
                f"from 0 Hz or from its neighbour at T = {T:g} s (f T = {f_hz[i] * T:.3g});"
                " measure at f T above 1e-8"
            )
        return ""
    why = instability(device)
    if why:
        return why
    # the response must be finite on the axis: sample it (a log grid up to far above 1/T)
    Om = np.geomspace(1e-7 / T, 1e9 / T, 97)
    with np.errstate(all="ignore"):
        try:
            Y = _rational(device, 1j * Om, "Y")
            Z = _rational(device, 1j * Om, "Z")
        except np.linalg.LinAlgError:
            Y = Z = np.array([np.nan])
    if np.all(Y == 0):
        field = "num" if device.kind == "tf" else "C and D"
        raise ValueError(
            f"device {device.name or device.kind!r}: its admittance is 0 at every frequency "
            f"(no force moves the handle): check {field}"
        )
    if not (np.all(np.isfinite(Y)) and np.all(np.isfinite(Z))):
        field = "den" if device.kind == "tf" else "A"
        raise ValueError(
            f"device {device.name or device.kind!r}: its admittance over- or underflows on the "
            f"frequency axis at T = {T:g} s (the {field} coefficients' scales are too far apart "
            "for double precision)"
        )
    return ""
