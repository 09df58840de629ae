"""A picture of a dynstab run with ParaView: the wall coloured by the pressure coefficient
and the meridional plane y = 0 (through the fins of the "+" set) coloured by the Mach number.

Opens the run's steady/solution.cgns, or with --motion NAME the time series
motion_NAME/solution.cgns, with ParaView's CGNS reader: both bases ticked, "dynstab" (the
volume: its cell array --volume-field, Mach by default) and "wall" (the wall faces, a section
per wall family: --wall-field, CoefPressure by default), nothing else loaded. The camera looks
at the projectile (x from the nose tip to the base, in D) from its port side and above.
Writes a PNG: of one frame of a series (--frame, the last by default), or of every frame
with --every-frame (OUT with the frame number before its extension).

Debian's ParaView needs an X server; on a machine without a display xvfb-run provides one:

  xvfb-run -a pvbatch scripts/paraview_view.py runs/quickstart --out quickstart.png
  xvfb-run -a pvbatch scripts/paraview_view.py runs/quickstart --motion harmonic_pitch --every-frame --out pitch.png

(packages paraview, python3-paraview and xvfb; scripts/setup installs them).
"""
import argparse
import os
import sys

from paraview.simple import (CellDatatoPointData, ColorBy, CreateView, ExtractBlock, GetColorTransferFunction,
                             GetScalarBar, Render, SaveScreenshot, Show, Slice, Text, CGNSSeriesReader)

# Names of the solution files' bases (mesher/include/dynstab/mesh.hpp cgns_base_name,
# solver/include/dynstab/solver/output.hpp wall_base_name).
VOLUME_BASE = "dynstab"
WALL_BASE = "wall"


def arguments():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="the run's output folder (runs/<case> or the --out of dynstab)")
    p.add_argument("--motion", help="picture the time series of motion_<MOTION>/ instead of the steady solution")
    p.add_argument("--frame", type=int, default=-1, help="frame of the series, from 0 (default: the last)")
    p.add_argument("--every-frame", action="store_true", help="one PNG per frame of the series")
    p.add_argument("--wall-field", default="CoefPressure", help="cell array of the wall base (default CoefPressure)")
    p.add_argument("--volume-field", default="Mach", help="cell array of the volume on the plane y = 0 (default Mach)")
    p.add_argument("--out", default="view.png", help="PNG to write (default view.png)")
    p.add_argument("--size", type=int, nargs=2, default=[1200, 600], metavar=("WIDTH", "HEIGHT"))
    return p.parse_args()


def solution_file(args):
    folder = os.path.join(args.run, "motion_" + args.motion if args.motion else "steady")
    path = os.path.join(folder, "solution.cgns")
    if not os.path.isfile(path):
        sys.exit("paraview_view.py: no " + path)
    return path


def frame_files(out, frames, every):
    """(time, PNG) for each picture: one, or one per frame with its number in the name."""
    if not every:
        return [(frames[0], out)]
    stem, ext = os.path.splitext(out)
    return [(t, "%s_%03d%s" % (stem, k, ext or ".png")) for k, t in enumerate(frames)]


def main():
    args = arguments()
    path = solution_file(args)
    reader = CGNSSeriesReader(FileNames=[path])
    reader.UpdatePipelineInformation()
    available = reader.GetPropertyValue("CellArrayInfo")[0::2]
    for field in (args.volume_field, args.wall_field):
        if field not in available:
            sys.exit("paraview_view.py: %s has no cell array %s (it has %s)" % (path, field, ", ".join(available)))
    reader.Bases = [VOLUME_BASE, WALL_BASE]
    reader.LoadPatches = 0  # the wall base has the wall, with its fields
    reader.CellArrayStatus = [args.volume_field, args.wall_field]

    times = list(reader.TimestepValues) or [0.0]
    if args.every_frame:
        frames = times
    else:
        if not -len(times) <= args.frame < len(times):
            sys.exit("paraview_view.py: %s has %d frames, no frame %d" % (path, len(times), args.frame))
        frames = [times[args.frame]]

    volume = ExtractBlock(Input=reader, Selectors=["/Root/" + VOLUME_BASE])
    wall = ExtractBlock(Input=reader, Selectors=["/Root/" + WALL_BASE])
    plane = Slice(Input=volume)
    plane.SliceType = "Plane"
    plane.SliceType.Origin = [5.0, 0.0, 0.0]
    plane.SliceType.Normal = [0.0, 1.0, 0.0]
    smooth = CellDatatoPointData(Input=plane)  # contours across cells rather than cell blocks

    view = CreateView("RenderView")
    view.ViewSize = args.size
    view.OrientationAxesVisibility = 1
    view.Background = [1.0, 1.0, 1.0]
    view.UseColorPaletteForBackground = 0

    plane_display = Show(smooth, view)
    ColorBy(plane_display, ("POINTS", args.volume_field))
    wall_display = Show(wall, view)
    ColorBy(wall_display, ("CELLS", args.wall_field))
    for display, field, preset in ((plane_display, args.volume_field, "Viridis (matplotlib)"),
                                   (wall_display, args.wall_field, "Cool to Warm")):
        lut = GetColorTransferFunction(field)
        lut.ApplyPreset(preset, True)
        display.RescaleTransferFunctionToDataRange(True, False)
        display.SetScalarBarVisibility(view, True)
        bar = GetScalarBar(lut, view)
        bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
        bar.WindowLocation = "Any Location"
        bar.ScalarBarLength = 0.33
    GetScalarBar(GetColorTransferFunction(args.volume_field), view).Position = [0.89, 0.08]
    GetScalarBar(GetColorTransferFunction(args.wall_field), view).Position = [0.89, 0.55]

    # The projectile: x in [0, 10] D, fins to r = 1.5 D; seen from y < 0 (port) and above
    # (after a first render, which would reset the camera to the whole domain).
    Render(view)
    view.CameraFocalPoint = [5.8, 0.0, -0.6]
    view.CameraPosition = [1.8, -19.0, 7.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0

    label = Text()
    label_display = Show(label, view)
    label_display.Color = [0.1, 0.1, 0.1]
    label_display.FontSize = 14
    label_display.WindowLocation = "Upper Left Corner"
    title = os.path.relpath(path, os.path.dirname(os.path.abspath(args.run)))
    for t, out in frame_files(args.out, frames, args.every_frame):
        view.ViewTime = t
        label.Text = "%s   %s on the wall, %s on y = 0%s" % (
            title, args.wall_field, args.volume_field, "   t = %.4g D/c_inf" % t if args.motion else "")
        for display in (plane_display, wall_display):
            display.RescaleTransferFunctionToDataRange(False, True)
        Render(view)
        SaveScreenshot(out, view, ImageResolution=args.size, CompressionLevel="9")
        print("paraview_view.py: " + out)


if __name__ == "__main__":
    main()
