#!/usr/bin/env bash
# Runs the benchmark suite and rewrites docs/benchmarks.md and its plots
# (docs/bench/*.svg, from the data in docs/bench/*.dat).
#   scripts/bench.sh [--reps R] [--quick]
# --quick: fewer cycles (a smoke run, about 15 s); the default takes about 2 minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
reps=9
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) reps="$2"; shift 2 ;;
    --quick) extra+=(--quick); shift ;;
    *) echo "bench: unknown argument $1" >&2; exit 2 ;;
  esac
done
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release --target octoguard_bench octoguard_cli
if cmake --build --preset release --target help | grep -q octoguard_false_alarm; then
  cmake --build --preset release --target octoguard_false_alarm
fi
# The Python module, when this tree builds it (bench/python_overhead.py).
if cmake --build --preset release --target help | grep -q octoguard_python; then
  cmake --build --preset release --target octoguard_python
fi
bin=./build/release/bench/octoguard_bench
mkdir -p docs/bench
shares=build/release/bench/shares.md
: > "$shares"
if command -v valgrind >/dev/null && command -v callgrind_annotate >/dev/null; then
  echo "bench: profiling the octree with callgrind"
  cols=()
  # mode, cycles in the run, column title
  for spec in "--profile|6300|paper, tasks as recorded" "--profile-moving|6300|paper, every link moving" \
              "--profile-crowded|400|crowded, 1 000 spread statics, every link moving"; do
    IFS='|' read -r mode cycles title <<<"$spec"
    cg=build/release/bench/callgrind${mode}.out
    valgrind --tool=callgrind --callgrind-out-file="$cg" "$bin" scenarios/paper "$mode" >/dev/null 2>&1
    python3 scripts/callgrind_shares.py "$cg" "$cycles" "$title" > "$cg.col"
    cols+=("$cg.col")
  done
  python3 scripts/shares_table.py "${cols[@]}" > "$shares"
fi
echo "bench: timing (reps $reps)"
out=docs/benchmarks.md
"$bin" scenarios/paper --reps "$reps" --data docs/bench --shares "$shares" "${extra[@]}" > "$out.tmp"
echo "bench: memory against trace length"
python3 scripts/bench_memory.py ./build/release/src/cli/octoguard build/release/bench/memory "${extra[@]}" >> "$out.tmp"
if [ -d build/release/python/octoguard ]; then
  echo "bench: the Python module against the C++ loop"
  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py "${extra[@]}" >> "$out.tmp"
fi
if [ -x ./build/release/bench/octoguard_false_alarm ]; then
  echo "bench: false alarms of the fitted models against the meshes (FCL)"
  { echo; ./build/release/bench/octoguard_false_alarm "${extra[@]}"; } >> "$out.tmp"
fi
if [ -f docs/bench/notes.md ]; then cat docs/bench/notes.md >> "$out.tmp"; fi
# The page: its title, the guide to the workloads and tables
# (docs/bench/guide.md, by hand), the commit measured, then the generated
# part; prose lines wrapped (scripts/mdwrap.py), tables kept whole.
commit="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if ! git diff --quiet HEAD -- src include bench 2>/dev/null; then commit="$commit with uncommitted changes to src, include or bench"; fi
{
  head -n 1 "$out.tmp"
  echo
  cat docs/bench/guide.md
  echo
  echo "## The run"
  echo
  echo "Measured on commit $commit, $(date -u +%Y-%m-%d)."
  echo
  tail -n +3 "$out.tmp"
} > "$out.tmp2"
rm "$out.tmp"
/usr/bin/python3 scripts/mdwrap.py "$out.tmp2"
mv "$out.tmp2" "$out"
if command -v gnuplot >/dev/null; then
  (cd docs/bench && gnuplot ../../bench/plots.gp)
  echo "bench: plots in docs/bench/*.svg"
else
  echo "bench: gnuplot missing, no plots" >&2
fi
echo "bench: wrote $out"
