# The Python module `octoguard` (docs/python.md), for Debian's python3 with
# pybind11. The build tree holds an importable package in
# ${PROJECT_BINARY_DIR}/python (PYTHONPATH=build/release/python); `cmake
# --install` puts it in that interpreter's platform site-packages.
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "octoguard: no Python module (pybind11-dev, python3-dev missing: run scripts/setup.sh)")
  return()
endif()
pybind11_add_module(octoguard_python MODULE octoguard_module.cpp)
set_target_properties(octoguard_python PROPERTIES OUTPUT_NAME _octoguard
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/octoguard)
target_link_libraries(octoguard_python PRIVATE octoguard::io)
if(TARGET octoguard_oracle)  # the exact oracle and case files
  target_link_libraries(octoguard_python PRIVATE octoguard::oracle)
  target_compile_definitions(octoguard_python PRIVATE OCTOGUARD_PYTHON_ORACLE=1)
endif()
if(OCTOGUARD_SANITIZE)  # the planted dangling view of the sanitizer build's negative control
  target_compile_definitions(octoguard_python PRIVATE OCTOGUARD_PYTHON_PLANTED_VIEW=1)
endif()
configure_file(octoguard/__init__.py ${PROJECT_BINARY_DIR}/python/octoguard/__init__.py COPYONLY)
configure_file(octoguard/__init__.pyi ${PROJECT_BINARY_DIR}/python/octoguard/__init__.pyi COPYONLY)
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
  OUTPUT_VARIABLE octoguard_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
install(TARGETS octoguard_python LIBRARY DESTINATION ${octoguard_python_site}/octoguard)
install(FILES octoguard/__init__.py octoguard/__init__.pyi DESTINATION ${octoguard_python_site}/octoguard)
set(OCTOGUARD_PYTHON_DIR ${PROJECT_BINARY_DIR}/python PARENT_SCOPE)
