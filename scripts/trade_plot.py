#!/usr/bin/env python3
"""The speed/accuracy trade of `granwave trade`: error against cost per knob, and the Pareto front
over all knobs, one panel per quantity. Usage: trade_plot.py trade.h5 trade.png"""
import math
import os
import sys

import h5py
import numpy as np

# figures_common sits beside this script; `python3 -I` does not put its folder on the path.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figures_common import TWO_COLUMN, figure  # noqa: E402  (journal sizes and fonts)
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = [("error_W", "W/|y|"), ("error_profile", "$\\sigma_{yy}$ profile"),
              ("arrival", "A and B times"), ("error_speed", "wave speed")]


def main(src, dst):
    f = h5py.File(src, "r")
    knobs = [k for k in f.keys() if isinstance(f[k], h5py.Group)]
    fig = figure(TWO_COLUMN, 5.0)
    axes = fig.subplots(2, 2)
    for ax, (key, label) in zip(axes.flat, QUANTITIES):
        every = []
        for i, knob in enumerate(knobs):
            g = f[knob]
            cost = g["cpu_s"][:]
            err = (np.fmax(g["error_a_time"][:], g["error_b_time"][:]) if key == "arrival" else g[key][:])
            values = [v.decode() if isinstance(v, bytes) else v for v in g["value"][:]]
            ok = np.isfinite(err) & (err > 0) & np.isfinite(cost)
            if not ok.any():
                continue
            ax.plot(cost[ok], err[ok], "o-", label=knob, ms=3, color=f"C{i}")
            every += [(c, e, knob, v) for c, e, v, o in zip(cost, err, values, ok) if o]
        every.sort()
        front, best = [], math.inf
        for c, e, knob, v in every:
            if e < best:
                front.append((c, e))
                best = e
        if front:
            ax.step(*zip(*front), where="post", color="k", lw=2, alpha=0.4, label="Pareto front")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU time [s]")
        ax.set_ylabel("relative error [1]")
        ax.set_title(label)
        ax.grid(True, which="both", alpha=0.3)
    handles = [plt.Line2D([], [], color=f"C{i}", marker="o", label=k) for i, k in enumerate(knobs)]
    handles.append(plt.Line2D([], [], color="k", lw=2, alpha=0.4, label="Pareto front"))
    axes.flat[0].legend(handles=handles)
    fig.savefig(dst)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
