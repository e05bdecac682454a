#!/usr/bin/env python3
"""Checks of scripts/figures.py's drawing rules, run by test_render (FiguresPy.*) with Debian's python3.

Each check builds a small figure with the figure modules' own functions (scripts/figures_*.py) and
asserts a property of what matplotlib laid out; exits 1 naming the first failed check."""
import json
import os
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import figures  # noqa: E402
import figures_common  # noqa: E402
import figures_dispersion  # noqa: E402
import figures_fig3a  # noqa: E402
import figures_fig4b  # noqa: E402
import h5py  # noqa: E402
import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import paper_plots  # noqa: E402
import trade_plot  # noqa: E402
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


# --- every figure at a journal's size (figures.py, paper_plots.py, trade_plot.py) -----------------

# A journal's page: one column 3.4 in or two 7 in wide [in], no text under 7 pt at print size.
COLUMN_WIDTHS = (3.4, 7.0)
MIN_FONT = 7.0  # [pt]
MAX_TITLE_WORDS = 4  # a panel's name; what it shows is the caption's (report.md), not the title's


def journal_rules(fig, name):
    """The figure is one column (3.4 in) or two (7 in) wide, its text is >= 7 pt at that size, its
    titles are a few words, its axis labels end with their unit in brackets (σ·l/f as "[1]"), and
    no two of its texts (labels, tick labels, titles, legends, annotations) overlap or leave the
    figure."""
    width, height = fig.get_size_inches()
    assert min(abs(width - w) for w in COLUMN_WIDTHS) < 0.01, \
        f"{name}: {width:.2f} in wide, not one column or two {COLUMN_WIDTHS} in"
    assert height <= 9.0, f"{name}: {height:.2f} in high: more than a page"
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for t in fig.findobj(Text):
        if t.get_visible() and t.get_text().strip():
            assert t.get_fontsize() >= MIN_FONT - 1e-9, f"{name}: {t.get_text()!r} is {t.get_fontsize():.1f} pt, under {MIN_FONT} pt"
    titles = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    titles += [ax.get_title(loc) for ax in fig.axes for loc in ("left", "center", "right")]
    for title in titles:
        assert len(title.split()) <= MAX_TITLE_WORDS, f"{name}: title {title!r} is a caption, not a title"
    boxes = []  # (what, box) of every text drawn
    for ax in fig.axes:
        for label in (ax.xaxis.label, ax.yaxis.label):
            text = label.get_text().strip()
            if not text:
                continue
            assert text.endswith("]"), f"{name}: axis label {text!r} has no [unit]"
            for wrong in ("[-]", "1/l", "f/l]", "[f]"):
                assert wrong not in text, f"{name}: axis label {text!r} spells a unit {wrong!r}"
            if "l/f" in text:
                assert text.endswith(r"\,l/f$ [1]"), f"{name}: {text!r} is not spelled as σ·l/f [1]"
            boxes.append((text, label.get_window_extent(renderer)))
        texts = [ax.title, ax._left_title, ax._right_title, ax.xaxis.get_offset_text(), ax.yaxis.get_offset_text()]
        # The tick labels drawn: those of the ticks inside the view (matplotlib keeps the others).
        texts += [label for axis in (ax.xaxis, ax.yaxis) for tick in axis._update_ticks()
                  for label in (tick.label1, tick.label2)] + ax.texts
        for t in texts:
            if t.get_visible() and t.get_text().strip():
                boxes.append((t.get_text(), Text.get_window_extent(t, renderer)))
        legend = ax.get_legend()
        if legend is not None:
            boxes.append(("legend", legend.get_window_extent(renderer)))
    frame = fig.bbox
    for what, box in boxes:
        assert box.x0 >= frame.x0 - 1 and box.x1 <= frame.x1 + 1 and box.y0 >= frame.y0 - 1 and box.y1 <= frame.y1 + 1, \
            f"{name}: {what!r} leaves the figure"
    shrunk = [(what, box.expanded(1.0, 1.0).padded(-1.0)) for what, box in boxes]  # touching is not overlapping
    for i in range(len(shrunk)):
        for j in range(i + 1, len(shrunk)):
            assert not shrunk[i][1].overlaps(shrunk[j][1]), f"{name}: {shrunk[i][0]!r} and {shrunk[j][0]!r} overlap"


def write_run(path):
    """A run.h5 as figures.py reads it: four probes below the force, their σ_yy(t) and events."""
    t = np.linspace(0.0, 2e-4, 2000)
    depth = np.array([2.0, 4.0, 6.0, 8.0])
    arrive = depth * 0.7e-6
    s = np.array([4e-5 * (1 - np.exp(-np.clip(t - a, 0, None) / 3e-6)) * (1 + 0.3 * np.cos(t / 2e-6))
                  for a in arrive]).T
    with h5py.File(path, "w") as f:
        f.attrs["layout_version"] = figures_common.RUN_LAYOUT
        f.attrs["scene_name"] = "checks"
        f["probes/time"] = t
        f["probes/sigma_yy"] = s
        f["probes/position"] = np.stack([np.ones(4), -depth], axis=1)
        kinds, times, probes = [], [], []
        for p, a in enumerate(arrive):
            for k, (kind, dt) in enumerate((("A", 2e-6), ("B", 6e-6), ("A'", 12e-6), ("B'", 18e-6))):
                kinds.append(kind), times.append(a + dt + 0.2e-6 * k), probes.append(p)
        kinds.append("equilibrium"), times.append(1.5e-4), probes.append(-1)
        f["events/kind"] = np.array(kinds, dtype="S")
        f["events/time"] = np.array(times)
        f["events/probe"] = np.array(probes, dtype=float)
        f["events/value"] = np.full(len(kinds), np.nan)


def write_analysis(path, run_path):
    """An analysis.h5 with every group the figures draw: statics (with errors and the map), elastic
    references, the estimates of W, spectra and arrivals."""
    x = np.arange(-10.0, 11.0)
    y = np.array([-9.0, -8, -6, -4, -2, -1, 1, 2, 4, 6, 8])
    def peak(yy, amplitude=1.0):
        w = 0.7 * np.abs(yy)[:, None] + 0.5
        return amplitude * np.exp(-x[None, :] ** 2 / (2 * w ** 2)) / (np.sqrt(2 * np.pi) * w)
    yy = peak(y) * np.where(y > 0, -1, 1)[:, None]
    with h5py.File(path, "w") as f:
        f.attrs["granwave_version"] = "checks"
        f.attrs["scene_name"] = "checks"
        f.attrs["kind"] = "ensemble"
        f.attrs["source"] = run_path
        f.create_group("geometry").attrs["walls"] = "rough"
        f["statics/x"], f["statics/y"] = x, y
        for c, v in (("xx", 0.3 * yy), ("yy", yy), ("xy", 0.2 * yy * np.sign(x)[None, :])):
            f[f"statics/sigma_{c}"] = v
            f[f"statics/sigma_{c}_error"] = 0.005 + 0 * v
        my = np.arange(-10.0, 11.0)
        m = peak(my) * np.where(my > 0, -1, 1)[:, None]
        m[0] = m[-1] = np.nan
        f["statics/map/y"], f["statics/map/sigma_yy"] = my, m
        for ref in ("layer_rough", "strip_rough", "strip_smooth"):
            f[f"elastic/{ref}/y"] = y
            for c in ("xx", "yy", "xy"):
                f[f"elastic/{ref}/sigma_{c}"] = 1.1 * yy
            f[f"elastic/{ref}/width"] = 1.3 * np.abs(y)
            f[f"elastic/{ref}/width_slope_below"] = 1.3
        f["estimates/rows/y"] = y
        f["estimates/rows/width"] = 1.2 * np.abs(y)
        f["estimates/rows/width_error"] = 0.05 * np.abs(y)
        for side in ("below", "above"):
            f[f"estimates/width_slope_{side}/value"] = np.array([1.2])
            f[f"estimates/width_slope_{side}/error"] = np.array([0.03])
        freq = np.linspace(0, 4e6, 400)
        f["waves/spectrum/frequency"] = freq
        f["waves/spectrum/amplitude"] = np.array([1e-7 / (1 + (freq / 1e5) ** 2) * (1 + k) for k in range(4)])
        f["waves/spectrum/amplitude"].attrs["unit"] = "N/m"
        f["waves/dominant_frequency"] = np.array([[7e4, 2e5]] * 4)
        f["waves/probe_position"] = np.stack([np.ones(4), -np.array([2.0, 4, 6, 8])], axis=1)
        f["waves/distance"] = np.array([1.1, 2.1, 3.0, 4.0]) * 1e-3
        for k, name in (("arrival_envelope", "envelope"), ("arrival_correlation", "correlation"), ("arrival_front", "front")):
            f[f"waves/{k}"] = np.array([1.1, 2.1, 3.0, 4.0]) * 1e-3 / 1450.0
            f[f"waves/speed/{name}/speed"] = np.array([1450.0])
            f[f"waves/speed/{name}/speed_error"] = np.array([40.0])
            f[f"waves/speed/{name}/delay"] = np.array([0.0])


# The synthetic wave field's packing: a chain of bins w wide with the branches of a lattice,
# ω = (2c/w) sin(kw/2), of these long-wavelength speeds [m/s].
C_L, C_T, BIN = 400.0, 230.0, 1e-3  # [m/s], [m/s], [m]


def write_dispersion(path):
    """Adds to the analysis.h5 at `path` the groups the dispersion figures read (docs/formats.md):
    /dispersion with both branches (the transverse's last modes unresolved, its Ioffe–Regel
    frequency finite, the longitudinal's NaN) over Lorentzian power maps, /coherence of an
    ensemble in bands below and above the source, and /depth_decay of a cylindrical wave."""
    lx, modes = 40 * BIN, 20
    k = 2 * np.pi * np.arange(modes + 1) / lx
    omega = np.arange(4000) * 785.0
    record = 2e-3
    with h5py.File(path, "a") as f:
        d = f.create_group("dispersion")
        for name, c, power_name, resolved_modes, ioffe_regel, cutoff in (
                ("longitudinal", C_L * 1.05, "power_l", modes, np.nan, 0.0),
                ("transverse", C_T * 1.05, "power_t", 14, 6.0e5, 2.0e4)):
            w = 2 * c / BIN * np.sin(k * BIN / 2)
            width = 0.02 * w + 3e4 * (k * BIN) ** 2
            power = 1e-12 / (1 + ((omega[None, :] - w[:, None]) / (width[:, None] / 2 + 785.0)) ** 2) + 1e-18
            f[f"dispersion/{power_name}"] = power
            f[f"dispersion/{power_name}"].attrs["unit"] = "m²/s²"
            g = d.create_group(name)
            m = np.arange(1, modes + 1)
            columns = {"mode": m, "k": k[1:], "omega": w[1:], "omega_error": 0.01 * w[1:] + 500.0, "width": width[1:],
                       "width_error": 0.1 * width[1:], "q": w[1:] / width[1:], "phase_velocity": w[1:] / k[1:],
                       "group_velocity": c * np.cos(k[1:] * BIN / 2), "attenuation_length": 2 * c / width[1:]}
            for n, v in columns.items():
                g[n] = np.asarray(v, dtype=float)
            g["resolved"] = (m <= resolved_modes).astype(np.uint8)
            for n, v in (("long_wavelength_speed", c), ("long_wavelength_speed_error", 3.0), ("cutoff", cutoff),
                         ("cutoff_error", 500.0), ("ioffe_regel", ioffe_regel), ("last_resolved_mode", resolved_modes)):
                g.attrs[n] = float(v)
        d["k"], d["omega"] = k, omega
        for n, v in (("resolution", 2 * np.pi / record), ("record", record), ("bands", 12.0), ("realizations", 4.0),
                     ("moduli_c_l", C_L), ("moduli_c_t", C_T), ("bin_m", BIN), ("lx_m", lx)):
            d.attrs[n] = v
        d.attrs["source"] = "point"
        t = np.linspace(0, record, 500)
        y = -BIN * np.arange(-4, 21.0)
        arrival = np.abs(y)[:, None] / C_L
        fraction = np.exp(-np.abs(y)[:, None] / 8e-3) * (t[None, :] > arrival) * np.exp(-(t[None, :] - arrival) / 5e-4)
        f["coherence/time"], f["coherence/y"] = t, y
        f["coherence/fraction"], f["coherence/error"] = fraction, 0.03 + 0 * fraction
        f["coherence"].attrs["kind"], f["coherence"].attrs["realizations"] = "ensemble", 4.0
        depth = BIN * np.arange(1, 21.0)
        f["depth_decay/depth"] = depth
        f["depth_decay/amplitude"] = 1e-3 * np.exp(-depth / 8e-3) / np.sqrt(depth / BIN)
        f["depth_decay/amplitude"].attrs["unit"] = "m/s"
        for n, v in (("length", 8e-3), ("length_error", 4e-4)):
            f["depth_decay"].attrs[n] = v
        f["depth_decay"].attrs["geometry"] = "cylindrical"


def write_packing(path, p, z, phi):
    with h5py.File(path, "w") as f:
        f["grains/x"] = np.zeros(3)
        f["stats/pressure"], f["stats/z"], f["stats/z_all"], f["stats/phi"] = p, z, z - 0.1, phi


def every_figure_at_journal_size():
    folder = tempfile.mkdtemp(prefix="granwave_figures_journal_")
    run, analysis = os.path.join(folder, "run.h5"), os.path.join(folder, "analysis.h5")
    write_run(run)
    write_analysis(analysis, run)
    write_dispersion(analysis)
    packings = []
    for k, (p, z, phi) in enumerate(((20.0, 4.05, 0.842), (200.0, 4.3, 0.85), (2000.0, 4.8, 0.87))):
        packings.append(os.path.join(folder, f"packing_{k}.h5"))
        write_packing(packings[-1], p, z, phi)
    drawn = []
    figures_common.QUIET = True
    saved = figures.save
    figures.save = lambda fig, out, name, written: drawn.append((name, fig)) or written.append(name)
    try:
        inputs = [figures.Input(p) for p in [analysis, run] + packings]
        figures.assign_tags(inputs)
        figures.draw(inputs, folder, [])
    finally:
        figures.save = saved
    names = sorted(n for n, _ in drawn)
    assert names == ["coherence.png", "dispersion.png", "fig2_coordination.png", "fig3a_probes.png",
                     "fig4a_profiles.png", "fig4b_width.png", "spectra.png"], f"figures.py drew {names}"
    for name, fig in drawn:
        journal_rules(fig, name)
        plt.close(fig)

    # paper_plots.py: a paper.json of five pressures whose cases are the analysis above.
    case = os.path.join(folder, "case")
    os.makedirs(os.path.join(case, "realization_0"))
    shutil.copy(analysis, os.path.join(case, "analysis.h5"))
    shutil.copy(run, os.path.join(case, "realization_0", "run.h5"))
    with open(os.path.join(case, "realization_0", "summary.json"), "w") as f:
        json.dump({"geometry": {"cell_m": 5e-4, "force_N": 3e-7},
                   "waves": {"probes": [{"events": [{"offline_time_s": 2e-6 * (k + 1)} for k in range(4)]}
                                        for _ in range(4)]}}, f)
    m = lambda v: {"value": v, "error": 0.05 * abs(v)}  # noqa: E731
    pressures = [20.0, 200.0, 2000.0, 20000.0, 200000.0]
    d = {"pressures_N_per_m": pressures, "cell_l": 20.0, "size_l": [20.0, 40.0],
         "cells": [{"phi": m(0.84 + 0.01 * k), "z_all": m(4.1 + 0.3 * k), "z_backbone": m(4.2 + 0.3 * k)} for k in range(5)],
         "fit_z_all": {"zc": 4.0, "ln_A": -2.0, "a": 0.5, "a_error": 0.05},
         "fit_z_all_free": {"zc": 3.9, "ln_A": -2.0, "a": 0.45},
         "case_transient": [case] * 5, "case_rough": [case] * 5, "case_smooth": [case] * 5, "case_size": [case] * 2,
         "speed_front_m_per_s": [m(400.0 * (p / 20) ** 0.2) for p in pressures],
         "fit_speed": {"pressures_N_per_m": pressures[:3], "reference_b": 1 / 6, "b": 0.2, "ln_A": 5.4},
         "width_rough": [m(1.2)] * 5, "width_smooth": [m(1.1)] * 5,
         "wall_shear_smooth": [m(0.01 * (k + 1)) for k in range(5)], "wall_shear_rough": [m(0.02 * (k + 1)) for k in range(5)]}
    paper_drawn = []
    saved = paper_plots.save
    paper_plots.save = lambda fig, out, name: paper_drawn.append((name, fig))
    try:
        paper_plots.QUIET = True
        for draw in (paper_plots.fig2, paper_plots.fig3_mean, paper_plots.fig3_speed, paper_plots.fig5_width,
                     paper_plots.fig5b_shear, paper_plots.size_profiles):
            draw(d, folder)
        paper_plots.fig5_profiles(d, folder, "case_rough", "strip_rough", "fig5a_profiles.png")
    finally:
        paper_plots.save = saved
    assert len(paper_drawn) == 7, f"paper_plots.py drew {[n for n, _ in paper_drawn]}"
    for name, fig in paper_drawn:
        journal_rules(fig, name)
        plt.close(fig)

    # trade_plot.py: a trade.h5 of two knobs.
    trade = os.path.join(folder, "trade.h5")
    with h5py.File(trade, "w") as f:
        for knob in ("dt_safety", "cell"):
            g = f.create_group(knob)
            g["cpu_s"] = np.array([1.0, 3.0, 10.0])
            for key in ("error_W", "error_profile", "error_a_time", "error_b_time", "error_speed"):
                g[key] = np.array([0.1, 0.03, 1e-3])
            g["value"] = np.array([b"a", b"b", b"c"])
    saved = plt.Figure.savefig
    trade_drawn = []
    plt.Figure.savefig = lambda fig, *args, **kwargs: trade_drawn.append(fig)
    try:
        trade_plot.main(trade, os.path.join(folder, "trade.png"))
    finally:
        plt.Figure.savefig = saved
    assert len(trade_drawn) == 1
    journal_rules(trade_drawn[0], "trade.png")
    plt.close(trade_drawn[0])
    shutil.rmtree(folder)


def dispersion_figures_show_the_file():
    # The synthetic analysis.h5 of write_dispersion: each panel shows its branch's resolved points
    # only, with their errors; the moduli lines of slope c/2π; the fit through ω₀ at k = 0; the
    # Ioffe–Regel line only where the file has one; the power on a log scale.
    folder = tempfile.mkdtemp(prefix="granwave_figures_dispersion_")
    path = os.path.join(folder, "analysis.h5")
    write_analysis(path, os.path.join(folder, "run.h5"))
    write_dispersion(path)
    inp = figures.Input(path)
    assert figures_dispersion.missing_dispersion(inp) == "" and figures_dispersion.missing_coherence(inp) == ""
    fig = figures_dispersion.fig_dispersion(inp)
    khz = 2e3 * np.pi  # [rad/s] per kHz: the axis is f = ω/2π [kHz]
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["longitudinal", "transverse"], [ax.get_title() for ax in fig.axes]
    for ax, name in zip(panels, ("longitudinal", "transverse")):
        g = inp.f[f"dispersion/{name}"]
        resolved = g["resolved"][...] > 0
        points = [ln for ln in ax.lines if ln.get_marker() == "o"]
        # One series of filled points, and one of hollow ones past the first Q <= pi (if any).
        q = g["q"][...][resolved]
        past = np.cumsum(np.isfinite(q) & (q <= np.pi)) > 0
        assert len(points) == 1 + bool(past.any()), f"{name}: {len(points)} point series"
        if past.any():
            assert points[1].get_markerfacecolor() == "none", f"{name}: the points past Ioffe-Regel are not hollow"
            assert np.allclose(points[1].get_data()[0], g["k"][...][resolved][past]), f"{name}: hollow points"
        kx = np.concatenate([ln.get_data()[0] for ln in points])
        wy = np.concatenate([ln.get_data()[1] for ln in points])
        assert np.allclose(kx, g["k"][...][resolved]) and np.allclose(wy, g["omega"][...][resolved] / khz), \
            f"{name}: the points drawn are not the resolved ones ({len(kx)} of {resolved.sum()})"
        for c, letter in ((C_L, "L"), (C_T, "T")):
            line = [ln for ln in ax.lines if ln.get_label().startswith(f"$c_{letter} k$")]
            assert line, f"{name}: no c_{letter} k line"
            xx, yy = line[0].get_data()
            assert np.allclose(yy[1:] / xx[1:], c / khz), f"{name}: c_{letter} k line of slope {yy[-1] / xx[-1]}"
        fit = [ln for ln in ax.lines if ln.get_linestyle() == "--"]
        assert len(fit) == 1 and np.isclose(fit[0].get_data()[1][0], g.attrs["cutoff"] / khz), f"{name}: fit at k = 0"
        dotted = [ln for ln in ax.lines if ln.get_linestyle() == ":"]
        ioffe_regel = g.attrs["ioffe_regel"]
        if np.isfinite(ioffe_regel):
            assert len(dotted) == 1 and np.allclose(dotted[0].get_data()[1], ioffe_regel / khz), f"{name}: Ioffe–Regel"
        else:
            assert not dotted, f"{name}: an Ioffe–Regel line without a frequency"
        assert isinstance(ax.images[0].norm, matplotlib.colors.LogNorm), f"{name}: the power is not log-scaled"
    plt.close(fig)

    # The coherence: DEPTHS bands below the source, each with an error band; ℓ in the decay's legend.
    fig = figures_dispersion.fig_coherence(inp)
    fraction_ax, decay_ax = fig.axes
    assert len(fraction_ax.lines) == figures_dispersion.DEPTHS == len(fraction_ax.collections)
    assert all(ln.get_label().startswith("depth ") for ln in fraction_ax.lines)
    assert any("ℓ = 8 ± 0.4 mm" in t.get_text() for t in decay_ax.get_legend().get_texts()), \
        [t.get_text() for t in decay_ax.get_legend().get_texts()]
    fit = [ln for ln in decay_ax.lines if ln.get_linestyle() == "--"][0]
    depth = inp.f["depth_decay/depth"][...]
    assert np.allclose(fit.get_data()[1], 1e-3 * np.exp(-fit.get_data()[0] / 8) / np.sqrt(fit.get_data()[0])), \
        "the decay fit is not the file's A(d)"
    assert np.isclose(fit.get_data()[0][-1], depth.max() * 1e3)
    plt.close(fig)
    inp.f.close()
    shutil.rmtree(folder)


def missing_dispersion_is_skipped():
    # An analysis.h5 without /dispersion and /coherence (a run that recorded no wave field): the
    # other figures are drawn, these two skipped with a message; one whose /dispersion lacks a
    # dataset, or holds a map of the wrong shape, is skipped naming it, not a traceback.
    folder = tempfile.mkdtemp(prefix="granwave_figures_skip_")
    path = os.path.join(folder, "analysis.h5")
    write_analysis(path, os.path.join(folder, "run.h5"))
    drawn, skipped = [], []
    saved = figures.save
    figures.save = lambda fig, out, name, written: drawn.append(name) or written.append(name) or plt.close(fig)
    try:
        figures.draw([figures.Input(path)], folder, skipped)
        assert "spectra.png" in drawn and not any(n.startswith(("dispersion", "coherence")) for n in drawn), drawn
        for name in ("dispersion", "coherence"):
            assert any(s.startswith(f"{name} from {path}: no /{name}") for s in skipped), skipped
        write_dispersion(path)
        with h5py.File(path, "a") as f:
            del f["dispersion/transverse/omega_error"]
        drawn.clear(), skipped.clear()
        figures.draw([figures.Input(path)], folder, skipped)
        assert "coherence.png" in drawn and "dispersion.png" not in drawn, drawn
        assert f"dispersion from {path}: no /dispersion/transverse/omega_error" in skipped, skipped
        with h5py.File(path, "a") as f:  # a power map written ω-major, and the coherence too
            f["dispersion/transverse/omega_error"] = np.zeros(20)
            power = f["dispersion/power_t"][...].T
            del f["dispersion/power_t"]
            f["dispersion/power_t"] = power
            fraction = f["coherence/fraction"][...].T
            del f["coherence/fraction"]
            f["coherence/fraction"] = fraction
        drawn.clear(), skipped.clear()
        figures.draw([figures.Input(path)], folder, skipped)
        assert not any(n.startswith(("dispersion", "coherence")) for n in drawn), drawn
        assert f"dispersion from {path}: /dispersion/power_t is 4000 × 21, not k × omega (21 × 4000)" in skipped, skipped
        assert f"coherence from {path}: /coherence/fraction is 500 × 25, not y × time (25 × 500)" in skipped, skipped
    finally:
        figures.save = saved
    shutil.rmtree(folder)


CHECKS = [labels_do_not_overlap, paper_line_under_the_fit,
          inset_is_per_unit_force_with_the_wall_rows_masked, every_figure_at_journal_size,
          dispersion_figures_show_the_file, missing_dispersion_is_skipped]

if __name__ == "__main__":
    for check in CHECKS:
        try:
            check()
        except AssertionError as e:
            print(f"{check.__name__}: FAILED: {e}")
            sys.exit(1)
        print(f"{check.__name__}: ok")
