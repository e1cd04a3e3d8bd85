"""The toy chapter's figure files (twoport.toy.figure_files), written by `twoport figures`:
byte-stable and equal to the committed figures/toy_push.gif and figures/toy_window.png.

The render of tests/test_figures.py (``python -m twoport figures``, which writes them with
``write_toy_figures`` after the ten), made once per run (tests/conftest.py), over a copy of the
committed files: the same bytes, so neither file is rewritten (its mtime stays).  The committed
files were made by another process, at another time, so this is the determinism check too."""

import json
import os
from pathlib import Path

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from twoport.toy import figure_files as ff  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


OLD = 1_000_000_000  # an mtime in 2001: a rewrite moves it to now


@pytest.fixture(scope="module")
def written(figure_render):
    """The folder of the run's figure render (tests/conftest.py: the committed files copied, their
    mtimes set to 2001) and the last two paths the CLI says it wrote: ``write_toy_figures``'s."""
    out, p, _ = figure_render
    assert p.returncode == 0, p.stderr
    return out, [Path(w) for w in json.loads(p.stdout)["written"][-len(ff.FILENAMES):]]


def test_written_with_the_committed_bytes_and_the_files_kept(written):
    out, paths = written
    assert [p.name for p in paths] == list(ff.FILENAMES) and all(p.parent == out for p in paths)
    for p in paths:
        assert p.read_bytes() == (ROOT / "figures" / p.name).read_bytes(), p.name
        assert p.stat().st_mtime == OLD, p.name  # identical bytes: not rewritten


def test_the_gif_is_the_push_at_a_fifth_of_real_time(written):
    _, (gif, _) = written
    img = Image.open(gif)
    # 0.35..1.35 s in steps of round(12.5) = 12 periods of 1 ms, each shown int(1000/16) = 62 ms,
    # which GIF stores in hundredths of a second: 60 ms.  12/60 = 0.2 x real time, as the
    # chapter's caption says
    assert img.format == "GIF" and img.n_frames == len(range(350, 1351, 12)) == 84
    assert img.info["duration"] == 60


@pytest.mark.parametrize("name", ff.FILENAMES)
def test_equal_to_the_committed_figure(written, name):
    out, _ = written
    committed = ROOT / "figures" / name
    assert committed.exists(), f"{committed} is missing: run `make figures` and commit it"
    if committed.read_bytes() == (out / name).read_bytes():
        return
    a, b = Image.open(committed), Image.open(out / name)
    frames = getattr(a, "n_frames", 1)
    assert frames == getattr(b, "n_frames", 1)
    for k in range(frames):
        a.seek(k)
        b.seek(k)
        assert np.array_equal(np.asarray(a.convert("RGBA")), np.asarray(b.convert("RGBA"))), k


def test_the_notebook_writes_no_figure():
    cells = json.loads((ROOT / "book" / "toy.ipynb").read_text(encoding="utf-8"))["cells"]
    code = "".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    assert "push_animation(" not in code and "image.save" not in code
    assert "run_window(" not in code and "replay(" not in code
