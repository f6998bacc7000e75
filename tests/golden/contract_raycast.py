#!/usr/bin/python3
"""Independent ray caster for the rendering contract (docs/rendering-contract.md).

This is an oracle: it is written from docs/rendering-contract.md alone and shares no code, no reader and no
convention with the C++ renderers it judges. It uses only the Python standard library and numpy.

Algorithm: classic emission-absorption ray casting with post-classification (Levoy, "Display
of Surfaces from Volume Data", IEEE CG&A 1988; Max, "Optical Models for Direct Volume
Rendering", IEEE TVCG 1995). Each ray is clipped exactly against the domain box (slab method,
Kay & Kajiya 1986), the clipped chord is cut into N equal segments of length d = chord/N with
N = ceil(chord / (step * d0)), and each segment is classified at its midpoint (midpoint rule):
trilinear interpolation of the normalised scalar, then the transfer function, then the opacity
correction 1 - (1 - a)^(d/d0). Segments are composited front to back in float64.

Frames and units (all from docs/rendering-contract.md):
- World units: the volume's longest physical edge m = max(n * s) is 1 world unit, and the
  volume is centred at the origin. Voxel axes are world axes.
- Voxel (i, j, k) has its centre at (i + 0.5) * s / m - E / (2m). The domain is the box
  spanned by the first and last voxel centres; outside it everything is empty.
- Continuous voxel index u (u = i at the centre of voxel i) of a world point p is
  u = (p + E / (2m)) * m / s - 0.5, so the domain is 0 <= u <= n - 1 on each axis.
- Image: pixel (px, py), row py = 0 at the top; the PNG's row 0 is the top row.

Design decisions where the contract is silent are marked "Decision:" below and listed in
tests/golden/README.md.
"""

import argparse
import gzip
import math
import os
import struct
import sys
import tempfile
import zlib

import numpy as np


class UserError(Exception):
    """A user-fixable problem (bad flag, missing or malformed file): one line, exit 2."""


# ---------------------------------------------------------------------------------------------
# Volumes


class Volume:
    """Normalised scalars v (float64, shape (nz, ny, nx), x fastest) and spacing (sx, sy, sz).

    v is in [0, 1], or NaN for voxels that are transparent (float NaN in the file).
    """

    def __init__(self, values, spacing, source):
        self.values = values
        self.spacing = np.asarray(spacing, dtype=np.float64)
        self.source = source

    @property
    def counts(self):
        """(nx, ny, nz)."""
        nz, ny, nx = self.values.shape
        return np.array([nx, ny, nz], dtype=np.int64)


def normalise(raw, kind):
    """Contract scalar normalisation. kind is 'uint8', 'uint16' or 'float'.

    Decision: min and max for float data are taken over the finite voxels only (NaN and +-Inf
    excluded, or every finite volume containing an Inf would normalise to NaN). When there are
    no finite voxels, or max == min, every finite voxel gets v = 0.
    """
    if kind == 'uint8':
        return raw.astype(np.float64) / 255.0
    if kind == 'uint16':
        return raw.astype(np.float64) / 65535.0
    x = raw.astype(np.float64)
    finite = np.isfinite(x)
    v = np.zeros_like(x)
    if finite.any():
        lo = x[finite].min()
        hi = x[finite].max()
        if hi > lo:
            v[finite] = (x[finite] - lo) / (hi - lo)
    v[np.isposinf(x)] = 1.0
    v[np.isneginf(x)] = 0.0
    v[np.isnan(x)] = np.nan
    return v


def _check_counts(counts, path):
    if len(counts) != 3 or any(c < 1 for c in counts):
        raise UserError(f'{path}: sample counts {tuple(counts)} are not three positive numbers')


def _check_spacing(spacing, path):
    # Decision: spacing must be finite and non-zero; a negative spacing (a flip that some
    # writers store in the spacing) is used by magnitude, since orientation is not applied.
    sp = [abs(float(s)) for s in spacing]
    if len(sp) != 3 or any(not math.isfinite(s) or s <= 0 for s in sp):
        raise UserError(f'{path}: voxel spacing {tuple(spacing)} is not three non-zero numbers')
    return sp


def _payload(data, offset, count, dtype, path):
    need = offset + count * dtype.itemsize
    if offset < 0 or len(data) < need:
        raise UserError(f'{path}: file holds {len(data)} bytes, the header needs {need} '
                        f'(truncated file?)')
    return np.frombuffer(data, dtype=dtype, count=count, offset=offset)


def read_den(path):
    """VolPack .den: 29 int16 then one int32 (62 bytes), then uint8 samples, x fastest.

    Header layout (from VolPack's examples/denfile.c): map_version (the magic, 1 in the file's
    byte order), then the triples orig_min, orig_max, orig_len, extr_min, extr_max, extr_len,
    map_min, map_max, map_len (shorts 25..27 counting from 0), map_warps, then the int32
    map_length, which must equal the product of map_len. Spacing is 1, 1, 1.
    """
    with open(path, 'rb') as f:
        data = f.read()
    if len(data) < 62:
        raise UserError(f'{path}: {len(data)} bytes, shorter than the 62-byte .den header')
    for order in '<>':
        if struct.unpack(order + 'h', data[:2])[0] == 1:
            break
    else:
        raise UserError(f'{path}: not a VolPack .den file (map_version is not 1 in either '
                        f'byte order)')
    shorts = struct.unpack(order + '29h', data[:58])
    (map_length,) = struct.unpack(order + 'i', data[58:62])
    counts = list(shorts[25:28])
    _check_counts(counts, path)
    if map_length != counts[0] * counts[1] * counts[2]:
        raise UserError(f'{path}: inconsistent .den header: map_length {map_length} is not '
                        f'{counts[0]}*{counts[1]}*{counts[2]}')
    raw = _payload(data, 62, map_length, np.dtype(np.uint8), path)
    nx, ny, nz = counts
    return Volume(normalise(raw.reshape(nz, ny, nx), 'uint8'), (1.0, 1.0, 1.0), path)


_NIFTI_TYPES = {2: ('u1', 'uint8'), 512: ('u2', 'uint16'), 4: ('i2', 'float'),
                16: ('f4', 'float')}


def read_nifti(path):
    """NIfTI-1 single file (.nii or .nii.gz): 348-byte header, data from vox_offset.

    Decision: scl_slope / scl_inter are ignored (the contract normalises the stored integers
    directly; for float data an affine rescale would cancel in the min/max normalisation
    anyway, unless the slope is negative). int16 is read as float (min/max normalised).
    Decision: only the first 3 dimensions are used; dims 4..7 must be 1.
    """
    opener = gzip.open if path.endswith('.gz') else open
    try:
        with opener(path, 'rb') as f:
            data = f.read()
    except (OSError, EOFError, zlib.error) as e:
        raise UserError(f'{path}: cannot read ({e})') from None
    if len(data) < 348:
        raise UserError(f'{path}: {len(data)} bytes, shorter than the 348-byte NIfTI-1 header')
    for order in '<>':
        if struct.unpack(order + 'i', data[:4])[0] == 348:
            break
    else:
        raise UserError(f'{path}: not a NIfTI-1 file (sizeof_hdr is not 348)')
    if data[344:347] not in (b'n+1', b'ni1'):
        raise UserError(f'{path}: NIfTI-1 magic is {data[344:348]!r}, expected n+1')
    if data[344:347] == b'ni1':
        raise UserError(f'{path}: a two-file NIfTI (.hdr/.img) is not supported; use .nii')
    dim = struct.unpack(order + '8h', data[40:56])
    datatype, _bitpix = struct.unpack(order + 'hh', data[70:74])
    pixdim = struct.unpack(order + '8f', data[76:108])
    (vox_offset,) = struct.unpack(order + 'f', data[108:112])
    if dim[0] < 3 or dim[0] > 7 or any(d > 1 for d in dim[4:dim[0] + 1]):
        raise UserError(f'{path}: dim {dim[:dim[0] + 1] if 0 < dim[0] < 8 else dim} is not a '
                        f'single 3D volume')
    counts = list(dim[1:4])
    _check_counts(counts, path)
    spacing = _check_spacing(pixdim[1:4], path)
    if datatype not in _NIFTI_TYPES:
        raise UserError(f'{path}: NIfTI datatype {datatype} is not supported '
                        f'(uint8=2, int16=4, uint16=512, float32=16)')
    code, kind = _NIFTI_TYPES[datatype]
    dtype = np.dtype(order + code)
    offset = int(vox_offset)
    if offset != vox_offset or offset < 348:
        raise UserError(f'{path}: vox_offset {vox_offset} is not an integer >= 348')
    nx, ny, nz = counts
    raw = _payload(data, offset, nx * ny * nz, dtype, path)
    return Volume(normalise(raw.reshape(nz, ny, nx), kind), spacing, path)


_NRRD_TYPES = {}
for _names, _code, _kind in (
        (('uchar', 'unsigned char', 'uint8', 'uint8_t'), 'u1', 'uint8'),
        (('ushort', 'unsigned short', 'unsigned short int', 'uint16', 'uint16_t'), 'u2',
         'uint16'),
        (('short', 'short int', 'signed short', 'signed short int', 'int16', 'int16_t'), 'i2',
         'float'),
        (('float',), 'f4', 'float')):
    for _n in _names:
        _NRRD_TYPES[_n] = (_code, _kind)


def _nrrd_vector(text):
    text = text.strip()
    if text == 'none':
        return None
    return [float(c) for c in text.strip('()').split(',')]


def read_nrrd(path):
    """NRRD with raw encoding, attached header (data after the first blank line).

    Spacing: the 'spacings' field. Decision: when it is absent, the lengths of the 'space
    directions' vectors are the spacings (their directions are reported, not applied, as the
    contract says); when both are absent, 1. A detached 'data file' is not supported.
    """
    with open(path, 'rb') as f:
        data = f.read()
    if not data.startswith(b'NRRD000'):
        raise UserError(f'{path}: not a NRRD file (no NRRD000x magic)')
    fields = {}
    pos = data.find(b'\n') + 1
    lineno = 1
    while True:
        end = data.find(b'\n', pos)
        if end < 0:
            raise UserError(f'{path}: NRRD header has no blank line before the data')
        line = data[pos:end].decode('latin-1').rstrip('\r')
        pos = end + 1
        lineno += 1
        if line == '':
            break
        if line.startswith('#') or ':=' in line:
            continue
        if ': ' not in line:
            raise UserError(f'{path}:{lineno}: malformed NRRD header line {line!r}')
        key, value = line.split(': ', 1)
        fields[key.strip().lower()] = value.strip()
    for key in ('type', 'dimension', 'sizes', 'encoding'):
        if key not in fields:
            raise UserError(f'{path}: NRRD header lacks the required field "{key}"')
    if 'data file' in fields or 'datafile' in fields:
        raise UserError(f'{path}: detached NRRD data files are not supported')
    if fields['encoding'] != 'raw':
        raise UserError(f'{path}: NRRD encoding "{fields["encoding"]}" is not supported (raw)')
    if fields['type'] not in _NRRD_TYPES:
        raise UserError(f'{path}: NRRD type "{fields["type"]}" is not supported '
                        f'(uchar, ushort, short, float)')
    try:
        dimension = int(fields['dimension'])
        counts = [int(c) for c in fields['sizes'].split()]
    except ValueError:
        raise UserError(f'{path}: NRRD dimension/sizes are not integers') from None
    if dimension != 3 or len(counts) != 3:
        raise UserError(f'{path}: NRRD dimension {dimension} (sizes {counts}) is not 3')
    _check_counts(counts, path)
    spacing = [1.0, 1.0, 1.0]
    try:
        if 'spacings' in fields:
            spacing = [float(s) for s in fields['spacings'].split()]
        elif 'space directions' in fields:
            vectors = [_nrrd_vector(t) for t in fields['space directions'].split(')')
                       if t.strip()]
            spacing = [math.sqrt(sum(c * c for c in vec)) for vec in vectors]
    except ValueError:
        raise UserError(f'{path}: NRRD spacings / space directions are not numbers') from None
    spacing = _check_spacing(spacing, path)
    code, kind = _NRRD_TYPES[fields['type']]
    endian = fields.get('endian', 'little')
    if endian not in ('little', 'big'):
        raise UserError(f'{path}: NRRD endian "{endian}" is neither little nor big')
    dtype = np.dtype(('<' if endian == 'little' else '>') + code)
    skip = int(fields.get('byte skip', '0'))
    nx, ny, nz = counts
    raw = _payload(data, pos + skip, nx * ny * nz, dtype, path)
    return Volume(normalise(raw.reshape(nz, ny, nx), kind), spacing, path)


def read_volume(path):
    if not os.path.isfile(path):
        raise UserError(f'{path}: no such volume file')
    lower = path.lower()
    if lower.endswith('.den'):
        return read_den(path)
    if lower.endswith('.nii') or lower.endswith('.nii.gz'):
        return read_nifti(path)
    if lower.endswith('.nrrd'):
        return read_nrrd(path)
    raise UserError(f'{path}: unknown volume format (expected .den, .nii, .nii.gz or .nrrd)')


# ---------------------------------------------------------------------------------------------
# Transfer function


def parse_tf(text, where='--tf'):
    """Control points 'v:r:g:b:a,...' (or 'ramp') -> array (K, 5) sorted by v.

    Decision: control points must be given in non-decreasing v (unsorted lists are rejected
    rather than silently reordered) and every r, g, b, a must lie in [0, 1]. Two points with
    the same v make a step; the value exactly at the step is the later point's.
    """
    if text.strip() == 'ramp':
        text = '0:0:0:0:0,1:1:1:1:1'
    points = []
    for item in text.split(','):
        item = item.strip()
        if not item:
            continue
        parts = item.split(':')
        try:
            values = [float(p) for p in parts]
        except ValueError:
            raise UserError(f'{where}: control point "{item}" is not numbers v:r:g:b:a') from None
        if len(values) != 5 or not all(math.isfinite(x) for x in values):
            raise UserError(f'{where}: control point "{item}" is not five numbers v:r:g:b:a')
        if any(x < 0 or x > 1 for x in values[1:]):
            raise UserError(f'{where}: control point "{item}" has r, g, b or a outside [0, 1]')
        points.append(values)
    if not points:
        raise UserError(f'{where}: no control points')
    tf = np.array(points, dtype=np.float64)
    if np.any(np.diff(tf[:, 0]) < 0):
        raise UserError(f'{where}: control points are not in increasing v order')
    return tf


def read_tf_file(path):
    try:
        with open(path) as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise UserError(f'{path}: cannot read transfer function ({e.strerror})') from None
    items = []
    for line in lines:
        line = line.split('#', 1)[0].strip()
        if line:
            items.append(line)
    return parse_tf(','.join(items), where=path)


def classify(tf, v):
    """Piecewise-linear TF lookup; v below the first / above the last point holds the end.

    Returns rgb (..., 3) and a (...). NaN v gives a = 0 (transparent).
    """
    xs = tf[:, 0]
    shape = v.shape
    flat = v.reshape(-1)
    nan = np.isnan(flat)
    vv = np.where(nan, xs[0], flat)
    if len(xs) == 1:
        out = np.broadcast_to(tf[0, 1:], (flat.size, 4)).copy()
    else:
        j = np.clip(np.searchsorted(xs, vv, side='right') - 1, 0, len(xs) - 2)
        x0 = xs[j]
        x1 = xs[j + 1]
        width = x1 - x0
        t = np.where(width > 0, (vv - x0) / np.where(width > 0, width, 1.0), 1.0)
        t = np.clip(t, 0.0, 1.0)
        out = tf[j, 1:] + t[:, None] * (tf[j + 1, 1:] - tf[j, 1:])
    out[nan, 3] = 0.0
    out = out.reshape(shape + (4,))
    return out[..., :3], out[..., 3]


# ---------------------------------------------------------------------------------------------
# Cameras: each returns ray origins o and directions d (world, (H*W, 3), row-major from the
# top row) and the ray parameter where compositing may start (t >= 0: nothing behind the eye).


def _look_at_frame(eye, center, up):
    """glm::lookAt's camera frame: right s, true up u, forward f (all unit, world)."""
    f = center - eye
    if np.linalg.norm(f) == 0:
        raise UserError('--eye and --center are the same point')
    f = f / np.linalg.norm(f)
    s = np.cross(f, up)
    if np.linalg.norm(s) < 1e-12 * max(1.0, np.linalg.norm(up)):
        raise UserError('--up is parallel to the view direction (or zero)')
    s = s / np.linalg.norm(s)
    u = np.cross(s, f)
    return s, u, f


def _ndc(width, height):
    px = np.arange(width, dtype=np.float64)
    py = np.arange(height, dtype=np.float64)
    x = 2.0 * (px + 0.5) / width - 1.0
    y = 1.0 - 2.0 * (py + 0.5) / height
    xx, yy = np.meshgrid(x, y)
    return xx.reshape(-1), yy.reshape(-1)


def perspective_rays(eye, center, up, fovy_deg, width, height):
    if not (0 < fovy_deg < 180):
        raise UserError(f'--fovy {fovy_deg} is not in (0, 180) degrees')
    s, u, f = _look_at_frame(eye, center, up)
    tan_half = math.tan(math.radians(fovy_deg) / 2.0)
    aspect = width / height
    x, y = _ndc(width, height)
    d = (f[None, :] + (x * tan_half * aspect)[:, None] * s[None, :]
         + (y * tan_half)[:, None] * u[None, :])
    o = np.broadcast_to(eye, d.shape).copy()
    return o, d, f


def parallel_rays(eye, center, up, view_height, width, height):
    """Decision: the view is view_height tall and view_height * W / H wide (square pixels,
    like glm::ortho with the same aspect as glm::perspective); rays start on the plane
    through the eye perpendicular to the view direction."""
    if not (view_height > 0):
        raise UserError(f'--ortho {view_height} is not a positive height')
    s, u, f = _look_at_frame(eye, center, up)
    aspect = width / height
    x, y = _ndc(width, height)
    o = (eye[None, :] + (x * 0.5 * view_height * aspect)[:, None] * s[None, :]
         + (y * 0.5 * view_height)[:, None] * u[None, :])
    d = np.broadcast_to(f, o.shape).copy()
    return o, d, f


def offaxis_rays(eye, ll, lr, ul, width, height):
    if np.linalg.norm(np.cross(lr - ll, ul - ll)) == 0:
        raise UserError('--screen corners LL, LR, UL do not span a rectangle')
    px = np.arange(width, dtype=np.float64)
    py = np.arange(height, dtype=np.float64)
    a = (px + 0.5) / width
    b = 1.0 - (py + 0.5) / height
    aa, bb = np.meshgrid(a, b)
    p = (ll[None, :] + aa.reshape(-1)[:, None] * (lr - ll)[None, :]
         + bb.reshape(-1)[:, None] * (ul - ll)[None, :])
    d = p - eye[None, :]
    if np.any(np.linalg.norm(d, axis=1) == 0):
        raise UserError('--eye lies on a pixel centre of the --screen rectangle')
    o = np.broadcast_to(eye, d.shape).copy()
    # The view axis of an off-axis camera is the screen normal, pointing from the eye towards
    # the screen's plane (an eye on that plane sees nothing: every ray lies in it).
    normal = np.cross(lr - ll, ul - ll)
    normal = normal / np.linalg.norm(normal)
    if np.dot(ll - eye, normal) < 0:
        normal = -normal
    return o, d, normal


def near_parameters(d, axis, near):
    """Ray parameter t from which each ray o + t d is composited, for a near distance `near`.

    The contract excludes what lies in front of the near plane; docs/rendering-contract.md
    measures its distance from the eye along the view direction (the screen normal for
    off-axis cameras). Every ray starts at the eye or, for parallel cameras, on the plane
    through the eye perpendicular to the view axis, so a point's distance in front of that
    plane is t (d . axis) and the near plane is crossed at t = near / (d . axis).
    Decision: a ray that does not move towards the near plane (d . axis <= 0, which a valid
    off-axis camera, its eye strictly in front of the screen, never has) composites nothing
    when near > 0.
    """
    if near == 0:
        return np.zeros(len(d))
    along = d @ axis
    with np.errstate(divide='ignore'):
        return np.where(along > 0, near / np.where(along > 0, along, 1.0), np.inf)


# ---------------------------------------------------------------------------------------------
# Integration


def clip_rays(o, d, lo, hi, t_min=None):
    """Slab-method entry/exit parameters of o + t d against the box [lo, hi], with t >= t_min
    (per ray; default 0: nothing behind the ray's origin).

    Returns (t0, t1); rays that miss have t1 <= t0.
    """
    t0 = np.zeros(len(o)) if t_min is None else np.array(t_min, dtype=np.float64)
    t1 = np.full(len(o), np.inf)
    for axis in range(3):
        da = d[:, axis]
        oa = o[:, axis]
        parallel = da == 0
        with np.errstate(divide='ignore', invalid='ignore'):
            ta = (lo[axis] - oa) / da
            tb = (hi[axis] - oa) / da
        near = np.where(parallel, -np.inf, np.minimum(ta, tb))
        far = np.where(parallel, np.inf, np.maximum(ta, tb))
        outside = parallel & ((oa < lo[axis]) | (oa > hi[axis]))
        far = np.where(outside, -np.inf, far)
        t0 = np.maximum(t0, near)
        t1 = np.minimum(t1, far)
    return t0, t1


def render(volume, tf, o, d, step, background, samples_per_block=1 << 20,
           transmittance_floor=0.0, t_min=None):
    """Composite every ray from t_min (per ray, default 0; near_parameters) on; returns
    C (R, 3) and T (R,) in float64.

    The only optimisation is skipping a block of rays once all of them have T <= the floor
    (0 by default, so nothing is ever skipped that could still contribute).
    """
    counts = volume.counts.astype(np.float64)
    spacing = volume.spacing
    extent = counts * spacing
    m = extent.max()
    d0 = spacing.min() / m
    lo = 0.5 * spacing / m - extent / (2 * m)
    hi = (counts - 0.5) * spacing / m - extent / (2 * m)
    # Scale from world to continuous voxel index; u = 0 at the first voxel centre.
    index_from_world = m / spacing

    nrays = len(o)
    C = np.zeros((nrays, 3))
    T = np.ones(nrays)
    t0, t1 = clip_rays(o, d, lo, hi, t_min)
    speed = np.linalg.norm(d, axis=1)
    chord = np.where(t1 > t0, (t1 - t0) * speed, 0.0)
    hit = np.nonzero(chord > 0)[0]
    if hit.size == 0:
        return C, T
    h = step * d0
    nseg = np.maximum(1, np.ceil(chord[hit] / h - 1e-9)).astype(np.int64)

    vals = volume.values
    nz, ny, nx = vals.shape
    flat = vals.reshape(-1)
    nmax = np.array([nx, ny, nz], dtype=np.float64) - 1
    strides = np.array([1, nx, nx * ny], dtype=np.int64)
    cell_max = np.maximum(nmax - 1, 0).astype(np.int64)

    # Process rays in groups so that a group times a block of steps stays about
    # samples_per_block samples; sort by segment count so groups have similar lengths.
    order = hit[np.argsort(nseg, kind='stable')]
    nseg_sorted = np.sort(nseg, kind='stable')
    rays_per_group = max(1, min(len(order), 16384))
    for g in range(0, len(order), rays_per_group):
        rays = order[g:g + rays_per_group]
        n = nseg_sorted[g:g + rays_per_group]
        dt = (t1[rays] - t0[rays]) / n
        start = o[rays] + t0[rays, None] * d[rays]
        step_vec = d[rays] * dt[:, None]
        start_u = (start - lo) * index_from_world
        step_u = step_vec * index_from_world
        Cg = np.zeros((len(rays), 3))
        Tg = np.ones(len(rays))
        alpha_exp = (dt * speed[rays]) / d0
        k_block = max(1, samples_per_block // len(rays))
        for k0 in range(0, int(n.max()), k_block):
            live = (n > k0) & (Tg > transmittance_floor)
            if not live.any():
                break
            sel = np.nonzero(live)[0]
            k = k0 + np.arange(k_block, dtype=np.float64) + 0.5
            u = start_u[sel, None, :] + k[None, :, None] * step_u[sel, None, :]
            u = np.clip(u, 0.0, nmax)
            base = np.minimum(np.floor(u).astype(np.int64), cell_max)
            frac = u - base
            idx = base @ strides
            wx, wy, wz = frac[..., 0], frac[..., 1], frac[..., 2]
            sx = 1 if nx > 1 else 0
            sy = nx if ny > 1 else 0
            sz = nx * ny if nz > 1 else 0
            c00 = flat[idx] * (1 - wx) + flat[idx + sx] * wx
            c10 = flat[idx + sy] * (1 - wx) + flat[idx + sy + sx] * wx
            c01 = flat[idx + sz] * (1 - wx) + flat[idx + sz + sx] * wx
            c11 = flat[idx + sz + sy] * (1 - wx) + flat[idx + sz + sy + sx] * wx
            v = (c00 * (1 - wy) + c10 * wy) * (1 - wz) + (c01 * (1 - wy) + c11 * wy) * wz
            rgb, a = classify(tf, v)
            a_seg = 1.0 - np.power(1.0 - a, alpha_exp[sel, None])
            valid = (k0 + np.arange(k_block))[None, :] < n[sel, None]
            a_seg = np.where(valid, a_seg, 0.0)
            trans = np.cumprod(1.0 - a_seg, axis=1)
            before = np.concatenate([np.ones((len(sel), 1)), trans[:, :-1]], axis=1)
            weight = Tg[sel, None] * before * a_seg
            Cg[sel] += np.einsum('rk,rkc->rc', weight, rgb)
            Tg[sel] = Tg[sel] * trans[:, -1]
        C[rays] = Cg
        T[rays] = Tg
    return C, T


# ---------------------------------------------------------------------------------------------
# Output


def png_bytes(rgba8):
    """An 8-bit RGBA, non-interlaced PNG; rgba8 is (H, W, 4) uint8 with row 0 at the top."""
    height, width, _ = rgba8.shape

    def chunk(tag, payload):
        return (struct.pack('>I', len(payload)) + tag + payload
                + struct.pack('>I', zlib.crc32(tag + payload) & 0xffffffff))

    rows = np.concatenate([np.zeros((height, 1), np.uint8),
                           rgba8.reshape(height, width * 4)], axis=1)
    ihdr = struct.pack('>IIBBBBB', width, height, 8, 6, 0, 0, 0)
    return (b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr)
            + chunk(b'IDAT', zlib.compress(rows.tobytes(), 6)) + chunk(b'IEND', b''))


def quantise(x):
    """Contract 8-bit channel: round(255 * clamp(x, 0, 1)); halves round up (they are never
    exact in practice; numpy's round-half-even is avoided to match C's std::lround)."""
    return np.floor(255.0 * np.clip(x, 0.0, 1.0) + 0.5).astype(np.uint8)


def write_atomically(path, payload_writer):
    """Write to a temporary file beside path, then rename: never a partial output file."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix='.' + os.path.basename(path) + '.')
    try:
        with os.fdopen(fd, 'wb') as f:
            payload_writer(f)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# ---------------------------------------------------------------------------------------------
# Command line


def _vec3(text, flag):
    try:
        values = [float(c) for c in text.split(',')]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(x) for x in values):
        raise UserError(f'{flag} "{text}" is not three numbers X,Y,Z')
    return np.array(values, dtype=np.float64)


def _size(text):
    parts = text.lower().split('x')
    try:
        w, h = (int(p) for p in parts)
    except ValueError:
        raise UserError(f'--size "{text}" is not WxH') from None
    if w < 1 or h < 1:
        raise UserError(f'--size "{text}" must be positive')
    return w, h


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UserError(message)


def parse_args(argv):
    p = _Parser(description='Independent numpy ray caster following docs/rendering-contract.md.')
    p.add_argument('--volume', required=True, help='.den, .nii, .nii.gz or .nrrd (raw)')
    tf = p.add_mutually_exclusive_group()
    tf.add_argument('--tf', default='ramp', help="'ramp' or v:r:g:b:a,... (default ramp)")
    tf.add_argument('--tf-file', help='one v:r:g:b:a point per line, # comments')
    p.add_argument('--eye', default='0,0,2.8')
    p.add_argument('--center', default=None, help='default 0,0,0')
    p.add_argument('--up', default=None, help='default 0,1,0')
    p.add_argument('--fovy', type=float, default=None, help='degrees (default 30)')
    p.add_argument('--ortho', type=float, default=None, help='world-space view height')
    p.add_argument('--screen', default=None, help='off-axis screen LL:LR:UL, each X,Y,Z')
    p.add_argument('--size', default='512x512')
    p.add_argument('--background', default='0,0,0')
    p.add_argument('--near', type=float, default=0.0,
                   help='near distance from the eye along the view direction (the screen '
                        'normal for --screen cameras); nothing closer is composited')
    p.add_argument('--step', type=float, default=0.1, help='segment length in units of d0')
    p.add_argument('--out', default=None, help='RGBA 8-bit PNG')
    p.add_argument('--out-npy', default=None, help='float64 HxWx4: rgb over background, 1-T')
    # Values such as '-2.8,0,0' look like flags to argparse; join each value-taking flag with
    # the token after it so that '--eye -2.8,0,0' works as it does for sw-render.
    valued = {a for action in p._actions for a in action.option_strings if action.nargs is None}
    joined = []
    i = 0
    while i < len(argv):
        if argv[i] in valued and i + 1 < len(argv):
            joined.append(f'{argv[i]}={argv[i + 1]}')
            i += 2
        else:
            joined.append(argv[i])
            i += 1
    args = p.parse_args(joined)
    if args.out is None and args.out_npy is None:
        raise UserError('give --out FILE.png and/or --out-npy FILE.npy')
    modes = sum(x is not None for x in (args.fovy, args.ortho, args.screen))
    if modes > 1:
        raise UserError('--fovy, --ortho and --screen are exclusive camera choices')
    if args.screen is not None and (args.center is not None or args.up is not None):
        raise UserError('--center and --up do not apply to an off-axis --screen camera')
    if not (args.near >= 0 and math.isfinite(args.near)):
        raise UserError(f'--near {args.near} is not a finite distance >= 0')
    if not (args.step > 0 and math.isfinite(args.step)):
        raise UserError(f'--step {args.step} is not a positive number')
    return args


def main(argv=None):
    try:
        args = parse_args(sys.argv[1:] if argv is None else argv)
        width, height = _size(args.size)
        eye = _vec3(args.eye, '--eye')
        background = _vec3(args.background, '--background')
        tf = read_tf_file(args.tf_file) if args.tf_file else parse_tf(args.tf)
        if args.screen is not None:
            corners = args.screen.split(':')
            if len(corners) != 3:
                raise UserError(f'--screen "{args.screen}" is not LL:LR:UL')
            ll, lr, ul = (_vec3(c, '--screen') for c in corners)
            o, d, axis = offaxis_rays(eye, ll, lr, ul, width, height)
        else:
            center = _vec3(args.center or '0,0,0', '--center')
            up = _vec3(args.up or '0,1,0', '--up')
            if args.ortho is not None:
                o, d, axis = parallel_rays(eye, center, up, args.ortho, width, height)
            else:
                fovy = 30.0 if args.fovy is None else args.fovy
                o, d, axis = perspective_rays(eye, center, up, fovy, width, height)
        volume = read_volume(args.volume)
        C, T = render(volume, tf, o, d, args.step, background,
                      t_min=near_parameters(d, axis, args.near))
        image = np.empty((height, width, 4))
        image[..., :3] = (C + T[:, None] * background[None, :]).reshape(height, width, 3)
        image[..., 3] = (1.0 - T).reshape(height, width)
        if args.out_npy:
            write_atomically(args.out_npy, lambda f: np.save(f, image))
        if args.out:
            payload = png_bytes(quantise(image))
            write_atomically(args.out, lambda f: f.write(payload))
    except UserError as e:
        print(f'contract_raycast: {e}', file=sys.stderr)
        return 2
    except OSError as e:
        print(f'contract_raycast: {e.filename or ""}: {e.strerror}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
