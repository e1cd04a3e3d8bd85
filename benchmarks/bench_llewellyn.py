"""Benchmark: Llewellyn's test (1) on 100,000 frequencies, twoport vs python-control.

The impedance interface (9) at the default device and the stiffest coupling.
``twoport``: ``impedance_interface_hybrid`` (vectorised numpy on the grid)
followed by ``llewellyn_terms`` (and, separately, ``llewellyn_eta``).
``python-control``: the same hybrid matrix built from
``control.TransferFunction`` objects (``dt = T``) for ``Z_dI``, ``ZOH``,
``-1`` and ``1/Z_cI``, each entry evaluated on its own, once with
``frequency_response(w)`` and once by calling the transfer function at
``z = exp(j w T)``; then the same ``llewellyn_terms``.

Times are the best of N repeats (``time.perf_counter``).  Targets: the
twoport path under 10 ms, at least 5x faster than python-control.
Run with ``make benchmarks`` or ``.venv/bin/python benchmarks/bench_llewellyn.py``.
"""

from __future__ import annotations

import math
import platform
import sys
import time

import numpy as np

import twoport as tp

N = 100_000
TARGET_MS = 10.0
TARGET_RATIO = 5.0


def best_of(fn, repeats):
    best = math.inf
    out = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def reference_margin(w, m, b, T, k_c, b_c):
    """(lhs - rhs)/(|lhs| + rhs) of (1) for the interface (9), in 50-digit arithmetic (mpmath)."""
    import mpmath

    mpmath.mp.dps = 50
    out = []
    for wi in w:
        z = mpmath.exp(1j * mpmath.mpf(wi) * T)
        Z_dI = m * (2 / mpmath.mpf(T)) * (z - 1) / (z + 1) + b
        zoh = (z + 1) / (2 * z)
        y_c = 1 / (b_c + k_c * mpmath.mpf(T) / (z - 1))
        prod = -zoh
        lhs = 2 * mpmath.re(Z_dI) * mpmath.re(y_c)
        rhs = abs(prod) + mpmath.re(prod)
        out.append(float((lhs - rhs) / (abs(lhs) + rhs)))
    return np.array(out)


def rel_margin_error(terms, idx, exact):
    re11, re22, diff = (np.asarray(t)[idx] for t in terms)
    lhs = 2 * re11 * re22
    rhs = lhs - diff
    got = diff / (np.abs(lhs) + rhs)
    return float(np.max(np.abs(got - exact) / np.maximum(np.abs(exact), 1e-300)))


def main() -> int:
    import control

    m, b, T = (tp.defaults.IMPEDANCE[k] for k in ("m", "b", "T"))
    design = tp.max_stiffness_coupling(m, b, T)
    k_c, b_c = 0.9 * design.k_c_max, design.b_c
    w = tp.w_grid(T, N, spacing="linear")

    def twoport_terms():
        return tp.llewellyn_terms(tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c).p)

    def twoport_eta():
        return tp.llewellyn_eta(tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c).p)

    p_pre = tp.impedance_interface_hybrid(w, m, b, T, k_c, b_c).p

    def twoport_terms_only():
        return tp.llewellyn_terms(p_pre)

    def control_tfs():
        dev = tp.device_tf(m, b, T)  # Z_dI and ZOH as control.tf(..., dt=T)
        y_c = control.tf(
            [1.0, -1.0], [b_c, k_c * T - b_c], dt=T
        )  # 1/Z_cI, Z_cI = (b_c (z-1) + k_c T)/(z-1)
        minus_one = control.tf([-1.0], [1.0], dt=T)
        return [dev["Z_dI"], dev["ZOH"], minus_one, y_c]

    def control_freqresp():
        entries = [tf.frequency_response(w).complex.reshape(-1) for tf in control_tfs()]
        return tp.llewellyn_terms(tp.as_matrix(*entries))

    def control_call():
        z = np.exp(1j * w * T)
        entries = [np.broadcast_to(tf(z), z.shape) for tf in control_tfs()]
        return tp.llewellyn_terms(tp.as_matrix(*entries))

    t_lib, ref = best_of(twoport_terms, 30)
    t_eta, _ = best_of(twoport_eta, 30)
    t_only, _ = best_of(twoport_terms_only, 30)
    t_fr, out_fr = best_of(control_freqresp, 5)
    t_call, out_call = best_of(control_call, 5)

    # both paths describe the same matrix; compare the normalised margin (lhs - rhs)/(|lhs| + rhs)
    # of (1) against a 50-digit mpmath evaluation at the lowest and some mid-band frequencies,
    # where the naive z - 1 of a transfer-function evaluation loses digits near DC
    idx = np.unique(np.r_[0, 1, 2, 10, 100, N // 2, N - 1])
    exact = reference_margin(w[idx], m, b, T, k_c, b_c)
    err_lib = rel_margin_error(ref, idx, exact)
    err_fr = rel_margin_error(out_fr, idx, exact)
    err_call = rel_margin_error(out_call, idx, exact)

    rows = [
        ("twoport: (9) + llewellyn_terms", t_lib, f"max rel. error {err_lib:.1e}"),
        ("twoport: (9) + llewellyn_eta", t_eta, ""),
        ("twoport: llewellyn_terms only (matrix given)", t_only, ""),
        ("python-control: 4 tf, frequency_response + terms", t_fr, f"max rel. error {err_fr:.1e}"),
        ("python-control: 4 tf, tf(z) + terms", t_call, f"max rel. error {err_call:.1e}"),
    ]
    print(f"Llewellyn margin of the impedance interface (9) on {N:,} frequencies")
    print(
        f"python {platform.python_version()}, numpy {np.__version__}, "
        f"control {control.__version__}, "
        f"{platform.machine()}; best of 30 (twoport) / 5 (python-control) runs"
    )
    print(f"{'path':52s} {'time [ms]':>10s}  note")
    for name, t, note in rows:
        print(f"{name:52s} {1e3 * t:10.2f}  {note}")
    ratio_fr = t_fr / t_lib
    ratio_call = t_call / t_lib
    ok_time = 1e3 * t_lib < TARGET_MS
    print(
        f"speed-up over python-control: {ratio_fr:.1f}x (frequency_response), "
        f"{ratio_call:.1f}x (tf(z))"
    )

    def verdict(ok):
        return "met" if ok else "MISSED"

    print(
        f"target twoport < {TARGET_MS:g} ms: {verdict(ok_time)}; "
        f"target speed-up >= {TARGET_RATIO:g}x: "
        f"{verdict(ratio_fr >= TARGET_RATIO)} against frequency_response, "
        f"{verdict(ratio_call >= TARGET_RATIO)} against calling the transfer functions at z"
    )
    print(
        "rel. error: of the normalised margin of (1) against 50-digit mpmath, "
        "at the 3 lowest, 2 low and 2 mid/high grid points"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
