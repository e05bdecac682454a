"""Reads a granwave XDMF file with ParaView's XDMF reader and checks it against its HDF5 file.

    pvbatch tests/io/read_xdmf.py RUN.xdmf RUN.h5
    pvbatch tests/io/read_xdmf.py ANALYSIS.xdmf ANALYSIS.h5

Exits 0 and prints OK when every described array is what run.h5 holds, bit for bit (the XML
refers to the HDF5 datasets; times and the mesh are printed with 17 digits); non-zero otherwise.
"""
import sys

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import XDMFReader
from vtkmodules.numpy_interface import dataset_adapter as dsa


def blocks(data):
    out = {}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out[it.GetCurrentMetaData().Get(data.NAME())] = it.GetCurrentDataObject()
        it.GoToNextItem()
    return out


def check_analysis(xdmf, h5):
    reader = XDMFReader(FileNames=[xdmf])
    reader.UpdatePipeline()
    b = blocks(sm.Fetch(reader))
    refs = [r for r in ("layer_rough", "layer_smooth", "strip_rough", "strip_smooth") if "/elastic/" + r in h5]
    assert set(b) == {"statics", *refs}, set(b)
    x = h5["/statics/x"][:]
    for name, grid in b.items():
        g = "/statics" if name == "statics" else "/elastic/" + name
        y = h5[g + "/y"][:]
        assert grid.GetDimensions() == (len(x), len(y), 1), (name, grid.GetDimensions())
        assert np.array_equal(dsa.vtkDataArrayToVTKArray(grid.GetXCoordinates()), x), name
        assert np.array_equal(dsa.vtkDataArrayToVTKArray(grid.GetYCoordinates()), y), name
        for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
            got = np.asarray(dsa.WrapDataObject(grid).PointData[c])
            assert np.array_equal(got, h5[g + "/" + c][:].ravel()), (name, c)
    print("OK: statics and %d elastic references of %d columns" % (len(refs), len(x)))


def main(xdmf, path):
    h5 = h5py.File(path, "r")
    if "/statics" in h5:
        return check_analysis(xdmf, h5)
    reader = XDMFReader(FileNames=[xdmf])
    reader.UpdatePipelineInformation()
    times = np.asarray(reader.TimestepValues)
    want = h5["/snapshots/time"][:]
    assert want.ndim == 1, want.shape
    assert times.shape == want.shape and np.array_equal(times, want), (times[:3], want[:3])
    grain_times = h5["/grain_snapshots/time"][:] if "/grain_snapshots" in h5 else np.zeros(0)
    assert set(grain_times) <= set(want), "grain snapshots are taken with field snapshots"
    g = h5["/grid"].attrs
    nx, ny, cell = int(g["nx"]), int(g["ny"]), float(g["cell"])
    x0 = float(g["origin_x"]) + int(g["ix_min"]) * cell
    y0 = float(g["origin_y"]) + int(g["iy_min"]) * cell
    for k in (0, len(times) // 2, len(times) - 1):
        reader.UpdatePipeline(times[k])
        b = blocks(sm.Fetch(reader))
        # The grain snapshots' block shows at their own times (checked below).
        assert set(b) - {"grain_snapshots"} == {"stress", "static", "grains"}, set(b)
        img = b["stress"]
        assert img.GetDimensions() == (nx, ny, 1), img.GetDimensions()
        assert np.allclose(img.GetOrigin(), (x0, y0, 0.0), rtol=0, atol=1e-15), img.GetOrigin()
        assert np.allclose(img.GetSpacing()[:2], (cell, cell), rtol=1e-15), img.GetSpacing()
        for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
            got = np.asarray(dsa.WrapDataObject(img).PointData[c])
            assert np.array_equal(got, h5["/snapshots/" + c][k].ravel()), (c, k)
            st = dsa.WrapDataObject(b["static"]).PointData
            assert np.array_equal(np.asarray(st[c]), h5["/static/" + c][:].ravel()), c
            assert np.array_equal(np.asarray(st["reference_" + c]), h5["/reference/" + c][:].ravel()), c
    grains = dsa.WrapDataObject(b["grains"])
    pts = np.asarray(grains.Points)
    assert np.array_equal(pts[:, 0], h5["/reference/x"][:]) and np.array_equal(pts[:, 1], h5["/reference/y"][:])
    assert np.array_equal(np.asarray(grains.PointData["radius"]), h5["/reference/radius"][:])
    u = np.asarray(grains.PointData["u"])
    assert np.array_equal(u[:, 0], h5["/static/ux"][:]) and np.array_equal(u[:, 1], h5["/static/uy"][:])
    assert not np.any(u[:, 2])
    # The grains as points at each grain snapshot: positions then, radius, u, velocity, force change.
    for j, t in enumerate(grain_times):
        reader.UpdatePipeline(t)
        g = dsa.WrapDataObject(blocks(sm.Fetch(reader))["grain_snapshots"])
        p = np.asarray(g.Points)
        want = h5["/grain_snapshots/position"][j]
        assert p.shape == (want.shape[0], 3) and np.array_equal(p[:, :2], want) and not np.any(p[:, 2]), j
        assert np.array_equal(np.asarray(g.PointData["radius"]), h5["/reference/radius"][:]), j
        for v in ("displacement", "velocity", "force_change"):
            got = np.asarray(g.PointData[v])
            assert got.shape == p.shape and np.array_equal(got[:, :2], h5["/grain_snapshots/" + v][j]), (v, j)
    print("OK: %d snapshots of %d x %d cells, %d grains, %d grain snapshots" % (len(times), nx, ny, pts.shape[0],
                                                                              len(grain_times)))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
