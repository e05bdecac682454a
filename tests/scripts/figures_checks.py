#!/usr/bin/env python3
"""Checks of scripts/figures.py's drawing rules, run by test_render (FiguresPy.*) with Debian's python3.

Each check builds a small figure with the figure modules' own functions (scripts/figures_*.py) and
asserts a property of what matplotlib laid out; exits 1 naming the first failed check."""
import os
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import figures_fig3a  # noqa: E402
import figures_fig4b  # noqa: E402
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.text import Text  # noqa: E402


def labels_do_not_overlap():
    # Eight events within a few pixels of each other, as the A/B events of four probes can be.
    fig, ax = plt.subplots(figsize=(6, 4))
    t = np.linspace(0, 10, 200)
    ax.plot(t, np.sin(t))
    items = [(f"A$_{{{k}}}$", 2.0 + 0.05 * k, 0.5 + 0.01 * k) for k in range(8)]
    for _, x, y in items:
        ax.plot([x], [y], "o")
    texts = figures_fig3a.place_labels(ax, items)
    renderer = fig.canvas.get_renderer()
    boxes = [Text.get_window_extent(t, renderer) for t in texts]
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not boxes[i].overlaps(boxes[j]), f"labels {i} and {j} overlap: {boxes[i]} {boxes[j]}"
    plt.close(fig)


def paper_line_under_the_fit():
    # A fit with exactly the paper's slope: the paper's band must lie under the fit line.
    d = np.arange(1.0, 9.0)
    series = [{"label": "simulation, below the force", "depth": d, "w": 1.15 * d, "kind": "sim", "slope": 1.15,
               "slope_error": 0.02}]
    fig = figures_fig4b.fig4b(series)
    assert fig is not None
    ax = fig.axes[0]
    paper = [ln for ln in ax.lines if ln.get_label().startswith("paper: W = 1.15")]
    fit = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    assert paper and fit, "fig4b draws no paper line or no fit line"
    assert max(ln.get_zorder() for ln in paper) < min(ln.get_zorder() for ln in fit), "the paper line is over the fit"
    assert paper[0].get_alpha() is not None and paper[0].get_alpha() < 1, "the paper line is opaque"
    plt.close(fig)


def inset_is_per_unit_force_with_the_wall_rows_masked():
    # An analysis.h5 whose /statics/map has two NaN rows (the walls, as analysis/statics.cpp masks
    # them) and values of order 0.1 (σ·l/f): the inset shows them masked (not as zero, which is a
    # colour of the map) on a colour bar labelled per unit force, with the range of the data.
    folder = tempfile.mkdtemp(prefix="granwave_figures_checks_")
    path = os.path.join(folder, "analysis.h5")
    x = np.arange(-4.0, 5.0)
    y = np.arange(-5.0, 3.0)
    field = 0.2 * np.exp(-x[None, :] ** 2 / 4) * np.ones((len(y), 1))
    field[0] = field[-1] = np.nan
    with h5py.File(path, "w") as f:
        f["statics/x"] = x
        f["statics/map/y"] = y
        f["statics/map/sigma_yy"] = field
    f = h5py.File(path, "r")

    class Inp:
        pass
    inp = Inp()
    inp.f = f
    assert figures_fig3a.has_static_map(inp)
    fig, ax = plt.subplots()
    figures_fig3a.static_map(ax, inp, np.array([[0.0, -2.0]]), ["k"])
    image = ax.images[0]
    data = image.get_array()
    assert np.ma.is_masked(data) and data.mask[0].all() and data.mask[-1].all(), "the wall rows are not masked"
    assert not data.mask[1:-1].any(), "a measured row is masked"
    lo, hi = image.get_clim()
    assert 0.1 < hi <= 0.2 and lo == -hi, f"colour range {lo}, {hi} is not the data's symmetric range (sigma l/f)"
    label = fig.axes[-1].get_ylabel()
    assert "l/f" in label and "N/m" not in label, f"colour bar label {label!r} is not per unit force"
    plt.close(fig)
    f.close()
    shutil.rmtree(folder)


CHECKS = [labels_do_not_overlap, paper_line_under_the_fit,
          inset_is_per_unit_force_with_the_wall_rows_masked]

if __name__ == "__main__":
    for check in CHECKS:
        try:
            check()
        except AssertionError as e:
            print(f"{check.__name__}: FAILED: {e}")
            sys.exit(1)
        print(f"{check.__name__}: ok")
