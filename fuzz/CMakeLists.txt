# Each fuzz target is built twice: as a plain executable that replays its
# corpus (every compiler, run by the default ctest), and, with clang and
# OCTOGUARD_BUILD_FUZZERS=ON, as a libFuzzer binary with ASan + UBSan.
set(OCTOGUARD_FUZZ_TARGETS geometry scene_json trace_csv index_ops)
if(TARGET octoguard_oracle)
  list(APPEND OCTOGUARD_FUZZ_TARGETS case_file)
endif()
find_package(nlohmann_json 3 REQUIRED)

foreach(name IN LISTS OCTOGUARD_FUZZ_TARGETS)
  add_executable(octoguard_fuzz_${name}_replay ${name}_fuzz.cpp replay_main.cpp)
  target_link_libraries(octoguard_fuzz_${name}_replay PRIVATE octoguard::io nlohmann_json::nlohmann_json octoguard_warnings)
  if(name STREQUAL "case_file")
    target_link_libraries(octoguard_fuzz_${name}_replay PRIVATE octoguard::oracle)
  endif()
  target_include_directories(octoguard_fuzz_${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  add_test(NAME fuzz:${name}:replay
    COMMAND octoguard_fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz:${name}:replay PROPERTIES LABELS fuzz PASS_REGULAR_EXPRESSION "no finding")

  if(OCTOGUARD_BUILD_FUZZERS)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "OCTOGUARD_BUILD_FUZZERS needs clang (use the 'fuzz' preset)")
    endif()
    add_executable(octoguard_fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(octoguard_fuzz_${name} PRIVATE octoguard::io nlohmann_json::nlohmann_json)
    if(name STREQUAL "case_file")
      target_link_libraries(octoguard_fuzz_${name} PRIVATE octoguard::oracle)
    endif()
    target_include_directories(octoguard_fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_options(octoguard_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_link_options(octoguard_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endif()
endforeach()
