#!/usr/bin/python3
"""Opens a CGNS time series with VTK's vtkCGNSReader (ParaView's CGNS reader) and prints,
per time step, what the reader sees: the time, the cell count, the bounds of the points and
the mean of each cell array (per component). Usage: read_series.py FILE [BASE]: the
reader's default base (the first), or only BASE. The C++ test compares."""
import sys

import vtk


def blocks(data):
    if isinstance(data, vtk.vtkMultiBlockDataSet):
        for i in range(data.GetNumberOfBlocks()):
            yield from blocks(data.GetBlock(i))
    elif data is not None:
        yield data


def main(path, base=None):
    reader = vtk.vtkCGNSReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    if base is not None:
        reader.DisableAllBases()
        reader.SetBaseArrayStatus(base, 1)
    reader.EnableAllCellArrays()
    reader.EnableAllPointArrays()
    info = reader.GetOutputInformation(0)
    key = vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    times = [info.Get(key, i) for i in range(info.Length(key))] if info.Has(key) else []
    print("steps", len(times))
    for t in times:
        reader.UpdateTimeStep(t)
        out = reader.GetOutput()
        grids = [b for b in blocks(out) if isinstance(b, vtk.vtkUnstructuredGrid)]
        cells = sum(g.GetNumberOfCells() for g in grids)
        b = grids[0].GetBounds()
        print("time %.17g cells %d bounds %s" % (t, cells, " ".join("%.17g" % v for v in b)))
        cd = grids[0].GetCellData()
        for a in range(cd.GetNumberOfArrays()):
            arr = cd.GetArray(a)
            n = arr.GetNumberOfTuples()
            # VelocityX/Y/Z come back as one 3-component "Velocity": mean of each component
            comps = arr.GetNumberOfComponents()
            means = [sum(arr.GetComponent(i, k) for i in range(n)) / max(n, 1) for k in range(comps)]
            print("field %s %s" % (arr.GetName(), " ".join("%.17g" % m for m in means)))


if __name__ == "__main__":
    main(*sys.argv[1:3])
