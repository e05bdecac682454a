"""Independent check of modes.h5 (granwave modes --stiffness): the lowest eigenvalues of
D = M^-1/2 K M^-1/2 by LAPACK's dense symmetric solver (scipy.linalg.eigh) from the K and M the
file holds, against /modes/omega2; the density of states' normalisation and its axis as xarray
labels it; K symmetric.
Usage: python3 check_modes.py modes.h5   (exit 0: all hold; 1: prints what failed)"""
import sys

import h5py
import numpy as np
import scipy.linalg
import scipy.sparse

f = h5py.File(sys.argv[1], "r")
s = f["stiffness"]
n = s["indptr"].shape[0] - 1
K = scipy.sparse.csc_matrix((s["data"][()], s["indices"][()], s["indptr"][()]), shape=(n, n)).toarray()
m = s["mass"][()]
bad = []
asym = np.abs(K - K.T).max() / np.abs(K).max()
if asym > 1e-15:
    bad.append(f"K is not symmetric: max |K - K^T| / max |K| = {asym:.3g}")
D = K / np.sqrt(np.outer(m, m))
count = f["modes/omega2"].shape[0]
exact = scipy.linalg.eigh(D, eigvals_only=True, subset_by_index=[0, count - 1])
mine = f["modes/omega2"][()]
# The Lanczos tolerance is 1e-12 on 1/omega^2; LAPACK's eigenvalues are exact to ~n eps ||D||,
# which is 1e-12 of the smallest omega^2 here (||D|| / omega2_min ~ 1e5, n ~ 1e3): 1e-8 holds both.
rel = np.abs(mine - exact) / exact
if rel.max() > 1e-8:
    bad.append(f"omega2 differ from the dense solve by {rel.max():.3g} relative (mode {rel.argmax()})")
om, dos = f["dos/omega"][()], f["dos/density"][()]
total = np.trapz(dos, om)
if abs(total - 1) > 0.05:
    bad.append(f"the density of states integrates to {total:.4f}, not 1")
if np.max(np.linalg.eigvalsh(D)) > f["dos"].attrs["omega_max"] ** 2:
    bad.append("an eigenvalue lies above the bound omega_max^2")
try:  # xarray labels the density's axis by its dimension scale /dos/omega
    import xarray

    ds = xarray.open_dataset(sys.argv[1], engine="h5netcdf", group="dos")
    if ds["density"].dims != ("omega",) or not np.array_equal(ds["omega"].values, om):
        bad.append(f"xarray sees /dos/density on {ds['density'].dims}, not on omega")
except ImportError:
    print("(xarray or h5netcdf missing: the axis labels are not checked)")
print(f"{count} modes, max relative difference {rel.max():.3g}; K {n} x {n}; density integral {total:.4f}")
for b in bad:
    print("FAILED:", b)
sys.exit(1 if bad else 0)
