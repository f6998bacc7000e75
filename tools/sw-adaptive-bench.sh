#!/usr/bin/env bash
# The adaptive quality benchmark (a benchmark, not a test; docs/speed-vs-accuracy.md, "Adaptive
# quality"): sw-display --target-fps on the stereo desktop and the 5-wall stereo CAVE, the
# engine phantom on the rotation path (2 degrees a frame: the view always moves), every pipe
# 512x512 as in tools/sw-stereo-bench.sh, one compositor rank per pipe started here.
#
# Per configuration: first the free-running rate at both ends of the quality range (the rates a
# target can lie between), then, unless TARGETS is given, one target between them (their
# geometric mean), and the run with --target-fps: the achieved rate over the steady part (the
# frame starts of the second half of the frames, as sw-display's own summary counts it) against
# the target, and whether it is within 10 %.
#
# Usage: tools/sw-adaptive-bench.sh [BUILD_DIR] [extra sw-display flags...]
# Environment: FRAMES (default 120), RANGE (default 0.25:2), TARGETS_DESKTOP and TARGETS_CAVE
# (space-separated frames per second; default: the geometric mean of the two free rates).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
shift || true
frames=${FRAMES:-120}
range=${RANGE:-0.25:2}
low=${range%%:*}
high=${range##*:}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
display() {
  "$build/tools/sw-display/sw-display" --config "config/$1.toml" --volume synthetic:engine \
    --launch local --path rotation --pipe-size 512x512 --frames "$frames" "${@:2}" \
    > "$out/log" || { cat "$out/log" >&2; exit 1; }
}
printf '%-18s %6s %9s %9s %9s %9s %8s %s\n' config pipes "fps q=$low" "fps q=$high" target \
  achieved error "median quality per pipe"
for config in desktop-stereo cave-5wall-stereo; do
  display "$config" --quality "$low" --stats "$out/low.json"
  display "$config" --quality "$high" --stats "$out/high.json"
  fast=$(python3 -c "import json;print(json.load(open('$out/low.json'))['synced_fps'])")
  slow=$(python3 -c "import json;print(json.load(open('$out/high.json'))['synced_fps'])")
  var=TARGETS_${config%%-*}
  var=${var^^}
  targets=${!var:-$(python3 -c "print(f'{($fast * $slow) ** 0.5:.1f}')")}
  for target in $targets; do
    display "$config" --target-fps "$target" --quality-range "$range" --stats "$out/t.json" "$@"
    python3 - "$out/t.json" "$config" "$fast" "$slow" <<'PY'
import json, statistics, sys
s = json.load(open(sys.argv[1]))
a = s["adaptive"]
error = a["achieved_fps"] / a["target_fps"] - 1
pipes = len(s["per_frame"][0]["pipes"])
quality = " ".join(f"{v:.2f}" if v is not None else "-" for v in a["median_quality"].values())
print(f"{sys.argv[2]:18} {pipes:6d} {float(sys.argv[3]):9.1f} {float(sys.argv[4]):9.1f} "
      f"{a['target_fps']:9.1f} {a['achieved_fps']:9.1f} {100 * error:+7.1f}% "
      f"{'within 10%' if abs(error) <= 0.1 else 'MISSED'}  {quality}")
PY
  done
done
