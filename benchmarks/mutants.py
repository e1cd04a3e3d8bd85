"""Issue 25's mutation run: hand-made mutants that the tests must kill (``make mutants``).

Each mutant is one exact textual change of one file (``original`` must occur exactly once: a
stale entry stops the run), with the test files that must notice it.  For each, the run copies
``pkg/``, ``tests/``, ``book/_static/``, ``book/data/`` and the pytest configuration into a
temporary folder (never touching the tracked files), applies the mutant there, and runs the
listed tests against the copy (``PYTHONPATH`` the copy's ``pkg``, the copy's tests, ``-x``):
killed when they fail, survived when they pass.  The unmutated copy first runs every listed
test once (the baseline must pass, or no verdict means anything).  Prints one table row per
mutant; exits 1 if one survived.  ``--only ID[,ID...]`` runs a subset.

The last run is in benchmarks/README.md ("Mutation run").
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("pkg", "tests", "book/_static", "book/data", "pyproject.toml", "_config.yml")


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str  # relative to the repository root
    original: str
    mutant: str
    tests: tuple[str, ...]
    what: str


MUTANTS = (
    # the four
    Mutant("eta-unilateral", "pkg/twoport/llewellyn.py",
           "np.where(num >= 0, np.inf, -np.inf)", "np.where(num > 0, np.inf, -np.inf)",
           ("tests/test_mutants.py", "tests/test_llewellyn.py"),
           "llewellyn._eta: the unilateral 0/0 case read as -inf"),
    Mutant("encoder-floor", "pkg/twoport/sampled/devices.py",
           "e = round(x * q) / q - x", "e = np.floor(x * q) / q - x",
           ("tests/test_mutants.py",),
           "the encoder truncates instead of rounding (general.simulate_quantised)"),
    Mutant("settle-speed", "pkg/twoport/toy/verdict.py",
           "SETTLE_SPEED = 1e-5", "SETTLE_SPEED = 1e-4",
           ("tests/test_mutants.py",),
           "the toy verdict's rest speed 10x too high"),
    Mutant("cap-python", "pkg/twoport/toy/exact_line.py",
           "MAX_SAMPLES = 2_000_000", "MAX_SAMPLES = 2_200_000",
           ("tests/test_mutants.py",),
           "the page engine's sample cap (Python)"),
    Mutant("cap-js", "book/_static/twoport_toy.js",
           "var MAX_SAMPLES = 2000000;", "var MAX_SAMPLES = 2200000;",
           ("tests/test_mutants.py",),
           "the page engine's sample cap (the JavaScript twin)"),
    # the core
    Mutant("design-quadratic", "pkg/twoport/design.py",
           "2.0 * b - 2.0 * b_c * g,", "2.0 * b - b_c * g,",
           ("tests/test_design.py",),
           "a coefficient of the k_c quadratic of (12) halved"),
    Mutant("design-u-star", "pkg/twoport/design.py",
           "U_STAR = (math.sqrt(17.0) - 1.0) / 4.0", "U_STAR = (math.sqrt(17.0) - 1.0) / 4.01",
           ("tests/test_design.py",),
           "where the stiffest coupling is tight, off by 0.25 %"),
    Mutant("impedance-zc-sign", "pkg/twoport/impedance.py",
           "    zc += b_c\n    return zc", "    zc -= b_c\n    return zc",
           ("tests/test_impedance.py",),
           "Z_cI = k_c T/(z-1) - b_c: the damper's sign"),
    Mutant("bound-12-closed-form", "pkg/twoport/impedance.py",
           "2.0 * np.sin(0.5 * x) ** 2 * np.cos(x) / (2.0 * b)",
           "2.0 * np.sin(0.5 * x) ** 2 * np.cos(0.5 * x) / (2.0 * b)",
           ("tests/test_impedance.py",),
           "the closed form of bound (12): cos(x) -> cos(x/2)"),
    Mutant("admittance-y-ca", "pkg/twoport/admittance.py",
           "return 1.0 / b_c + integrator(z, T) / m_c", "return 1.0 / b_c - integrator(z, T) / m_c",
           ("tests/test_admittance.py",),
           "the admittance coupling's virtual mass with the wrong sign"),
    Mutant("llewellyn-lhs", "pkg/twoport/llewellyn.py",
           "return 2.0 * p[0, 0].real * p[1, 1].real, _abs_plus_re(prod), prod",
           "return 1.9 * p[0, 0].real * p[1, 1].real, _abs_plus_re(prod), prod",
           ("tests/test_llewellyn.py",),
           "condition (1)'s left side 2 Re p11 Re p22 -> 1.9 Re p11 Re p22"),
    # sampled/
    Mutant("zoh-input", "pkg/twoport/sampled/plant.py",
           "X[..., :n, n:] = B * T", "X[..., :n, n:] = B * T * 0.999",
           ("tests/test_sampled.py",),
           "the exact zero-order hold's input matrix 0.1 % short"),
    Mutant("loop-strict-radius", "pkg/twoport/sampled/loop.py",
           "bool(r < 1.0),", "bool(r <= 1.0),",
           ("tests/test_sampled.py", "tests/test_mutants.py"),
           "a closed-loop spectral radius of exactly 1 called stable"),
    # general/
    Mutant("general-a-max", "pkg/twoport/general/design.py",
           "a_max = float(np.min(2.0 * rho[q_all > 0] / q_all[q_all > 0]))",
           "a_max = float(np.median(2.0 * rho[q_all > 0] / q_all[q_all > 0]))",
           ("tests/test_general.py",),
           "the general stiffest coupling's bound taken at the median, not the minimum"),
)


def _copy(dest: Path) -> None:
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache", ".hypothesis")
    for rel in COPIED:
        src = ROOT / rel
        if src.is_dir():
            shutil.copytree(src, dest / rel, ignore=ignore)
        else:
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)


def _apply(root: Path, m: Mutant) -> None:
    path = root / m.file
    text = path.read_text(encoding="utf-8")
    count = text.count(m.original)
    if count != 1:
        sys.exit(f"mutant {m.id}: the original text occurs {count} times in {m.file} "
                 "(must be once: update benchmarks/mutants.py)")
    path.write_text(text.replace(m.original, m.mutant), encoding="utf-8")


def _pytest(root: Path, tests, stop_first: bool) -> tuple[int, float, str]:
    env = dict(os.environ, PYTHONPATH=str(root / "pkg"), MPLBACKEND="Agg",
               PYTHONDONTWRITEBYTECODE="1")
    args = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist",
            "-m", "not built_book", *tests]
    if stop_first:
        args.insert(4, "-x")
    start = time.perf_counter()
    out = subprocess.run(args, cwd=root, env=env, capture_output=True, text=True, timeout=1800)
    lines = [ln for ln in out.stdout.splitlines() if ln.strip()]
    return out.returncode, time.perf_counter() - start, lines[-1] if lines else out.stderr[-200:]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="", help="comma-separated mutant ids")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTANTS if not args.only or m.id in args.only.split(",")]
    with tempfile.TemporaryDirectory(prefix="twoport-mutants-") as tmp:
        base = Path(tmp) / "base"
        _copy(base)
        for m in chosen:  # every entry must still match before anything runs
            text = (base / m.file).read_text(encoding="utf-8")
            if text.count(m.original) != 1:
                sys.exit(f"mutant {m.id}: the original text occurs {text.count(m.original)} "
                         f"times in {m.file} (must be once: update benchmarks/mutants.py)")
        tests = sorted({t for m in chosen for t in m.tests})
        code, seconds, last = _pytest(base, tests, stop_first=False)
        print(f"baseline (no mutant): {'pass' if code == 0 else 'FAIL'} in {seconds:.0f} s: {last}")
        if code != 0:
            print("the unmutated tests fail: no verdict", file=sys.stderr)
            return 2
        print("| mutant | file | tests | result | s |\n|---|---|---|---|---|")
        survived = []
        for m in chosen:
            work = Path(tmp) / m.id
            _copy(work)
            _apply(work, m)
            code, seconds, last = _pytest(work, m.tests, stop_first=True)
            verdict = "killed" if code == 1 else ("survived" if code == 0 else f"error {code}")
            if code == 0:
                survived.append(m.id)
            names = ", ".join(Path(t).name for t in m.tests)
            print(f"| `{m.id}`: {m.what} | {m.file} | {names} | {verdict} | {seconds:.0f} |",
                  flush=True)
            shutil.rmtree(work)
    print(f"{len(chosen) - len(survived)} of {len(chosen)} killed"
          + (f"; survived: {', '.join(survived)}" if survived else ""))
    return 1 if survived else 0


if __name__ == "__main__":
    sys.exit(main())
