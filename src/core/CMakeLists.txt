# The production core: standard library and Eigen only.
add_library(octoguard_core STATIC
  primitive.cpp
  distance.cpp
  octree.cpp
  grid.cpp
  index.cpp
  region_octree.cpp
  json.cpp
  robot.cpp
  scene.cpp
  trace.cpp
  monitor.cpp
  report.cpp
)
add_library(octoguard::core ALIAS octoguard_core)
set_target_properties(octoguard_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(octoguard_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(octoguard_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:octoguard_warnings>)
target_link_libraries(octoguard_core PUBLIC $<BUILD_INTERFACE:octoguard_sanitize>)
# Bit-reproducible results: no fused multiply-add contraction.
target_compile_options(octoguard_core PRIVATE -ffp-contract=off)
if(OCTOGUARD_COVERAGE STREQUAL "gcov")
  target_compile_options(octoguard_core PRIVATE --coverage)
elseif(OCTOGUARD_COVERAGE STREQUAL "mcdc")
  target_compile_options(octoguard_core PRIVATE -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc)
endif()
target_compile_features(octoguard_core PUBLIC cxx_std_20)
