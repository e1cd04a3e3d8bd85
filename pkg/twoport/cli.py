"""Command-line interface: ``python -m twoport``.

Prints one JSON object on stdout, SI units, frequencies in Hz::

    python -m twoport design impedance --m M --b B --T T [--b-c BC]
    python -m twoport design admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC
    python -m twoport check impedance --m M --b B --T T --k-c KC --b-c BC
    python -m twoport check admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC --b-c BC
    python -m twoport figures [--out DIR]   (with the toy extra: also the toy chapter's figures)

``worst_frequency_hz`` is where the bound is tight (0 when only as w -> 0).
An unbounded value (``b_c_max``, ``m_c = inf``, the ``eta_min`` of a unilateral
interface) is printed as ``null``: JSON has no infinity.
An infeasible design exits 0 with ``{"feasible": false, "reason": ...}``.
Bad input exits 2 with one line on stderr naming the parameter and its
valid range, and nothing on stdout; so does a flag given twice.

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

from . import _validate as v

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


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)  # '--m-' must not silently mean '--m-c'
        super().__init__(*args, **kwargs)
        # Let values such as -1e-3, -inf or -nan through to the range check
        # (argparse's own pattern takes '-1e-3' for an option).
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*([eE][-+]?\d+)?|\.\d+([eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE
        )

    def error(self, message):  # one line, no usage block
        raise UsageError(message)


# parameter name on the command line -> (validator, unit)
_PARAMS = {
    "m": (v.positive, "kg"),
    "b": (v.nonnegative, "N s/m"),
    "T": (v.positive, "s"),
    "b_c": (v.nonnegative, "N s/m"),
    "k_c": (v.nonnegative, "N/m"),
    "k_p": (v.nonnegative, "N s/m"),
    "k_i": (v.nonnegative, "N/m"),
    "m_c": (v.positive_or_inf, "kg"),
}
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


def _hz(w):
    return float(w) / (2.0 * math.pi)


def _num(x):
    return None if math.isinf(x) else float(x)


def _build_parser():
    p = _Parser(
        prog="python -m twoport",
        description="Two-port design of unconditionally stable haptic interfaces "
        "(Adams & Hannaford 1998).",
        epilog="A number is an ASCII decimal literal (0.1, +1, 1e-3) or inf; not nan, "
        "1_0 or non-ASCII digits. Values: SI units, 0 or magnitudes in "
        "[1e-20, 1e20]. A flag may be given once.",
    )
    sub = p.add_subparsers(dest="command")

    def opts(sp, names):
        for n in names:
            sp.add_argument(_FLAG[n], dest=n, default=None, metavar=n.upper(), action=_Once)

    d = sub.add_parser("design", help="design a virtual coupling")
    dsub = d.add_subparsers(dest="display")
    opts(
        dsub.add_parser("impedance", help="spring-damper coupling, bound (12)"),
        ["m", "b", "T", "b_c"],
    )
    opts(
        dsub.add_parser("admittance", help="mass-damper coupling, bound (21)"),
        ["m", "b", "T", "k_p", "k_i", "m_c"],
    )
    c = sub.add_parser("check", help="Llewellyn's test (1) for a given coupling")
    csub = c.add_subparsers(dest="display")
    opts(csub.add_parser("impedance"), ["m", "b", "T", "k_c", "b_c"])
    opts(csub.add_parser("admittance"), ["m", "b", "T", "k_p", "k_i", "m_c", "b_c"])
    f = sub.add_parser("figures", help="regenerate every figure as PNG")
    f.add_argument("--out", default=None, action=_Once, help="output directory (default: figures)")
    return p


def run(argv):
    """Parse ``argv`` and return the JSON-ready result (raises :class:`UsageError`)."""
    from . import design

    ns = _build_parser().parse_args(argv)
    if ns.command is None:
        raise UsageError("missing command: one of design, check, figures")
    if ns.command == "figures":
        return {"written": _figures("figures" if ns.out is None else ns.out)}
    if getattr(ns, "display", None) is None:
        raise UsageError(f"missing display type after '{ns.command}': impedance or admittance")
    m, b, T = (_value(ns, k) for k in ("m", "b", "T"))
    if ns.command == "design" and ns.display == "impedance":
        b_c = _value(ns, "b_c", required=False)
        r = (
            design.max_stiffness_coupling(m, b, T)
            if b_c is None
            else design.design_impedance(m, b, T, b_c)
        )
        if not r.feasible:
            return {"feasible": False, "reason": r.reason}
        if b_c is None:
            return {"k_c_max": r.k_c_max, "b_c": r.b_c, "worst_frequency_hz": _hz(r.worst_w)}
        return {
            "k_c_min": r.k_c_min,
            "k_c_max": r.k_c_max,
            "b_c": r.b_c,
            "worst_frequency_hz": _hz(r.worst_w),
        }
    if ns.command == "design":
        K_p, K_i, m_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c"))
        r = design.design_admittance(m, b, T, K_p, K_i, m_c)
        if not r.feasible:
            return {"feasible": False, "reason": r.reason}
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
        r = design.check_impedance(m, b, T, k_c, b_c)
    else:
        K_p, K_i, m_c, b_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c", "b_c"))
        if b_c == 0:
            raise UsageError("--b-c must be in (0, inf) N s/m for the admittance coupling, got 0.0")
        r = design.check_admittance(m, b, T, K_p, K_i, m_c, b_c)
    out = {
        "unconditionally_stable": r.unconditionally_stable,
        "eta_min": _num(r.eta_min),
        "worst_frequency_hz": _hz(r.worst_w),
    }
    if r.reason:
        out["reason"] = r.reason
    return out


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
    """Entry point; returns the process exit code (0 done, 2 bad input, 1 closed stdout or a
    bug)."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        result = run(argv)
        text = json.dumps(result, allow_nan=False)
    except UsageError as e:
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
