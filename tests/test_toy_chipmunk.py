"""The toy's guard on pymunk's private C module (twoport.toy.chipmunk): checked when first loaded.

A pymunk whose ``_chipmunk`` lacks a C function, type or private attribute the engine uses is
refused with one line naming what is missing and the supported versions, the range the ``toy``
and ``notebook`` extras pin; the installed pymunk passes the check and is in that range.
"""

import ast
import os
import subprocess
import sys
import textwrap
import tomllib
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.version import Version

from twoport.toy import chipmunk

ROOT = Path(__file__).resolve().parents[1]


def _engine_uses():
    """The ``lib.cp*`` functions and ``ffi.new``/``ffi.callback`` types the toy's code names."""
    functions, types = set(), set()
    for name in ("engine.py", "chipmunk.py"):
        tree = ast.parse((ROOT / "pkg" / "twoport" / "toy" / name).read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("cp"):
                functions.add(node.attr)
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Attribute)
                and node.func.attr in ("new", "callback")
                and node.args
                and isinstance(node.args[0], ast.Constant)
            ):
                types.add(node.args[0].value)
    return functions, types


def test_the_guard_lists_every_c_function_and_type_the_engine_uses():
    functions, types = _engine_uses()
    assert functions == set(chipmunk.FUNCTIONS)
    assert types == set(chipmunk.TYPES)


def test_the_extras_pin_the_supported_range_and_the_installed_pymunk_is_in_it():
    pymunk = pytest.importorskip("pymunk")
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"][
        "optional-dependencies"
    ]
    for extra in ("toy", "notebook"):
        (req,) = [Requirement(r) for r in extras[extra] if Requirement(r).name == "pymunk"]
        assert str(req.specifier) == str(Requirement(f"pymunk{chipmunk.SUPPORTED}").specifier)
        assert Version(pymunk.version) in req.specifier
    ffi, lib, hits = chipmunk.c_api(0.004)  # the real module passes the check
    assert all(callable(getattr(lib, f)) for f in chipmunk.FUNCTIONS)


_FAKE = '''
version = "8.0.0"
class Space:
    def __init__(self):
        self._space = object()
class Body:
    def __init__(self, mass=0.0, moment=0.0, body_type=0):
        pass  # the engine uses no private Body attribute (it integrates the device itself)
'''

_FAKE_CHIPMUNK = '''
class _Lib:
    pass
lib = _Lib()
for _name in {functions!r}:
    if _name != "cpSpaceSegmentQueryFirst":
        setattr(lib, _name, print)
class ffi:
    @staticmethod
    def typeof(t):
        if t == "cpSpacePointQueryFunc":
            raise TypeError("unknown type")
        return t
'''


def test_a_pymunk_with_another_private_api_is_refused_in_one_line(tmp_path):
    fake = tmp_path / "pymunk"
    fake.mkdir()
    (fake / "__init__.py").write_text(_FAKE)
    (fake / "_chipmunk.py").write_text(_FAKE_CHIPMUNK.format(functions=chipmunk.FUNCTIONS))
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), str(ROOT / "pkg")])
    want = (
        "twoport.toy supports pymunk >=7,<8 (found 8.0.0, whose private C module lacks "
        "cpSpaceSegmentQueryFirst, cpSpacePointQueryFunc): pip install 'pymunk>=7,<8'"
    )
    r = subprocess.run(
        [sys.executable, "-m", "twoport.toy", "--frames", "2"],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=120,
    )
    assert (r.returncode, r.stdout, r.stderr) == (2, "", f"error: {want}\n")
    code = textwrap.dedent("""
        from twoport import toy
        try:
            toy.Engine(toy.Scenario(hand=((0.0, -0.02, 0.0),)))
        except ImportError as e:
            print(e)
    """)
    r = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path
    )
    assert (r.returncode, r.stdout.strip()) == (0, want), r.stderr
