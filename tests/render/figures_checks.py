#!/usr/bin/env python3
"""Checks of scripts/figures.py's drawing rules, run by test_render (FiguresPy.*) with Debian's python3.

Each check builds a small figure with the script's own functions and asserts a property of what
matplotlib laid out; exits 1 naming the first failed check."""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import figures  # noqa: E402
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
    texts = figures.place_labels(ax, items)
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
    out = os.environ.get("TMPDIR", "/tmp")
    written = []
    figures.FORMATS[:] = ["png"]
    captured = {}
    real_save = figures.save

    def keep(fig, out_dir, name, w):
        captured["fig"] = fig
    figures.save = keep
    try:
        class Inp:
            tag = ""
        assert figures.fig4b(series, Inp(), out, written)
    finally:
        figures.save = real_save
    ax = captured["fig"].axes[0]
    paper = [ln for ln in ax.lines if ln.get_label().startswith("paper: W = 1.15")]
    fit = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
    assert paper and fit, "fig4b draws no paper line or no fit line"
    assert max(ln.get_zorder() for ln in paper) < min(ln.get_zorder() for ln in fit), "the paper line is over the fit"
    assert paper[0].get_alpha() is not None and paper[0].get_alpha() < 1, "the paper line is opaque"
    plt.close(captured["fig"])


def width_error_propagates_the_profile_errors():
    # A tent of height 1 and slope 1/4: the half maximum is crossed at x = ±2 where |slope| = 1/4. With a
    # uniform error e each crossing moves by sqrt(e² + (e/2)²)/(1/4), the two independently.
    x = np.arange(-6.0, 7.0)
    p = np.maximum(0.0, 1.0 - np.abs(x) / 4.0)
    e = np.full_like(x, 0.01)
    want = np.sqrt(2.0) * np.hypot(0.01, 0.005) / 0.25
    got = figures.fwhm_error(x, p, e)
    assert abs(got - want) < 1e-12, f"fwhm_error {got}, expected {want}"
    assert np.isnan(figures.fwhm_error(x[:5], p[:5], e[:5])), "a profile without its right half has no W error"


CHECKS = [labels_do_not_overlap, paper_line_under_the_fit, width_error_propagates_the_profile_errors]

if __name__ == "__main__":
    for check in CHECKS:
        try:
            check()
        except AssertionError as e:
            print(f"{check.__name__}: FAILED: {e}")
            sys.exit(1)
        print(f"{check.__name__}: ok")
