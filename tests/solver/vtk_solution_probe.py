#!/usr/bin/python3
"""Open a solution.cgns with VTK's vtkCGNSReader (ParaView's reader) and print, as JSON, the
blocks a ParaView user sees: name, cell count and the names and ranges of the cell arrays.

Usage: vtk_solution_probe.py FILE.cgns   (Debian's /usr/bin/python3 with the VTK of python3-paraview)
"""
import json
import sys

from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataSet, vtkMultiBlockDataSet
from vtkmodules.vtkIOCGNSReader import vtkCGNSReader


def walk(block, path, out):
    if isinstance(block, vtkMultiBlockDataSet):
        for i in range(block.GetNumberOfBlocks()):
            meta = block.GetMetaData(i) if block.HasMetaData(i) else None
            name = meta.Get(vtkCompositeDataSet.NAME()) if meta else str(i)
            walk(block.GetBlock(i), path + [name], out)
    elif isinstance(block, vtkDataSet):
        cd = block.GetCellData()
        arrays = {}
        for k in range(cd.GetNumberOfArrays()):
            a = cd.GetArray(k)
            arrays[a.GetName()] = list(a.GetRange(-1 if a.GetNumberOfComponents() > 1 else 0))
        out.append({"path": "/".join(path), "cells": block.GetNumberOfCells(), "arrays": arrays})


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    r = vtkCGNSReader()
    r.SetFileName(sys.argv[1])
    r.UpdateInformation()
    r.EnableAllBases()
    r.EnableAllCellArrays()
    r.Update()
    out = []
    walk(r.GetOutput(), [], out)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
