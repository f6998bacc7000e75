#!/usr/bin/env python3
"""VTK's fixed-point CPU ray caster (vtkFixedPointVolumeRayCastMapper) drawing docs/rendering-contract.md's
picture of a raw volume, as a timing and image peer for sw-bench.

Two modes:
- batch (default): warm up on frame 0, render --frames frames of the rotation path, print one
  JSON object with every frame's Render() time in milliseconds.
- --serve: the protocol sw-bench drives (vtk_peer.h), so that VTK's frames interleave with
  the other renderers' and machine drift hits every column alike. After set-up and the
  warm-up frame the script prints one JSON line {"ready": ...}; then, one command per line
  on stdin, one JSON line per reply on stdout:
    frame K          -> {"frame": K, "ms": ...}        (the Render() call alone)
    capture K PATH   -> {"captured": PATH}             (frame K as an 8-bit RGB PNG)
    quit             -> exit 0
  Any failure is one line {"error": "..."} and a non-zero exit. Lines that do not start
  with "{" are not replies (VTK may print to stdout); the reader skips them.

Needs an X server (DISPLAY): Debian's VTK renders through GLX even though this mapper
composites on the CPU; the finished image is drawn into the window as a texture, and that
draw is part of Render(), as it is for any VTK application.
"""

import argparse
import json
import math
import sys
import time


def fail(message, code=2):
    print(json.dumps({"error": message}), flush=True)
    sys.exit(code)


def parse_triple(text, name, cast):
    parts = text.split(",")
    if len(parts) != 3:
        fail(f"{name}: expected three comma-separated values, got '{text}'")
    try:
        return [cast(p) for p in parts]
    except ValueError:
        fail(f"{name}: not a number in '{text}'")


def parse_tf(text):
    points = []
    for item in text.split(","):
        fields = item.split(":")
        if len(fields) != 5:
            fail(f"--tf: '{item}' is not v:r:g:b:a")
        try:
            points.append([float(f) for f in fields])
        except ValueError:
            fail(f"--tf: not a number in '{item}'")
    if not points:
        fail("--tf: no control points")
    return points


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--volume", required=True, help="raw samples, x fastest, little-endian")
    p.add_argument("--dims", required=True, help="NX,NY,NZ")
    p.add_argument("--spacing", required=True, help="SX,SY,SZ (voxel spacing)")
    p.add_argument("--type", required=True, choices=["uint8", "uint16", "float32"])
    p.add_argument("--scalar-range", required=True,
                   help="LO,HI: the stored values that normalise to 0 and 1 (docs/rendering-contract.md)")
    p.add_argument("--tf", required=True, help="v:r:g:b:a,... (canonical form)")
    p.add_argument("--size", default="512x512")
    p.add_argument("--fovy", type=float, default=30.0)
    p.add_argument("--distance", type=float, default=2.8)
    p.add_argument("--step-deg", type=float, default=2.0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--sample-distance-voxels", type=float, default=1.0,
                   help="ray step in voxels of the smallest spacing (default 1)")
    p.add_argument("--frames", type=int, default=90, help="batch mode: frames to render")
    p.add_argument("--serve", action="store_true", help="read commands from stdin")
    args = p.parse_args()
    args.dims = parse_triple(args.dims, "--dims", int)
    args.spacing = parse_triple(args.spacing, "--spacing", float)
    lo_hi = args.scalar_range.split(",")
    if len(lo_hi) != 2:
        fail("--scalar-range: expected LO,HI")
    args.lo, args.hi = float(lo_hi[0]), float(lo_hi[1])
    try:
        w, h = args.size.lower().split("x")
        args.width, args.height = int(w), int(h)
    except ValueError:
        fail(f"--size: expected WxH, got '{args.size}'")
    args.tf = parse_tf(args.tf)
    if args.threads < 1:
        fail("--threads: at least 1 (sw-bench resolves 0 to the core count)")
    return args


class VtkScene:
    """The volume placed, classified and viewed as docs/rendering-contract.md says."""

    def __init__(self, args, vtk):
        self.args = args
        nx, ny, nz = args.dims
        sx, sy, sz = args.spacing
        extent = [nx * sx, ny * sy, nz * sz]
        m = max(extent)
        # Contract placement: voxel i's centre at (i + 0.5) s / m - E / (2m), the longest
        # edge 1 world unit; VTK puts voxel i at origin + i * spacing.
        spacing = [sx / m, sy / m, sz / m]
        origin = [(0.5 * s - e / 2.0) / m for s, e in zip(args.spacing, extent)]
        d0 = min(spacing)  # the contract's one-voxel segment length, world units

        reader = vtk["vtkImageReader2"]()
        reader.SetFileName(args.volume)
        reader.SetFileDimensionality(3)
        reader.SetDataExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
        reader.SetDataSpacing(*spacing)
        reader.SetDataOrigin(*origin)
        reader.SetNumberOfScalarComponents(1)
        reader.SetDataByteOrderToLittleEndian()
        # Rows are stored bottom (j = 0) first; VTK's default would flip j.
        reader.SetFileLowerLeft(1)
        {"uint8": reader.SetDataScalarTypeToUnsignedChar,
         "uint16": reader.SetDataScalarTypeToUnsignedShort,
         "float32": reader.SetDataScalarTypeToFloat}[args.type]()
        reader.Update()
        if reader.GetOutput().GetNumberOfPoints() != nx * ny * nz:
            fail(f"could not read {nx}x{ny}x{nz} samples from {args.volume}")

        # The TF is piecewise linear in the normalised scalar v; VTK's functions are piecewise
        # linear in the stored scalar, so each control point moves to lo + v (hi - lo). VTK
        # keeps one point per position, so a step (two points at one v) is kept as two points
        # a hair apart.
        color = vtk["vtkColorTransferFunction"]()
        color.SetColorSpaceToRGB()
        opacity = vtk["vtkPiecewiseFunction"]()
        span = args.hi - args.lo if args.hi > args.lo else 1.0
        previous = None
        for v, r, g, b, a in args.tf:
            x = args.lo + v * span
            if previous is not None and x <= previous:
                x = previous + 1e-6 * span
            previous = x
            color.AddRGBPoint(x, r, g, b)
            opacity.AddPoint(x, a)

        prop = vtk["vtkVolumeProperty"]()
        prop.SetColor(color)
        prop.SetScalarOpacity(opacity)
        prop.SetInterpolationTypeToLinear()  # trilinear scalar, then the TF: post-classified
        prop.ShadeOff()
        # The contract's alpha is the opacity of a segment one voxel long, d0 = min(s)/m world
        # units, and a segment of length d gets 1 - (1 - a)^(d / d0). VTK corrects each
        # sample's opacity by the same power law with d / (unit distance), so the unit
        # distance is d0 and VTK's picture has the contract's opacity at any sample distance.
        prop.SetScalarOpacityUnitDistance(d0)

        mapper = vtk["vtkFixedPointVolumeRayCastMapper"]()
        mapper.SetInputConnection(reader.GetOutputPort())
        mapper.SetNumberOfThreads(args.threads)
        # A fixed step (no interactive coarsening) and one ray per pixel, so every frame does
        # the same work; no depth-buffer read for intermixed geometry (there is none).
        mapper.AutoAdjustSampleDistancesOff()
        mapper.LockSampleDistanceToInputSpacingOff()
        mapper.SetSampleDistance(args.sample_distance_voxels * d0)
        mapper.SetImageSampleDistance(1.0)
        mapper.IntermixIntersectingGeometryOff()

        volume = vtk["vtkVolume"]()
        volume.SetMapper(mapper)
        volume.SetProperty(prop)

        renderer = vtk["vtkRenderer"]()
        renderer.SetBackground(0.0, 0.0, 0.0)
        renderer.AddVolume(volume)
        window = vtk["vtkRenderWindow"]()
        window.SetSize(args.width, args.height)
        window.SetMultiSamples(0)  # no multisample blending of the finished image
        window.AddRenderer(renderer)

        self.vtk = vtk
        self.reader = reader
        self.mapper = mapper
        self.renderer = renderer
        self.window = window
        self.sample_distance = args.sample_distance_voxels * d0
        self.unit_distance = d0

    def set_frame(self, frame):
        # The rotation path of tools/bench_support.h: eye distance * (sin a, 0, cos a).
        a = math.radians(frame * self.args.step_deg)
        camera = self.renderer.GetActiveCamera()
        camera.SetPosition(self.args.distance * math.sin(a), 0.0,
                           self.args.distance * math.cos(a))
        camera.SetFocalPoint(0.0, 0.0, 0.0)
        camera.SetViewUp(0.0, 1.0, 0.0)
        camera.SetViewAngle(self.args.fovy)  # vertical, as fovy
        self.renderer.ResetCameraClippingRange()

    def render_ms(self, frame):
        self.set_frame(frame)
        start = time.perf_counter()
        self.window.Render()
        # Until the GL work (Mesa's llvmpipe threads drawing the image into the window) is
        # done: left running, it overlapped the next renderer's frame and slowed shear-warp
        # at two threads by half (measured), and the image is not shown before it ends.
        self.window.WaitForCompletion()
        return (time.perf_counter() - start) * 1000.0

    def capture(self, frame, path):
        self.render_ms(frame)
        grab = self.vtk["vtkWindowToImageFilter"]()
        grab.SetInput(self.window)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.Update()
        writer = self.vtk["vtkPNGWriter"]()
        writer.SetFileName(path)
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()


def import_vtk():
    try:
        from vtkmodules.vtkCommonCore import vtkMultiThreader, vtkVersion
        from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
        from vtkmodules.vtkIOImage import vtkImageReader2, vtkPNGWriter
        from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                                 vtkRenderWindow, vtkVolume,
                                                 vtkVolumeProperty, vtkWindowToImageFilter)
        from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
        # These register the OpenGL window and the ray cast image display helper; without
        # them the mapper has no way to show its image.
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
    except ImportError as e:
        fail(f"python cannot import vtk ({e}; Debian: apt-get install python3-vtk9)", 3)
    classes = (vtkMultiThreader, vtkVersion, vtkPiecewiseFunction,
               vtkImageReader2, vtkPNGWriter, vtkColorTransferFunction, vtkRenderer,
               vtkRenderWindow, vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter,
               vtkFixedPointVolumeRayCastMapper)
    return {c.__name__: c for c in classes}


def main():
    args = parse_args()
    vtk = import_vtk()
    # The mapper splits its image over a vtkMultiThreader; bound the global default too, so
    # nothing else VTK starts uses more threads than asked for.
    vtk["vtkMultiThreader"].SetGlobalMaximumNumberOfThreads(args.threads)
    vtk["vtkMultiThreader"].SetGlobalDefaultNumberOfThreads(args.threads)
    scene = VtkScene(args, vtk)
    warmup_ms = scene.render_ms(0)
    info = {"vtk_version": vtk["vtkVersion"].GetVTKVersion(),
            "mapper": "vtkFixedPointVolumeRayCastMapper",
            "threads": scene.mapper.GetNumberOfThreads(),
            "warmup_ms": warmup_ms,
            "sample_distance_world": scene.sample_distance,
            "opacity_unit_distance_world": scene.unit_distance,
            "opengl": scene.window.GetClassName()}
    if not args.serve:
        frame_ms = [scene.render_ms(f) for f in range(args.frames)]
        info["frame_ms"] = frame_ms
        print(json.dumps(info), flush=True)
        return
    info["ready"] = True
    print(json.dumps(info), flush=True)
    # readline, not iteration: each command must be answered as soon as its line arrives.
    while True:
        line = sys.stdin.readline()
        if not line:
            return
        words = line.split(None, 2)  # a capture path may contain spaces
        if not words:
            continue
        if words[0] == "quit":
            return
        if words[0] == "frame" and len(words) == 2:
            frame = int(words[1])
            print(json.dumps({"frame": frame, "ms": scene.render_ms(frame)}), flush=True)
        elif words[0] == "capture" and len(words) == 3:
            path = words[2].rstrip("\n")
            scene.capture(int(words[1]), path)
            print(json.dumps({"captured": path}), flush=True)
        else:
            fail(f"unknown command '{line.strip()}'")


if __name__ == "__main__":
    main()
