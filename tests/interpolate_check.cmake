# Regenerates a trace with `octoguard interpolate` and compares it byte for
# byte with the committed one.
execute_process(COMMAND ${OG} interpolate ${SCENE} ${WAYPOINTS} -o ${OUT} --cycles ${CYCLES} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "octoguard interpolate failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${EXPECTED} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "${OUT} differs from the committed ${EXPECTED}: run scripts/make_paper_tasks.sh and commit")
endif()
message(STATUS "interpolate: ${EXPECTED} reproduced byte for byte")
