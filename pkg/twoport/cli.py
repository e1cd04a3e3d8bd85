"""Command-line interface: ``python -m twoport``.

Prints one JSON object on stdout, SI units, frequencies in Hz::

    python -m twoport design impedance --m M --b B --T T [--b-c BC]
    python -m twoport design impedance --device FILE --T T [--b-c BC] [--delay N] [--encoder RES]
    python -m twoport design impedance|admittance ... --export c|json   (the coupling, for a device)
    python -m twoport design admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC
    python -m twoport design admittance --device FILE --T T --k-p KP --k-i KI --m-c MC
    python -m twoport check impedance --m M --b B --T T --k-c KC --b-c BC
    python -m twoport check impedance --device FILE --T T --k-c KC --b-c BC [--delay N]
        [--encoder RES]
    python -m twoport check admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC --b-c BC
    python -m twoport check admittance --device FILE --T T --k-p KP --k-i KI --m-c MC --b-c BC
    python -m twoport --version
    python -m twoport figures [--out DIR]   (with the toy extra: also the toy chapter's figures)
    python -m twoport atlas impedance --m M --b B --T T --k-c GRID --b-c GRID --out FILE.npz
    python -m twoport atlas impedance --device FILE --T T --k-c GRID --b-c GRID --out FILE.npz
    python -m twoport atlas admittance --m M --b B --T T --k-p KP --k-i KI --m-c GRID --b-c GRID
        --out FILE.npz      [--delay 0|1|0,1] [--chunk N] [--serial | --scheduler ADDRESS]
        [--workers N] [--model exact|paper] [--quiet] [--plan]

``atlas`` computes the true loop's worst case over a grid (:mod:`twoport.atlas`):
a GRID is a number, a list ``a,b,c`` or ``START:STOP:N`` (N >= 2 evenly spaced
values, both ends included), for the coupling axes and for the device
parameters (a list or a range sweeps them).  It draws a progress bar on
stderr, resumes from ``FILE.npz.parts/`` when rerun with the same parameters,
refuses (exit 2) an ``--out`` that holds another atlas, and prints a summary
(``--plan``: the summary and the chunks left to compute, nothing computed).
``b_c = 0`` is outside the velocity-sensed coupling's domain: start its grid above 0.

``--device FILE`` replaces ``--m`` and ``--b`` by a general device
(:mod:`twoport.general`), a JSON file holding one of
``{"admittance": {"num": [...], "den": [...]}}`` (velocity/force, descending
powers of s; the benchmark is ``{"num": [1], "den": [m, b]}``),
``{"state_space": {"A": ..., "B": ..., "C": ..., "D": ...}}`` (input force,
output velocity; ``D`` optional) or ``{"frd": "PATH.csv"}`` (columns
frequency in Hz, Re and Im of the admittance; the path relative to the JSON
file).  Same output keys and exit codes; a bad file exits 2 with one line
naming the field.  ``atlas`` takes ``--device`` too (a model, not measured
data: the true loop needs a state space); its ``m``, ``b`` axes then hold the
device's handle mass and static damping.

``--delay N`` (samples of computation delay, 0 to 10) and ``--encoder RES``
(m per count: the controller differentiates the quantised position) apply to
the impedance display's ``design`` and ``check``: the bound (12) with the loop
factor of :mod:`twoport.general.sensing`; with ``--encoder`` the output adds
``force_ripple_bound`` (N), the largest force error of the quantiser.

``worst_frequency_hz`` is where the bound is tight (0 when only as w -> 0).
An unbounded value (``b_c_max``, ``m_c = inf``, the ``eta_min`` of a unilateral
interface) is printed as ``null``: JSON has no infinity.
An infeasible design exits 0 with ``{"feasible": false, "reason": ...}``.

``design ... --export c`` prints, instead of the summary, a C99 header with the
designed coupling's difference-equation coefficients at ``T`` and a step
function for a device's control loop (``k_c = k_c_max`` of (12); ``b_c =
b_c_min`` of (21)); ``--export json`` the same coefficients as JSON
(:mod:`twoport.export`).  An infeasible design has nothing to export: exit 2.
Bad input exits 2 with one line on stderr naming the parameter and its
valid range, and nothing on stdout; so does a flag given twice, and a
command whose optional package is missing (one line naming the extra, e.g.
``figures`` without matplotlib: ``pip install 'twoport[figures]'``).

A number on the command line is an ASCII decimal literal: an optional sign,
digits with an optional decimal point, an optional exponent (``0.1``, ``+1``,
``-2.5``, ``1e3``, ``5E-3``), or ``inf``/``infinity`` (any case, optionally
signed).  Underscores (``1_0``), non-ASCII digits, hexadecimal and ``nan``
are not numbers.  Each value must then lie in the library's domain
(:mod:`twoport._validate`: magnitudes 0 or in [1e-20, 1e20], SI units).
A closed stdout (``| head -c0``) ends the program quietly with exit code 1
(Python's advice on SIGPIPE).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
import os
import re
import sys

import numpy as np

from . import __version__
from . import _validate as v
from ._optional import MissingExtra

__all__ = ["main", "run"]


class UsageError(Exception):
    """Bad command-line input; the message is the one line printed on stderr."""


#: What a number is on the command line (see the module docstring).
NUMBER = re.compile(
    r"[+-]?(?:(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf|infinity)",
    re.IGNORECASE | re.ASCII,
)


class _Once(argparse.Action):
    """Store an option's value; a second occurrence is an error (not a silent override)."""

    def __call__(self, parser, namespace, values, option_string=None):
        seen = namespace.__dict__.setdefault("_seen", set())
        if self.dest in seen:
            parser.error(f"{option_string} given more than once")
        seen.add(self.dest)
        setattr(namespace, self.dest, values)


#: What every --help ends with: how numbers are written and the library's domain.
_NUMBERS = (
    "A number is an ASCII decimal literal (0.1, +1, 1e-3) or inf; not nan, "
    "1_0 or non-ASCII digits. Values: SI units, 0 or magnitudes in "
    "[1e-20, 1e20]. A flag may be given once."
)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)  # '--m-' must not silently mean '--m-c'
        kwargs.setdefault("epilog", _NUMBERS)  # every subcommand's help too
        super().__init__(*args, **kwargs)
        # Let values such as -1e-3, -inf or -nan through to the range check
        # (argparse's own pattern takes '-1e-3' for an option).
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*([eE][-+]?\d+)?|\.\d+([eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE
        )

    def error(self, message):  # one line, no usage block
        raise UsageError(message)


# parameter name on the command line -> (validator, unit); the gains are lower case there
_PARAMS = {n.replace("K_", "k_"): pair for n, pair in v.PARAMETERS.items()}
_RANGE = {v.positive: "(0, inf)", v.nonnegative: "[0, inf)", v.positive_or_inf: "(0, inf]"}
_FLAG = {
    "m": "--m",
    "b": "--b",
    "T": "--T",
    "b_c": "--b-c",
    "k_c": "--k-c",
    "k_p": "--k-p",
    "k_i": "--k-i",
    "m_c": "--m-c",
}

#: What each parameter is, for its flag's help (symbol, unit and range come from _PARAMS).
_MEANING = {
    "m": "device mass",
    "b": "device damping",
    "T": "sample period",
    "b_c": "coupling damper",
    "k_c": "coupling spring",
    "k_p": "PI velocity loop's proportional gain",
    "k_i": "PI velocity loop's integral gain",
    "m_c": "coupling mass (inf: a pure damper)",
}
#: Ranges narrower than the library's parameter domain, per (command, display, name).
_NARROWER = {
    (command, display, "b_c"): "(0, inf)"
    for command, display in [
        ("check", "admittance"),
        ("atlas", "impedance"),
        ("atlas", "admittance"),
    ]
}
_NOTE = {("design", "impedance", "b_c"): "; without it, the stiffest coupling's b_c"}


def _param_help(name, where=("", ""), grid=False):
    """A parameter flag's help: the symbol, what it is, its unit and range (the one format)."""
    check, unit = _PARAMS[name]
    rng = _NARROWER.get((*where, name), _RANGE[check])
    symbol = {"k_p": "K_p", "k_i": "K_i"}.get(name, name)
    values = "a GRID (a number, a list a,b,c or START:STOP:N) of values" if grid else "a value"
    note = _NOTE.get((*where, name), "")
    return f"{symbol}, the {_MEANING[name]}: {values} in {rng} {unit}{note}"


def _value(ns, name, required=True):
    raw = getattr(ns, name)
    check, unit = _PARAMS[name]
    if raw is None:
        if required:
            raise UsageError(f"missing option {_FLAG[name]}, a value in {_RANGE[check]} {unit}")
        return None
    if not NUMBER.fullmatch(raw):
        raise UsageError(
            f"{_FLAG[name]} must be a number in {_RANGE[check]} {unit} "
            f"(an ASCII decimal literal such as 0.1, 1e-3 or inf), got {raw!r}"
        )
    try:
        return check(_FLAG[name], float(raw), unit)
    except ValueError as e:
        raise UsageError(str(e)) from None


_DEVICE_HELP = (
    "a general device (JSON: admittance num/den, state_space A/B/C/D, or frd CSV path) "
    "instead of --m and --b"
)


_EXPORT_HELP = (
    "c or json: print the designed coupling (k_c = k_c_max; b_c = b_c_min) as a C header "
    "with its difference-equation coefficients at T and a step function, or as JSON, "
    "instead of the summary"
)


def _export(ns, display, T, **coupling):
    """The ``--export`` text of a feasible design (:mod:`twoport.export`)."""
    from . import export

    d = export.coupling_difference_equation(display, T, **coupling)
    return export.c_header(d) if ns.export == "c" else export.export_json(d)


def _device(ns):
    """The device of ``--device FILE`` (UsageError naming the file and the field)."""
    from .general import read_device_json

    for name in ("m", "b"):
        if getattr(ns, name) is not None:
            raise UsageError(
                f"--device replaces --m and --b: give either, not both ({_FLAG[name]})"
            )
    try:  # a regular file under a size limit, JSON limits, no duplicate key (general/device.py)
        return read_device_json(ns.device, what="--device")
    except ValueError as e:  # ParameterTypeError is a ValueError too
        raise UsageError(str(e).splitlines()[0]) from None


def _band(lo_hi_nyq):
    lo, hi, nyq = lo_hi_nyq
    return {
        "measured_band_hz": [lo, hi],
        "nyquist_hz": nyq,
        "band_note": "measured data: the design holds on the measured band only (between its "
        "points Re Z_dI is the smaller measured neighbour); outside it nothing is known",
    }


_SENSING_HELP = {
    "--delay": "samples of computation delay, an integer in [0, 10] (default 0)",
    "--encoder": "encoder resolution in m per count: the velocity is the backward difference of "
    "the quantised position (default: the sampled velocity)",
}


def _sensing_opts(sp):
    for flag, help_ in _SENSING_HELP.items():
        sp.add_argument(
            flag, dest=flag[2:], default=None, metavar=flag[2:].upper(), action=_Once, help=help_
        )


def _sensing(ns):
    """``(delay, velocity, counts_per_m)`` of ``--delay`` and ``--encoder`` (``None`` counts:
    no encoder)."""
    delay = 0
    if ns.delay is not None:
        if not re.fullmatch(r"[0-9]+", ns.delay, re.ASCII) or int(ns.delay) > 10:
            raise UsageError(f"--delay must be an integer in [0, 10] samples, got {ns.delay!r}")
        delay = int(ns.delay)
    if ns.encoder is None:
        return delay, "ideal", None
    if not NUMBER.fullmatch(ns.encoder):
        raise UsageError(f"--encoder must be a number in (0, inf) m per count, got {ns.encoder!r}")
    try:
        res = v.positive("--encoder", float(ns.encoder), "m per count")
    except ValueError as e:
        raise UsageError(str(e)) from None
    if math.isinf(res):
        raise UsageError("--encoder must be a finite resolution in (0, inf) m per count, got inf")
    return delay, "backward_difference", 1.0 / res


def _hz(w):
    return float(w) / (2.0 * math.pi)


def _num(x):
    return None if math.isinf(x) else float(x)


def _build_parser():
    p = _Parser(
        prog="python -m twoport",
        description="Two-port design of unconditionally stable haptic interfaces "
        "(Adams & Hannaford 1998).",
    )
    p.add_argument("--version", action="version", version=f"twoport {__version__}")
    sub = p.add_subparsers(dest="command")

    def opts(sp, names, where=("", "")):
        for n in names:
            sp.add_argument(
                _FLAG[n],
                dest=n,
                default=None,
                metavar=n.upper(),
                action=_Once,
                help=_param_help(n, where),
            )

    d = sub.add_parser("design", help="design a virtual coupling")
    dsub = d.add_subparsers(dest="display")
    di = dsub.add_parser("impedance", help="spring-damper coupling, bound (12)")
    opts(di, ["m", "b", "T", "b_c"], ("design", "impedance"))
    di.add_argument("--device", default=None, metavar="FILE", action=_Once, help=_DEVICE_HELP)
    _sensing_opts(di)
    da = dsub.add_parser("admittance", help="mass-damper coupling, bound (21)")
    opts(da, ["m", "b", "T", "k_p", "k_i", "m_c"])
    da.add_argument("--device", default=None, metavar="FILE", action=_Once, help=_DEVICE_HELP)
    for sp in (di, da):
        sp.add_argument(
            "--export", default=None, metavar="FORMAT", action=_Once, help=_EXPORT_HELP
        )
    c = sub.add_parser("check", help="Llewellyn's test (1) for a given coupling")
    csub = c.add_subparsers(dest="display")
    ci = csub.add_parser("impedance", help="spring-damper coupling: conditions (10)-(11)")
    opts(ci, ["m", "b", "T", "k_c", "b_c"])
    ci.add_argument("--device", default=None, metavar="FILE", action=_Once, help=_DEVICE_HELP)
    _sensing_opts(ci)
    ca = csub.add_parser("admittance", help="mass-damper coupling: conditions (19)-(20)")
    opts(ca, ["m", "b", "T", "k_p", "k_i", "m_c", "b_c"], ("check", "admittance"))
    ca.add_argument("--device", default=None, metavar="FILE", action=_Once, help=_DEVICE_HELP)
    f = sub.add_parser("figures", help="regenerate every figure as PNG")
    f.add_argument(
        "--out", default=None, action=_Once, metavar="DIR", help="output directory; default figures"
    )
    a = sub.add_parser("atlas", help="the true loop's worst-case stability over a grid (Dask)")
    asub = a.add_subparsers(dest="display")
    for display, names in _ATLAS_AXES.items():
        sp = asub.add_parser(display, help=f"the true loop of the {display} display")
        for n in names:
            sp.add_argument(
                _FLAG[n],
                dest=n,
                default=None,
                metavar="GRID",
                action=_Once,
                help=_param_help(n, ("atlas", display), grid=True),
            )
        sp.add_argument("--device", default=None, metavar="FILE", action=_Once, help=_DEVICE_HELP)
        for flag, metavar in [
            ("--out", "FILE"),
            ("--delay", "D"),
            ("--chunk", "N"),
            ("--scheduler", "ADDRESS"),
            ("--workers", "N"),
            ("--model", "MODEL"),
        ]:
            sp.add_argument(
                flag,
                dest=flag[2:],
                default=None,
                metavar=metavar,
                action=_Once,
                help=_ATLAS_HELP[flag],
            )
        sp.add_argument("--serial", action="store_true", help="compute in this process, no Dask")
        sp.add_argument("--quiet", action="store_true", help="no progress bar on stderr")
        sp.add_argument(
            "--plan",
            action="store_true",
            help="print the summary of what would run; compute nothing",
        )
    return p


def run(argv):
    """Parse ``argv`` and return the JSON-ready result, or the text of ``--export`` (raises
    :class:`UsageError`)."""
    from . import design

    ns = _build_parser().parse_args(argv)
    if ns.command is None:
        raise UsageError("missing command: one of design, check, figures, atlas")
    if ns.command == "figures":
        return {"written": _figures("figures" if ns.out is None else ns.out)}
    if getattr(ns, "display", None) is None:
        raise UsageError(f"missing display type after '{ns.command}': impedance or admittance")
    if ns.command == "atlas":
        return _atlas(ns)
    dev = _device(ns) if getattr(ns, "device", None) is not None else None
    delay, velocity, counts = _sensing(ns) if hasattr(ns, "encoder") else (0, "ideal", None)
    if dev is None:
        m, b, T = (_value(ns, k) for k in ("m", "b", "T"))
        if delay or counts is not None:  # the general path for delay and encoder
            from . import general

            dev = general.benchmark_device(m, b)
    else:
        T = _value(ns, "T")
    if dev is not None:
        from . import general
    if getattr(ns, "export", None) not in (None, "c", "json"):
        raise UsageError(f"--export must be c or json, got {ns.export!r}")
    # measured data: which part of (0, Nyquist) its points cover (general/device.py)
    band = {} if dev is None or dev.kind != "frd" else _band(general.frd_band(dev, T))
    if ns.command == "design" and ns.display == "impedance":
        b_c = _value(ns, "b_c", required=False)
        if dev is not None:
            r = (
                general.max_stiffness_coupling(dev, T, delay, velocity)
                if b_c is None
                else general.design_impedance(dev, T, b_c, delay, velocity)
            )
        else:
            r = (
                design.max_stiffness_coupling(m, b, T)
                if b_c is None
                else design.design_impedance(m, b, T, b_c)
            )
        if not r.feasible:
            if ns.export:
                raise UsageError(f"no coupling to export: {r.reason}")
            return {"feasible": False, "reason": r.reason, **band}
        if ns.export:
            return _export(ns, "impedance", T, k_c=r.k_c_max, b_c=r.b_c)
        if b_c is None:
            out = {"k_c_max": r.k_c_max, "b_c": r.b_c, "worst_frequency_hz": _hz(r.worst_w)}
        else:
            out = {
                "k_c_min": r.k_c_min,
                "k_c_max": r.k_c_max,
                "b_c": r.b_c,
                "worst_frequency_hz": _hz(r.worst_w),
            }
        out.update(band)
        return _ripple(out, counts, T, r.k_c_max, r.b_c)
    if ns.command == "design":
        K_p, K_i, m_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c"))
        if dev is not None:
            r = general.design_admittance(dev, T, K_p, K_i, m_c)
        else:
            r = design.design_admittance(m, b, T, K_p, K_i, m_c)
        if not r.feasible:
            if ns.export:
                raise UsageError(f"no coupling to export: {r.reason}")
            return {"feasible": False, "reason": r.reason}
        if ns.export:
            return _export(ns, "admittance", T, m_c=r.m_c, b_c=r.b_c_min)
        return {
            "b_c_min": r.b_c_min,
            "b_c_max": _num(r.b_c_max),
            "m_c": _num(r.m_c),
            "worst_frequency_hz": _hz(r.worst_w),
        }
    if ns.display == "impedance":
        k_c, b_c = _value(ns, "k_c"), _value(ns, "b_c")
        if k_c == 0 and b_c == 0:
            raise UsageError(
                "--k-c and --b-c cannot both be 0 (no coupling); each must be in [0, inf)"
            )
        if dev is not None:
            r = general.check_impedance(dev, T, k_c, b_c, delay, velocity)
        else:
            r = design.check_impedance(m, b, T, k_c, b_c)
    else:
        K_p, K_i, m_c, b_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c", "b_c"))
        if b_c == 0:
            raise UsageError("--b-c must be in (0, inf) N s/m for the admittance coupling, got 0.0")
        if dev is not None:
            r = general.check_admittance(dev, T, K_p, K_i, m_c, b_c)
        else:
            r = design.check_admittance(m, b, T, K_p, K_i, m_c, b_c)
    out = {
        "unconditionally_stable": r.unconditionally_stable,
        "eta_min": _num(r.eta_min),
        "worst_frequency_hz": _hz(r.worst_w),
    }
    if r.reason:
        out["reason"] = r.reason
    if ns.display == "impedance":
        out.update(band)
        return _ripple(out, counts, T, k_c, b_c)
    return out


def _ripple(out, counts, T, k_c, b_c):
    """With ``--encoder``: the largest force error the quantiser causes,
    :func:`twoport.general.quantisation_force_bound` (N)."""
    if counts is None:
        return out
    from .general import quantisation_force_bound

    return {**out, "force_ripple_bound": quantisation_force_bound(counts, T, k_c, b_c)}


#: The grid options of ``atlas``, per display (the library's axis names; K_p, K_i as k_p, k_i).
_ATLAS_AXES = {
    "impedance": ["m", "b", "T", "k_c", "b_c"],
    "admittance": ["m", "b", "T", "k_p", "k_i", "m_c", "b_c"],
}
_GRID_HELP = "a number, a list a,b,c or START:STOP:N (N an integer >= 2)"
#: The help of the atlas's other options (what, unit or form, range, default).
_ATLAS_HELP = {
    "--out": "the atlas file to write, FILE.npz (finished chunks kept in FILE.npz.parts/)",
    "--delay": "samples of delay in the loop: 0, 1 or 0,1 (both); default 0",
    "--chunk": f"cells per chunk, an integer in [1, {v.N_MAX}]; default 64",
    "--scheduler": "address of a running Dask scheduler, e.g. tcp://HOST:8786",
    "--workers": f"workers of the embedded Dask cluster, an integer in [1, {v.N_MAX}]; "
    "default: one per CPU",
    "--model": "exact (the true sampled-data loop) or paper (Tustin device, hold (5)); "
    "default exact",
}


def _grid(ns, name):
    """The values of the grid option ``name`` (see the module docstring), checked against the
    library's domain of that axis."""
    from .atlas import axis_values

    flag, raw = _FLAG[name], getattr(ns, name)
    if raw is None:
        raise UsageError(f"missing option {flag}, {_GRID_HELP}")
    parts = raw.split(":")
    if len(parts) == 3:
        start, stop, n = parts
        if not re.fullmatch(r"[0-9]+", n, re.ASCII) or int(n) < 2 or int(n) > v.N_MAX:
            raise UsageError(f"{flag} START:STOP:N needs N an integer in [2, {v.N_MAX}], got {n!r}")
        if not (NUMBER.fullmatch(start) and NUMBER.fullmatch(stop)):
            raise UsageError(f"{flag} must be {_GRID_HELP}, got {raw!r}")
        a, c = float(start), float(stop)
        if not (math.isfinite(a) and math.isfinite(c)) or a >= c:
            raise UsageError(f"{flag} START:STOP:N needs finite START < STOP, got {raw!r}")
        values = np.linspace(a, c, int(n)).tolist()
    elif len(parts) == 1:
        items = raw.split(",")
        if not all(NUMBER.fullmatch(x) for x in items):
            raise UsageError(f"{flag} must be {_GRID_HELP}, got {raw!r}")
        values = [float(x) for x in items]
    else:
        raise UsageError(f"{flag} must be {_GRID_HELP}, got {raw!r}")
    axis = {"k_p": "K_p", "k_i": "K_i"}.get(name, name)
    try:
        return axis_values(axis, values, label=flag)
    except ValueError as e:
        raise UsageError(str(e)) from None


def _grid_length(raw):
    """The number of values of a GRID option, from its text alone (1 if it is malformed: the
    axis's own check reports that)."""
    if raw is None:
        return 1
    parts = raw.split(":")
    if len(parts) == 3 and re.fullmatch(r"[0-9]+", parts[2], re.ASCII):
        return int(parts[2]) if len(parts[2]) < 40 else 10**40  # more than any limit
    return raw.count(",") + 1 if len(parts) == 1 else 1


def _atlas(ns):
    """``python -m twoport atlas ...``: run the atlas, return its JSON summary."""
    from . import atlas

    dev = _device(ns) if ns.device is not None else None
    axes = [n for n in _ATLAS_AXES[ns.display] if dev is None or n not in ("m", "b")]
    # the grid's size from the axis lengths, before any axis is built (atlas/grid.py)
    lengths = [_grid_length(getattr(ns, n)) for n in axes]
    try:
        atlas.check_grid_size(lengths + [len((ns.delay or "0").split(","))])
    except ValueError as e:
        raise UsageError(str(e)) from None
    grids = {n: _grid(ns, n) for n in axes}
    if dev is not None:
        grids["m"] = grids["b"] = None
    if ns.out is None or not ns.out.strip():
        raise UsageError("missing option --out, the atlas file to write (FILE.npz)")
    delay = {None: (0,), "0": (0,), "1": (1,), "0,1": (0, 1), "1,0": (1, 0)}.get(ns.delay)
    if delay is None:
        raise UsageError(f"--delay must be 0, 1 or 0,1 (samples of delay), got {ns.delay!r}")
    chunk = _count(ns.chunk, "--chunk", 64)
    workers = _count(ns.workers, "--workers", None)
    model = "exact" if ns.model is None else ns.model
    if model not in ("exact", "paper"):
        raise UsageError(f"--model must be 'exact' or 'paper', got {model!r}")
    if ns.serial and (ns.scheduler is not None or workers is not None):
        raise UsageError("--serial excludes --scheduler and --workers")
    if ns.scheduler is not None and workers is not None:
        raise UsageError("--workers applies to the embedded cluster, not to --scheduler")
    common = dict(delay=delay, model=model, chunk=chunk, device=dev)
    if ns.display == "impedance":
        g = grids
        spec = atlas.impedance_atlas(g["m"], g["b"], g["T"], g["k_c"], g["b_c"], **common)
    else:
        g = grids
        spec = atlas.admittance_atlas(
            g["m"], g["b"], g["T"], g["k_p"], g["k_i"], g["m_c"], g["b_c"], **common
        )
    summary = {
        "out": ns.out,
        "display": ns.display,
        "axes": list(spec.names),
        "shape": list(spec.shape),
        "cells": spec.n_cells,
        "chunks": spec.n_chunks,
        "hash": spec.hash,
    }
    if ns.plan:
        done = atlas.finished_chunks(spec, ns.out)
        return {**summary, "finished": len(done), "to_compute": spec.n_chunks - len(done)}
    try:
        r = atlas.run_atlas(
            spec,
            ns.out,
            serial=ns.serial,
            scheduler=ns.scheduler,
            n_workers=workers,
            progress=not ns.quiet,
        )
    except ImportError as e:
        raise UsageError(f"{e} (or run with --serial)") from None
    except atlas.Interrupted as e:  # Ctrl-C, SIGTERM: the chunks are kept; one line, 130/143
        print(f"{e}", file=sys.stderr)
        raise SystemExit(e.exit_code) from None
    return {
        **summary,
        "computed": len(r.computed),
        "skipped": len(r.skipped),
        "stable_cells": int(r.atlas.stable.sum()),
        "seconds": round(r.seconds, 3),
    }


def _count(raw, flag, default):
    if raw is None:
        return default
    if not re.fullmatch(r"[0-9]+", raw, re.ASCII) or not 1 <= int(raw) <= v.N_MAX:
        raise UsageError(f"{flag} must be an integer in [1, {v.N_MAX}], got {raw!r}")
    return int(raw)


def _figures(out):
    """Write every figure into the directory ``out`` (created if missing); UsageError if it
    cannot be."""
    from pathlib import Path

    if not out.strip():
        raise UsageError("--out must be a directory path, got an empty string")
    path = Path(out)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise UsageError(f"--out {out!r} cannot be used as a directory: {e.strerror}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise UsageError(f"--out {out!r} is not a writable directory")
    from .figures import write_all

    try:
        written = write_all(path)
        if importlib.util.find_spec("pymunk") and importlib.util.find_spec("pygame"):
            from .toy.figure_files import write_toy_figures  # the toy chapter's GIF and screenshot

            written += write_toy_figures(path)
        return [str(p) for p in written]
    except OSError as e:
        raise UsageError(f"--out {out!r}: writing a figure failed: {e.strerror}") from None


def main(argv=None) -> int:
    """Entry point; returns the process exit code (0 done, 2 bad input or a missing extra, 1
    closed stdout or a bug)."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        result = run(argv)
        # the summary as JSON; an --export document as it is
        text = (
            result.rstrip("\n")
            if isinstance(result, str)
            else json.dumps(result, allow_nan=False)
        )
    except (UsageError, MissingExtra) as e:  # bad input; a missing extra (one line naming it)
        print(f"error: {e}", file=sys.stderr)
        return 2
    except SystemExit as e:  # --help (argparse printed it and exits 0)
        return e.code if isinstance(e.code, int) else 0
    except ValueError as e:  # the library's domain check, for a value the CLI let through
        print(f"error: {str(e).splitlines()[0]}", file=sys.stderr)
        return 2
    except Exception as e:  # a bug: still one line, never a traceback
        print(
            f"error: internal error (please report): {type(e).__name__}: {e}".splitlines()[0],
            file=sys.stderr,
        )
        return 1
    try:
        print(text)
        sys.stdout.flush()
    except BrokenPipeError:
        # https://docs.python.org/3/library/signal.html#note-on-sigpipe: point stdout at devnull
        # so that the interpreter's final flush does not fail again, and exit 1.
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, ValueError, AttributeError):  # in-process, with a stream that has no fd
            pass
        return 1
    return 0
