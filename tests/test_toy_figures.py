"""The toy chapter's figure files (twoport.toy.figure_files), written by `twoport figures`:
byte-stable (written twice, same bytes; an identical file is not rewritten) and equal to the
committed figures/toy_push.gif and figures/toy_window.png."""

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


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("toyfigs")
    return out, ff.write_toy_figures(out)


def test_written_twice_gives_identical_bytes_and_keeps_the_file(written, tmp_path):
    out, first = written
    assert [p.name for p in first] == list(ff.FILENAMES)
    old = 1_000_000_000
    for p in first:
        os.utime(p, (old, old))
    again = ff.write_toy_figures(out)  # same folder: nothing rewritten
    assert all(p.stat().st_mtime == old for p in again)
    fresh = ff.write_toy_figures(tmp_path)  # another folder: the same bytes
    for a, b in zip(first, fresh):
        assert a.read_bytes() == b.read_bytes(), b.name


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
