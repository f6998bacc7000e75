#!/usr/bin/env bash
# The stereo frame-rate benchmark (a benchmark, not a test): sw-display on the desktop
# stereo, the 2x2 stereo powerwall and the 4-wall stereo CAVE, every pipe 512x512, the
# paper's rotation path (90 frames, 2 degrees), one compositor rank per pipe started here,
# and the synced frame rate with the per-stage breakdown and the work culling and screen
# windows saved. Usage: tools/sw-stereo-bench.sh [BUILD_DIR] [extra sw-display flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
shift || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for config in desktop-stereo powerwall-2x2-stereo cave-4wall-stereo; do
  "$build/tools/sw-display/sw-display" --config "config/$config.toml" --volume synthetic:engine \
    --launch local --frames 90 --path rotation --pipe-size 512x512 --stats "$out/$config.json" "$@" \
    > "$out/$config.log"
done
python3 - "$out" <<'PY'
import json, statistics, sys
out = sys.argv[1]
print(f"{'config':22} {'pipes':>5} {'fps':>6} {'frame ms':>9} {'composite':>9} {'round trip':>10} "
      f"{'decode':>6} {'warp':>6} {'skew':>6} {'culled':>7} {'rows saved':>10}")
for config in ["desktop-stereo", "powerwall-2x2-stereo", "cave-4wall-stereo"]:
    s = json.load(open(f"{out}/{config}.json"))
    frames = s["per_frame"]
    def slowest(key):
        return statistics.median(max([p[key] for p in f["pipes"] if p["status"] == "fresh"] or [0])
                                 for f in frames)
    pipes = len(frames[0]["pipes"])
    saved = 1 - s["composited_rows"] / s["plan_rows"] if s["plan_rows"] else 0
    print(f"{config:22} {pipes:5d} {s['synced_fps']:6.1f} {s['median_frame_ms']:9.1f} "
          f"{slowest('composite_ms'):9.1f} {slowest('round_trip_ms'):10.1f} {slowest('decode_ms'):6.1f} "
          f"{slowest('warp_ms'):6.1f} {s['median_skew_ms']:6.1f} "
          f"{100 * s['culled_pipe_frames'] / s['pipe_frames']:6.0f}% {100 * saved:9.0f}%")
PY
