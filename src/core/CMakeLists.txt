# The real-time kernel, target octoguard::core: standard library and Eigen
# only, no file formats, no I/O (docs/architecture.md). The rule is checked
# at configure time and by the test layout:kernel-boundary
# (tests/layout/kernel_boundary.cmake).
add_library(octoguard_core STATIC
  geometry/primitive.cpp      # primitives, poses
  geometry/distance.cpp       # distances, overlap tests, displacement bounds
  index/octree.cpp            # the N-objects octree (paper Section III)
  index/grid.cpp              # the uniform-grid alternative
  index/index.cpp             # Index: one interface over every strategy
  index/region_octree.cpp     # the region octree of the paper's comparison
  monitor/robot.cpp           # forward kinematics, speed bounds
  monitor/safety.cpp          # safety buffer and minimum edge (Section IV)
  monitor/monitor.cpp         # the monitor step
)
add_library(octoguard::core ALIAS octoguard_core)
set_target_properties(octoguard_core PROPERTIES EXPORT_NAME core POSITION_INDEPENDENT_CODE ON)
target_include_directories(octoguard_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(octoguard_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:octoguard_warnings>)
target_link_libraries(octoguard_core PUBLIC $<BUILD_INTERFACE:octoguard_sanitize>)
octoguard_production_flags(octoguard_core)
target_compile_features(octoguard_core PUBLIC cxx_std_20)
