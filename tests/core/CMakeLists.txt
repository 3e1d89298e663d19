# Core doctest suites on the host. The same sources are built for the target by
# tests/target (run under QEMU).
file(GLOB BECKON_CORE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
add_executable(core_tests ${BECKON_CORE_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/host_main.cc)
# Two units (as tests/host; statistics_test and spotter_test both have a Person()).
set_target_properties(core_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
foreach(group IN ITEMS "bad_input descriptor engine few_rewards gng learner spotter"
                       "model_image learning model_store models statistics")
  string(REPLACE " " ";" names "${group}")
  list(GET names 0 first)
  foreach(name IN LISTS names)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc PROPERTIES UNITY_GROUP ${first})
  endforeach()
endforeach()
target_link_libraries(core_tests PRIVATE beckon::core beckon::port doctest::doctest beckon_warnings beckon_sanitizers)
target_compile_definitions(core_tests PRIVATE BECKON_TEST_HOST=1)
doctest_discover_tests(core_tests)
beckon_doctest_labels(core_tests)  # unit (or slow)
# alloc_guard_test.cc counts the C allocation functions too: every object of core_tests
# calls them through its __wrap_ versions.
target_link_options(core_tests PRIVATE
  -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=aligned_alloc,--wrap=posix_memalign)
