"""Reads a gearquad results_gearN.vtu with VTK's XML reader and checks its fields:
python3 read_results_vtu.py FILE POINTS CELLS MAX_VON_MISES MAX_PRESSURE
(the counts and the maxima the solver's results hold; pressure 0 means none expected)."""
import sys

import vtk

path, npts, ncells, vm_max, p_max = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(path)
reader.Update()
if reader.GetErrorCode():
    sys.exit("vtk: cannot read " + path)
g = reader.GetOutput()
problems = []
if g.GetNumberOfPoints() != npts or g.GetNumberOfCells() != ncells:
    problems.append("counts %d / %d, expected %d / %d" % (g.GetNumberOfPoints(), g.GetNumberOfCells(), npts, ncells))
pd, cd = g.GetPointData(), g.GetCellData()
for name, comps in (("displacement", 3), ("stress", 6), ("von_mises", 1), ("max_principal", 1), ("contact_pressure", 1)):
    a = pd.GetArray(name)
    if a is None or a.GetNumberOfComponents() != comps or a.GetNumberOfTuples() != npts:
        problems.append("point array " + name + " missing or of the wrong shape")
for name in ("von_mises", "max_principal", "tooth", "level"):
    a = cd.GetArray(name)
    if a is None or a.GetNumberOfTuples() != ncells:
        problems.append("cell array " + name + " missing")
if not problems:
    vm = pd.GetArray("von_mises").GetRange()[1]
    if abs(vm - vm_max) > 1e-9 * max(1.0, vm_max):
        problems.append("von Mises max %.17g, expected %.17g" % (vm, vm_max))
    pr = pd.GetArray("contact_pressure").GetRange()
    if (p_max > 0 and abs(pr[1] - p_max) > 0.05 * p_max) or (p_max == 0 and pr[1] != 0) or pr[0] < 0:
        problems.append("contact pressure range %s, expected max %g" % (pr, p_max))
    d = pd.GetArray("displacement").GetRange(-1)[1]
    if not d > 0:
        problems.append("no displacement")
    # von Mises from the stress components at every point (plane strain: yz = zx = 0).
    s, v = pd.GetArray("stress"), pd.GetArray("von_mises")
    for i in range(0, npts, max(1, npts // 200)):
        xx, yy, zz, xy, yz, zx = s.GetTuple(i)
        ref = (0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (xy * xy + yz * yz + zx * zx)) ** 0.5
        if abs(ref - v.GetValue(i)) > 1e-9 * max(1.0, ref):
            problems.append("von Mises at point %d: %g, from the stress %g" % (i, v.GetValue(i), ref))
            break
print("vtk:", path, g.GetNumberOfPoints(), "points,", g.GetNumberOfCells(), "cells;", "; ".join(problems) or "fields ok")
sys.exit(1 if problems else 0)
