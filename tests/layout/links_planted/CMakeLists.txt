# The negative control of the target-graph check: a kernel that links a JSON
# library and the oracle, and a file-format target that links CGAL. The
# configure succeeds only when octoguard_check_kernel_links names all three.
cmake_minimum_required(VERSION 3.22)
project(octoguard_links_planted NONE)
include(${CMAKE_CURRENT_SOURCE_DIR}/../kernel_boundary.cmake)
add_library(octoguard_warnings INTERFACE)
add_library(octoguard_core INTERFACE)
target_link_libraries(octoguard_core INTERFACE Eigen3::Eigen nlohmann_json::nlohmann_json octoguard_oracle
  $<BUILD_INTERFACE:octoguard_warnings>)
add_library(octoguard_io INTERFACE)
target_link_libraries(octoguard_io INTERFACE octoguard_core CGAL::CGAL)
octoguard_check_kernel_links(octoguard_core errors)
list(LENGTH errors n)
foreach(e IN LISTS errors)
  message(STATUS "${e}")
endforeach()
if(NOT n EQUAL 3)
  message(FATAL_ERROR "negative control: expected 3 forbidden links, found ${n}")
endif()
message(STATUS "negative control: the check found all 3 planted links")
