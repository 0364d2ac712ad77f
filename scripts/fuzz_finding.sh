#!/usr/bin/env bash
# A fuzz finding becomes a regression, in one command (docs/fuzzing.md):
#   scripts/fuzz_finding.sh TARGET CRASH_FILE [NAME]
# 1. minimizes the input with libFuzzer (-minimize_crash, 60 s) while it still
#    fails, with the target's fuzzer from the 'fuzz' preset;
# 2. commits-ready: copies the smallest failing input into
#    fuzz/corpus/TARGET/<sha1> (the replay test fuzz:TARGET:replay then runs
#    it in every ctest run, and under ASan + UBSan in CI);
# 3. for monitor_motion and index_ops, whose findings are worlds and
#    operation sequences, replays the input once more to write its case file,
#    shrinks it with `octoguard reproduce --shrink`, and writes
#    tests/regression/NAME.json, which ctest's regression:NAME replays
#    (against the exact oracle, or for index_ops beside the reference index).
# Until the bug is fixed, fuzz:TARGET:replay and regression:NAME fail: that
# is the point. Fix the code, then both pass.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 2 ] || { sed -n 2,14p "$0"; exit 2; }
target="$1" crash="$2" name="${3:-$target-$(date +%Y%m%d-%H%M%S)}"
[ -f "$crash" ] || { echo "fuzz_finding: no such file: $crash" >&2; exit 2; }
[ -d "fuzz/corpus/$target" ] || { echo "fuzz_finding: unknown target $target (no fuzz/corpus/$target)" >&2; exit 2; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "octoguard_fuzz_$target" >/dev/null
fuzzer="build/fuzz/fuzz/octoguard_fuzz_$target"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$crash" "$work/input"
# -minimize_crash keeps only inputs that still fail; it exits 0 when done.
OCTOGUARD_FUZZ_CASE_OUT="$work/minimize-case.json" "$fuzzer" -minimize_crash=1 -max_total_time=60 -timeout=10 -rss_limit_mb=2048 -exact_artifact_path="$work/min" \
  "$work/input" > "$work/minimize.log" 2>&1 || true
small="$work/input"
if [ -s "$work/min" ] && [ "$(stat -c %s "$work/min")" -lt "$(stat -c %s "$small")" ]; then small="$work/min"; fi
sha=$(sha1sum "$small" | cut -c1-40)
cp "$small" "fuzz/corpus/$target/$sha"
echo "fuzz_finding: fuzz/corpus/$target/$sha ($(stat -c %s "$small") bytes, from $(stat -c %s "$crash"))"
if [ "$target" = "monitor_motion" ] || [ "$target" = "index_ops" ]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target octoguard_cli >/dev/null
  OCTOGUARD_FUZZ_CASE_OUT="$work/case.json" "$fuzzer" "$small" > "$work/replay.log" 2>&1 || true
  if [ -s "$work/case.json" ]; then
    ./build/release/src/cli/octoguard reproduce "$work/case.json" --shrink "tests/regression/$name.json" || true
    echo "fuzz_finding: tests/regression/$name.json (ctest -R regression:$name)"
  else
    echo "fuzz_finding: the input no longer fails (already fixed?): no case file written"
  fi
fi
