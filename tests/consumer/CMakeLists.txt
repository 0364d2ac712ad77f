# A project outside the octoguard tree: proves find_package(octoguard) gives
# both targets, the kernel (octoguard::core) and the file formats (octoguard::io).
cmake_minimum_required(VERSION 3.22)
project(octoguard_consumer LANGUAGES CXX)
find_package(octoguard 0.1 REQUIRED)
add_executable(octoguard_consumer main.cpp)
target_link_libraries(octoguard_consumer PRIVATE octoguard::core octoguard::io)
