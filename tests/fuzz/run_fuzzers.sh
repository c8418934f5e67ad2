#!/usr/bin/env bash
# Runs every loader's fuzz target for SECONDS each, two at a time, on a corpus kept in
# BUILD/corpus (seeded from the test data and the samples on the first run). Prints each
# target's executions; exits 1 when any target found an input that crashes, hangs, leaks
# an exception other than core::InputError or trips a sanitizer (saved under BUILD/findings).
#   tests/fuzz/run_fuzzers.sh BUILD SECONDS
# FUZZ_RUNS=N runs each target for N executions instead (no time limit), FUZZ_PARALLEL how many
# targets run at once (default 2), FUZZ_MAX_LEN the longest input tried (default 8192 bytes:
# longer ones find nothing new in these readers and slow every execution down).
set -uo pipefail
build=$1
seconds=${2:-60}
parallel=${FUZZ_PARALLEL:-2}
limit=(-max_total_time="$seconds")
[ -n "${FUZZ_RUNS:-}" ] && limit=(-runs="$FUZZ_RUNS")
src=$(cd "$(dirname "$0")/../.." && pwd)
bin="$build/tests/fuzz"
mkdir -p "$build/findings"

seed() {  # seed TARGET FILES...
  local dir="$build/corpus/$1"; shift
  [ -d "$dir" ] && return
  mkdir -p "$dir"
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$dir/"; done
}
for ext in obj off ply stl; do
  seed "mesh_$ext" "$src"/tests/data/good_meshes/*."$ext" "$src"/tests/data/bad_meshes/*."$ext" \
    "$src"/tests/data/regressions/*."$ext" "$src"/resources/samples/*."$ext"
done
seed project "$src"/tests/fuzz/seeds/*.cwk "$src"/tests/data/regressions/*.cwk
seed library "$src"/tests/fuzz/seeds/*.cwlib
seed svg "$src"/tests/data/svg/*.svg
seed sizing "$src"/tests/fuzz/seeds/*.sizing "$src"/tests/fuzz/seeds/*.sizing.json
seed stroke "$src"/tests/fuzz/seeds/*.stroke.json
seed region "$src"/tests/fuzz/seeds/*.region.json

run() {  # run TARGET: one target, its figures into BUILD/fuzz-TARGET.log
  "$bin/fuzz_$1" "$build/corpus/$1" "${limit[@]}" -max_len="${FUZZ_MAX_LEN:-8192}" -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$build/findings/$1-" -print_final_stats=1 >"$build/fuzz-$1.log" 2>&1
}
targets=(mesh_obj mesh_ply mesh_off mesh_stl project library svg sizing stroke region)  # the slowest first
for ((i = 0; i < ${#targets[@]}; i += parallel)); do
  for ((j = i; j < i + parallel && j < ${#targets[@]}; ++j)); do run "${targets[j]}" & done
  wait
done

status=0
for t in "${targets[@]}"; do
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$build/fuzz-$t.log" | grep -o '[0-9]*$')
  found=$(ls "$build/findings" | grep -c "^$t-")
  took=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$build/fuzz-$t.log" | grep -o '[0-9]* second' | grep -o '[0-9]*')
  printf '%-10s %10s executions in %s s, %s finding(s)\n' "$t" "${runs:-?}" "${took:-$seconds}" "$found"
  if [ "$found" -gt 0 ]; then
    status=1
    grep -m3 -E 'ERROR|SUMMARY' "$build/fuzz-$t.log" | sed 's/^/    /'
  fi
done
exit $status
