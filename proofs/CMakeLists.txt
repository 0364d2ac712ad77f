# Machine-checked proof obligations: each query in proofs/*.smt2 must be
# unsat (the negated claim has no model); each negative control in
# proofs/negative/*.smt2 must be sat (the broken claim has a counterexample).
find_program(OCTOGUARD_Z3 z3)
if(NOT OCTOGUARD_Z3)
  message(STATUS "z3 not found: proof obligations are not checked (scripts/setup.sh installs it)")
  return()
endif()
file(GLOB obligations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.smt2)
foreach(f IN LISTS obligations)
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME proof:${name} COMMAND ${OCTOGUARD_Z3} -T:120 ${f})
  set_tests_properties(proof:${name} PROPERTIES LABELS proof
    PASS_REGULAR_EXPRESSION "unsat" FAIL_REGULAR_EXPRESSION "(^|\n)(sat|unknown|timeout)")
endforeach()
file(GLOB negatives CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/negative/*.smt2)
foreach(f IN LISTS negatives)
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME proof:negative:${name} COMMAND ${OCTOGUARD_Z3} -T:120 ${f})
  set_tests_properties(proof:negative:${name} PROPERTIES LABELS proof
    PASS_REGULAR_EXPRESSION "(^|\n)sat" FAIL_REGULAR_EXPRESSION "unsat|unknown|timeout")
endforeach()
