#!/bin/bash -eu
# ClusterFuzzLite / OSS-Fuzz build of octoguard's fuzz targets. Uses the
# environment the builder gives: CC, CXX, CFLAGS, CXXFLAGS (sanitizers and
# coverage), LIB_FUZZING_ENGINE, SRC (the source at $SRC/octoguard), WORK
# (scratch) and OUT (results). Puts into $OUT, per target: the fuzzer, its
# <target>_seed_corpus.zip (fuzz/corpus/<target>), and for the readers its
# <target>.dict; every target gets <target>.options (timeout 10 s, 2 GB).
# Tested here by `fuzz:clusterfuzzlite-build` (tests/clusterfuzzlite_test.sh).
src="$SRC/octoguard"
build="$WORK/octoguard-build"
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_COMPILER="$CC" -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_C_FLAGS="$CFLAGS" -DCMAKE_CXX_FLAGS="$CXXFLAGS" -DCMAKE_CXX_FLAGS_RELEASE="-DNDEBUG" \
  -DOCTOGUARD_BUILD_TESTS=OFF -DOCTOGUARD_BUILD_CLI=OFF -DOCTOGUARD_BUILD_FUZZERS=ON \
  -DOCTOGUARD_LIB_FUZZING_ENGINE="$LIB_FUZZING_ENGINE"
targets=(geometry scene_json trace_csv waypoints index_ops case_file monitor_motion)
# The URDF import's target, when the image has urdfdom, tinyxml2 and assimp.
if grep -q "octoguard_fuzz_urdf:" "$build/build.ninja"; then targets+=(urdf); fi
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/octoguard_fuzz_}"
for t in "${targets[@]}"; do
  cp "$build/fuzz/octoguard_fuzz_$t" "$OUT/$t"
  (cd "$src/fuzz/corpus/$t" && zip -q -j "$OUT/${t}_seed_corpus.zip" ./*)
  dict=""
  case "$t" in
    scene_json|case_file) dict=json.dict ;;
    trace_csv|waypoints) dict=csv.dict ;;
    urdf) dict=urdf.dict ;;
  esac
  {
    echo "[libfuzzer]"
    echo "timeout = 10"
    echo "rss_limit_mb = 2048"
    if [ -n "$dict" ]; then echo "dict = $t.dict"; fi
  } > "$OUT/$t.options"
  if [ -n "$dict" ]; then cp "$src/fuzz/dict/$dict" "$OUT/$t.dict"; fi
done
echo "build.sh: ${#targets[@]} fuzzers in $OUT: ${targets[*]}"
