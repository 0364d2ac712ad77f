# Benchmarks: built with everything (so CI builds them), run by scripts/bench.sh,
# never by ctest.
add_executable(octoguard_bench paper_bench.cpp)
target_link_libraries(octoguard_bench PRIVATE octoguard::core octoguard_warnings)
target_include_directories(octoguard_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
