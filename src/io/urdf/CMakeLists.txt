# URDF and SRDF import, target octoguard::urdf (docs/formats.md, "Robots from
# URDF"): urdfdom for the URDF, tinyxml2 for the SRDF and line numbers,
# assimp for collision meshes. Depends on the kernel; the kernel never
# depends on it.
add_library(octoguard_urdf STATIC
  urdf.cpp   # URDF and SRDF -> RobotSpec and compatible pairs
  mesh.cpp   # meshes (assimp) -> a primitive that holds every vertex
)
add_library(octoguard::urdf ALIAS octoguard_urdf)
set_target_properties(octoguard_urdf PROPERTIES EXPORT_NAME urdf POSITION_INDEPENDENT_CODE ON)
target_link_libraries(octoguard_urdf PUBLIC octoguard_core
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 assimp::assimp $<BUILD_INTERFACE:octoguard_warnings>)
target_include_directories(octoguard_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
octoguard_production_flags(octoguard_urdf)
