"""Designs out (twoport.export): the coupling (8) or (17) as difference-equation coefficients, a C
header and JSON.

Oracles: the coefficients against sympy's expansion of (8) and (17) with the rectangular rule
``s = (z - 1)/T`` in powers of ``z^-1``; the compiled C step (gcc) against the library's own
sampled controller step (:func:`twoport.sampled.controllers.step`, the true loop's controller)
over 10,000 samples of random inputs, to 1e-12.
"""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from twoport.export import c_header, coupling_difference_equation, export_json
from twoport.sampled import AdmittanceInterface, Environment, ImpedanceInterface
from twoport.sampled.controllers import step

GCC = shutil.which("gcc")
needs_gcc = pytest.mark.skipif(GCC is None, reason="gcc is not installed (.ci/run installs it)")

#: (display, coupling parameters, the library's interface and environment whose step it is)
CASES = {
    "impedance": (
        dict(display="impedance", T=1e-3, k_c=9350.561334603803, b_c=10.517609886515148),
        ImpedanceInterface(m=0.1, b=1.0, T=1e-3, k_c=9350.561334603803, b_c=10.517609886515148),
        Environment.rigid(),
    ),
    "impedance-slow": (
        dict(display="impedance", T=0.02, k_c=150.0, b_c=0.75),
        ImpedanceInterface(m=2.0, b=5.0, T=0.02, k_c=150.0, b_c=0.75),
        Environment.rigid(),
    ),
    "admittance": (
        dict(display="admittance", T=1e-3, m_c=5.0, b_c=2857.142857142858),
        AdmittanceInterface(
            m=0.1, b=1.0, T=1e-3, K_p=20.0, K_i=0.0, m_c=5.0, b_c=2857.142857142858
        ),
        Environment.free(),
    ),
    "admittance-damper": (
        dict(display="admittance", T=1e-3, m_c=np.inf, b_c=3950.0),
        AdmittanceInterface(m=0.1, b=1.0, T=1e-3, K_p=20.0, K_i=500.0, m_c=np.inf, b_c=3950.0),
        Environment.free(),
    ),
}


def _design(name):
    return coupling_difference_equation(**CASES[name][0])


def _sympy_coefficients(display, T, b_c, k_c=0.0, m_c=np.inf):
    """(b, a) of (8) or (17) with s = (z - 1)/T, in powers of q = 1/z, a[0] = 1 (sympy)."""
    q, s = sp.symbols("q s")
    T, b_c, k_c = sp.Rational(T), sp.Rational(b_c), sp.Rational(k_c)
    if display == "impedance":
        expr = b_c + k_c / s  # (8)
    else:
        expr = 1 / b_c + (0 if m_c == np.inf else 1 / (sp.Rational(m_c) * s))  # (17)
    num, den = sp.fraction(sp.together(expr.subs(s, (1 / q - 1) / T)))
    num, den = sp.Poly(sp.expand(num), q), sp.Poly(sp.expand(den), q)
    a0 = den.coeff_monomial(1)
    order = max(num.degree(), den.degree())
    b = [float(num.coeff_monomial(q**i) / a0) for i in range(order + 1)]
    a = [float(den.coeff_monomial(q**i) / a0) for i in range(order + 1)]
    return b, a


@pytest.mark.parametrize("name", CASES)
def test_the_coefficients_are_the_papers_coupling(name):
    d = _design(name)
    b, a = _sympy_coefficients(**CASES[name][0])
    np.testing.assert_allclose(d["b"], b, rtol=1e-13, atol=0)
    np.testing.assert_allclose(d["a"], a, rtol=1e-13, atol=0)


def test_the_impedance_coupling_in_closed_form():
    # (8): F[k] = F[k-1] + b_c v[k] + (k_c T - b_c) v[k-1]
    d = coupling_difference_equation("impedance", T=1e-3, b_c=10.0, k_c=8000.0)
    assert (d["b"], d["a"]) == ([10.0, 8.0 - 10.0], [1.0, -1.0])
    assert d["T"] == 1e-3 and d["k_c"] == 8000.0 and d["b_c"] == 10.0


def _library_run(name, inputs):
    """The library's sampled controller over ``inputs`` (rows x, v, F): the coupling's output."""
    _, iface, env = CASES[name]
    from twoport.sampled.controllers import controller_layout

    xc = np.zeros(len(controller_layout(iface, env)))
    out = np.empty(len(inputs))
    for k, y in enumerate(inputs):
        xc, u, ve = step(iface, env, xc, y)
        out[k] = u if iface.display == "impedance" else ve
    return out


def _c_run(name, u, tmp_path):
    """The exported header's step, compiled with gcc, over the inputs ``u`` (exact decimal I/O)."""
    (tmp_path / "twoport_coupling.h").write_text(c_header(_design(name)))
    (tmp_path / "run.c").write_text(
        '#include <stdio.h>\n#include <stdlib.h>\n#include "twoport_coupling.h"\n'
        "int main(void) {\n"
        "    twoport_coupling_state s;\n"
        "    char line[64];\n"
        "    twoport_coupling_init(&s);\n"
        "    while (fgets(line, sizeof line, stdin)) {\n"
        '        printf("%.17g\\n", twoport_coupling_step(&s, strtod(line, NULL)));\n'
        "    }\n"
        "    return 0;\n"
        "}\n"
    )
    exe = tmp_path / "run"
    subprocess.run(
        [GCC, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", exe, "run.c"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
        text=True,
    )
    text = "".join(f"{float(x)!r}\n" for x in u)
    r = subprocess.run([exe], input=text, capture_output=True, text=True, check=True)
    return np.array([float(x) for x in r.stdout.split()])


@needs_gcc
@pytest.mark.parametrize("name", CASES)
def test_the_c_step_equals_the_librarys_step_over_10000_samples(name, tmp_path):
    rng = np.random.default_rng(27)
    inputs = rng.normal(size=(10_000, 3))  # x, v, F_meas: each controller reads its own
    want = _library_run(name, inputs)
    column = 1 if CASES[name][1].display == "impedance" else 2
    got = _c_run(name, inputs[:, column], tmp_path)
    assert got.shape == want.shape
    scale = np.max(np.abs(want))
    assert np.max(np.abs(got - want)) <= 1e-12 * scale, np.max(np.abs(got - want)) / scale


@needs_gcc
def test_every_header_compiles_as_c99_without_warnings(tmp_path):
    for name in CASES:
        (tmp_path / f"{name}.h").write_text(c_header(_design(name), prefix="dev_" + name[:3]))
        (tmp_path / "main.c").write_text(f'#include "{name}.h"\nint main(void) {{ return 0; }}\n')
        r = subprocess.run(
            [GCC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-c", "main.c"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
        )
        assert r.returncode == 0, r.stderr


def test_a_prefix_must_be_a_c_identifier():
    with pytest.raises(ValueError, match="prefix must be a C identifier"):
        c_header(_design("impedance"), prefix="my-coupling")


def test_the_json_export_holds_the_coefficients():
    d = _design("admittance-damper")
    doc = json.loads(export_json(d))
    assert doc["b"] == [1 / 3950.0] and doc["a"] == [1.0]
    assert doc["m_c"] is None and doc["display"] == "admittance"


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "twoport", *args], capture_output=True, text=True
    )


DEVICE = ["--m", "0.1", "--b", "1", "--T", "0.001"]


def test_the_cli_exports_the_designed_coupling():
    summary = json.loads(_cli("design", "impedance", *DEVICE).stdout)
    r = _cli("design", "impedance", *DEVICE, "--export", "json")
    assert r.returncode == 0 and r.stderr == ""
    doc = json.loads(r.stdout)
    assert (doc["k_c"], doc["b_c"]) == (summary["k_c_max"], summary["b_c"])
    b, a = _sympy_coefficients("impedance", 1e-3, summary["b_c"], summary["k_c_max"])
    np.testing.assert_allclose(doc["b"], b, rtol=1e-13)
    assert doc["a"] == a
    header = _cli("design", "impedance", *DEVICE, "--export", "c").stdout
    want = coupling_difference_equation("impedance", 1e-3, doc["b_c"], doc["k_c"])
    assert header == c_header(want)
    adm = [*DEVICE, "--k-p", "20", "--k-i", "0", "--m-c", "5"]
    summary = json.loads(_cli("design", "admittance", *adm).stdout)
    doc = json.loads(_cli("design", "admittance", *adm, "--export", "json").stdout)
    assert (doc["m_c"], doc["b_c"]) == (5.0, summary["b_c_min"])


def test_an_infeasible_design_or_an_unknown_format_exits_2_with_one_line():
    r = _cli("design", "impedance", "--m", "0.1", "--b", "0", "--T", "0.001", "--export", "c")
    assert (r.returncode, r.stdout) == (2, "")
    assert r.stderr.startswith("error: no coupling to export: b = 0") and r.stderr.count("\n") == 1
    r = _cli("design", "impedance", *DEVICE, "--export", "matlab")
    assert (r.returncode, r.stdout, r.stderr) == (
        2,
        "",
        "error: --export must be c or json, got 'matlab'\n",
    )
