#!/usr/bin/python3
"""`sw-volume convert` output read back by VTK's vtkNrrdReader (an independent NRRD reader):
every sample and the spacing must equal the input's. The inputs are MetaImage files this
script writes itself with numpy (its own header text, its own byte order), so the oracle is
the numpy array, not shearwall's reader. Exit 77 (ctest's skip) where python3-vtk9 is absent.

usage: vtk_reads_converted_nrrd.py SW_VOLUME SCRATCH_DIR
"""
import os
import subprocess
import sys

try:
    import numpy
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkNrrdReader
except ImportError as error:
    print(f"SKIP: VTK's Python bindings (Debian python3-vtk9) are not installed: {error}")
    sys.exit(77)

# MetaImage element type, numpy type of the file, numpy type shearwall loads (signed and wider
# integers convert to float32).
CASES = [
    ("MET_UCHAR", numpy.uint8, numpy.uint8),
    ("MET_USHORT", numpy.uint16, numpy.uint16),
    ("MET_FLOAT", numpy.float32, numpy.float32),
    ("MET_SHORT", numpy.int16, numpy.float32),
]


def write_metaimage(path, array, element_type, big_endian, spacing):
    nz, ny, nx = array.shape
    header = (
        "ObjectType = Image\nNDims = 3\n"
        f"DimSize = {nx} {ny} {nz}\nElementSpacing = {spacing[0]} {spacing[1]} {spacing[2]}\n"
        f"ElementByteOrderMSB = {'True' if big_endian else 'False'}\n"
        f"ElementType = {element_type}\nElementDataFile = LOCAL\n"
    )
    data = array.astype(array.dtype.newbyteorder(">" if big_endian else "<")).tobytes()
    with open(path, "wb") as out:
        out.write(header.encode("ascii") + data)


def check(sw_volume, scratch, index, case, encoding, big_endian):
    element_type, stored, loaded = case
    rng = numpy.random.default_rng(index)
    # z, y, x: x fastest in the file, and longer than 9, which VTK would take for the
    # components of a vector per voxel (its reader guesses so from the first size alone).
    shape = (5, 6, 11)
    if numpy.issubdtype(stored, numpy.integer):
        info = numpy.iinfo(stored)
        array = rng.integers(info.min, info.max, size=shape, endpoint=True).astype(stored)
    else:
        array = (rng.standard_normal(shape) * 100).astype(stored)
    spacing = (0.5, 1.25, 2.0)
    source = os.path.join(scratch, f"in{index}.mha")
    target = os.path.join(scratch, f"out{index}.nrrd")
    write_metaimage(source, array, element_type, big_endian, spacing)
    run = subprocess.run([sw_volume, "convert", source, target, "--encoding", encoding],
                         capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        return f"{element_type} {encoding}: sw-volume failed: {run.stderr.strip()}"
    reader = vtkNrrdReader()
    reader.SetFileName(target)
    reader.Update()
    image = reader.GetOutput()
    dims = image.GetDimensions()
    if dims != (11, 6, 5):
        return f"{element_type} {encoding}: VTK reads dimensions {dims}, expected (11, 6, 5)"
    if tuple(image.GetSpacing()) != spacing:
        return f"{element_type} {encoding}: VTK reads spacing {image.GetSpacing()}"
    samples = vtk_to_numpy(image.GetPointData().GetScalars())
    expected = array.astype(loaded).reshape(-1)
    if samples.dtype != expected.dtype or not numpy.array_equal(samples, expected):
        return f"{element_type} {encoding}: samples differ ({samples.dtype} vs {expected.dtype})"
    return None


def check_oriented(sw_volume, scratch):
    """A MetaImage with an LPS TransformMatrix and Offset (ITK's convention): the NRRD that
    convert writes has `space: right-anterior-superior`, space directions that are the matrix's
    axes times the spacing with x and y negated, and the offset so negated as its origin
    (worked out here with numpy); VTK reads its spacing as the lengths of those directions."""
    array = numpy.arange(5 * 6 * 11, dtype=numpy.uint8).reshape(5, 6, 11)
    spacing = (0.5, 1.25, 2.0)
    # Axis 0 runs along LPS y (posterior), axis 1 along LPS -x (right), axis 2 along S.
    directions = numpy.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    offset = numpy.array([10.0, -20.0, 30.0])
    source = os.path.join(scratch, "oriented.mha")
    target = os.path.join(scratch, "oriented.nrrd")
    with open(source, "wb") as out:
        out.write((
            "ObjectType = Image\nNDims = 3\nDimSize = 11 6 5\n"
            "ElementSpacing = 0.5 1.25 2.0\n"
            "TransformMatrix = " + " ".join(str(v) for v in directions.reshape(-1)) + "\n"
            "Offset = " + " ".join(str(v) for v in offset) + "\n"
            "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n").encode("ascii") +
            array.tobytes())
    run = subprocess.run([sw_volume, "convert", source, target], capture_output=True, text=True,
                         timeout=60)
    if run.returncode != 0:
        return f"oriented: sw-volume failed: {run.stderr.strip()}"
    with open(target, "rb") as f:
        header = f.read().split(b"\n\n", 1)[0].decode("ascii")
    fields = dict(line.split(": ", 1) for line in header.splitlines()[1:] if ": " in line)
    lps_to_ras = numpy.array([-1.0, -1.0, 1.0])
    expected_axes = [directions[a] * spacing[a] * lps_to_ras for a in range(3)]
    written = [numpy.array([float(c) for c in v.strip("()").split(",")])
               for v in fields.get("space directions", "").split()]
    origin = numpy.array([float(c) for c in fields.get("space origin", "(0,0,0)").strip("()").split(",")])
    if fields.get("space") != "right-anterior-superior":
        return f"oriented: space is {fields.get('space')!r}"
    if len(written) != 3 or any(not numpy.array_equal(w, e) for w, e in zip(written, expected_axes)):
        return f"oriented: space directions {fields.get('space directions')!r}, expected {expected_axes}"
    if not numpy.array_equal(origin, offset * lps_to_ras):
        return f"oriented: space origin {fields.get('space origin')!r}"
    reader = vtkNrrdReader()
    reader.SetFileName(target)
    reader.Update()
    image = reader.GetOutput()
    if image.GetDimensions() != (11, 6, 5) or tuple(image.GetSpacing()) != spacing:
        return (f"oriented: VTK reads dimensions {image.GetDimensions()}, spacing "
                f"{image.GetSpacing()}, expected (11, 6, 5), {spacing}")
    samples = vtk_to_numpy(image.GetPointData().GetScalars())
    if not numpy.array_equal(samples, array.reshape(-1)):
        return "oriented: samples differ"
    return None


def main():
    sw_volume, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    failures = []
    index = 0
    for case in CASES:
        for encoding in ("raw", "gzip"):
            for big_endian in (False, True):
                failure = check(sw_volume, scratch, index, case, encoding, big_endian)
                if failure:
                    failures.append(failure)
                index += 1
    failure = check_oriented(sw_volume, scratch)
    if failure:
        failures.append(failure)
    index += 1
    for failure in failures:
        print("FAIL:", failure)
    print(f"{index - len(failures)} of {index} conversions read back exactly by vtkNrrdReader")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
