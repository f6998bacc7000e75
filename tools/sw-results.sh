#!/usr/bin/env bash
# tools/sw-results.sh [OUT]: every table and chart behind the README's "Results" from this
# checkout, in one run (a benchmark, not a test): the speed/accuracy sweep with its peers
# (VolPack and VTK's CPU ray caster, docs/speed-vs-accuracy.md) and all of the paper's
# experiments (docs/benchmarks.md, "The paper's experiments"). Installs the Debian packages the
# peers need, builds the release programs, and writes into OUT (default results/):
#   trade.json, trade.md, trade.png    sw-bench trade --peers and its Pareto plot
#   paper/                             sw-bench paper --all: JSON, markdown and PNG per figure
# It prints the wall time of each phase and of the whole, which issue 11 asks to stay under 30
# minutes on the 2-core machine from a fresh clone.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results}
start=$SECONDS
phase() {
  local name=$1 begin=$SECONDS
  shift
  "$@"
  echo "tools/sw-results.sh: $name took $((SECONDS - begin)) s" >&2
}
phase "installing packages" tools/install-deps.sh --peers
phase "building" bash -c 'cmake --preset release >/dev/null && cmake --build --preset release -j2'
mkdir -p "$out"
bench=build/release/tools/sw-bench/sw-bench
phase "sw-bench trade --peers" "$bench" trade --peers --json "$out/trade.json" \
  --markdown "$out/trade.md"
phase "the Pareto plot" /usr/bin/python3 tools/plot_trade.py "$out/trade.json" "$out/trade.png"
phase "sw-bench paper --all" "$bench" paper --all --out "$out/paper"
echo "tools/sw-results.sh: everything took $((SECONDS - start)) s; results in $out/" >&2
