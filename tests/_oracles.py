"""Shared test helpers: random two-ports for hypothesis and an independent port solver.

Imported by the test modules as ``from _oracles import ...`` (pytest puts
``tests/`` on ``sys.path``, as it has no ``__init__.py``).
"""

import numpy as np
from hypothesis import settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

SETTINGS = settings(derandomize=True, max_examples=200, deadline=None, database=None)
FORMS = ("z", "y", "h", "g")

#: Indices into x = [e1, f1, e2, f2]: (outputs, inputs) of each immittance form.
IO = {
    "z": ((0, 2), (1, 3)),
    "y": ((1, 3), (0, 2)),
    "h": ((0, 3), (1, 2)),
    "g": ((1, 2), (0, 3)),
}

UNIT = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)

#: A complex number with modulus in [10^-0.6, 10^0.6] (about 0.25 to 4) and arbitrary phase.
ENTRY = st.tuples(UNIT, UNIT).map(
    lambda t: complex(10.0 ** (0.6 * t[0]) * np.exp(1j * np.pi * t[1]))
)


def _matrix(a):
    return 10.0 ** (0.6 * a[0]) * np.exp(1j * np.pi * a[1])


def _well_conditioned(p):
    """The determinant clearly away from 0, so every conversion and the chain matrix exist."""
    det = p[0, 0] * p[1, 1] - p[0, 1] * p[1, 0]
    return abs(det) >= 0.1 * (abs(p[0, 0] * p[1, 1]) + abs(p[0, 1] * p[1, 0]))


#: Random complex 2x2 two-ports with entries of modulus 0.25..4 and a well-conditioned determinant.
TWO_PORTS = hnp.arrays(np.float64, (2, 2, 2), elements=UNIT).map(_matrix).filter(_well_conditioned)


def solve_port1(p, form, Z_L, drive="flow"):
    """Driving-point impedance e1/f1 of a 2x2 two-port ``p`` with the load F_2 = Z_L v_2.

    Solves the 4x4 linear system of the two port equations, the load
    (e2 = -Z_L f2, or f2 = 0 when rigid) and a unit drive (f1 = 1 for
    ``drive='flow'``, e1 = 1 for ``drive='effort'``, robust when Z_in is large).
    """
    out, inp = IO[form]
    A = np.zeros((4, 4), dtype=complex)
    r = np.zeros(4, dtype=complex)
    for i in range(2):
        A[i, out[i]] = 1.0
        for j in range(2):
            A[i, inp[j]] -= p[i, j]
    if np.isinf(Z_L):
        A[2, 3] = 1.0  # rigid: f2 = 0
    else:
        A[2, 2], A[2, 3] = 1.0, Z_L  # F2 = Z_L v2 with (e2, f2) = (F2, -v2)
    A[3, 1 if drive == "flow" else 0] = 1.0
    r[3] = 1.0
    x = np.linalg.solve(A, r)
    return x[0] / x[1]
