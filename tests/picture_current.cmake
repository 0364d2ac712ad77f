# A committed picture is current: octoguard render draws it again, byte for
# byte (the SVG is deterministic). -DOG=octoguard -DSCENE= -DTRACE= -DCYCLE=
# -DOUT=the new picture -DWANT=the committed one.
execute_process(COMMAND ${OG} render ${SCENE} ${TRACE} --cycle ${CYCLE} -o ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render failed (exit ${rc}): ${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${WANT} RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  # The marker comes first: CMake wraps a FATAL_ERROR message at word boundaries,
  # so a phrase later in it can be split by a line break when the paths are long.
  message(FATAL_ERROR "stale picture: ${WANT}: octoguard render draws it otherwise now (${OUT})")
endif()
message("${WANT} is current")
