"""Fig. 4b: the width W (FWHM of the width model fitted to sigma_yy) against depth from an analysis.h5, with the fitted slopes,
the elastic references' W, ensemble error bars, and the paper's slopes as pale bands under them."""
import re

import h5py
import numpy as np
import matplotlib.pyplot as plt

from figures_common import LINESTYLES, ONE_COLUMN, attr, column, depth_of, figure, scalar, walk
from paper_values import entry

# The paper's reference lines sit under the data and fits, drawn light, so they never hide them.
PAPER_ZORDER = 1


def statics_widths(inp):
    """W(y) of analysis.h5: the estimates of the mean response, /estimates/rows/{y, width, width_error} and
    /estimates/width_slope_{below,above}/{value, error} (docs/estimators.md), and the elastic references'
    widths fitted the same way, /elastic/<ref>/{y, width, width_slope_below}."""
    f = inp.f
    if "estimates/rows/width" not in f or "estimates/rows/y" not in f:
        return None
    y, w, e = column(f, "estimates/rows/y"), column(f, "estimates/rows/width"), column(f, "estimates/rows/width_error")
    if len(y) != len(w):
        return None
    series = [{"label": "below the force", "depth": -y[y < 0], "w": w[y < 0], "kind": "sim",
               "slope": scalar(f, "estimates/width_slope_below/value"),
               "slope_error": scalar(f, "estimates/width_slope_below/error"), "w_error": e[y < 0]},
              {"label": "above", "depth": y[y > 0], "w": w[y > 0],
               "kind": "above", "slope": scalar(f, "estimates/width_slope_above/value"),
               "slope_error": scalar(f, "estimates/width_slope_above/error"), "w_error": e[y > 0]}]
    walls = attr(f["geometry"], "walls") if "geometry" in f else ""
    if "elastic" in f:
        for ref, g in f["elastic"].items():
            if not isinstance(g, h5py.Group) or "y" not in g or "width" not in g:
                continue
            ey, ew = column(g, "y"), column(g, "width")
            if len(ey) != len(ew):
                continue
            series.append({"label": f"elastic, {ref.replace('_', ' ')}", "depth": -ey[ey < 0],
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


def fig4b(series):
    """The figure of the width series (statics_widths or generic_widths), else None (no positive depth)."""
    fig = figure(ONE_COLUMN, 3.0)
    ax = fig.add_subplot()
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
            fit = f": {slope:.2f}" + (f" ± {s['slope_error']:.2f}" if s.get("slope_error") else "") + " |y|"
        if s["kind"] == "elastic":
            # As in Fig. 4a: layer solid, strip dashed; references with the other walls faint.
            style = "--" if "strip" in s["label"] else LINESTYLES[r % len(LINESTYLES)] if "layer" not in s["label"] else "-"
            ax.plot(d, w, style, lw=1.1 if not s.get("faint") else 0.7, alpha=1.0 if not s.get("faint") else 0.45,
                    color="0.25" if not s.get("faint") else "0.6", label=s["label"] + fit)
            r += 1
        else:
            line, = ax.plot(d, w, "o" if s["kind"] == "sim" else "s", ms=4 if s["kind"] == "sim" else 3,
                            mfc=None if s["kind"] == "sim" else "none", label=s["label"] + fit, zorder=3)
            if s.get("w_error") is not None:
                ax.errorbar(d, w, yerr=np.asarray(s["w_error"])[good], fmt="none", ecolor=line.get_color(), lw=0.7,
                            capsize=1.5, zorder=3)
            if slope is not None:
                ax.plot([0, d.max()], [0, slope * d.max()], "--", lw=1.0, color=line.get_color(), zorder=4)
    if dmax <= 0:
        plt.close(fig)
        return None
    # The paper's slopes as wide pale bands under everything: the fits (dashed, on top) stay visible
    # even where they coincide with them.
    yy = np.array([0, dmax])
    w_sim, w_el = entry("width_simulation")["text"], entry("width_elastic")["text"]
    ax.plot(yy, float(w_sim) * yy, "-", color="tab:orange", lw=4, alpha=0.25, solid_capstyle="butt", zorder=PAPER_ZORDER,
            label=f"paper: W = {w_sim} |y|")
    ax.plot(yy, float(w_el) * yy, "-", color="0.5", lw=4, alpha=0.25, solid_capstyle="butt", zorder=PAPER_ZORDER,
            label=f"paper, elastic: {w_el} |y|")
    ax.set_xlabel("distance from the force |y| [l]")
    ax.set_ylabel("width W [l]")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.grid(alpha=0.25)
    ax.legend(loc="upper left")
    return fig
