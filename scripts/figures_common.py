"""What every figure module of scripts/figures.py shares: the Python modules it needs, reading
granwave HDF5 files (one opened input and its kind), and writing a figure in every format."""
import os
import re
import sys

try:
    import numpy as np
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - depends on the interpreter
    sys.stderr.write(
        f"figures.py: the Python module '{e.name}' is missing for {sys.executable}; "
        "use Debian's /usr/bin/python3 with python3-numpy, python3-h5py and python3-matplotlib "
        "(apt-get install python3-matplotlib python3-h5py)\n"
    )
    sys.exit(2)  # bad input: the interpreter given cannot draw

# Figures are drawn at the size they are printed in a journal, so that the text sizes below are
# the printed sizes (7 pt the smallest a journal accepts): one column (3.4 in) or the page's two
# columns (7 in) wide [in].
ONE_COLUMN = 3.4
TWO_COLUMN = 7.0
DPI = 300       # [1/in] of the PNG: print resolution at the printed size
# Every figure is written in each of these: PNG to look at, PDF and SVG (vector) for a paper.
FORMATS = ["png", "pdf", "svg"]
matplotlib.rcParams.update({
    # SVG text stays text (editable in a paper's figure), and PDF embeds TrueType fonts.
    "svg.fonttype": "none", "pdf.fonttype": 42,
    "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "figure.titlesize": 8,
    "xtick.labelsize": 7, "ytick.labelsize": 7, "legend.fontsize": 7, "legend.title_fontsize": 7,
    "legend.frameon": False, "legend.handlelength": 1.6, "legend.borderaxespad": 0.3,
    "lines.linewidth": 1.0, "lines.markersize": 3.5, "axes.linewidth": 0.6, "grid.linewidth": 0.5,
    "xtick.major.width": 0.6, "ytick.major.width": 0.6, "xtick.minor.width": 0.4, "ytick.minor.width": 0.4,
    "axes.titlepad": 3.0, "axes.labelpad": 2.0, "savefig.dpi": DPI,
})

# Line styles of the elastic references, in the order they are listed (Figs. 4a and 4b).
LINESTYLES = ["-", "--", "-.", ":"]
RUN_LAYOUT = 2  # the run.h5 layout version these figures read (io/run_file.h run_file::layout_version)

QUIET = False  # --quiet: say() prints nothing


def per_unit_force(component):
    """The one axis label of the response per unit force σ_<component>·l/f, dimensionless (a 2D
    stress [N/m] times l [m] over f [N]): per_unit_force("yy") is "σ_yy l/f [1]"."""
    return rf"$\sigma_{{{component}}}\,l/f$ [1]"


def figure(width, height, **kwargs):
    """A figure of `width` (ONE_COLUMN or TWO_COLUMN) × `height` [in], laid out by matplotlib's
    constrained layout so that labels, ticks and legends do not overlap."""
    return plt.figure(figsize=(width, height), layout="constrained", **kwargs)


class BadInput(Exception):
    """Bad input: exit status 2."""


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


def scalar(f, name):
    """The dataset `name` as one finite float, else None."""
    if name not in f:
        return None
    v = float(np.asarray(f[name][...]).ravel()[0])
    return v if np.isfinite(v) else None


def slug(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("_") or "x"


def walk(f):
    """Every dataset of the file by its path."""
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


def probe_label(pos, p):
    if pos is not None and p < len(pos):
        x, y = pos[p]
        return f"probe {p}: x = {x:g} l, depth {-y:g} l"
    return f"probe {p}"


class Input:
    """One input file, opened, with its kind: packing, run or analysis."""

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
        self.tag = ""  # output-name suffix when several inputs of a kind are given


def save(fig, out, name, written):
    """Writes `name` (given with .png) in every format of FORMATS and closes the figure."""
    base = os.path.splitext(name)[0]
    for ext in FORMATS:
        path = os.path.join(out, f"{base}.{ext}")
        fig.savefig(path, dpi=DPI)
        written.append(path)
        say(f"wrote {path}")
    plt.close(fig)
