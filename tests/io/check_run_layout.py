"""Checks a run.h5 against its layout (io/run_file.h) with h5py, as a user's script sees it.

    /usr/bin/python3 tests/io/check_run_layout.py RUN.h5

Exits 0 and prints OK when: the root says layout_version 2; every dataset has a `unit` attribute;
every group with a `time` dataset holds it as (T,) floats in seconds, strictly increasing, beside
an integer `step` of the same length with time = step * timestep_s, and every other dataset of the
group starts with T; snapshots are (S, ny, nx), grain snapshots (G, N, 2); counts and indices are
integers. Prints what failed and exits 1 otherwise.
"""
import sys

import h5py
import numpy as np


def unit(obj):
    u = obj.attrs.get("unit")
    return u.decode() if isinstance(u, bytes) else u


def main(path):
    f = h5py.File(path, "r")
    problems = []

    def need(cond, what):
        if not cond:
            problems.append(what)

    need(int(f.attrs.get("layout_version", 0)) == 2, "root layout_version is not 2")
    datasets = []
    f.visititems(lambda name, obj: datasets.append(name) if isinstance(obj, h5py.Dataset) else None)
    for name in datasets:
        need("unit" in f[name].attrs, f"/{name} has no unit attribute")
    g = f["grid"].attrs
    ny, nx = int(g["ny"]), int(g["nx"])
    n = f["reference/x"].shape[0]
    dt = float(f.attrs["timestep_s"])
    series = [k for k in ("probes", "snapshots", "grain_snapshots") if k in f]
    for group in series:
        t, step = f[group + "/time"], f[group + "/step"]
        need(t.ndim == 1 and t.dtype.kind == "f", f"/{group}/time is {t.shape} {t.dtype}, not (T,) floats")
        need(unit(t) == "s", f"/{group}/time is not in s")
        need(step.shape == t.shape and step.dtype.kind == "i", f"/{group}/step is {step.shape} {step.dtype}")
        tv, sv = t[...], step[...]
        need(np.all(np.diff(tv) > 0), f"/{group}/time is not strictly increasing")
        # The recorder's clock: t = step * dt (to the round-off of summing dt step by step).
        need(np.allclose(tv, sv * dt, rtol=1e-9, atol=1e-9 * dt), f"/{group}/time is not step * timestep_s")
        for name, obj in f[group].items():
            if name != "position" or group != "probes":
                need(obj.shape[0] == t.shape[0], f"/{group}/{name} has {obj.shape[0]} rows beside {t.shape[0]} times")
    if "snapshots" in f:
        s = f["snapshots/time"].shape[0]
        for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
            need(f["snapshots/" + c].shape == (s, ny, nx), f"/snapshots/{c} is {f['snapshots/' + c].shape}")
    if "grain_snapshots" in f:
        k = f["grain_snapshots/time"].shape[0]
        for c, want_unit in (("position", "m"), ("displacement", "m"), ("velocity", "m/s"), ("force_change", "N")):
            d = f["grain_snapshots/" + c]
            need(d.shape == (k, n, 2), f"/grain_snapshots/{c} is {d.shape}, not ({k}, {n}, 2)")
            need(unit(d) == want_unit, f"/grain_snapshots/{c} is not in {want_unit}")
    p = f["probes/position"].shape[0]
    for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
        need(f["probes/" + c].shape == (f["probes/time"].shape[0], p), f"/probes/{c} is {f['probes/' + c].shape}")
    for c in ("static/sigma_yy", "reference/sigma_yy"):
        need(f[c].shape == (ny, nx), f"/{c} is {f[c].shape}")
    for c in ("events/step", "events/probe", "reference/contact_i", "reference/contact_j", "reference/is_wall"):
        need(f[c].dtype.kind in "iu", f"/{c} is {f[c].dtype}, not integers")
    if problems:
        print("\n".join(problems))
        return 1
    print(f"OK: {len(datasets)} datasets, series {', '.join(series)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
