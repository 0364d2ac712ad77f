# Each fuzz target is built twice: as a plain executable that replays its
# corpus (every compiler, run by the default ctest), and, with clang and
# OCTOGUARD_BUILD_FUZZERS=ON, as a libFuzzer binary with ASan + UBSan.
set(OCTOGUARD_FUZZ_TARGETS geometry scene_json trace_csv index_ops waypoints)
if(TARGET octoguard_oracle)
  list(APPEND OCTOGUARD_FUZZ_TARGETS case_file monitor_motion)  # both judge with the exact oracle
endif()
if(TARGET octoguard_urdf)
  list(APPEND OCTOGUARD_FUZZ_TARGETS urdf)  # the URDF import (urdfdom, tinyxml2, assimp found)
endif()
find_package(nlohmann_json 3 REQUIRED)

foreach(name IN LISTS OCTOGUARD_FUZZ_TARGETS)
  add_executable(octoguard_fuzz_${name}_replay ${name}_fuzz.cpp replay_main.cpp)
  target_link_libraries(octoguard_fuzz_${name}_replay PRIVATE octoguard::io nlohmann_json::nlohmann_json octoguard_warnings)
  if(name STREQUAL "case_file" OR name STREQUAL "monitor_motion")
    target_link_libraries(octoguard_fuzz_${name}_replay PRIVATE octoguard::oracle)
  elseif(name STREQUAL "index_ops" AND TARGET octoguard_oracle)
    # A finding is written as a case file (the oracle library's format).
    target_link_libraries(octoguard_fuzz_${name}_replay PRIVATE octoguard::oracle)
    target_compile_definitions(octoguard_fuzz_${name}_replay PRIVATE OCTOGUARD_FUZZ_HAVE_ORACLE)
  endif()
  target_include_directories(octoguard_fuzz_${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(name STREQUAL "monitor_motion")
    # GCC 12 under ASan (-O1) reports Eigen's assignment of Mat3::Identity()
    # as maybe-uninitialized here: a false positive (the matrix is written
    # whole before it is read).
    target_compile_options(octoguard_fuzz_${name}_replay PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  endif()
  add_test(NAME fuzz:${name}:replay
    COMMAND octoguard_fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz:${name}:replay PROPERTIES LABELS fuzz PASS_REGULAR_EXPRESSION "no finding")

  if(OCTOGUARD_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "OCTOGUARD_BUILD_FUZZERS needs clang (use the 'fuzz' preset)")
    endif()
    add_executable(octoguard_fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(octoguard_fuzz_${name} PRIVATE octoguard::io nlohmann_json::nlohmann_json)
    if(name STREQUAL "case_file" OR name STREQUAL "monitor_motion")
      target_link_libraries(octoguard_fuzz_${name} PRIVATE octoguard::oracle)
    elseif(name STREQUAL "index_ops" AND TARGET octoguard_oracle)
      target_link_libraries(octoguard_fuzz_${name} PRIVATE octoguard::oracle)
      target_compile_definitions(octoguard_fuzz_${name} PRIVATE OCTOGUARD_FUZZ_HAVE_ORACLE)
    endif()
    target_include_directories(octoguard_fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    if(OCTOGUARD_LIB_FUZZING_ENGINE STREQUAL "")
      target_compile_options(octoguard_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
      target_link_options(octoguard_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    else()  # OSS-Fuzz / ClusterFuzzLite: its flags in CXXFLAGS, its engine at link time
      separate_arguments(engine UNIX_COMMAND "${OCTOGUARD_LIB_FUZZING_ENGINE}")
      target_link_options(octoguard_fuzz_${name} PRIVATE ${engine})
    endif()
  endif()
endforeach()

# The planted-bug control of index_ops: with OCTOGUARD_FUZZ_PLANTED set, the
# octree's update skips edge and corner neighbours; replaying the committed
# corpus must find it (the replay aborts with the finding; the shell keeps
# the abort from failing the test, the expression decides).
add_test(NAME fuzz:index_ops:negative:planted-bug-found-by-the-corpus
  COMMAND sh -c "OCTOGUARD_FUZZ_PLANTED=1 $<TARGET_FILE:octoguard_fuzz_index_ops_replay> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/index_ops 2>&1; exit 0")
set_tests_properties(fuzz:index_ops:negative:planted-bug-found-by-the-corpus PROPERTIES LABELS fuzz
  PASS_REGULAR_EXPRESSION "fuzz finding: op [0-9]+, (octree|rebuild|reinsert)" FAIL_REGULAR_EXPRESSION "no finding")

# Its finding as a case file (property X1): `octoguard reproduce` replays it
# beside the reference and diverges, and --shrink keeps the divergence.
if(TARGET octoguard_oracle AND TARGET octoguard_cli)
  set(ip_case ${CMAKE_CURRENT_BINARY_DIR}/index_ops-planted.case.json)
  add_test(NAME fuzz:index_ops:negative:planted-case-file-reproduces-and-shrinks
    COMMAND sh -c "rm -f ${ip_case}; OCTOGUARD_FUZZ_PLANTED=1 OCTOGUARD_FUZZ_CASE_OUT=${ip_case} $<TARGET_FILE:octoguard_fuzz_index_ops_replay> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/index_ops >/dev/null 2>&1; $<TARGET_FILE:octoguard_cli> reproduce ${ip_case} --shrink ${ip_case}.small.json; exit 0")
  set_tests_properties(fuzz:index_ops:negative:planted-case-file-reproduces-and-shrinks PROPERTIES LABELS fuzz
    PASS_REGULAR_EXPRESSION "property X1(.|\n)*first divergence at cycle [0-9]+: the index's invariants fail(.|\n)*shrunk case diverges at cycle [0-9]+: the index's invariants fail")
endif()

# The waypoints target's checks have teeth: with limits 10 % tighter than the
# interpolation's, the corpus is caught moving too fast.
add_test(NAME fuzz:waypoints:negative:tighter-limits-are-caught
  COMMAND sh -c "OCTOGUARD_FUZZ_PLANTED=1 $<TARGET_FILE:octoguard_fuzz_waypoints_replay> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/waypoints 2>&1; exit 0")
set_tests_properties(fuzz:waypoints:negative:tighter-limits-are-caught PROPERTIES LABELS fuzz
  PASS_REGULAR_EXPRESSION "fuzz finding: row [0-9]+: .* moves faster than its (velocity limit|speed bound)" FAIL_REGULAR_EXPRESSION "no finding")

# The planted-bug control of monitor_motion (the same planted update bug, in
# the monitor's octree): replaying the committed corpus must find it.
if(TARGET octoguard_fuzz_monitor_motion_replay)
  add_test(NAME fuzz:monitor_motion:negative:planted-bug-found-by-the-corpus
    COMMAND sh -c "OCTOGUARD_FUZZ_PLANTED=1 OCTOGUARD_FUZZ_CASE_OUT=${CMAKE_CURRENT_BINARY_DIR}/monitor_motion-planted.case.json $<TARGET_FILE:octoguard_fuzz_monitor_motion_replay> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/monitor_motion 2>&1; exit 0")
  set_tests_properties(fuzz:monitor_motion:negative:planted-bug-found-by-the-corpus PROPERTIES LABELS fuzz
    PASS_REGULAR_EXPRESSION "reader fuzz finding: cycle [0-9]+: .*case file" FAIL_REGULAR_EXPRESSION "no finding")
endif()
