#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the monitor on the
# paper's workspace (scenarios/paper) for its three tasks:
#   1. the left arm moves toward the box on the front table while the right arm
#      positions itself above the box on the right table (no collision);
#   2. as 1, but the left arm collides with the front table;
#   3. the right arm collides with the front table while grasping the box on it.
# For each: the first events and the summary. Exits non-zero only if a task
# does not end as the paper says (or on a build or input error).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target octoguard_cli
og=./build/release/src/cli/octoguard
d=scenarios/paper
status=0
titles=("" "the left arm moves toward the front box, the right arm above the right box (no collision expected)"
        "as task 1, but the left arm collides with the front table"
        "the right arm collides with the front table while grasping the box on it")
for t in 1 2 3; do
  echo
  echo "=== task $t: ${titles[$t]}"
  set +e
  "$og" run "$d/scene.json" "$d/task$t.csv" > "build/release/task$t.log"
  code=$?
  set -e
  grep '^cycle' "build/release/task$t.log" | head -3 || true
  n=$(grep -c '^cycle' "build/release/task$t.log" || true)
  [ "$n" -gt 3 ] && echo "  ... ($n event lines in build/release/task$t.log)"
  sed -n '/^summary:/,$p' "build/release/task$t.log"
  if [ "$t" = 1 ] && [ "$code" != 0 ]; then echo "task 1 should be collision-free"; status=1; fi
  if [ "$t" != 1 ] && ! grep -q 'first imminent collision: cycle .*table_front/top' "build/release/task$t.log"; then
    echo "task $t should collide with the front table"; status=1
  fi
done
exit $status
