"""Fig. 4a: the static sigma_xx, sigma_yy, sigma_xy profiles at several depths below the force, from
an analysis.h5 (per unit force, with the elastic references of the run's walls as lines) or, without
one, from a run.h5's /static field."""
import re

import h5py
import numpy as np
import matplotlib.pyplot as plt
from matplotlib.lines import Line2D

from figures_common import LINESTYLES, TWO_COLUMN, attr, column, depth_of, figure, per_unit_force, units, walk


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
            "unit": "1", "source": f"{inp.path} /statics, /elastic"}  # /statics holds σ·l/f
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


def fig4a(prof):
    """The figure of the profiles `prof` (run_profiles, statics_profiles or generic_profiles)."""
    x, depths, sim = prof["x"], prof["depths"], prof["sim"]
    unit = prof["unit"]
    colours = plt.cm.plasma(np.linspace(0.0, 0.8, max(len(depths), 2)))
    fig = figure(TWO_COLUMN, 3.8)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.5, 1])
    axes = {"yy": fig.add_subplot(grid[:, 0]), "xx": fig.add_subplot(grid[0, 1]), "xy": fig.add_subplot(grid[1, 1])}
    refs = list(prof["elastic"])
    for comp, ax in axes.items():
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.grid(alpha=0.25)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        ax.set_xlabel("x [l]")
        ax.set_ylabel(per_unit_force(comp) if unit == "1" else rf"$\sigma_{{{comp}}}$ [{unit}]")
        if comp not in sim:
            ax.text(0.5, 0.5, f"no sigma_{comp}", transform=ax.transAxes, ha="center")
            continue
        for k, d in enumerate(depths):
            err = prof["error"].get(comp)
            if err is not None:
                ax.errorbar(x, sim[comp][k], yerr=err[k], fmt="o", ms=2.5, color=colours[k], lw=0.6, capsize=1.5,
                            label=f"depth {d:g} l")
            else:
                ax.plot(x, sim[comp][k], "o-" if not refs else "o", ms=2.5, lw=0.6, color=colours[k],
                        label=f"depth {d:g} l")
            for r, ref in enumerate(refs):
                if comp in prof["elastic"][ref]:
                    xe, ve = prof["elastic"][ref][comp]
                    ax.plot(xe, ve[k], LINESTYLES[r % len(LINESTYLES)], lw=1.0, color=colours[k])
    handles, labels = axes["yy"].get_legend_handles_labels()
    if refs:
        handles.append(Line2D([], [], marker="o", ls="none", color="0.3"))
        labels.append("simulation")
        for r, ref in enumerate(refs):
            handles.append(Line2D([], [], ls=LINESTYLES[r % len(LINESTYLES)], color="0.3"))
            labels.append(f"elastic, {ref.replace('_', ' ')}")
    axes["yy"].legend(handles, labels, loc="upper right")
    return fig
