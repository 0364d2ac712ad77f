#!/usr/bin/env bash
# The bounded exhaustive check as a campaign (proofs/README.md): runs a bound
# of octoguard_exhaustive in N shards in parallel (worlds numbered I modulo
# N), one log per shard in build/exhaustive/, and fails if any shard finds a
# failure or runs out of time. Shards of one bound may also run on separate
# machines: pass --shard-range to run only some of them here.
#   scripts/exhaustive.sh [--bound large|deep|quick] [--shards N] [--minutes M] [--shard-range A-B]
# Defaults: the large bound, 2 shards (one per core), no time budget.
set -euo pipefail
cd "$(dirname "$0")/.."
bound=large shards=2 minutes=0 range=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bound) bound="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --minutes) minutes="$2"; shift 2 ;;
    --shard-range) range="$2"; shift 2 ;;
    *) echo "exhaustive: unknown argument $1" >&2; exit 2 ;;
  esac
done
first=0 last=$((shards - 1))
if [ -n "$range" ]; then first="${range%-*}"; last="${range#*-}"; fi
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target octoguard_exhaustive octoguard_cli
bin=./build/release/tests/octoguard_exhaustive
out=build/exhaustive
mkdir -p "$out"
pids=()
for i in $(seq "$first" "$last"); do
  args=(--bound "$bound" --shard "$i/$shards" --case-out "$out/$bound-shard$i-failure.json")
  if [ "$minutes" != 0 ]; then args+=(--minutes "$minutes"); fi
  "$bin" "${args[@]}" > "$out/$bound-shard$i.log" 2>&1 &
  pids+=($!)
done
status=0
for k in "${!pids[@]}"; do
  i=$((first + k))
  if wait "${pids[$k]}"; then r=0; else r=$?; fi
  echo "exhaustive: shard $i/$shards: exit $r"
  grep -E '^exhaustive: [0-9]+ worlds|passed|FAILED|INCOMPLETE' "$out/$bound-shard$i.log" | sed 's/^/  /'
  [ "$r" = 0 ] || status=1
done
if [ "$status" = 0 ]; then echo "exhaustive: bound $bound, shards $first-$last of $shards: passed"; fi
exit "$status"
