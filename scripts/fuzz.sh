#!/usr/bin/env bash
# Runs the libFuzzer targets for a time budget (each target in turn).
#   scripts/fuzz.sh [--minutes M] [--target NAME]
# Targets: geometry, scene_json, trace_csv, waypoints, case_file, index_ops, monitor_motion, urdf (the readers run with
# their JSON, CSV or URDF dictionary, -timeout=10 and -rss_limit_mb=2048).
# Builds the 'fuzz' preset (clang, ASan + UBSan), copies the committed seed
# corpus into build/fuzz-work/NAME (new inputs stay there, out of git), and
# runs each target. A finding is written as build/fuzz-work/crash-* and the
# script exits non-zero. Prints a progress line every 30 s (executions, rate,
# elapsed and remaining time; the whole output is build/fuzz-work/NAME.log)
# and libFuzzer's final stats (executions per second).
set -euo pipefail
cd "$(dirname "$0")/.."
minutes=10
targets=(geometry scene_json trace_csv waypoints case_file index_ops monitor_motion urdf)
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --target) targets=("$2"); shift 2 ;;
    -h|--help) sed -n 2,11p "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
bash scripts/setup.sh
cmake --preset fuzz >/dev/null
for t in "${targets[@]}"; do
  cmake --build --preset fuzz --target "octoguard_fuzz_$t"
  work="build/fuzz-work/$t"
  mkdir -p "$work"
  cp -n "fuzz/corpus/$t/"* "$work/" 2>/dev/null || true
  seconds=$(( minutes * 60 ))
  echo "fuzz: $t for $minutes min ($(nproc) cores, clang $(clang++ --version | head -1 | sed 's/.*version //'))"
  dict=()
  case $t in
    scene_json|case_file) dict=(-dict=fuzz/dict/json.dict) ;;
    trace_csv|waypoints) dict=(-dict=fuzz/dict/csv.dict) ;;
    urdf) dict=(-dict=fuzz/dict/urdf.dict) ;;
  esac
  # Bounded: a hang (10 s per input) or 2 GB of memory is a finding too.
  log="build/fuzz-work/$t.log"
  "build/fuzz/fuzz/octoguard_fuzz_$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
      "${dict[@]}" -artifact_prefix="build/fuzz-work/crash-$t-" "$work" > "$log" 2>&1 &
  pid=$!
  # Progress every 30 s: executions (libFuzzer's latest status line), rate,
  # elapsed and remaining time.
  start=$(date +%s)
  while kill -0 "$pid" 2>/dev/null; do
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || break; sleep 1; done
    kill -0 "$pid" 2>/dev/null || break
    el=$(( $(date +%s) - start ))
    n=$(grep -aoE "^#[0-9]+" "$log" | tail -1 | tr -d '#')
    n=${n:-0}
    # libFuzzer reports its count at powers of two and at new inputs: "at least".
    echo "fuzz: $t ${el} s of ${seconds} s, at least ${n} executions (at least $(( n / (el > 0 ? el : 1) ))/s), $(( seconds > el ? seconds - el : 0 )) s left"
  done
  wait "$pid" || true
  grep -aE "^#[0-9]+.*(DONE|pulse)|^stat::|^Done|ERROR|SUMMARY|geometry_fuzz:|reader fuzz finding" "$log" || true
  if ls build/fuzz-work/crash-"$t"-* >/dev/null 2>&1; then
    echo "fuzz: $t FOUND a failing input: $(ls build/fuzz-work/crash-"$t"-*)"; exit 1
  fi
  echo "fuzz: $t no finding in $minutes min"
done
