# Benchmarks: built with everything (so CI builds them), run by scripts/bench.sh,
# never by ctest. The peers (FCL, Bullet) are optional: a missing package only
# leaves its column out. They are linked into the benchmark, never the library.
add_executable(octoguard_bench paper_bench.cpp scenes.cpp peer.cpp)
target_link_libraries(octoguard_bench PRIVATE octoguard::io octoguard_warnings)
target_include_directories(octoguard_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# The benchmark replaces the global operator new to count allocations
# (tests/support/counting_new.h); GCC 12 then reports inlined std::map nodes
# as a mismatched new/delete, a false positive (the replacement pairs them).
target_compile_options(octoguard_bench PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-mismatched-new-delete>)

find_package(fcl 0.7 QUIET)
if(fcl_FOUND)
  add_library(octoguard_peer_fcl STATIC peer_fcl.cpp)
  target_link_libraries(octoguard_peer_fcl PRIVATE octoguard::io fcl)
  target_link_libraries(octoguard_bench PRIVATE octoguard_peer_fcl)
  target_compile_definitions(octoguard_bench PRIVATE OCTOGUARD_HAVE_FCL=1)
  message(STATUS "octoguard: benchmark peer FCL ${fcl_VERSION}")
  # The fitted collision models' false alarms against the meshes (FCL's mesh BVH).
  if(TARGET octoguard_urdf)
    add_executable(octoguard_false_alarm false_alarm.cpp)
    target_link_libraries(octoguard_false_alarm PRIVATE octoguard_urdf octoguard::io fcl octoguard_warnings)
    target_include_directories(octoguard_false_alarm PRIVATE ${PROJECT_SOURCE_DIR}/src/io)
  endif()
endif()

# Bullet's double-precision build (Debian ships it beside the float one).
find_path(BULLET_INCLUDE bullet/btBulletCollisionCommon.h)
find_library(BULLET_COLLISION64 BulletCollision-float64)
find_library(BULLET_LINEARMATH64 LinearMath-float64)
if(BULLET_INCLUDE AND BULLET_COLLISION64 AND BULLET_LINEARMATH64)
  add_library(octoguard_peer_bullet STATIC peer_bullet.cpp)
  target_include_directories(octoguard_peer_bullet SYSTEM PRIVATE ${BULLET_INCLUDE}/bullet)
  target_compile_definitions(octoguard_peer_bullet PRIVATE BT_USE_DOUBLE_PRECISION)
  target_link_libraries(octoguard_peer_bullet PRIVATE octoguard::io ${BULLET_COLLISION64} ${BULLET_LINEARMATH64})
  target_link_libraries(octoguard_bench PRIVATE octoguard_peer_bullet)
  target_compile_definitions(octoguard_bench PRIVATE OCTOGUARD_HAVE_BULLET=1)
  message(STATUS "octoguard: benchmark peer Bullet (double precision)")
endif()
