"""Designs out: a coupling as difference-equation coefficients, a small C header or JSON.

A device's control loop needs the designed coupling as a difference equation at its sample
period ``T``.  :func:`coupling_difference_equation` reads it off the library's own sampled
controller (:mod:`twoport.sampled.controllers`, the difference equations the true loop
simulates and analyses), so the exported step is the step the library ran:

* the impedance display's spring-damper coupling (8), ``Z_cI(z) = b_c + k_c T/(z - 1)``: input
  the velocity across the coupling ``v_d - v_e`` (m/s, ``v_e = 0`` against a rigid wall),
  output the force ``F`` (N) to command;
* the admittance display's mass-damper coupling (17), ``Y_cA(z) = 1/b_c + T/(m_c (z - 1))``:
  input the force through the coupling ``F`` (N), output the velocity across it
  ``v_d - v_e`` (m/s) to add to the environment's velocity as the display's command.

The coefficients are those of

    y[k] = b[0] u[k] + ... + b[n] u[k-n] - a[1] y[k-1] - ... - a[n] y[k-n],   a[0] = 1,

obtained from the controller's state-space matrices (:func:`~twoport.sampled.controller_ss`)
after removing the states the output does not see (the PI loop's integrator), through the
Markov parameters ``D, C B, C A B, ...`` and the characteristic polynomial of ``A``.
:func:`c_header` writes them with a step function; :func:`export_json` as a JSON document.
"""

from __future__ import annotations

import json
import math

import numpy as np

from . import __version__
from .sampled.controllers import linear_step
from .sampled.interfaces import AdmittanceInterface, ImpedanceInterface
from .sampled.terminations import Environment

__all__ = ["coupling_difference_equation", "c_header", "export_json"]

#: The device is on the other side of the coupling: the coupling's own difference equation does
#: not read it (tests/test_export.py checks), so the interfaces are built with this one.
_ANY_DEVICE = {"m": 1.0, "b": 0.0}


def _controller(display, T, k_c, b_c, m_c):
    """The library's sampled controller whose input-output map is the coupling: ``(A, B, C, D)``
    of one input and one output, and the names of input and output."""
    if display == "impedance":
        # against a rigid wall (v_e = 0) the controller's force per sampled velocity is (8)
        iface = ImpedanceInterface(T=T, k_c=k_c, b_c=b_c, **_ANY_DEVICE)
        Ac, Bc, Cc, Dc, _, _ = linear_step(iface, Environment.rigid())
        return Ac, Bc[:, 1], Cc, Dc[1]
    if display == "admittance":
        # in free space (F_e = 0) the coupling's velocity per measured force is (17)
        iface = AdmittanceInterface(T=T, K_p=0.0, K_i=0.0, m_c=m_c, b_c=b_c, **_ANY_DEVICE)
        Ac, Bc, _, _, Ec, Fe = linear_step(iface, Environment.free())
        return Ac, Bc[:, 2], Ec, Fe[2]
    raise ValueError(f"display must be 'impedance' or 'admittance', got {display!r}")


def _observed(A, C):
    """Indices of the states the output depends on (directly or through other such states)."""
    keep = {j for j in range(len(C)) if C[j] != 0}
    grew = True
    while grew:
        grew = False
        for i in list(keep):
            for j in range(len(C)):
                if j not in keep and A[i, j] != 0:
                    keep.add(j)
                    grew = True
    return sorted(keep)


def coupling_difference_equation(
    display: str, T: float, b_c: float, k_c: float = 0.0, m_c: float = math.inf
) -> dict:
    """The coupling (8) or (17) as difference-equation coefficients at ``T``.

    Parameters
    ----------
    display : {'impedance', 'admittance'}
        The spring-damper coupling (8) or the mass-damper coupling (17).
    T : float in [1e-20, 1e20]
        Sample period (s).
    b_c : float in (0, inf)
        Coupling damper (N s/m).
    k_c : float in [0, 1e20]
        Coupling spring (N/m) of (8); ignored for (17).
    m_c : float in [1e-20, 1e20] or inf
        Coupling mass (kg) of (17), ``inf`` a pure damper; ignored for (8).

    Returns
    -------
    dict
        ``b`` and ``a`` (lists of ``n + 1`` floats, ``a[0] = 1``) of
        ``y[k] = sum b[i] u[k-i] - sum_{i>=1} a[i] y[k-i]``; ``input``, ``output`` (what ``u``
        and ``y`` are, with units), ``equation`` (the paper's), ``T`` and the coupling's
        parameters.

    Raises
    ------
    ValueError
        A parameter outside its range (the interfaces' messages).

    Examples
    --------
    >>> d = coupling_difference_equation("impedance", T=1e-3, b_c=10.0, k_c=8000.0)
    >>> d["b"], d["a"]
    ([10.0, -2.0], [1.0, -1.0])
    """
    A, B, C, D = _controller(display, T, k_c, b_c, m_c)
    keep = _observed(A, C)
    A, B, C = A[np.ix_(keep, keep)], B[keep], C[keep]
    n = len(keep)
    # Markov parameters h[0] = D, h[j] = C A^(j-1) B; b = (a * h) truncated to n + 1 terms
    h = [float(D)]
    x = B.copy()
    for _ in range(n):
        h.append(float(C @ x))
        x = A @ x
    a = np.poly(A) if n else np.array([1.0])
    b = [float(sum(a[i] * h[k - i] for i in range(k + 1))) for k in range(n + 1)]
    T = float(T)
    params: dict[str, float | None]
    if display == "impedance":
        params = {"k_c": float(k_c), "b_c": float(b_c)}
        info = {
            "input": "v_d - v_e, the velocity across the coupling (m/s; v_e = 0 at a rigid wall)",
            "output": "F, the coupling force to command (N)",
            "equation": "(8): Z_cI(z) = b_c + k_c T/(z - 1)",
        }
    else:
        params = {"m_c": None if math.isinf(m_c) else float(m_c), "b_c": float(b_c)}
        info = {
            "input": "F, the force through the coupling (N)",
            "output": "v_d - v_e, the velocity across the coupling (m/s)",
            "equation": "(17): Y_cA(z) = 1/b_c + T/(m_c (z - 1))",
        }
    return {
        "display": display,
        "T": T,
        **params,
        **info,
        "b": b,
        "a": [float(c) for c in a],
    }


def _c(x):
    """A double as a C literal that reads back as the same double."""
    return repr(float(x))


def c_header(design: dict, prefix: str = "twoport_coupling") -> str:
    """A C99 header holding the coefficients of :func:`coupling_difference_equation` and a step.

    Parameters
    ----------
    design : dict
        The result of :func:`coupling_difference_equation`.
    prefix : str, a C identifier
        Prefix of every name the header defines.

    Returns
    -------
    str
        The header: ``<PREFIX>_T``, ``<PREFIX>_ORDER``, ``<prefix>_b``, ``<prefix>_a``, a state
        struct, ``<prefix>_init(&state)`` and ``y = <prefix>_step(&state, u)``, one call per
        sample; no allocation, no library beyond C99.
    """
    if not (prefix.isidentifier() and prefix.isascii()):
        raise ValueError(f"prefix must be a C identifier, got {prefix!r}")
    b, a = design["b"], design["a"]
    n = len(a) - 1
    P, p = prefix.upper(), prefix
    params = ", ".join(
        f"{k} = {'inf' if design[k] is None else _c(design[k])}"
        for k in ("k_c", "m_c", "b_c")
        if k in design
    )
    size = max(n, 1)  # C has no arrays of length 0
    lines = [
        f"/* {p}.h: the {design['display']} display's virtual coupling {design['equation']},",
        f" * sampled at T = {_c(design['T'])} s, {params} (SI units).",
        f" * Generated by twoport {__version__} (python -m twoport design ... --export c).",
        " *",
        f" *   u: {design['input']}",
        f" *   y: {design['output']}",
        " *   y[k] = b[0] u[k] + ... + b[n] u[k-n] - a[1] y[k-1] - ... - a[n] y[k-n]",
        " *",
        f" * Call {p}_init(&s) once, then y = {p}_step(&s, u) once per sample period.",
        " */",
        f"#ifndef {P}_H",
        f"#define {P}_H",
        "",
        f"#define {P}_T {_c(design['T'])}",
        f"#define {P}_ORDER {n}",
        "",
        f"static const double {p}_b[{n + 1}] = {{{', '.join(map(_c, b))}}};",
        f"static const double {p}_a[{n + 1}] = {{{', '.join(map(_c, a))}}};",
        "",
        "typedef struct {",
        f"    double u[{size}]; /* u[k-1], ..., u[k-n] */",
        f"    double y[{size}]; /* y[k-1], ..., y[k-n] */",
        f"}} {p}_state;",
        "",
        f"static inline void {p}_init({p}_state *s)",
        "{",
        f"    for (int i = 0; i < {size}; i++) {{",
        "        s->u[i] = 0.0;",
        "        s->y[i] = 0.0;",
        "    }",
        "}",
        "",
        f"static inline double {p}_step({p}_state *s, double u)",
        "{",
        f"    double y = {p}_b[0] * u;",
        f"    for (int i = 1; i <= {n}; i++) {{",
        f"        y += {p}_b[i] * s->u[i - 1] - {p}_a[i] * s->y[i - 1];",
        "    }",
        f"    for (int i = {n} - 1; i > 0; i--) {{",
        "        s->u[i] = s->u[i - 1];",
        "        s->y[i] = s->y[i - 1];",
        "    }",
        f"    if ({n} > 0) {{",
        "        s->u[0] = u;",
        "        s->y[0] = y;",
        "    }",
        "    return y;",
        "}",
        "",
        f"#endif /* {P}_H */",
        "",
    ]
    return "\n".join(lines)


def export_json(design: dict) -> str:
    """:func:`coupling_difference_equation`'s result as a JSON document (``null`` for ``inf``)."""
    return json.dumps({**design, "generator": f"twoport {__version__}"}, indent=2) + "\n"

