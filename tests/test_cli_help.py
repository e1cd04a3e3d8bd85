"""Help with units: every flag of every subcommand's ``--help`` says what it is; a physical
parameter's names its symbol, unit and range, and the range it states is the one the command
line accepts (probed at both ends: 0, inf, and a value just inside)."""

import re
import subprocess
import sys

import pytest

from twoport import _validate as v
from twoport import cli

#: The library's symbol and unit of each command-line parameter (the gains are upper case there).
SYMBOL = {"m": "m", "b": "b", "T": "T", "b_c": "b_c", "k_c": "k_c", "k_p": "K_p", "k_i": "K_i"}
SYMBOL["m_c"] = "m_c"


def _leaves(parser, path=()):
    """(command path, parser) of every subcommand that takes options."""
    subs = [a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction"]
    if not subs:
        yield path, parser
        return
    for name, sp in subs[0].choices.items():
        yield from _leaves(sp, path + (name,))


LEAVES = list(_leaves(cli._build_parser()))
FLAGS = [
    (path, action)
    for path, p in LEAVES
    for action in p._actions
    if action.option_strings and action.dest != "help"
]


def test_the_walk_finds_every_subcommand():
    assert {" ".join(p) for p, _ in LEAVES} == {
        "design impedance",
        "design admittance",
        "check impedance",
        "check admittance",
        "figures",
        "atlas impedance",
        "atlas admittance",
    }


@pytest.mark.parametrize(
    "path, action", FLAGS, ids=[f"{' '.join(p)} {a.option_strings[0]}" for p, a in FLAGS]
)
def test_every_flag_has_help_and_a_parameter_names_symbol_unit_and_range(path, action):
    assert action.help and len(action.help) > 10
    if action.dest in SYMBOL:
        unit = v.PARAMETERS[SYMBOL[action.dest]][1]
        assert action.help.startswith(f"{SYMBOL[action.dest]}, the ")
        assert re.search(r"in [\[(]0, inf[\])] " + re.escape(unit) + r"(;|$)", action.help)


def test_every_help_ends_with_how_numbers_are_written():
    for path, _ in LEAVES:
        r = subprocess.run(
            [sys.executable, "-m", "twoport", *path, "--help"], capture_output=True, text=True
        )
        assert r.returncode == 0 and r.stderr == ""
        text = " ".join(r.stdout.split())
        assert "SI units, 0 or magnitudes in [1e-20, 1e20]" in text


#: A valid command line per subcommand, each value inside every range.
BASE = {
    ("design", "impedance"): dict(m="0.1", b="1", T="0.001", b_c="10"),
    ("design", "admittance"): dict(m="0.1", b="1", T="0.001", k_p="20", k_i="500", m_c="inf"),
    ("check", "impedance"): dict(m="0.1", b="1", T="0.001", k_c="8000", b_c="10"),
    ("check", "admittance"): dict(
        m="0.1", b="1", T="0.001", k_p="20", k_i="500", m_c="inf", b_c="4000"
    ),
    ("atlas", "impedance"): dict(m="0.1", b="1", T="0.001", k_c="8000", b_c="10"),
    ("atlas", "admittance"): dict(
        m="0.1", b="1", T="0.001", k_p="20", k_i="500", m_c="inf", b_c="4000"
    ),
}
PARAMS = [
    (path, a) for path, a in FLAGS if a.dest in SYMBOL and tuple(path) in BASE
]


def _refused(path, name, value, tmp_path):
    """Whether the command line refuses ``value`` for the parameter ``name`` (naming it)."""
    args = dict(BASE[tuple(path)], **{name: value})
    argv = list(path)
    for k, x in args.items():
        argv += [cli._FLAG[k], x]
    if path[0] == "atlas":
        argv += ["--out", str(tmp_path / "a.npz"), "--plan"]
    try:
        cli.run(argv)
    except (cli.UsageError, ValueError) as e:
        assert cli._FLAG[name] in str(e) or SYMBOL[name] in str(e), str(e)
        return True
    return False


@pytest.mark.parametrize(
    "path, action", PARAMS, ids=[f"{' '.join(p)} {a.option_strings[0]}" for p, a in PARAMS]
)
def test_the_stated_range_is_the_accepted_one(path, action, tmp_path):
    lo, hi = re.search(r"in ([\[(])0, inf([\])])", action.help).groups()
    name = action.dest
    assert _refused(path, name, "0", tmp_path) == (lo == "(")
    assert _refused(path, name, "inf", tmp_path) == (hi == ")")
    assert _refused(path, name, "-1", tmp_path)
    assert not _refused(path, name, "0.5", tmp_path)
