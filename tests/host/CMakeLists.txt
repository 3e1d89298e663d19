# Host harness suites: readers, dataset, robot, experiment, CLI.
file(GLOB BECKON_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(APPEND BECKON_HOST_TEST_SOURCES
  ${PROJECT_SOURCE_DIR}/tests/fuzz/fuzz_entries.cc)  # fuzz_regression_test.cc replays through these
add_executable(host_tests ${BECKON_HOST_TEST_SOURCES})
# Four units of about five files (tests/CMakeLists.txt, beckon_unity_groups): same-named
# file-local helpers (kTake, MsrcRow) are in different groups.
beckon_unity_groups(host_tests ${CMAKE_CURRENT_SOURCE_DIR}
  "cli_model teach dataset experiment streams"
  "cli_words simulated_teacher live plot streams_limits vocabulary_file"
  "harden_cli tolerance turtlesim model_store_host fuzz_regression"
  "cli_live teach_server cli_simulate cli_options")
target_link_libraries(host_tests PRIVATE beckon_doctest_main beckon_host doctest::doctest beckon_warnings beckon_sanitizers)
target_compile_definitions(host_tests PRIVATE
  BECKON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BECKON_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# A test case that needs ../shared/data says "SKIPPED: needs ..." where it is missing
# (shared_data.h): ctest reports it skipped.
doctest_discover_tests(host_tests PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED: ")
beckon_doctest_labels(host_tests)  # unit, or slow (doctest::test_suite("slow"))
# CLI tests run the real binary.
add_dependencies(host_tests beckon)
target_compile_definitions(host_tests PRIVATE BECKON_CLI="$<TARGET_FILE:beckon>")
# The teaching UIs in a real browser and a terminal (tests/web; registered if node, chromium, tmux exist).
add_subdirectory(${PROJECT_SOURCE_DIR}/tests/web ${PROJECT_BINARY_DIR}/tests/web)
# Memcheck over an experiment smoke run (about 5 s in Release). Valgrind cannot run ASan
# binaries, so only in builds without BECKON_SANITIZE; label valgrind (ctest -LE valgrind skips it).
find_program(BECKON_VALGRIND valgrind)
if(BECKON_VALGRIND AND NOT BECKON_SANITIZE)
  add_test(NAME valgrind_experiment_smoke
    COMMAND ${BECKON_VALGRIND} --error-exitcode=1 --quiet
            $<TARGET_FILE:beckon> experiment --runs 1 --epochs 3 --out ${CMAKE_CURRENT_BINARY_DIR}/valgrind_experiment)
  set_tests_properties(valgrind_experiment_smoke PROPERTIES LABELS "slow;valgrind" TIMEOUT 120)
elseif(BECKON_SANITIZE)
  beckon_skipped_test(valgrind_experiment_smoke "valgrind cannot run ASan binaries (tools/test runs memcheck on host-release)")
  set_tests_properties(valgrind_experiment_smoke PROPERTIES LABELS "slow;valgrind")
else()
  beckon_skipped_test(valgrind_experiment_smoke "needs valgrind")
  set_tests_properties(valgrind_experiment_smoke PROPERTIES LABELS "slow;valgrind")
endif()
# The loopback load and slow-client figures of beckon teach (docs/results.md): a measuring
# tool, not a test (beckon_host brings httplib and nlohmann-json).
# Built on request only (cmake --build <dir> --target teach_load): no test runs it.
add_executable(teach_load EXCLUDE_FROM_ALL ${PROJECT_SOURCE_DIR}/tests/load/teach_load.cc)
target_link_libraries(teach_load PRIVATE beckon_host beckon_warnings)
target_include_directories(teach_load PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # loopback.h
