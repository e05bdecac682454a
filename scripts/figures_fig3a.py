"""Fig. 3a: sigma_yy(t) at the probes of a run.h5 with the events A, B, A', B' marked, and as its
inset the static sigma_yy field of the run's analysis.h5 (per unit force, wall rows masked)."""
import numpy as np
import matplotlib.pyplot as plt
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from matplotlib.text import Text
from matplotlib.transforms import Bbox

from figures_common import TWO_COLUMN, column, figure, per_unit_force, probe_label, strings, units

EVENT_MARKERS = {"A": "^", "B": "o", "A'": "v", "B'": "s"}
EVENT_NAMES = {"A": "A: first peak", "B": "B: relaxed level", "A'": "A': reflected peak", "B'": "B': relaxed again"}


def place_labels(ax, items, fontsize=7):
    """Annotates each (text, x, y) near its point so that no two labels overlap: each label takes the
    first of a ring of offsets around its point (growing outwards) whose box, in display space, meets
    no label placed before and stays inside the axes."""
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    candidates = [(dx * r, dy * r) for r in (1, 2, 3, 4, 5)
                  for dx, dy in ((5, 5), (5, -13), (-13, 5), (-13, -13), (0, 14), (0, -22))]
    # The markers themselves (about 8 pt wide) are taken before any label.
    half = 5.0 * fig.dpi / 72.0
    placed = [Bbox.from_extents(px - half, py - half, px + half, py + half)
              for px, py in (ax.transData.transform((x, y)) for _, x, y in items)]
    texts = []
    for label, x, y in sorted(items, key=lambda it: it[1]):
        t = ax.annotate(label, (x, y), xytext=candidates[0], textcoords="offset points", fontsize=fontsize,
                        arrowprops=dict(arrowstyle="-", color="0.55", lw=0.5, shrinkA=1, shrinkB=4))
        t.set_in_layout(False)  # placed inside the axes once the layout is final

        def box_at(offset):
            t.set_position(offset)
            t.update_positions(renderer)
            return Text.get_window_extent(t, renderer)  # the text alone, not its leader line

        def fits(box):
            inside = frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1
            return inside and not any(box.overlaps(b) for b in placed)

        chosen = next((o for o in candidates if fits(box_at(o))), candidates[0])
        placed.append(box_at(chosen))
        texts.append(t)
    return texts


def has_static_map(analysis):
    return analysis is not None and all(n in analysis.f for n in ("statics/map/sigma_yy", "statics/map/y", "statics/x"))


def static_map(ax, analysis, pos, colours):
    """The inset: the analysis' static sigma_yy l/f (/statics/map, NaN where the analysis masks a wall
    row) with the probe cells drawn as squares and the loaded grain as a white dot."""
    f = analysis.f
    x, y = column(f, "statics/x"), column(f, "statics/map/y")
    s = np.asarray(f["statics/map/sigma_yy"][...], dtype=float).reshape(len(y), len(x))
    finite = np.abs(s[np.isfinite(s)])
    v = np.percentile(finite, 99) if finite.size else 1.0
    v = v if v > 0 else 1.0
    dx = float(np.median(np.diff(x))) if len(x) > 1 else 1.0
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad("0.72")  # masked rows: walls, not a measurement (not drawn as zero)
    im = ax.imshow(np.ma.masked_invalid(s), origin="lower", cmap=cmap, vmin=-v, vmax=v, interpolation="nearest",
                   extent=(x[0] - dx / 2, x[-1] + dx / 2, y[0] - 0.5, y[-1] + 0.5))
    for p, (px, py) in enumerate(pos if pos is not None else []):
        ax.add_patch(Rectangle((px - 0.5, py - 0.5), 1, 1, fill=False, ec=colours[p], lw=2))
    ax.plot([0], [0], marker="o", mfc="white", mec="black", ms=4)
    ax.set_xlabel("x [l]")
    ax.set_ylabel("y [l]")
    ax.set_title("static response")
    cb = ax.figure.colorbar(im, ax=ax, fraction=0.05, pad=0.03)
    cb.set_label(per_unit_force("yy"))


def events_of(f, inp, skipped):
    """(kind, time [µs], probe, value) of the run's /events."""
    if "events/kind" not in f or "events/time" not in f:
        skipped.append(f"event marks in Fig. 3a for {inp.path}: no /events")
        return []
    kinds = strings(f["events/kind"])
    etime = column(f, "events/time")
    eprobe = column(f, "events/probe") if "events/probe" in f else np.full(len(kinds), -1.0)
    evalue = column(f, "events/value") if "events/value" in f else np.full(len(kinds), np.nan)
    return [(kind, etime[k] * 1e6, int(eprobe[k]) if np.isfinite(eprobe[k]) else -1, evalue[k])
            for k, kind in enumerate(kinds[: len(etime)])]


def fig3a(inp, analysis, skipped):
    """The figure of run `inp` (its inset from `analysis`, the run's analysis.h5, or none), else None."""
    f = inp.f
    name = "Fig. 3a (sigma_yy(t) at the probes)"
    if "probes/time" not in f or "probes/sigma_yy" not in f:
        skipped.append(f"{name} for {inp.path}: no /probes/time or /probes/sigma_yy")
        return None
    t = column(f, "probes/time")
    s = np.asarray(f["probes/sigma_yy"][...], dtype=float)
    s = s.reshape(s.shape[0], -1) if s.ndim != 1 else s[:, None]
    n = min(len(t), s.shape[0])
    if n < 2 or s.shape[1] == 0:
        skipped.append(f"{name} for {inp.path}: fewer than two probe samples")
        return None
    t, s = t[:n] * 1e6, s[:n]
    nprobe = s.shape[1]
    pos = np.asarray(f["probes/position"][...], dtype=float).reshape(-1, 2) if "probes/position" in f else None
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(nprobe, 2)))
    events = events_of(f, inp, skipped)
    marked = [e for e in events if e[0] in EVENT_MARKERS and 0 <= e[2] < nprobe]
    # The propagative part is short next to the relaxation: the upper panel shows it, the lower one the whole run.
    t_events = max([e[1] for e in marked], default=0.0)
    t_zoom = min(t[-1], 1.6 * t_events) if t_events > 0 else min(t[-1], t[0] + 0.1 * (t[-1] - t[0]))

    fig = figure(TWO_COLUMN, 4.4)
    grid = fig.add_gridspec(2, 2, width_ratios=[2.2, 1], height_ratios=[1.5, 1])
    ax = fig.add_subplot(grid[0, 0])
    ax_all = fig.add_subplot(grid[1, 0])
    for p in range(nprobe):
        for a in (ax, ax_all):
            a.plot(t, s[:, p], color=colours[p], lw=0.9, label=probe_label(pos, p))
    labels_at = []
    for kind, te, p, v in marked:
        if not np.isfinite(v):
            v = np.interp(te, t, s[:, p])
        ax.plot([te], [v], marker=EVENT_MARKERS[kind], ms=5, mfc=colours[p], mec="black", mew=0.6, zorder=5, ls="none")
        labels_at.append((f"{kind}$_{{{p}}}$" if nprobe > 1 else kind, te, v))
    # The relaxation spans decades after the front: a log time axis shows both (t > 0 only).
    positive = t > 0
    if np.count_nonzero(positive) >= 2:
        ax_all.set_xscale("log")
        ax_all.set_xlim(t[positive][0], t[-1])
    for kind, te, p, v in events:
        if kind == "equilibrium" and te > 0:
            ax_all.axvline(te, color="0.4", ls=":", lw=1)
            ax_all.annotate("equilibrium", (te, 1.0), xycoords=("data", "axes fraction"), xytext=(-3, -9),
                            textcoords="offset points", ha="right", fontsize=7, color="0.3")
    for a in (ax, ax_all):
        a.axhline(0.0, color="0.6", lw=0.6)
        a.set_xlabel("time t [µs]")
        a.set_ylabel(r"$\sigma_{yy}$ response [" + units(f, "probes/sigma_yy", "N/m") + "]")
        a.grid(alpha=0.25)
        a.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    ax.set_xlim(t[0], t_zoom)
    ax.set_title("propagation")
    ax_all.set_title("relaxation")
    handles, labels = ax.get_legend_handles_labels()
    for kind, m in EVENT_MARKERS.items():
        if any(e[0] == kind for e in marked):
            handles.append(Line2D([], [], marker=m, ls="none", mfc="white", mec="black", ms=5))
            labels.append(EVENT_NAMES[kind])
    legend_ax = fig.add_subplot(grid[1, 1])
    legend_ax.axis("off")
    legend_ax.legend(handles, labels, loc="center")
    if has_static_map(analysis) and pos is not None:
        static_map(fig.add_subplot(grid[0, 1]), analysis, pos, colours)
    else:
        skipped.append(f"static inset of Fig. 3a for {inp.path}: no analysis.h5 of this run (with /statics/map) "
                       "among the inputs")
    place_labels(ax, labels_at)  # last: the layout is final
    return fig
