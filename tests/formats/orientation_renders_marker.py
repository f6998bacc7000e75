#!/usr/bin/python3
"""`sw-render --orientation header` puts a marker voxel where its header says
(docs/orientation.md). Each case is a volume this script writes itself (NRRD headers in RAS,
LPS and a mirrored LAS grid, a permuted grid, a NIfTI-1 sform and a mirrored qform), dark
but for one bright voxel at a known file index. The oracle is worked out here from the
header's numbers alone, sharing nothing with shearwall: the marker's RAS position
(affine * index + origin) minus the grid's centre, turned into the room as
docs/orientation.md says (x = -R, y = S, z = A), scaled by the contract's 1 / longest extent,
then projected by hand through the camera (glm::lookAt / glm::perspective of the contract).
Both renderers (shear-warp and the reference ray caster) render each case, with the ramp TF;
the centroid of the pixels at least half as bright as the brightest must land within 1 pixel
of it: the block is symmetric about the marker and so is its image up to the resampling
filters' phase (a fraction of a pixel) and the perspective's foreshortening of its depth
(1e-3 pixel here); each case's alternatives (the
position the header's mirror image or the voxel axes would give) lie at least 4 pixels
away, which the script checks, so a flipped or permuted axis cannot pass.
Exit 77 (ctest's skip) where numpy is absent.

usage: orientation_renders_marker.py SW_RENDER SCRATCH_DIR
"""
import math
import os
import struct
import subprocess
import sys

try:
    import numpy
except ImportError as error:
    print(f"SKIP: numpy (Debian python3-numpy) is not installed: {error}")
    sys.exit(77)

SIZE = 96
FOVY_DEG = 30.0
EYE_Z = 2.8
# worldFromRas: R -> -x, A -> +z, S -> +y (a proper rotation: det +1).
WORLD_FROM_RAS = numpy.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])


def samples(dims, marker):
    """uint8 samples, x fastest: 0 everywhere, 255 in the 3x3x3 block centred on the marker."""
    nx, ny, nz = dims
    array = numpy.zeros((nz, ny, nx), dtype=numpy.uint8)
    x, y, z = marker
    array[z - 1:z + 2, y - 1:y + 2, x - 1:x + 2] = 255
    return array.tobytes()


def vec(v):
    return "(" + ",".join(repr(float(c)) for c in v) + ")"


def write_nrrd(path, dims, space, columns, origin, marker):
    """columns: the space directions of axes 0, 1, 2 in `space` coordinates."""
    header = (
        "NRRD0004\ntype: uint8\ndimension: 3\n"
        f"sizes: {dims[0]} {dims[1]} {dims[2]}\nspace: {space}\n"
        f"space directions: {vec(columns[0])} {vec(columns[1])} {vec(columns[2])}\n"
        f"space origin: {vec(origin)}\nencoding: raw\n\n"
    )
    with open(path, "wb") as out:
        out.write(header.encode("ascii") + samples(dims, marker))


def write_nifti(path, dims, pixdim, marker, sform=None, quatern=None, qfac=1.0):
    """A single-file NIfTI-1 (nifti1.h offsets) with an sform (3 rows of 4) or a qform."""
    header = bytearray(352)
    struct.pack_into("<i", header, 0, 348)
    struct.pack_into("<8h", header, 40, 3, dims[0], dims[1], dims[2], 1, 1, 1, 1)
    struct.pack_into("<hh", header, 70, 2, 8)  # datatype uint8, bitpix
    struct.pack_into("<8f", header, 76, qfac, pixdim[0], pixdim[1], pixdim[2], 1, 1, 1, 1)
    struct.pack_into("<f", header, 108, 352.0)  # vox_offset
    struct.pack_into("<f", header, 112, 1.0)  # scl_slope
    struct.pack_into("<B", header, 123, 2)  # xyzt_units: mm
    if sform is not None:
        struct.pack_into("<hh", header, 252, 0, 1)
        struct.pack_into("<12f", header, 280, *[c for row in sform for c in row])
    else:
        struct.pack_into("<hh", header, 252, 1, 0)
        struct.pack_into("<6f", header, 256, *quatern)
    header[344:348] = b"n+1\0"
    with open(path, "wb") as out:
        out.write(bytes(header) + samples(dims, marker))


def quaternion_axes(b, c, d, pixdim, qfac):
    """nifti1.h's method 2, written out again here: R(a, b, c, d) * diag(pixdim) * qfac."""
    a = math.sqrt(max(0.0, 1.0 - b * b - c * c - d * d))
    rotation = numpy.array([
        [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b]])
    return rotation @ numpy.diag([pixdim[0], pixdim[1], qfac * pixdim[2]])


def projected(world):
    """Pixel (x right, y down from the top row) of a world point; eye (0, 0, EYE_Z) looking
    at the origin, up +y, fovy FOVY_DEG, square image."""
    depth = EYE_Z - world[2]
    focal = 1.0 / math.tan(math.radians(FOVY_DEG) / 2.0)
    ndc_x = focal * world[0] / depth
    ndc_y = focal * world[1] / depth
    return numpy.array([(ndc_x + 1.0) / 2.0 * SIZE - 0.5, (1.0 - ndc_y) / 2.0 * SIZE - 0.5])


def expected_pixel(dims, ras_axes, marker, world_from_ras=WORLD_FROM_RAS):
    """ras_axes: 3x3, column a the RAS step of voxel axis a (the origin cancels)."""
    n = numpy.array(dims, dtype=float)
    centre = ras_axes @ ((n - 1.0) / 2.0)
    offset = world_from_ras @ (ras_axes @ numpy.array(marker, dtype=float) - centre)
    longest = max(n[a] * numpy.linalg.norm(ras_axes[:, a]) for a in range(3))
    return projected(offset / longest)


def voxel_axes_pixel(dims, ras_axes, marker):
    """Where --orientation voxel puts it (contract: voxel axes are world axes)."""
    spacing = numpy.array([numpy.linalg.norm(ras_axes[:, a]) for a in range(3)])
    n = numpy.array(dims, dtype=float)
    offset = (numpy.array(marker, dtype=float) - (n - 1.0) / 2.0) * spacing
    return projected(offset / max(n * spacing))


def read_pfm(path):
    with open(path, "rb") as f:
        assert f.readline().strip() == b"PF"
        width, height = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        data = numpy.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    # Rows bottom to top in the file.
    return data.reshape(height, width, 3)[::-1]


def bright_centroid(image):
    luminance = image.sum(axis=2)
    peak = luminance.max()
    if not peak > 0.0:
        return None
    ys, xs = numpy.nonzero(luminance >= 0.5 * peak)
    weights = luminance[ys, xs]
    return numpy.array([numpy.average(xs, weights=weights), numpy.average(ys, weights=weights)])


def render(sw_render, volume, out, orientation, renderer):
    run = subprocess.run(
        [sw_render, "--volume", volume, "--orientation", orientation, "--renderer", renderer,
         "--tf", "ramp", "--eye", f"0,0,{EYE_Z}", "--center", "0,0,0",
         "--up", "0,1,0", "--fovy", str(FOVY_DEG), "--size", f"{SIZE}x{SIZE}",
         "--out", out + ".png", "--out-float", out + ".pfm"],
        capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        return None, run.stderr.strip()
    return bright_centroid(read_pfm(out + ".pfm")), None


def cases(scratch):
    """(name, path, dims, RAS axes (columns), marker index) for each header."""
    dims = (12, 16, 20)
    marker = (2, 12, 4)
    out = []
    ras = numpy.diag([1.5, 1.0, 1.25])
    path = os.path.join(scratch, "ras.nrrd")
    write_nrrd(path, dims, "right-anterior-superior", ras.T, (10, -20, 30), marker)
    out.append(("NRRD RAS", path, dims, ras, marker))
    # LPS directions diag(1.5, 1, 1.25): in RAS x and y negate.
    path = os.path.join(scratch, "lps.nrrd")
    write_nrrd(path, dims, "left-posterior-superior", numpy.diag([1.5, 1.0, 1.25]).T, (0, 0, 0),
               marker)
    out.append(("NRRD LPS", path, dims, numpy.diag([-1.5, -1.0, 1.25]), marker))
    # Mirrored: LAS storage, det < 0 (x runs to the patient's left in a RAS space).
    mirrored = numpy.diag([-1.5, 1.0, 1.25])
    path = os.path.join(scratch, "mirrored.nrrd")
    write_nrrd(path, dims, "right-anterior-superior", mirrored.T, (0, 0, 0), marker)
    out.append(("NRRD mirrored (LAS)", path, dims, mirrored, marker))
    # Permuted: file x runs superior, y runs right, z runs posterior (a coronal stack).
    permuted = numpy.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.5], [1.25, 0.0, 0.0]])
    path = os.path.join(scratch, "permuted.nrrd")
    write_nrrd(path, dims, "RAS", permuted.T, (0, 0, 0), marker)
    out.append(("NRRD permuted", path, dims, permuted, marker))
    # NIfTI-1 sform: LAI storage (x runs to the left, z downwards).
    sform = numpy.diag([-1.5, 1.0, -1.25])
    path = os.path.join(scratch, "sform.nii")
    write_nifti(path, dims, (1.5, 1.0, 1.25), marker,
                sform=[list(sform[r]) + [5.0] for r in range(3)])
    out.append(("NIfTI sform (LAI)", path, dims, sform, marker))
    # NIfTI-1 qform: 90 degrees about S (file x runs anterior, y runs left), qfac -1 (mirrored).
    quatern = (0.0, 0.0, math.sqrt(0.5), 1.0, 2.0, 3.0)
    path = os.path.join(scratch, "qform.nii")
    write_nifti(path, dims, (1.5, 1.0, 1.25), marker, quatern=quatern, qfac=-1.0)
    qaxes = quaternion_axes(0.0, 0.0, math.sqrt(0.5), (1.5, 1.0, 1.25), -1.0)
    out.append(("NIfTI qform, qfac -1", path, dims, qaxes, marker))
    return out


def main():
    sw_render, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    failures = []
    all_cases = cases(scratch)
    for index, (name, path, dims, ras_axes, marker) in enumerate(all_cases):
        expected = expected_pixel(dims, ras_axes, marker)
        # The header's mirror image (x negated in the room) and the voxel-axes placement are
        # what a flipped or ignored orientation would give: the oracle must tell them apart.
        mirror = expected_pixel(dims, ras_axes, marker, numpy.diag([-1.0, 1.0, 1.0]) @ WORLD_FROM_RAS)
        voxel = voxel_axes_pixel(dims, ras_axes, marker)
        for other, what in ((mirror, "mirror image"), (voxel, "voxel-axes placement")):
            if numpy.linalg.norm(other - expected) < 4.0:
                failures.append(f"{name}: the {what} is too close to the expected pixel to tell")
        for renderer in ("shearwarp", "raycast"):
            out = os.path.join(scratch, f"header{index}_{renderer}")
            actual, error = render(sw_render, path, out, "header", renderer)
            if error or actual is None:
                failures.append(f"{name}, {renderer}: sw-render failed or drew nothing: {error}")
                continue
            miss = numpy.linalg.norm(actual - expected)
            print(f"{name}, {renderer}: marker at pixel {actual.round(2)}, header says "
                  f"{expected.round(2)} (off by {miss:.2f} px)")
            if miss > 1.0:
                failures.append(f"{name}, {renderer}: marker at {actual}, expected {expected}")
    # --orientation voxel keeps the contract's placement (the default).
    name, path, dims, ras_axes, marker = all_cases[3]
    actual, error = render(sw_render, path, os.path.join(scratch, "voxel"), "voxel", "shearwarp")
    expected = voxel_axes_pixel(dims, ras_axes, marker)
    if error or actual is None or numpy.linalg.norm(actual - expected) > 1.0:
        failures.append(f"{name} with --orientation voxel: marker at {actual}, expected "
                        f"{expected} {error or ''}")
    for failure in failures:
        print("FAIL:", failure)
    print(f"{2 * len(all_cases) + 1} renders, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
