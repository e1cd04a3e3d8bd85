"""Command-line interface: ``python -m twoport``.

Prints one JSON object on stdout, SI units, frequencies in Hz::

    python -m twoport design impedance --m M --b B --T T [--b-c BC]
    python -m twoport design admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC
    python -m twoport check impedance --m M --b B --T T --k-c KC --b-c BC
    python -m twoport check admittance --m M --b B --T T --k-p KP --k-i KI --m-c MC --b-c BC
    python -m twoport figures [--out DIR]

``worst_frequency_hz`` is where the bound is tight (0 when only as w -> 0).
An unbounded value (``b_c_max``, ``m_c = inf``, the ``eta_min`` of a unilateral
interface) is printed as ``null``: JSON has no infinity.
An infeasible design exits 0 with ``{"feasible": false, "reason": ...}``.
Bad input exits 2 with one line on stderr naming the parameter and its
valid range, and nothing on stdout.
"""
from __future__ import annotations

import argparse
import json
import math
import re
import sys

from . import _validate as v

__all__ = ["main", "run"]


class UsageError(Exception):
    """Bad command-line input; the message is the one line printed on stderr."""


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # Let values such as -1e-3, -inf or -nan through to the range check
        # (argparse's own pattern takes '-1e-3' for an option).
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*([eE][-+]?\d+)?|\.\d+([eE][-+]?\d+)?|inf|infinity|nan)$", re.IGNORECASE)

    def error(self, message):  # one line, no usage block
        raise UsageError(message)


# parameter name on the command line -> (validator, unit)
_PARAMS = {
    "m": (v.positive, "kg"), "b": (v.nonnegative, "N s/m"), "T": (v.positive, "s"),
    "b_c": (v.nonnegative, "N s/m"), "k_c": (v.nonnegative, "N/m"),
    "k_p": (v.nonnegative, "N s/m"), "k_i": (v.nonnegative, "N/m"),
    "m_c": (v.positive_or_inf, "kg"),
}
_RANGE = {v.positive: "(0, inf)", v.nonnegative: "[0, inf)", v.positive_or_inf: "(0, inf]"}
_FLAG = {"m": "--m", "b": "--b", "T": "--T", "b_c": "--b-c", "k_c": "--k-c",
         "k_p": "--k-p", "k_i": "--k-i", "m_c": "--m-c"}


def _value(ns, name, required=True):
    raw = getattr(ns, name)
    check, unit = _PARAMS[name]
    if raw is None:
        if required:
            raise UsageError(f"missing option {_FLAG[name]}, a value in {_RANGE[check]} {unit}")
        return None
    try:
        return check(_FLAG[name], raw, unit)
    except ValueError as e:
        raise UsageError(str(e)) from None


def _hz(w):
    return float(w) / (2.0 * math.pi)


def _num(x):
    return None if math.isinf(x) else float(x)


def _build_parser():
    p = _Parser(prog="python -m twoport", description="Two-port design of unconditionally stable haptic interfaces (Adams & Hannaford 1998).")
    sub = p.add_subparsers(dest="command")

    def opts(sp, names):
        for n in names:
            sp.add_argument(_FLAG[n], dest=n, default=None, metavar=n.upper())

    d = sub.add_parser("design", help="design a virtual coupling")
    dsub = d.add_subparsers(dest="display")
    opts(dsub.add_parser("impedance", help="spring-damper coupling, bound (12)"), ["m", "b", "T", "b_c"])
    opts(dsub.add_parser("admittance", help="mass-damper coupling, bound (21)"), ["m", "b", "T", "k_p", "k_i", "m_c"])
    c = sub.add_parser("check", help="Llewellyn's test (1) for a given coupling")
    csub = c.add_subparsers(dest="display")
    opts(csub.add_parser("impedance"), ["m", "b", "T", "k_c", "b_c"])
    opts(csub.add_parser("admittance"), ["m", "b", "T", "k_p", "k_i", "m_c", "b_c"])
    f = sub.add_parser("figures", help="regenerate every figure as PNG")
    f.add_argument("--out", default="figures")
    return p


def run(argv):
    """Parse ``argv`` and return the JSON-ready result (raises :class:`UsageError`)."""
    from . import design

    ns = _build_parser().parse_args(argv)
    if ns.command is None:
        raise UsageError("missing command: one of design, check, figures")
    if ns.command == "figures":
        from .figures import write_all

        return {"written": [str(p) for p in write_all(ns.out)]}
    if getattr(ns, "display", None) is None:
        raise UsageError(f"missing display type after '{ns.command}': impedance or admittance")
    m, b, T = (_value(ns, k) for k in ("m", "b", "T"))
    if ns.command == "design" and ns.display == "impedance":
        b_c = _value(ns, "b_c", required=False)
        r = design.max_stiffness_coupling(m, b, T) if b_c is None else design.design_impedance(m, b, T, b_c)
        if not r.feasible:
            return {"feasible": False, "reason": r.reason}
        if b_c is None:
            return {"k_c_max": r.k_c_max, "b_c": r.b_c, "worst_frequency_hz": _hz(r.worst_w)}
        return {"k_c_min": r.k_c_min, "k_c_max": r.k_c_max, "b_c": r.b_c, "worst_frequency_hz": _hz(r.worst_w)}
    if ns.command == "design":
        K_p, K_i, m_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c"))
        r = design.design_admittance(m, b, T, K_p, K_i, m_c)
        if not r.feasible:
            return {"feasible": False, "reason": r.reason}
        return {"b_c_min": r.b_c_min, "b_c_max": _num(r.b_c_max), "m_c": _num(r.m_c), "worst_frequency_hz": _hz(r.worst_w)}
    if ns.display == "impedance":
        k_c, b_c = _value(ns, "k_c"), _value(ns, "b_c")
        if k_c == 0 and b_c == 0:
            raise UsageError("--k-c and --b-c cannot both be 0 (no coupling); each must be in [0, inf)")
        r = design.check_impedance(m, b, T, k_c, b_c)
    else:
        K_p, K_i, m_c, b_c = (_value(ns, k) for k in ("k_p", "k_i", "m_c", "b_c"))
        if b_c == 0:
            raise UsageError("--b-c must be in (0, inf) N s/m for the admittance coupling, got 0.0")
        r = design.check_admittance(m, b, T, K_p, K_i, m_c, b_c)
    out = {"unconditionally_stable": r.unconditionally_stable, "eta_min": _num(r.eta_min),
           "worst_frequency_hz": _hz(r.worst_w)}
    if r.reason:
        out["reason"] = r.reason
    return out


def main(argv=None) -> int:
    """Entry point; returns the process exit code."""
    argv = sys.argv[1:] if argv is None else argv
    try:
        result = run(argv)
    except UsageError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(json.dumps(result, allow_nan=False))
    return 0
