#!/usr/bin/python3
"""Smoke runs of the benchmark programs (ctest label bench-smoke): each runs on a tiny
volume for two frames and must exit 0 and write the JSON fields its readers (the plotting
scripts, docs, the issue's tables) rely on. These are not benchmarks: no time is ever
checked, only that every number is there and is a number.

Three checks go beyond presence, with oracles that do not depend on the machine:
- sw-codec-bench: every float32 codec is lossless (max_abs_error 0); float16 rounds values
  in [0, 1] to 11 significant bits, so its error is at most half an ulp of 1, 2^-12.
- sw-compositor-bench --check: every frame of every rank count equals the single-process
  image (mismatched_frames 0), the distributed-equals-serial oracle.
- volpack: VolPack's image of the benchmark's first view (sw-volpack-bench --out-frame0)
  against the reference ray caster (sw-render --renderer raycast) on the same volume and
  view, by sw-compare; see VOLPACK_MIN_PSNR below for the threshold.

sw-pool-bench prints times only; the one check is that a run is not shorter than its tasks.

Usage: check_bench_smoke.py KIND --tools-dir DIR --work-dir DIR [--volpack-volume PATH]
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

# The benchmarks' small case: the engine phantom at 64 x 64 x 28 (the GL and MPI tests' size).
VOLUME = 'synthetic:engine:64x64x28'
FRAMES = 2

# VolPack against the reference ray caster, brainsmall.den (VolPack's own example head),
# 128 x 128, ramp TF, frame 0 of the benchmark path (eye on +z, parallel, 1.5 high).
# Measured: PSNR 45.0 dB, masked 41.5 dB. The difference is VolPack's method, listed in
# tools/sw-bench/volpack_peer.h (8-bit classified opacity, no interpolation between slices,
# truncated 8-bit output), not noise: the thresholds sit 2 dB under the measurement (the
# squared error may grow by 1.58 times), as the real-data accuracy tests do. They
# discriminate: the reference turned by 4 degrees (eye at 0.2, 0, 2.8) measures 38.8 / 35.5
# dB, and seen from behind (eye at 0, 0, -2.8) 26.3 / 22.9 dB.
VOLPACK_MIN_PSNR = 43.0
VOLPACK_MIN_PSNR_MASKED = 39.5
VOLPACK_SIZE = '128x128'
VOLPACK_ORTHO = '1.5'


class Failure(Exception):
    pass


def run(cmd, timeout=120):
    start = time.monotonic()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failure(f'took over {timeout} s: {" ".join(cmd)}') from None
    print(f'$ {" ".join(cmd)}  ({time.monotonic() - start:.1f} s, exit {proc.returncode})')
    if proc.returncode != 0:
        raise Failure(f'exit status {proc.returncode}: {" ".join(cmd)}\n--- stdout\n'
                      f'{proc.stdout}--- stderr\n{proc.stderr}')
    return proc.stdout


def load_json(path):
    if not os.path.isfile(path):
        raise Failure(f'no JSON written at {path}')
    with open(path) as f:
        return json.load(f)


def field(data, path):
    """data['a']['b'] for path 'a.b'; a Failure naming the path when it is missing."""
    value = data
    for key in path.split('.'):
        if not isinstance(value, dict) or key not in value:
            raise Failure(f'JSON lacks "{path}"')
        value = value[key]
    return value


def number(data, path):
    value = field(data, path)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise Failure(f'JSON "{path}" is {value!r}, not a finite number')
    return value


def check(cond, what):
    if not cond:
        raise Failure(what)


def sw_bench(tools, work):
    out = os.path.join(work, 'sw-bench.json')
    run([os.path.join(tools, 'sw-bench', 'sw-bench'), '--volume', VOLUME, '--size', '64x64',
         '--frames', str(FRAMES), '--reference-every', '1', '--threads', '2',
         '--scaling-threads', '1', '--json', out])
    d = load_json(out)
    check(field(d, 'frames') == FRAMES, f'frames is {field(d, "frames")}, not {FRAMES}')
    for mode in ('perspective', 'parallel'):
        for stage in ('plan', 'composite', 'warp', 'frame'):
            number(d, f'{mode}_median_ms.{stage}')
        number(d, f'{mode}_median_samples')
        for key in ('samples_composited', 'warped_pixels', 'composite_ns_per_sample'):
            number(d, f'{mode}_cost_model.{key}')
    for key in ('volpack_luminance_median_ms', 'volpack_rgb_median_ms', 'reference_median_ms',
                'ratio_perspective_frame_to_volpack_rgb', 'ratio_parallel_frame_to_volpack_rgb',
                'psnr_shearwarp_vs_reference.median', 'psnr_shearwarp_vs_reference.median_masked',
                'psnr_volpack_parallel_vs_reference.median'):
        number(d, key)
    for mode in ('perspective', 'parallel'):
        share = number(d, f'{mode}_warp_share_of_frame')
        check(0 < share < 1, f'{mode}_warp_share_of_frame is {share}, not a share of the frame')
    # --scaling-threads 1 beside --threads 2: the same frames on another thread count, so the
    # images must be identical (the partition never changes a pixel) and every speed-up a
    # finite number (its value is a timing, never checked).
    check(field(d, 'scaling.threads_used') == 1, 'scaling.threads_used is not 1')
    check(field(d, 'scaling.images_identical') is True,
          'the --scaling-threads images differ from the --threads ones')
    for mode in ('perspective', 'parallel'):
        for stage in ('frame', 'composite', 'warp'):
            number(d, f'scaling.speedup_{mode}_{stage}')
            number(d, f'scaling.speedup_{mode}_{stage}_of_medians')
            number(d, f'scaling.{mode}_median_ms.{stage}')
    for series in ('perspective_frame', 'parallel_frame', 'perspective_frame_scaling',
                   'parallel_frame_scaling', 'volpack_rgb', 'volpack_luminance'):
        times = field(d, f'per_frame_ms.{series}')
        check(isinstance(times, list) and len(times) == FRAMES,
              f'per_frame_ms.{series} has {len(times) if isinstance(times, list) else times} '
              f'entries, not {FRAMES}')


def sw_compositor_bench(tools, work):
    out = os.path.join(work, 'sw-compositor-bench.json')
    run([os.path.join(tools, 'sw-compositor-bench', 'sw-compositor-bench'), '--volume', VOLUME,
         '--quality', '1', '--ranks', '1,2', '--partition', 'equal,cost', '--frames', str(FRAMES),
         '--size', '64', '--check', '--json', out])
    d = load_json(out)
    results = field(d, 'results')
    check(isinstance(results, list) and len(results) == 4,
          f'results has {len(results) if isinstance(results, list) else results} entries, '
          f'not 4 (ranks 1, 2 x partitions equal, cost)')
    for r in results:
        for key in ('ranks', 'composite_max_ms', 'composite_mean_ms', 'imbalance_median',
                    'gather_ms', 'encode_ms', 'transfer_ms', 'decode_ms', 'warp_ms', 'frame_ms',
                    'reply_bytes', 'mismatched_frames'):
            number(r, key)
        check(field(r, 'partition') in ('equal', 'cost'), f'partition {r["partition"]!r}')
        check(r['mismatched_frames'] == 0,
              f'{r["ranks"]} ranks {r["partition"]}: {r["mismatched_frames"]} frames differ '
              f'from the single-process image')


def sw_codec_bench(tools, work):
    out = os.path.join(work, 'sw-codec-bench.json')
    run([os.path.join(tools, 'sw-codec-bench', 'sw-codec-bench'), '--volume', VOLUME,
         '--size', '64x64', '--frames', str(FRAMES), '--json', out])
    d = load_json(out)
    check(field(d, 'frames') == FRAMES, f'frames is {field(d, "frames")}, not {FRAMES}')
    number(d, 'median_render_ms')
    results = field(d, 'results')
    codecs = {(r.get('codec'), r.get('format')) for r in results}
    for codec in ('raw', 'rle-image', 'rle-window', 'lz4-window', 'zstd-window'):
        for fmt in ('float32', 'float16'):
            check((codec, fmt) in codecs, f'no result for {codec} {fmt}')
    for r in results:
        for key in ('median_bytes', 'median_encode_ms', 'median_decode_ms', 'max_abs_error',
                    'median_ratio_to_raw_float32_image'):
            number(r, key)
        bound = 0.0 if r['format'] == 'float32' else 2.0 ** -12
        check(r['max_abs_error'] <= bound,
              f'{r["codec"]} {r["format"]}: max_abs_error {r["max_abs_error"]} > {bound}')


def volpack(tools, work, volume):
    check(os.path.isfile(volume), f'{volume} is missing: install the Debian package '
                                  f'libvolpack1-dev (tools/install-deps.sh)')
    vp_png = os.path.join(work, 'volpack-frame0.png')
    rc_png = os.path.join(work, 'raycast-frame0.png')
    out = run([os.path.join(tools, 'sw-bench', 'sw-volpack-bench'), '--volume', volume,
               '--tf', 'ramp', '--size', VOLPACK_SIZE, '--ortho', VOLPACK_ORTHO,
               '--frames', '1', '--out-frame0', vp_png])
    d = json.loads(out)
    check(field(d, 'renderer') == 'volpack', f'renderer {d.get("renderer")!r}')
    number(d, 'times_ms.render_median')
    number(d, 'times_ms.classify')
    check(len(field(d, 'frames')) == 1, 'frames is not a list of one frame')
    # Frame 0 of VolPackPeer::eyeFromWorldForRotation: the eye on +z looking at the centre,
    # up +y; a parallel view does not depend on the eye's distance.
    run([os.path.join(tools, 'sw-render', 'sw-render'), '--volume', volume, '--tf', 'ramp',
         '--eye', '0,0,2.8', '--center', '0,0,0', '--up', '0,1,0', '--ortho', VOLPACK_ORTHO,
         '--size', VOLPACK_SIZE, '--renderer', 'raycast', '--out', rc_png])
    cmd = [os.path.join(tools, 'sw-compare', 'sw-compare'), vp_png, rc_png]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    if proc.returncode != 0:
        raise Failure(f'sw-compare exited {proc.returncode}: {proc.stderr.strip()}')
    c = json.loads(proc.stdout)
    print(f'VolPack vs reference ray caster: PSNR {c["psnr"]:.2f} dB (min {VOLPACK_MIN_PSNR}), '
          f'masked {c["psnr_masked"]:.2f} dB over {c["masked_pixels"]} px (min '
          f'{VOLPACK_MIN_PSNR_MASKED})')
    check(c['masked_pixels'] > 1000, f'only {c["masked_pixels"]} pixels drawn: an empty image?')
    check(c['psnr'] is not None and c['psnr'] >= VOLPACK_MIN_PSNR,
          f'PSNR {c["psnr"]} dB < {VOLPACK_MIN_PSNR}; images in {work}')
    check(c['psnr_masked'] is not None and c['psnr_masked'] >= VOLPACK_MIN_PSNR_MASKED,
          f'masked PSNR {c["psnr_masked"]} dB < {VOLPACK_MIN_PSNR_MASKED}; images in {work}')


def sw_pool_bench(tools, work):
    del work  # it writes nothing
    text = run([os.path.join(tools, 'sw-pool-bench', 'sw-pool-bench'), '--runs', '20',
                '--task-us', '50', '--pause-us', '100'])
    m = re.search(r'run median ([0-9.]+) us, 90th percentile ([0-9.]+) us: (-?[0-9.]+) us '
                  r'beyond the task', text)
    check(m is not None, f'no "run median ... beyond the task" line in:\n{text}')
    # A run cannot end before its tasks: the median is at least the task length.
    check(float(m.group(1)) >= 50.0, f'run median {m.group(1)} us is shorter than its 50 us tasks')


KINDS = {'sw-bench': sw_bench, 'sw-compositor-bench': sw_compositor_bench,
         'sw-codec-bench': sw_codec_bench, 'sw-pool-bench': sw_pool_bench}


def main():
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('kind', choices=sorted(KINDS) + ['volpack'])
    p.add_argument('--tools-dir', required=True, help='build/<preset>/tools')
    p.add_argument('--work-dir', required=True, help='where outputs go (emptied first)')
    p.add_argument('--volpack-volume', default='/usr/share/doc/libvolpack1-dev/examples/'
                                                'brainsmall.den')
    args = p.parse_args()
    work = os.path.join(args.work_dir, args.kind)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    try:
        if args.kind == 'volpack':
            volpack(args.tools_dir, work, args.volpack_volume)
        else:
            KINDS[args.kind](args.tools_dir, work)
    except Failure as e:
        print(f'check_bench_smoke {args.kind}: FAIL: {e}', file=sys.stderr)
        return 1
    print(f'{args.kind}: ok')
    return 0


if __name__ == '__main__':
    sys.exit(main())
