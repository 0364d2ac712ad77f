# Runs the Python example into OUT and fails unless it equals WANT byte for byte.
set(ENV{PYTHONPATH} "${PYTHONPATH}")
execute_process(COMMAND ${PY} ${SCRIPT} ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the example failed (${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${WANT} RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  message(FATAL_ERROR "stale picture: ${WANT}: the example now draws ${OUT}; regenerate it with "
                      "PYTHONPATH=build/release/python /usr/bin/python3 examples/gap_over_time.py")
endif()
message(STATUS "the example's plot equals ${WANT}: ${out}")
