# File formats, target octoguard::io: the strict JSON reader, scene files,
# joint-angle traces, event reports (docs/formats.md). Depends on the kernel,
# never the reverse.
add_library(octoguard_io STATIC
  json.cpp          # strict JSON with located errors
  scene_file.cpp    # scene files -> Scene
  trace.cpp         # CSV traces, streamed
  report.cpp        # event text, JSON Lines, the report hash
)
add_library(octoguard::io ALIAS octoguard_io)
set_target_properties(octoguard_io PROPERTIES EXPORT_NAME io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(octoguard_io PUBLIC octoguard_core PRIVATE $<BUILD_INTERFACE:octoguard_warnings>)
octoguard_production_flags(octoguard_io)
