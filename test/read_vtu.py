"""Reads a gearquad .vtu with VTK's own XML reader and checks it against report.json; with a
third argument (another .vtu of the same mesh, e.g. the ASCII one), also checks that both hold
the same points, cells and cell data (patch, tooth, quality) value for value."""
import json
import sys

import vtk


def read(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode():
        sys.exit("vtk: cannot read " + path)
    return reader.GetOutput()


grid = read(sys.argv[1])
report = json.load(open(sys.argv[2]))
ok = (grid.GetNumberOfPoints() == report["mesh"]["nodes"]
      and grid.GetNumberOfCells() == report["mesh"]["elements"]
      and all(grid.GetCellType(i) == vtk.VTK_QUAD for i in range(grid.GetNumberOfCells()))
      and grid.GetCellData().GetArray("patch") is not None
      and grid.GetCellData().GetArray("quality") is not None)
print("vtk:", grid.GetNumberOfPoints(), "points,", grid.GetNumberOfCells(), "cells")
if ok and len(sys.argv) > 3:
    ref = read(sys.argv[3])
    n, m = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
    same = n == ref.GetNumberOfPoints() and m == ref.GetNumberOfCells()
    same = same and all(grid.GetPoint(i) == ref.GetPoint(i) for i in range(n))
    for i in range(m) if same else []:
        a, b = grid.GetCell(i).GetPointIds(), ref.GetCell(i).GetPointIds()
        if [a.GetId(k) for k in range(4)] != [b.GetId(k) for k in range(4)]:
            same = False
            break
    for name in ("patch", "tooth", "quality"):
        x, y = grid.GetCellData().GetArray(name), ref.GetCellData().GetArray(name)
        same = same and y is not None and all(x.GetValue(i) == y.GetValue(i) for i in range(m))
    print("vtk: same points, cells, patch, tooth, quality as", sys.argv[3], ":", same)
    ok = same
sys.exit(0 if ok else 1)
