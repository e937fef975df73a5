"""Renders one frame of a run's snapshots with ParaView (not a test; a how-to).

  DISPLAY=:87 pvpython tests/paraview/render.py OUT [TIME_INDEX] [PREFIX]

writes PREFIXparticles.png (particles as points, coloured by damage, seen
along z) and PREFIXplate.png (the plate seen from the impacted face, coloured
by von_mises_pa, the scale capped at a fifth of the maximum so the wave fronts
show). Debian's ParaView renders through GLX only: headless, start an X
server first (Xvfb :87 -screen 0 1280x1024x24 &). PREFIX defaults to /tmp/pv_.
"""
import sys

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, OpenDataFile, Render,
                             SaveScreenshot, Show)


def frame(path, field, assoc, png, t_index, points):
    r = OpenDataFile(path)
    t = r.TimestepValues[t_index]
    view = CreateView("RenderView")
    view.ViewSize = [1000, 800]
    view.ViewTime = t
    d = Show(r, view)
    d.Representation = "Points" if points else "Surface"
    d.PointSize = 3
    ColorBy(d, (assoc, field))
    lut = GetColorTransferFunction(field)
    r.UpdatePipeline(t)
    data = r.PointData if assoc == "POINTS" else r.CellData
    lo, hi = data[field].GetRange()
    if points:
        lut.RescaleTransferFunction(lo, hi)
        view.CameraPosition, view.CameraViewUp = [0, 0, 1], [1, 0, 0]
    else:
        lut.ApplyPreset("Inferno (matplotlib)", True)
        lut.RescaleTransferFunction(0.0, 0.2 * hi)
        view.CameraPosition, view.CameraViewUp = [-1, 0, 0], [0, 0, 1]
    view.CameraFocalPoint = [0, 0, 0]
    view.ResetCamera()
    d.SetScalarBarVisibility(view, True)
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[1000, 800])
    print(f"{png}: {path} at t = {t:.4g} s, {field} in [{lo:.3g}, {hi:.3g}]")


def main():
    out = sys.argv[1]
    t_index = int(sys.argv[2]) if len(sys.argv) > 2 else -1
    prefix = sys.argv[3] if len(sys.argv) > 3 else "/tmp/pv_"
    frame(f"{out}/particles.xdmf", "damage", "POINTS", f"{prefix}particles.png", t_index, True)
    frame(f"{out}/plate.xdmf", "von_mises_pa", "CELLS", f"{prefix}plate.png", t_index, False)


if __name__ == "__main__":
    main()
