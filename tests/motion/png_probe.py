#!/usr/bin/python3
"""Reads a PNG with VTK's vtkPNGReader and prints "width W height H covered F colours N": F
the fraction of pixels unlike the first one (a corner: 0 for a blank picture), N the number
of distinct colours.

Usage: png_probe.py FILE.png   (Debian's /usr/bin/python3 with the VTK of python3-paraview). The C++ test compares."""
import sys

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    reader = vtkPNGReader()
    reader.SetFileName(sys.argv[1])
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3]
    background = pixels[0]
    covered = float((pixels != background).any(axis=1).mean())
    colours = len({tuple(p) for p in pixels.tolist()})
    print("width %d height %d covered %.4f colours %d" % (width, height, covered, colours))


if __name__ == "__main__":
    main()
