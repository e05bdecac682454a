#!/usr/bin/env python3
"""The plots of `granwave paper` that only the paper needs (Figs. 2, 3 averaged, 5a, 5b, the size study), PNG.

Usage: paper_plots.py PAPER.json [--out DIR] [--quiet]     (normally run by `granwave paper`)

PAPER.json is written by `granwave paper` (studies/paper_report_md.cpp): the cell statistics, the fits and
the folders of the ensembles, whose analysis.h5 (mean fields, elastic references), summary.json and
realization_<k>/run.h5 (probe series) are read here. The plots of one analysis (profiles, W(y),
spectra) are figures.py's (`granwave figures`), not drawn again. A plot whose data are missing is
skipped and said. Exit status 0, or 2 on bad input (a module missing, PAPER.json unreadable).
"""
import argparse
import json
import os
import sys

try:
    import numpy as np
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover - depends on the interpreter
    sys.stderr.write(f"paper_plots.py: the Python module '{e.name}' is missing for {sys.executable}; "
                     "use Debian's /usr/bin/python3 with python3-numpy, python3-h5py, python3-matplotlib\n")
    sys.exit(2)

from figures_common import ONE_COLUMN, TWO_COLUMN, figure, per_unit_force  # noqa: E402  (sizes, fonts)
from paper_values import entry, paper  # noqa: E402  (scenes/paper/paper_values.json)

QUIET = False
PAPER_STYLE = dict(color="0.55", ls="--", lw=1, zorder=1)  # the paper's values, light, under the data


def say(msg):
    if not QUIET:
        print(f"paper_plots: {msg}")


def val(m):
    return np.nan if m is None or m.get("value") is None else m["value"]


def err(m):
    return 0.0 if m is None or m.get("error") is None else m["error"]


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.savefig(path)  # at figures_common's DPI
    plt.close(fig)
    say(f"wrote {path}")


def fig2(d, out):
    p = np.array(d["pressures_N_per_m"])
    cells = d["cells"]
    fig = figure(TWO_COLUMN, 2.6)
    a1, a2 = fig.subplots(1, 2)
    # φ with its error as compared: the seeds' standard error and the preparation protocol's spread.
    a1.errorbar(p, [val(c["phi"]) for c in cells], [err(c.get("phi_compared", c["phi"])) for c in cells], fmt="o",
                label="granwave")
    keys = ("2e1", "2e2", "2e3")
    pp_paper = [entry("phi_" + k)["pressure_N_per_m"] for k in keys]
    a1.plot(pp_paper, [paper("phi_" + k) for k in keys], "s", mfc="none", color="0.4", label="paper")
    a1.set(xscale="log", xlabel="p [N/m]", ylabel="packing fraction φ [1]")
    a1.legend()
    # The paper's Z counts its floaters: Z over all mobile grains is the one compared.
    a2.errorbar(p, [val(c["z_all"]) for c in cells], [err(c["z_all"]) for c in cells], fmt="o",
                label="Z, all mobile grains")
    a2.errorbar(p, [val(c["z_backbone"]) for c in cells], [err(c["z_backbone"]) for c in cells], fmt="^", mfc="none",
                label="Z, backbone")
    a2.plot(pp_paper, [paper("z_" + k) for k in keys], "s", mfc="none", color="0.4", label="paper")
    zc, ex = paper("z_c"), paper("z_exponent")
    pp = np.logspace(np.log10(p[0]), np.log10(p[-1]), 100)
    fz = d.get("fit_z_all", {})
    if fz.get("a") is not None:
        a2.plot(pp, fz["zc"] + np.exp(fz["ln_A"]) * pp ** fz["a"], "-", lw=1,
                label=f"Z − {fz['zc']:g} ∝ p^{fz['a']:.2f}±{fz['a_error'] or 0:.2f}")
    ff = d.get("fit_z_all_free", {})
    if ff.get("a") is not None and ff.get("zc") is not None:
        a2.plot(pp, ff["zc"] + np.exp(ff["ln_A"]) * pp ** ff["a"], ":", lw=1,
                label=f"Z_c = {ff['zc']:.2f} free: a = {ff['a']:.2f}")
    z3 = val(cells[2]["z_all"])
    if np.isfinite(z3):
        # The paper's exponent through our point at its main pressure, for the shape.
        a2.plot(pp, zc + (z3 - zc) * (pp / p[2]) ** ex, **PAPER_STYLE, label=f"paper: a = {ex:g}, Z_c = {zc:g}")
    a2.axhline(4.0, color="0.8", lw=0.8, zorder=0)
    a2.set(xscale="log", xlabel="p [N/m]", ylabel="coordination Z [1]")
    a2.legend()
    save(fig, out, "fig2_phi_z.png")


def fig3_mean(d, out):
    case = d["case_transient"][2]
    series, events = [], []
    k = 0
    while os.path.exists(os.path.join(case, f"realization_{k}", "run.h5")):
        r = os.path.join(case, f"realization_{k}")
        with open(os.path.join(r, "summary.json")) as f:
            s = json.load(f)
        scale = s["geometry"]["cell_m"] / s["geometry"]["force_N"]  # sigma -> sigma l / f
        with h5py.File(os.path.join(r, "run.h5"), "r") as h:
            t = h["probes/time"][...]
            yy = h["probes/sigma_yy"][...] - h["probes/sigma_yy"][0:1, :]
            pos = h["probes/position"][...]
        series.append((t, yy * scale))
        events.append([[e.get("offline_time_s") for e in p["events"]] for p in s["waves"]["probes"]])
        k += 1
    if not series:
        say(f"skipped fig3_probes_mean.png: no realisations in {case}")
        return
    tmax = min(t[-1] for t, _ in series)
    grid = np.linspace(0.0, tmax, 1500)
    P = series[0][1].shape[1]
    fig = figure(ONE_COLUMN, 2.8)
    ax = fig.add_subplot()
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    markers = {0: "^", 1: "o", 2: "v", 3: "s"}
    for p in range(P):
        ys = np.array([np.interp(grid, t, y[:, p]) for t, y in series])
        m = ys.mean(axis=0)
        se = ys.std(axis=0, ddof=1) / np.sqrt(len(ys)) if len(ys) > 1 else np.zeros_like(m)
        c = colours[p % len(colours)]
        ax.plot(grid * 1e6, m, color=c, lw=1, label=f"y = {pos[p][1]:g} l")
        ax.fill_between(grid * 1e6, m - se, m + se, color=c, alpha=0.25, lw=0)
        for e in range(4):
            ts = [ev[p][e] for ev in events if p < len(ev) and e < len(ev[p]) and ev[p][e] is not None]
            if not ts:
                continue
            tm = np.mean(ts)
            te = np.std(ts, ddof=1) / np.sqrt(len(ts)) if len(ts) > 1 else 0.0
            ax.errorbar([tm * 1e6], [np.interp(tm, grid, m)], xerr=[te * 1e6], fmt=markers[e], color=c, ms=5,
                        mfc="none", capsize=2)
    ax.plot([], [], "k^", mfc="none", label="A"), ax.plot([], [], "ko", mfc="none", label="B")
    ax.plot([], [], "kv", mfc="none", label="A′"), ax.plot([], [], "ks", mfc="none", label="B′")
    ax.set(xlabel="t [µs]", ylabel=per_unit_force("yy"))
    ax.legend(ncol=2)
    save(fig, out, "fig3_probes_mean.png")


def fig3_speed(d, out):
    p = np.array(d["pressures_N_per_m"])
    c = np.array([val(m) for m in d["speed_front_m_per_s"]])
    e = np.array([err(m) for m in d["speed_front_m_per_s"]])
    fig = figure(ONE_COLUMN, 2.6)
    ax = fig.add_subplot()
    fs = d.get("fit_speed", {})
    used = np.isin(p, fs.get("pressures_N_per_m", p))
    ax.errorbar(p[used], c[used], e[used], fmt="o", label="front speed")
    if (~used).any():
        ax.errorbar(p[~used], c[~used], e[~used], fmt="x", color="0.5", label="not fitted")
    pp = np.logspace(np.log10(p[0]), np.log10(p[-1]), 50)
    b_ref = fs.get("reference_b")
    if np.isfinite(c[2]) and b_ref is not None:
        ax.plot(pp, c[2] * (pp / p[2]) ** b_ref, **PAPER_STYLE,
                label=f"effective medium: p^{b_ref:.3f}")
    if fs.get("b") is not None:
        ax.plot(pp, np.exp(fs["ln_A"]) * pp ** fs["b"], "-", lw=1, label=f"fit: p^{fs['b']:.3f}")
    ax.set(xscale="log", yscale="log", xlabel="p [N/m]", ylabel="wave speed c [m/s]")
    ax.legend()
    save(fig, out, "fig3_speed.png")


def rows_near(y, depths):
    return [int(np.argmin(np.abs(y - t))) for t in depths]


def fig5_profiles(d, out, key, ref, name):
    p = d["pressures_N_per_m"]
    L = 2 * d["cell_l"]
    depths = [-L / 8, -L / 4, -3 * L / 8]
    fig = figure(TWO_COLUMN, 2.4)
    axes = fig.subplots(1, 3)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, case in enumerate(d[key]):
        h5 = os.path.join(case, "analysis.h5")
        if not os.path.exists(h5):
            continue
        with h5py.File(h5, "r") as h:
            x, y, yy = h["statics/x"][...], h["statics/y"][...], h["statics/sigma_yy"][...]
            ye = h["statics/sigma_yy_error"][...] if "statics/sigma_yy_error" in h else np.zeros_like(yy)
            rx = h[f"elastic/{ref}/sigma_yy"][...] if f"elastic/{ref}" in h else None
            ry = h[f"elastic/{ref}/y"][...] if f"elastic/{ref}" in h else None
        for ax, r in zip(axes, rows_near(y, depths)):
            ax.errorbar(x, yy[r], ye[r], fmt="o", ms=2, color=colours[i], lw=0.5, label=f"{p[i]:g} N/m")
            if rx is not None:
                j = int(np.argmin(np.abs(ry - y[r])))
                ax.plot(x, rx[j], "-", color=colours[i], lw=0.8)
            ax.set_title(f"y = {y[r]:.1f} l")
    for ax in axes:
        ax.set(xlabel="x [l]", xlim=(-L / 2, L / 2))
    axes[0].set_ylabel(per_unit_force("yy"))
    axes[0].legend()
    save(fig, out, name)


def fig5_width(d, out):
    p = np.array(d["pressures_N_per_m"])
    fig = figure(ONE_COLUMN, 2.6)
    ax = fig.add_subplot()
    for key, lab, m in (("width_rough", "μ = 0.3, rough", "o"), ("width_smooth", "μ = 0", "s")):
        ax.errorbar(p, [val(w) for w in d[key]], [err(w) for w in d[key]], fmt=m, mfc="none", label=lab)
    w5, w4 = entry("width_pressures")["text"], entry("width_simulation")["text"]
    ax.axhline(float(w5), **PAPER_STYLE, label=f"paper 5a: W = {w5} |y|")
    ax.axhline(float(w4), color="0.75", ls=":", lw=1, zorder=1, label=f"paper 4b: W = {w4} |y|")
    ax.set(xscale="log", xlabel="p [N/m]", ylabel="width slope W/|y| [1]")
    ax.legend()
    save(fig, out, "fig5_width.png")


def fig5b_shear(d, out):
    p = np.array(d["pressures_N_per_m"])
    fig = figure(ONE_COLUMN, 2.6)
    ax = fig.add_subplot()
    for key, lab, m in (("wall_shear_smooth", "μ = 0", "s"), ("wall_shear_rough", "μ = 0.3", "o")):
        ax.errorbar(p, [val(w) for w in d[key]], [err(w) for w in d[key]], fmt=m, mfc="none", label=lab)
    ax.set(xscale="log", yscale="log", xlabel="p [N/m]", ylabel=r"wall shear $|\sigma_{xy}|\,l/f$ [1]")
    ax.legend()
    save(fig, out, "fig5b_wall_shear.png")


def size_profiles(d, out):
    depth = -d["cell_l"] / 4
    fig = figure(TWO_COLUMN, 2.4)
    axes = fig.subplots(1, 3)
    for case, L in zip(d["case_size"], d["size_l"]):
        h5 = os.path.join(case, "analysis.h5")
        if not os.path.exists(h5):
            continue
        with h5py.File(h5, "r") as h:
            x, y = h["statics/x"][...], h["statics/y"][...]
            r = int(np.argmin(np.abs(y - depth)))
            for ax, comp in zip(axes, ("sigma_xx", "sigma_yy", "sigma_xy")):
                s = h[f"statics/{comp}"][r]
                e = h[f"statics/{comp}_error"][r] if f"statics/{comp}_error" in h else np.zeros_like(s)
                ax.errorbar(x, s, e, fmt="o-", ms=2, lw=0.5, label=f"L = {L:.0f} l")
                ax.set(title=f"y = {y[r]:.1f} l", xlabel="x [l]", ylabel=per_unit_force(comp[-2:]))
    for ax in axes:
        ax.set_xlim(-d["cell_l"] / 2, d["cell_l"] / 2)
    axes[0].legend()
    save(fig, out, "size_profiles.png")


def main(argv):
    global QUIET
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paper_json")
    ap.add_argument("--out", default=None)
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    QUIET = a.quiet
    try:
        with open(a.paper_json) as f:
            d = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"paper_plots.py: {a.paper_json}: {e}\n")
        return 2
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.paper_json)), "figures")
    os.makedirs(out, exist_ok=True)
    for draw in (fig2, fig3_mean, fig3_speed, fig5_width, fig5b_shear, size_profiles):
        draw(d, out)
    fig5_profiles(d, out, "case_rough", "strip_rough", "fig5a_profiles.png")
    fig5_profiles(d, out, "case_smooth", "strip_smooth", "fig5b_profiles.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
