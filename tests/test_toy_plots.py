"""Tests of twoport.toy.plots (matplotlib drawings of the 2-D toy) and of the chapter's animation's

size.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from twoport import toy as toy_sim  # noqa: E402
from twoport.toy import plots as toy_plots  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def traces():
    return [
        toy_sim.run(toy_sim.push_scenario("impedance", "light", "rigid", hold=0.5)),
        toy_sim.run(toy_sim.push_scenario("impedance", "firm", "penalty", hold=0.5)),
    ]


def test_push_animation_writes_a_gif_with_one_frame_per_step(tmp_path, traces):
    path = toy_plots.push_animation(
        traces,
        tmp_path / "a.gif",
        labels=["a", "b"],
        t0=0.4,
        t1=0.5,
        frame_dt=0.025,
        fps=10,
        dpi=40,
    )
    im = Image.open(path)
    assert im.format == "GIF" and im.n_frames == 5  # 0.40, 0.425, ..., 0.50 s


def test_push_animation_is_deterministic_and_keeps_an_identical_file(tmp_path, traces):
    """Same traces, same bytes; an identical file keeps its mtime, a different one is replaced."""
    import os

    kw = dict(labels=["a", "b"], t0=0.4, t1=0.45, frame_dt=0.025, fps=10, dpi=30)
    path = toy_plots.push_animation(traces, tmp_path / "a.gif", **kw)
    data = path.read_bytes()
    os.utime(path, (1_000_000_000, 1_000_000_000))
    toy_plots.push_animation(traces, path, **kw)
    assert path.read_bytes() == data and path.stat().st_mtime == 1_000_000_000
    toy_plots.push_animation(traces, path, **dict(kw, dpi=31))
    assert path.read_bytes() != data and path.stat().st_mtime > 1_000_000_000
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.gif"]  # no temporary file left behind


def test_draw_scene_places_the_bodies(traces):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    tr = traces[0]
    k = len(tr.t) - 1
    arts = toy_plots.draw_scene(ax, tr, k)
    xd, yd = arts["device"].get_data()
    assert xd[0] == pytest.approx((tr.x_device[k, 0] - toy_sim.PUSH_FACE_X) * 1e3)
    assert arts["proxy"].center[0] == pytest.approx((tr.x_proxy[k, 0] - toy_sim.PUSH_FACE_X) * 1e3)
    assert arts["proxy"].radius == pytest.approx(toy_sim.PROXY_RADIUS * 1e3)
    plt.close(fig)


def test_plot_traces_draws_penetration_force_and_energy(traces):
    import matplotlib.pyplot as plt

    fig = toy_plots.plot_traces(traces)
    axes = np.array(fig.axes).reshape(3, 2)
    line = axes[2, 1].get_lines()[0]
    np.testing.assert_allclose(line.get_ydata(), traces[1].energy * 1e3)
    plt.close(fig)


def test_validation(traces, tmp_path):
    with pytest.raises(ValueError, match="traces"):
        toy_plots.plot_traces([])
    with pytest.raises(ValueError, match="labels"):
        toy_plots.plot_traces(traces, labels=["only one"])
    with pytest.raises(ValueError, match="t1"):
        toy_plots.push_animation(traces, tmp_path / "x.gif", t1=100.0)
    for name, bad in [("fps", 0), ("fps", 2.5), ("dpi", -1), ("dpi", True)]:
        with pytest.raises(ValueError, match=rf"{name} must be an integer >= 1"):
            toy_plots.push_animation(traces, tmp_path / "x.gif", **{name: bad})
    assert not list(tmp_path.iterdir())  # nothing written on bad input


def test_chapter_animation_is_committed_and_small():
    """The chapter embeds figures/toy_push.gif (no kernel, no network); with the notebook the page

    stays under 2 MB.
    """
    gif = ROOT / "figures" / "toy_push.gif"
    assert Image.open(gif).format == "GIF" and Image.open(gif).n_frames > 50
    assert gif.stat().st_size + (ROOT / "book" / "toy.ipynb").stat().st_size < 2e6
