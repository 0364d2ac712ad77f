
add_executable(octoguard_properties
  geometry_properties.cpp
)
target_link_libraries(octoguard_properties PRIVATE octoguard::io octoguard_catch_main rapidcheck rapidcheck_catch
  Catch2::Catch2 octoguard_warnings)
target_include_directories(octoguard_properties PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
# Campaign size comes from RC_PARAMS in the environment; the default run is small.
catch_discover_tests(octoguard_properties TEST_PREFIX "property:" PROPERTIES LABELS property
  FAIL_REGULAR_EXPRESSION "No.test.cases.matched"
  ENVIRONMENT "RC_PARAMS=max_success=300")

# Properties against the exact oracle (CGAL behind octoguard::oracle).
if(TARGET octoguard_oracle)
  add_executable(octoguard_oracle_properties oracle_properties.cpp)
  target_link_libraries(octoguard_oracle_properties PRIVATE octoguard::oracle octoguard_catch_main rapidcheck
    rapidcheck_catch Catch2::Catch2 octoguard_warnings)
  target_include_directories(octoguard_oracle_properties PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  catch_discover_tests(octoguard_oracle_properties TEST_PREFIX "property:" PROPERTIES LABELS property
    FAIL_REGULAR_EXPRESSION "No.test.cases.matched"
    ENVIRONMENT "RC_PARAMS=max_success=100")
endif()
