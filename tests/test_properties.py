"""Property tests of the robustness contract (issue 12), over the core API and the CLI.

For any input, including 0, negatives, subnormals, 1e-310, 1e308, inf, nan,
strings and None, a public function either raises the contracted clear error
(a ValueError or TypeError whose message names a parameter) or returns a
finite, valid answer: never NaN, never an internal exception type
(LinAlgError, ZeroDivisionError, OverflowError, IndexError, AxisError,
AttributeError), never a RuntimeWarning (pytest turns those into errors).
The CLI, called in-process, exits 0 with one strict JSON line, or 2 with one
line on stderr and nothing on stdout.

A fixed profile (derandomize, bounded examples, tests/_hypothesis_profiles.py): the module runs
in about 30 s on one core; ``make hypothesis`` gives it the big budget.  The domain band of
:mod:`twoport._validate` is sampled at its edges too (``MAG_MIN``, ``MAG_MAX``), where the
arithmetic must still be exact to rounding.
"""

import contextlib
import io
import json
import math
import re

import numpy as np
import pytest
import _hypothesis_profiles
from hypothesis import given
from hypothesis import strategies as st

import twoport as tp
from twoport import _validate, cli

#: 250 examples per property under ``make test``, 6,000 under ``make hypothesis``.
PROFILE = _hypothesis_profiles.PROFILE

EDGES = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    5e-324,
    1e-310,
    1e-300,
    1e-21,
    _validate.MAG_MIN,
    1e-3,
    0.1,
    20.0,
    500.0,
    1e6,
    _validate.MAG_MAX,
    1e21,
    1e150,
    1e306,
    1e308,
    math.inf,
    -math.inf,
    math.nan,
]

#: A parameter value: edge magnitudes, any float, and a few non-numbers.
ANY = st.one_of(
    st.sampled_from(EDGES),
    st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
    st.sampled_from([None, "5000", "x", True, 1j, [1.0]]),
)
#: A value inside the domain band, log-uniform, with its edges.
IN = st.one_of(
    st.sampled_from([_validate.MAG_MIN, _validate.MAG_MAX, 1e-3, 0.1, 1.0, 20.0]),
    st.floats(-20.0, 20.0).map(lambda e: 10.0**e),
)
#: A value inside the band or 0.
IN0 = st.one_of(IN, st.just(0.0))
#: Mostly good values, sometimes anything: so that most calls get past the first check.
MOSTLY = st.one_of(IN, IN, IN, ANY)
MOSTLY0 = st.one_of(IN0, IN0, IN0, ANY)

#: The strategy of each device and coupling parameter, from its domain in
#: twoport._validate.PARAMETERS: MOSTLY where the domain is positive, MOSTLY0 where it includes 0,
#: and inf besides where it includes inf (m_c, the pure damper).
_STRATEGY_OF_DOMAIN = {
    _validate.positive: MOSTLY,
    _validate.nonnegative: MOSTLY0,
    _validate.positive_or_inf: st.one_of(st.just(math.inf), MOSTLY),
}
PARAMETERS = {name: _STRATEGY_OF_DOMAIN[check] for name, (check, _) in _validate.PARAMETERS.items()}


def given_parameters(*names, **strategies):
    """``@given`` with the :data:`PARAMETERS` strategy of each of ``names``, in that order, then
    ``strategies`` (another strategy for a parameter, or a further argument)."""
    return given(**{name: PARAMETERS[name] for name in names}, **strategies)


INTERNAL = (
    ArithmeticError,
    IndexError,
    AttributeError,
    KeyError,
    np.linalg.LinAlgError,
    np.exceptions.AxisError,
    RuntimeWarning,
)
NAMES = (
    "m",
    "b",
    "T",
    "k_c",
    "b_c",
    "K_p",
    "K_i",
    "m_c",
    "K",
    "B",
    "w",
    "w_min",
    "w_min_hz",
    "n",
    "tol",
    "z",
    "s",
    "p",
    "x",
    "tp",
    "zw",
    "u",
    "m_c_grid",
    "values",
    "vary",
    "Z_L",
    "Y_L",
    # twoport.general (tests/test_properties_general.py)
    "device",
    "delay",
    "velocity",
    "num",
    "den",
    "A",
    "C",
    "D",
    "f_hz",
    "Y",
    "admittance",
    "state_space",
    "frd",
)
_NAMED = re.compile(r"(?<![A-Za-z0-9_])(" + "|".join(map(re.escape, NAMES)) + r")(?![A-Za-z0-9_])")


def _finite(x):
    """Every number inside a result (dataclasses, tuples, dicts, arrays) is finite, or +-inf
    where allowed."""
    if isinstance(x, (bool, str)) or x is None:
        return True
    if isinstance(x, dict):
        return all(_finite(v) for v in x.values())
    if isinstance(x, (list, tuple)):
        return all(_finite(v) for v in x)
    if hasattr(x, "__dataclass_fields__"):
        return all(_finite(getattr(x, f)) for f in x.__dataclass_fields__)
    a = np.asarray(x)
    if a.dtype == object:
        return all(_finite(v) for v in a.ravel())
    return not np.any(np.isnan(a))


def _contract(call, *args):
    """Run ``call(*args)``: a clear error naming a parameter, or an answer without NaN."""
    try:
        out = call(*args)
    except Exception as e:  # noqa: BLE001 - sorted below
        # LinAlgError and AxisError are ValueErrors too: test for the internal types first.
        if isinstance(e, INTERNAL) or not isinstance(e, (ValueError, TypeError)):
            raise AssertionError(f"{call.__name__}{args} raised {type(e).__name__}: {e}") from e
        assert _NAMED.search(str(e)), f"{call.__name__}{args}: the message names no parameter: {e}"
        return None
    if hasattr(out, "feasible") and not out.feasible:
        assert out.reason, f"{call.__name__}{args}: infeasible without a reason"
        return out
    assert _finite(out), f"{call.__name__}{args} returned NaN: {out!r}"
    return out


# ----------------------------------------------------------------- core API


@PROFILE
@given_parameters("m", "b", "T", "b_c")
def test_design_impedance(m, b, T, b_c):
    d = _contract(tp.design_impedance, m, b, T, b_c)
    if d is not None and d.feasible:
        assert 0 <= d.k_c_min <= d.k_c_max < math.inf and d.worst_w >= 0


@PROFILE
@given_parameters("m", "b", "T")
def test_max_stiffness_coupling(m, b, T):
    d = _contract(tp.max_stiffness_coupling, m, b, T)
    if d is not None and d.feasible:
        assert 0 <= d.k_c_min <= d.k_c_max < math.inf


@PROFILE
@given_parameters("m", "b", "T", "K_p", "K_i", "m_c")
def test_design_admittance(m, b, T, K_p, K_i, m_c):
    d = _contract(tp.design_admittance, m, b, T, K_p, K_i, m_c)
    if d is not None and d.feasible:
        assert 0 <= d.b_c_min <= d.b_c_max  # 0 without a controller (K_p = K_i = 0)


@PROFILE
@given_parameters("m", "b", "T", "k_c", "b_c")
def test_check_impedance(m, b, T, k_c, b_c):
    r = _contract(tp.check_impedance, m, b, T, k_c, b_c, 64)
    if r is not None:
        assert isinstance(r.unconditionally_stable, bool) and r.worst_w >= 0


@PROFILE
@given_parameters("m", "b", "T", "K_p", "K_i", "m_c", b_c=MOSTLY)
def test_check_admittance(m, b, T, K_p, K_i, m_c, b_c):
    _contract(tp.check_admittance, m, b, T, K_p, K_i, m_c, b_c, 64)


@PROFILE
@given_parameters("m", "b", "T", "K_p", "K_i")
def test_display_limits_and_poles(m, b, T, K_p, K_i):
    _contract(tp.inner_loop_poles, m, b, T, K_p, K_i)
    _contract(tp.bound_21_dc_limit, b, T, K_p, K_i)
    _contract(tp.bound_21_nyquist_limit, m, b, T, K_p, K_i)


@PROFILE
@given_parameters("m", "b", "T", "k_c", "b_c", "K_p", "K_i", "m_c", f=st.floats(1e-15, 1 - 1e-15))
def test_frequency_responses_at_any_point_of_the_band(m, b, T, k_c, b_c, K_p, K_i, m_c, f):
    """Each response at w = f pi/T, f anywhere in the band (the edges of the band included)."""
    try:
        w = np.array([f * math.pi / float(T)])
    except (TypeError, ValueError, ZeroDivisionError, OverflowError):
        w = np.array([1.0])
    for call, args in [
        (tp.conditions_10_11, (w, m, b, T, k_c, b_c)),
        (tp.bound_12, (w, m, b, T)),
        (tp.conditions_19_20, (w, m, b, T, K_p, K_i, m_c, b_c)),
        (tp.bound_21, (w, m, b, T, K_p, K_i)),
        (tp.impedance_zwidth, (w, m, b, T, k_c, b_c)),
        (tp.admittance_zwidth, (w, m, b, T, K_p, K_i, m_c, b_c)),
    ]:
        out = _contract(call, *args)
        if out is not None and call in (tp.impedance_zwidth, tp.admittance_zwidth):
            assert not np.any(np.isnan(out.Z_free)) and not np.any(np.isnan(out.Z_rigid))


@PROFILE
@given(
    p=st.lists(
        st.one_of(st.sampled_from(EDGES), st.floats(allow_subnormal=True)), min_size=8, max_size=8
    ),
    w=st.one_of(st.just([1.0]), st.lists(st.sampled_from(EDGES), max_size=2)),
    tol=st.one_of(st.just(1e-12), st.sampled_from(EDGES)),
)
def test_llewellyn_on_any_matrix(p, w, tol):
    m = np.empty(4, dtype=complex)  # (1j * inf would be nan + inf j: set the parts)
    m.real, m.imag = p[0::2], p[1::2]
    m = m.reshape(2, 2, 1)
    r = _contract(tp.llewellyn_test, m, w, tol)
    if r is not None:
        assert not math.isnan(r.eta_min) and math.isfinite(r.worst_w)
    for call in (tp.llewellyn_eta, tp.llewellyn_margin, tp.llewellyn_ratio, tp.z2y, tp.z2h):
        _contract(call, m)


@PROFILE
@given(x=ANY, T=MOSTLY)
def test_substitutions(x, T):
    z = (
        x
        if isinstance(x, (str, list)) or x is None
        else np.array([complex(x) if not isinstance(x, complex) else x])
    )
    for call, args in [
        (tp.tustin, (z, T)),
        (tp.rectangular, (z, T)),
        (tp.integrator, (z, T)),
        (tp.ZOH, (z,)),
        (tp.Z_dI, (z, 0.1, 1.0, T)),
        (tp.Y_dI, (z, 0.1, 1.0, T)),
        (tp.Z_cA, (z, 0.5, 3.0, T)),
        (tp.w_grid, (T, 8)),
        (tp.zoh_exact, (z, T)),
    ]:
        _contract(call, *args)


# --------------------------------------------------------------------- CLI


def _cli(argv):
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        rc = cli.main(argv)
    return rc, o.getvalue(), e.getvalue()


#: Command-line text: numbers at every magnitude, in several spellings, and junk.
TEXT = st.one_of(
    st.sampled_from(EDGES).map(repr),
    st.floats().map(repr),
    st.sampled_from(
        [
            "0.1",
            "1",
            "1e-3",
            "+1",
            "inf",
            "-inf",
            "nan",
            "1_0",
            "\u0663",
            "0x10",
            "",
            "1e999",
            "-0",
            "5e-324",
            "1e-310",
            ".5",
            "5.",
            "--m",
            " 1",
        ]
    ),
)


def _check_cli(argv):
    rc, out, err = _cli(argv)
    assert rc in (0, 2), (argv, rc, err)
    if rc == 0:
        assert err == "", (argv, err)

        def bad_constant(c):
            raise AssertionError(f"{argv}: non-standard JSON constant {c}")

        assert len(out.splitlines()) == 1, (argv, out)
        json.loads(out, parse_constant=bad_constant)
    else:
        assert out == "", (argv, out)
        assert len(err.splitlines()) == 1 and err.startswith("error: "), (argv, err)
        assert "Traceback" not in err


@PROFILE
@given(m=TEXT, b=TEXT, T=TEXT, b_c=st.one_of(st.none(), TEXT))
def test_cli_design_impedance(m, b, T, b_c):
    argv = ["design", "impedance", "--m", m, "--b", b, "--T", T]
    _check_cli(argv + ([] if b_c is None else ["--b-c", b_c]))


@PROFILE
@given(m=TEXT, b=TEXT, T=TEXT, k_p=TEXT, k_i=TEXT, m_c=TEXT, b_c=TEXT)
def test_cli_admittance(m, b, T, k_p, k_i, m_c, b_c):
    adm = ["--m", m, "--b", b, "--T", T, "--k-p", k_p, "--k-i", k_i, "--m-c", m_c]
    _check_cli(["design", "admittance", *adm])
    _check_cli(["check", "admittance", *adm, "--b-c", b_c])


@PROFILE
@given(m=TEXT, b=TEXT, T=TEXT, k_c=TEXT, b_c=TEXT, repeat=st.booleans())
def test_cli_check_impedance(m, b, T, k_c, b_c, repeat):
    argv = ["check", "impedance", "--m", m, "--b", b, "--T", T, "--k-c", k_c, "--b-c", b_c]
    if repeat:
        argv += ["--m", "0.1"]
    _check_cli(argv)


@pytest.mark.parametrize(
    "argv", [[], ["design"], ["check", "impedance"], ["--m"], ["figures", "--out"]]
)
def test_cli_incomplete_commands(argv):
    _check_cli(argv)
