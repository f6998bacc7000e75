#!/usr/bin/python3
"""A DICOM series renders like its NIfTI-1 equivalent (issue 14, "done means").

The same int16 array is written twice by independent writers: as an oblique DICOM series with
a rescale (pydicom, dicom_series_test.py's writer: shuffled files, reversed Instance Numbers)
and as NIfTI-1 (nibabel) with the same spacing. `sw-render` draws both, with shear-warp and with
the reference ray caster. The DICOM series loads as float32 x - 1024 and the NIfTI file as
float32 x; the contract normalises float32 by min and max, so both give the same v exactly
(integers below 2^24). What may differ is the z spacing: shearwall takes it from the positions,
which DICOM stores as decimal strings of 9 digits here, so it is 1.25 within 2e-9 relative,
which moves sample positions by less than 1e-8 of the volume and a pixel by far less than the
tolerance of 1e-5 used. `--tf window` must equal the ramp over the header's window computed
here from the samples (docs/dicom.md, "Window"), exactly. Exit 77 (ctest's skip) where pydicom, numpy or nibabel is absent.

usage: dicom_renders_like_nifti.py SW_RENDER SCRATCH_DIR
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
try:
    import nibabel
    import numpy
    import dicom_series_test as dicom
except ImportError as error:
    print(f"SKIP: pydicom, numpy or nibabel (Debian python3-pydicom, python3-numpy, "
          f"python3-nibabel) is absent: {error}")
    sys.exit(77)

TOLERANCE = 1e-5


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        width, height = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        data = numpy.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if kind == b"PF" else 1
    return data.reshape(height, width, channels)


TF = "0:0:0:0:0,0.3:0:0:0:0,0.6:1:0.8:0.6:0.3,1:1:1:1:0.8"
WINDOW = (300, 1200)  # center, width, in rescaled units


def run_render(sw_render, volume, renderer, out, tf):
    command = [sw_render, "--volume", volume, "--renderer", renderer, "--size", "48x40",
               "--eye", "0.4,0.7,2.2", "--tf", tf, "--out", out + ".png", "--out-float",
               out + ".pfm"]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def render(sw_render, volume, renderer, out, tf=TF):
    result = run_render(sw_render, volume, renderer, out, tf)
    if result.returncode != 0:
        raise RuntimeError(f"sw-render {volume} failed: {result.stderr.strip()}")
    return read_pfm(out + ".pfm")


def window_ramp(volume):
    """docs/dicom.md, "Window": the ramp over the window's v range, ends rounded to 6 digits."""
    low, high = float(volume.min()) - 1024, float(volume.max()) - 1024
    ends = [min(1.0, max(0.0, (WINDOW[0] + side * WINDOW[1] / 2 - low) / (high - low)))
            for side in (-1, 1)]
    text = [str(int(v)) if v in (0.0, 1.0) else repr(round(v * 1e6) / 1e6) for v in ends]
    return f"{text[0]}:0:0:0:0,{text[1]}:1:1:1:1"


def check_window(sw_render, scratch, folder, nifti, volume, failures):
    """--tf window is the ramp over the header's window; a header without one is an error."""
    by_word = render(sw_render, folder, "shearwarp", os.path.join(scratch, "window-word"),
                     "window")
    by_text = render(sw_render, folder, "shearwarp", os.path.join(scratch, "window-text"),
                     window_ramp(volume))
    if not numpy.array_equal(by_word, by_text):
        failures.append(f"--tf window differs from --tf {window_ramp(volume)}")
    refused = run_render(sw_render, nifti, "shearwarp", os.path.join(scratch, "refused"),
                         "window")
    lines = refused.stderr.strip().splitlines()
    if refused.returncode != 1 or len(lines) != 1 or "gives no display window" not in lines[0]:
        failures.append(f"--tf window on NIfTI: rc {refused.returncode}, {refused.stderr!r}")


def main():
    sw_render, scratch = sys.argv[1], sys.argv[2]
    os.makedirs(scratch, exist_ok=True)
    geometry = dicom.Geometry(**dicom.orthonormal_oblique(), origin=(-81.5, 40.25, 12.75),
                              spacing_xy=(0.7, 0.45), offsets=[1.25 * k for k in range(14)])
    # A smooth blob, so that the picture has structure at every depth.
    z, y, x = numpy.mgrid[0:14, 0:20, 0:24]
    blob = 3000 * numpy.exp(-((x - 11) ** 2 / 40 + (y - 9) ** 2 / 25 + (z - 7) ** 2 / 12)) - 1000
    volume = blob.round().astype(numpy.int16)
    folder = os.path.join(scratch, "series")
    if os.path.isdir(folder):
        for name in os.listdir(folder):
            os.remove(os.path.join(folder, name))
    dicom.write_series(folder, geometry, volume,
                       meta=dict(slope=[1.0] * 14, intercept=[-1024.0] * 14, window=WINDOW))
    nifti = os.path.join(scratch, "same.nii")
    image = nibabel.Nifti1Image(volume.transpose(2, 1, 0), numpy.diag([0.7, 0.45, 1.25, 1.0]))
    image.set_data_dtype(numpy.int16)
    nibabel.save(image, nifti)
    failures = []
    for renderer in ("shearwarp", "raycast"):
        a = render(sw_render, folder, renderer, os.path.join(scratch, f"dicom-{renderer}"))
        b = render(sw_render, nifti, renderer, os.path.join(scratch, f"nifti-{renderer}"))
        difference = float(numpy.max(numpy.abs(a - b)))
        if not (numpy.max(a) > 0.05):
            failures.append(f"{renderer}: the picture is empty (max {numpy.max(a)})")
        if difference > TOLERANCE:
            failures.append(f"{renderer}: DICOM and NIfTI pictures differ by {difference}")
        print(f"{renderer}: largest difference {difference:.3g} (tolerance {TOLERANCE})")
    check_window(sw_render, scratch, folder, nifti, volume, failures)
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
