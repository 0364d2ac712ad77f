
# Catch's main, compiled once and shared by every test executable.
add_library(octoguard_catch_main OBJECT catch_main.cpp)
target_link_libraries(octoguard_catch_main PUBLIC Catch2::Catch2 PRIVATE octoguard_sanitize)

find_package(nlohmann_json 3 REQUIRED)
# ends_test.cpp first: its tests are the first numbered (they end a hang at
# once, and ctest runs tests in their numbered order).
add_executable(octoguard_unit_tests
  ends_test.cpp
  geometry_test.cpp
  index_test.cpp
  monitor_test.cpp
  deadline_test.cpp
  membership_shape_test.cpp
  work_bound_test.cpp
  ${PROJECT_SOURCE_DIR}/bench/scenes.cpp
  hostile_test.cpp
  compat_headers_test.cpp
  case_format_test.cpp
)
target_link_libraries(octoguard_unit_tests PRIVATE octoguard::io octoguard_catch_main Catch2::Catch2
  nlohmann_json::nlohmann_json octoguard_warnings)
target_include_directories(octoguard_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
if(TARGET octoguard_urdf)
  target_include_directories(octoguard_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/io)  # urdf/mesh.h (ends_test.cpp)
endif()
# The kernel's arithmetic, as the production libraries compile it: the
# certificate test writes the proof's formulas out again and compares the
# bounds bit for bit, so a fused multiply-add here and not there would differ.
target_compile_options(octoguard_unit_tests PRIVATE -ffp-contract=off)
target_compile_definitions(octoguard_unit_tests PRIVATE OCTOGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCTOGUARD_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
# TIMEOUT: a guard against hangs and quadratic work (the 400 000-key test
# would need ~400 s with the old duplicate-key check), not a timing claim.
catch_discover_tests(octoguard_unit_tests TEST_PREFIX "unit:" PROPERTIES LABELS unit TIMEOUT 120
  FAIL_REGULAR_EXPRESSION "No.test.cases.matched")

# A test name holding ';' is cut there by catch_discover_tests (a CMake
# list), and Catch exits 0 when its filter matches nothing: such a test
# passed without running. Every discovered test fails on "No test cases
# matched"; this negative control shows the guard works.
add_test(NAME unit:guard:a-filter-that-matches-nothing-fails COMMAND octoguard_unit_tests "no test has this name")
set_tests_properties(unit:guard:a-filter-that-matches-nothing-fails PROPERTIES LABELS unit
  FAIL_REGULAR_EXPRESSION "No.test.cases.matched" WILL_FAIL TRUE)

# The exact oracle's self-tests (CGAL is compiled in src/oracle only).
if(TARGET octoguard_oracle)
  add_executable(octoguard_oracle_tests oracle_test.cpp case_file_test.cpp)
  target_link_libraries(octoguard_oracle_tests PRIVATE octoguard::oracle octoguard_catch_main Catch2::Catch2 octoguard_warnings)
  target_compile_definitions(octoguard_oracle_tests PRIVATE OCTOGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(octoguard_oracle_tests TEST_PREFIX "unit:" PROPERTIES LABELS unit
    FAIL_REGULAR_EXPRESSION "No.test.cases.matched")
endif()

# URDF/SRDF import against the robots of scenarios/robots (REQ-URDF-*):
# tinyxml2 reads the URDFs a second time for the independent forward
# kinematics; the exact oracle judges mesh containment and the dual-arm
# scenario (a second executable, built with the oracle).
if(TARGET octoguard_urdf)
  find_package(tinyxml2 REQUIRED)
  add_executable(octoguard_urdf_tests urdf_test.cpp)
  target_link_libraries(octoguard_urdf_tests PRIVATE octoguard::io tinyxml2::tinyxml2
    octoguard_catch_main Catch2::Catch2 octoguard_warnings)
  target_compile_definitions(octoguard_urdf_tests PRIVATE OCTOGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OCTOGUARD_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_include_directories(octoguard_urdf_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/io)  # urdf/mesh.h
  # urdfdom's log handler (console_bridge): the import must leave it as it found it.
  find_package(console_bridge QUIET)
  if(TARGET console_bridge::console_bridge)
    target_link_libraries(octoguard_urdf_tests PRIVATE console_bridge::console_bridge)
    target_compile_definitions(octoguard_urdf_tests PRIVATE OCTOGUARD_HAVE_CONSOLE_BRIDGE=1)
  endif()
  catch_discover_tests(octoguard_urdf_tests TEST_PREFIX "urdf:" PROPERTIES LABELS urdf TIMEOUT 300
    FAIL_REGULAR_EXPRESSION "No.test.cases.matched")
  if(TARGET octoguard_oracle)
    add_executable(octoguard_urdf_oracle_tests urdf_oracle_test.cpp)
    target_link_libraries(octoguard_urdf_oracle_tests PRIVATE octoguard::io octoguard::oracle
      octoguard_catch_main Catch2::Catch2 octoguard_warnings)
    target_compile_definitions(octoguard_urdf_oracle_tests PRIVATE OCTOGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    catch_discover_tests(octoguard_urdf_oracle_tests TEST_PREFIX "urdf:" PROPERTIES LABELS urdf TIMEOUT 300
      FAIL_REGULAR_EXPRESSION "No.test.cases.matched")
  endif()
endif()

# Replaces global operator new: its own executable.
add_executable(octoguard_alloc_tests alloc_test.cpp)
target_link_libraries(octoguard_alloc_tests PRIVATE octoguard::io octoguard_catch_main Catch2::Catch2 octoguard_warnings)
target_compile_definitions(octoguard_alloc_tests PRIVATE OCTOGUARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(octoguard_alloc_tests TEST_PREFIX "unit:" PROPERTIES LABELS unit
  FAIL_REGULAR_EXPRESSION "No.test.cases.matched")

# find_package(octoguard) from a separate project against the installed tree.
add_test(NAME consumer:install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer_prefix)
add_test(NAME consumer:configure
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${CMAKE_CURRENT_BINARY_DIR}/consumer_build
          -G Ninja -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/consumer_prefix
          -DCMAKE_BUILD_TYPE=Release)
add_test(NAME consumer:build COMMAND ${CMAKE_COMMAND} --build ${CMAKE_CURRENT_BINARY_DIR}/consumer_build)
add_test(NAME consumer:run COMMAND ${CMAKE_CURRENT_BINARY_DIR}/consumer_build/octoguard_consumer)
set_tests_properties(consumer:install PROPERTIES FIXTURES_SETUP consumer_installed LABELS consumer)
set_tests_properties(consumer:configure PROPERTIES FIXTURES_REQUIRED consumer_installed FIXTURES_SETUP consumer_configured LABELS consumer)
set_tests_properties(consumer:build PROPERTIES FIXTURES_REQUIRED consumer_configured FIXTURES_SETUP consumer_built LABELS consumer)
set_tests_properties(consumer:run PROPERTIES FIXTURES_REQUIRED consumer_built LABELS consumer
  PASS_REGULAR_EXPRESSION "consumer: distance 1 m.*consumer: scene with 1 object\\(s\\), monitor ready")
if(OCTOGUARD_SANITIZE)
  # The installed static library carries sanitizer objects; the consumer
  # would need the same flags. The consumer check runs in the plain build.
  set_tests_properties(consumer:install consumer:configure consumer:build consumer:run PROPERTIES DISABLED TRUE)
endif()

# The command line, end to end.
if(TARGET octoguard_cli)
  set(paper ${PROJECT_SOURCE_DIR}/scenarios/paper)
  # --clock none: a machine under load must not turn a report into a deadline (cli:hostile:deadline tests that).
  add_test(NAME cli:run:task1 COMMAND octoguard_cli run ${paper}/scene.json ${paper}/task1.csv --clock none)
  add_test(NAME cli:run:task2 COMMAND octoguard_cli run ${paper}/scene.json ${paper}/task2.csv --stop-at-first --clock none)
  set_tests_properties(cli:run:task2 PROPERTIES
    PASS_REGULAR_EXPRESSION "first imminent collision: cycle 133 .*left/link7 <-> table_front/top")
  add_test(NAME cli:run:task3:jsonl COMMAND octoguard_cli run ${paper}/scene.json ${paper}/task3.csv --format jsonl -q --index grid
           --clock none)
  set_tests_properties(cli:run:task3:jsonl PROPERTIES
    PASS_REGULAR_EXPRESSION "\"first_collision_cycle\":302,.*\"report_hash\":\"3cab858b210e2135\"")
  add_test(NAME cli:run:bad-trace COMMAND octoguard_cli run ${paper}/scene.json ${paper}/task1.waypoints.csv)
  set_tests_properties(cli:run:bad-trace PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli:run:bad-trace-message COMMAND octoguard_cli run ${paper}/scene.json ${paper}/task1.waypoints.csv)
  set_tests_properties(cli:run:bad-trace-message PROPERTIES
    PASS_REGULAR_EXPRESSION "task1.waypoints.csv:2: column \"time_s\"|task1.waypoints.csv:2: column \"hold_s\": the scene has no joint")
  add_test(NAME cli:selfcheck COMMAND octoguard_cli selfcheck)
  set_tests_properties(cli:selfcheck PROPERTIES PASS_REGULAR_EXPRESSION "selfcheck: 12 passed, 0 failed")
  # The committed traces are what the committed generator makes.
  foreach(t IN ITEMS 1:1000 2:150 3:2000)
    string(REPLACE ":" ";" tc ${t})
    list(GET tc 0 n)
    list(GET tc 1 cycles)
    add_test(NAME cli:interpolate:task${n}
      COMMAND ${CMAKE_COMMAND} -DOG=$<TARGET_FILE:octoguard_cli> -DSCENE=${paper}/scene.json
              -DWAYPOINTS=${paper}/task${n}.waypoints.csv -DOUT=${CMAKE_CURRENT_BINARY_DIR}/task${n}.csv
              -DCYCLES=${cycles} -DEXPECTED=${paper}/task${n}.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/interpolate_check.cmake)
  endforeach()
  # Hostile input, end to end: tests/cli_hostile.sh names each case.
  foreach(c IN ITEMS deadline budget attached-twice import-velocity unknown-subcommand scene-and-trace-swapped jsonl-hostile-names trace-time
                     first-pose-overlap-and-check interpolate-bad-holds interpolate-duplicate-column
                     interpolate-missing-folder interpolate-write-fails run-output-closed reproduce-bad-config reproduce-kind-change
                     streaming-memory)
    add_test(NAME cli:hostile:${c}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_hostile.sh $<TARGET_FILE:octoguard_cli> ${PROJECT_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/cli_hostile/${c} ${c})
    set_tests_properties(cli:hostile:${c} PROPERTIES LABELS cli)
  endforeach()
  set_tests_properties(cli:run:task1 cli:run:task2 cli:run:task3:jsonl cli:run:bad-trace cli:run:bad-trace-message
    cli:selfcheck cli:interpolate:task1 cli:interpolate:task2 cli:interpolate:task3 PROPERTIES LABELS cli)
endif()

# Robots from URDF, end to end (REQ-URDF-3, REQ-URDF-5): `octoguard import`,
# and the dual-arm iiwa scenario (a scene naming the URDF) replayed.
if(TARGET octoguard_cli AND TARGET octoguard_urdf)
  set(robots ${PROJECT_SOURCE_DIR}/scenarios/robots)
  set(panda_dir ${robots}/franka_panda/moveit_resources)
  add_test(NAME cli:import:panda-moveit
    COMMAND octoguard_cli import ${panda_dir}/panda_description/urdf/panda.urdf
            --srdf ${panda_dir}/panda_moveit_config/config/panda.srdf
            --package moveit_resources_panda_description=${panda_dir}/panda_description
            -o ${CMAKE_CURRENT_BINARY_DIR}/panda-imported.json)
  set_tests_properties(cli:import:panda-moveit PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "robot \"panda\", 10 links .fixed joints merged., 9 joints, 11 primitives, 34 compatible pairs(.|\n)*mimics(.|\n)*written to")
  # A cover of up to 16 primitives per link (--fit-max-primitives): each mesh
  # reports its primitive count and slack, and one over its target says so.
  add_test(NAME cli:import:panda-cover
    COMMAND octoguard_cli import ${panda_dir}/panda_description/urdf/panda.urdf
            --srdf ${panda_dir}/panda_moveit_config/config/panda.srdf
            --package moveit_resources_panda_description=${panda_dir}/panda_description
            --fit-max-primitives 16 --fit-slack 0.01 -o ${CMAKE_CURRENT_BINARY_DIR}/panda-cover.json)
  set_tests_properties(cli:import:panda-cover PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "link0.stl: 600 vertices -> [0-9]+ primitives panda/panda_link0/panda_link0_p1 \\.\\. panda/panda_link0/panda_link0_p[0-9]+, volume [0-9.e-]+ m\\^3, slack 0\\.0[0-9]+ m \\(over the target 0\\.0100 m within 16 primitives\\)")
  # The written scene is a scene: `octoguard check` reads it and samples it.
  add_test(NAME cli:import:panda-moveit-checks COMMAND octoguard_cli check ${CMAKE_CURRENT_BINARY_DIR}/panda-imported.json --samples 50)
  set_tests_properties(cli:import:panda-moveit-checks PROPERTIES LABELS cli DEPENDS cli:import:panda-moveit
    PASS_REGULAR_EXPRESSION "1 robots, 9 joints, 11 primitives")
  add_test(NAME cli:import:missing-package
    COMMAND octoguard_cli import ${panda_dir}/panda_description/urdf/panda.urdf -o ${CMAKE_CURRENT_BINARY_DIR}/nope.json)
  set_tests_properties(cli:import:missing-package PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "panda.urdf:[0-9]+: link \"panda_link0\", <collision> 0: \"package://moveit_resources_panda_description/meshes/collision/link0.stl\": package \"moveit_resources_panda_description\" has no folder")
  set(dual ${PROJECT_SOURCE_DIR}/scenarios/dual_iiwa)
  add_test(NAME cli:run:dual-iiwa COMMAND octoguard_cli run ${dual}/scene.json ${dual}/approach.csv --format jsonl -q --clock none)
  set_tests_properties(cli:run:dual-iiwa PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "\"imminent_collision\":235,.*\"first_collision_cycle\":736,.*\"report_hash\":\"d49a634b85c09e78\"")
  add_test(NAME cli:interpolate:dual-iiwa
    COMMAND ${CMAKE_COMMAND} -DOG=$<TARGET_FILE:octoguard_cli> -DSCENE=${dual}/scene.json
            -DWAYPOINTS=${dual}/approach.waypoints.csv -DOUT=${CMAKE_CURRENT_BINARY_DIR}/dual-approach.csv
            -DCYCLES=0 -DEXPECTED=${dual}/approach.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/interpolate_check.cmake)
  set_tests_properties(cli:interpolate:dual-iiwa PROPERTIES LABELS cli)
endif()

find_package(Python3 COMPONENTS Interpreter)
# Pictures (REQ-PIC-1, REQ-PIC-2): render, reproduce --picture, run --pictures;
# the SVG parsed and checked, and opened in headless Chromium.
if(TARGET octoguard_cli)
  set(picture_cases render-task3 render-whole-scene readme-picture-current negative-checker-catches-broken-svg)
  if(TARGET octoguard_urdf)
    list(APPEND picture_cases run-pictures)  # the dual-arm scenario names a URDF
  endif()
  if(TARGET octoguard_oracle)
    list(APPEND picture_cases reproduce-shrunk)  # reproduce needs the oracle
  endif()
  foreach(c IN LISTS picture_cases)
    add_test(NAME picture:${c}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/picture_test.py ${c} $<TARGET_FILE:octoguard_cli>
              $<TARGET_FILE:octoguard_exhaustive> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/picture/${c})
    set_tests_properties(picture:${c} PROPERTIES LABELS picture TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS ${c}"
      FAIL_REGULAR_EXPRESSION "FAIL: ")
  endforeach()
endif()

# Fixed counterexamples: each must replay with the core and the oracle agreeing.
if(TARGET octoguard_cli AND TARGET octoguard_oracle)
  file(GLOB regression_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.json)
  foreach(f IN LISTS regression_cases)
    get_filename_component(name ${f} NAME_WE)
    add_test(NAME regression:${name} COMMAND octoguard_cli reproduce ${f})
    set_tests_properties(regression:${name} PROPERTIES LABELS regression PASS_REGULAR_EXPRESSION "^.*agree: ")
  endforeach()
  # The same case with the guard off diverges: reproduce names the cycle and exits 1.
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/regression/guard-off-P6-with-guard.json p6)
  string(REPLACE "\"speed_guard\": true" "\"speed_guard\": false" p6 "${p6}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/guard-off-P6.json "${p6}")
  add_test(NAME cli:reproduce:diverges COMMAND octoguard_cli reproduce ${CMAKE_CURRENT_BINARY_DIR}/guard-off-P6.json)
  set_tests_properties(cli:reproduce:diverges PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "first divergence at cycle 0: primitive 0 moved .* no speed-bound event was reported")
endif()

# The evidence tool (scripts/evidence.py): the generated requirement page is
# current, and the tool's negative controls (tests/evidence_test.py). Debian's
# python3, which has python3-jinja2, -jsonschema and -junitparser.
find_program(OCTOGUARD_DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(OCTOGUARD_DEBIAN_PYTHON)
  add_test(NAME evidence:requirements-page-current
    COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/requirements.py --check)
  set(evidence_cases negative:orphaned=orphaned negative:failing-property=failing-property negative:unknown-id=unknown-id
      negative:failing-test=failing-test negative:stage-error=stage-error
      negative:negative-control-not-falsified=negative-not-falsified
      merge-adds-counts=merge verify-detects-tampering=verify index-html-in-chromium=browser
      mutation-test-selection=mutation-selection mutants-apply=mutants-apply mutation-schemata=mutation-schemata
      equivalents-current=equivalents-current safety-trace=safety-trace case-structure=case-structure
      case-inherited=case-inherited case-html-in-chromium=case-browser technique-matrix=techniques
      outdated-until-reviewed=outdated diff-counts=diff no-import-circle=import-circle
      scripts-under-another-python3=another-python-first mutation-record-judged=mutation-record
      mutation-resume-carries-kills=mutation-resume mutation-record-current=mutation-record-current)
  foreach(pair IN LISTS evidence_cases)
    string(REPLACE "=" ";" pc ${pair})
    list(GET pc 0 tname)
    list(GET pc 1 tcase)
    add_test(NAME evidence:${tname} COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/evidence_test.py ${tcase})
    set_tests_properties(evidence:${tname} PROPERTIES LABELS evidence PASS_REGULAR_EXPRESSION "^ok: |\nok: "
      FAIL_REGULAR_EXPRESSION "evidence_test FAILED: |Traceback")
  endforeach()
  # The mutation runner's test numbers select the tests they name, in this
  # build tree (ctest numbers a filtered listing differently).
  add_test(NAME evidence:mutation-test-numbers
    COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/evidence_test.py mutation-test-numbers ${PROJECT_BINARY_DIR})
  set_tests_properties(evidence:mutation-test-numbers PROPERTIES LABELS evidence PASS_REGULAR_EXPRESSION "^ok: |\nok: "
    FAIL_REGULAR_EXPRESSION "evidence_test FAILED: |Traceback")
  set_tests_properties(evidence:requirements-page-current PROPERTIES LABELS evidence)
  # The evidence tools' qualification suite (tests/qualification.py, docs/tools.toml):
  # each operational requirement's case against the tool and against a copy
  # broken on purpose, the tool records, and the known problems' exposure.
  foreach(qcase IN ITEMS failing-test-fails-the-verdict orphaned-requirement-fails changed-byte-fails-verify
                         dangling-case-link-fails changed-requirement-is-outdated unjustified-technique-fails
                         tool-records known-problems changed-source-stales-mutation-record)
    add_test(NAME qualification:${qcase}
      COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/qualification.py ${qcase} ${PROJECT_BINARY_DIR})
    set_tests_properties(qualification:${qcase} PROPERTIES LABELS "evidence;qualification"
      PASS_REGULAR_EXPRESSION "^ok: |\nok: " FAIL_REGULAR_EXPRESSION "qualification FAILED: |Traceback")
  endforeach()
  # Documentation that is tested (scripts/doccheck.py): every relative link,
  # anchor and repository path of the Markdown resolves, and every octoguard
  # command line parses against the command's options; planted pages show
  # both checks can fail (and pass).
  add_test(NAME docs:links COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doccheck.py links)
  add_test(NAME docs:links-planted-good COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doccheck.py links
    --pages ${CMAKE_CURRENT_SOURCE_DIR}/inputs/docs/planted-good.md)
  add_test(NAME docs:negative:broken-link-anchor-and-path-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON}
    ${PROJECT_SOURCE_DIR}/scripts/doccheck.py links --pages ${CMAKE_CURRENT_SOURCE_DIR}/inputs/docs/planted-broken.md)
  set_tests_properties(docs:negative:broken-link-anchor-and-path-caught PROPERTIES
    PASS_REGULAR_EXPRESSION "no such file tests/inputs/docs/no-such-page.md.*has no heading with the anchor #no-such-heading.*`docs/no-such-file.md`: no such file.*3 problem")
  if(TARGET octoguard_cli)
    add_test(NAME docs:commands COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doccheck.py commands
      $<TARGET_FILE:octoguard_cli>)
    add_test(NAME docs:commands-planted-good COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doccheck.py
      commands $<TARGET_FILE:octoguard_cli> --pages ${CMAKE_CURRENT_SOURCE_DIR}/inputs/docs/planted-good.md)
    add_test(NAME docs:negative:unknown-option-and-subcommand-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON}
      ${PROJECT_SOURCE_DIR}/scripts/doccheck.py commands $<TARGET_FILE:octoguard_cli>
      --pages ${CMAKE_CURRENT_SOURCE_DIR}/inputs/docs/planted-broken.md)
    set_tests_properties(docs:negative:unknown-option-and-subcommand-caught PROPERTIES
      PASS_REGULAR_EXPRESSION "octoguard run --no-such-option: no such option of run.*octoguard frobnicate: no such subcommand.*2 problem")
    set_tests_properties(docs:commands docs:commands-planted-good PROPERTIES LABELS docs)
  endif()
  set_tests_properties(docs:links docs:links-planted-good docs:negative:broken-link-anchor-and-path-caught PROPERTIES LABELS docs)
  # The pages read as a manual: no tracker words, each opens with its
  # purpose, no overlong line outside a generated table; a planted notebook
  # page has each fault once (and two upstream issue numbers that are allowed).
  add_test(NAME docs:manual COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/doccheck.py manual)
  add_test(NAME docs:negative:tracker-words-opening-and-long-lines-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON}
    ${PROJECT_SOURCE_DIR}/scripts/doccheck.py manual --pages ${CMAKE_CURRENT_SOURCE_DIR}/inputs/docs/planted-notebook.md)
  set_tests_properties(docs:negative:tracker-words-opening-and-long-lines-caught PROPERTIES
    PASS_REGULAR_EXPRESSION "tracker words 'this stop'.*tracker words 'Run C'.*a line of [0-9]+ characters.*a line of [0-9]+ characters.*opens with '\\| a table.*7 problem")
  set_tests_properties(docs:manual docs:negative:tracker-words-opening-and-long-lines-caught PROPERTIES LABELS docs)
  # Every requirement's text, goals and hazards are as reviewed (docs/reviewed.toml).
  add_test(NAME evidence:requirements-reviewed
    COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/requirements.py --outdated)
  set_tests_properties(evidence:requirements-reviewed PROPERTIES LABELS evidence)
else()
  message(WARNING "/usr/bin/python3 not found: the evidence tests are not registered (scripts/setup.sh installs it)")
endif()

# The kernel boundary (docs/architecture.md): src/core and
# include/octoguard/core include the standard library, Eigen and the kernel's
# own headers only, and never throw. The negative control runs the same check
# over a planted tree (tests/layout/planted) and passes only when it finds all
# ten planted violations (seven in the kernel, three in the file formats).
add_test(NAME layout:kernel-boundary
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/kernel_boundary.cmake)
add_test(NAME layout:kernel-boundary-catches-planted-violations
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layout/planted -DEXPECT=10
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layout/kernel_boundary.cmake)
set_tests_properties(layout:kernel-boundary layout:kernel-boundary-catches-planted-violations PROPERTIES LABELS "unit;layout")
# The target graph (checked at configure time in the top-level CMakeLists):
# its negative control configures a planted graph with three forbidden links.
add_test(NAME layout:target-graph-check-catches-planted-links
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/layout/links_planted
          -B ${CMAKE_CURRENT_BINARY_DIR}/links_planted)
set_tests_properties(layout:target-graph-check-catches-planted-links PROPERTIES LABELS "unit;layout"
  PASS_REGULAR_EXPRESSION "the check found all 3 planted links")

# Catch's console reporter hangs on a name whose first ": " indents its
# continued lines past the width (docs/conventions.md, "Build traps"): every
# TEST_CASE and SECTION name is checked, and the check finds the planted ones.
# Labelled "layout" only: not in the mutation kill suite, as no mutant of the
# core can change a name.
if(Python3_EXECUTABLE)
  add_test(NAME layout:catch-names-do-not-hang-the-reporter
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/catch_names.py
            ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/properties ${PROJECT_SOURCE_DIR}/fuzz)
  add_test(NAME layout:catch-names-check-catches-planted-names
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/layout/catch_names.py
            ${CMAKE_CURRENT_SOURCE_DIR}/layout/planted_names --expect 2)
  set_tests_properties(layout:catch-names-do-not-hang-the-reporter layout:catch-names-check-catches-planted-names
    PROPERTIES LABELS "layout")
endif()

# The bounded exhaustive check of the real octree (proofs/README.md): the quick
# bound in the default run; the large bound is a campaign
# (scripts/exhaustive.sh). The negative control plants a bug in the update
# (edge and corner neighbours skipped) and passes only when the check catches
# it, prints the smallest failing world and writes it as a case file, which
# `octoguard reproduce` must find diverging.
add_executable(octoguard_exhaustive exhaustive_check.cpp)
target_link_libraries(octoguard_exhaustive PRIVATE octoguard::core octoguard_warnings)
if(TARGET octoguard_oracle)
  target_link_libraries(octoguard_exhaustive PRIVATE octoguard::oracle)
  target_compile_definitions(octoguard_exhaustive PRIVATE OCTOGUARD_HAVE_ORACLE=1)
endif()
add_test(NAME exhaustive:quick COMMAND octoguard_exhaustive --bound quick)
set_tests_properties(exhaustive:quick PROPERTIES LABELS exhaustive TIMEOUT 600
  PASS_REGULAR_EXPRESSION "exhaustive: passed" FAIL_REGULAR_EXPRESSION "FAILED|INCOMPLETE")
add_test(NAME exhaustive:negative:planted-bug-is-caught
  COMMAND octoguard_exhaustive --bound quick --planted --case-out ${CMAKE_CURRENT_BINARY_DIR}/exhaustive-planted.json)
set_tests_properties(exhaustive:negative:planted-bug-is-caught PROPERTIES LABELS exhaustive TIMEOUT 600
  PASS_REGULAR_EXPRESSION "negative control caught")
if(TARGET octoguard_oracle AND TARGET octoguard_cli)
  set_tests_properties(exhaustive:negative:planted-bug-is-caught PROPERTIES FIXTURES_SETUP exhaustive_case)
  add_test(NAME exhaustive:negative:the-smallest-case-reproduces
    COMMAND octoguard_cli reproduce ${CMAKE_CURRENT_BINARY_DIR}/exhaustive-planted.json)
  set_tests_properties(exhaustive:negative:the-smallest-case-reproduces PROPERTIES LABELS exhaustive
    FIXTURES_REQUIRED exhaustive_case PASS_REGULAR_EXPRESSION "diverge")
endif()

# Property campaigns sharded by seed (scripts/campaign.py --shard, --merge):
# two shards merged equal one run over the union of their seeds; merging
# overlapping seeds is refused (the negative control).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND AND TARGET octoguard_oracle)
  add_test(NAME campaign:two-shards-merge-equal-one-run
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_shard_test.py ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/campaign-shards)
  add_test(NAME campaign:negative:overlapping-shards-are-refused
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_shard_test.py ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/campaign-shards-negative negative)
  set_tests_properties(campaign:two-shards-merge-equal-one-run campaign:negative:overlapping-shards-are-refused
    PROPERTIES LABELS campaign TIMEOUT 600)
endif()

# ClusterFuzzLite's build.sh, run locally with OSS-Fuzz's environment (label
# cflite, a name no other label regex matches: a full clang + ASan build, run
# by .ci/run, not by the default run nor the suites that select "fuzz").
add_test(NAME fuzz:clusterfuzzlite-build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clusterfuzzlite_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/clusterfuzzlite)
set_tests_properties(fuzz:clusterfuzzlite-build PROPERTIES LABELS cflite TIMEOUT 2400
  PASS_REGULAR_EXPRESSION "build.sh built and packaged every fuzzer")

# The whole-arm showcase scenes' pictures in the README are current (drawn
# again by octoguard render and compared byte for byte); the negative control
# compares one scene's drawing with the other's picture.
if(TARGET octoguard_cli)
  foreach(spec "two_iiwa;707;two-iiwa-closest" "panda_ur10e;717;panda-ur10e-closest")
    list(GET spec 0 folder)
    list(GET spec 1 cycle)
    list(GET spec 2 picture)
    add_test(NAME picture:showcase-${folder}-current
      COMMAND ${CMAKE_COMMAND} -DOG=$<TARGET_FILE:octoguard_cli> -DSCENE=scenarios/${folder}/scene.json
              -DTRACE=scenarios/${folder}/shared.csv -DCYCLE=${cycle}
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${picture}.svg -DWANT=${PROJECT_SOURCE_DIR}/docs/pictures/${picture}.svg
              -P ${CMAKE_CURRENT_SOURCE_DIR}/picture_current.cmake)
    set_tests_properties(picture:showcase-${folder}-current PROPERTIES LABELS picture WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endforeach()
  add_test(NAME picture:negative:stale-showcase-caught
    COMMAND ${CMAKE_COMMAND} -DOG=$<TARGET_FILE:octoguard_cli> -DSCENE=scenarios/two_iiwa/scene.json
            -DTRACE=scenarios/two_iiwa/shared.csv -DCYCLE=708
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/two-iiwa-negative.svg -DWANT=${PROJECT_SOURCE_DIR}/docs/pictures/two-iiwa-closest.svg
            -P ${CMAKE_CURRENT_SOURCE_DIR}/picture_current.cmake)
  set_tests_properties(picture:negative:stale-showcase-caught PROPERTIES LABELS picture PASS_REGULAR_EXPRESSION "stale picture:"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
# The replay pages (octoguard view, run --view, reproduce --view) in headless
# Chromium: console, the highlighted pair's pixels, a scrub, the keyboard, a
# case's divergence; the negative control breaks each on purpose.
if(TARGET octoguard_cli AND OCTOGUARD_DEBIAN_PYTHON AND OCTOGUARD_THREE_DIR)
  add_test(NAME view:replay-pages-in-chromium COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py
           $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay trace)
  add_test(NAME view:negative:broken-pages-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py
           $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay-negative trace-negative)
  set_tests_properties(view:replay-pages-in-chromium PROPERTIES LABELS picture TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS view")
  set_tests_properties(view:negative:broken-pages-caught PROPERTIES LABELS picture TIMEOUT 300
    PASS_REGULAR_EXPRESSION "negative controls: 4 of 4 caught")
  if(TARGET octoguard_oracle)  # reproduce is built with the exact oracle
    add_test(NAME view:case-page-in-chromium COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py
             $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay-case case)
    add_test(NAME view:negative:unmarked-divergence-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON}
             ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay-case-negative
             case-negative)
    set_tests_properties(view:case-page-in-chromium PROPERTIES LABELS picture TIMEOUT 300 PASS_REGULAR_EXPRESSION "PASS view case")
    set_tests_properties(view:negative:unmarked-divergence-caught PROPERTIES LABELS picture TIMEOUT 300
      PASS_REGULAR_EXPRESSION "negative controls: 1 of 1 caught")
  endif()
  # The showcase scenes' pages linked from the README are current.
  add_test(NAME view:showcase-pages-current COMMAND ${OCTOGUARD_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py
           $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay-current current)
  add_test(NAME view:negative:stale-showcase-page-caught COMMAND ${OCTOGUARD_DEBIAN_PYTHON}
           ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.py $<TARGET_FILE:octoguard_cli> ${CMAKE_CURRENT_BINARY_DIR}/replay-current-neg
           current-negative)
  set_tests_properties(view:showcase-pages-current PROPERTIES LABELS picture)
  set_tests_properties(view:negative:stale-showcase-page-caught PROPERTIES LABELS picture PASS_REGULAR_EXPRESSION "is stale")
endif()
# The Python module (docs/python.md): its reports against the command line's
# on the shipped scenarios, shapes, dtypes, owned memory and errors. Under
# OCTOGUARD_SANITIZE (the asan preset; .ci/run runs python:module there) the
# module is instrumented and Debian's python3 is not: ASan's runtime is
# preloaded, and its leak check is off (the interpreter keeps objects alive
# at exit by design); every other check stays fatal.
set(octoguard_py_san "")
if(OCTOGUARD_SANITIZE)
  # libstdc++ too: ASan's __cxa_throw interceptor needs the real one loaded
  # before the module (python3 itself does not link libstdc++).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE octoguard_libasan
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE octoguard_libstdcxx
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(octoguard_py_san ";LD_PRELOAD=${octoguard_libasan}:${octoguard_libstdcxx};ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
if(TARGET octoguard_python AND TARGET octoguard_cli AND OCTOGUARD_DEBIAN_PYTHON)
  add_test(NAME python:module COMMAND ${OCTOGUARD_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
  set_tests_properties(python:module PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OCTOGUARD=$<TARGET_FILE:octoguard_cli>${octoguard_py_san}"
    PASS_REGULAR_EXPRESSION "[0-9]+ passed" FAIL_REGULAR_EXPRESSION "[0-9]+ failed|error")
endif()
if(TARGET octoguard_python AND OCTOGUARD_SANITIZE AND OCTOGUARD_DEBIAN_PYTHON)
  # Negative control of the ASan run: a view read after its owner is freed is fatal.
  add_test(NAME python:negative:asan-catches-a-dangling-view COMMAND ${OCTOGUARD_DEBIAN_PYTHON} -c
           "import octoguard._octoguard as m; print(m._planted_sum(m._planted_dangling_view()))")
  set_tests_properties(python:negative:asan-catches-a-dangling-view PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LD_PRELOAD=${octoguard_libasan}:${octoguard_libstdcxx};ASAN_OPTIONS=detect_leaks=0"
    PASS_REGULAR_EXPRESSION "AddressSanitizer: heap-use-after-free")  # exits 1, not by abort (ctest fails a signal)
endif()
# The Python example (examples/gap_over_time.py): the README's plot, made again
# and compared with the committed one byte for byte (its SVG is deterministic).
if(TARGET octoguard_python AND OCTOGUARD_DEBIAN_PYTHON)
  add_test(NAME python:example-plot-current
    COMMAND ${CMAKE_COMMAND} -DPY=${OCTOGUARD_DEBIAN_PYTHON} -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/gap_over_time.py
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/task3-gap.svg -DWANT=${PROJECT_SOURCE_DIR}/docs/pictures/task3-gap.svg
            -DPYTHONPATH=${PROJECT_BINARY_DIR}/python -P ${CMAKE_CURRENT_SOURCE_DIR}/python/example_check.cmake)
  set_tests_properties(python:example-plot-current PROPERTIES LABELS python)
endif()
if(TARGET octoguard_python AND OCTOGUARD_DEBIAN_PYTHON)
  # Negative control: a committed picture that differs is caught.
  add_test(NAME python:negative:stale-plot-caught
    COMMAND ${CMAKE_COMMAND} -DPY=${OCTOGUARD_DEBIAN_PYTHON} -DSCRIPT=${PROJECT_SOURCE_DIR}/examples/gap_over_time.py
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/task3-gap-negative.svg
            -DWANT=${PROJECT_SOURCE_DIR}/docs/pictures/task3-first-collision.svg
            -DPYTHONPATH=${PROJECT_BINARY_DIR}/python -P ${CMAKE_CURRENT_SOURCE_DIR}/python/example_check.cmake)
  set_tests_properties(python:negative:stale-plot-caught PROPERTIES LABELS python PASS_REGULAR_EXPRESSION "stale picture:")
endif()
# Hypothesis properties (tests/python/test_properties.py): the conservative
# predicate against the exact oracle, the octree against the naive index,
# each with its negative control; a planted bug becomes a case file that
# octoguard reproduce replays. The example database lives in the build tree.
if(TARGET octoguard_python AND TARGET octoguard_oracle AND TARGET octoguard_cli AND OCTOGUARD_DEBIAN_PYTHON)
  add_test(NAME python:properties COMMAND ${OCTOGUARD_DEBIAN_PYTHON} -m pytest -q -p no:cacheprovider
           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_properties.py)
  set_tests_properties(python:properties PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;OCTOGUARD=$<TARGET_FILE:octoguard_cli>;OCTOGUARD_HYPOTHESIS_DB=${PROJECT_BINARY_DIR}/hypothesis;HYPOTHESIS_EXAMPLES=150${octoguard_py_san}"
    PASS_REGULAR_EXPRESSION "[0-9]+ passed" FAIL_REGULAR_EXPRESSION "[0-9]+ failed|error")
endif()
