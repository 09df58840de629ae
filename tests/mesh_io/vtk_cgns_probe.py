#!/usr/bin/python3
"""Open a CGNS file with VTK's vtkCGNSReader (the reader ParaView uses) and print, as JSON,
what a ParaView user would see: the volume blocks with their cell counts and the boundary
patch blocks with their names and face counts.

Usage: vtk_cgns_probe.py FILE.cgns
Run with Debian's /usr/bin/python3 and the VTK of python3-paraview (scripts/setup installs both).
"""
import json
import sys

from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataSet, vtkMultiBlockDataSet
from vtkmodules.vtkIOCGNSReader import vtkCGNSReader


def walk(block, name, path, out):
    if isinstance(block, vtkMultiBlockDataSet):
        for i in range(block.GetNumberOfBlocks()):
            meta = block.GetMetaData(i) if block.HasMetaData(i) else None
            child_name = meta.Get(vtkCompositeDataSet.NAME()) if meta else str(i)
            walk(block.GetBlock(i), child_name, path + [child_name], out)
    elif isinstance(block, vtkDataSet):
        is_patch = block.GetFieldData().GetArray("ispatch")
        entry = {"name": name, "path": "/".join(path), "cells": block.GetNumberOfCells(),
                 "points": block.GetNumberOfPoints()}
        if is_patch is not None and is_patch.GetValue(0) == 1:
            out["patches"].append(entry)
        else:
            out["zones"].append(entry)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    reader = vtkCGNSReader()
    reader.SetFileName(sys.argv[1])
    reader.UpdateInformation()
    reader.EnableAllBases()
    reader.EnableAllFamilies()
    reader.SetLoadBndPatch(1)
    reader.EnableAllCellArrays()
    reader.EnableAllPointArrays()
    reader.Update()
    out = {"zones": [], "patches": []}
    walk(reader.GetOutput(), "", [], out)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
