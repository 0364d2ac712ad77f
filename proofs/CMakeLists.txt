# Machine-checked proof obligations (proofs/README.md is the map): each query
# in proofs/*.smt2 must be unsat (the negated claim has no model); each
# negative control in proofs/negative/*.smt2 must be sat (the claim with a
# hypothesis dropped or weakened has a counterexample). The prover is z3,
# or cvc5 for a file whose first line is "; prover: cvc5" (finite sets with
# cardinality). A missing prover is a failing test, never a skipped one.
find_program(OCTOGUARD_Z3 z3)
find_program(OCTOGUARD_CVC5 cvc5)

function(octoguard_proof_test name file expect)
  file(STRINGS ${file} first LIMIT_COUNT 1)
  if(first MATCHES "^[\\;]* *prover: cvc5")
    set(prover_name cvc5)
    set(prover ${OCTOGUARD_CVC5})
    set(args --incremental --tlimit-per=120000)
  else()
    set(prover_name z3)
    set(prover ${OCTOGUARD_Z3})
    set(args -T:120)
  endif()
  if(NOT prover)
    add_test(NAME ${name} COMMAND sh -c "echo '${prover_name} is missing: run scripts/setup.sh'; exit 1")
    set_tests_properties(${name} PROPERTIES LABELS proof)
    return()
  endif()
  add_test(NAME ${name} COMMAND ${prover} ${args} ${file})
  # Any parse or logic error fails the test: a query that does not run proves nothing.
  if(expect STREQUAL "unsat")
    set_tests_properties(${name} PROPERTIES LABELS proof
      PASS_REGULAR_EXPRESSION "unsat" FAIL_REGULAR_EXPRESSION "(^|\n)(sat|unknown|timeout)|error")
  else()
    set_tests_properties(${name} PROPERTIES LABELS proof
      PASS_REGULAR_EXPRESSION "(^|\n)sat" FAIL_REGULAR_EXPRESSION "unsat|unknown|timeout|error")
  endif()
endfunction()

file(GLOB obligations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.smt2)
foreach(f IN LISTS obligations)
  get_filename_component(name ${f} NAME_WE)
  octoguard_proof_test(proof:${name} ${f} unsat)
endforeach()
file(GLOB negatives CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/negative/*.smt2)
foreach(f IN LISTS negatives)
  get_filename_component(name ${f} NAME_WE)
  octoguard_proof_test(proof:negative:${name} ${f} sat)
endforeach()

# The map (proofs/README.md) names every obligation, negative control and
# assumption test; this check fails when a file is not in the map, the map
# names a file that does not exist, or an assumption test named there is not
# a test of this build.
add_test(NAME proof:map-is-complete
  COMMAND ${CMAKE_COMMAND} -DPROOFS=${CMAKE_CURRENT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_map.cmake)
set_tests_properties(proof:map-is-complete PROPERTIES LABELS proof)
add_test(NAME proof:negative:map-check-catches-planted-gaps
  COMMAND ${CMAKE_COMMAND} -DPROOFS=${PROJECT_SOURCE_DIR}/tests/layout/planted_proofs -DBUILD=${PROJECT_BINARY_DIR} -DEXPECT=3
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_map.cmake)
set_tests_properties(proof:negative:map-check-catches-planted-gaps PROPERTIES LABELS proof
  PASS_REGULAR_EXPRESSION "found all 3 planted gaps")
