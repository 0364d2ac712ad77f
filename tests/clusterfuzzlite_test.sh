#!/usr/bin/env bash
# fuzz:clusterfuzzlite-build: runs .clusterfuzzlite/build.sh here, with the
# environment OSS-Fuzz's builder gives it (Docker and the OSS-Fuzz images are
# not reachable on this machine), then checks what lands in $OUT: for every
# target the fuzzer, its seed corpus zip and options file (and a dictionary
# for the readers), and that each fuzzer runs its whole seed corpus.
#   clusterfuzzlite_test.sh SOURCE_DIR WORK_DIR
set -euo pipefail
source_dir="$1" base="$2"
rm -rf "$base"
mkdir -p "$base/src" "$base/work" "$base/out"
ln -s "$source_dir" "$base/src/octoguard"
export SRC="$base/src" WORK="$base/work" OUT="$base/out"
export CC=clang CXX=clang++
# OSS-Fuzz's flags for an ASan build (infra/base-images/base-clang, sanitizer "address").
flags="-O1 -fno-omit-frame-pointer -gline-tables-only -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION -fsanitize=address -fsanitize-address-use-after-scope -fsanitize=fuzzer-no-link"
export CFLAGS="$flags" CXXFLAGS="$flags" LIB_FUZZING_ENGINE="-fsanitize=fuzzer"
# Not part of OSS-Fuzz's environment: ccache for the rebuilds here (CMake reads it).
if command -v ccache >/dev/null; then export CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache; fi
bash "$source_dir/.clusterfuzzlite/build.sh"
status=0
targets="geometry scene_json trace_csv waypoints index_ops case_file monitor_motion"
# The URDF import's target is built when urdfdom, tinyxml2 and assimp are found (scripts/setup.sh).
if [ -e "$OUT/urdf.options" ] || grep -q "octoguard_fuzz_urdf:" "$WORK/octoguard-build/build.ninja"; then targets="$targets urdf"; fi
for t in $targets; do
  for f in "$t" "${t}_seed_corpus.zip" "$t.options"; do
    [ -s "$OUT/$f" ] || { echo "clusterfuzzlite: missing $OUT/$f"; status=1; }
  done
  case "$t" in scene_json|case_file|trace_csv|waypoints|urdf) [ -s "$OUT/$t.dict" ] || { echo "clusterfuzzlite: missing $OUT/$t.dict"; status=1; } ;; esac
  [ -x "$OUT/$t" ] || continue
  corpus="$WORK/corpus-$t"
  mkdir -p "$corpus"
  (cd "$corpus" && unzip -q -o "$OUT/${t}_seed_corpus.zip")
  n=$(ls "$corpus" | wc -l)
  # -runs=0: execute the seed corpus once and stop.
  if "$OUT/$t" -runs=0 -timeout=10 -rss_limit_mb=2048 "$corpus" > "$WORK/run-$t.log" 2>&1; then
    echo "clusterfuzzlite: $t built; its $n seed inputs ran without a finding ($(grep -Eo 'INITED cov: [0-9]+' "$WORK/run-$t.log" | head -1))"
  else
    echo "clusterfuzzlite: $t failed on its seed corpus:"; tail -20 "$WORK/run-$t.log"; status=1
  fi
done
[ "$status" = 0 ] && echo "clusterfuzzlite: build.sh built and packaged every fuzzer"
exit "$status"
