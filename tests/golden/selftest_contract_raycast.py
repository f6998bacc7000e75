#!/usr/bin/python3
"""Self-test of contract_raycast.py against analytic answers (before it judges anything).

Oracles, all derived from docs/rendering-contract.md by hand, none from another renderer:
- Fog box: a constant volume (every sample 128, constant TF alpha a) seen along an axis by a
  parallel camera. Every ray crosses the domain (the box spanned by voxel centres) along its
  full length chord = (n - 1) * s / m on that axis, so the pixel alpha is exactly
  1 - (1 - a)^(chord / d0), d0 = min(s) / m, and the colour is c * alpha + (1 - alpha) * bg.
  Counts and spacings are different on every axis so that a wrong m, d0 or chord shows.
- The eye at the centre of the box looking along an axis: the centre ray (odd image size, so
  it lies on the axis) only composites the half chord in front of the eye.
- Rays that miss the domain give exactly the background with alpha 0.
- The same with a parallel camera whose eye plane cuts the box in half.
- Orientation: a volume that is dense only where x > 0 and y > 0, seen from +z with up +y,
  covers the top-right of the image (PNG row 0 at the top, +x to the right); likewise through
  an off-axis screen (LR to the right, UL at the top).
- Readers: the same samples stored as .nrrd (uint8, uint16 = 257 x, float32), .nii,
  .nii.gz and .den give the same image.
- NaN voxels are transparent; a volume of NaN renders as background.
- --near D (docs/rendering-contract.md, "What is excluded": nothing closer than D to the eye
  along the view direction, the screen normal for off-axis cameras) on the fog box: the
  composited length of a ray is what lies between the near plane and the box's far face, so
  alpha is 1 - (1 - a)^(length / d0) with that length, for parallel, perspective and
  off-axis cameras (an off-axis ray at angle theta to the normal crosses a slab of depth L
  over L / cos(theta)); a near plane behind the box leaves the background.

Tolerances: the float64 results are compared to 1e-12, the accumulated rounding of a few
thousand products of numbers near 1 (~1e-15 each) with a wide margin; the 8-bit PNG must be
exactly round(255 * clamp(x, 0, 1)) of the analytic value (never within 1e-9 of a .5 here).
"""

import gzip
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ORACLE = os.path.join(HERE, 'contract_raycast.py')
sys.dont_write_bytecode = True          # leave no __pycache__ in the source tree
sys.path.insert(0, HERE)
from check_agreement import read_png  # noqa: E402

FAILURES = []


def check(cond, what):
    print(('ok    ' if cond else 'FAIL  ') + what)
    if not cond:
        FAILURES.append(what)


def write_nrrd(path, data, spacing, type_name):
    """data is (nz, ny, nx); raw little-endian, attached header."""
    nz, ny, nx = data.shape
    header = (f'NRRD0004\n# selftest volume\ntype: {type_name}\ndimension: 3\n'
              f'sizes: {nx} {ny} {nz}\nspacings: {spacing[0]} {spacing[1]} {spacing[2]}\n'
              f'endian: little\nencoding: raw\n\n')
    with open(path, 'wb') as f:
        f.write(header.encode())
        f.write(data.astype(data.dtype.newbyteorder('<')).tobytes())


def write_nifti(path, data, spacing):
    """uint8 NIfTI-1 single file; gzip when path ends in .gz."""
    nz, ny, nx = data.shape
    hdr = bytearray(352)
    struct.pack_into('<i', hdr, 0, 348)
    struct.pack_into('<8h', hdr, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into('<hh', hdr, 70, 2, 8)
    struct.pack_into('<8f', hdr, 76, 1.0, *spacing, 1.0, 1.0, 1.0, 1.0)
    struct.pack_into('<f', hdr, 108, 352.0)
    struct.pack_into('<f', hdr, 112, 1.0)
    hdr[344:348] = b'n+1\x00'
    payload = bytes(hdr) + data.astype(np.uint8).tobytes()
    opener = gzip.open if path.endswith('.gz') else open
    with opener(path, 'wb') as f:
        f.write(payload)


def write_den(path, data):
    nz, ny, nx = data.shape
    n = (nx, ny, nz)
    mx = tuple(c - 1 for c in n)
    shorts = (1,) + (0, 0, 0) + mx + n + (0, 0, 0) + mx + n + (0, 0, 0) + mx + n + (0,)
    with open(path, 'wb') as f:
        f.write(struct.pack('<29hi', *shorts, nx * ny * nz))
        f.write(data.astype(np.uint8).tobytes())


def render(work, volume, *argv):
    """Runs the oracle's command line; returns (float64 HxWx4, 8-bit PNG HxWx4)."""
    png = os.path.join(work, 'out.png')
    npy = os.path.join(work, 'out.npy')
    for p in (png, npy):
        if os.path.exists(p):
            os.unlink(p)
    cmd = [sys.executable, ORACLE, '--volume', volume, *argv, '--out', png, '--out-npy', npy]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f'oracle failed ({proc.returncode}): {proc.stderr.strip()}\n'
                         f'  command: {" ".join(cmd)}')
    return np.load(npy), read_png(png)


def q8(x):
    return np.floor(255.0 * np.clip(x, 0.0, 1.0) + 0.5)


def test_fog_box(work):
    counts = (8, 6, 5)                      # nx, ny, nz
    spacing = (1.0, 2.0, 3.0)               # E = (8, 12, 15), m = 15, d0 = 1/15
    m = max(c * s for c, s in zip(counts, spacing))
    d0 = min(spacing) / m
    vol = os.path.join(work, 'fog.nrrd')
    write_nrrd(vol, np.full(counts[::-1], 128, np.uint8), spacing, 'uchar')
    a = 0.05
    colour = np.array([0.2, 0.6, 1.0])
    bg = np.array([0.3, 0.1, 0.0])
    tf = f'0:0.2:0.6:1:{a},1:0.2:0.6:1:{a}'
    # Parallel views along +-x, +-y, +-z; H = 0.3 and 9x7 pixels keep every ray inside the
    # smallest cross-section (0.33 x 0.4 world units).
    views = [('x', '2,0,0', '0,1,0', 0), ('-x', '-2,0,0', '0,0,1', 0),
             ('y', '0,2,0', '0,0,1', 1), ('-y', '0,-2,0', '1,0,0', 1),
             ('z', '0,0,2', '0,1,0', 2), ('-z', '0,0,-2', '0,1,0', 2)]
    for name, eye, up, axis in views:
        img, png = render(work, vol, '--tf', tf, '--eye', eye, '--up', up, '--ortho', '0.3',
                          '--size', '9x7', '--background', '0.3,0.1,0')
        chord = (counts[axis] - 1) * spacing[axis] / m
        alpha = 1.0 - (1.0 - a) ** (chord / d0)
        rgb = colour * alpha + (1.0 - alpha) * bg
        check(np.max(np.abs(img[..., 3] - alpha)) < 1e-12,
              f'fog box along {name:2s}: alpha {img[0, 0, 3]:.15f} = 1-(1-a)^(chord/d0) '
              f'= {alpha:.15f}')
        check(np.max(np.abs(img[..., :3] - rgb)) < 1e-12,
              f'fog box along {name:2s}: colour = c*alpha + (1-alpha)*background')
        check(np.array_equal(png[..., 3], np.full(png.shape[:2], q8(alpha)))
              and np.array_equal(png[..., :3], np.broadcast_to(q8(rgb), png[..., :3].shape)),
              f'fog box along {name:2s}: PNG is round(255*clamp(x)) of the analytic value')

    # Eye at the centre looking down -z; the 9x9 image's centre pixel ray is the z axis.
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,0', '--center', '0,0,-1',
                    '--fovy', '20', '--size', '9x9')
    half = 0.5 * (counts[2] - 1) * spacing[2] / m
    alpha = 1.0 - (1.0 - a) ** (half / d0)
    check(abs(img[4, 4, 3] - alpha) < 1e-12,
          f'eye inside: centre ray composites only the half chord in front of the eye '
          f'({img[4, 4, 3]:.15f} vs {alpha:.15f})')

    # A parallel view whose eye plane cuts the box in half: only the half in front counts.
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,0', '--center', '0,0,-1',
                    '--ortho', '0.3', '--size', '5x5')
    check(np.max(np.abs(img[..., 3] - alpha)) < 1e-12,
          'parallel eye plane inside: rays start on the plane through the eye')

    # A wide view from outside: corner rays miss the box and must be the background exactly.
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,2', '--fovy', '60', '--size', '16x16',
                    '--background', '0.3,0.1,0')
    check(np.all(img[0, 0] == np.array([0.3, 0.1, 0.0, 0.0])),
          'rays that miss the domain are the background with alpha 0')


def test_orientation(work):
    n = 8
    data = np.zeros((n, n, n), np.uint8)
    data[:, n // 2:, n // 2:] = 255         # [z, y, x]: x > 0 and y > 0
    vol = os.path.join(work, 'corner.nrrd')
    write_nrrd(vol, data, (1, 1, 1), 'uchar')
    _, png = render(work, vol, '--tf', 'ramp', '--eye', '0,0,2', '--ortho', '1.2',
                    '--size', '16x16')
    tr = png[3, 12, 3]
    bl = png[12, 3, 3]
    tl = png[3, 3, 3]
    br = png[12, 12, 3]
    check(tr == 255 and bl == 0 and tl == 0 and br == 0,
          f'orientation: +x is right and +y is up, PNG row 0 at the top '
          f'(alpha TL {tl} TR {tr} BL {bl} BR {br})')
    # Off-axis: a 0.6 x 0.6 screen at z = 0.6 centred on the z axis, the eye off to the side at
    # (0.5, 0.5, 3). Rays through the screen's upper-right quarter (pixels at the top right)
    # still cross x > 0, y > 0 all the way through the box (they drift by < 0.1 of the 0.44
    # half-width), those through the other quarters never enter the dense octant.
    _, png = render(work, vol, '--tf', 'ramp', '--eye', '0.5,0.5,3',
                    '--screen', '-0.3,-0.3,0.6:0.3,-0.3,0.6:-0.3,0.3,0.6', '--size', '16x16')
    tr, bl, tl, br = png[2, 13, 3], png[13, 2, 3], png[2, 2, 3], png[13, 13, 3]
    check(tr == 255 and bl == 0 and tl == 0 and br == 0,
          f'off-axis orientation: LR is right, UL is up, PNG row 0 at the top '
          f'(alpha TL {tl} TR {tr} BL {bl} BR {br})')


def test_near(work):
    counts = (8, 6, 5)                      # as the fog box: half extents 7/30, 1/3, 2/5
    spacing = (1.0, 2.0, 3.0)
    m = max(c * s for c, s in zip(counts, spacing))
    d0 = min(spacing) / m
    half_z = 0.5 * (counts[2] - 1) * spacing[2] / m
    vol = os.path.join(work, 'fog-near.nrrd')
    write_nrrd(vol, np.full(counts[::-1], 128, np.uint8), spacing, 'uchar')
    a = 0.05
    tf = f'0:0.2:0.6:1:{a},1:0.2:0.6:1:{a}'

    def fog(length):
        return 1.0 - (1.0 - a) ** (length / d0)

    # Parallel from z = 2: depth 2 - z, so --near 2.1 keeps z in [-half_z, -0.1].
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,2', '--ortho', '0.3', '--size', '9x7',
                    '--near', '2.1')
    want = fog(half_z - 0.1)
    check(np.max(np.abs(img[..., 3] - want)) < 1e-12,
          f'--near, parallel: alpha {img[0, 0, 3]:.15f} = fog of the part behind the near '
          f'plane {want:.15f}')
    # Perspective from the centre looking down -z: the centre ray keeps [near, half_z].
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,0', '--center', '0,0,-1',
                    '--fovy', '20', '--size', '9x9', '--near', '0.15')
    want = fog(half_z - 0.15)
    check(abs(img[4, 4, 3] - want) < 1e-12,
          f'--near, perspective: centre ray {img[4, 4, 3]:.15f} vs {want:.15f}')
    # Off-axis, the eye off the screen's axis: a 0.06 m screen at z = 1 seen from
    # (0.05, 0.03, 2); every ray stays inside the box's cross-section down to z = -half_z.
    # --near 2.2 along the normal (-z) keeps z in [-half_z, -0.2], crossed over
    # (half_z - 0.2) / cos(theta) of each ray.
    eye = np.array([0.05, 0.03, 2.0])
    ll, lr, ul = np.array([-0.03, -0.03, 1.0]), np.array([0.03, -0.03, 1.0]), \
        np.array([-0.03, 0.03, 1.0])
    screen = ':'.join(','.join(str(c) for c in p) for p in (ll, lr, ul))
    size = 5
    img, _ = render(work, vol, '--tf', tf, '--eye', ','.join(str(c) for c in eye),
                    '--screen', screen, '--size', f'{size}x{size}', '--near', '2.2')
    worst = 0.0
    for py in range(size):
        for px in range(size):
            target = ll + (px + 0.5) / size * (lr - ll) + (1 - (py + 0.5) / size) * (ul - ll)
            d = target - eye
            cos_theta = -d[2] / np.linalg.norm(d)
            worst = max(worst, abs(img[py, px, 3] - fog((half_z - 0.2) / cos_theta)))
    check(worst < 1e-12, f'--near, off-axis: alpha = fog of (depth behind the near plane) / '
          f'cos(theta) at every pixel (worst {worst:.2g})')
    # A near plane behind the box: nothing is composited.
    img, _ = render(work, vol, '--tf', tf, '--eye', '0,0,2', '--fovy', '10', '--size', '5x5',
                    '--near', '2.5', '--background', '0.3,0.1,0')
    check(np.all(img == np.array([0.3, 0.1, 0.0, 0.0])),
          '--near beyond the box leaves the background with alpha 0')


def test_readers(work):
    rng = np.random.default_rng(7)
    data = rng.integers(0, 256, (6, 7, 9)).astype(np.uint8)   # nz, ny, nx
    data[0, 0, 0] = 0
    data[0, 0, 1] = 255                       # float min/max normalisation = x/255
    argv = ('--tf', '0:0:0:0:0,0.3:1:0.5:0:0.2,1:1:1:1:0.8', '--eye', '1.5,1.1,2.0',
            '--fovy', '40', '--size', '24x20')
    paths = {}
    paths['nrrd uint8'] = os.path.join(work, 'r8.nrrd')
    write_nrrd(paths['nrrd uint8'], data, (1, 1, 1), 'uchar')
    paths['nrrd uint16 (257 x)'] = os.path.join(work, 'r16.nrrd')
    write_nrrd(paths['nrrd uint16 (257 x)'], data.astype(np.uint16) * 257, (1, 1, 1), 'ushort')
    paths['nrrd float32'] = os.path.join(work, 'rf.nrrd')
    write_nrrd(paths['nrrd float32'], data.astype(np.float32), (1, 1, 1), 'float')
    paths['nifti .nii'] = os.path.join(work, 'r.nii')
    write_nifti(paths['nifti .nii'], data, (1, 1, 1))
    paths['nifti .nii.gz'] = os.path.join(work, 'r.nii.gz')
    write_nifti(paths['nifti .nii.gz'], data, (1, 1, 1))
    paths['volpack .den'] = os.path.join(work, 'r.den')
    write_den(paths['volpack .den'], data)
    ref, _ = render(work, paths['nrrd uint8'], *argv)
    check(ref[..., 3].max() > 0.3, 'readers: the reference image is not empty')
    for name, path in paths.items():
        img, _ = render(work, path, *argv)
        check(np.max(np.abs(img - ref)) < 1e-12, f'readers: {name} gives the nrrd uint8 image')


def test_nan(work):
    data = np.full((4, 5, 6), np.nan, np.float32)
    vol = os.path.join(work, 'nan.nrrd')
    write_nrrd(vol, data, (1, 1, 1), 'float')
    img, _ = render(work, vol, '--tf', '0:1:1:1:1,1:1:1:1:1', '--size', '8x8',
                    '--background', '0,0.5,0')
    check(np.all(img == np.array([0, 0.5, 0, 0])), 'NaN voxels are transparent')


def test_errors(work):
    out = os.path.join(work, 'never.png')
    proc = subprocess.run([sys.executable, ORACLE, '--volume', os.path.join(work, 'nope.nrrd'),
                           '--out', out], capture_output=True, text=True)
    lines = proc.stderr.strip().splitlines()
    check(proc.returncode != 0 and len(lines) == 1 and 'nope.nrrd' in lines[0]
          and not os.path.exists(out),
          'a missing volume: one stderr line naming it, non-zero exit, no output file')


def main():
    with tempfile.TemporaryDirectory(prefix='contract_raycast_selftest_') as work:
        test_fog_box(work)
        test_orientation(work)
        test_near(work)
        test_readers(work)
        test_nan(work)
        test_errors(work)
    if FAILURES:
        print(f'{len(FAILURES)} check(s) failed', file=sys.stderr)
        return 1
    print('all checks passed')
    return 0


if __name__ == '__main__':
    sys.exit(main())
