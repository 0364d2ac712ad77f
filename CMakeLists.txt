cmake_minimum_required(VERSION 3.22)
project(octoguard VERSION 0.1.0 DESCRIPTION "Real-time robot arm collision monitor (N-objects octree)" LANGUAGES CXX)

set(OCTOGUARD_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(OCTOGUARD_TOP_LEVEL ON)
endif()

option(OCTOGUARD_BUILD_TESTS "Build unit tests, properties and fuzz replays" ${OCTOGUARD_TOP_LEVEL})
option(OCTOGUARD_BUILD_CLI "Build the octoguard command" ${OCTOGUARD_TOP_LEVEL})
option(OCTOGUARD_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(OCTOGUARD_BUILD_ORACLE "Build the exact oracle (CGAL) and `octoguard reproduce`" ${OCTOGUARD_TOP_LEVEL})
option(OCTOGUARD_BUILD_PYTHON "Build the Python module (pybind11; docs/python.md)" ${OCTOGUARD_TOP_LEVEL})
option(OCTOGUARD_WERROR "Treat warnings as errors (CI)" OFF)
option(OCTOGUARD_SANITIZE "Build everything with ASan + UBSan, no recovery" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Testing must be enabled before find_package(CGAL), which otherwise declares
# BUILD_TESTING OFF (see docs/conventions.md, "Build traps").
if(OCTOGUARD_TOP_LEVEL AND OCTOGUARD_BUILD_TESTS)
  include(CTest)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Flags live on an interface target that our own targets link privately;
# nothing touches the global CMAKE_CXX_FLAGS.
add_library(octoguard_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false positive on std::string concatenation
# at -O3 (GCC bug 105329); it is not a finding in our code.
target_compile_options(octoguard_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${OCTOGUARD_WERROR}>:-Werror>)
add_library(octoguard_sanitize INTERFACE)
if(OCTOGUARD_SANITIZE)
  # -O1: ASan's recommended level; at -O0 Eigen's uninlined code makes the
  # differential tests 5x slower. Debug assertions stay on (no NDEBUG).
  target_compile_options(octoguard_sanitize INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  target_link_options(octoguard_sanitize INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# Structural coverage of the production code (scripts/evidence.py): only
# octoguard_core and octoguard_io are instrumented
# (octoguard_production_flags below); every executable links the runtime. gcov: g++ --coverage, read by gcovr (line, branch).
# mcdc: clang 19's source-based coverage with MC/DC, read by llvm-cov-19.
set(OCTOGUARD_COVERAGE "" CACHE STRING "Coverage instrumentation of the core: '', gcov or mcdc")
if(OCTOGUARD_COVERAGE STREQUAL "gcov")
  add_link_options(--coverage)
elseif(OCTOGUARD_COVERAGE STREQUAL "mcdc")
  add_link_options(-fprofile-instr-generate)
elseif(NOT OCTOGUARD_COVERAGE STREQUAL "")
  message(FATAL_ERROR "OCTOGUARD_COVERAGE must be empty, gcov or mcdc, not '${OCTOGUARD_COVERAGE}'")
endif()

# OSS-Fuzz / ClusterFuzzLite (.clusterfuzzlite/build.sh): the sanitizer and
# coverage flags come in CFLAGS/CXXFLAGS, and the fuzz targets link this
# engine (e.g. -fsanitize=fuzzer) instead of our own flags.
set(OCTOGUARD_LIB_FUZZING_ENGINE "" CACHE STRING "Link fuzz targets with this engine (OSS-Fuzz's LIB_FUZZING_ENGINE)")
if(OCTOGUARD_BUILD_FUZZERS AND OCTOGUARD_LIB_FUZZING_ENGINE STREQUAL "")
  # Coverage instrumentation of the code under test, plus ASan + UBSan.
  target_compile_options(octoguard_sanitize INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
  target_link_options(octoguard_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# Flags of the production libraries (the kernel and the file formats).
function(octoguard_production_flags target)
  # Bit-reproducible results: no fused multiply-add contraction.
  target_compile_options(${target} PRIVATE -ffp-contract=off)
  if(OCTOGUARD_COVERAGE STREQUAL "gcov")
    target_compile_options(${target} PRIVATE --coverage)
  elseif(OCTOGUARD_COVERAGE STREQUAL "mcdc")
    target_compile_options(${target} PRIVATE -fprofile-instr-generate -fcoverage-mapping -fcoverage-mcdc)
  endif()
endfunction()

# The kernel boundary (docs/architecture.md): a kernel file that includes a
# file-format header, CGAL or anything outside the standard library and Eigen
# fails the configure (and the test layout:kernel-boundary).
include(tests/layout/kernel_boundary.cmake)
octoguard_check_kernel_boundary("${PROJECT_SOURCE_DIR}" kernel_boundary_errors)
if(kernel_boundary_errors)
  message(FATAL_ERROR "The kernel boundary is broken (docs/architecture.md):\n${kernel_boundary_errors}")
endif()

add_subdirectory(src/core)
add_subdirectory(src/io)
if(OCTOGUARD_BUILD_ORACLE)
  add_subdirectory(src/oracle)
endif()
if(OCTOGUARD_BUILD_CLI)
  add_subdirectory(src/cli)
endif()
if(OCTOGUARD_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

if(OCTOGUARD_TOP_LEVEL)
  add_subdirectory(bench)
endif()

if(OCTOGUARD_TOP_LEVEL AND OCTOGUARD_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  find_package(rapidcheck CONFIG REQUIRED)
  include(Catch)
  add_subdirectory(tests)
  add_subdirectory(properties)
  add_subdirectory(fuzz)
  add_subdirectory(proofs)
elseif(OCTOGUARD_TOP_LEVEL AND OCTOGUARD_BUILD_FUZZERS)
  add_subdirectory(fuzz)  # the fuzz targets alone (ClusterFuzzLite builds no tests)
endif()

# The target graph: the kernel links Eigen alone (and build-only flag
# targets); nothing it links may be a file format, the oracle or CGAL.
octoguard_check_kernel_links(octoguard_core kernel_link_errors)
if(kernel_link_errors)
  string(REPLACE ";" "\n" kernel_link_errors "${kernel_link_errors}")
  message(FATAL_ERROR "The kernel links what it must not (docs/architecture.md):\n${kernel_link_errors}")
endif()

# --- install / export: find_package(octoguard) gives octoguard::core and ---
# octoguard::io (and octoguard::urdf when it is built).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(octoguard_installed octoguard_core octoguard_io)
if(TARGET octoguard_urdf)
  list(APPEND octoguard_installed octoguard_urdf)
endif()
install(TARGETS ${octoguard_installed} EXPORT octoguardTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/octoguard DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT octoguardTargets NAMESPACE octoguard:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoguard)
configure_package_config_file(src/octoguardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/octoguardConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoguard)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/octoguardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/octoguardConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/octoguardConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/octoguard)
