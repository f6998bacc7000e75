#!/usr/bin/python3
"""Cross-check sw-render --renderer raycast against the independent contract ray caster.

Oracle: contract_raycast.py, a numpy ray caster written from docs/rendering-contract.md alone (it shares no
code with the C++ tree). Both render the same scene with the same sw-render command line; the
two 8-bit PNGs are read back and compared by PSNR on RGB in [0, 1]:
PSNR = 10 log10(1 / MSE), MSE over every pixel and the three colour channels.

Why the threshold is 40 dB, an RMS error of 1% of full scale (2.6 levels): both renderers
integrate the same contract integral. The oracle at its default step (0.1 d0) is within
~100 dB of itself at 0.02 d0 on these scenes, and the oracle at a coarse 1 d0 step still
agrees with it at 47-58 dB per case (8-bit rounding of one image alone costs ~59 dB), so an
honest renderer with any sensible step passes with room to spare. Measured on these cases
(oracle against a deliberately broken oracle, 128 px): mirroring the volume's x axis gives
12-26 dB, dropping the opacity correction (alpha per half-voxel sample instead of per d0)
18-30 dB, a 2% spacing error on z 27-37 dB, a half-voxel shift along x 31-50 dB (7 of 10
cases below 40; views along x cannot see it).

Cases cover every camera of the contract on two real volumes: perspective from the front and
from an oblique direction, the eye inside the volume looking outward (nothing behind the eye
may be composited), parallel (--ortho, oblique, over a non-black background) and off-axis
through a tilted screen rectangle that is not centred on the eye (with a non-square image).
Two more: a near plane (--near) that cuts the head in half, so the inside shows, and a
float32 volume with anisotropic spacing and values in [-2, 7] (the contract's (x - min) /
(max - min) normalisation, and spacing from a NRRD header), written by this script.
Measured at 128 px: 78.4 and 90.3 dB; the controls fall far below 40: the near case against
the oracle without --near 23.1 dB, the float volume rendered with spacing 1, 1, 1 29.7 dB.

Exit status: 0 when every case reaches --min-psnr; 1 when a case falls short or a renderer
fails or writes nothing, or when an input volume is not installed (tools/install-deps.sh
installs them: a missing data set is a failure, never a silent skip).
"""

import argparse
import math
import os
import shlex
import struct
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ORACLE = os.path.join(HERE, 'contract_raycast.py')

BRAINSMALL = '/usr/share/doc/libvolpack1-dev/examples/brainsmall.den'
CH2 = '/usr/share/mricron/templates/ch2.nii.gz'

# Semi-transparent TFs that show skin, bone and brain structure (brainsmall's scalars sit
# mostly below 0.4, ch2's spread up to 1).
TF_BRAINSMALL = '0:0:0:0:0,0.1:0:0:0:0,0.2:0.9:0.5:0.4:0.01,0.4:1:0.9:0.8:0.15,1:1:1:1:0.6'
TF_CH2 = '0:0:0:0:0,0.2:0:0:0:0,0.5:1:0.8:0.6:0.1,1:1:1:1:0.6'
# From inside ch2 the tissue around the eye saturates TF_CH2; this one keeps only the brighter
# tissue so that sulci and ventricles show.
TF_CH2_INSIDE = '0:0:0:0:0,0.5:0:0:0:0,0.6:1:0.7:0.5:0.05,1:1:1:1:0.5'


def _fmt(v):
    return ','.join(f'{x:.6f}'.rstrip('0').rstrip('.') if x != 0 else '0' for x in v)


def screen_arg(center, right, up, width, height):
    """LL:LR:UL of a width x height rectangle centred at center with unit axes right, up."""
    c, r, u = (np.asarray(x, dtype=np.float64) for x in (center, right, up))
    r = r / np.linalg.norm(r)
    u = u / np.linalg.norm(u)
    ll = c - 0.5 * width * r - 0.5 * height * u
    lr = ll + width * r
    ul = ll + height * u
    return ':'.join(_fmt(p) for p in (ll, lr, ul))


def _rot(axis_vec, towards, deg):
    """axis_vec turned by deg towards the (perpendicular) vector towards."""
    a = np.radians(deg)
    return np.cos(a) * np.asarray(axis_vec, float) + np.sin(a) * np.asarray(towards, float)


def write_float_volume(path):
    """A float32 NRRD, 40 x 34 x 28 samples with spacing 1, 1.25, 1.5 (E = 40 x 42.5 x 42):
    two Gaussian blobs and a ramp over a constant -2, so that min and max (-2 and ~7) are not
    0 and 1 and a renderer that skips the normalisation, or reads the spacing wrongly, shows."""
    nx, ny, nz = 40, 34, 28
    z, y, x = np.meshgrid(np.linspace(-1, 1, nz), np.linspace(-1, 1, ny), np.linspace(-1, 1, nx),
                          indexing='ij')
    v = (-2.0 + 6.0 * np.exp(-((x - 0.3) ** 2 + y ** 2 + (z + 0.2) ** 2) / 0.15)
         + 4.0 * np.exp(-((x + 0.4) ** 2 + (y - 0.35) ** 2 + (z - 0.3) ** 2) / 0.05)
         + 1.5 * (x + 1.0) / 2.0 * (np.abs(y) < 0.8))
    header = (f'NRRD0004\n# check_agreement float32 volume\ntype: float\ndimension: 3\n'
              f'sizes: {nx} {ny} {nz}\nspacings: 1 1.25 1.5\nendian: little\n'
              f'encoding: raw\n\n')
    with open(path, 'wb') as f:
        f.write(header.encode())
        f.write(v.astype('<f4').tobytes())


def cases(size, float_volume):
    """(name, volume, argv) for every case; argv is shared by both renderers."""
    wh = f'{size}x{size}'
    # Off-axis images are 5:4 to match their 1.0 x 0.8 screens (square pixels), and the
    # screens are tilted and offset so that the eye is not on the screen's axis.
    off_h = max(4, size - size % 4)
    off_wh = f'{off_h * 5 // 4}x{off_h}'
    out = []
    # brainsmall: x runs face (-x) to back, -y is the top of the head.
    b = ('--volume', BRAINSMALL, '--tf', TF_BRAINSMALL)
    out += [
        ('brainsmall_persp_front', b + ('--eye', '-2.6,0,0', '--center', '0,0,0',
                                        '--up', '0,-1,0', '--fovy', '20', '--size', wh)),
        ('brainsmall_persp_oblique', b + ('--eye', '-1.5,-1.4,1.6', '--center', '0,0,0',
                                          '--up', '0,-1,0', '--fovy', '30', '--size', wh)),
        ('brainsmall_persp_inside', b + ('--eye', '0.1,0.05,0.1', '--center', '-0.6,0.3,-0.2',
                                         '--up', '0,-1,0', '--fovy', '60', '--size', wh)),
        ('brainsmall_ortho_oblique', b + ('--eye', '-1.2,-1.6,-1.0', '--center', '0,0,0',
                                          '--up', '0,-1,0', '--ortho', '1.2', '--size', wh,
                                          '--background', '0.1,0.2,0.4')),
        ('brainsmall_offaxis', b + ('--eye', '-2.4,-0.25,0.3',
                                    '--screen', screen_arg((-0.9, 0.05, -0.05),
                                                           _rot((0, 0, -1), (1, 0, 0), 15),
                                                           (0, -1, 0), 1.0, 0.8),
                                    '--size', off_wh)),
    ]
    # ch2 (MNI): +x right, +y anterior, +z superior.
    c = ('--volume', CH2, '--tf', TF_CH2)
    out += [
        ('ch2_persp_front', c + ('--eye', '0,2.6,0', '--center', '0,0,0', '--up', '0,0,1',
                                 '--fovy', '28', '--size', wh)),
        ('ch2_persp_oblique', c + ('--eye', '1.7,1.5,1.3', '--center', '0,0,0',
                                   '--up', '0,0,1', '--fovy', '30', '--size', wh)),
        ('ch2_persp_inside', ('--volume', CH2, '--tf', TF_CH2_INSIDE,
                              '--eye', '0.1,0.05,0.1', '--center', '0.6,0.3,0.5',
                              '--up', '0,0,1', '--fovy', '60', '--size', wh)),
        ('ch2_ortho_oblique', c + ('--eye', '-2,0.8,0.6', '--center', '0,0,0',
                                   '--up', '0,0,1', '--ortho', '1.2', '--size', wh,
                                   '--background', '0.1,0.2,0.4')),
        ('ch2_offaxis', c + ('--eye', '0.35,2.3,0.2',
                             '--screen', screen_arg((0.05, 0.8, -0.05),
                                                    _rot((-1, 0, 0), (0, 1, 0), 20),
                                                    (0, 0, 1), 1.0, 0.8),
                             '--size', off_wh)),
    ]
    # The eye 2.6 from the centre, the near plane 2.5 from it: the front half of the head is
    # cut away (the contract's near plane, measured along the view direction).
    out.append(('brainsmall_persp_near', b + ('--eye', '-1.5,-1.4,1.6', '--center', '0,0,0',
                                              '--up', '0,-1,0', '--fovy', '30', '--size', wh,
                                              '--near', '2.5')))
    out.append(('float32_persp_oblique', ('--volume', float_volume, '--tf',
                                          '0:0:0:0:0,0.25:0:0:0:0,0.5:0.2:0.6:1:0.08,'
                                          '0.8:1:0.7:0.3:0.3,1:1:1:1:0.8',
                                          '--eye', '1.6,1.1,1.9', '--center', '0,0,0',
                                          '--fovy', '32', '--size', wh)))
    return out


# ---------------------------------------------------------------------------------------------
# Minimal PNG reader: 8-bit, non-interlaced, grey / grey+alpha / RGB / RGBA, filters 0-4.


class PngError(Exception):
    pass


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_png(path):
    """Returns (H, W, 4) uint8 RGBA (alpha 255 when the file has none), row 0 at the top."""
    with open(path, 'rb') as f:
        data = f.read()
    if not data.startswith(b'\x89PNG\r\n\x1a\n'):
        raise PngError(f'{path}: not a PNG file')
    pos = 8
    header = None
    idat = []
    while pos + 12 <= len(data):
        (length,) = struct.unpack('>I', data[pos:pos + 4])
        tag = data[pos + 4:pos + 8]
        payload = data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack('>I', data[pos + 8 + length:pos + 12 + length])
        if len(payload) != length or zlib.crc32(tag + payload) & 0xffffffff != crc:
            raise PngError(f'{path}: corrupt {tag!r} chunk')
        pos += 12 + length
        if tag == b'IHDR':
            header = struct.unpack('>IIBBBBB', payload)
        elif tag == b'IDAT':
            idat.append(payload)
        elif tag == b'IEND':
            break
    if header is None or not idat:
        raise PngError(f'{path}: no IHDR or IDAT chunk')
    width, height, depth, colour, _comp, _filt, interlace = header
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(colour)
    if depth != 8 or channels is None or interlace != 0:
        raise PngError(f'{path}: only 8-bit non-interlaced grey/RGB(A) PNGs are read '
                       f'(bit depth {depth}, colour type {colour}, interlace {interlace})')
    raw = zlib.decompress(b''.join(idat))
    stride = width * channels
    if len(raw) != height * (stride + 1):
        raise PngError(f'{path}: image data has {len(raw)} bytes, expected '
                       f'{height * (stride + 1)}')
    out = np.zeros((height, stride), dtype=np.uint8)
    prior = np.zeros(stride, dtype=np.uint8)
    bpp = channels
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1)
        if kind == 0:
            cur = line.copy()
        elif kind == 2:
            cur = line + prior
        elif kind == 1:
            cur = (np.cumsum(line.reshape(width, bpp).astype(np.int64), axis=0) % 256)
            cur = cur.astype(np.uint8).reshape(-1)
        elif kind in (3, 4):
            cur = bytearray(line.tobytes())
            up = prior.tolist()
            for i in range(stride):
                left = cur[i - bpp] if i >= bpp else 0
                if kind == 3:
                    cur[i] = (cur[i] + ((left + up[i]) >> 1)) & 0xff
                else:
                    ul = up[i - bpp] if i >= bpp else 0
                    cur[i] = (cur[i] + _paeth(left, up[i], ul)) & 0xff
            cur = np.frombuffer(bytes(cur), np.uint8)
        else:
            raise PngError(f'{path}: row {y} has unknown filter type {kind}')
        out[y] = cur
        prior = out[y]
    pix = out.reshape(height, width, channels)
    rgba = np.full((height, width, 4), 255, dtype=np.uint8)
    if channels in (1, 2):
        rgba[..., :3] = pix[..., :1]
    else:
        rgba[..., :3] = pix[..., :3]
    if channels in (2, 4):
        rgba[..., 3] = pix[..., -1]
    return rgba


def psnr_rgb(a, b):
    """PSNR in dB of the RGB channels of two 8-bit images, values scaled to [0, 1]."""
    diff = (a[..., :3].astype(np.float64) - b[..., :3].astype(np.float64)) / 255.0
    mse = float(np.mean(diff * diff))
    return math.inf if mse == 0 else 10.0 * math.log10(1.0 / mse)


def write_png(path, rgba8):
    sys.dont_write_bytecode = True      # leave no __pycache__ in the source tree
    sys.path.insert(0, HERE)
    from contract_raycast import png_bytes
    with open(path, 'wb') as f:
        f.write(png_bytes(rgba8))


# ---------------------------------------------------------------------------------------------


def run_case(name, argv, args, work_dir):
    """Renders one case with both renderers; returns (psnr, report) or raises RuntimeError."""
    ours = os.path.join(work_dir, f'{name}.contract.png')
    theirs = os.path.join(work_dir, f'{name}.sw-render.png')
    for p in (ours, theirs):
        if os.path.exists(p):
            os.unlink(p)
    oracle_cmd = [args.python, ORACLE, *argv, '--step', str(args.step), '--out', ours]
    sw_cmd = [args.sw_render, *argv, '--renderer', 'raycast', *shlex.split(args.sw_args),
              '--out', theirs]
    t = time.monotonic()
    procs = []
    for cmd in (sw_cmd, oracle_cmd):
        procs.append(subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE))
    results = []
    for proc, cmd in zip(procs, (sw_cmd, oracle_cmd)):
        try:
            out, err = proc.communicate(timeout=args.timeout)
        except subprocess.TimeoutExpired:
            for p in procs:
                p.kill()
            raise RuntimeError(f'{os.path.basename(cmd[0]) if cmd is sw_cmd else "oracle"} '
                               f'took over {args.timeout} s: {shlex.join(cmd)}') from None
        results.append((proc.returncode, out.decode(errors='replace'),
                        err.decode(errors='replace'), time.monotonic() - t))
    for (rc, out, err, _), cmd, path, who in zip(results, (sw_cmd, oracle_cmd),
                                                 (theirs, ours), ('sw-render', 'oracle')):
        last = (err.strip() or out.strip()).splitlines()[-1:] or ['(no output)']
        if rc != 0:
            raise RuntimeError(f'{who} exited with status {rc}: {last[0]}\n  command: '
                               f'{shlex.join(cmd)}')
        if not os.path.isfile(path) or os.path.getsize(path) == 0:
            raise RuntimeError(f'{who} exited 0 but wrote no image {path}\n  command: '
                               f'{shlex.join(cmd)}')
    try:
        a = read_png(ours)
        b = read_png(theirs)
    except PngError as e:
        raise RuntimeError(str(e)) from None
    if a.shape != b.shape:
        raise RuntimeError(f'sw-render image is {b.shape[1]}x{b.shape[0]}, the oracle\'s is '
                           f'{a.shape[1]}x{a.shape[0]}')
    psnr = psnr_rgb(a, b)
    diff = np.abs(a[..., :3].astype(np.int64) - b[..., :3].astype(np.int64))
    bad = int(np.count_nonzero(diff.max(axis=2) > 8))
    report = (f'max|diff| {int(diff.max()):3d}/255, {bad} px > 8 levels, '
              f'sw-render {results[0][3]:.1f} s, oracle {results[1][3]:.1f} s')
    if psnr < args.min_psnr:
        vis = np.full(a.shape, 255, dtype=np.uint8)
        vis[..., :3] = np.clip(diff * 8, 0, 255).astype(np.uint8)
        write_png(os.path.join(work_dir, f'{name}.diff_x8.png'), vis)
    return psnr, report


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--sw-render', required=True, help='path of the sw-render executable')
    p.add_argument('--work-dir', default=None, help='where images go (default: a new tmp dir)')
    p.add_argument('--min-psnr', type=float, default=40.0, help='dB, default 40')
    p.add_argument('--size', type=int, default=128, help='image height (and width), default 128')
    p.add_argument('--step', type=float, default=0.1, help="oracle's step in units of d0")
    p.add_argument('--cases', default='', help='comma list of case names (default: all)')
    p.add_argument('--sw-args', default='', help='extra arguments for sw-render (one string)')
    p.add_argument('--python', default=sys.executable, help='interpreter for the oracle')
    p.add_argument('--timeout', type=float, default=300.0, help='seconds per render')
    args = p.parse_args()

    if not (os.path.isfile(args.sw_render) and os.access(args.sw_render, os.X_OK)):
        print(f'check_agreement: FAIL: sw-render "{args.sw_render}" is not an executable file',
              file=sys.stderr)
        return 1
    missing = [v for v in (BRAINSMALL, CH2) if not os.path.isfile(v)]
    if missing:
        print(f'check_agreement: FAIL: input volume(s) not installed: {", ".join(missing)} '
              f'(Debian packages libvolpack1-dev and mricron-data; run tools/install-deps.sh)',
              file=sys.stderr)
        return 1
    work_dir = args.work_dir or tempfile.mkdtemp(prefix='sw_agreement_')
    os.makedirs(work_dir, exist_ok=True)
    float_volume = os.path.join(work_dir, 'blobs_float32.nrrd')
    write_float_volume(float_volume)
    selected = [c for c in cases(args.size, float_volume)
                if not args.cases or c[0] in args.cases.split(',')]
    if not selected:
        print(f'check_agreement: FAIL: no case matches --cases {args.cases}', file=sys.stderr)
        return 1

    print(f'images in {work_dir}; threshold {args.min_psnr:.1f} dB PSNR (RGB)')
    failures = []
    start = time.monotonic()
    for name, argv in selected:
        try:
            psnr, report = run_case(name, list(argv), args, work_dir)
        except RuntimeError as e:
            print(f'{name:26s}  ERROR  {e}')
            failures.append(name)
            continue
        verdict = 'ok' if psnr >= args.min_psnr else 'FAIL'
        print(f'{name:26s}  PSNR {psnr:7.2f} dB  {verdict:4s}  {report}')
        if psnr < args.min_psnr:
            failures.append(name)
        sys.stdout.flush()
    print(f'{len(selected) - len(failures)}/{len(selected)} cases agree '
          f'({time.monotonic() - start:.1f} s)')
    if failures:
        print(f'check_agreement: FAIL: {", ".join(failures)}; the actual (*.sw-render.png), '
              f'expected (*.contract.png) and diff (*.diff_x8.png) images of the cases that '
              f'rendered are in {work_dir}',
              file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
