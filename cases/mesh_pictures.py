#!/usr/bin/python3
"""Pictures of a dynstab mesh, rendered from its mesh.cgns.

Reads the file with VTK's vtkCGNSReader (the reader ParaView uses), writes gnuplot data of
the wall patches (surface mesh) and of the cut of the volume mesh with the plane y = 0
(the meridional x-z section through the fins of the "+" set), and renders them with
gnuplot (this machine's VTK cannot render off screen):

  OUT/mesh_surface.png      wall patches, coloured by patch (nose, body, base, fins)
  OUT/mesh_surface_fins.png the fins and the body around them
  OUT/mesh_slice.png        the whole x-z section: hemisphere, cylinder, wake
  OUT/mesh_slice_nose.png   the C-block around the nose
  OUT/mesh_slice_tip.png    the spherical nose tip and the axis prisms
  OUT/mesh_slice_fins.png   fins, base and wake core (H-blocks)

Usage: /usr/bin/python3 cases/mesh_pictures.py runs/X/mesh.cgns OUT_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile

from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet, vtkDataSet, vtkMultiBlockDataSet, vtkPlane
from vtkmodules.vtkFiltersCore import vtkCutter
from vtkmodules.vtkFiltersExtraction import vtkExtractEdges  # noqa: F401 (registers the filter)
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter  # noqa: F401
from vtkmodules.vtkIOCGNSReader import vtkCGNSReader

WALLS = ("nose", "body", "base")
COLOURS = {"nose": "#d9a441", "body": "#8fb3d9", "base": "#c0c0c0"}
FIN_COLOUR = "#d96c5f"


def blocks(block, name, out):
    if isinstance(block, vtkMultiBlockDataSet):
        for i in range(block.GetNumberOfBlocks()):
            meta = block.GetMetaData(i) if block.HasMetaData(i) else None
            child = meta.Get(vtkCompositeDataSet.NAME()) if meta else str(i)
            blocks(block.GetBlock(i), child, out)
    elif isinstance(block, vtkDataSet):
        is_patch = block.GetFieldData().GetArray("ispatch")
        out.append((name, block, is_patch is not None and is_patch.GetValue(0) == 1))


def write_polygons(ds, path):
    pts = ds.GetPoints()
    with open(path, "w") as f:
        for c in range(ds.GetNumberOfCells()):
            ids = ds.GetCell(c).GetPointIds()
            n = ids.GetNumberOfIds()
            for k in list(range(n)) + [0]:
                x, y, z = pts.GetPoint(ids.GetId(k))
                f.write(f"{x:.6g} {y:.6g} {z:.6g}\n")
            f.write("\n\n")


def write_slice(volume, path):
    plane = vtkPlane()
    plane.SetOrigin(0.0, 1e-9, 0.0)  # just off the grid plane θ = 0, π
    plane.SetNormal(0.0, 1.0, 0.0)
    cut = vtkCutter()
    cut.SetCutFunction(plane)
    cut.GenerateTrianglesOff()  # cut polygons (quads of the grid), not their triangles
    cut.SetInputData(volume)
    cut.Update()
    poly = cut.GetOutput()
    pts = poly.GetPoints()
    seen = set()
    with open(path, "w") as f:
        for c in range(poly.GetNumberOfCells()):
            ids = poly.GetCell(c).GetPointIds()
            n = ids.GetNumberOfIds()
            for k in range(n):
                a, b = pts.GetPoint(ids.GetId(k)), pts.GetPoint(ids.GetId((k + 1) % n))
                key = tuple(sorted((tuple(round(v, 7) for v in a), tuple(round(v, 7) for v in b))))
                if key in seen:
                    continue
                seen.add(key)
                f.write(f"{a[0]:.7g} {a[2]:.7g}\n{b[0]:.7g} {b[2]:.7g}\n\n")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    cgns, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    reader = vtkCGNSReader()
    reader.SetFileName(cgns)
    reader.UpdateInformation()
    reader.EnableAllBases()
    reader.EnableAllFamilies()
    reader.SetLoadBndPatch(1)
    reader.Update()
    found = []
    blocks(reader.GetOutput(), "", found)
    data = tempfile.mkdtemp(prefix="mesh_pictures_")
    walls = []
    volume = None
    for name, ds, is_patch in found:
        if not is_patch:
            volume = ds
        elif name in WALLS or name.startswith("fin"):
            path = os.path.join(data, f"{name}.dat")
            write_polygons(ds, path)
            walls.append((name, path))
    if volume is None:
        sys.exit(f"{cgns}: no volume zone")
    slice_path = os.path.join(data, "slice.dat")
    write_slice(volume, slice_path)

    surface = ", ".join(
        f"'{p}' with polygons fc rgb '{COLOURS.get(n, FIN_COLOUR)}' notitle"
        for n, p in walls)
    gp = f"""
set terminal pngcairo size 1400,860 font ',13'
set output '{out}/mesh_surface.png'
unset border; unset tics; unset key
set view equal xyz
set view 65, 140, 2.6
set xyplane 0
set pm3d depthorder border lc rgb '#202020' lw 0.5
set style fill solid 1.0
set title 'wall patches: nose, body, base, fin1..fin4' offset 0,-2
splot [0:10.3][-1.6:1.6][-1.6:1.6] {surface}
set output '{out}/mesh_surface_fins.png'
set view 58, 230, 1.6
set title 'fins: wedge faces, flat tip, rounded leading edge, trailing edge at the base' offset 0,-2
splot [8.2:10.05][-1.6:1.6][-1.6:1.6] {surface}

reset
set terminal pngcairo size 1400,780 font ',13'
set size ratio -1
set xlabel 'x / D'; set ylabel 'z / D'
set output '{out}/mesh_slice.png'
set title 'x-z section (y = 0): C-block about the nose, H-blocks behind the base'
plot '{slice_path}' with lines lw 0.5 lc rgb 'black' notitle
set output '{out}/mesh_slice_nose.png'
set title 'nose C-block: j-lines leave the wall normal, wrap from the upstream hemisphere'
plot [-2:4][-0.1:3.2] '{slice_path}' with lines lw 0.6 lc rgb 'black' notitle
set output '{out}/mesh_slice_tip.png'
set title 'spherical nose tip (r = 0.004 D) and the axis upstream of it'
plot [-0.04:0.08][-0.005:0.06] '{slice_path}' with lines lw 0.8 lc rgb 'black' notitle
set output '{out}/mesh_slice_fins.png'
set title 'fins (removed cells), base and wake core; fin 1 up, fin 3 down'
plot [8:11.5][-2.2:2.2] '{slice_path}' with lines lw 0.6 lc rgb 'black' notitle
"""
    try:
        subprocess.run(["gnuplot"], input=gp, text=True, check=True)
    finally:
        shutil.rmtree(data, ignore_errors=True)
    print(f"pictures of {cgns} in {out}")


if __name__ == "__main__":
    main()
