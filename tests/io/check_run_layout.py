"""Checks a run.h5 against its layout (io/run_file.h) with h5py, as a user's script sees it.

    /usr/bin/python3 tests/io/check_run_layout.py RUN.h5

Exits 0 and prints OK when: the root says layout_version 2; every dataset has a `unit` attribute;
every group with a `time` dataset holds it as (T,) floats in seconds, strictly increasing, beside
an integer `step` of the same length with time = step * timestep_s, and every other dataset of the
group starts with T; snapshots are (S, ny, nx), grain snapshots (G, N, 2); counts and indices are
integers; every string attribute reads as str (variable-length UTF-8, not bytes); each series'
`time` is the dimension scale of dimension 0 of the group's other datasets (its further axes,
probe, grain, axis, x, y, scales too); the groups of
positions say their frame (position_frame). Prints what failed and exits 1 otherwise.
"""
import sys

import h5py
import numpy as np


def unit(obj):
    return obj.attrs.get("unit")


# The attributes HDF5's dimension-scale API writes itself, by its specification (CLASS and NAME
# fixed-length, the lists of references).
SCALE_ATTRIBUTES = {"CLASS", "NAME", "DIMENSION_LIST", "REFERENCE_LIST"}
# The coordinates of the series' further axes, beside their time.
AXES = {"probes": ("probe", "axis"), "snapshots": ("x", "y"), "grain_snapshots": ("grain", "axis")}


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
    objects = [("/", f)]
    f.visititems(lambda name, obj: objects.append(("/" + name, obj)))
    for name, obj in objects:
        for key, value in obj.attrs.items():
            if key not in SCALE_ATTRIBUTES and not isinstance(value, (int, float, np.number)):
                need(isinstance(value, str), f"{name}@{key} reads as {type(value).__name__}, not str")
    for group, frame in (("reference", "[m] from the box's lower-left corner"), ("grid", "[m] from the box's lower-left corner"),
                         ("grain_snapshots", "[m] from the box's lower-left corner"),
                         ("probes", "[l] from the point of application of the force")):
        if group in f:
            need(frame in str(f[group].attrs.get("position_frame", "")), f"/{group}@position_frame does not say '{frame}'")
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
        need(h5py.h5ds.is_scale(t.id), f"/{group}/time is not a dimension scale")
        for name, obj in f[group].items():
            if name in AXES.get(group, ()):
                need(h5py.h5ds.is_scale(obj.id), f"/{group}/{name} is not a dimension scale")
            elif name != "position" or group != "probes":
                need(obj.shape[0] == t.shape[0], f"/{group}/{name} has {obj.shape[0]} rows beside {t.shape[0]} times")
                if name != "time":
                    scales = [s.name for s in obj.dims[0].values()]
                    need(scales == [t.name], f"/{group}/{name} dimension 0 has scales {scales}, not [{t.name}]")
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
        print("\n".join(problems[:40] + ([f"... and {len(problems) - 40} more"] if len(problems) > 40 else [])))
        return 1
    print(f"OK: {len(datasets)} datasets, series {', '.join(series)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
