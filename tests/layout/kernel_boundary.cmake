# The kernel boundary (docs/architecture.md, "The kernel boundary").
#
# The real-time kernel (src/core/**, include/octoguard/core/*) may include
#   - the C++ standard library (the headers listed below; no stream or file
#     system headers: the kernel does no I/O),
#   - Eigen (<Eigen/...>),
#   - its own headers ("octoguard/core/..." and headers beside it in src/core),
# and nothing else: not a file format (octoguard/io/...), not CGAL, not the
# oracle, not a JSON library. It neither throws nor catches: errors are
# Result<T> values (include/octoguard/core/result.h).
#
cmake_policy(SET CMP0057 NEW)  # if(IN_LIST) in script mode

# Used three ways:
#   include() + octoguard_check_kernel_boundary(): the configure fails;
#   cmake -DROOT=<tree> -P kernel_boundary.cmake: the test layout:kernel-boundary;
#   with -DEXPECT=<n> the same over a planted tree: the negative control
#   passes only when exactly n violations are found (and prints them).

set(OCTOGUARD_KERNEL_STD_HEADERS
  algorithm any array atomic bit bitset cassert cctype cerrno cfloat charconv chrono cinttypes climits cmath
  compare complex concepts cstddef cstdint cstdio cstdlib cstring ctime cwchar deque exception expected
  functional initializer_list iterator limits list map memory memory_resource new numbers numeric optional
  queue random ranges ratio set span stack stdexcept string string_view system_error tuple type_traits
  typeinfo unordered_map unordered_set utility variant vector version)

# One line of source: `code` without its // comment, and, when it is an
# #include, its kind ("<" or a quote), the header and the header as written.
function(_octoguard_parse_line line)
  string(REGEX REPLACE "//.*$" "" c "${line}")
  set(k "")
  set(i "")
  set(w "")
  if(c MATCHES "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]")
    set(k "${CMAKE_MATCH_1}")
    set(i "${CMAKE_MATCH_2}")
    if(k STREQUAL "<")
      set(w "<${i}>")
    else()
      set(w "\"${i}\"")
    endif()
  endif()
  set(code "${c}" PARENT_SCOPE)
  set(kind "${k}" PARENT_SCOPE)
  set(inc "${i}" PARENT_SCOPE)
  set(shown "${w}" PARENT_SCOPE)
endfunction()

# Appends to `out` one line per include of `file` that the kernel may not have.
function(_octoguard_kernel_file_errors file out)
  set(errs "")
  get_filename_component(dir "${file}" DIRECTORY)
  file(STRINGS "${file}" lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    _octoguard_parse_line("${line}")  # code only: a // comment cannot break the rule
    if(kind)
      set(ok FALSE)
      if(kind STREQUAL "<")
        if(inc IN_LIST OCTOGUARD_KERNEL_STD_HEADERS OR inc MATCHES "^Eigen/")
          set(ok TRUE)
        endif()
      else()
        if(inc MATCHES "^octoguard/core/[A-Za-z0-9_]+\\.h$")
          set(ok TRUE)
        elseif(NOT inc MATCHES "/" AND EXISTS "${dir}/${inc}")
          set(ok TRUE)  # a private header beside the file
        endif()
      endif()
      if(NOT ok)
        list(APPEND errs "${file}:${n}: includes ${shown} (the kernel may include the standard library, Eigen and octoguard/core/ only)")
      endif()
    elseif(code MATCHES "(^|[^A-Za-z0-9_])(throw|try|catch)([^A-Za-z0-9_]|$)")
      list(APPEND errs "${file}:${n}: '${CMAKE_MATCH_2}' (the kernel reports errors as Result<T>, it does not throw)")
    endif()
  endforeach()
  set(${out} "${errs}" PARENT_SCOPE)
endfunction()

# Sets `out` to the list of violations under `root` (empty: the rule holds).
function(octoguard_check_kernel_boundary root out)
  file(GLOB_RECURSE files "${root}/src/core/*.cpp" "${root}/src/core/*.h" "${root}/include/octoguard/core/*.h")
  list(SORT files)
  set(all "")
  foreach(f IN LISTS files)
    _octoguard_kernel_file_errors("${f}" errs)
    list(APPEND all ${errs})
  endforeach()
  if(NOT files)
    list(APPEND all "${root}: no kernel sources found under src/core and include/octoguard/core")
  endif()
  file(GLOB_RECURSE io_files "${root}/src/io/*.cpp" "${root}/src/io/*.h" "${root}/include/octoguard/io/*.h")
  list(SORT io_files)
  foreach(f IN LISTS io_files)
    _octoguard_io_file_errors("${f}" errs)
    list(APPEND all ${errs})
  endforeach()
  set(${out} "${all}" PARENT_SCOPE)
endfunction()

# The I/O boundary: the file formats (src/io/**, include/octoguard/io/*)
# depend on the kernel, never on the exact oracle or the command: no CGAL or
# GMP header, and of octoguard's own only octoguard/core/..., octoguard/io/...,
# the headers src/io/CMakeLists.txt generates (generated/...) and private
# headers of src/io (the case file format is here; its replay and
# shrinking are in src/oracle).
function(_octoguard_io_file_errors file out)
  set(errs "")
  get_filename_component(dir "${file}" DIRECTORY)
  file(STRINGS "${file}" lines)
  set(n 0)
  foreach(line IN LISTS lines)
    math(EXPR n "${n} + 1")
    _octoguard_parse_line("${line}")
    if(kind)
      set(ok TRUE)
      if(kind STREQUAL "<")
        if(inc MATCHES "^(CGAL|gmp|mpfr|boost/multiprecision)")
          set(ok FALSE)
        endif()
      elseif(NOT inc MATCHES "^octoguard/(core|io)/[A-Za-z0-9_]+\\.h$" AND NOT inc MATCHES "^generated/[A-Za-z0-9_]+\\.h$")
        get_filename_component(target "${dir}/${inc}" ABSOLUTE)
        string(FIND "${target}" "/src/io/" at)
        if(NOT EXISTS "${target}" OR at EQUAL -1)
          set(ok FALSE)
        endif()
      endif()
      if(NOT ok)
        list(APPEND errs "${file}:${n}: includes ${shown} (the file formats may include the kernel, octoguard/io/ and their own headers, never the oracle, CGAL or the command)")
      endif()
    endif()
  endforeach()
  set(${out} "${errs}" PARENT_SCOPE)
endfunction()

# Sets `out` to what `target` links beyond what `allowed` (a regex) permits.
function(_octoguard_links_beyond target allowed out)
  set(bad "")
  foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(libs ${target} ${prop})
    if(libs)
      foreach(l IN LISTS libs)
        if(NOT l MATCHES "${allowed}")
          list(APPEND bad "${target} links ${l}")
        endif()
      endforeach()
    endif()
  endforeach()
  set(${out} "${bad}" PARENT_SCOPE)
endfunction()

# The target graph: the kernel links Eigen alone; the file formats link the
# kernel and the URDF import, which links the kernel and its three readers
# (plus the build-only flag targets).
function(octoguard_check_kernel_links kernel out)
  # The flag targets, as CMake records them: plain, $<BUILD_INTERFACE:...>,
  # or $<LINK_ONLY:$<BUILD_INTERFACE:...>>.
  set(flags "^(\\$<LINK_ONLY:)?(\\$<BUILD_INTERFACE:)?octoguard_(warnings|sanitize)>*$")
  _octoguard_links_beyond(${kernel} "^Eigen3::Eigen$|${flags}" a)
  set(b "")
  if(TARGET octoguard_io)
    _octoguard_links_beyond(octoguard_io "^octoguard_core$|^octoguard::core$|^octoguard_urdf$|${flags}" b)
  endif()
  # The URDF import: the kernel and its three readers (urdfdom, tinyxml2, assimp).
  set(c "")
  if(TARGET octoguard_urdf)
    _octoguard_links_beyond(octoguard_urdf
      "^octoguard_core$|^(\\$<LINK_ONLY:)?(urdfdom::urdfdom_model|tinyxml2::tinyxml2|assimp::assimp)>?$|${flags}" c)
  endif()
  set(all ${a} ${b} ${c})
  set(${out} "${all}" PARENT_SCOPE)
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND DEFINED ROOT)
  octoguard_check_kernel_boundary("${ROOT}" errors)
  list(LENGTH errors count)
  foreach(e IN LISTS errors)
    message("${e}")
  endforeach()
  if(DEFINED EXPECT)
    if(NOT count EQUAL EXPECT)
      message(FATAL_ERROR "negative control: expected ${EXPECT} violations in ${ROOT}, found ${count}")
    endif()
    message("negative control: the check found all ${count} planted violations")
  elseif(count GREATER 0)
    message(FATAL_ERROR "the kernel boundary is broken: ${count} violation(s) (docs/architecture.md)")
  else()
    message("kernel boundary holds")
  endif()
endif()
