"""The atlas's parameters: the axes of the grid, its chunks, and the hash that names them."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass

import numpy as np

from .. import _validate as check
from ..sampled import DEFAULT_FAMILY, TerminationFamily

__all__ = [
    "FORMAT",
    "DISPLAYS",
    "MAX_CELLS",
    "AtlasSpec",
    "impedance_atlas",
    "admittance_atlas",
    "axis_values",
    "check_grid_size",
]

#: Version of the cell computation and of the store layout; part of the hash, so that a store
#: made by an older meaning of a cell is never mixed with a newer one.
FORMAT = 1

#: The two displays and the coupling plane each maps.
DISPLAYS = ("impedance", "admittance")

#: Largest number of cells of one atlas (at ~0.1 s a cell, 10**7 cells are ~12 core-days).
MAX_CELLS = 10**7

# Axis name -> (check, unit); the check is the library's domain check for that parameter, but
# b_c > 0 (with velocity sensing the coupling needs its damper; see axis_values).
_CHECKS = {**check.PARAMETERS, "b_c": (check.positive, "N s/m")}

#: Axes of each display, in the order of the atlas's array dimensions: device parameters, the
#: termination family (an index into ``families``), the delay, then the coupling plane.
AXES = {
    "impedance": ("m", "b", "T", "family", "delay", "k_c", "b_c"),
    "admittance": ("m", "b", "T", "K_p", "K_i", "family", "delay", "m_c", "b_c"),
}


def check_grid_size(lengths) -> int:
    """The number of cells of a grid with axes of ``lengths`` values; ValueError if it exceeds
    :data:`MAX_CELLS` (checked from the lengths alone, before any axis is built)."""
    n = math.prod(int(k) for k in lengths)
    if n > MAX_CELLS:
        raise ValueError(
            f"the grid has {n:.3g} cells ({' x '.join(str(int(k)) for k in lengths)}); "
            f"at most {MAX_CELLS} are allowed"
        )
    return n


def _fast_axis(seq, fn, label, unit):
    """A long axis of plain numbers checked in O(1) calls of ``fn`` (None: use the loop).

    Each domain is ``{0 or inf, where allowed} U [MAG_MIN, MAG_MAX]``, so a value outside it
    makes one of these fail: the smallest, the largest, the smallest positive, the largest
    finite value, or a NaN.  ``fn`` is then called on that value, with its index in the label.
    """
    if seq.size < 64 or not {type(x) for x in seq} <= {float, int, np.float64}:
        return None
    a = seq.astype(float)
    idx = [int(np.argmin(a)), int(np.argmax(a))]
    pos, fin = np.flatnonzero(a > 0), np.flatnonzero(np.isfinite(a))
    if pos.size:
        idx.append(int(pos[np.argmin(a[pos])]))
    if fin.size:
        idx.append(int(fin[np.argmax(a[fin])]))
    idx += [int(i) for i in np.flatnonzero(np.isnan(a))[:1]]
    for i in idx:
        fn(f"{label}[{i}]", seq[i], unit)  # raises, naming the index, if it is outside
    return a.tolist()


def axis_values(name, values, sensing="velocity", label=None):
    """``values`` (a number or a sequence of numbers) as a tuple of distinct floats in the domain
    of the axis ``name``; errors name ``label`` (default ``name``), with the index of a bad
    value."""
    label = name if label is None else label
    seq = np.atleast_1d(np.asarray(values, dtype=object))
    if seq.ndim != 1 or seq.size == 0:
        raise ValueError(f"{label} must be a number or a non-empty 1-d sequence of numbers")
    fn, unit = _CHECKS[name]
    if name == "b_c" and sensing == "position":
        fn = check.nonnegative
    fast = _fast_axis(seq, fn, label, unit)
    if fast is not None:
        out = fast
    else:
        out = []
        for i, x in enumerate(seq):
            out.append(fn(label if seq.size == 1 else f"{label}[{i}]", x, unit))
    if len(set(out)) != len(out):
        raise ValueError(f"{label} must not repeat a value, got {tuple(out)}")
    return tuple(out)


@dataclass(frozen=True)
class AtlasSpec:
    """Everything that determines an atlas: a pure function of this object, cell by cell.

    Build it with :func:`impedance_atlas` or :func:`admittance_atlas` (they
    check every value); the fields are then normalised and immutable.
    """

    display: str  # 'impedance' (plane k_c, b_c) or 'admittance' (plane m_c, b_c)
    axes: tuple  # ((name, (value, ...)), ...) in the order of AXES[display]
    families: tuple  # the TerminationFamily objects the 'family' axis indexes
    model: str = "exact"  # 'exact' (the true loop) or 'paper' (Tustin + (5))
    sensing: str = "velocity"  # impedance only: 'velocity' coupling (8) or 'position' wall
    chunk: int = 64  # cells per chunk (the unit of parallel work and of the store)
    #: a general device's state space ``(A, B, C)`` as nested tuples (``()``: the mass-damper
    #: (3) of the ``m``, ``b`` axes, which then hold the device's handle mass and damping)
    device: tuple = ()

    def device_model(self):
        """The :class:`twoport.general.Device` of :attr:`device`, or ``None``."""
        if not self.device:
            return None
        from ..general.device import admittance_ss

        A, B, C = self.device
        return admittance_ss(A, [row[0] for row in B], C, 0.0, name="atlas device")

    @property
    def names(self) -> tuple:
        """Axis names, in array order."""
        return tuple(n for n, _ in self.axes)

    @property
    def shape(self) -> tuple:
        """Shape of every array of the atlas."""
        return tuple(len(v) for _, v in self.axes)

    @property
    def n_cells(self) -> int:
        """Number of cells (grid points)."""
        return math.prod(self.shape)

    @property
    def n_chunks(self) -> int:
        """Number of chunks: the cells in C order, ``chunk`` at a time."""
        return -(-self.n_cells // self.chunk)

    def values(self, name) -> tuple:
        """The values of axis ``name``."""
        return dict(self.axes)[name]

    def chunk_cells(self, index: int) -> range:
        """Flat (C-order) indices of the cells of chunk ``index``."""
        index = check.integer("index", index, 0, self.n_chunks - 1)
        return range(index * self.chunk, min((index + 1) * self.chunk, self.n_cells))

    def cell(self, flat: int) -> dict:
        """The parameters of one cell: ``{axis name: value}`` (``family``: the TerminationFamily,
        ``delay``: int)."""
        idx = np.unravel_index(flat, self.shape)
        out = {n: v[i] for (n, v), i in zip(self.axes, idx)}
        out["family"] = self.families[out["family"]]
        out["delay"] = int(out["delay"])
        return out

    def to_json(self) -> str:
        """Canonical JSON of every parameter (sorted keys, floats as ``repr``: exact round
        trip)."""
        doc = {
            "format": FORMAT,
            "display": self.display,
            "axes": [[n, list(v)] for n, v in self.axes],
            "families": [asdict(f) for f in self.families],
            "model": self.model,
            "sensing": self.sensing,
            "chunk": self.chunk,
        }
        if self.device:  # only then: the hashes of the mass-damper's atlases are unchanged
            doc["device"] = [[list(r) for r in M] for M in self.device]
        return json.dumps(doc, sort_keys=True, separators=(",", ":"))

    @property
    def hash(self) -> str:
        """SHA-256 of :meth:`to_json`: names the atlas (equal hash, equal parameters)."""
        return hashlib.sha256(self.to_json().encode()).hexdigest()

    @classmethod
    def from_json(cls, text: str) -> "AtlasSpec":
        """Inverse of :meth:`to_json` (the values are checked again)."""
        doc = json.loads(text)
        if doc.get("format") != FORMAT:
            raise ValueError(
                f"atlas format {doc.get('format')!r} is not this library's format {FORMAT}"
            )
        axes = dict((n, v) for n, v in doc["axes"])
        fams = tuple(
            TerminationFamily(**{**f, "environments": tuple(f["environments"])})
            for f in doc["families"]
        )
        common = dict(family=fams, delay=axes["delay"], model=doc["model"], chunk=doc["chunk"])
        if "device" in doc:
            from ..general.device import admittance_ss

            A, B, C = doc["device"]
            common["device"] = admittance_ss(A, [r[0] for r in B], C, 0.0)
            axes["m"] = axes["b"] = None
        if doc["display"] == "impedance":
            spec = impedance_atlas(
                axes["m"],
                axes["b"],
                axes["T"],
                axes["k_c"],
                axes["b_c"],
                sensing=doc["sensing"],
                **common,
            )
        else:
            spec = admittance_atlas(
                axes["m"],
                axes["b"],
                axes["T"],
                axes["K_p"],
                axes["K_i"],
                axes["m_c"],
                axes["b_c"],
                **common,
            )
        if spec.to_json() != json.dumps(doc, sort_keys=True, separators=(",", ":")):
            raise ValueError("the atlas parameters do not round-trip (a corrupted store?)")
        return spec


def _common(family, delay, model, chunk):
    fams = (family,) if isinstance(family, TerminationFamily) else tuple(family)
    if not fams or not all(isinstance(f, TerminationFamily) for f in fams):
        raise ValueError("family must be a TerminationFamily or a non-empty sequence of them")
    delays = tuple(np.atleast_1d(np.asarray(delay, dtype=object)))
    for d in delays:
        if isinstance(d, (bool, np.bool_)) or d not in (0, 1):
            raise ValueError(f"delay must be 0, 1 or a sequence of them, got {delay!r}")
    delays = tuple(int(d) for d in delays)
    if len(set(delays)) != len(delays):
        raise ValueError(f"delay must not repeat a value, got {delay!r}")
    model = check.choice("model", model, ("exact", "paper"))
    chunk = check.integer("chunk", chunk, 1, MAX_CELLS)
    return fams, delays, model, chunk


def _device_axes(device, m, b):
    """``(m, b, device)`` of an atlas: with a general ``device`` (``m = b = None``) its handle
    mass and static damping (:func:`twoport.sampled.interfaces.loop_device`) and its state space
    as nested tuples of floats."""
    if device is None:
        return m, b, ()
    if m is not None or b is not None:
        raise ValueError("give either m and b or a device (then m = b = None), not both")
    from ..sampled.interfaces import loop_device

    _, (A, B, C), m, b = loop_device(device)
    ss = (
        tuple(tuple(float(x) for x in r) for r in A),
        tuple((float(x),) for x in B),
        (tuple(float(x) for x in C),),
    )
    return m, b, ss


def _spec(display, named, fams, delays, model, sensing, chunk, device=()):
    axes = []
    for n in AXES[display]:
        if n == "family":
            axes.append((n, tuple(range(len(fams)))))
        elif n == "delay":
            axes.append((n, delays))
        else:
            axes.append((n, named[n]))
    check_grid_size([len(v) for _, v in axes])
    return AtlasSpec(display, tuple(axes), fams, model, sensing, chunk, device)


def impedance_atlas(
    m,
    b,
    T,
    k_c,
    b_c,
    family=DEFAULT_FAMILY,
    delay=0,
    model: str = "exact",
    sensing: str = "velocity",
    chunk: int = 64,
    device=None,
) -> AtlasSpec:
    """The atlas of the impedance display over the plane ``(k_c, b_c)``.

    Parameters
    ----------
    m, b, T : float or sequence of float (m, T in [1e-20, 1e20]; b 0 or in [1e-20, 1e20])
        Device mass (kg), damping (N s/m) and sample period (s); a sequence sweeps it.
    k_c : float or sequence of float, 0 or in [1e-20, 1e20]
        Coupling stiffness (N/m), the first axis of the plane.
    b_c : float or sequence of float, in [1e-20, 1e20] (0 allowed for ``sensing='position'``)
        Coupling damping (N s/m), the second axis.  ``b_c = 0`` is outside the
        velocity-sensed interface's domain (:class:`twoport.sampled.ImpedanceInterface`),
        so a grid that contains it is refused rather than filled with NaN.
    family : TerminationFamily or sequence of them
        The passive terminations searched (a sequence sweeps the family).
    delay : {0, 1} or a sequence of them
        Samples of computational delay.
    model : {'exact', 'paper'}
    sensing : {'velocity', 'position'}
    chunk : int >= 1
        Cells per chunk.
    device : twoport.general.Device, optional
        A general linear device (transfer function or state space, strictly
        proper) in place of the mass-damper; then ``m = b = None``, and the
        ``m``, ``b`` axes hold its handle mass and static damping.
    """
    sensing = check.choice("sensing", sensing, ("velocity", "position"))
    fams, delays, model, chunk = _common(family, delay, model, chunk)
    m, b, device = _device_axes(device, m, b)
    named = {
        n: axis_values(n, x, sensing)
        for n, x in zip(("m", "b", "T", "k_c", "b_c"), (m, b, T, k_c, b_c))
    }
    return _spec("impedance", named, fams, delays, model, sensing, chunk, device)


def admittance_atlas(
    m,
    b,
    T,
    K_p,
    K_i,
    m_c,
    b_c,
    family=DEFAULT_FAMILY,
    delay=0,
    model: str = "exact",
    chunk: int = 64,
    device=None,
) -> AtlasSpec:
    """The atlas of the admittance display over the plane ``(m_c, b_c)``.

    Parameters as :func:`impedance_atlas`; ``K_p`` (N s/m) and ``K_i`` (N/m),
    0 or in [1e-20, 1e20], are the PI gains (13); ``m_c`` (kg, in [1e-20,
    1e20] or ``inf``, a pure damper) and ``b_c`` (N s/m, in [1e-20, 1e20])
    the mass-damper coupling (17); ``device`` as for :func:`impedance_atlas`.
    """
    fams, delays, model, chunk = _common(family, delay, model, chunk)
    m, b, device = _device_axes(device, m, b)
    named = {
        n: axis_values(n, x)
        for n, x in zip(("m", "b", "T", "K_p", "K_i", "m_c", "b_c"), (m, b, T, K_p, K_i, m_c, b_c))
    }
    return _spec("admittance", named, fams, delays, model, "velocity", chunk, device)
