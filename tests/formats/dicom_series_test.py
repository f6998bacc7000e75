#!/usr/bin/python3
"""DICOM series read by shearwall (docs/dicom.md), checked against what pydicom wrote.

Each case writes a series with pydicom (Debian python3-pydicom, an independent DICOM writer),
from a numpy array and a geometry chosen here, then runs `sw-volume convert` (the series to
NRRD) or `sw-volume info --json` and compares: every sample (slices in the order of their
positions along the normal, rescale applied), the spacing (from Pixel Spacing and the
positions), the window. The oracle is the numpy array and the geometry, never shearwall's own
output. The files are named and numbered so that neither file name nor Instance Number gives
the position order. Bad series must fail with one line on stderr naming the problem.
Exit 77 (ctest's skip) where pydicom or numpy is absent.

usage: dicom_series_test.py SW_VOLUME SCRATCH_DIR
"""
import json
import math
import os
import random
import shutil
import subprocess
import sys

try:
    import numpy
    import pydicom
    from pydicom.dataset import FileDataset, FileMetaDataset
    from pydicom.uid import (CTImageStorage, ExplicitVRLittleEndian, ImplicitVRLittleEndian,
                             RLELossless, generate_uid)
except ImportError as error:
    print(f"SKIP: pydicom or numpy (Debian python3-pydicom, python3-numpy) is absent: {error}")
    sys.exit(77)

# MPEG2 Main Profile: a transfer syntax GDCM 3.0 knows but has no decoder for.
MPEG2_MAIN_PROFILE = "1.2.840.10008.1.2.4.100"


def ds_text(value):
    """A DS (decimal string) of at most 16 characters; the oracle uses the value it parses
    back to, so the file's rounding is the oracle's."""
    return f"{value:.9g}"


def unit(v):
    v = numpy.asarray(v, dtype=float)
    return v / numpy.linalg.norm(v)


class Geometry:
    """Row and column directions, origin, pixel spacing (x, y) and slice offsets along the
    normal (mm). Values are rounded as the DS strings written carry them."""

    def __init__(self, row, column, origin, spacing_xy, offsets):
        self.row = [float(ds_text(c)) for c in unit(row)]
        self.column = [float(ds_text(c)) for c in unit(column)]
        self.normal = unit(numpy.cross(self.row, self.column))
        self.origin = numpy.asarray(origin, dtype=float)
        self.spacing_xy = spacing_xy
        self.offsets = offsets

    def position(self, k):
        return [float(ds_text(c)) for c in self.origin + self.offsets[k] * self.normal]


AXIAL = dict(row=(1, 0, 0), column=(0, 1, 0))
# Gantry-free oblique: rotated about two axes, slices still stacked along their normal.
OBLIQUE = dict(row=(0.9, 0.3, -0.3162), column=(-0.25, 0.95, 0.1876))


def orthonormal_oblique():
    row = unit(OBLIQUE["row"])
    column = unit(numpy.asarray(OBLIQUE["column"]) - numpy.dot(OBLIQUE["column"], row) * row)
    return dict(row=row, column=column)


def write_slice(path, geometry, k, pixels, uid, meta):
    file_meta = FileMetaDataset()
    file_meta.MediaStorageSOPClassUID = CTImageStorage
    file_meta.MediaStorageSOPInstanceUID = generate_uid()
    file_meta.TransferSyntaxUID = meta.get("syntax", ExplicitVRLittleEndian)
    ds = FileDataset(path, {}, file_meta=file_meta, preamble=b"\0" * 128)
    ds.is_little_endian = True
    ds.is_implicit_VR = file_meta.TransferSyntaxUID == ImplicitVRLittleEndian
    ds.SOPClassUID = CTImageStorage
    ds.SOPInstanceUID = file_meta.MediaStorageSOPInstanceUID
    ds.StudyInstanceUID = meta["study"]
    ds.SeriesInstanceUID = uid
    ds.Modality = "CT"
    # Instance numbers run against the position order, so sorting by them would reverse it.
    ds.InstanceNumber = 1000 - k
    ds.ImagePositionPatient = [ds_text(c) for c in geometry.position(k)]
    ds.ImageOrientationPatient = [ds_text(c) for c in geometry.row + geometry.column]
    # Pixel Spacing is (between rows, between columns): y first.
    ds.PixelSpacing = [ds_text(geometry.spacing_xy[1]), ds_text(geometry.spacing_xy[0])]
    ds.Rows, ds.Columns = pixels.shape
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    bits = pixels.dtype.itemsize * 8
    stored = meta.get("bits_stored", bits)
    ds.BitsAllocated, ds.BitsStored, ds.HighBit = bits, stored, stored - 1
    ds.PixelRepresentation = 1 if numpy.issubdtype(pixels.dtype, numpy.signedinteger) else 0
    if "slope" in meta:
        ds.RescaleSlope = ds_text(meta["slope"][k])
        ds.RescaleIntercept = ds_text(meta["intercept"][k])
    if "window" in meta:
        ds.WindowCenter, ds.WindowWidth = [ds_text(v) for v in meta["window"]]
    if file_meta.TransferSyntaxUID == RLELossless:
        # pydicom compresses a dataset that is uncompressed first.
        file_meta.TransferSyntaxUID = ExplicitVRLittleEndian
        ds.PixelData = pixels.astype(pixels.dtype.newbyteorder("<")).tobytes()
        ds.compress(RLELossless, encoding_plugin="pydicom")
    elif file_meta.TransferSyntaxUID == MPEG2_MAIN_PROFILE:
        ds.PixelData = pydicom.encaps.encapsulate([b"\0\0\1\xb3" + b"\0" * 60])
        ds["PixelData"].VR = "OB"
    else:
        ds.PixelData = pixels.astype(pixels.dtype.newbyteorder("<")).tobytes()
    ds.save_as(path, write_like_original=False)


def write_series(folder, geometry, volume, uid=None, meta=None, prefix="IM"):
    """volume is (nz, ny, nx), slice k at offset k; written in a shuffled file order under
    random names. Returns the series UID."""
    meta = dict(meta or {})
    meta.setdefault("study", generate_uid())
    uid = uid or generate_uid()
    os.makedirs(folder, exist_ok=True)
    order = list(range(volume.shape[0]))
    random.Random(len(os.listdir(folder)) + volume.shape[0]).shuffle(order)
    for listed, k in enumerate(order):
        name = f"{prefix}{random.Random(k * 7919 + listed).randrange(10**6):06d}_{listed}"
        write_slice(os.path.join(folder, name), geometry, k, volume[k], uid, meta)
    return uid


def run(sw_volume, *args):
    return subprocess.run([sw_volume, *args], capture_output=True, text=True, timeout=60)


def read_nrrd(path):
    """Header fields and samples of the attached raw NRRD sw-volume writes."""
    with open(path, "rb") as f:
        data = f.read()
    header, _, payload = data.partition(b"\n\n")
    fields = {}
    for line in header.decode("ascii").splitlines()[1:]:
        if line.startswith("#") or ":" not in line:
            continue
        key, value = line.split(":", 1)
        fields[key.strip()] = value.strip()
    sizes = [int(v) for v in fields["sizes"].split()]
    dtype = {"uint8": "u1", "uint16": "u2", "float": "f4"}[fields["type"]]
    order = ">" if fields.get("endian") == "big" else "<"
    samples = numpy.frombuffer(payload, dtype=order + dtype).reshape(sizes[::-1])
    if "spacings" in fields:
        spacing = [float(v) for v in fields["spacings"].split()]
    else:
        vectors = fields["space directions"].replace("(", " ").replace(")", " ").split()
        numbers = [float(v) for v in " ".join(vectors).replace(",", " ").split()]
        spacing = [math.dist(numbers[3 * a:3 * a + 3], (0, 0, 0)) for a in range(3)]
    return samples, spacing


class Checks:
    def __init__(self, sw_volume, scratch):
        self.sw_volume, self.scratch, self.failures, self.count = sw_volume, scratch, [], 0

    def folder(self, name):
        path = os.path.join(self.scratch, name)
        shutil.rmtree(path, ignore_errors=True)
        return path

    def expect(self, condition, what):
        self.count += 1
        if not condition:
            self.failures.append(what)
        return condition

    def converted(self, name, source):
        target = os.path.join(self.scratch, name + ".nrrd")
        result = run(self.sw_volume, "convert", source, target)
        if not self.expect(result.returncode == 0, f"{name}: convert failed: {result.stderr}"):
            return None, None
        return read_nrrd(target)

    def loads_as(self, name, source, expected, spacing):
        samples, read_spacing = self.converted(name, source)
        if samples is None:
            return
        self.expect(samples.dtype == expected.dtype,
                    f"{name}: type {samples.dtype}, expected {expected.dtype}")
        self.expect(samples.shape == expected.shape and numpy.array_equal(samples, expected),
                    f"{name}: samples differ from what pydicom wrote")
        # The z spacing is the mean gap between positions rounded to 9 digits: 1e-6 relative.
        self.expect(numpy.allclose(read_spacing, spacing, rtol=1e-6, atol=0),
                    f"{name}: spacing {read_spacing}, expected {spacing}")

    def fails_with(self, name, source, phrase):
        result = run(self.sw_volume, "info", source)
        lines = result.stderr.strip().splitlines()
        self.expect(result.returncode == 1 and len(lines) == 1 and phrase in lines[0]
                    and lines[0].startswith("sw-volume: "),
                    f"{name}: expected one error line with '{phrase}', got rc "
                    f"{result.returncode}: {result.stderr!r}")
        return lines[0] if lines else ""


def random_volume(seed, shape, dtype, low, high):
    return numpy.random.default_rng(seed).integers(low, high, size=shape, endpoint=True).astype(dtype)


def check_oblique_rescaled(c):
    # int16 CT, slope 1 and intercept -1024 per slice: float32 stored - 1024, in position order.
    geometry = Geometry(**orthonormal_oblique(), origin=(-81.5, 40.25, 12.75),
                        spacing_xy=(0.7, 0.45), offsets=[1.25 * k for k in range(7)])
    volume = random_volume(1, (7, 10, 12), numpy.int16, -2000, 3000)
    folder = c.folder("oblique")
    write_series(folder, geometry, volume,
                 meta=dict(slope=[1.0] * 7, intercept=[-1024.0] * 7, window=(40, 400)))
    expected = volume.astype(numpy.float32) - numpy.float32(1024)
    c.loads_as("oblique", folder, expected, [0.7, 0.45, 1.25])
    # One file of it reads the same series.
    c.loads_as("oblique-one-file", os.path.join(folder, sorted(os.listdir(folder))[3]), expected,
               [0.7, 0.45, 1.25])
    info = run(c.sw_volume, "info", folder, "--json")
    if c.expect(info.returncode == 0, f"oblique info failed: {info.stderr}"):
        report = json.loads(info.stdout)
        c.expect(report["format"] == "dicom", f"oblique: format {report['format']}")
        c.expect(report.get("window", {}).get("center") == 40 and
                 report["window"].get("width") == 400, f"oblique: window {report.get('window')}")
        # The window in v: float32 normalises by the samples' min and max (the contract).
        low, high = float(expected.min()), float(expected.max())
        v = [min(1.0, max(0.0, (value - low) / (high - low))) for value in (40 - 200, 40 + 200)]
        c.expect(numpy.allclose(report.get("window", {}).get("v", [-1, -1]), v, atol=1e-9),
                 f"oblique: window v {report.get('window')}, expected {v}")
        c.expect(report["orientation"].startswith("DICOM patient space"),
                 f"oblique: orientation {report['orientation']}")


def check_per_slice_rescale(c):
    # uint16 with a slope and intercept of its own per slice (as PET series have).
    geometry = Geometry(**AXIAL, origin=(0, 0, -30), spacing_xy=(1.5, 1.5),
                        offsets=[-2.5 * k for k in range(5)])
    volume = random_volume(2, (5, 6, 9), numpy.uint16, 0, 65535)
    slopes = [0.5, 0.25, 2.0, 1.0, 0.125]
    intercepts = [10.0, -3.0, 0.0, 7.5, 100.0]
    folder = c.folder("rescale")
    write_series(folder, geometry, volume, meta=dict(slope=slopes, intercept=intercepts))
    expected = numpy.stack([(numpy.float64(slopes[k]) * volume[k] + intercepts[k]).astype(numpy.float32)
                            for k in range(5)])
    # Offsets run down the normal: the last written slice is the first along it.
    c.loads_as("rescale", folder, expected[::-1], [1.5, 1.5, 2.5])


def check_plain_types(c):
    # No rescale: uint16 stays uint16; int16 converts to float32 (as every reader converts it).
    geometry = Geometry(**AXIAL, origin=(5, 5, 5), spacing_xy=(0.8, 0.9), offsets=[0, 3, 6, 9])
    unsigned = random_volume(3, (4, 5, 6), numpy.uint16, 0, 65535)
    folder = c.folder("uint16")
    write_series(folder, geometry, unsigned)
    c.loads_as("uint16", folder, unsigned, [0.8, 0.9, 3.0])
    signed = random_volume(4, (4, 5, 6), numpy.int16, -32768, 32767)
    folder = c.folder("int16")
    write_series(folder, geometry, signed, meta=dict(syntax=ImplicitVRLittleEndian))
    c.loads_as("int16-implicit", folder, signed.astype(numpy.float32), [0.8, 0.9, 3.0])
    # 12 of 16 bits used (most CT): the values are the 16-bit ones, sign-extended by the writer.
    twelve = random_volume(8, (4, 5, 6), numpy.int16, -2048, 2047)
    folder = c.folder("int16-12bit")
    write_series(folder, geometry, twelve, meta=dict(bits_stored=12))
    c.loads_as("int16-12bit", folder, twelve.astype(numpy.float32), [0.8, 0.9, 3.0])


def check_compressed(c):
    # RLE Lossless, decoded by GDCM's RLE codec.
    geometry = Geometry(**AXIAL, origin=(0, 0, 0), spacing_xy=(1, 1), offsets=[0, 2, 4])
    volume = random_volume(5, (3, 8, 7), numpy.uint16, 0, 4095)
    folder = c.folder("rle")
    write_series(folder, geometry, volume, meta=dict(syntax=RLELossless))
    c.loads_as("rle", folder, volume, [1.0, 1.0, 2.0])


def check_errors(c):
    shape = (5, 4, 4)
    volume = random_volume(6, shape, numpy.uint16, 0, 1000)
    cases = [
        ("uneven", [0, 1, 2, 3.5, 4.5], "uneven slice spacing"),
        ("missing", [0, 1, 2, 4, 5], "missing slice: 1 slice(s) missing"),
    ]
    for name, offsets, phrase in cases:
        folder = c.folder(name)
        write_series(folder, Geometry(**AXIAL, origin=(0, 0, 0), spacing_xy=(1, 1), offsets=offsets),
                     volume)
        c.fails_with(name, folder, phrase)
    geometry = Geometry(**AXIAL, origin=(0, 0, 0), spacing_xy=(1, 1), offsets=[0, 1, 2, 3, 4])
    folder = c.folder("two-series")
    first = write_series(folder, geometry, volume, prefix="A")
    second = write_series(folder, geometry, volume[:3], prefix="B")
    line = c.fails_with("two-series", folder, "2 series in one folder")
    c.expect(first in line and second in line, f"two-series: the UIDs are not named: {line}")
    # One file of one of them picks that series.
    chosen = os.path.join(folder, sorted(n for n in os.listdir(folder) if n.startswith("B"))[0])
    c.loads_as("two-series-one-file", chosen, volume[:3], [1.0, 1.0, 1.0])
    folder = c.folder("mpeg2")
    write_series(folder, geometry, volume[:2], meta=dict(syntax=MPEG2_MAIN_PROFILE))
    c.fails_with("mpeg2", folder, "GDCM cannot decode the transfer syntax")


def check_other_files_skipped(c):
    geometry = Geometry(**AXIAL, origin=(0, 0, 0), spacing_xy=(1, 1), offsets=[0, 1, 2])
    volume = random_volume(7, (3, 4, 5), numpy.uint8, 0, 255)
    folder = c.folder("with-readme")
    write_series(folder, geometry, volume)
    with open(os.path.join(folder, "README.txt"), "w") as f:
        f.write("exported from a PACS\n")
    c.loads_as("with-readme", folder, volume, [1.0, 1.0, 1.0])


# pydicom's own test files (Debian python3-pydicom): one MR slice in seven encodings, written by
# other tools (GDCM, DCMTK, pydicom), and a CT slice with a rescale. The oracle is pydicom's
# decoding of the uncompressed file: the compressed encodings are lossless.
PYDICOM_FILES = os.path.join(os.path.dirname(pydicom.__file__), "data", "test_files")
MR_ENCODINGS = ["MR_small.dcm", "MR_small_implicit.dcm", "MR_small_bigendian.dcm",
                "MR_small_expb.dcm", "MR_small_RLE.dcm", "MR_small_jp2klossless.dcm",
                "MR_small_jpeg_ls_lossless.dcm"]


def alone(c, name):
    """The file copied into a folder of its own (the MR files share one Series Instance UID)."""
    folder = c.folder("real-" + name)
    os.makedirs(folder)
    shutil.copy(os.path.join(PYDICOM_FILES, name), folder)
    return os.path.join(folder, name)


def check_real_files(c):
    if not os.path.isdir(PYDICOM_FILES):
        c.expect(False, f"pydicom's test files are not at {PYDICOM_FILES}")
        return
    reference = pydicom.dcmread(os.path.join(PYDICOM_FILES, "MR_small.dcm"))
    # Signed 16-bit without a rescale: float32 of the stored values; one slice: z is its
    # Slice Thickness (no Spacing Between Slices).
    expected = reference.pixel_array.astype(numpy.float32)[numpy.newaxis]
    spacing = [float(reference.PixelSpacing[1]), float(reference.PixelSpacing[0]),
               float(reference.SliceThickness)]
    for name in MR_ENCODINGS:
        c.loads_as(name, alone(c, name), expected, spacing)
    ct = pydicom.dcmread(os.path.join(PYDICOM_FILES, "CT_small.dcm"))
    rescaled = (float(ct.RescaleSlope) * ct.pixel_array.astype(numpy.float64) +
                float(ct.RescaleIntercept)).astype(numpy.float32)[numpy.newaxis]
    c.loads_as("CT_small.dcm", alone(c, "CT_small.dcm"), rescaled,
               [float(ct.PixelSpacing[1]), float(ct.PixelSpacing[0]),
                float(ct.SpacingBetweenSlices)])
    c.fails_with("MR_truncated.dcm", alone(c, "MR_truncated.dcm"), "truncated pixel data")
    c.fails_with("SC_rgb_small_odd.dcm", alone(c, "SC_rgb_small_odd.dcm"),
                 "Samples per Pixel (0028,0002) is 3")


def main():
    sw_volume, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    c = Checks(sw_volume, scratch)
    for check in (check_oblique_rescaled, check_per_slice_rescale, check_plain_types,
                  check_compressed, check_errors, check_other_files_skipped, check_real_files):
        check(c)
    for failure in c.failures:
        print("FAIL:", failure)
    print(f"{c.count - len(c.failures)} of {c.count} DICOM checks passed")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
