# The exact oracle: the only code that includes CGAL. Its header is plain C++.
find_package(CGAL REQUIRED)
add_library(octoguard_oracle STATIC oracle.cpp replay.cpp shrink.cpp)
add_library(octoguard::oracle ALIAS octoguard_oracle)
set_target_properties(octoguard_oracle PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it
target_include_directories(octoguard_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(octoguard_oracle PUBLIC octoguard::io PRIVATE CGAL::CGAL octoguard_warnings)
