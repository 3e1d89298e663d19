# Host harness suites: readers, dataset, robot, experiment, CLI.
file(GLOB BECKON_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(APPEND BECKON_HOST_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_executable(host_tests ${BECKON_HOST_TEST_SOURCES})
target_link_libraries(host_tests PRIVATE beckon_host doctest::doctest beckon_warnings beckon_sanitizers)
target_compile_definitions(host_tests PRIVATE
  BECKON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BECKON_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
doctest_discover_tests(host_tests)
# CLI tests run the real binary.
add_dependencies(host_tests beckon)
target_compile_definitions(host_tests PRIVATE BECKON_CLI="$<TARGET_FILE:beckon>")
