#!/usr/bin/env bash
# Runs the benchmark suite and rewrites docs/benchmarks.md.
#   scripts/bench.sh [--reps R]
set -euo pipefail
cd "$(dirname "$0")/.."
reps=5
if [ "${1:-}" = "--reps" ]; then reps="$2"; fi
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target octoguard_bench
out=docs/benchmarks.md
./build/release/bench/octoguard_bench scenarios/paper --reps "$reps" > "$out.tmp"
cat >> "$out.tmp" <<'TXT'

## Reading it, and what is open
Issue 6's targets are not met yet on this workspace: the octree's median cycle is several microseconds, not about
1 us, and naive is faster than the octree at the paper's 35 primitives (first table). The counters show where
the octree's time goes: about 70 primitive-versus-cell tests per cycle, each a certified capsule-to-cube distance,
against naive's 369 pair tests of which nearly all end at the bounding boxes. A profile agrees (callgrind,
2026-12-12, `valgrind --tool=callgrind octoguard run scenarios/paper/scene.json scenarios/paper/task3.csv -q`,
250 M instructions in all, trace parsing included): the certified distance queries take about 32 % (SegmentBox 16 %,
CoreDistance 7 %, PointBox 3 %, Scale 3 %, SupportOf 2 %), Octree::Update's own loop 15 %, the pair collection
10 %, neighbour finding 5.5 %, UpdateNbr 5.6 %. Next steps: an axis-aligned capsule-versus-cube test, and an
early accept when an end point of the core lies inside the cell.

## Not measured yet
This page covers the paper's own workspace and strategies. Still to come (issue 6, open): FCL and Bullet on the
same scenes after checking they report the same pairs; the crowded cell (8 arms, 1 000 and 10 000 static
primitives, spread and packed) and the slopes of cycle time in moving and static primitives; the paper's Fig. 5
(octree against naive as primitives are added near the arms, and the crossover); the split of time into
kinematics, primitive-primitive tests, primitive-node tests and neighbour finding; SVG plots; a summary against
the targets.
TXT
mv "$out.tmp" "$out"
echo "bench: wrote $out"
