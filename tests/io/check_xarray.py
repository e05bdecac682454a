"""Opens groups of a granwave HDF5 file with xarray (engine h5netcdf), as a user's script would.

    /usr/bin/python3 tests/io/check_xarray.py FILE GROUP:AXIS[:AXIS...] ...

For each GROUP ("/" for the root), e.g. probes:time or statics:y:x: xarray opens it; AXIS is a dimension whose
coordinate holds the values of the dataset GROUP/AXIS; every variable of the group whose HDF5
dataset is attached to GROUP/AXIS has that dimension there; every unit attribute is a str.
Exits 0 and prints OK, 1 with what failed, 77 when xarray or h5netcdf is missing.
"""
import sys

try:
    import h5netcdf  # noqa: F401
    import xarray as xr
except ImportError as e:
    print(f"skip: {e}")
    sys.exit(77)
import h5py
import numpy as np


def main(path, specs):
    problems = []
    f = h5py.File(path, "r")
    for spec in specs:
        group, *axes = spec.split(":")
        ds = xr.open_dataset(path, engine="h5netcdf", group=group)
        for axis in axes:
            h5axis = f[group][axis]
            want = h5axis.asstr()[...] if h5py.check_string_dtype(h5axis.dtype) else h5axis[...]
            if axis not in ds.coords or not np.array_equal(ds[axis].values, want):
                problems.append(f"{group}: no coordinate {axis} equal to /{group}/{axis}")
            for name, var in ds.variables.items():
                dims = f[group][name].dims
                for k, d in enumerate(dims):
                    if [s.name for s in d.values()] == [h5axis.name] and var.dims[k] != axis:
                        problems.append(f"{group}/{name}: dimension {k} is {var.dims[k]}, not {axis}")
        for name, var in ds.variables.items():
            if not isinstance(var.attrs.get("unit"), str):
                problems.append(f"{group}/{name}: unit {var.attrs.get('unit')!r} is not a str")
        print(f"{group}: {dict(ds.sizes)}")
    if problems:
        print("\n".join(problems))
        return 1
    print("OK")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:]))
