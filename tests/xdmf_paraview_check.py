"""Opens XDMF sidecars with ParaView's own reader, as a person opening them in ParaView would,
and checks that what it loads is what the artefact holds. Run by test_inspect under Debian's
pvbatch (paraview + python3-paraview):  pvbatch xdmf_paraview_check.py FILE.xmf...

For every grid of every sidecar:
  - every DataItem names a dataset of the .h5 beside it, with the dimensions it states;
  - ParaView's XDMFReader loads as many points and cells as the grid states;
  - the first and last cells use the vertex indices of the connectivity dataset;
  - the points and every attribute (point or cell, scalar or vector) carry the artefact's values.
Prints one "ok" line a file; exits 1 at the first mismatch.
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview.simple import XDMFReader
from vtk.util import numpy_support


def fail(message):
    print("FAIL " + message)
    sys.exit(1)


def item_data(item, folder):
    file, _, dataset = item.text.strip().partition(":/")
    with h5py.File(os.path.join(folder, file), "r") as f:
        if dataset not in f:
            fail(f"{file} has no dataset {dataset}")
        data = f[dataset][()]
    dims = tuple(int(d) for d in item.get("Dimensions").split())
    if data.shape != dims:
        fail(f"{file}:{dataset} is {data.shape}, the sidecar states {dims}")
    return data


def blocks(data):
    """The loaded grids in the sidecar's order."""
    if data.IsA("vtkMultiBlockDataSet"):
        return [data.GetBlock(i) for i in range(data.GetNumberOfBlocks())]
    return [data]


def check_grid(grid, block, folder, where):
    topology, geometry = grid.find("Topology"), grid.find("Geometry")
    cells = item_data(topology.find("DataItem"), folder)
    points = item_data(geometry.find("DataItem"), folder)
    if block.GetNumberOfPoints() != points.shape[0]:
        fail(f"{where}: ParaView loads {block.GetNumberOfPoints()} points, the artefact has {points.shape[0]}")
    if block.GetNumberOfCells() != int(topology.get("NumberOfElements")) or block.GetNumberOfCells() != cells.shape[0]:
        fail(f"{where}: ParaView loads {block.GetNumberOfCells()} cells, the sidecar states {topology.get('NumberOfElements')}")
    loaded = numpy_support.vtk_to_numpy(block.GetPoints().GetData())
    if not np.allclose(loaded[:, : points.shape[1]], points, rtol=1e-6, atol=1e-6):
        fail(f"{where}: point coordinates differ from the artefact's")
    for c in (0, cells.shape[0] - 1):
        ids = block.GetCell(c).GetPointIds()
        got = [ids.GetId(k) for k in range(ids.GetNumberOfIds())]
        if got != list(cells[c]):
            fail(f"{where}: cell {c} uses points {got}, the artefact {list(cells[c])}")
    for attribute in grid.findall("Attribute"):
        name = attribute.get("Name")
        values = item_data(attribute.find("DataItem"), folder)
        arrays = block.GetCellData() if attribute.get("Center") == "Cell" else block.GetPointData()
        array = arrays.GetArray(name)
        if array is None:
            fail(f"{where}: ParaView shows no attribute '{name}'")
        got = numpy_support.vtk_to_numpy(array)
        if got.shape[0] != values.shape[0] or not np.allclose(got.reshape(values.shape), values, rtol=1e-9, atol=1e-9):
            fail(f"{where}: attribute '{name}' differs from the artefact's")


def main(paths):
    if not paths:
        fail("no sidecar given")
    for path in paths:
        folder = os.path.dirname(os.path.abspath(path))
        grids = ET.parse(path).getroot().find("Domain").findall("Grid")
        for item in ET.parse(path).getroot().iter("DataItem"):  # first, as a bad one can crash the reader
            item_data(item, folder)
        reader = XDMFReader(FileNames=[os.path.abspath(path)])
        reader.UpdatePipeline()
        loaded = blocks(sm.Fetch(reader))
        if len(loaded) != len(grids):
            fail(f"{path}: ParaView loads {len(loaded)} grids, the sidecar has {len(grids)}")
        for grid, block in zip(grids, loaded):
            check_grid(grid, block, folder, f"{os.path.basename(path)} grid '{grid.get('Name')}'")
        print(f"ok {os.path.basename(path)}: {len(grids)} grid(s)")


main(sys.argv[1:])
