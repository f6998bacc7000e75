#!/usr/bin/env bash
# run_fuzzer.sh EXE CORPUS SCRATCH MAX_LEN SECONDS [--keep] [LIBFUZZER FLAGS...]
# Runs every input of CORPUS once through the fuzz target EXE, then fuzzes for SECONDS with
# the bounds of docs/fuzzing.md. New inputs go to SCRATCH/new, never into the committed
# corpus; SCRATCH is emptied first unless --keep (tools/fuzz.sh keeps it, to resume a long
# run). A crash leaves its input as SCRATCH/crash-* (or leak-, timeout-, oom-, slow-unit-)
# and the script fails with libFuzzer's status. The ctest fuzz tests call this.
set -euo pipefail
exe=$1 corpus=$2 scratch=$3 max_len=$4 seconds=$5
shift 5
if [[ ${1:-} == --keep ]]; then
  shift
else
  rm -rf "$scratch"
fi
mkdir -p "$scratch/new"
exec "$exe" -max_len="$max_len" -rss_limit_mb=2048 -timeout=10 -max_total_time="$seconds" \
  -print_final_stats=1 -artifact_prefix="$scratch/" "$@" "$scratch/new" "$corpus"
