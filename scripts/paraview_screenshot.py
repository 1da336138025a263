"""Renders the final state of an aerobpm compression (or bending) result to a PNG with ParaView, headless.

Usage (Debian: apt-get install python3-paraview xvfb; ParaView 5.11's Debian build renders only through X):
  xvfb-run -a -s "-screen 0 1280x1024x24" pvpython --force-offscreen-rendering scripts/paraview_screenshot.py \
      RUN/compression.xdmf OUT.png [--specimen K] [--size W H] [--half] [--title TEXT] [--colours N]

The XDMF file is opened with the "Xdmf3 Reader" (Xdmf3ReaderT). Particles are drawn as spheres of their radius
(a Glyph filter, sphere glyphs scaled by the radius array, factor 2 because the glyph has radius 0.5), coloured
by the mean residual strain of the bonds each particle holds (the bonds' cell field "residual strain" averaged
onto their end points by CellDatatoPointData, 0 for a particle without bonds); bonds are drawn as lines in the same
colours (seen in the gaps). The colours (Viridis) span the particles' range: dark for the most shortened bonds,
yellow for the least shortened or stretched. --half removes the spheres on the camera's side of the plane through
the axis (y < centre; the camera looks from -y, a little above) so the inside shows. A specimen's XDMF file
(grids "particles", "bonds", no residual strain) is drawn coloured by height instead. The PNG is reduced to a
palette of --colours colours (Pillow, if importable; 0 keeps full colour): 800 x 600 takes about 75 KB.
"""
import argparse
import os
import sys


def block_selectors(reader):
    """{label: selector} of the reader's top-level blocks, e.g. "/final_state/specimen_0 particles" ->
    "/Root/final_statespecimen_0particles" (ParaView sanitises the names; the label keeps the XDMF grid name)."""
    hierarchy = reader.GetDataInformation().DataInformation.GetHierarchy()
    out = {}
    for node in hierarchy.GetChildNodes(hierarchy.GetRootNode()):
        label = hierarchy.GetAttributeOrDefault(node, "label", hierarchy.GetNodeName(node))
        out[label] = hierarchy.GetNodePath(node)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("xdmf")
    parser.add_argument("png")
    parser.add_argument("--specimen", type=int, default=1,
                        help="which specimen's final state, 1 to N as the run's log and `aerobpm export` count them")
    parser.add_argument("--size", type=int, nargs=2, default=[800, 600], metavar=("W", "H"))
    parser.add_argument("--half", action="store_true", help="cut the specimen open: only the spheres with y > centre")
    parser.add_argument("--title", default=None, help="text at the top left (default: the file and specimen)")
    parser.add_argument("--colours", type=int, default=256, help="palette size of the PNG (0: full colour)")
    args = parser.parse_args()
    if args.specimen < 1:
        sys.exit(f"--specimen {args.specimen}: specimens are counted from 1")
    if not os.path.isfile(args.xdmf):
        sys.exit(f"{args.xdmf}: no such file")
    if not os.environ.get("DISPLAY"):
        sys.exit("no DISPLAY: Debian's ParaView renders only through X; run under a virtual X server: "
                 "xvfb-run -a pvpython --force-offscreen-rendering " + " ".join(sys.argv))

    from paraview import simple as pv

    # Absolute: given a bare name ("c.xdmf") the Xdmf3 readers of ParaView 5.11 look for "c.xdmfc.h5".
    reader = pv.Xdmf3ReaderT(FileName=[os.path.abspath(args.xdmf)])
    reader.UpdatePipelineInformation()
    reader.UpdatePipeline()
    blocks = block_selectors(reader)
    group = f"/final_state/specimen_{args.specimen - 1}"  # the HDF5 groups count from 0
    prefix = group + " "
    if prefix + "particles" not in blocks:
        prefix = ""  # a specimen file: "particles", "bonds"
    if prefix + "particles" not in blocks:
        sys.exit(f"{args.xdmf}: no grid {group + ' particles'!r} (specimen {args.specimen}) or 'particles' "
                 f"(grids: {sorted(blocks)})")
    particles = pv.MergeBlocks(Input=pv.ExtractBlock(Input=reader, Selectors=[blocks[prefix + "particles"]]))
    bonds = pv.MergeBlocks(Input=pv.ExtractBlock(Input=reader, Selectors=[blocks[prefix + "bonds"]]))
    bonds.UpdatePipeline()
    field = "residual strain"
    if field in bonds.CellData.keys():
        per_particle = pv.CellDatatoPointData(Input=bonds)
        per_particle.ProcessAllArrays = 0
        per_particle.CellDataArraytoprocess = [field]
        points = pv.AppendAttributes(Input=[particles, per_particle])
        colour_label = "mean residual strain\nof a particle's bonds"
    else:  # a specimen: colour by height
        points = pv.Calculator(Input=particles, ResultArrayName="height", Function="coordsZ")
        field, colour_label = "height", "height (m)"

    if args.half:
        points.UpdatePipeline()
        bounds = points.GetDataInformation().GetBounds()
        centre = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
        points = pv.Clip(Input=points, ClipType="Plane", Crinkleclip=1)
        points.ClipType.Origin = centre
        points.ClipType.Normal = [0.0, 1.0, 0.0]
        points.Invert = 0  # keeps y > centre, the half away from the camera (which looks from -y)

    spheres = pv.Glyph(Input=points, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius"]
    spheres.ScaleFactor = 2.0  # the glyph sphere has radius 0.5
    spheres.OrientationArray = ["POINTS", "No orientation array"]
    spheres.GlyphMode = "All Points"
    spheres.GlyphType.ThetaResolution = 16
    spheres.GlyphType.PhiResolution = 12

    view = pv.CreateView("RenderView")
    view.ViewSize = args.size
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass

    sphere_display = pv.Show(spheres, view)
    pv.ColorBy(sphere_display, ("POINTS", field))
    lut = pv.GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    lut.AutomaticRescaleRangeMode = "Never"
    bar = pv.GetScalarBar(lut, view)
    bar.Title = colour_label
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.TitleFontSize = bar.LabelFontSize = 14
    bar.RangeLabelFormat = "%-#.3g"
    bar.Visibility = 1

    if not args.half:  # the lines would show through the cut
        bond_display = pv.Show(bonds, view)
        if "residual strain" in bonds.CellData.keys():
            pv.ColorBy(bond_display, ("CELLS", "residual strain"))
        else:
            bond_display.AmbientColor = bond_display.DiffuseColor = [0.3, 0.3, 0.3]
        bond_display.LineWidth = 1.0

    title = args.title
    if title is None:
        title = os.path.basename(args.xdmf) + (f", specimen {args.specimen}" if prefix else "")
    text = pv.Text(Text=title)
    text_display = pv.Show(text, view)
    text_display.Color = [0.0, 0.0, 0.0]
    text_display.FontSize = 14
    text_display.WindowLocation = "Upper Left Corner"

    # An oblique view from the front (-y), a little above, z up.
    view.CameraPosition = [0.6, -1.0, 0.35]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    view.CameraParallelProjection = 0
    pv.Render(view)
    view.ResetCamera()
    # The particles' range, set last: colouring the bonds by the same array rescales the map to theirs.
    spheres.UpdatePipeline()
    low, high = spheres.PointData[field].GetRange()
    lut.RescaleTransferFunction(low, high)
    pv.SaveScreenshot(args.png, view, ImageResolution=args.size, CompressionLevel="9")
    palette = ""
    if args.colours > 0:
        try:
            from PIL import Image
        except ImportError:
            palette = ", full colour (no Pillow)"
        else:
            # libimagequant if Pillow has it, else octree: median cut (the default) bands the colour bar.
            image = Image.open(args.png).convert("RGB")
            try:
                image = image.quantize(args.colours, method=Image.Quantize.LIBIMAGEQUANT)
            except (ValueError, AttributeError):
                image = image.quantize(args.colours, method=Image.Quantize.FASTOCTREE)
            image.save(args.png, optimize=True)
            palette = f", {args.colours} colours"
    print(f"wrote {args.png} ({args.size[0]} x {args.size[1]}{palette}, {os.path.getsize(args.png)} bytes)")
    # Without this the X connection is torn down under a live OpenGL context (GLXBadContext, exit code 1).
    for source in list(pv.GetSources().values()):
        pv.Hide(source, view)
    pv.Delete(view)
    del view
    return 0


if __name__ == "__main__":
    sys.exit(main())
