# File formats, target octoguard::io: the strict JSON reader, scene files,
# joint-angle traces, event reports, case files (docs/formats.md). Depends on the kernel,
# never the reverse.
add_library(octoguard_io STATIC
  json.cpp          # strict JSON with located errors
  scene_file.cpp    # scene files -> Scene
  scene_writer.cpp  # Scene -> scene file (octoguard import)
  trace.cpp         # CSV traces, streamed
  waypoints.cpp     # waypoint files -> traces (octoguard interpolate)
  report.cpp        # event text, JSON Lines, the report hash
  picture.cpp       # SVG pictures of a workspace (octoguard render)
  timing.cpp        # the cost model of the compute budget (octoguard budget, the benchmark)
  case_file.cpp     # counterexample case files, read and written (replayed by src/oracle)
)
add_library(octoguard::io ALIAS octoguard_io)
set_target_properties(octoguard_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(octoguard_io PUBLIC octoguard_core PRIVATE $<BUILD_INTERFACE:octoguard_warnings>)
octoguard_production_flags(octoguard_io)

# Robots from URDF (octoguard::urdf): on when urdfdom, tinyxml2 and assimp are
# found (scripts/setup.sh installs them); without them a scene that names a
# URDF is refused with a message saying so.
find_package(urdfdom QUIET)
find_package(tinyxml2 QUIET)
find_package(assimp QUIET)
if(urdfdom_FOUND AND tinyxml2_FOUND AND assimp_FOUND)
  add_subdirectory(urdf)
  target_link_libraries(octoguard_io PUBLIC octoguard_urdf)
  target_compile_definitions(octoguard_io PUBLIC OCTOGUARD_HAVE_URDF=1)
  set(OCTOGUARD_HAVE_URDF ON PARENT_SCOPE)
else()
  message(STATUS "octoguard: urdfdom, tinyxml2 or assimp not found: no URDF import (run scripts/setup.sh)")
  set(OCTOGUARD_HAVE_URDF OFF PARENT_SCOPE)
endif()
