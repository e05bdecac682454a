"""Reads a granwave XDMF file with one of ParaView's XDMF readers and checks it against its HDF5 file.

    pvpython tests/io/read_xdmf.py READER RUN.xdmf RUN.h5
    pvpython tests/io/read_xdmf.py READER ANALYSIS.xdmf ANALYSIS.h5

READER is XDMFReader (the legacy reader, vtkxdmf2), Xdmf3ReaderS or Xdmf3ReaderT: the three the
GUI offers for an .xdmf file. Exits 0 and prints OK when every described array is what the HDF5
file holds, bit for bit (the XML refers to the datasets; times, mesh and inline positions are
written with 17 digits), non-zero otherwise (a reader that crashes ends the process).
"""
import re
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.numpy_interface import dataset_adapter as dsa


def open_reader(kind, path):
    if kind == "XDMFReader":
        return simple.XDMFReader(FileNames=[path])
    return getattr(simple, kind)(FileName=[path])


def leaves(reader, time=None):
    """The datasets the reader gives at `time`, each with its block name ("" where the reader
    names none; a trailing [k], which the readers add to tell equal names apart, removed)."""
    if time is None:
        reader.UpdatePipeline()
    else:
        reader.UpdatePipeline(time)
    data = sm.Fetch(reader)
    if not data.IsA("vtkCompositeDataSet"):
        return [("", data)]
    out = []
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        md = it.GetCurrentMetaData()
        name = md.Get(data.NAME()) if md.Has(data.NAME()) else ""
        out.append((re.sub(r"(\[\d+\])+$", "", name), it.GetCurrentDataObject()))
        it.GoToNextItem()
    return out


def kind_of(arrays):
    for kind, mark in (("static", "reference_sigma_xx"), ("stress", "sigma_xx"), ("grains", "velocity"),
                       ("static_grains", "ux")):
        if mark in arrays:
            return kind
    raise AssertionError("a block of unknown arrays %s" % sorted(arrays))


def by_kind(blocks):
    """Each block by the arrays it carries (Xdmf3ReaderS names none); the names the reader gives
    must agree."""
    found = {}
    for name, b in blocks:
        w = dsa.WrapDataObject(b)
        kind = kind_of(set(w.PointData.keys()) | set(w.CellData.keys()))
        assert name in ("", kind), (name, kind)
        assert kind not in found, kind
        found[kind] = b
    return found


def same(got, want, what):
    got = np.asarray(got)
    assert got.shape == want.shape and np.array_equal(got, want), (what, got.shape, want.shape)


def check_cells(img, grid, what):
    """The coarse-graining cells: nx × ny cells (one layer, z from −l to 0), edges at the first
    centre − l/2 and the last + l/2 [m]; no point data, so ParaView interpolates nothing."""
    nx, ny, cell = int(grid["nx"]), int(grid["ny"]), float(grid["cell"])
    x0 = float(grid["origin_x"]) + int(grid["ix_min"]) * cell  # first cell centre [m]
    y0 = float(grid["origin_y"]) + int(grid["iy_min"]) * cell
    assert img.GetDimensions() == (nx + 1, ny + 1, 2), (what, img.GetDimensions())
    assert img.GetNumberOfCells() == nx * ny, (what, img.GetNumberOfCells())
    want = (x0 - cell / 2, x0 + (nx - 1) * cell + cell / 2, y0 - cell / 2, y0 + (ny - 1) * cell + cell / 2, -cell, 0.0)
    # Bounds are origin + n·spacing, evaluated by VTK: a few roundings of 1e-16 of the box.
    assert np.allclose(img.GetBounds(), want, rtol=0, atol=1e-15), (what, img.GetBounds(), want)
    assert img.GetPointData().GetNumberOfArrays() == 0, what


def check_points(ug, xy, what):
    """Every grain a point at `xy` (z = 0) and a vertex cell of its own."""
    p = np.asarray(dsa.WrapDataObject(ug).Points)
    n = xy.shape[0]
    assert p.shape == (n, 3) and np.array_equal(p[:, :2], xy) and not np.any(p[:, 2]), what
    assert ug.GetNumberOfCells() == n, (what, ug.GetNumberOfCells())
    cells = ug.GetCells()
    same(dsa.vtkDataArrayToVTKArray(cells.GetConnectivityArray()), np.arange(n), what + " vertices")
    same(np.asarray(dsa.WrapDataObject(ug).CellTypes), np.full(n, 2, dtype=np.uint8), what + " poly-vertex cells of one point")


def vector(got, want, what):
    """A 2-vector per grain: the legacy reader pads it with z = 0, Xdmf3 keeps two components."""
    got = np.asarray(got)
    assert got.shape[0] == want.shape[0] and got.shape[1] in (2, 3), (what, got.shape)
    same(got[:, :2], want, what)
    assert not np.any(got[:, 2:]), what


def check_run(kind, xdmf, h5):
    reader = open_reader(kind, xdmf)
    reader.UpdatePipelineInformation()
    times = np.atleast_1d(np.asarray(reader.TimestepValues, dtype=float)) if reader.TimestepValues else np.zeros(0)
    want_times = h5["/snapshots/time"][:] if "/snapshots" in h5 else np.zeros(0)
    same(times, want_times, "time steps [s]")
    # One time series, not one per quantity: a single temporal collection (none without snapshots).
    temporal = [g for g in ET.parse(xdmf).iter("Grid") if g.get("CollectionType") == "Temporal"]
    assert len(temporal) == (1 if len(want_times) else 0), len(temporal)
    grain_times = h5["/grain_snapshots/time"][:] if "/grain_snapshots" in h5 else np.zeros(0)
    grid = h5["/grid"].attrs
    steps = sorted({0, len(times) // 2, len(times) - 1}) if len(times) else [None]
    for k in steps:
        blocks = by_kind(leaves(reader, None if k is None else times[k]))
        j = np.searchsorted(grain_times, times[k], side="right") - 1 if k is not None else -1
        want = {"static", "static_grains"} | ({"stress"} if k is not None else set()) | ({"grains"} if j >= 0 else set())
        assert set(blocks) == want, (k, set(blocks))
        if k is not None:
            s = blocks["stress"]
            check_cells(s, grid, "stress")
            for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
                same(dsa.WrapDataObject(s).CellData[c], h5["/snapshots/" + c][k].ravel(), (c, k))
        st = blocks["static"]
        check_cells(st, grid, "static")
        for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
            same(dsa.WrapDataObject(st).CellData[c], h5["/static/" + c][:].ravel(), c)
            same(dsa.WrapDataObject(st).CellData["reference_" + c], h5["/reference/" + c][:].ravel(), c)
        sg = blocks["static_grains"]
        check_points(sg, np.stack([h5["/reference/x"][:], h5["/reference/y"][:]], axis=1), "static_grains")
        w = dsa.WrapDataObject(sg).PointData
        same(w["radius"], h5["/reference/radius"][:], "radius")
        same(w["is_wall"], h5["/reference/is_wall"][:], "is_wall")
        same(w["ux"], h5["/static/ux"][:], "ux")
        same(w["uy"], h5["/static/uy"][:], "uy")
        if j >= 0:  # the grains of the last grain snapshot taken by then
            g = blocks["grains"]
            check_points(g, h5["/grain_snapshots/position"][j], "grains %d" % j)
            w = dsa.WrapDataObject(g)
            same(w.PointData["radius"], h5["/reference/radius"][:], "radius")
            for v in ("displacement", "velocity", "force_change"):
                vector(w.PointData[v], h5["/grain_snapshots/" + v][j], (v, j))
            same(w.FieldData["snapshot_time"], grain_times[j : j + 1], ("snapshot_time", j))
    print("OK %s: %d time steps of %d x %d cells, %d grains, %d grain snapshots"
          % (kind, len(times), int(grid["nx"]), int(grid["ny"]), h5["/reference/x"].shape[0], len(grain_times)))


def check_analysis(kind, xdmf, h5):
    reader = open_reader(kind, xdmf)
    reader.UpdatePipelineInformation()
    assert not reader.TimestepValues, reader.TimestepValues
    refs = [r for r in ("layer_rough", "layer_smooth", "strip_rough", "strip_smooth") if "/elastic/" + r in h5]
    blocks = leaves(reader)
    # In the order written: the statics, then each reference; by its rows where the reader names none.
    assert len(blocks) == 1 + len(refs), [n for n, _ in blocks]
    x = h5["/statics/x"][:]
    for (name, grid), want in zip(blocks, ["statics", *refs]):
        assert name in ("", want), (name, want)
        g = "/statics" if want == "statics" else "/elastic/" + want
        y = h5[g + "/y"][:]
        assert grid.GetDimensions() == (len(x), len(y), 1), (want, grid.GetDimensions())
        same(dsa.vtkDataArrayToVTKArray(grid.GetXCoordinates()), x, want)
        same(dsa.vtkDataArrayToVTKArray(grid.GetYCoordinates()), y, want)
        for c in ("sigma_xx", "sigma_yy", "sigma_xy"):
            same(dsa.WrapDataObject(grid).PointData[c], h5[g + "/" + c][:].ravel(), (want, c))
    print("OK %s: statics and %d elastic references of %d columns" % (kind, len(refs), len(x)))


def main(kind, xdmf, path):
    h5 = h5py.File(path, "r")
    (check_analysis if "/statics" in h5 else check_run)(kind, xdmf, h5)


if __name__ == "__main__":
    main(*sys.argv[1:4])
