#!/usr/bin/env bash
# tools/fuzz.sh TARGET MINUTES [LIBFUZZER FLAGS...]: one long fuzzing run (docs/fuzzing.md).
# Configures and builds the fuzz preset if needed (build/fuzz), then fuzzes TARGET for MINUTES
# over its committed corpus, tests/fuzz/corpus/TARGET/. New inputs are kept in a scratch
# folder (SW_FUZZ_SCRATCH, default build/fuzz/long-runs/TARGET), so a second run goes on
# from where the first stopped; the committed corpus is never written. Prints what it found
# and how to turn a crash into a regression input. `tools/fuzz.sh --list` names the targets.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=build/fuzz/tests/fuzz/fuzz_targets.txt
usage() { echo "usage: tools/fuzz.sh TARGET MINUTES [LIBFUZZER FLAGS...] | --list" >&2; exit 1; }

[[ -f $targets ]] || cmake --preset fuzz >/dev/null
if [[ ${1:-} == --list ]]; then cut -d' ' -f1 "$targets"; exit 0; fi
[[ $# -ge 2 ]] || usage
target=$1 minutes=$2
shift 2
[[ $minutes =~ ^[0-9]+$ && $minutes -gt 0 ]] ||
  { echo "tools/fuzz.sh: MINUTES: expected a positive whole number, got '$minutes'" >&2; exit 1; }
max_len=$(awk -v t="$target" '$1 == t { print $2 }' "$targets")
[[ -n $max_len ]] ||
  { echo "tools/fuzz.sh: TARGET: expected one of $(cut -d' ' -f1 "$targets" | tr '\n' ' ')got '$target'" >&2; exit 1; }

cmake --build build/fuzz --target "$target" -j2
scratch=${SW_FUZZ_SCRATCH:-build/fuzz/long-runs/$target}
status=0
tests/fuzz/run_fuzzer.sh "build/fuzz/tests/fuzz/$target" "tests/fuzz/corpus/$target" \
  "$scratch" "$max_len" $((minutes * 60)) --keep "$@" || status=$?

echo
echo "tools/fuzz.sh: $target ran $minutes min, exit status $status;" \
  "$(find "$scratch/new" -type f | wc -l) inputs in $scratch/new"
shopt -s nullglob
found=("$scratch"/crash-* "$scratch"/leak-* "$scratch"/timeout-* "$scratch"/oom-*)
if ((${#found[@]})); then
  echo "Findings (reproduce with: build/fuzz/tests/fuzz/$target FILE):"
  printf '  %s\n' "${found[@]}"
  echo "To keep one as a regression input once it is fixed:"
  echo "  cp FILE tests/fuzz/corpus/$target/regression-WHAT   # WHAT: the bug, in a few words"
  echo "  then add it in the commit that fixes the bug (docs/fuzzing.md, 'A crash')."
fi
exit "$status"
