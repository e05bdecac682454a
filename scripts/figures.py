#!/usr/bin/env python3
"""The paper's plots from granwave HDF5 files, as PNG, PDF and SVG (matplotlib, Agg: no display needed).

Usage: figures.py [--out DIR] [--formats png,pdf,svg] FILE.h5 [FILE.h5 ...]   (normally run by `granwave figures`)

Each file is recognised by what it holds (DESIGN §5, io/run_file.h):
  packing.h5   /grains, /stats                 -> Fig. 2: Z and phi against p (needs >= 2 packings)
  run.h5       /reference, /probes, /events,   -> Fig. 3a: sigma_yy(t) at the probes, A B A' B' marked
               /static, /grid                  -> Fig. 4a: static sigma_xx, sigma_yy, sigma_xy profiles
  analysis.h5  /statics, /elastic, /waves       -> Fig. 4a from its profiles per unit force, with the
               (analysis/analysis_file.cpp write_h5)      elastic references of the run's walls as lines
                                                -> Fig. 4b: W against depth, fitted slopes, elastic W
                                                -> spectra of the probes, arrival time against distance
               (other layouts are searched for x + sigma_* + depth|y, width|fwhm + depth|y,
               frequency + amplitude)
Whatever a figure needs and the inputs lack is skipped, and the script says so.

Exit status: 0 done (possibly with figures skipped), 2 bad input (numpy/h5py/matplotlib
missing, missing file, not HDF5, not a granwave file). --quiet: only what was skipped is said.
"""
import argparse
import os
import re
import sys

try:
    import numpy as np
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle
    from matplotlib.text import Text
    from matplotlib.transforms import Bbox
except ImportError as e:  # pragma: no cover - depends on the interpreter
    sys.stderr.write(
        f"figures.py: the Python module '{e.name}' is missing for {sys.executable}; "
        "use Debian's /usr/bin/python3 with python3-numpy, python3-h5py and python3-matplotlib "
        "(apt-get install python3-matplotlib python3-h5py)\n"
    )
    sys.exit(2)  # bad input: the interpreter given cannot draw

EVENT_MARKERS = {"A": "^", "B": "o", "A'": "v", "B'": "s"}
DPI = 130
# Every figure is written in each of these: PNG to look at, PDF and SVG (vector) for a paper.
FORMATS = ["png", "pdf", "svg"]
# The paper's reference lines sit under the data and fits, drawn light, so they never hide them.
PAPER_ZORDER = 1
# SVG text stays text (editable in a paper's figure), and PDF embeds TrueType fonts.
matplotlib.rcParams["svg.fonttype"] = "none"
matplotlib.rcParams["pdf.fonttype"] = 42


class BadInput(Exception):
    """Bad input: exit status 2."""


QUIET = False


def say(msg):
    if not QUIET:
        print(f"figures: {msg}")


def text(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray) and value.shape == ():
        return text(value[()])
    return str(value)


def attr(obj, name, default=""):
    return text(obj.attrs[name]) if name in obj.attrs else default


def strings(ds):
    return [text(v).rstrip("\x00") for v in ds[...].ravel()]


def column(f, name):
    return np.asarray(f[name][...], dtype=float).ravel()


def units(f, name, default="?"):
    return attr(f[name], "unit", default) if name in f else default


def slug(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "x"


RUN_LAYOUT = 2  # the run.h5 layout version these figures read (io/run_file.h run_file::layout_version)


class Input:
    """One input file, opened, with its kind."""

    def __init__(self, path):
        if not os.path.exists(path):
            raise BadInput(f"{path}: no such file")
        if not h5py.is_hdf5(path):
            raise BadInput(f"{path}: not an HDF5 file")
        self.path = path
        self.f = h5py.File(path, "r")
        f = self.f
        if "grains/x" in f:
            self.kind = "packing"
        elif "reference/x" in f or "probes/time" in f:
            self.kind = "run"
            version = f.attrs.get("layout_version")
            if version is None or int(version) != RUN_LAYOUT:
                found = "1" if version is None else str(int(version))
                raise BadInput(f"{path}: run.h5 layout version {found}; these figures read layout version "
                               f"{RUN_LAYOUT} (io/run_file.h): rerun 'granwave run' on its scene to rewrite it")
        elif "granwave_version" in f.attrs or "scene_name" in f.attrs:
            self.kind = "analysis"
        else:
            raise BadInput(f"{path}: not a granwave file (no /grains, /reference or granwave_version attribute)")
        self.scene = attr(f, "scene_name")
        self.tag = ""


def save(fig, out, name, written):
    """Writes `name` (given with .png) in every format of FORMATS."""
    base = os.path.splitext(name)[0]
    for ext in FORMATS:
        path = os.path.join(out, f"{base}.{ext}")
        fig.savefig(path, dpi=DPI)
        written.append(path)
        say(f"wrote {path}")
    plt.close(fig)


def place_labels(ax, items, fontsize=9):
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


# ----------------------------------------------------------------------------------------------
# Fig. 3a: sigma_yy(t) at the probes, events marked.


def probe_label(pos, p):
    if pos is not None and p < len(pos):
        x, y = pos[p]
        return f"probe {p}: x = {x:g} l, depth {-y:g} l"
    return f"probe {p}"


def static_map(ax, f, pos, colours):
    """The inset of Fig. 3a: the static sigma_yy field with the probe cells drawn as squares."""
    g = f["grid"].attrs
    s = np.asarray(f["static/sigma_yy"][...], dtype=float)
    nx, ny = int(g["nx"]), int(g["ny"])
    s = s.reshape(ny, nx)
    ix0, iy0 = int(g["ix_min"]), int(g["iy_min"])
    finite = np.abs(s[np.isfinite(s)])
    v = np.percentile(finite, 99) if finite.size else 1.0
    v = v if v > 0 else 1.0
    im = ax.imshow(s, origin="lower", cmap="RdBu_r", vmin=-v, vmax=v,
                   extent=(ix0 - 0.5, ix0 + nx - 0.5, iy0 - 0.5, iy0 + ny - 0.5), interpolation="nearest")
    for p, (x, y) in enumerate(pos if pos is not None else []):
        ax.add_patch(Rectangle((x - 0.5, y - 0.5), 1, 1, fill=False, ec=colours[p], lw=2))
    ax.plot([0], [0], marker="o", mfc="white", mec="black", ms=6)
    ax.set_xlabel("x [l]")
    ax.set_ylabel("y [l]")
    ax.set_title(r"static $\sigma_{yy}$, probes", fontsize=10)
    cb = plt.colorbar(im, ax=ax, fraction=0.046, pad=0.04)
    cb.set_label(r"$\sigma_{yy}$ [N/m]")


def fig3a(inp, out, written, skipped):
    f = inp.f
    name = "Fig. 3a (sigma_yy(t) at the probes)"
    if "probes/time" not in f or "probes/sigma_yy" not in f:
        skipped.append(f"{name} for {inp.path}: no /probes/time or /probes/sigma_yy")
        return
    t = column(f, "probes/time")
    s = np.asarray(f["probes/sigma_yy"][...], dtype=float)
    s = s.reshape(s.shape[0], -1) if s.ndim != 1 else s[:, None]
    n = min(len(t), s.shape[0])
    if n < 2 or s.shape[1] == 0:
        skipped.append(f"{name} for {inp.path}: fewer than two probe samples")
        return
    t, s = t[:n] * 1e6, s[:n]
    nprobe = s.shape[1]
    pos = np.asarray(f["probes/position"][...], dtype=float).reshape(-1, 2) if "probes/position" in f else None
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(nprobe, 2)))

    events = []
    if "events/kind" in f and "events/time" in f:
        kinds = strings(f["events/kind"])
        etime = column(f, "events/time")
        eprobe = column(f, "events/probe") if "events/probe" in f else np.full(len(kinds), -1.0)
        evalue = column(f, "events/value") if "events/value" in f else np.full(len(kinds), np.nan)
        for k, kind in enumerate(kinds[: len(etime)]):
            events.append((kind, etime[k] * 1e6, int(eprobe[k]) if np.isfinite(eprobe[k]) else -1, evalue[k]))
    else:
        skipped.append(f"event marks in Fig. 3a for {inp.path}: no /events")
    marked = [e for e in events if e[0] in EVENT_MARKERS and 0 <= e[2] < nprobe]
    # The propagative part is short next to the relaxation: the upper panel shows it, the lower one the whole run.
    t_events = max([e[1] for e in marked], default=0.0)
    t_zoom = min(t[-1], 1.6 * t_events) if t_events > 0 else min(t[-1], t[0] + 0.1 * (t[-1] - t[0]))
    has_map = "static/sigma_yy" in f and "grid" in f and pos is not None

    fig = plt.figure(figsize=(13, 7.5))
    grid = fig.add_gridspec(2, 2, width_ratios=[2.6, 1], height_ratios=[1.6, 1], hspace=0.32, wspace=0.3)
    ax = fig.add_subplot(grid[0, 0])
    ax_all = fig.add_subplot(grid[1, 0])
    for p in range(nprobe):
        for a in (ax, ax_all):
            a.plot(t, s[:, p], color=colours[p], lw=1.2, label=probe_label(pos, p))
    labels_at = []
    for kind, te, p, v in marked:
        if not np.isfinite(v):
            v = np.interp(te, t, s[:, p])
        ax.plot([te], [v], marker=EVENT_MARKERS[kind], ms=8, mfc=colours[p], mec="black", zorder=5, ls="none")
        labels_at.append((f"{kind}$_{{{p}}}$" if nprobe > 1 else kind, te, v))
    # The relaxation spans decades after the front: a log time axis shows both (t > 0 only).
    positive = t > 0
    if np.count_nonzero(positive) >= 2:
        ax_all.set_xscale("log")
        ax_all.set_xlim(t[positive][0], t[-1])
    for kind, te, p, v in events:
        if kind == "equilibrium" and te > 0:
            ax_all.axvline(te, color="0.4", ls=":", lw=1)
            ax_all.annotate("equilibrium", (te, 1.0), xycoords=("data", "axes fraction"), xytext=(-4, -12),
                            textcoords="offset points", ha="right", fontsize=8, color="0.3")
    for a in (ax, ax_all):
        a.axhline(0.0, color="0.6", lw=0.6)
        a.set_xlabel("time t [µs]")
        a.set_ylabel(r"$\sigma_{yy}$ response [" + units(f, "probes/sigma_yy", "N/m") + "]")
        a.grid(alpha=0.25)
        a.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    ax.set_xlim(t[0], t_zoom)
    ax.set_title("propagative regime" + (": events A, B, A', B' (subscript: probe)" if marked else ""),
                 fontsize=10)
    ax_all.set_title("whole run on a log time axis: relaxation to the static state", fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    for kind, m in EVENT_MARKERS.items():
        if any(e[0] == kind for e in marked):
            handles.append(Line2D([], [], marker=m, ls="none", mfc="white", mec="black", ms=8))
            labels.append({"A": "A: first peak", "B": "B: relaxed level", "A'": "A': reflected peak",
                           "B'": "B': relaxed again"}[kind])
    legend_ax = fig.add_subplot(grid[1, 1])
    legend_ax.axis("off")
    legend_ax.legend(handles, labels, fontsize=8, loc="center")
    if has_map:
        static_map(fig.add_subplot(grid[0, 1]), f, pos, colours)
    fy = f.attrs.get("force_y_N")
    force = f", f = {abs(float(fy)):.3g} N" if fy is not None else ""
    where = f"{nprobe} probes"
    if pos is not None and len(pos) == nprobe and np.all(pos[:, 0] == pos[0, 0]):
        where = f"x = {pos[0, 0]:g} l and {nprobe} depths"
    fig.suptitle(r"$\sigma_{yy}(t)$ at " + where + " (Fig. 3a)" + force)
    place_labels(ax, labels_at)  # last: the layout is final
    save(fig, out, f"fig3a_probes{inp.tag}.png", written)


# ----------------------------------------------------------------------------------------------
# Profiles (Fig. 4a) and widths (Fig. 4b).

LINESTYLES = ["-", "--", "-.", ":"]


def choose_depths(available, preferred):
    """Indices into `available` (depths [l] below the force): the preferred depths (the probes') where
    they exist, else all of them up to five, else four spread evenly."""
    available = np.asarray(available, dtype=float)
    hits = [int(np.argmin(np.abs(available - d))) for d in preferred if np.min(np.abs(available - d)) < 0.25]
    hits = sorted(set(hits), key=lambda i: available[i])
    if len(hits) >= 2:
        return hits
    order = list(np.argsort(available))
    if len(order) <= 5:
        return order
    return [order[int(round(k))] for k in np.linspace(0, len(order) - 1, 4)]


def probe_depths(f):
    for name in ("waves/probe_position", "probes/position"):
        if name in f:
            pos = np.asarray(f[name][...], dtype=float).reshape(-1, 2)
            return [-y for y in pos[:, 1] if y < 0]
    return []


def stress_unit(unit):
    """Axis unit: analysis.h5 stores σ·l/f as '1/l', i.e. σ in units of f/l."""
    return "f/l" if unit in ("1/l", "f/l") else unit


def run_profiles(inp):
    """Static profiles from run.h5 /static on its grid, rows at the probe depths (or evenly spread)."""
    f = inp.f
    if "grid" not in f or not all(f"static/sigma_{c}" in f for c in ("xx", "yy", "xy")):
        return None
    g = f["grid"].attrs
    nx, ny, ix0, iy0 = int(g["nx"]), int(g["ny"]), int(g["ix_min"]), int(g["iy_min"])
    x = ix0 + np.arange(nx, dtype=float)
    rows = iy0 + np.arange(ny)
    below = [k for k in range(ny) if 1 <= -rows[k] <= -iy0 - 1]  # leave out the row at the wall
    if not below:
        return None
    depths = -rows[below].astype(float)
    rows_used = [below[i] for i in choose_depths(depths, probe_depths(f))]
    comps = {}
    for c in ("xx", "yy", "xy"):
        field = np.asarray(f[f"static/sigma_{c}"][...], dtype=float).reshape(ny, nx)
        comps[c] = field[rows_used]
    return {"x": x, "depths": -rows[rows_used].astype(float), "sim": comps, "elastic": {}, "error": {},
            "unit": units(f, "static/sigma_yy", "N/m"), "source": f"{inp.path} /static (no analysis.h5 given)"}


def statics_profiles(inp, skipped):
    """analysis.h5 as `granwave analyze` writes it: /statics/{x, y, sigma_*[, sigma_*_error]} per unit
    force, and /elastic/<reference>/{y, sigma_*} on the same x. The references with the run's walls
    (/geometry@walls) are drawn; the others are said to be left out."""
    f = inp.f
    if not all(n in f for n in ("statics/x", "statics/y", "statics/sigma_yy")):
        return None
    x, y = column(f, "statics/x"), column(f, "statics/y")
    below = np.where(y < 0)[0]
    if not len(below):
        return None
    rows = [below[i] for i in choose_depths(-y[below], probe_depths(f))]
    rows.sort(key=lambda r: -y[r])
    prof = {"x": x, "depths": -y[rows], "sim": {}, "elastic": {}, "error": {},
            "unit": units(f, "statics/sigma_yy", "1/l"), "source": f"{inp.path} /statics, /elastic"}
    for c in ("xx", "yy", "xy"):
        name = f"statics/sigma_{c}"
        if name in f:
            prof["sim"][c] = np.asarray(f[name][...], dtype=float).reshape(len(y), len(x))[rows]
        if name + "_error" in f:
            prof["error"][c] = np.asarray(f[name + "_error"][...], dtype=float).reshape(len(y), len(x))[rows]
    walls = attr(f["geometry"], "walls") if "geometry" in f else ""
    left_out = []
    if "elastic" in f:
        for ref, g in f["elastic"].items():
            if not isinstance(g, h5py.Group) or "y" not in g:
                continue
            if walls and not ref.endswith(walls):
                left_out.append(ref)
                continue
            ey = column(g, "y")
            curves = {}
            for c in ("xx", "yy", "xy"):
                if f"sigma_{c}" not in g:
                    continue
                v = np.asarray(g[f"sigma_{c}"][...], dtype=float).reshape(len(ey), -1)
                if v.shape[1] != len(x):
                    continue
                picked = np.full((len(rows), len(x)), np.nan)
                for k, r in enumerate(rows):
                    match = np.where(np.isclose(ey, y[r]))[0]
                    if len(match):
                        picked[k] = v[match[0]]
                curves[c] = (x, picked)
            if curves:
                prof["elastic"][ref] = curves
    if left_out:
        skipped.append(f"elastic references {', '.join(left_out)} in Fig. 4a: not the run's walls ({walls})")
    return prof


def walk(f):
    out = {}

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            out[name] = obj

    f.visititems(visit)
    return out


def depth_of(group, n):
    """Depths [l] (positive below the force) of the n rows of a profile group, if it says."""
    for key, sign in (("depth", 1.0), ("depths", 1.0), ("y", -1.0)):
        if key in group and isinstance(group[key], h5py.Dataset):
            v = np.asarray(group[key][...], dtype=float).ravel()
            if len(v) == n:
                return sign * v
        if key in group.attrs:
            v = np.asarray(group.attrs[key], dtype=float).ravel()
            if len(v) == n:
                return sign * v
    return None


def generic_profiles(inp):
    """Fallback for another analysis layout: a group with `x` and sigma_{xx,yy,xy} (rows × x, rows at
    `depth` or `y`); names with `elastic` are elastic curves, `*_error` the error bars."""
    f = inp.f
    found = None
    for name, ds in walk(f).items():
        m = re.fullmatch(r"(.*/)?((elastic_)?sigma_(xx|yy|xy))(_(elastic|error|stderr|std_error))?", name)
        if not m:
            continue
        parent = f[m.group(1).rstrip("/")] if m.group(1) else f["/"]
        if "x" not in parent:
            continue
        x = np.asarray(parent["x"][...], dtype=float).ravel()
        v = np.asarray(ds[...], dtype=float)
        v = v[None, :] if v.ndim == 1 else v
        depths = depth_of(parent, v.shape[0])
        if v.shape[-1] != len(x) or depths is None:
            continue
        is_elastic = bool(m.group(3)) or m.group(6) == "elastic" or "elastic" in (m.group(1) or "").lower()
        is_error = m.group(6) in ("error", "stderr", "std_error")
        comp = m.group(4)
        if found is None:
            found = {"x": x, "depths": depths, "sim": {}, "elastic": {}, "error": {}, "unit": "?",
                     "source": f"{inp.path} /{m.group(1) or ''}"}
        if len(depths) != len(found["depths"]) or (len(x) != len(found["x"]) and not is_elastic):
            continue
        if is_elastic:
            found["elastic"].setdefault("elastic", {})[comp] = (x, v)
        elif is_error:
            found["error"][comp] = v
        else:
            found["sim"][comp] = v
            found["unit"] = attr(ds, "unit", found["unit"])
    if not found or not found["sim"]:
        return None
    keep = [d > 0 for d in found["depths"]]
    if any(keep):
        found["depths"] = found["depths"][keep]
        for group in (found["sim"], found["error"]):
            for c in group:
                group[c] = group[c][keep]
        for curves in found["elastic"].values():
            for c in curves:
                curves[c] = (curves[c][0], curves[c][1][keep])
    return found


def fig4a(prof, inp, out, written, label):
    x, depths, sim = prof["x"], prof["depths"], prof["sim"]
    unit = stress_unit(prof["unit"])
    colours = plt.cm.plasma(np.linspace(0.0, 0.8, max(len(depths), 2)))
    fig = plt.figure(figsize=(12, 6.5))
    grid = fig.add_gridspec(2, 2, width_ratios=[1.6, 1], hspace=0.35, wspace=0.25)
    axes = {"yy": fig.add_subplot(grid[:, 0]), "xx": fig.add_subplot(grid[0, 1]), "xy": fig.add_subplot(grid[1, 1])}
    refs = list(prof["elastic"])
    for comp, ax in axes.items():
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(alpha=0.25)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        ax.set_xlabel("x [l]")
        ax.set_ylabel(rf"$\sigma_{{{comp}}}$ [{unit}]")
        if comp not in sim:
            ax.text(0.5, 0.5, f"no sigma_{comp}", transform=ax.transAxes, ha="center")
            continue
        for k, d in enumerate(depths):
            err = prof["error"].get(comp)
            if err is not None:
                ax.errorbar(x, sim[comp][k], yerr=err[k], fmt="o", ms=4, color=colours[k], lw=0.8, capsize=2,
                            label=f"depth {d:g} l")
            else:
                ax.plot(x, sim[comp][k], "o-" if not refs else "o", ms=4, lw=0.6, color=colours[k],
                        label=f"depth {d:g} l")
            for r, ref in enumerate(refs):
                if comp in prof["elastic"][ref]:
                    xe, ve = prof["elastic"][ref][comp]
                    ax.plot(xe, ve[k], LINESTYLES[r % len(LINESTYLES)], lw=1.5, color=colours[k])
    axes["yy"].set_title(r"vertical stress $\sigma_{yy}$ (main plot of Fig. 4a)", fontsize=10)
    axes["xx"].set_title(r"$\sigma_{xx}$", fontsize=10)
    axes["xy"].set_title(r"$\sigma_{xy}$", fontsize=10)
    handles, labels = axes["yy"].get_legend_handles_labels()
    if refs:
        handles.append(Line2D([], [], marker="o", ls="none", color="0.3"))
        labels.append("simulation (symbols)")
        for r, ref in enumerate(refs):
            handles.append(Line2D([], [], ls=LINESTYLES[r % len(LINESTYLES)], color="0.3"))
            labels.append(f"elasticity: {ref.replace('_', ', ')} walls")
    axes["yy"].legend(handles, labels, fontsize=8)
    fig.suptitle("static stress response at several depths below the force (Fig. 4a)" +
                 ("" if refs else ", no elastic curves in the inputs") +
                 ("; error bars: standard error of the ensemble mean" if prof["error"] else ""))
    fig.text(0.01, 0.005, f"from {prof['source']}", fontsize=7, color="0.4")
    save(fig, out, f"fig4a_profiles{label}.png", written)


def scalar(f, name):
    if name not in f:
        return None
    v = float(np.asarray(f[name][...]).ravel()[0])
    return v if np.isfinite(v) else None


def fwhm_error(x, p, e):
    """First-order standard error of the FWHM of profile p(x) (peak positive) from its standard errors
    e(x): each half-maximum crossing moves by sqrt(e_c^2 + (e_peak/2)^2) / |slope| there, the two
    crossings independently. NaN when a crossing is missing or the slope there vanishes."""
    k = int(np.nanargmax(p))
    half = p[k] / 2.0
    moves = []
    for step in (-1, 1):
        i = k
        while 0 <= i + step < len(p) and p[i + step] > half:
            i += step
        j = i + step
        if not 0 <= j < len(p):
            return np.nan
        slope = (p[j] - p[i]) / (x[j] - x[i])
        a = (half - p[i]) / (p[j] - p[i])
        e_c = (1 - a) * e[i] + a * e[j]
        if slope == 0 or not np.isfinite(slope):
            return np.nan
        moves.append(np.hypot(e_c, e[k] / 2.0) / abs(slope))
    return float(np.hypot(*moves))


def width_errors(f, y, sign):
    """W errors of the rows of /statics where sign·y > 0, from /statics/sigma_yy_error (an ensemble), else None."""
    if "statics/sigma_yy_error" not in f or "statics/x" not in f:
        return None
    x = column(f, "statics/x")
    s = np.asarray(f["statics/sigma_yy"][...], dtype=float).reshape(len(y), len(x))
    e = np.asarray(f["statics/sigma_yy_error"][...], dtype=float).reshape(len(y), len(x))
    rows = np.where(sign * y > 0)[0]
    # Above the force the profile is −σ_yy (the width of the tension lobe), as in /statics/fwhm.
    return np.array([fwhm_error(x, s[r] * (1 if sign < 0 else -1), e[r]) for r in rows])


def statics_widths(inp):
    """W(y) of analysis.h5: /statics/{y, fwhm, width_slope_below[_error]} and /elastic/<ref>/{y, fwhm};
    with an ensemble's /statics/sigma_yy_error also the W errors (fwhm_error)."""
    f = inp.f
    if "statics/fwhm" not in f or "statics/y" not in f:
        return None
    y, w = column(f, "statics/y"), column(f, "statics/fwhm")
    if len(y) != len(w):
        return None
    series = [{"label": "simulation, below the force", "depth": -y[y < 0], "w": w[y < 0], "kind": "sim",
               "slope": scalar(f, "statics/width_slope_below"), "slope_error": scalar(f, "statics/width_slope_below_error"),
               "w_error": width_errors(f, y, -1)},
              {"label": r"simulation, above the force ($-\sigma_{yy}$)", "depth": y[y > 0], "w": w[y > 0],
               "kind": "above", "slope": scalar(f, "statics/width_slope_above"),
               "slope_error": scalar(f, "statics/width_slope_above_error"), "w_error": width_errors(f, y, 1)}]
    walls = attr(f["geometry"], "walls") if "geometry" in f else ""
    if "elastic" in f:
        for ref, g in f["elastic"].items():
            if not isinstance(g, h5py.Group) or "y" not in g or "fwhm" not in g:
                continue
            ey, ew = column(g, "y"), column(g, "fwhm")
            if len(ey) != len(ew):
                continue
            series.append({"label": f"elasticity: {ref.replace('_', ', ')} walls", "depth": -ey[ey < 0],
                           "w": ew[ey < 0], "kind": "elastic", "slope": scalar(g, "width_slope_below"),
                           "slope_error": None, "faint": bool(walls) and not ref.endswith(walls)})
    return series


def generic_widths(inp):
    """Fallback: a dataset named width|fwhm|W with a sibling depth|y."""
    f = inp.f
    series = []
    for name, ds in walk(f).items():
        base = name.rsplit("/", 1)[-1]
        if not re.fullmatch(r"(?i)(w|width|widths|fwhm)(_(elastic|sim|simulation))?", base):
            continue
        parent = f[name.rsplit("/", 1)[0]] if "/" in name else f["/"]
        w = np.asarray(ds[...], dtype=float).ravel()
        d = depth_of(parent, len(w))
        if d is None or len(w) < 2:
            continue
        kind = "elastic" if "elastic" in name.lower() else "sim"
        series.append({"label": name, "depth": d[d > 0], "w": w[d > 0], "kind": kind, "slope": None,
                       "slope_error": None})
    return series


def fig4b(series, inp, out, written):
    fig, ax = plt.subplots(figsize=(7.5, 5.8))
    errors_shown = False
    dmax = 0.0
    r = 0
    for s in series:
        good = np.isfinite(s["w"]) & (s["depth"] > 0)
        d, w = s["depth"][good], s["w"][good]
        if not len(d):
            continue
        dmax = max(dmax, d.max())
        slope = s["slope"]
        if slope is None and len(d) >= 2:
            slope = float(np.sum(d * w) / np.sum(d * d))
        fit = ""
        if slope is not None:
            fit = f": W = {slope:.2f}" + (f" ± {s['slope_error']:.2f}" if s.get("slope_error") else "") + " y"
        if s["kind"] == "elastic":
            # As in Fig. 4a: layer solid, strip dashed; references with the other walls faint.
            style = "--" if "strip" in s["label"] else LINESTYLES[r % len(LINESTYLES)] if "layer" not in s["label"] else "-"
            ax.plot(d, w, style, lw=1.6 if not s.get("faint") else 0.9, alpha=1.0 if not s.get("faint") else 0.45,
                    color="0.25" if not s.get("faint") else "0.6", label=s["label"] + fit)
            r += 1
        else:
            line, = ax.plot(d, w, "o" if s["kind"] == "sim" else "s", ms=7 if s["kind"] == "sim" else 5,
                            mfc=None if s["kind"] == "sim" else "none", label=s["label"] + fit, zorder=3)
            if s.get("w_error") is not None:
                ax.errorbar(d, w, yerr=np.asarray(s["w_error"])[good], fmt="none", ecolor=line.get_color(), lw=0.9,
                            capsize=2.5, zorder=3)
                errors_shown = True
            if slope is not None:
                ax.plot([0, d.max()], [0, slope * d.max()], "--", lw=1.4, color=line.get_color(), zorder=4)
    if dmax <= 0:
        plt.close(fig)
        return False
    # The paper's slopes as wide pale bands under everything: the fits (dashed, on top) stay visible
    # even where they coincide with them.
    yy = np.array([0, dmax])
    ax.plot(yy, 1.15 * yy, "-", color="tab:orange", lw=5, alpha=0.25, solid_capstyle="butt", zorder=PAPER_ZORDER,
            label="paper: W = 1.15 y (simulation)")
    ax.plot(yy, 1.30 * yy, "-", color="0.5", lw=5, alpha=0.25, solid_capstyle="butt", zorder=PAPER_ZORDER,
            label="paper: W = 1.30 y (elastic)")
    ax.set_xlabel("depth y [l] (distance from the force)")
    ax.set_ylabel(r"width W (FWHM of $\sigma_{yy}$) [l]")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.grid(alpha=0.25)
    ax.legend(fontsize=7.5)
    ax.set_title("width of the stress profile against depth (Fig. 4b)" +
                 ("\nerror bars: ensemble standard errors propagated to first order" if errors_shown else ""),
                 fontsize=11)
    fig.tight_layout()
    save(fig, out, f"fig4b_width{inp.tag}.png", written)
    return True


# ----------------------------------------------------------------------------------------------
# Waves: spectra of the probes and arrival times against distance.


def analysis_spectra(inp):
    f = inp.f
    found = []
    for name, ds in walk(f).items():
        if name.rsplit("/", 1)[-1] not in ("frequency", "frequencies"):
            continue
        parent_name = name.rsplit("/", 1)[0] if "/" in name else "/"
        parent = f[parent_name]
        amp = next((parent[k] for k in ("amplitude", "amplitudes", "power", "spectrum") if k in parent), None)
        if amp is None:
            continue
        fr = np.asarray(ds[...], dtype=float).ravel()
        a = np.asarray(amp[...], dtype=float)
        a = a[None, :] if a.ndim == 1 else a
        if a.shape[-1] != len(fr):
            if a.shape[0] != len(fr):
                continue
            a = a.T
        found.append({"group": parent_name, "frequency": fr, "amplitude": a, "unit": attr(amp, "unit", "?"),
                      "name": amp.name.rsplit("/", 1)[-1], "window": attr(amp, "window")})
    return found


def fig_waves(spectra, inp, out, written):
    f = inp.f
    arrivals = [(k, label) for k, label in (("arrival_envelope", "envelope"), ("arrival_correlation", "cross-correlation"),
                                            ("arrival_front", "event front")) if f"waves/{k}" in f]
    has_arrivals = "waves/distance" in f and arrivals
    panels = len(spectra) + (1 if has_arrivals else 0)
    fig, axes = plt.subplots(panels, 1, figsize=(8.5, 3.9 * panels), squeeze=False)
    pos = np.asarray(f["waves/probe_position"][...], dtype=float).reshape(-1, 2) if "waves/probe_position" in f else None
    dominant = np.asarray(f["waves/dominant_frequency"][...], dtype=float) if "waves/dominant_frequency" in f else None
    for ax, sp in zip(axes[: len(spectra), 0], spectra):
        colours = plt.cm.viridis(np.linspace(0, 0.85, max(sp["amplitude"].shape[0], 2)))
        positive = sp["frequency"] > 0
        for p, row in enumerate(sp["amplitude"]):
            ax.loglog(sp["frequency"][positive] * 1e-3, np.abs(row[positive]), color=colours[p], lw=1,
                      label=probe_label(pos, p) if pos is not None else f"probe {p}")
            if dominant is not None and p < len(dominant):
                for fd in np.atleast_1d(dominant[p]):
                    if np.isfinite(fd) and fd > 0:
                        ax.axvline(fd * 1e-3, color=colours[p], lw=0.6, ls=":")
        ax.set_xlabel("frequency [kHz]")
        ax.set_ylabel(f"{sp['name']} [{sp['unit']}]")
        note = f", {sp['window']} window" if sp["window"] else ""
        ax.set_title(f"amplitude spectra of the probe response (/{sp['group'].lstrip('/')}{note}; dotted: dominant peaks)",
                     fontsize=9)
        ax.grid(alpha=0.25, which="both")
        ax.legend(fontsize=8)
    if has_arrivals:
        ax = axes[-1, 0]
        dist = column(f, "waves/distance") * 1e3
        for k, label in arrivals:
            t = column(f, f"waves/{k}") * 1e6
            good = np.isfinite(t) & np.isfinite(dist[: len(t)])
            speed_name = {"arrival_envelope": "envelope", "arrival_correlation": "correlation",
                          "arrival_front": "front"}[k]
            speed = scalar(f, f"waves/speed/{speed_name}/speed")
            err = scalar(f, f"waves/speed/{speed_name}/speed_error")
            delay = scalar(f, f"waves/speed/{speed_name}/delay")
            text_speed = f": c = {speed:.0f}" + (f" ± {err:.0f}" if err else "") + " m/s" if speed else ""
            line, = ax.plot(dist[: len(t)][good], t[good], "o", label=label + text_speed)
            if speed and delay is not None:
                dd = np.array([0, dist.max()])
                ax.plot(dd, (delay + dd * 1e-3 / speed) * 1e6, "--", lw=0.9, color=line.get_color())
        ax.set_xlabel("distance from the force [mm]")
        ax.set_ylabel("arrival time [µs]")
        ax.set_xlim(0, None)
        ax.grid(alpha=0.25)
        ax.legend(fontsize=8)
        ax.set_title("arrival of the front at the probes; slope = 1/c", fontsize=9)
    headline = ""
    c = scalar(f, "waves/speed/front/speed")
    if c:
        e = scalar(f, "waves/speed/front/speed_error")
        headline = f"wave speed c = {c:.0f}" + (f" ± {e:.0f}" if e else "") + " m/s (event front, the one to quote)"
    fig.suptitle("waves at the probes: spectra and arrival times" + ("\n" + headline if headline else ""),
                 fontweight="normal")
    fig.tight_layout()
    save(fig, out, f"spectra{inp.tag}.png", written)

# ----------------------------------------------------------------------------------------------
# Fig. 2: Z and phi against p.

# The paper's values (DESIGN §3): p [N/m] -> Z, phi; and the fit Z - Zc ~ p^0.27, Zc = 3.8.
PAPER_P = np.array([2e1, 2e2, 2e3])
PAPER_Z = np.array([3.9, 4.1, 4.3])
PAPER_PHI = np.array([0.838, 0.842, 0.860])


def fig2(packings, out, written, skipped):
    rows = []
    for inp in packings:
        f = inp.f
        if not all(f"stats/{k}" in f for k in ("pressure", "z", "phi")):
            skipped.append(f"{inp.path} in Fig. 2: no /stats/pressure, /stats/z or /stats/phi")
            continue
        rows.append((float(f["stats/pressure"][()]), float(f["stats/z"][()]), float(f["stats/phi"][()]), inp))
    if len(rows) < 2:
        skipped.append(f"Fig. 2 (Z and phi against p): needs two or more packing.h5 files with /stats, got {len(rows)}")
        return
    rows.sort(key=lambda r: r[0])
    p = np.array([r[0] for r in rows])
    z = np.array([r[1] for r in rows])
    phi = np.array([r[2] for r in rows])
    fig, (az, ap) = plt.subplots(1, 2, figsize=(11, 4.8))
    az.semilogx(p, z, "o-", label="granwave (rattlers excluded)")
    az.semilogx(PAPER_P, PAPER_Z, "s", mfc="none", color="0.3", label="paper")
    pp = np.geomspace(min(p.min(), PAPER_P.min()) / 2, max(p.max(), PAPER_P.max()) * 2, 100)
    a = (4.3 - 3.8) / 2e3 ** 0.27
    az.semilogx(pp, 3.8 + a * pp ** 0.27, ":", color="0.5", label=r"paper: $Z - 3.8 \propto p^{0.27}$")
    az.axhline(4.0, color="0.8", lw=0.8)
    az.set_xlabel("pressure p [N/m]")
    az.set_ylabel("coordination number Z [-]")
    az.legend(fontsize=8)
    az.grid(alpha=0.25, which="both")
    ap.semilogx(p, phi, "o-", label="granwave")
    ap.semilogx(PAPER_P, PAPER_PHI, "s", mfc="none", color="0.3", label="paper")
    ap.set_xlabel("pressure p [N/m]")
    ap.set_ylabel(r"packing fraction $\phi$ [-]")
    ap.legend(fontsize=8)
    ap.grid(alpha=0.25, which="both")
    fig.suptitle(f"coordination and packing fraction against pressure (Fig. 2), {len(rows)} packings")
    fig.tight_layout()
    save(fig, out, "fig2_coordination.png", written)


# ----------------------------------------------------------------------------------------------


def assign_tags(inputs):
    """Output-name suffixes: none when a kind occurs once, else the scene name (and a number if needed)."""
    by_kind = {}
    for inp in inputs:
        by_kind.setdefault(inp.kind, []).append(inp)
    for group in by_kind.values():
        if len(group) == 1:
            continue
        seen = {}
        for inp in group:
            base = slug(inp.scene or os.path.basename(os.path.dirname(os.path.abspath(inp.path))))
            seen[base] = seen.get(base, 0) + 1
            inp.tag = f"_{base}" if seen[base] == 1 else f"_{base}{seen[base]}"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("inputs", nargs="+", help="analysis.h5, run.h5, packing.h5")
    parser.add_argument("--out", default=None, help="output folder (default <folder of the first input>/figures)")
    parser.add_argument("--quiet", action="store_true", help="print only warnings and errors")
    parser.add_argument("--formats", default=",".join(FORMATS), help="comma-separated: png, pdf, svg (default all)")
    args = parser.parse_args(argv)
    global QUIET
    QUIET = args.quiet
    formats = [x.strip().lower() for x in args.formats.split(",") if x.strip()]
    bad = [x for x in formats if x not in ("png", "pdf", "svg")]
    if bad or not formats:
        sys.stderr.write(f"figures.py: error: --formats {args.formats}: choose from png, pdf, svg\n")
        return 2
    FORMATS[:] = formats
    try:
        inputs = [Input(p) for p in args.inputs]
    except (BadInput, OSError) as e:
        sys.stderr.write(f"figures.py: error: {e}\n")
        return 2
    out = args.out or os.path.join(os.path.dirname(args.inputs[0]) or ".", "figures")
    os.makedirs(out, exist_ok=True)
    assign_tags(inputs)
    written, skipped = [], []
    runs = [i for i in inputs if i.kind == "run"]
    analyses = [i for i in inputs if i.kind == "analysis"]
    packings = [i for i in inputs if i.kind == "packing"]
    for inp in inputs:
        say(f"{inp.path}: {inp.kind}{' (scene ' + inp.scene + ')' if inp.scene else ''}")

    for inp in runs:
        fig3a(inp, out, written, skipped)

    # Fig. 4a: an analysis' profiles (with elastic curves) take the place of the raw run profiles.
    profiled = elastic = False
    for inp in analyses:
        prof = statics_profiles(inp, skipped) or generic_profiles(inp)
        if prof:
            fig4a(prof, inp, out, written, inp.tag)
            profiled = True
            elastic = elastic or bool(prof["elastic"])
        else:
            skipped.append(f"Fig. 4a from {inp.path}: no /statics profiles (x, y, sigma_*) found")
    if not profiled:
        for inp in runs:
            prof = run_profiles(inp)
            if prof:
                fig4a(prof, inp, out, written, inp.tag)
                profiled = True
            else:
                skipped.append(f"Fig. 4a from {inp.path}: no /static field (run incomplete?)")
    if not profiled and not runs and not analyses:
        skipped.append("Fig. 4a (static profiles): needs a run.h5 or an analysis.h5")
    elif profiled and not elastic:
        skipped.append("elastic curves in Fig. 4a: no analysis.h5 with /elastic profiles among the inputs")

    drew_width = False
    for inp in analyses:
        series = statics_widths(inp) or generic_widths(inp)
        if series and fig4b(series, inp, out, written):
            drew_width = True
    if not drew_width:
        skipped.append("Fig. 4b (W against depth): no analysis.h5 with /statics/fwhm and /statics/y")

    drew_spectra = False
    for inp in analyses:
        spectra = analysis_spectra(inp)
        if spectra or "waves/distance" in inp.f:
            fig_waves(spectra, inp, out, written)
            drew_spectra = True
    if not drew_spectra:
        skipped.append("spectra: no analysis.h5 with /waves/spectrum/{frequency, amplitude}")

    if packings or not written:
        fig2(packings, out, written, skipped)

    for s in skipped:
        print(f"figures: skipped {s}")  # also with --quiet: a figure is missing
    if not written:
        print("figures: nothing could be drawn from these inputs")
    say(f"{len(written)} figure(s) in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
