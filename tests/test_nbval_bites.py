"""The notebook checks bite, and the committed notebooks are clean.

Every chapter prints its key numbers in cells tagged ``nbval-check-output``
(or marked ``# NBVAL_CHECK_OUTPUT``; the tag keeps the marker out of the book)
and ``pytest --nbval-lax`` re-executes the notebook and compares those
outputs with the stored ones.  That comparison is only worth something if
it fails when a number changes, so here a copy of a chapter with one
stored digit changed is run through nbval in a subprocess and must fail,
while the unmodified copy must pass.  CI compares the executions the book build stored instead
of executing each notebook a second time (tests/_nbval_replay.py, ``TWOPORT_NBVAL_REPLAY``):
the same copies go through nbval with that plugin, over a jupyter-cache holding an execution of
the unmodified copy, and the changed digit must fail there too, as must a notebook whose code
has no execution in the cache and one whose execution is older than the library.

The remaining tests inspect every committed notebook in ``book/``: at least
one checked cell (each with an output), no error or stderr outputs, every
code cell executed, and no SVG images (the book is PNG only).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
BOOK = ROOT / "book"
SANITIZE = ROOT / "tests" / "sanitize.cfg"
MARK = "# NBVAL_CHECK_OUTPUT"

NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
# Chapter used for the bite test: the cheapest to execute up to its first checked number (the
# environment's pins: no search, no plot, no python-control, whose import alone costs 2.5 s).  One
# chapter suffices to show the mechanism; each nbval run costs a kernel start and an execution.
BITE_CHAPTERS = [BOOK / "reproducing.ipynb"]


def _read(path: Path):
    return nbformat.read(path, as_version=4)


TAG = "nbval-check-output"  # nbval's cell tag: the same as MARK, but invisible in the book


def _is_checked(cell) -> bool:
    return cell.cell_type == "code" and (TAG in cell.metadata.get("tags", [])
                                         or cell.source.lstrip().splitlines()[:1] == [MARK])


def _change_one_digit(nb) -> tuple[str, int]:
    """Change the first digit of the first stream output of a checked cell, in place.

    Returns a description of the change and the index of its cell.  The digit is
    taken from text that the sanitizers in tests/sanitize.cfg leave alone (not a
    hex address).
    """
    for index, cell in enumerate(nb.cells):
        if not _is_checked(cell):
            continue
        for out in cell.get("outputs", []):
            if out.get("output_type") != "stream" or out.get("name") != "stdout":
                continue
            text = out["text"]
            for m in re.finditer(r"\d", text):
                if re.search(r"0x[0-9a-fA-F]*$", text[: m.start() + 1]):
                    continue
                new_digit = str((int(m.group()) + 1) % 10)
                out["text"] = text[: m.start()] + new_digit + text[m.end() :]
                line = out["text"].splitlines()[text.count("\n", 0, m.start())]
                return f"cell {index}: {m.group()} -> {new_digit} in line {line!r}", index
    raise AssertionError("no digit found in the stdout of any checked cell")


def _run_nbval(notebooks: list[Path], workdir: Path, replay: Path | None = None
               ) -> subprocess.CompletedProcess:
    """Run nbval on ``notebooks`` (in one folder) with an explicit, minimal configuration.

    An empty ini file passed with ``-c`` keeps the repository's pyproject
    addopts out; the options that matter are given explicitly (the same as
    the repository's, with the sanitizer file by absolute path).  With ``replay`` (a
    jupyter-cache folder), as ``make test`` runs in CI: the plugin tests/_nbval_replay.py, which
    replays the executions stored there instead of executing the notebooks.
    """
    ini = workdir / "pytest.ini"
    ini.write_text("[pytest]\n", encoding="utf-8")
    cmd = [
        sys.executable,
        "-m",
        "pytest",
        "-c",
        str(ini),
        "--rootdir",
        str(workdir),
        "--nbval-lax",
        "--nbval-current-env",
        "--nbval-sanitize-with",
        str(SANITIZE),
        "-p",
        "no:cacheprovider",
        "-W",
        "error::RuntimeWarning",
        "-q",
        "-rfE",
        *[str(nb) for nb in notebooks],
    ]
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("TWOPORT_NBVAL_REPLAY", None)
    if replay is not None:
        # as the Makefile's test target loads it (tests/ is a folder of the repository's root)
        cmd[3:3] = ["-p", "tests._nbval_replay"]
        paths = [str(ROOT), *filter(None, [env.get("PYTHONPATH")])]
        env.update(TWOPORT_NBVAL_REPLAY=str(replay), PYTHONPATH=os.pathsep.join(paths))
    return subprocess.run(
        cmd, cwd=notebooks[0].parent, env=env, capture_output=True, text=True, timeout=600
    )


def _copy(src: Path, tmp_path: Path, nb=None, name: str | None = None) -> Path:
    # Keep the book layout (book/<name>.ipynb next to figures/ and the pins the reproducing
    # chapter reads) so relative paths still work.
    (tmp_path / "book").mkdir(exist_ok=True)
    for name_ in ("figures", "requirements.txt", "runtime.txt"):
        link = tmp_path / name_
        if not link.exists() and (ROOT / name_).exists():
            link.symlink_to(ROOT / name_, target_is_directory=(ROOT / name_).is_dir())
    dst = tmp_path / "book" / (name or src.name)
    nbformat.write(nb if nb is not None else _read(src), dst)
    return dst


@pytest.fixture(scope="module")
def bite_run(tmp_path_factory):
    """One nbval process over two copies of each bite chapter: ``<name>.ipynb`` unmodified and
    ``<name>_bitten.ipynb`` with one stored digit changed (one kernel start and one pytest start
    fewer than two separate runs).  Both copies end with the cell whose digit changed: the
    cells after it cannot change the verdict, and the suite runs the whole chapter anyway.
    Returns (process, {chapter: description of the change})."""
    tmp_path = tmp_path_factory.mktemp("bites")
    changes, paths = {}, []
    for chapter in BITE_CHAPTERS:
        assert chapter.exists(), f"{chapter} is missing"
        nb = _read(chapter)
        changes[chapter], index = _change_one_digit(nb)
        same = _read(chapter)
        same.cells, nb.cells = same.cells[: index + 1], nb.cells[: index + 1]
        paths.append(_copy(chapter, tmp_path, same))
        paths.append(_copy(chapter, tmp_path, nb, name=f"{chapter.stem}_bitten.ipynb"))
    return _run_nbval(paths, tmp_path), changes


def _failed(report: str) -> list[str]:
    """The node ids nbval reports as failed (``-rfE``'s short summary; errors are ERROR lines)."""
    return re.findall(r"^FAILED (\S+)", report, flags=re.M)


@pytest.mark.parametrize("chapter", BITE_CHAPTERS, ids=lambda p: p.stem)
def test_unmodified_copy_passes_nbval(chapter, bite_run):
    result, _ = bite_run
    report = result.stdout + result.stderr
    assert re.search(r"\b\d+ passed\b", report), report
    assert not [f for f in _failed(report) if f"{chapter.name}::" in f], report


@pytest.mark.parametrize("chapter", BITE_CHAPTERS, ids=lambda p: p.stem)
def test_one_changed_digit_fails_nbval(chapter, bite_run):
    result, changes = bite_run
    change = changes[chapter]
    report = result.stdout + result.stderr
    # Exit code 1 = tests ran and some failed (not a usage or collection error).
    assert result.returncode == 1, f"{change}\n{report}"
    failed = _failed(report)
    assert len(failed) == len(BITE_CHAPTERS), f"{change}\n{report}"
    assert [f for f in failed if f"{chapter.stem}_bitten.ipynb::" in f], f"{change}\n{report}"
    assert "Cell outputs differ" in report, f"{change}\n{report}"


@pytest.fixture(scope="module")
def replay_run(tmp_path_factory):
    """The copies of :func:`bite_run` (as ``<name>.ipynb`` and ``<name>_bitten.ipynb``) and a
    third, ``<name>_other_code.ipynb``, with one code cell changed, through nbval with the replay
    plugin, as ``make test`` runs in CI, over a jupyter-cache holding one execution: the
    unmodified copy's (its committed outputs; that they are what an execution gives is what
    :func:`bite_run`'s fresh kernel shows, and in CI the cache holds the book build's own).
    Returns (process, {chapter: description of the change})."""
    from jupyter_cache import get_cache

    tmp_path = tmp_path_factory.mktemp("replay")
    cache = get_cache(tmp_path / "cache")
    changes, paths = {}, []
    for chapter in BITE_CHAPTERS:
        nb = _read(chapter)
        changes[chapter], index = _change_one_digit(nb)
        same, other = _read(chapter), _read(chapter)
        same.cells, nb.cells, other.cells = (x.cells[: index + 1] for x in (same, nb, other))
        other.cells[index].source += "\n# another line of code"
        paths.append(_copy(chapter, tmp_path, same))
        cache.cache_notebook_file(paths[-1], check_validity=False)
        paths.append(_copy(chapter, tmp_path, nb, name=f"{chapter.stem}_bitten.ipynb"))
        paths.append(_copy(chapter, tmp_path, other, name=f"{chapter.stem}_other_code.ipynb"))
    return _run_nbval(paths, tmp_path, replay=tmp_path / "cache"), changes


@pytest.mark.parametrize("chapter", BITE_CHAPTERS, ids=lambda p: p.stem)
def test_one_changed_digit_fails_nbval_over_the_stored_execution(chapter, replay_run):
    """In CI's way of running nbval, the unmodified copy passes, the copy with a changed digit
    fails in its cell, and the copy whose code has no stored execution fails in every cell."""
    result, changes = replay_run
    change = changes[chapter]
    report = result.stdout + result.stderr
    assert result.returncode == 1, f"{change}\n{report}"
    failed = _failed(report)
    assert not [f for f in failed if f"{chapter.name}::" in f], report
    bitten = [f for f in failed if f"{chapter.stem}_bitten.ipynb::" in f]
    assert len(bitten) == 1 and "Cell outputs differ" in report, f"{change}\n{report}"
    n_code = sum(c.cell_type == "code" for c in _read(chapter).cells[: changes_index(chapter) + 1])
    other = [f for f in failed if f"{chapter.stem}_other_code.ipynb::" in f]
    errors = re.findall(rf"^ERROR \S*{chapter.stem}_other_code\.ipynb::", report, flags=re.M)
    assert len(other) + len(errors) == n_code, report
    # the plugin's refusal: it was active, and no kernel executed the copy with other code
    assert "no execution in" in report and "matches its code cells" in report, report


def changes_index(chapter: Path) -> int:
    """The index of the cell whose digit :func:`_change_one_digit` changes."""
    return _change_one_digit(_read(chapter))[1]


def test_an_execution_older_than_the_library_is_refused(tmp_path):
    """The replay takes an execution only when it is newer than every source of the library:
    jupyter-cache does not execute a notebook again when only the library changed."""
    import _nbval_replay as replay
    from jupyter_cache import get_cache

    chapter = BITE_CHAPTERS[0]
    path = _copy(chapter, tmp_path)
    get_cache(tmp_path / "cache").cache_notebook_file(path, check_validity=False)
    library = tmp_path / "pkg"
    (library / "twoport").mkdir(parents=True)
    (library / "twoport" / "a.py").write_text("")
    (library / "twoport" / "b.json").write_text("{}")
    (library / "twoport" / "__pycache__").mkdir()
    (library / "twoport" / "__pycache__" / "a.pyc").write_bytes(b"")  # not a source
    old, future = 1_000_000_000, 4_000_000_000
    for name in ("a.py", "b.json"):
        os.utime(library / "twoport" / name, (old, old))
    os.utime(library / "twoport" / "__pycache__" / "a.pyc", (future, future))
    nb = _read(path)
    cells = replay.stored_execution(nb, path, tmp_path / "cache", library)
    assert [c.source for c in cells] == [c.source for c in nb.cells if c.cell_type == "code"]
    assert [c.outputs for c in cells] == [c.outputs for c in nb.cells if c.cell_type == "code"]
    os.utime(library / "twoport" / "b.json", (future, future))
    with pytest.raises(replay.ReplayError, match=r"^reproducing\.ipynb: its execution in .* is "
                                                 r"older than the library"):
        replay.stored_execution(nb, path, tmp_path / "cache", library)
    with pytest.raises(replay.ReplayError, match="no jupyter-cache there"):
        replay.stored_execution(nb, path, tmp_path / "nothing", library)


def test_there_are_notebooks():
    assert NOTEBOOKS, "no notebooks in book/"
    for chapter in BITE_CHAPTERS:
        assert chapter in NOTEBOOKS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_has_checked_cells(path):
    nb = _read(path)
    checked = [c for c in nb.cells if _is_checked(c)]
    assert checked, f"{path.name}: no cell starts with {MARK!r}"
    empty = [c.source.splitlines()[1:2] for c in checked if not c.get("outputs")]
    assert not empty, f"{path.name}: checked cells without output (they check nothing): {empty}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_executed_and_clean(path):
    nb = _read(path)
    code_cells = [c for c in nb.cells if c.cell_type == "code"]
    assert code_cells, f"{path.name}: no code cells"
    skipped = [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "code" and "skip-execution" in c.metadata.get("tags", [])
    ]
    not_run = [
        i
        for i, c in enumerate(nb.cells)
        if c.cell_type == "code" and c.get("execution_count") is None and i not in skipped
    ]
    assert not not_run, f"{path.name}: code cells without execution_count: {not_run}"
    # a cell for a live kernel only (the toy's notebook widget): run neither by the build
    # (myst-nb's skip-execution) nor by nbval, and it leaves nothing behind: no output, no
    # widget state in the notebook (the built page would load a widget manager for it)
    for i in skipped:
        cell = nb.cells[i]
        assert "nbval-skip" in cell.metadata["tags"], f"{path.name}, cell {i}: not nbval-skip"
        assert cell.outputs == [] and cell.execution_count is None, f"{path.name}, cell {i}"
    assert "widgets" not in nb.metadata, f"{path.name}: widget state in the notebook's metadata"
    for i, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []):
            kind = out.get("output_type")
            assert kind != "error", (
                f"{path.name}, cell {i}: error output {out.get('ename')}: {out.get('evalue')}"
            )
            assert not (kind == "stream" and out.get("name") == "stderr"), (
                f"{path.name}, cell {i}: stderr output {out.get('text', '')[:200]!r}"
            )
            data = out.get("data", {})
            assert "image/svg+xml" not in data, f"{path.name}, cell {i}: SVG output"
        for name, bundle in (cell.get("attachments") or {}).items():
            assert "image/svg+xml" not in bundle, f"{path.name}, cell {i}: SVG attachment {name}"
