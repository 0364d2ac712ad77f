
# Catch's main, compiled once and shared by every test executable.
add_library(octoguard_catch_main OBJECT catch_main.cpp)
target_link_libraries(octoguard_catch_main PUBLIC Catch2::Catch2 PRIVATE octoguard_sanitize)

add_executable(octoguard_unit_tests
  geometry_test.cpp
  index_test.cpp
)
target_link_libraries(octoguard_unit_tests PRIVATE octoguard::core octoguard_catch_main Catch2::Catch2 octoguard_warnings)
target_include_directories(octoguard_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(octoguard_unit_tests TEST_PREFIX "unit:" PROPERTIES LABELS unit)

# Replaces global operator new: its own executable.
add_executable(octoguard_alloc_tests alloc_test.cpp)
target_link_libraries(octoguard_alloc_tests PRIVATE octoguard::core octoguard_catch_main Catch2::Catch2 octoguard_warnings)
catch_discover_tests(octoguard_alloc_tests TEST_PREFIX "unit:" PROPERTIES LABELS unit)

# find_package(octoguard) from a separate project against the installed tree.
add_test(NAME consumer:install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer_prefix)
add_test(NAME consumer:configure
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${CMAKE_CURRENT_BINARY_DIR}/consumer_build
          -G Ninja -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/consumer_prefix
          -DCMAKE_BUILD_TYPE=Release)
add_test(NAME consumer:build COMMAND ${CMAKE_COMMAND} --build ${CMAKE_CURRENT_BINARY_DIR}/consumer_build)
add_test(NAME consumer:run COMMAND ${CMAKE_CURRENT_BINARY_DIR}/consumer_build/octoguard_consumer)
set_tests_properties(consumer:install PROPERTIES FIXTURES_SETUP consumer_installed LABELS consumer)
set_tests_properties(consumer:configure PROPERTIES FIXTURES_REQUIRED consumer_installed FIXTURES_SETUP consumer_configured LABELS consumer)
set_tests_properties(consumer:build PROPERTIES FIXTURES_REQUIRED consumer_configured FIXTURES_SETUP consumer_built LABELS consumer)
set_tests_properties(consumer:run PROPERTIES FIXTURES_REQUIRED consumer_built LABELS consumer
  PASS_REGULAR_EXPRESSION "consumer: distance 1 m")
if(OCTOGUARD_SANITIZE)
  # The installed static library carries sanitizer objects; the consumer
  # would need the same flags. The consumer check runs in the plain build.
  set_tests_properties(consumer:install consumer:configure consumer:build consumer:run PROPERTIES DISABLED TRUE)
endif()
